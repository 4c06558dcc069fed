//! `rta compare` as a sweep for other machines: `--jobs-file FILE` writes one shell
//! command per render instead of rendering, and `--collect DIR` builds the same
//! results from what those commands left.
//!
//! ```text
//! rta compare … --out DIR --jobs-file jobs.txt     DIR/sweep.args: the sweep's flags
//!   line 1:  rta render … -o DIR/reference.exr     (unless --reference-image)
//!   line k:  rta render … --model M --spp S --seed SEED+R --stats
//!                 -o DIR/images/M_S_R.exr 2> DIR/images/M_S_R.stats
//! parallel < jobs.txt        or a Slurm array running line $SLURM_ARRAY_TASK_ID + 1
//! rta compare --collect DIR  results.csv, results.md, contact.png, the plots
//! ```
//!
//! Each line is the render `rta compare` makes itself (same settings and seed), so the
//! images, and the errors measured on them, are the same; the times are each job's own
//! render time (`--stats`), on whatever machine ran it.

use super::{load_reference, report, save_linear, CompareArgs, Row};
use crate::Error;
use clap::Parser;
use rta2::image::ImageSink;
use rta2::store::Format;
use std::fmt::Write as _;
use std::path::Path;

/// The file in DIR that keeps the sweep's flags for `--collect`.
const ARGS_FILE: &str = "sweep.args";

/// The seed of the reference render: one no run uses (as `rta compare` itself).
pub const REFERENCE_SEED_MASK: u64 = 0x5EED_0F2E_F000_0000;

fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

/// The flags of `a` (with `--out`), one per line, as `--collect` reads them back.
fn flags(a: &CompareArgs, out: &Path) -> Vec<String> {
    let mut v = Vec::new();
    if let Some(s) = &a.scene {
        v.push(s.display().to_string());
    }
    let spp: Vec<String> = a.spp.iter().map(u32::to_string).collect();
    for (k, val) in [
        ("--models", a.models.join(",")),
        ("--spp", spp.join(",")),
        ("--runs", a.runs.to_string()),
        ("--width", a.width.to_string()),
        ("--height", a.height.to_string()),
        ("--max-depth", a.max_depth.to_string()),
        ("--seed", a.seed.to_string()),
        ("--out", out.display().to_string()),
    ] {
        v.push(k.to_owned());
        v.push(val);
    }
    match &a.reference_image {
        Some(p) => v.extend(["--reference-image".to_owned(), p.display().to_string()]),
        None => v.extend(["--reference".to_owned(), a.reference.clone()]),
    }
    v
}

/// Writes the jobs file and `out/sweep.args`.
pub fn jobs_file(a: &CompareArgs, out: &Path, file: &Path) -> Result<(), Error> {
    for m in &a.models {
        rta1::illum::create(m).map_err(|e| Error::Input(e.to_string()))?;
    }
    // Absolute paths: a job may run in another directory (a Slurm task, a remote host).
    let out = &std::path::absolute(out).unwrap_or_else(|_| out.to_path_buf());
    let images = out.join("images");
    std::fs::create_dir_all(&images).map_err(|e| {
        Error::Runtime(format!("{}: cannot create directory: {e}", images.display()))
    })?;
    let exe = std::env::current_exe()
        .map_err(|e| Error::Runtime(format!("cannot find the rta program: {e}")))?;
    let mut common = format!("{} render", quote(&exe.display().to_string()));
    if let Some(s) = &a.scene {
        let s = std::path::absolute(s).unwrap_or_else(|_| s.clone());
        let _ = write!(common, " {}", quote(&s.display().to_string()));
    }
    let _ =
        write!(common, " --width {} --height {} --max-depth {}", a.width, a.height, a.max_depth);
    if let Some(t) = a.threads {
        let _ = write!(common, " --threads {t}");
    }
    let job = |model: &str, spp: u32, seed: u64, stem: &Path| {
        let stem = stem.display().to_string();
        format!(
            "{common} --model {model} --spp {spp} --seed {seed} --display none --stats -o {} 2> {}\n",
            quote(&format!("{stem}.exr")),
            quote(&format!("{stem}.stats"))
        )
    };
    let mut text = String::new();
    if a.reference_image.is_none() {
        let (name, spp) = super::parse_reference(&a.reference)?;
        text.push_str(&job(&name, spp, a.seed ^ REFERENCE_SEED_MASK, &out.join("reference")));
    }
    for m in &a.models {
        for &spp in &a.spp {
            for run in 0..a.runs {
                let seed = a.seed.wrapping_add(u64::from(run));
                text.push_str(&job(m, spp, seed, &images.join(format!("{m}_{spp}_{run}"))));
            }
        }
    }
    let saved = flags(a, out).join("\n") + "\n";
    super::write_file(&out.join(ARGS_FILE), saved.as_bytes())?;
    super::write_file(file, text.as_bytes())?;
    eprintln!(
        "wrote {} ({} renders); run them, then: rta compare --collect {}",
        file.display(),
        text.lines().count(),
        out.display()
    );
    Ok(())
}

#[derive(Parser)]
struct Saved {
    #[command(flatten)]
    a: CompareArgs,
}

/// `--collect DIR`: the results of a sweep whose jobs have run.
pub fn collect(dir: &Path) -> Result<(), Error> {
    let args_path = dir.join(ARGS_FILE);
    let text = std::fs::read_to_string(&args_path).map_err(|e| {
        Error::Input(format!(
            "{}: cannot read the sweep's flags ({e}); write them with rta compare --jobs-file",
            args_path.display()
        ))
    })?;
    let argv = std::iter::once("rta-compare").chain(text.lines());
    let a = Saved::try_parse_from(argv)
        .map_err(|e| Error::Input(format!("{}: {e}", args_path.display())))?
        .a;
    let out = dir;
    let missing = |p: &Path| {
        Error::Input(format!(
            "{}: missing; run its line of the jobs file (rta compare --jobs-file)",
            p.display()
        ))
    };
    let reference = match &a.reference_image {
        Some(p) => load_reference(p, a.width, a.height)?,
        None => {
            let p = out.join("reference.exr");
            if !p.exists() {
                return Err(missing(&p));
            }
            let r = load_reference(&p, a.width, a.height)?;
            let img = ImageSink::from_pixels(a.width, a.height, r.clone());
            save_linear(&img, &out.join("reference.png"), Format::Png)?;
            r
        }
    };
    let max_spp = a.spp.iter().copied().max().unwrap_or(1);
    let (mut rows, mut finals) = (Vec::new(), Vec::new());
    for m in &a.models {
        for &spp in &a.spp {
            for run in 0..a.runs {
                let stem = out.join("images").join(format!("{m}_{spp}_{run}"));
                let (exr, stats) = (stem.with_extension("exr"), stem.with_extension("stats"));
                if !exr.exists() {
                    return Err(missing(&exr));
                }
                let pixels = load_reference(&exr, a.width, a.height)?;
                let stats = std::fs::read_to_string(&stats).map_err(|_| missing(&stats))?;
                let (seconds, rays) = parse_stats(&stats);
                rows.push(Row {
                    model: m.clone(),
                    spp,
                    aa: None,
                    run,
                    seed: a.seed.wrapping_add(u64::from(run)),
                    seconds,
                    rays,
                    rmse: super::metrics::rmse(&pixels, &reference),
                    rel_mse: super::metrics::rel_mse(&pixels, &reference),
                });
                if spp == max_spp && run == 0 {
                    let img = ImageSink::from_pixels(a.width, a.height, pixels);
                    save_linear(&img, &out.join(format!("{m}_{spp}spp.exr")), Format::Exr)?;
                    save_linear(&img, &out.join(format!("{m}_{spp}spp.png")), Format::Png)?;
                    finals.push((m.clone(), img));
                }
            }
        }
    }
    report(&a, out, &rows, &reference, &finals)
}

/// The render time (seconds) and total rays of a `--stats` report.
pub fn parse_stats(stats: &str) -> (f64, u64) {
    let after = |line_start: &str, key: &str| {
        stats.lines().find(|l| l.starts_with(line_start)).and_then(|l| {
            l.split(key).nth(1).and_then(|r| r.split_whitespace().next()).map(str::to_owned)
        })
    };
    let seconds = after("time", "render ").and_then(|s| s.parse().ok()).unwrap_or(0.0);
    let rays = after("rays", "total ").and_then(|s| s.parse().ok()).unwrap_or(0);
    (seconds, rays)
}
