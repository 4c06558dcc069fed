//! `rta export`: a scene written for another renderer, to cross-check rta against it.
//!
//! - [`mitsuba`] — Mitsuba 3 XML (`rta export --to mitsuba SCENE -o twin.xml`).

pub mod mitsuba;

use crate::Error;
use std::path::{Path, PathBuf};

/// Flags of `rta export`.
#[derive(clap::Args, Debug, Clone)]
pub struct ExportArgs {
    /// The scene file (.rta). Without one, the embedded default scene.
    pub scene: Option<PathBuf>,

    /// Target renderer: mitsuba.
    #[arg(long)]
    pub to: String,

    /// Output file; side files (environment map, meshes) are written beside it.
    #[arg(short, long)]
    pub output: PathBuf,

    /// Image width of the exported camera's film.
    #[arg(long, default_value_t = 640, value_parser = clap::value_parser!(u32).range(1..=32768))]
    pub width: u32,

    /// Image height of the exported camera's film.
    #[arg(long, default_value_t = 480, value_parser = clap::value_parser!(u32).range(1..=32768))]
    pub height: u32,

    /// Samples per pixel of the exported sampler.
    #[arg(long, default_value_t = 64, value_parser = clap::value_parser!(u32).range(1..=1 << 20))]
    pub spp: u32,
}

/// The export targets, for the error message.
pub const TARGETS: &[&str] = &["mitsuba"];

/// Runs `rta export`.
pub fn run(a: &ExportArgs) -> Result<(), Error> {
    let scene = crate::scene::load(a.scene.as_deref())?;
    match a.to.as_str() {
        "mitsuba" => {
            let stem = a.output.file_stem().and_then(|s| s.to_str()).unwrap_or("twin").to_owned();
            let twin = mitsuba::write(&scene, &mitsuba::Options { width: a.width, height: a.height, spp: a.spp, stem });
            write(&a.output, twin.xml.as_bytes())?;
            let dir = a.output.parent().unwrap_or(Path::new("."));
            for (name, bytes) in &twin.files {
                write(&dir.join(name), bytes)?;
            }
            for w in &twin.warnings {
                eprintln!("rta: warning: {w}");
            }
            Ok(())
        }
        other => Err(Error::Input(format!("--to: unknown export target \"{other}\"; known targets: {}", TARGETS.join(", ")))),
    }
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    rta2::store::write_atomic(path, |w| w.write_all(bytes)).map_err(|e| Error::Runtime(format!("{}: cannot write: {e}", path.display())))
}
