//! The scene database: loading scene files into an [`rta1::scene::Scene`].
//!
//! - [`rta_file`] — the thesis's `.rta` text format (thesis §4.2).
//!
//! A loader never panics on its input: every problem becomes an
//! [`Error::Input`](crate::Error::Input) that names the file, the line, the column and
//! what was expected there. [`load_bytes`] is the whole path from bytes to a scene, for
//! callers that have no file (the fuzzers in `fuzz/`).

pub mod rta_file;

use crate::Error;
use rta1::scene::Scene;
use std::path::Path;

/// The scene rendered when no file is given: `scenes/default.rta`, built into the binary.
pub const DEFAULT_SCENE: &str = include_str!("../../../scenes/default.rta");

/// The name the default scene goes by in messages.
pub const DEFAULT_SCENE_NAME: &str = "<default scene>";

/// Largest scene file read by default, in bytes (a scene is numbers; this is far above
/// any real one). `--max-scene-bytes` raises it.
pub const MAX_SCENE_BYTES: u64 = 256 * 1024 * 1024;

/// Most primitives and lamps a scene may declare by default; `--max-objects` raises it.
pub const MAX_OBJECTS: u64 = 1_000_000;

/// Resource limits checked before the work they guard: the file size before reading,
/// every count before its objects are read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Largest scene file, in bytes (`--max-scene-bytes`).
    pub max_bytes: u64,
    /// Most primitives plus lamps (`--max-objects`).
    pub max_objects: u64,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits { max_bytes: MAX_SCENE_BYTES, max_objects: MAX_OBJECTS }
    }
}

/// Loads the scene at `path`, or the default scene when `path` is `None`.
pub fn load(path: Option<&Path>) -> Result<Scene, Error> {
    load_with(path, &Limits::default())
}

/// [`load`] with explicit limits.
pub fn load_with(path: Option<&Path>, limits: &Limits) -> Result<Scene, Error> {
    let Some(path) = path else {
        return rta_file::parse(DEFAULT_SCENE_NAME, DEFAULT_SCENE);
    };
    let name = path.display().to_string();
    let meta = std::fs::metadata(path).map_err(|e| Error::Input(format!("{name}: cannot read scene: {e}")))?;
    if meta.len() > limits.max_bytes {
        return Err(too_big(&name, meta.len(), limits));
    }
    let bytes = std::fs::read(path).map_err(|e| Error::Input(format!("{name}: cannot read scene: {e}")))?;
    load_bytes(&name, &bytes, limits)
}

/// Parses the scene file contents `bytes`; `name` (a path) chooses the format by its
/// extension and is used in messages. Never panics, whatever the bytes.
pub fn load_bytes(name: &str, bytes: &[u8], limits: &Limits) -> Result<Scene, Error> {
    if bytes.len() as u64 > limits.max_bytes {
        return Err(too_big(name, bytes.len() as u64, limits));
    }
    let text = std::str::from_utf8(bytes).map_err(|e| {
        // Point at the first bad byte: line and column of the text before it.
        let good = &bytes[..e.valid_up_to()];
        let line = 1 + good.iter().filter(|&&b| b == b'\n').count();
        let line_start = good.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        let col = 1 + String::from_utf8_lossy(&good[line_start..]).chars().count();
        let bad = bytes.get(e.valid_up_to()).copied().unwrap_or(0);
        Error::Input(format!("{name}:{line}:{col}: expected UTF-8 text, found the byte 0x{bad:02X}"))
    })?;
    match Path::new(name).extension().and_then(|e| e.to_str()) {
        Some("rta") | None => rta_file::parse_limited(name, text, limits.max_objects),
        Some(other) => Err(Error::Input(format!(
            "{name}: unknown scene format \".{other}\"; known formats: .rta"
        ))),
    }
}

fn too_big(name: &str, len: u64, limits: &Limits) -> Error {
    Error::Input(format!(
        "{name}: scene file is {len} bytes, over the limit of {} bytes (raise it with --max-scene-bytes)",
        limits.max_bytes
    ))
}
