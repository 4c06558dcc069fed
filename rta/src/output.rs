//! The output path, checked before any work: a render that would take an hour must not
//! find at the end that its file cannot be written. [`probe_dir`] makes sure the file
//! can be created (its directory exists, is a directory and takes a new file) and that
//! the path is not a directory; `-` is the standard output and always passes.
//! [`image_format`] checks the other output flags of `rta render` with it; [`coverage`]
//! and [`metadata`] make what `--alpha` and an EXR's header store.

use crate::Error;
use rta1::scene::Scene;
use rta2::store::Format;
use std::path::Path;

/// Whether `path` means the standard output.
pub fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Checks that a file can be written at `path` (see the module docs): a temporary file
/// of a random name is created beside it, exclusively, and removed again
/// ([`rta2::store::probe_writable`]), so renders started together never collide.
pub fn probe_dir(path: &Path) -> Result<(), Error> {
    if is_stdout(path) {
        return Ok(());
    }
    let shown = path.display();
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if path.is_dir() {
        return Err(Error::Input(format!("{shown}: cannot write the output: it is a directory")));
    }
    match std::fs::metadata(dir) {
        Err(_) => {
            return Err(Error::Input(format!(
                "{shown}: cannot write the output: the directory {} does not exist",
                dir.display()
            )))
        }
        Ok(m) if !m.is_dir() => {
            return Err(Error::Input(format!(
                "{shown}: cannot write the output: {} is not a directory",
                dir.display()
            )))
        }
        Ok(_) => {}
    }
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    rta2::store::probe_writable(dir, &name).map_err(|e| {
        Error::Input(format!(
            "{shown}: cannot write the output in {}: {}",
            dir.display(),
            io_reason(&e)
        ))
    })
}

/// An I/O error's reason without the OS's error number.
pub fn io_reason(e: &std::io::Error) -> String {
    let s = e.to_string();
    match s.find(" (os error") {
        Some(i) => s[..i].to_owned(),
        None => s,
    }
}

/// The image format of `rta render`'s output: `--format`, else the extension; checked
/// with the other output flags and the path ([`probe_dir`]) before any work.
pub fn image_format(args: &crate::cli::RenderArgs) -> Result<Format, Error> {
    let out = &args.output;
    probe_dir(out)?;
    let known =
        || Format::EXTENSIONS.iter().map(|e| format!(".{e}")).collect::<Vec<_>>().join(", ");
    let format = match &args.format {
        Some(f) => Format::from_name(f),
        None if is_stdout(out) => {
            return Err(Error::Input(format!(
                "-o -: standard output has no extension; give the format with --format ({})",
                Format::EXTENSIONS.join(", ")
            )))
        }
        None => Format::from_path(out),
    };
    let format = format.ok_or_else(|| {
        Error::Input(format!(
            "{}: unknown image format; known extensions: {}",
            out.display(),
            known()
        ))
    })?;
    if args.bit_depth == 16 && format != Format::Png {
        return Err(Error::Input(format!(
            "--bit-depth 16: only .png has 16-bit channels ({} is {})",
            out.display(),
            name(format)
        )));
    }
    if args.alpha && !format.has_alpha() {
        return Err(Error::Input(format!(
            "--alpha: {} has no alpha channel (use .png or .exr)",
            name(format)
        )));
    }
    if args.alpha && args.screen != "truecolor" {
        return Err(Error::Input(format!(
            "--alpha: the {} screen stores an indexed image, which has no alpha (use --screen truecolor)",
            args.screen
        )));
    }
    // The registry's displays that draw in the terminal write to standard output.
    let display = args.display.entry.name;
    if is_stdout(out) && matches!(display, "terminal" | "sixel") {
        return Err(Error::Input(format!(
            "-o - and --display {display} both write to standard output; choose one"
        )));
    }
    Ok(format)
}

fn name(f: Format) -> &'static str {
    match f {
        Format::Png => ".png",
        Format::Exr => ".exr",
        Format::Ppm => ".ppm",
        Format::Hdr => ".hdr",
    }
}

/// The alpha of every pixel (`--alpha`): the fraction of an `n × n` grid of rays through
/// the pixel (`n = ⌈√spp⌉`, at most 4) that meet the floor, an object or a lamp's
/// sphere — 0 where only the sky shows, and outside a fisheye's image circle.
pub fn coverage(scene: &Scene, width: u32, height: u32, spp: u32) -> Vec<f32> {
    use rayon::prelude::*;
    let n = (f64::from(spp).sqrt().ceil() as u32).clamp(1, 4);
    let c = &scene.camera;
    (0..height)
        .into_par_iter()
        .flat_map_iter(|j| {
            (0..width).map(move |i| {
                let mut hits = 0u32;
                for k in 0..n * n {
                    let dx = (f64::from(k % n) + 0.5) / f64::from(n);
                    let dy = (f64::from(k / n) + 0.5) / f64::from(n);
                    let (px, py) = (f64::from(i) + dx, f64::from(j) + dy);
                    if !c.covers(px, py, width, height) {
                        continue;
                    }
                    let ray = c.ray(px, py, width, height);
                    let q = rta1::scene::Query { see_lamps: true, ..rta1::scene::Query::new(&ray) };
                    if scene.closest(&q).is_some() {
                        hits += 1;
                    }
                }
                hits as f32 / (n * n) as f32
            })
        })
        .collect()
}

/// The render settings an EXR stores in its header (the attribute `rta:settings`).
pub fn metadata(pairs: &[(&str, String)]) -> Vec<(String, String)> {
    let mut out = vec![("version".to_owned(), env!("CARGO_PKG_VERSION").to_owned())];
    out.extend(pairs.iter().map(|(k, v)| ((*k).to_owned(), v.clone())));
    out
}
