//! The rays a render followed, counted by kind for `--stats`: camera, shadow, reflection,
//! refraction (and the paths and lamp samples of the distributed models).

use std::ops::AddAssign;

/// Rays followed, by kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayCounts {
    /// Rays from the eye through the pixels.
    pub camera: u64,
    /// Rays towards lamps.
    pub shadow: u64,
    /// Mirror rays.
    pub reflection: u64,
    /// Transmitted rays (including the mirror rays that replace them under total
    /// internal reflection).
    pub refraction: u64,
    /// Secondary rays not followed because the depth limit was reached.
    pub depth_limited: u64,
    /// Samples whose value was not finite and was replaced by black.
    pub non_finite: u64,
    /// Secondary rays a model chose not to trace because their path weight fell below
    /// the output's colour resolution (Hall's adaptive depth, thesis §3.6.5).
    pub adaptive_saved: u64,
    /// Rays scattered by sampling a non-specular lobe (a path tracer's diffuse and
    /// glossy bounces: [`RayKind::Scatter`]).
    pub scattered: u64,
    /// Pixels cone-traced (`--aa cone`, [`crate::trace::cone`]).
    pub cone_pixels: u64,
    /// Pixels `--aa cone` left to rays (a primitive cones do not cover exactly).
    pub cone_fallback: u64,
}

impl RayCounts {
    /// All rays traced.
    pub fn total(&self) -> u64 {
        self.camera + self.shadow + self.reflection + self.refraction + self.scattered
    }
}

impl AddAssign for RayCounts {
    fn add_assign(&mut self, o: RayCounts) {
        self.camera += o.camera;
        self.shadow += o.shadow;
        self.reflection += o.reflection;
        self.refraction += o.refraction;
        self.depth_limited += o.depth_limited;
        self.non_finite += o.non_finite;
        self.adaptive_saved += o.adaptive_saved;
        self.scattered += o.scattered;
        self.cone_pixels += o.cone_pixels;
        self.cone_fallback += o.cone_fallback;
    }
}

/// The kind of a secondary ray, for counting.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RayKind {
    /// A mirror ray.
    Reflection,
    /// A transmitted ray.
    Refraction,
    /// A ray scattered by sampling a diffuse or glossy lobe (distributed ray tracing).
    Scatter,
}
