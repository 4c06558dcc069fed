//! Beyond one machine, measured: a frame split with GNU parallel
//! (`contrib/parallel/render.sh`) against one process.
//!
//! ```text
//! cargo bench -p rta --bench parallel                 all of the below
//! cargo bench -p rta --bench parallel -- speedup      2 tasks × 1 thread vs 1 × 1, pcrt 1024² 4 spp,
//!                                                     5 runs alternated: median, min–max
//! cargo bench -p rta --bench parallel -- balance      --tile K/4: max/mean part CPU time,
//!                                                     pcrt and the default scene
//! cargo bench -p rta --bench parallel -- overhead     16 parts of pcrt: start, parse, build and
//!                                                     cost estimate as a share of the part's time
//! cargo bench -p rta --bench parallel -- orbit SHEET  scenes/orbit.toml's 48 frames through parallel,
//!                                                     and a PNG contact sheet of them
//! ```
//!
//! Times are wall-clock (what a user waits for); the machine's load average is printed
//! before and after, since on a shared machine other work takes cores from the tasks.
//! Results and their conditions: `rta/benches/results-parallel.md`.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

const RTA: &str = env!("CARGO_BIN_EXE_rta");

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().map(Path::to_path_buf).unwrap_or_default()
}

fn scratch() -> PathBuf {
    let d = std::env::temp_dir().join(format!("rta-bench-parallel-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&d);
    d
}

fn load() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|l| l.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".to_owned())
}

/// Runs a command, returns its wall time in seconds and its stderr; exits on failure.
fn timed(cmd: &mut Command) -> (f64, String) {
    let t = Instant::now();
    let out = match cmd.output() {
        Ok(o) => o,
        Err(e) => {
            eprintln!("cannot run {cmd:?}: {e}");
            std::process::exit(1);
        }
    };
    let secs = t.elapsed().as_secs_f64();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    if !out.status.success() {
        eprintln!("{cmd:?} failed: {err}");
        std::process::exit(1);
    }
    (secs, err)
}

/// CPU seconds (user + system) used so far by this process's finished children, from
/// `/proc/self/stat` (fields 16 and 17, in clock ticks of 1/100 s).
fn children_cpu() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let after = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let f: Vec<f64> = after.split_whitespace().filter_map(|x| x.parse().ok()).collect();
    // After the command name: state is field 3, so cutime (16) and cstime (17) are
    // the 13th and 14th numbers here (the state letter is not a number).
    (f.get(12).copied().unwrap_or(0.0) + f.get(13).copied().unwrap_or(0.0)) / 100.0
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The `render` seconds of a `--stats` report.
fn render_secs(stats: &str) -> f64 {
    stats
        .lines()
        .find_map(|l| {
            let rest = l.strip_prefix("time")?.split("render ").nth(1)?;
            rest.split_whitespace().next()?.parse().ok()
        })
        .unwrap_or(f64::NAN)
}

fn pcrt_flags() -> Vec<String> {
    let pcrt = root().join("scenes/pcrt.rta").display().to_string();
    [pcrt.as_str(), "--width", "1024", "--height", "1024", "--spp", "4", "--threads", "1"]
        .iter()
        .map(|s| s.to_string())
        .collect()
}

fn speedup() {
    let dir = scratch();
    let flags = pcrt_flags();
    let script = root().join("contrib/parallel/render.sh");
    println!(
        "## speed-up: pcrt.rta 1024² 4 spp, 2 tasks × 1 thread (GNU parallel + stitch) vs 1 × 1"
    );
    println!("load average before: {}", load());
    let (mut one, mut two) = (Vec::new(), Vec::new());
    for run in 0..5 {
        // Alternated, so that a change in the machine's load hits both alike.
        let single = || {
            timed(
                Command::new(RTA)
                    .arg("render")
                    .args(&flags)
                    .args(["--display", "none", "-o"])
                    .arg(dir.join("one.exr")),
            )
            .0
        };
        let split = || {
            timed(
                Command::new(&script)
                    .args(["-n", "2", "-j", "2", "--rta", RTA, "-o"])
                    .arg(dir.join("two.exr"))
                    .arg("--")
                    .args(&flags),
            )
            .0
        };
        if run % 2 == 0 {
            one.push(single());
            two.push(split());
        } else {
            two.push(split());
            one.push(single());
        }
    }
    let same = std::fs::read(dir.join("one.exr")).ok() == std::fs::read(dir.join("two.exr")).ok();
    let (lo1, hi1) =
        (one.iter().cloned().fold(f64::MAX, f64::min), one.iter().cloned().fold(0.0, f64::max));
    let (lo2, hi2) =
        (two.iter().cloned().fold(f64::MAX, f64::min), two.iter().cloned().fold(0.0, f64::max));
    let (m1, m2) = (median(&mut one), median(&mut two));
    println!("| | median s | min–max s |\n|---|---|---|");
    println!("| 1 task × 1 thread | {m1:.3} | {lo1:.3}–{hi1:.3} |");
    println!("| 2 tasks × 1 thread + stitch | {m2:.3} | {lo2:.3}–{hi2:.3} |");
    println!(
        "speed-up (median / median): {:.2}×; stitched EXR = one-process EXR byte for byte: {same}",
        m1 / m2
    );
    println!("load average after: {}\n", load());
}

fn balance() {
    let dir = scratch();
    println!("## load balance: --tile K/4, each part alone on 1 thread: CPU seconds of its process (median of 3)");
    println!("load average before: {}", load());
    let default = root().join("scenes/default.rta").display().to_string();
    let scenes: Vec<(&str, Vec<String>)> = vec![
        ("pcrt.rta 1024² 4 spp", pcrt_flags()),
        (
            "default.rta 1024×768 4 spp",
            [
                default.as_str(),
                "--width",
                "1024",
                "--height",
                "768",
                "--spp",
                "4",
                "--threads",
                "1",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect(),
        ),
    ];
    println!("| scene | part CPU times s | max/mean |\n|---|---|---|");
    for (name, flags) in scenes {
        let mut times = Vec::new();
        for k in 0..4 {
            let mut runs: Vec<f64> = (0..3)
                .map(|_| {
                    let cpu = children_cpu();
                    timed(
                        Command::new(RTA)
                            .arg("render")
                            .args(&flags)
                            .args([
                                "--tile",
                                &format!("{k}/4"),
                                "--stats",
                                "--display",
                                "none",
                                "-o",
                            ])
                            .arg(dir.join("part.exr")),
                    );
                    children_cpu() - cpu
                })
                .collect();
            times.push(median(&mut runs));
        }
        let mean = times.iter().sum::<f64>() / 4.0;
        let max = times.iter().cloned().fold(0.0, f64::max);
        let list: Vec<String> = times.iter().map(|t| format!("{t:.3}")).collect();
        println!("| {name} | {} | {:.3} |", list.join(", "), max / mean);
    }
    println!("load average after: {}\n", load());
}

fn overhead() {
    let dir = scratch();
    let flags = pcrt_flags();
    println!("## per-part overhead: pcrt.rta 1024² 4 spp in 16 parts, one after another, 1 thread");
    println!("load average before: {}", load());
    let cpu0 = children_cpu();
    timed(
        Command::new(RTA)
            .arg("render")
            .args(&flags)
            .args(["--display", "none", "-o"])
            .arg(dir.join("one.exr")),
    );
    let cpu_one = children_cpu() - cpu0;
    let (mut wall, mut render) = (0.0, 0.0);
    let cpu0 = children_cpu();
    for k in 0..16 {
        let (w, err) = timed(
            Command::new(RTA)
                .arg("render")
                .args(&flags)
                .args(["--tile", &format!("{k}/16"), "--stats", "--display", "none", "-o"])
                .arg(dir.join(format!("p{k}.exr"))),
        );
        wall += w;
        render += render_secs(&err);
    }
    let cpu_parts = children_cpu() - cpu0;
    println!(
        "CPU time: one process {cpu_one:.2} s, the 16 parts together {cpu_parts:.2} s: overhead {:.1} % of the one-process render",
        100.0 * (cpu_parts - cpu_one) / cpu_one
    );
    println!("sum of the parts' wall times {wall:.3} s, of their render times {render:.3} s");
    println!(
        "wall-clock overhead (process start, parse, build, cost estimate, write) = {:.1} % of the parts' time",
        100.0 * (wall - render) / wall
    );
    println!("load average after: {}\n", load());
}

fn orbit(sheet: &Path) {
    let dir = scratch();
    let orbit = root().join("scenes/orbit.toml");
    let pattern = dir.join("orbit_%04d.png");
    println!("## scenes/orbit.toml: 48 frames 160×120 through GNU parallel");
    let (secs, _) = timed(
        Command::new(root().join("contrib/parallel/render.sh"))
            .args(["--frames", "0..48", "--rta", RTA, "-o"])
            .arg(&pattern)
            .arg("--")
            .arg(&orbit)
            .args(["--width", "160", "--height", "120", "--spp", "4", "--threads", "1"]),
    );
    println!("48 frames in {secs:.1} s");
    let (cols, w, h, gap) = (8u32, 160u32, 120u32, 2u32);
    let rows = 48u32.div_ceil(cols);
    let (sw, sh) = (cols * (w + gap) + gap, rows * (h + gap) + gap);
    let mut out = image::RgbImage::from_pixel(sw, sh, image::Rgb([40, 40, 40]));
    for f in 0..48u32 {
        let path = dir.join(format!("orbit_{f:04}.png"));
        let Ok(img) = image::open(&path) else {
            eprintln!("{}: cannot read", path.display());
            std::process::exit(1);
        };
        let img = img.into_rgb8();
        let (x0, y0) = (gap + (f % cols) * (w + gap), gap + (f / cols) * (h + gap));
        for (x, y, p) in img.enumerate_pixels() {
            out.put_pixel(x0 + x, y0 + y, *p);
        }
    }
    if let Err(e) = out.save(sheet) {
        eprintln!("{}: {e}", sheet.display());
        std::process::exit(1);
    }
    println!("contact sheet (8 × 6, frame 0 top left): {}", sheet.display());
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    let what = args.first().map_or("all", String::as_str);
    println!(
        "rta {} — machine: {} cores",
        env!("CARGO_PKG_VERSION"),
        std::thread::available_parallelism().map_or(0, |n| n.get())
    );
    match what {
        "speedup" => speedup(),
        "balance" => balance(),
        "overhead" => overhead(),
        "orbit" => orbit(Path::new(args.get(1).map_or("orbit-contact.png", String::as_str))),
        _ => {
            speedup();
            balance();
            overhead();
            orbit(&scratch().join("orbit-contact.png"));
        }
    }
}
