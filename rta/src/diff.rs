//! `rta diff A B`: how far image A is from image B (the reference), as pbrt's
//! `imgtool diff` says it.
//!
//! ```text
//! RMSE, relMSE    compare::metrics (the numbers rta compare reports)
//! PSNR = 10 · log10(1 / MSE) dB     (MSE = RMSE², peak 1 in linear values)
//! FLIP            NVIDIA's perceptual difference (LDR, on the sRGB images), by the
//!                 python module flip_evaluator when it can be imported
//! ```
//!
//! `.exr` and `.hdr` are read as linear values, `.png` and `.ppm` as sRGB (decoded).
//! `--heatmap` writes the per-pixel relative error (compare's error map scale);
//! `--threshold T` makes the exit code 1 when the `--metric` is above `T`.

use crate::compare::{metrics, sheet};
use crate::Error;
use rta2::image::{Encoding, ImageSink};
use rta2::store::{self, Format};
use rta2::Linear;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Flags of `rta diff`.
#[derive(clap::Args, Debug, Clone)]
pub struct DiffArgs {
    /// The image to measure.
    pub a: PathBuf,
    /// The reference image, of the same size.
    pub b: PathBuf,
    /// Write the per-pixel relative error map to this PNG (black → red → yellow → white
    /// for 0 → 1).
    #[arg(long, value_name = "OUT.png")]
    pub heatmap: Option<PathBuf>,
    /// Exit with code 1 when the --metric is above this value.
    #[arg(long)]
    pub threshold: Option<f64>,
    /// The metric --threshold applies to.
    #[arg(long, value_enum, default_value_t = DiffMetric::Relmse)]
    pub metric: DiffMetric,
}

/// `--metric` values.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum DiffMetric {
    /// Root mean squared error.
    Rmse,
    /// Relative mean squared error.
    Relmse,
    /// FLIP (needs the python module flip_evaluator).
    Flip,
}

/// Reads an image as linear RGB with its size: `.exr`/`.hdr` as they are, others sRGB.
pub fn read_linear(path: &Path) -> Result<(u32, u32, Vec<Linear>), Error> {
    let img = image::open(path)
        .map_err(|e| Error::Input(format!("{}: cannot read the image: {e}", path.display())))?;
    let linear = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("exr") || e.eq_ignore_ascii_case("hdr"));
    let pixels = if linear {
        img.to_rgb32f().pixels().map(|p| p.0).collect()
    } else {
        img.to_rgb8().pixels().map(|p| p.0.map(|c| Encoding::Srgb.decode(c))).collect()
    };
    Ok((img.width(), img.height(), pixels))
}

/// The numbers `rta diff` prints.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Numbers {
    /// Root mean squared error.
    pub rmse: f64,
    /// Relative mean squared error.
    pub rel_mse: f64,
    /// Peak signal-to-noise ratio, dB (infinite for equal images).
    pub psnr: f64,
    /// FLIP, when flip_evaluator could be run.
    pub flip: Option<f64>,
}

/// Runs `rta diff`, printing the numbers to `out`.
pub fn run(a: &DiffArgs, out: &mut dyn std::io::Write) -> Result<(), Error> {
    if let Some(h) = &a.heatmap {
        crate::output::probe_dir(h)?;
    }
    let (w, h, va) = read_linear(&a.a)?;
    let (wb, hb, vb) = read_linear(&a.b)?;
    if (w, h) != (wb, hb) {
        return Err(Error::Input(format!(
            "{} is {w}×{h} but {} is {wb}×{hb}: expected images of the same size",
            a.a.display(),
            a.b.display()
        )));
    }
    let rmse = metrics::rmse(&va, &vb);
    let flip = flip(&va, &vb, w, h);
    let n = Numbers {
        rmse,
        rel_mse: metrics::rel_mse(&va, &vb),
        psnr: 10.0 * (1.0 / (rmse * rmse)).log10(),
        flip: flip.as_ref().ok().copied(),
    };
    let mut text = String::new();
    let _ = writeln!(text, "RMSE    {}", n.rmse);
    let _ = writeln!(text, "relMSE  {}", n.rel_mse);
    let _ = writeln!(text, "PSNR    {:.3} dB", n.psnr);
    match &flip {
        Ok(f) => {
            let _ = writeln!(text, "FLIP    {f}");
        }
        Err(why) => {
            let _ = writeln!(text, "FLIP    not computed: {why}");
        }
    }
    out.write_all(text.as_bytes())
        .map_err(|e| Error::Runtime(format!("cannot write to standard output: {e}")))?;
    if let Some(path) = &a.heatmap {
        let map = metrics::rel_error_map(&va, &vb);
        let pixels = map.iter().map(|e| sheet::heat(*e).map(|c| f32::from(c) / 255.0)).collect();
        let img = ImageSink::from_pixels(w, h, pixels);
        store::save(&img, path, Format::Png, Encoding::Direct)
            .map_err(|e| Error::Runtime(format!("{}: cannot write: {e}", path.display())))?;
    }
    if let Some(t) = a.threshold {
        let (name, value) = match a.metric {
            DiffMetric::Rmse => ("RMSE", n.rmse),
            DiffMetric::Relmse => ("relMSE", n.rel_mse),
            DiffMetric::Flip => match n.flip {
                Some(f) => ("FLIP", f),
                None => {
                    return Err(Error::Input(format!(
                        "--metric flip: {}",
                        flip.err().unwrap_or_default()
                    )))
                }
            },
        };
        if !(value <= t) {
            return Err(Error::Runtime(format!("{name} {value} is above the threshold {t}")));
        }
    }
    Ok(())
}

/// LDR-FLIP of `a` against `b` by the python module `flip_evaluator`, or why not.
fn flip(a: &[Linear], b: &[Linear], w: u32, h: u32) -> Result<f64, String> {
    const SCRIPT: &str = "import sys, numpy as np, flip_evaluator as flip\n\
        w, h = int(sys.argv[3]), int(sys.argv[4])\n\
        a = np.fromfile(sys.argv[1], dtype=np.float32).reshape(h, w, 3)\n\
        b = np.fromfile(sys.argv[2], dtype=np.float32).reshape(h, w, 3)\n\
        print(flip.evaluate(b, a, 'LDR', applyMagma=False)[1])\n";
    let probe = std::process::Command::new("python3")
        .args(["-c", "import numpy, flip_evaluator"])
        .stderr(std::process::Stdio::null())
        .status();
    if !probe.is_ok_and(|s| s.success()) {
        return Err(
            "the python module flip_evaluator is not importable (pip install flip-evaluator numpy)"
                .to_owned(),
        );
    }
    // The images go to the script through temporary files of random names, created
    // exclusively (a planted symlink is never followed) and removed when dropped.
    let mut files = Vec::new();
    for img in [a, b] {
        let bytes: Vec<u8> = img
            .iter()
            .flat_map(|p| p.map(|v| Encoding::Srgb.encode_exact(v) as f32 / 255.0))
            .flat_map(f32::to_le_bytes)
            .collect();
        let mut file = tempfile::Builder::new()
            .prefix("rta-diff-")
            .suffix(".f32")
            .tempfile()
            .map_err(|e| format!("cannot make a temporary file: {e}"))?;
        std::io::Write::write_all(&mut file, &bytes)
            .map_err(|e| format!("cannot write {}: {e}", file.path().display()))?;
        files.push(file);
    }
    let o = std::process::Command::new("python3")
        .arg("-c")
        .arg(SCRIPT)
        .args(files.iter().map(|f| f.path()))
        .args([w.to_string(), h.to_string()])
        .output()
        .map_err(|e| format!("cannot run python3: {e}"))?;
    let text = String::from_utf8_lossy(&o.stdout);
    text.trim().parse::<f64>().map_err(|_| {
        format!("flip_evaluator failed: {}", String::from_utf8_lossy(&o.stderr).trim())
    })
}
