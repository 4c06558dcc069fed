//! Chapter 4, exercise ②: the path of one ray — follow the light of one pixel through
//! the renderer (the first exercise of *Physically Based Rendering*). Wrap the thesis
//! model in [`Recorder`], which notes every hit it shades, at which depth, and the
//! light it returned; trace one pixel with [`Tracer::pixel`]. The first record is the
//! camera ray's hit and its light is the pixel's value; a mirror's light is its colour
//! times the light its reflected ray brought back, the next record.
//!
//! [`Tracer::pixel`]: rta1::trace::Tracer::pixel

use rta1::illum::thesis::Thesis;
use rta1::illum::IlluminationModel;
use rta1::scene::material::Surface;
use rta1::scene::SurfaceHit;
use rta1::trace::Context;
use rta1::Rgb;
use std::sync::Mutex;

/// One shaded hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// Depth of the ray that made the hit: 0 for the camera ray.
    pub depth: u32,
    /// The surface type at the hit.
    pub surface: Surface,
    /// Its colour `C`.
    pub colour: Rgb,
    /// The light the model returned.
    pub light: Rgb,
}

/// The thesis model, noting every hit it shades.
#[derive(Debug, Default)]
pub struct Recorder {
    /// The model that shades.
    pub base: Thesis,
    /// The hits, in the order their shading finished (deepest first within a branch).
    pub steps: Mutex<Vec<Step>>,
}

impl IlluminationModel for Recorder {
    fn shade(&self, hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
        let depth = ctx.depth();
        let light = self.base.shade(hit, ctx);
        if let Ok(mut steps) = self.steps.lock() {
            steps.push(Step { depth, surface: hit.surface, colour: hit.colour, light });
        }
        light
    }
}

impl Recorder {
    /// The recorded hits sorted by depth (the camera ray's first).
    pub fn path(&self) -> Vec<Step> {
        let mut steps = self.steps.lock().map(|s| s.clone()).unwrap_or_default();
        steps.sort_by_key(|s| s.depth);
        steps
    }
}
