//! The scene database: loading scene files into an [`rta1::scene::Scene`].
//!
//! - [`rta_file`] — the thesis's `.rta` text format (thesis §4.2).
//! - [`toml_file`] — the TOML scene format (`scenes/README.md`); [`animation`] — its
//!   keyframes, evaluated into the scene of one frame.
//! - [`obj`] and [`gltf`] — mesh files; rendered on their own they are placed by
//!   [`import::frame`] (automatic camera, lamps, floor and sky).
//!
//! A loader never panics on its input: every problem becomes an
//! [`Error::Input`] that names the file, the line, the column and
//! what was expected there.
//!
//! The formats are one table, [`FORMATS`] (each entry sits beside its reader), and
//! [`load_source`] is the one way in: a [`Source`] (the default scene, a path, or bytes
//! with a name) and [`Options`] (limits, base directory, allowed directories). Every
//! file a scene refers to is read through [`files::Files`], which confines it to the
//! scene's directory and counts it against the scene-wide limits.

pub mod animation;
pub mod files;
pub mod gltf;
mod image_file;
pub mod import;
pub mod mtl;
pub mod obj;
pub mod references;
pub mod rta_file;
pub mod toml_file;
pub mod toml_write;

use crate::Error;
pub use files::{Files, Inputs, Options};
use rta1::scene::Scene;
use std::path::{Path, PathBuf};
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

/// Largest image (sky, texture) by default, in pixels; `--max-image-pixels` raises it.
pub const MAX_IMAGE_PIXELS: u64 = 64 * 1024 * 1024;

/// Resource limits over the whole scene, checked before the work they guard: file sizes
/// before reading, counts while reading.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Most bytes read over all the scene's files, decoded images included
    /// (`--max-scene-bytes`).
    pub max_bytes: u64,
    /// Most objects, lamps and triangles over all the scene's files (`--max-objects`).
    pub max_objects: u64,
    /// Largest image a scene refers to, in pixels (`--max-image-pixels`).
    pub max_image_pixels: u64,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits {
            max_bytes: MAX_SCENE_BYTES,
            max_objects: MAX_OBJECTS,
            max_image_pixels: MAX_IMAGE_PIXELS,
        }
    }
}

/// Where a scene comes from.
#[derive(Clone, Copy, Debug)]
pub enum Source<'a> {
    /// The embedded default scene.
    Default,
    /// A file; its extension picks the format.
    Path(&'a Path),
    /// Bytes with a name (its extension picks the format; it names them in messages);
    /// references resolve from [`Options::base`], or are errors without one.
    Bytes {
        /// The name, e.g. `scene.toml`.
        name: &'a str,
        /// The contents.
        bytes: &'a [u8],
    },
}

/// What a format's reader gets: the file's name and bytes, its directory (where its
/// references start), and the scene's view of the file system.
pub struct Input<'a> {
    /// The file's name in messages.
    pub name: &'a str,
    /// Its contents.
    pub bytes: &'a [u8],
    /// Its directory, when it has one.
    pub dir: Option<&'a Path>,
    /// Limits, confinement and the record of what was read.
    pub files: &'a Files,
}

impl Input<'_> {
    /// The contents as UTF-8 text; else an error at the first bad byte.
    pub fn text(&self) -> Result<&str, Error> {
        std::str::from_utf8(self.bytes).map_err(|e| {
            // Point at the first bad byte: line and column of the text before it.
            let good = &self.bytes[..e.valid_up_to()];
            let line = 1 + good.iter().filter(|&&b| b == b'\n').count();
            let line_start = good.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
            let col = 1 + String::from_utf8_lossy(&good[line_start..]).chars().count();
            let bad = self.bytes.get(e.valid_up_to()).copied().unwrap_or(0);
            Error::Input(format!(
                "{}:{line}:{col}: expected UTF-8 text, found the byte 0x{bad:02X}",
                self.name
            ))
        })
    }
}

/// How a format is read.
#[derive(Clone, Copy)]
pub enum Reader {
    /// A scene file.
    Scene(fn(&Input<'_>) -> Result<Loaded, Error>),
    /// A mesh file: framed on its own ([`import::frame`]) or placed by a TOML object.
    Mesh(fn(&Input<'_>) -> Result<import::Imported, Error>),
}

/// One scene format: the extensions it goes by and its reader.
#[derive(Clone, Copy)]
pub struct Format {
    /// Lower-case extensions, without the dot; the first is the main one.
    pub extensions: &'static [&'static str],
    /// The reader.
    pub reader: Reader,
    /// A check of the bytes as they are read (counts, line lengths), so a file far
    /// over a limit is refused before it is all in memory.
    pub scan: Option<ScanMaker>,
}

/// Makes a format's [`files::Scan`] for the file named by the first argument.
pub type ScanMaker = fn(&str, &Files) -> Box<dyn files::Scan>;

/// The formats rta reads. A file without an extension is read as `.rta`.
pub const FORMATS: &[&Format] =
    &[&rta_file::FORMAT, &toml_file::FORMAT, &obj::FORMAT, &gltf::FORMAT];

/// The format of the file `name`, by its extension; without one, by its content
/// `bytes` ([`sniff`]; no bytes: `.rta`).
pub fn format_of(name: &str, bytes: Option<&[u8]>) -> Result<&'static Format, Error> {
    let ext = Path::new(name).extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let ext = ext.as_deref().unwrap_or_else(|| bytes.map_or("rta", sniff));
    FORMATS.iter().copied().find(|f| f.extensions.contains(&ext)).ok_or_else(|| {
        let known: Vec<String> =
            FORMATS.iter().flat_map(|f| f.extensions).map(|e| format!(".{e}")).collect();
        Error::Input(format!(
            "{name}: unknown scene format \".{ext}\"; known formats: {}",
            known.join(", ")
        ))
    })
}

/// Loads a scene from `source` under `options`: the one entry point of the scene
/// database. [`Loaded::inputs`] tells what was read.
pub fn load_source(source: Source<'_>, options: &Options) -> Result<Loaded, Error> {
    let (name, bytes, dir, files) = match source {
        Source::Default => {
            let files = Files::new(&Options { base: None, ..options.clone() })?;
            files.hash_bytes(DEFAULT_SCENE.as_bytes());
            let bytes = std::borrow::Cow::Borrowed(DEFAULT_SCENE.as_bytes());
            (DEFAULT_SCENE_NAME.to_owned(), bytes, None, files)
        }
        Source::Path(path) => {
            let name = path.display().to_string();
            let dir = path.parent().unwrap_or(Path::new(".")).to_path_buf();
            let files = Files::new(&Options { base: Some(dir.clone()), ..options.clone() })?;
            let bytes = if path.extension().is_some() {
                let scan = format_of(&name, None)?.scan.map(|s| s(&name, &files));
                files.read_scene(path, scan)?
            } else {
                // Known by its content: read first, then checked as its format.
                let bytes = files.read_scene(path, None)?;
                if let Some(scan) = format_of(&name, Some(&bytes))?.scan {
                    scan(&name, &files).feed(&bytes)?;
                }
                bytes
            };
            (name, std::borrow::Cow::Owned(bytes), Some(dir), files)
        }
        Source::Bytes { name, bytes } => {
            let files = Files::new(options)?;
            files.charge_bytes(name, bytes.len() as u64)?;
            files.hash_bytes(bytes);
            if let Some(scan) = format_of(name, Some(bytes))?.scan {
                scan(name, &files).feed(bytes)?;
            }
            let dir = options.base.clone();
            (name.to_owned(), std::borrow::Cow::Borrowed(bytes), dir, files)
        }
    };
    let input = Input { name: &name, bytes: &bytes, dir: dir.as_deref(), files: &files };
    let mut loaded = match format_of(&name, Some(&bytes))?.reader {
        Reader::Scene(read) => read(&input)?,
        Reader::Mesh(read) => {
            let file = match source {
                Source::Path(p) => Some(p),
                _ => None,
            };
            framed(&name, read(&input)?, file)?
        }
    };
    loaded.inputs = files.into_inputs();
    Ok(loaded)
}

/// Reads the mesh file a scene refers to (`reference`, relative to `dir`): confined,
/// counted, and read by its format's reader. `at` is the reference's location.
pub fn read_mesh(
    files: &Files,
    at: &str,
    dir: &Path,
    reference: &str,
) -> Result<import::Imported, Error> {
    let path = files.resolve(at, "mesh", dir, reference)?;
    let name = path.display().to_string();
    let format = format_of(&name, None)?;
    let Reader::Mesh(read) = format.reader else {
        return Err(Error::Input(format!(
            "{at}: expected a mesh file (.obj, .gltf, .glb), found {}",
            crate::error::quote(reference)
        )));
    };
    let scan = format.scan.map(|s| s(&name, files));
    let bytes = files.read_checked(&name, &path, scan)?;
    let dir = path.parent().map(Path::to_path_buf);
    read(&Input { name: &name, bytes: &bytes, dir: dir.as_deref(), files })
}

/// Loads the scene at `path`, or the default scene when `path` is `None`.
pub fn load(path: Option<&Path>) -> Result<Scene, Error> {
    load_with(path, &Limits::default())
}

/// [`load`] with explicit limits.
pub fn load_with(path: Option<&Path>, limits: &Limits) -> Result<Scene, Error> {
    let source = path.map_or(Source::Default, Source::Path);
    load_source(source, &Options { limits: *limits, ..Options::default() }).map(|l| l.scene)
}

/// The name standard input goes by in messages (`-` as the scene).
pub const STDIN_NAME: &str = "<stdin>";

/// Loads the scene a command line names: none is the default scene, `-` standard input
/// (its references start in the current directory), else the file — with what the
/// file says beyond the scene. A file without an extension (and standard input) is
/// recognised by its content ([`sniff`]).
pub fn load_arg(path: Option<&Path>, options: &Options) -> Result<Loaded, Error> {
    match path {
        None => load_source(Source::Default, options),
        Some(p) if p.as_os_str() == "-" => {
            let bytes = read_stdin(&options.limits)?;
            let options = Options { base: Some(PathBuf::from(".")), ..options.clone() };
            load_source(Source::Bytes { name: STDIN_NAME, bytes: &bytes }, &options)
        }
        Some(p) => load_source(Source::Path(p), options),
    }
}

/// [`load_arg`] under `limits`, with no directory allowed beyond the scene's own.
pub fn load_full(path: Option<&Path>, limits: &Limits) -> Result<Loaded, Error> {
    load_arg(path, &Options { limits: *limits, ..Options::default() })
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

/// Standard input, read up to one byte past `--max-scene-bytes` (the load refuses more,
/// as for any file).
fn read_stdin(limits: &Limits) -> Result<Vec<u8>, Error> {
    use std::io::Read;
    let mut bytes = Vec::new();
    std::io::stdin()
        .lock()
        .take(limits.max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| Error::Input(format!("{STDIN_NAME}: cannot read scene: {e}")))?;
    Ok(bytes)
}

/// Parses the scene file contents `bytes`; `name` (a path) chooses the format by its
/// extension and is used in messages; references are errors. Never panics, whatever
/// the bytes.
pub fn load_bytes(name: &str, bytes: &[u8], limits: &Limits) -> Result<Scene, Error> {
    load_source(Source::Bytes { name, bytes }, &Options { limits: *limits, ..Options::default() })
        .map(|l| l.scene)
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
        loaded.references.meshes.push(references::MeshRef {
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

/// A scene with nothing else from its file.
pub fn scene_only(scene: Scene) -> Loaded {
    let n = scene.objects.len();
    Loaded { scene, object_models: vec![None; n], ..Loaded::default() }
}
