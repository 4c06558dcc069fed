//! Chapter 0, exercise ①: how many camera rays a 40 × 30 render with 4 samples per
//! pixel traces, and a bound on its shadow rays.
//!
//! Every sample is one camera ray: 40 · 30 · 4 = 4800. A shadow ray is cast from a hit
//! towards a lamp on the lit side of the surface, so each ray that hits something (a
//! camera ray, or a mirror or glass ray) casts at most one per lamp: with the default
//! scene's two lamps, `shadow ≤ 2 · (camera + reflection + refraction)`.

use crate::render::{render, Settings};
use crate::Error;
use rta1::trace::RayCounts;
use rta2::image::ImageSink;

/// The counts of a `width × height` render of the default scene with `spp` samples.
pub fn counts(width: u32, height: u32, spp: u32) -> Result<RayCounts, Error> {
    let scene = crate::scene::load(None)?;
    let model = rta1::illum::thesis::Thesis::default();
    let settings = Settings { width, height, spp, ..Settings::default() };
    Ok(render(&scene, &model, &settings, &mut ImageSink::new())?.counts)
}

/// The prediction: `(camera rays, bound on shadow rays given the other counts)`.
pub fn predicted(width: u32, height: u32, spp: u32, lamps: u64, c: &RayCounts) -> (u64, u64) {
    let camera = u64::from(width) * u64::from(height) * u64::from(spp);
    (camera, lamps * (c.camera + c.reflection + c.refraction))
}
