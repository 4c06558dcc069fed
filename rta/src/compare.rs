//! `rta compare`: speed against error, for every illumination model (thesis §3.1: the
//! whole survey is a trade between the realism a model gives and what it costs).
//!
//! ```text
//! reference   = pathtrace at many samples (or --reference-image)
//! for model in --models, spp in --spp (or method in --aa), run in 0..--runs (seed + run):
//!     render, time it, count rays, measure RMSE and relMSE against the reference
//! write results.csv, results.md (table), contact.png, relmse_vs_time.{svg,png}, rmse_vs_time.{svg,png}
//! ```
//!
//! Metrics: [`metrics`] (relMSE is pbrt-v4's `(v − ref)² / (ref + 0.01)²`). FLIP is
//! computed outside, by `rta/benches/flip.py` (PyPI `flip-evaluator`) over the images
//! this command keeps in `DIR/images/MODEL_SPP_RUN.exr` (`MODEL_METHOD_RUN.exr` with
//! `--aa`, [`methods`]).

pub mod methods;
pub mod metrics;
pub mod plot;
pub mod raster;
pub mod sheet;
pub mod sweep;

use crate::render::{self, Settings};
use crate::Error;
use rta2::image::{Encoding, ImageSink};
use rta2::store::{self, Format};
use rta2::Linear;
use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// Flags of `rta compare`.
#[derive(clap::Args, Debug, Clone)]
pub struct CompareArgs {
    /// The scene file (.rta, .toml or a mesh file). Without one, the embedded default scene.
    pub scene: Option<PathBuf>,

    /// Models to compare, comma-separated (see `rta models`).
    #[arg(long, value_delimiter = ',', default_value = "thesis,pathtrace")]
    pub models: Vec<String>,

    /// Sample counts, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1,4,16,64", value_parser = clap::value_parser!(u32).range(1..=65536))]
    pub spp: Vec<u32>,

    /// Antialiasing methods to compare instead of sample counts, comma-separated:
    /// `none` (one ray per pixel), `adaptive` (`rta render --aa adaptive`), `cone`
    /// (`--aa cone`), `jitter:N` (N stratified samples per pixel, as `--spp N`). Each
    /// model is rendered with each method; the table, the CSV and the plots get a row
    /// and a point per model and method.
    #[arg(long, value_delimiter = ',', value_name = "METHODS", value_parser = methods::parse, conflicts_with_all = ["spp", "jobs_file", "collect"])]
    pub aa: Vec<methods::AaMethod>,

    /// Runs per model and sample count, with seeds seed, seed+1, …: error bars.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub runs: u32,

    /// The reference as MODEL:SPP, rendered here (with a seed no run uses).
    #[arg(long, default_value = "pathtrace:1024", conflicts_with = "reference_image")]
    pub reference: String,

    /// A reference image instead (.exr linear, or .png sRGB), of the same size.
    #[arg(long)]
    pub reference_image: Option<PathBuf>,

    /// Output directory (created if missing).
    #[arg(short = 'o', long = "output", alias = "out", required_unless_present = "collect")]
    pub out: Option<PathBuf>,

    /// Render nothing: write FILE, one shell command line per render (the reference,
    /// then each model, spp and run), for GNU parallel or a Slurm array to run; then
    /// `rta compare --collect DIR` (DIR = `--output`) makes the tables and plots.
    #[arg(long, value_name = "FILE")]
    pub jobs_file: Option<PathBuf>,

    /// Build results.csv, results.md, contact.png and the plots from the renders the
    /// `--jobs-file` lines left in DIR, with the sweep's own flags (saved in DIR).
    #[arg(long, value_name = "DIR", conflicts_with = "jobs_file")]
    pub collect: Option<PathBuf>,

    /// Image width in pixels.
    #[arg(long, default_value_t = 160, value_parser = clap::value_parser!(u32).range(1..=8192))]
    pub width: u32,

    /// Image height in pixels.
    #[arg(long, default_value_t = 120, value_parser = clap::value_parser!(u32).range(1..=8192))]
    pub height: u32,

    /// Maximum recursion depth of mirror and refracted rays.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(0..=256))]
    pub max_depth: u32,

    /// Worker threads (default: one per core).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub threads: Option<u32>,

    /// Seed of the first run.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

/// One render's measurements.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Model name.
    pub model: String,
    /// Samples per pixel.
    pub spp: u32,
    /// The antialiasing method (`--aa`), or `None` when the sweep is over `--spp`.
    pub aa: Option<String>,
    /// Run number.
    pub run: u32,
    /// Seed used.
    pub seed: u64,
    /// Render time in seconds.
    pub seconds: f64,
    /// Rays traced.
    pub rays: u64,
    /// Root mean squared error.
    pub rmse: f64,
    /// Relative mean squared error.
    pub rel_mse: f64,
}

/// Runs `rta compare`. A run that fails removes the output directory if it created
/// it, so a failed start leaves nothing behind.
pub fn run(a: &CompareArgs) -> Result<(), Error> {
    if let Some(dir) = &a.collect {
        return sweep::collect(dir);
    }
    let Some(out) = a.out.as_deref() else {
        return Err(Error::Input("rta compare needs --output DIR".to_owned()));
    };
    if let Some(file) = &a.jobs_file {
        return sweep::jobs_file(a, out, file);
    }
    let created = !out.exists();
    let result = run_in(a, out);
    if result.is_err() && created {
        let _ = std::fs::remove_dir_all(out);
    }
    result
}

fn run_in(a: &CompareArgs, out: &Path) -> Result<(), Error> {
    let scene = crate::scene::load(a.scene.as_deref())?;
    // Unknown names are refused before any render; each render creates its own model.
    for name in &a.models {
        rta1::illum::create(name).map_err(|e| Error::Input(e.to_string()))?;
    }
    let images = out.join("images");
    std::fs::create_dir_all(&images).map_err(|e| {
        Error::Runtime(format!("{}: cannot create directory: {e}", images.display()))
    })?;
    let settings = |spp: u32, seed: u64| Settings {
        width: a.width,
        height: a.height,
        spp,
        max_depth: a.max_depth,
        threads: a.threads.map(|t| t as usize),
        seed,
        progress: false,
        ..Settings::default()
    };
    let tty = std::io::stderr().is_terminal();

    let reference: Vec<Linear> = match &a.reference_image {
        Some(path) => load_reference(path, a.width, a.height)?,
        None => {
            let (name, spp) = parse_reference(&a.reference)?;
            let model = crate::prepared_model(&name, &[], &scene).map_err(|e| match e {
                Error::Input(m) => Error::Input(format!("--reference: {m}")),
                e => e,
            })?;
            if tty {
                eprintln!("rendering the reference: {name} at {spp} spp, {}×{}", a.width, a.height);
            }
            let mut sink = ImageSink::new();
            let mut s = settings(spp, a.seed ^ sweep::REFERENCE_SEED_MASK);
            s.progress = tty;
            let rep = render::render(&scene, model.as_ref(), &s, &mut sink)?;
            if tty {
                eprintln!("reference done in {:.2} s", rep.render.as_secs_f64());
            }
            save_linear(&sink, &out.join("reference.exr"), Format::Exr)?;
            save_linear(&sink, &out.join("reference.png"), Format::Png)?;
            sink.pixels
        }
    };

    // What varies besides the model: the sample counts, or the antialiasing methods.
    let variants: Vec<(u32, Option<methods::AaMethod>)> = if a.aa.is_empty() {
        a.spp.iter().map(|&spp| (spp, None)).collect()
    } else {
        a.aa.iter().map(|m| (m.spp(), Some(*m))).collect()
    };
    let jobs = a.models.len() as u64 * variants.len() as u64 * u64::from(a.runs);
    let bar = if tty {
        let b = indicatif::ProgressBar::new(jobs);
        let style = indicatif::ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} {msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
        b.set_style(style);
        Some(b)
    } else {
        None
    };
    let say = |line: &str| match &bar {
        Some(b) => b.println(line),
        None => println!("{line}"),
    };
    say(&format!(
        "{:<14} {:>10} {:>4} {:>10} {:>12} {:>11} {:>11}",
        "model",
        if a.aa.is_empty() { "spp" } else { "aa" },
        "run",
        "time (s)",
        "rays",
        "RMSE",
        "relMSE"
    ));
    let mut rows = Vec::new();
    let mut finals: Vec<(String, ImageSink)> = Vec::new();
    let max_spp = a.spp.iter().copied().max().unwrap_or(1);
    for name in &a.models {
        for &(spp, method) in &variants {
            let what = method.map_or(format!("{spp} spp"), |m| m.label());
            for run in 0..a.runs {
                if let Some(b) = &bar {
                    b.set_message(format!("{name} {what} run {run}"));
                }
                let seed = a.seed.wrapping_add(u64::from(run));
                let mut sink = ImageSink::new();
                // A model's preparation (radiosity's solve) is part of its time: it is
                // redone for every render, so each row pays for it.
                let t0 = std::time::Instant::now();
                let model = crate::prepared_model(name, &[], &scene)?;
                let prepare = t0.elapsed();
                let s = match method {
                    Some(m) => m.apply(settings(spp, seed)),
                    None => settings(spp, seed),
                };
                let rep = render::render(&scene, model.as_ref(), &s, &mut sink)?;
                let row = Row {
                    model: name.clone(),
                    spp,
                    aa: method.map(|m| m.label()),
                    run,
                    seed,
                    seconds: (prepare + rep.render).as_secs_f64(),
                    rays: rep.counts.total(),
                    rmse: metrics::rmse(&sink.pixels, &reference),
                    rel_mse: metrics::rel_mse(&sink.pixels, &reference),
                };
                say(&format!(
                    "{:<14} {:>10} {:>4} {:>10.4} {:>12} {:>11.4e} {:>11.4e}",
                    row.model,
                    row.aa.clone().unwrap_or(row.spp.to_string()),
                    row.run,
                    row.seconds,
                    row.rays,
                    row.rmse,
                    row.rel_mse
                ));
                rows.push(row);
                let (stem, last) = match method {
                    Some(m) => (m.stem(), run == 0),
                    None => (spp.to_string(), spp == max_spp && run == 0),
                };
                save_linear(&sink, &images.join(format!("{name}_{stem}_{run}.exr")), Format::Exr)?;
                if last {
                    // Each method's image, or the largest sample count's.
                    let (file, label) = match method {
                        Some(m) => (format!("{name}_{stem}"), format!("{name} {}", m.label())),
                        None => (format!("{name}_{spp}spp"), format!("{name} {max_spp} spp")),
                    };
                    save_linear(&sink, &out.join(format!("{file}.exr")), Format::Exr)?;
                    save_linear(&sink, &out.join(format!("{file}.png")), Format::Png)?;
                    finals.push((label, sink));
                }
                if let Some(b) = &bar {
                    b.inc(1);
                }
            }
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    report(a, out, &rows, &reference, &finals)
}

/// Writes the results of `rows` (measured against `reference`; `finals`: each model's
/// image at the largest sample count, or at each `--aa` method, with its label) into `out`: the CSV, the table, the contact sheet
/// and the plots.
fn report(
    a: &CompareArgs,
    out: &Path,
    rows: &[Row],
    reference: &[Linear],
    finals: &[(String, ImageSink)],
) -> Result<(), Error> {
    let max_spp = a.spp.iter().copied().max().unwrap_or(1);
    write_file(&out.join("results.csv"), csv(rows).as_bytes())?;
    let table = markdown(rows, &a.models, a, max_spp);
    write_file(&out.join("results.md"), table.as_bytes())?;
    print!("{table}");

    let mut columns =
        vec![sheet::Column { label: "reference".to_owned(), image: reference, error: None }];
    for (label, img) in finals {
        columns.push(sheet::Column {
            label: label.clone(),
            image: &img.pixels,
            error: Some(metrics::rel_error_map(&img.pixels, reference)),
        });
    }
    let (buf, w, h) = sheet::contact_sheet(&columns, a.width, a.height);
    save_rgb8(&buf, w, h, &out.join("contact.png"))?;

    let scene =
        a.scene.as_ref().map_or("the default scene".to_owned(), |p| p.display().to_string());
    for (metric, name) in [(Metric::RelMse, "relmse"), (Metric::Rmse, "rmse")] {
        let series = series(rows, &a.models, &a.spp, metric);
        let series =
            if a.aa.is_empty() { series } else { method_series(rows, &a.models, &a.aa, metric) };
        let what = match metric {
            Metric::RelMse => "relMSE",
            Metric::Rmse => "RMSE",
        };
        let title = format!("{what} against render time: {scene}, {}×{}", a.width, a.height);
        let y = format!("{what} (mean over {} run(s); bars: smallest to largest)", a.runs);
        let labels = plot::Labels { title: &title, x: "render time (s)", y: &y };
        let (pw, ph) = (800, 560);
        save_rgb8(
            &plot::png(&series, &labels, pw, ph),
            pw,
            ph,
            &out.join(format!("{name}_vs_time.png")),
        )?;
        write_file(
            &out.join(format!("{name}_vs_time.svg")),
            plot::svg(&series, &labels, pw, ph).as_bytes(),
        )?;
    }
    eprintln!("wrote {}", out.display());
    Ok(())
}

#[derive(Clone, Copy)]
enum Metric {
    RelMse,
    Rmse,
}

fn series(rows: &[Row], models: &[String], spps: &[u32], metric: Metric) -> Vec<plot::Series> {
    models
        .iter()
        .map(|m| plot::Series {
            name: m.clone(),
            points: spps
                .iter()
                .map(|&spp| {
                    let sel: Vec<&Row> =
                        rows.iter().filter(|r| &r.model == m && r.spp == spp).collect();
                    point(&sel, metric)
                })
                .collect(),
        })
        .collect()
}

/// The plot's point of the runs `sel`: their mean time, and the mean, least and largest
/// of their `metric`.
fn point(sel: &[&Row], metric: Metric) -> (f64, f64, f64, f64) {
    let v: Vec<f64> = sel
        .iter()
        .map(|r| match metric {
            Metric::RelMse => r.rel_mse,
            Metric::Rmse => r.rmse,
        })
        .collect();
    let t = mean(&sel.iter().map(|r| r.seconds).collect::<Vec<_>>());
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(0.0, f64::max);
    (t, mean(&v), lo, hi)
}

/// With `--aa`: one series per model and method, of one point (with the runs' bars).
fn method_series(
    rows: &[Row],
    models: &[String],
    aa: &[methods::AaMethod],
    metric: Metric,
) -> Vec<plot::Series> {
    let mut out = Vec::new();
    for m in models {
        for method in aa {
            let label = method.label();
            let sel: Vec<&Row> =
                rows.iter().filter(|r| &r.model == m && r.aa.as_ref() == Some(&label)).collect();
            out.push(plot::Series {
                name: format!("{m} {label}"),
                points: vec![point(&sel, metric)],
            });
        }
    }
    out
}

fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        0.0
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}

fn std_dev(v: &[f64]) -> f64 {
    if v.len() < 2 {
        return 0.0;
    }
    let m = mean(v);
    (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
}

/// `results.csv`: one line per render.
/// With `--aa` the method is a column after the model.
pub fn csv(rows: &[Row]) -> String {
    let methods = rows.iter().any(|r| r.aa.is_some());
    let mut out = String::from(if methods {
        "model,aa,spp,run,seed,seconds,rays,rmse,relmse\n"
    } else {
        "model,spp,run,seed,seconds,rays,rmse,relmse\n"
    });
    for r in rows {
        let aa = match (&r.aa, methods) {
            (Some(m), _) => format!("{m},"),
            (None, true) => ",".to_owned(),
            (None, false) => String::new(),
        };
        let _ = writeln!(
            out,
            "{},{aa}{},{},{},{:.6},{},{:.6e},{:.6e}",
            r.model, r.spp, r.run, r.seed, r.seconds, r.rays, r.rmse, r.rel_mse
        );
    }
    out
}

fn markdown(rows: &[Row], models: &[String], a: &CompareArgs, max_spp: u32) -> String {
    let mut out = String::new();
    let scene =
        a.scene.as_ref().map_or("the default scene".to_owned(), |p| p.display().to_string());
    let reference =
        a.reference_image.as_ref().map_or(a.reference.clone(), |p| p.display().to_string());
    let _ = writeln!(
        out,
        "## rta compare: {scene}, {}×{}, reference {reference}, {} run(s) each\n",
        a.width, a.height, a.runs
    );
    let _ = writeln!(out, "relMSE = mean over pixels and channels of (v − ref)² / (ref + 0.01)²; ± is the standard deviation over runs.\n");
    let by_method = !a.aa.is_empty();
    if by_method {
        let _ = writeln!(
            out,
            "| model | aa | rays/pixel | time (s) | rays | Mrays/s | RMSE | relMSE |"
        );
        let _ = writeln!(out, "|---|---|---:|---:|---:|---:|---:|---:|");
    } else {
        let _ = writeln!(out, "| model | spp | time (s) | rays | Mrays/s | RMSE | relMSE |");
        let _ = writeln!(out, "|---|---:|---:|---:|---:|---:|---:|");
    }
    let pixels = (f64::from(a.width) * f64::from(a.height)).max(1.0);
    for m in models {
        // A row per sample count, or per method.
        let mut keys: Vec<(u32, Option<String>)> =
            rows.iter().filter(|r| &r.model == m).map(|r| (r.spp, r.aa.clone())).collect();
        keys.dedup();
        for (spp, aa) in keys {
            let sel: Vec<&Row> =
                rows.iter().filter(|r| &r.model == m && r.spp == spp && r.aa == aa).collect();
            let t: Vec<f64> = sel.iter().map(|r| r.seconds).collect();
            let rmse: Vec<f64> = sel.iter().map(|r| r.rmse).collect();
            let rel: Vec<f64> = sel.iter().map(|r| r.rel_mse).collect();
            let rays = sel.iter().map(|r| r.rays).sum::<u64>() / sel.len().max(1) as u64;
            let rate = if mean(&t) > 0.0 { rays as f64 / mean(&t) / 1e6 } else { 0.0 };
            let pm = |v: &[f64]| {
                if v.len() > 1 {
                    format!("{:.3e} ± {:.1e}", mean(v), std_dev(v))
                } else {
                    format!("{:.3e}", mean(v))
                }
            };
            let first = match &aa {
                Some(aa) => format!("{aa} | {:.2}", rays as f64 / pixels),
                None => spp.to_string(),
            };
            let _ = writeln!(
                out,
                "| {m} | {first} | {:.4} | {rays} | {rate:.2} | {} | {} |",
                mean(&t),
                pm(&rmse),
                pm(&rel)
            );
        }
    }
    // The plots' series: a model each, or a model and method each.
    let names: Vec<String> = if by_method {
        models.iter().flat_map(|m| a.aa.iter().map(move |x| format!("{m} {}", x.label()))).collect()
    } else {
        models.to_vec()
    };
    let images = if by_method {
        "each model with each method".to_owned()
    } else {
        format!("images at {max_spp} spp")
    };
    let _ = writeln!(out, "\nFiles: `results.csv`; `contact.png` (columns, labelled: reference, {}; top: {images}, bottom: relative error, black 0 → red → yellow → white ≥ 1); `relmse_vs_time.svg`, `rmse_vs_time.svg` and their PNGs (log-log, with a legend; {}: {}).", names.join(", "), if by_method { "points" } else { "lines" }, names.iter().enumerate().map(|(k, m)| format!("{m} {}", plot::PALETTE[k % plot::PALETTE.len()].1)).collect::<Vec<_>>().join(", "));
    out
}

fn parse_reference(s: &str) -> Result<(String, u32), Error> {
    let bad = || {
        Error::Input(format!(
            "--reference: expected MODEL:SPP (like pathtrace:4096), found \"{s}\""
        ))
    };
    let (m, n) = s.split_once(':').ok_or_else(bad)?;
    let spp: u32 = n.parse().map_err(|_| bad())?;
    if m.is_empty() || spp == 0 {
        return Err(bad());
    }
    Ok((m.to_owned(), spp))
}

pub(crate) fn load_reference(path: &Path, w: u32, h: u32) -> Result<Vec<Linear>, Error> {
    let (iw, ih, pixels) = crate::diff::read_linear(path)?;
    if (iw, ih) != (w, h) {
        return Err(Error::Input(format!(
            "{}: expected a {w}×{h} reference image, found {iw}×{ih}",
            path.display()
        )));
    }
    Ok(pixels)
}

fn save_linear(img: &ImageSink, path: &Path, format: Format) -> Result<(), Error> {
    store::save(img, path, format, Encoding::Srgb)
        .map_err(|e| Error::Runtime(format!("{}: cannot write: {e}", path.display())))
}

fn save_rgb8(buf: &[u8], w: u32, h: u32, path: &Path) -> Result<(), Error> {
    let pixels = buf.chunks(3).map(|p| [0, 1, 2].map(|c| f32::from(p[c]) / 255.0)).collect();
    let img = ImageSink::from_pixels(w, h, pixels);
    store::save(&img, path, Format::Png, Encoding::Direct)
        .map_err(|e| Error::Runtime(format!("{}: cannot write: {e}", path.display())))
}

fn write_file(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    store::write_atomic(path, |w| w.write_all(bytes))
        .map_err(|e| Error::Runtime(format!("{}: cannot write: {e}", path.display())))
}
