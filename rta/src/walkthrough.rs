//! What the walkthrough's image programs (`rta/examples/02`–`05`) share, so that each
//! of them is its scene, its settings and its model, and nothing else: rendering into
//! memory and to a PNG, and the command line `[OUT.png] [WIDTH HEIGHT]`. What the
//! programs write goes to `target/book/` unless a path is given, never into the
//! repository's own directories.

use crate::render::{render, Report, Settings};
use crate::Error;
use rta1::illum::IlluminationModel;
use rta1::scene::Scene;
use rta2::image::{Encoding, ImageSink};
use rta2::store::{save, Format};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Where the walkthrough's programs write by default: `target/book/` of the workspace.
pub fn book_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join("target").join("book")
}

/// Creates the directory that holds `path`, so that a program's output can be written.
pub fn make_parent(path: &Path) -> Result<(), Error> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => std::fs::create_dir_all(dir)
            .map_err(|e| Error::Runtime(format!("{}: {e}", dir.display()))),
        _ => Ok(()),
    }
}

/// Renders `scene` with `model` into memory, and to the sRGB PNG `out` when given
/// (written atomically, like `rta render`).
pub fn render_to_png(
    scene: &Scene,
    model: &dyn IlluminationModel,
    settings: &Settings,
    out: Option<&Path>,
) -> Result<(ImageSink, Report), Error> {
    let mut image = ImageSink::new();
    let report = render(scene, model, settings, &mut image)?;
    if let Some(path) = out {
        make_parent(path)?;
        save(&image, path, Format::Png, Encoding::Srgb)
            .map_err(|e| Error::Runtime(format!("{}: {e}", path.display())))?;
    }
    Ok((image, report))
}

/// The `main` of example `name`: reads `[OUT.png] [WIDTH HEIGHT]` (default
/// `target/book/NAME.png`, 480 × 360), calls `run(out, width, height)`, and prints `wrote OUT (W×H): ` and what
/// `describe` says of the report, or the error with the exit code `rta` would give.
pub fn example_main(
    name: &str,
    run: impl FnOnce(Option<&Path>, u32, u32) -> Result<(ImageSink, Report), Error>,
    describe: impl FnOnce(&Report) -> String,
) -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let out = args
        .iter()
        .find(|a| a.parse::<u32>().is_err())
        .map_or_else(|| book_dir().join(format!("{name}.png")), PathBuf::from);
    let n: Vec<u32> = args.iter().filter_map(|a| a.parse().ok()).collect();
    let (w, h) = if let [w, h, ..] = n[..] { (w.max(1), h.max(1)) } else { (480, 360) };
    match run(Some(&out), w, h) {
        Ok((_, report)) => {
            println!("wrote {} ({w}×{h}): {}", out.display(), describe(&report));
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("{name}: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
