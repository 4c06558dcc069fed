//! Entry points that take raw bytes and never panic, for the fuzzers in `fuzz/` (and
//! for anyone embedding rta who gets scenes from elsewhere).
//!
//! Each returns a `Result`; a panic anywhere below them is a bug. The limits are small
//! so that one input renders in well under a millisecond.

use crate::scene::{self, Limits};
use crate::Error;
use rta2::image::ImageSink;

/// Limits for fuzzed scenes: 64 KiB, 32 primitives and lamps.
pub const FUZZ_LIMITS: Limits =
    Limits { max_bytes: 64 * 1024, max_objects: 32, max_image_pixels: 64 * 64 };

/// Parses `bytes` as the scene file `name` (its extension picks the format).
pub fn parse_scene(name: &str, bytes: &[u8]) -> Result<rta1::scene::Scene, Error> {
    scene::load_bytes(name, bytes, &FUZZ_LIMITS)
}

/// Reads `bytes` as an MTL library (`fuzz.mtl`).
pub fn parse_mtl(bytes: &[u8]) -> Result<scene::mtl::Library, Error> {
    scene::mtl::parse("fuzz.mtl", bytes)
}

/// Splits `bytes` at its first NUL into an OBJ file (`fuzz.obj`) and the MTL library
/// every `mtllib` of it names (`fuzz.mtl`), and reads both, then frames the mesh as
/// `rta render fuzz.obj` would.
pub fn parse_obj_with_mtl(bytes: &[u8]) -> Result<rta1::scene::Scene, Error> {
    let cut = bytes.iter().position(|&b| b == 0).unwrap_or(bytes.len());
    let (obj, mtl) = (&bytes[..cut], bytes.get(cut + 1..).unwrap_or_default());
    let files = scene::Files::new(&scene::Options { limits: FUZZ_LIMITS, ..Default::default() })?;
    let imported = scene::obj::parse_with_mtl("fuzz.obj", obj, "fuzz.mtl", mtl, &files)?;
    Ok(scene::import::frame(imported, true))
}

/// Parses `bytes` as the scene file `name` and renders it at 8 × 6 pixels, 2 samples per
/// pixel, depth 8, on one thread, with every registered illumination model. Returns the
/// images; their pixels must all be finite (the fuzz target checks).
pub fn load_and_render(name: &str, bytes: &[u8]) -> Result<Vec<ImageSink>, Error> {
    let scene = parse_scene(name, bytes)?;
    let settings = crate::render::Settings {
        width: 8,
        height: 6,
        spp: 2,
        max_depth: 8,
        threads: Some(1),
        ..crate::render::Settings::default()
    };
    let mut images = Vec::new();
    for model in rta1::illum::names() {
        let model = rta1::illum::create(model).map_err(|e| Error::Input(e.to_string()))?;
        let mut sink = ImageSink::new();
        crate::render::render(&scene, model.as_ref(), &settings, &mut sink)?;
        images.push(sink);
    }
    Ok(images)
}
