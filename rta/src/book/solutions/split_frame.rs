//! Chapter 1, exercise ②: splitting a frame. The thesis's loop starts at `X_inicial`,
//! `Y_inicial`: RTA could render a window of the image, which let a slow machine share
//! a picture with others. Render the rows `y0 ≤ j < y1` of an `nx × ny` image through
//! the library ([`Tracer::pixel`]), once for the top half and once for the bottom half
//! — as two processes would — and stitch them: the result is the full render, bit for
//! bit, because each pixel's random numbers depend only on the seed and the pixel.

use rta1::illum::IlluminationModel;
use rta1::scene::Scene;
use rta1::trace::{RayCounts, Tracer};

/// The pixels of rows `rows` of an `nx × ny` image, row by row, as `render` gives them
/// (8 as the depth limit, `render`'s default; seed 0).
pub fn render_rows(
    scene: &Scene,
    model: &dyn IlluminationModel,
    (nx, ny): (u32, u32),
    rows: std::ops::Range<u32>,
    spp: u32,
) -> Vec<[f32; 3]> {
    let tracer = Tracer::new(scene, model, crate::render::Settings::default().max_depth);
    let mut counts = RayCounts::default();
    let mut out = Vec::new();
    for j in rows {
        for i in 0..nx {
            let c = tracer.pixel(
                i,
                j,
                rta1::trace::Frame { width: nx, height: ny, spp, seed: 0 },
                &mut counts,
            );
            out.push([c.x as f32, c.y as f32, c.z as f32]);
        }
    }
    out
}

/// Two halves rendered apart and stitched: the top `split` rows, then the rest.
pub fn stitched(
    scene: &Scene,
    model: &dyn IlluminationModel,
    size: (u32, u32),
    split: u32,
    spp: u32,
) -> Vec<[f32; 3]> {
    let mut top = render_rows(scene, model, size, 0..split, spp);
    top.extend(render_rows(scene, model, size, split..size.1, spp));
    top
}
