//! The scene database: loading scene files into an [`rta1::scene::Scene`].
//!
//! - [`rta_file`] — the thesis's `.rta` text format (thesis §4.2).
//! - [`toml_file`] — the TOML scene format (`scenes/README.md`).
//! - [`obj`] and [`gltf`] — mesh files; rendered on their own they are placed by
//!   [`import::frame`] (automatic camera, lamps, floor and sky).
//!
//! A loader never panics on its input: every problem becomes an
//! [`Error::Input`] that names the file, the line, the column and
//! what was expected there. [`load_bytes`] is the whole path from bytes to a scene, for
//! callers that have no file (the fuzzers in `fuzz/`).

pub mod gltf;
pub mod import;
pub mod obj;
pub mod rta_file;
pub mod source;
pub mod toml_file;
pub mod toml_write;

use crate::Error;
use rta1::scene::Scene;
use std::path::Path;
pub use toml_file::{Loaded, RenderSettings};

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
    load_full(path, limits).map(|l| l.scene)
}

/// The name standard input goes by in messages (`-` as the scene).
pub const STDIN_NAME: &str = "<stdin>";

/// Loads a scene file of any known format (`.rta`, `.toml`, or a mesh file `.obj`,
/// `.gltf`, `.glb` framed automatically), with what the file says beyond the scene.
/// `-` reads standard input; a file without an extension (or standard input) is
/// recognised by its content ([`sniff`]).
pub fn load_full(path: Option<&Path>, limits: &Limits) -> Result<Loaded, Error> {
    let Some(path) = path else {
        return rta_file::parse(DEFAULT_SCENE_NAME, DEFAULT_SCENE).map(scene_only);
    };
    if path.as_os_str() == "-" {
        let bytes = read_stdin(limits)?;
        return load_kind(STDIN_NAME, &bytes, sniff(&bytes), limits, Some(Path::new(".")));
    }
    let name = path.display().to_string();
    check_size(&name, path, limits)?;
    let kind = match path.extension() {
        Some(_) => kind_of_name(&name)?,
        None => sniff(&read_head(&name, path)?),
    };
    if let "obj" | "gltf" | "glb" = kind {
        let imported = match kind {
            "obj" => obj::load_limited(path, limits.max_objects)?,
            _ => gltf::load_limited(path, limits.max_objects)?,
        };
        return framed(&name, imported, Some(path));
    }
    let bytes =
        std::fs::read(path).map_err(|e| Error::Input(format!("{name}: cannot read scene: {e}")))?;
    load_kind(&name, &bytes, kind, limits, Some(path.parent().unwrap_or(Path::new("."))))
}

/// The format of a scene from its content, for a file without an extension: `glb` (the
/// binary glTF magic), `gltf` (a JSON object), `toml` (a `[table]` or `key = value`
/// line first), `obj` (a `v`, `f`, `o`, `g`, `vn`, `vt`, `mtllib` or `usemtl`
/// statement first), else `rta` (the thesis's numbers). Comments (`#`) and blank
/// lines are skipped.
pub fn sniff(bytes: &[u8]) -> &'static str {
    if bytes.starts_with(b"glTF") {
        return "glb";
    }
    let text = String::from_utf8_lossy(&bytes[..bytes.len().min(4096)]);
    let first =
        text.lines().map(str::trim).find(|l| !l.is_empty() && !l.starts_with('#')).unwrap_or("");
    let word = first.split_whitespace().next().unwrap_or("");
    if first.starts_with('{') {
        "gltf"
    } else if first.starts_with('[') || first.split_once('=').is_some_and(|(k, _)| is_key(k)) {
        "toml"
    } else if ["v", "vn", "vt", "f", "o", "g", "s", "mtllib", "usemtl"].contains(&word) {
        "obj"
    } else {
        "rta"
    }
}

/// A TOML bare key: letters, digits, `_` and `-` (dotted keys too).
fn is_key(k: &str) -> bool {
    let k = k.trim();
    !k.is_empty() && k.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
}

/// The format named by `name`'s extension; an unknown one is an error, none is `rta`.
fn kind_of_name(name: &str) -> Result<&'static str, Error> {
    let ext = Path::new(name).extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match ext.as_deref() {
        None | Some("rta") => Ok("rta"),
        Some("toml") => Ok("toml"),
        Some("obj") => Ok("obj"),
        Some("gltf") => Ok("gltf"),
        Some("glb") => Ok("glb"),
        Some(other) => Err(unknown_format(name, other)),
    }
}

/// The first bytes of a file, enough to [`sniff`] it.
fn read_head(name: &str, path: &Path) -> Result<Vec<u8>, Error> {
    use std::io::Read;
    let mut head = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(4096).read_to_end(&mut head))
        .map_err(|e| Error::Input(format!("{name}: cannot read scene: {e}")))?;
    Ok(head)
}

/// Standard input, refused beyond `--max-scene-bytes`.
fn read_stdin(limits: &Limits) -> Result<Vec<u8>, Error> {
    use std::io::Read;
    let mut bytes = Vec::new();
    std::io::stdin()
        .lock()
        .take(limits.max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| Error::Input(format!("{STDIN_NAME}: cannot read scene: {e}")))?;
    if bytes.len() as u64 > limits.max_bytes {
        return Err(too_big(STDIN_NAME, bytes.len() as u64, limits));
    }
    Ok(bytes)
}

/// Reads a mesh file (`.obj`, `.gltf`, `.glb`) without placing it.
pub fn load_mesh_file(path: &Path) -> Result<import::Imported, Error> {
    load_mesh_file_with(path, MAX_OBJECTS)
}

/// [`load_mesh_file`], refusing meshes of more than `max_objects` triangles
/// (`--max-objects`).
pub fn load_mesh_file_with(path: &Path, max_objects: u64) -> Result<import::Imported, Error> {
    let name = path.display().to_string();
    check_size(&name, path, &Limits::default())?;
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("obj") => obj::load_limited(path, max_objects),
        Some("gltf" | "glb") => gltf::load_limited(path, max_objects),
        _ => Err(Error::Input(format!(
            "{name}: unknown mesh format; known formats: .obj, .gltf, .glb"
        ))),
    }
}

/// Parses the scene file contents `bytes`; `name` (a path) chooses the format by its
/// extension and is used in messages. Never panics, whatever the bytes.
pub fn load_bytes(name: &str, bytes: &[u8], limits: &Limits) -> Result<Scene, Error> {
    load_bytes_full(name, bytes, limits, None).map(|l| l.scene)
}

/// [`load_bytes`] with what the file says beyond the scene; `dir` is where a TOML
/// scene's relative mesh and image paths start (none: they are errors).
pub fn load_bytes_full(
    name: &str,
    bytes: &[u8],
    limits: &Limits,
    dir: Option<&Path>,
) -> Result<Loaded, Error> {
    if bytes.len() as u64 > limits.max_bytes {
        return Err(too_big(name, bytes.len() as u64, limits));
    }
    let kind = match Path::new(name).extension() {
        Some(_) => kind_of_name(name)?,
        None => sniff(bytes),
    };
    load_kind(name, bytes, kind, limits, dir)
}

/// Parses `bytes` as a scene of format `kind` (see [`sniff`]).
fn load_kind(
    name: &str,
    bytes: &[u8],
    kind: &str,
    limits: &Limits,
    dir: Option<&Path>,
) -> Result<Loaded, Error> {
    // Mesh files, framed on their own (a `.glb` is binary: no UTF-8 check).
    match kind {
        "obj" => {
            return framed(
                name,
                obj::parse_limited(name, bytes, obj::no_materials, limits.max_objects)?,
                None,
            )
        }
        "gltf" | "glb" => {
            return framed(name, gltf::parse_limited(name, bytes, dir, limits.max_objects)?, None)
        }
        _ => {}
    }
    let text = std::str::from_utf8(bytes).map_err(|e| {
        // Point at the first bad byte: line and column of the text before it.
        let good = &bytes[..e.valid_up_to()];
        let line = 1 + good.iter().filter(|&&b| b == b'\n').count();
        let line_start = good.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        let col = 1 + String::from_utf8_lossy(&good[line_start..]).chars().count();
        let bad = bytes.get(e.valid_up_to()).copied().unwrap_or(0);
        Error::Input(format!(
            "{name}:{line}:{col}: expected UTF-8 text, found the byte 0x{bad:02X}"
        ))
    })?;
    if kind == "toml" {
        toml_file::parse_limited(name, text, dir, limits.max_objects)
    } else {
        rta_file::parse_limited(name, text, limits.max_objects).map(scene_only)
    }
}

fn unknown_format(name: &str, ext: &str) -> Error {
    Error::Input(format!(
        "{name}: unknown scene format \".{ext}\"; known formats: .rta, .toml, .obj, .gltf, .glb"
    ))
}

/// A mesh file shown on its own: placed by [`import::frame`], and known by its `file`
/// when there is one; a file without triangles is an error.
fn framed(name: &str, imported: import::Imported, file: Option<&Path>) -> Result<Loaded, Error> {
    if imported.parts.iter().all(|p| p.triangles.is_empty()) {
        return Err(Error::Input(format!("{name}: expected a mesh with triangles, found none")));
    }
    let (translate, scale) = import::frame_placement(&imported, true);
    let mut loaded = scene_only(import::frame(imported, true));
    if let Some(file) = file {
        loaded.source.meshes.push(source::MeshRef {
            file: file.to_path_buf(),
            y_up: true,
            translate,
            rotate: glam::DVec3::ZERO,
            scale: glam::DVec3::splat(scale),
            material: false,
            objects: 0..loaded.scene.objects.len(),
        });
    }
    Ok(loaded)
}

fn scene_only(scene: Scene) -> Loaded {
    let n = scene.objects.len();
    Loaded { scene, object_models: vec![None; n], ..Loaded::default() }
}

fn check_size(name: &str, path: &Path, limits: &Limits) -> Result<(), Error> {
    let meta = std::fs::metadata(path)
        .map_err(|e| Error::Input(format!("{name}: cannot read scene: {e}")))?;
    if meta.len() > limits.max_bytes {
        return Err(too_big(name, meta.len(), limits));
    }
    Ok(())
}

fn too_big(name: &str, len: u64, limits: &Limits) -> Error {
    Error::Input(format!(
        "{name}: scene file is {len} bytes, over the limit of {} bytes (raise it with --max-scene-bytes)",
        limits.max_bytes
    ))
}
