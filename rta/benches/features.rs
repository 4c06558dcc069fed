//! `cargo bench -p rta --bench features`: what each scene and each feature costs in rta.
//!
//! For every benchmark scene (`sparc`, `pcrt`, the default scene, `spheres1000`, and a
//! mesh scene when `scenes/mesh.rta` exists) it renders in-process, several repetitions,
//! at 1 and 2 threads, and prints medians with the spread (min–max) of each phase —
//! parse, build (plan, tracer, threads), render, write (PNG encoding into memory) —
//! the rays by kind and the rays per second. Then the cost of each feature: the same
//! scene without secondary rays (`max_depth 0`: no mirror or glass rays) and with one
//! sample per pixel instead of four.
//!
//! Side by side with POV-Ray on the same work: `python3 rta/benches/vs_povray.py`.
//!
//! Environment: `RTA_BENCH_REPS` (default 3), `RTA_BENCH_SCALE` (resolution factor,
//! default 0.5, 1 for the full benchmark sizes).

use rta::render::{render, Report, Settings};
use rta1::illum;
use rta2::image::{Encoding, ImageSink};
use rta2::store::{encode, Format};
use std::path::Path;
use std::time::{Duration, Instant};

/// name, scene file, full width, height, samples per pixel.
const SCENES: &[(&str, &str, u32, u32, u32)] = &[
    ("sparc", "scenes/sparc.rta", 1152, 900, 1),
    ("pcrt", "scenes/pcrt.rta", 1024, 1024, 4),
    ("default", "scenes/default.rta", 640, 480, 4),
    ("spheres1000", "scenes/spheres1000.rta", 640, 480, 1),
    ("mesh", "scenes/mesh.rta", 640, 480, 1),
];

struct Run {
    parse: Duration,
    build: Duration,
    render: Duration,
    write: Duration,
    report: Report,
}

fn once(path: &Path, settings: &Settings) -> Option<Run> {
    let t0 = Instant::now();
    let scene = rta::scene::load(Some(path)).ok()?;
    let parse = t0.elapsed();
    let model = illum::create("thesis").ok()?;
    let mut sink = ImageSink::new();
    let report = render(&scene, model.as_ref(), settings, &mut sink).ok()?;
    let t1 = Instant::now();
    let png = encode(&sink, Format::Png, Encoding::Srgb).ok()?;
    std::hint::black_box(png);
    Some(Run { parse, build: report.build, render: report.render, write: t1.elapsed(), report })
}

fn stat(xs: &mut [f64]) -> String {
    xs.sort_by(f64::total_cmp);
    let m = xs.get(xs.len() / 2).copied().unwrap_or(f64::NAN);
    format!(
        "{m:.3} [{:.3}–{:.3}]",
        xs.first().copied().unwrap_or(m),
        xs.last().copied().unwrap_or(m)
    )
}

fn bench(label: &str, path: &Path, s: &Settings, reps: usize) -> Option<f64> {
    let runs: Vec<Run> = (0..reps).filter_map(|_| once(path, s)).collect();
    let first = runs.first()?;
    let col = |f: fn(&Run) -> Duration| runs.iter().map(|r| f(r).as_secs_f64()).collect::<Vec<_>>();
    let mut render = col(|r| r.render);
    let c = first.report.counts;
    let med_render = {
        let mut v = render.clone();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    println!(
        "| {label} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.2} |",
        s.threads.unwrap_or(0),
        stat(&mut col(|r| r.parse)),
        stat(&mut col(|r| r.build)),
        stat(&mut render),
        stat(&mut col(|r| r.write)),
        c.camera,
        c.shadow,
        c.reflection,
        c.refraction,
        c.total() as f64 / med_render / 1e6
    );
    Some(med_render)
}

fn main() {
    let reps =
        std::env::var("RTA_BENCH_REPS").ok().and_then(|v| v.parse().ok()).unwrap_or(3usize).max(1);
    let scale =
        std::env::var("RTA_BENCH_SCALE").ok().and_then(|v| v.parse().ok()).unwrap_or(0.5f64);
    let root =
        Path::new(env!("CARGO_MANIFEST_DIR")).parent().map(Path::to_path_buf).unwrap_or_default();
    println!(
        "rta feature costs: {reps} repetitions, resolution × {scale}; median [min–max] seconds\n"
    );
    println!("| scene, variant | threads | parse | build | render | write (PNG) | camera | shadow | reflection | refraction | Mrays/s |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for &(name, file, w, h, spp) in SCENES {
        let path = root.join(file);
        if !path.exists() {
            println!("| {name}: {file} not in this tree | | | | | | | | | | |");
            continue;
        }
        let size = |v: u32| ((f64::from(v) * scale).round() as u32).max(1);
        let base = Settings {
            width: size(w),
            height: size(h),
            spp,
            max_depth: 5,
            seed: 0,
            ..Settings::default()
        };
        let label = format!("{name} {}×{} spp {spp}", base.width, base.height);
        let mut one = None;
        for threads in [1, 2] {
            let t =
                bench(&label, &path, &Settings { threads: Some(threads), ..base.clone() }, reps);
            if threads == 1 {
                one = t;
            } else if let (Some(a), Some(b)) = (one, t) {
                println!(
                    "| {name}: render speed-up of 2 threads over 1: {:.2}× | | | | | | | | | | |",
                    a / b
                );
            }
        }
        bench(
            &format!("{name} without secondary rays (depth 0)"),
            &path,
            &Settings { threads: Some(1), max_depth: 0, ..base.clone() },
            reps,
        );
        if spp > 1 {
            bench(
                &format!("{name} at 1 sample per pixel"),
                &path,
                &Settings { threads: Some(1), spp: 1, ..base.clone() },
                reps,
            );
        }
    }
}
