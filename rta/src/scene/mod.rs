//! The scene database: loading scene files into an [`rta1::scene::Scene`].
//!
//! - [`rta_file`] — the thesis's `.rta` text format (thesis §4.2).
//! - [`toml_file`] — the TOML scene format (`scenes/README.md`).
//! - [`obj`] and [`gltf`] — mesh files; rendered on their own they are placed by
//!   [`import::frame`] (automatic camera, lamps, floor and sky).
//!
//! A loader never panics on its input: every problem becomes an
//! [`Error::Input`](crate::Error::Input) that names the file, the line, the column and
//! what was expected there.

pub mod gltf;
pub mod import;
pub mod obj;
pub mod rta_file;
pub mod toml_file;

use crate::Error;
use rta1::scene::Scene;
use std::path::Path;
pub use toml_file::{Loaded, RenderSettings};

/// The scene rendered when no file is given: `scenes/default.rta`, built into the binary.
pub const DEFAULT_SCENE: &str = include_str!("../../../scenes/default.rta");

/// The name the default scene goes by in messages.
pub const DEFAULT_SCENE_NAME: &str = "<default scene>";

/// Largest scene file read, in bytes (a scene is numbers; this is far above any real one).
pub const MAX_SCENE_BYTES: u64 = 256 * 1024 * 1024;

/// Loads the scene at `path`, or the default scene when `path` is `None`.
pub fn load(path: Option<&Path>) -> Result<Scene, Error> {
    load_full(path).map(|l| l.scene)
}

/// Loads a scene file of any known format (`.rta`, `.toml`, or a mesh file `.obj`,
/// `.gltf`, `.glb` framed automatically), with what the file says beyond the scene.
pub fn load_full(path: Option<&Path>) -> Result<Loaded, Error> {
    let Some(path) = path else {
        return rta_file::parse(DEFAULT_SCENE_NAME, DEFAULT_SCENE).map(scene_only);
    };
    let name = path.display().to_string();
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("obj" | "gltf" | "glb") => {
            check_size(&name, path)?;
            let imported = load_mesh_file(path)?;
            if imported.parts.iter().all(|p| p.triangles.is_empty()) {
                return Err(Error::Input(format!("{name}: expected a mesh with triangles, found none")));
            }
            return Ok(scene_only(import::frame(imported, true)));
        }
        Some("rta" | "toml") | None => {}
        Some(other) => {
            return Err(Error::Input(format!(
                "{name}: unknown scene format \".{other}\"; known formats: .rta, .toml, .obj, .gltf, .glb"
            )))
        }
    }
    check_size(&name, path)?;
    let bytes = std::fs::read(path).map_err(|e| Error::Input(format!("{name}: cannot read scene: {e}")))?;
    let text = String::from_utf8(bytes)
        .map_err(|e| Error::Input(format!("{name}: expected UTF-8 text, found a byte that is not (at byte {})", e.utf8_error().valid_up_to())))?;
    match ext.as_deref() {
        Some("toml") => toml_file::parse(&name, &text, Some(path.parent().unwrap_or(Path::new(".")))),
        _ => rta_file::parse(&name, &text).map(scene_only),
    }
}

/// Reads a mesh file (`.obj`, `.gltf`, `.glb`) without placing it.
pub fn load_mesh_file(path: &Path) -> Result<import::Imported, Error> {
    let name = path.display().to_string();
    check_size(&name, path)?;
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("obj") => obj::load(path),
        Some("gltf" | "glb") => gltf::load(path),
        _ => Err(Error::Input(format!("{name}: unknown mesh format; known formats: .obj, .gltf, .glb"))),
    }
}

fn scene_only(scene: Scene) -> Loaded {
    let n = scene.objects.len();
    Loaded { scene, object_models: vec![None; n], ..Loaded::default() }
}

fn check_size(name: &str, path: &Path) -> Result<(), Error> {
    let meta = std::fs::metadata(path).map_err(|e| Error::Input(format!("{name}: cannot read scene: {e}")))?;
    if meta.len() > MAX_SCENE_BYTES {
        return Err(Error::Input(format!(
            "{name}: scene file is {} bytes, over the limit of {MAX_SCENE_BYTES} bytes",
            meta.len()
        )));
    }
    Ok(())
}
