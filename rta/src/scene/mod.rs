//! The scene database: loading scene files into an [`rta1::scene::Scene`].
//!
//! - [`rta_file`] — the thesis's `.rta` text format (thesis §4.2).
//!
//! A loader never panics on its input: every problem becomes an
//! [`Error::Input`](crate::Error::Input) that names the file, the line, the column and
//! what was expected there.

pub mod rta_file;

use crate::Error;
use rta1::scene::Scene;
use std::path::Path;

/// The scene rendered when no file is given: `scenes/default.rta`, built into the binary.
pub const DEFAULT_SCENE: &str = include_str!("../../../scenes/default.rta");

/// The name the default scene goes by in messages.
pub const DEFAULT_SCENE_NAME: &str = "<default scene>";

/// Largest scene file read, in bytes (a scene is numbers; this is far above any real one).
pub const MAX_SCENE_BYTES: u64 = 256 * 1024 * 1024;

/// Loads the scene at `path`, or the default scene when `path` is `None`.
pub fn load(path: Option<&Path>) -> Result<Scene, Error> {
    let Some(path) = path else {
        return rta_file::parse(DEFAULT_SCENE_NAME, DEFAULT_SCENE);
    };
    let name = path.display().to_string();
    let meta = std::fs::metadata(path).map_err(|e| Error::Input(format!("{name}: cannot read scene: {e}")))?;
    if meta.len() > MAX_SCENE_BYTES {
        return Err(Error::Input(format!(
            "{name}: scene file is {} bytes, over the limit of {MAX_SCENE_BYTES} bytes",
            meta.len()
        )));
    }
    let bytes = std::fs::read(path).map_err(|e| Error::Input(format!("{name}: cannot read scene: {e}")))?;
    let text = String::from_utf8(bytes)
        .map_err(|e| Error::Input(format!("{name}: expected UTF-8 text, found a byte that is not (at byte {})", e.utf8_error().valid_up_to())))?;
    match path.extension().and_then(|e| e.to_str()) {
        Some("rta") | None => rta_file::parse(&name, &text),
        Some(other) => Err(Error::Input(format!(
            "{name}: unknown scene format \".{other}\"; known formats: .rta"
        ))),
    }
}
