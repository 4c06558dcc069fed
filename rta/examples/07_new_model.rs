//! A new illumination model written outside `rta1`: cel (toon) shading.
//!
//! ```text
//! I = C · band(Σn Sn (N·Ln) In / |LPn|²)      band(x) = ⌊x · bands⌋ / bands, at least ambient
//! I = 0                                        where N·V < outline (the silhouette)
//! ```
//!
//! The model implements [`IlluminationModel`] — one method — and uses only what the
//! tracer's [`Context`] offers (the lamps that light the point, the scene's ambient
//! light). It is handed to the render loop directly; nothing in `rta1` changes.
//!
//! Run it with `cargo run --release --example 07_new_model [OUTPUT.png]` (default
//! `target/book/07_new_model.png`); `cargo test`
//! builds it and runs [`render_cel`] (tests/models.rs).

use rta::render::{render, Report, Settings};
use rta1::illum::terms::lamp_light;
use rta1::illum::IlluminationModel;
use rta1::scene::SurfaceHit;
use rta1::trace::Context;
use rta1::Rgb;
use rta2::image::ImageSink;

/// Cel shading: light quantised into a few flat bands, and black outlines.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cel {
    /// Number of light bands (default 3).
    pub bands: f64,
    /// Silhouette threshold on `N·V` (default 0.25).
    pub outline: f64,
}

impl Default for Cel {
    fn default() -> Cel {
        Cel { bands: 3.0, outline: 0.25 }
    }
}

impl IlluminationModel for Cel {
    fn shade(&self, hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
        let n = hit.facing_normal();
        if n.dot(-hit.incident) < self.outline && hit.id != rta1::scene::HitId::Floor {
            return Rgb::ZERO;
        }
        let mut light = 0.0;
        ctx.for_each_lamp(hit, |l| light += n.dot(l.dir).max(0.0) * lamp_light(&l).max_element());
        let ambient = ctx.scene().ambient.max_element();
        let band = ((light.min(1.0) * self.bands).floor() / self.bands).max(ambient);
        hit.colour * band
    }

    fn parameters(&self) -> String {
        format!("bands = {}, outline = {}", self.bands, self.outline)
    }
}

/// Renders the default scene with [`Cel`] at `width × height` into memory.
pub fn render_cel(width: u32, height: u32) -> Result<(ImageSink, Report), rta::Error> {
    let scene = rta::scene::load(None)?;
    let settings = Settings { width, height, ..Settings::default() };
    rta::walkthrough::render_to_png(&scene, &Cel::default(), &settings, None)
}

/// Renders the default scene with the cel model to the file named by the first
/// argument (default `target/book/07_new_model.png`).
#[allow(dead_code)] // tests/models.rs includes this file and calls `render_cel` only.
fn main() -> Result<(), rta::Error> {
    let out = std::env::args()
        .nth(1)
        .map_or_else(|| rta::walkthrough::book_dir().join("07_new_model.png"), Into::into);
    rta::walkthrough::make_parent(&out)?;
    let scene = rta::scene::load(None)?;
    let settings = Settings { width: 640, height: 480, ..Settings::default() };
    let mut sink = rta2::store::FileSink::new(
        out.clone(),
        rta2::store::Format::Png,
        rta2::image::Encoding::Srgb,
    );
    let report = render(&scene, &Cel::default(), &settings, &mut sink)?;
    println!("{}: {} rays", out.display(), report.counts.total());
    Ok(())
}
