//! Lights beyond the thesis's lamps: quad and disc area lights, spot lights, and the
//! surfaces a material's `emission` makes glow.
//!
//! [`Light`] is the one list of kinds; each kind's geometry and sampling live in its own
//! file and answer the [`Emitter`] trait. A scene lists the lights its file declares in
//! [`Scene::lights`]; [`collect`] adds, for the renderer, one light per emissive sphere.
//!
//! ## Units: what intensity 1 means
//!
//! Every light gives the same number to every model, in the thesis's unit: a lamp of
//! intensity `I` lights a white Lambertian surface facing it at distance `d` to the
//! radiance `I/d²` (its irradiance is `π I/d²`).
//!
//! | kind | parameter | meaning |
//! |---|---|---|
//! | point lamp, spot | `intensity` I | radiant intensity `π I` (a spot: inside its inner cone; zero outside its outer cone) |
//! | sphere lamp | `intensity` I, radius r | radiance `I/r²` on its surface (`pathtrace`) |
//! | quad, disc | `radiance` L | emitted radiance L on the front side (`edge1 × edge2` for a quad, `normal` for a disc); the back is black |
//! | `emission` of a material | L | emitted radiance L, leaving the outside of the surface (the side its normal points to) |
//!
//! ## What each model does with them
//!
//! - The tracer adds a surface's emission to whatever the model computes for the light
//!   leaving it, so under every model an emissive surface glows, and a camera or mirror
//!   ray that meets a quad or disc light sees its radiance (its back: black).
//! - `pathtrace` samples every [`Light`] at each vertex (next-event estimation) and
//!   weights that against the BSDF sampling of the same light by the power heuristic,
//!   as it does for sphere lamps. Emissive surfaces other than spheres (meshes, planes,
//!   ellipsoids, cylinders) are not sampled: their light arrives along the paths that
//!   hit them (unbiased, noisier).
//! - The models that sample lamps ([`crate::trace::Context::for_each_lamp`]) see each
//!   light as one more lamp: a quad, disc or emissive sphere as a lamp at its centre of
//!   intensity `L A cos θe/π` (quad, disc; A the area, θe the angle from its normal) or
//!   `L r²` (sphere) — exact far away; the distributed ones
//!   ([`crate::trace::Context::for_each_lamp_area`]) draw a point on it per shadow
//!   ray, which makes the mean over samples the exact direct light and gives soft
//!   shadows. Emissive surfaces of other shapes only glow.
//!
//! Area lights and spots do not block shadow rays towards other lights (as lamp spheres
//! do not); an emissive object blocks like any object.

pub mod disc;
pub mod quad;
pub mod sphere;
pub mod spot;

use crate::illum::pathtrace::power_heuristic;
use crate::ray::Ray;
use crate::scene::{HitId, Primitive, Scene, SurfaceHit};
use crate::trace::Context;
use crate::Rgb;
use glam::DVec3;

pub use disc::Disc;
pub use quad::Quad;
pub use sphere::EmissiveSphere;
pub use spot::Spot;

/// The light kinds. A new kind is one variant here and one file answering [`Emitter`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Light {
    /// A parallelogram area light, emitting on one side.
    Quad(Quad),
    /// A disc area light, emitting on one side.
    Disc(Disc),
    /// A point light with a cone.
    Spot(Spot),
    /// An emissive sphere object (made by [`collect`], not by scene files: the object
    /// itself is what rays meet).
    Sphere(EmissiveSphere),
}

impl Light {
    /// The kind's name, as scene files spell it.
    pub fn kind(&self) -> &'static str {
        match self {
            Light::Quad(_) => "quad",
            Light::Disc(_) => "disc",
            Light::Spot(_) => "spot",
            Light::Sphere(_) => "emissive sphere",
        }
    }

    /// The kind's sampling and geometry.
    pub fn emitter(&self) -> &dyn Emitter {
        match self {
            Light::Quad(q) => q,
            Light::Disc(d) => d,
            Light::Spot(s) => s,
            Light::Sphere(s) => s,
        }
    }
}

/// Light arriving at a point from one point of a light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Incident {
    /// Unit direction from the lit point towards the light.
    pub dir: DVec3,
    /// How far a shadow ray must get unblocked: the distance to the point on the
    /// light, shortened by one part in 10⁶ so that an emissive object is not its own
    /// blocker.
    pub dist: f64,
    /// The estimate of the light arriving, such that `f · |cos θi| · value` is the
    /// reflected radiance (for an area light `Le / pdf`; for a point light `π I/d²`).
    pub value: Rgb,
    /// The solid-angle density with which `dir` was drawn; 0 for a point light (no
    /// other strategy can find it).
    pub pdf: f64,
}

impl Incident {
    /// The thesis lamp that gives the same light: intensity `value · d²/π` at squared
    /// distance `d²`.
    pub fn as_lamp(&self) -> (Rgb, f64) {
        let d = self.dist / SHORTEN;
        (self.value * (d * d / std::f64::consts::PI), d * d)
    }
}

/// The factor by which [`Incident::dist`] is shortened.
pub(crate) const SHORTEN: f64 = 1.0 - 1e-6;

/// What a light can answer. Only [`sample`](Emitter::sample) is required; a light with
/// a surface also says where rays meet it and what they see there.
pub trait Emitter {
    /// Light arriving at `p` from the point of the light chosen by `u` ∈ [0, 1)²;
    /// `None` when none arrives (the back of an area light, outside a spot's cone).
    fn sample(&self, p: DVec3, u: (f64, f64)) -> Option<Incident>;

    /// The light arriving at `p` as from one point at the light's centre, for models
    /// that treat lights as lamps.
    fn at_centre(&self, p: DVec3) -> Option<Incident> {
        self.sample(p, (0.5, 0.5))
    }

    /// The solid-angle density with which [`sample`](Emitter::sample) at `p` draws the
    /// direction towards the point `q` of the light; 0 when it cannot.
    fn pdf(&self, _p: DVec3, _q: DVec3) -> f64 {
        0.0
    }

    /// The distance along `ray` to the light's surface, if it meets it before `t_max`.
    fn intersect(&self, _ray: &Ray, _t_max: f64) -> Option<f64> {
        None
    }

    /// The unit normal of the light's surface at `q` (its emitting side).
    fn normal(&self, _q: DVec3) -> DVec3 {
        DVec3::ZERO
    }

    /// The radiance leaving the point `q` of the surface along `-dir` (seen by a ray
    /// of unit direction `dir`).
    fn radiance(&self, _q: DVec3, _dir: DVec3) -> Rgb {
        Rgb::ZERO
    }
}

/// The lights a render samples: the scene's own, then one per emissive sphere object.
pub fn collect(scene: &Scene) -> Vec<Light> {
    let mut lights = scene.lights.clone();
    for (n, o) in scene.objects.iter().enumerate() {
        let Some(radiance) = o.material.params.emission else { continue };
        if let (Primitive::Sphere(sphere), true) = (&o.shape, radiance.max_element() > 0.0) {
            lights.push(Light::Sphere(EmissiveSphere {
                sphere: *sphere,
                radiance,
                object: n as u32,
            }));
        }
    }
    lights
}

/// The radiance a surface emits towards the ray that hit it: its material's emission
/// (the hit carries it; the floor, lamps and lights have none), from the outside of the
/// surface only.
pub fn emission(hit: &SurfaceHit) -> Rgb {
    match hit.params.emission {
        Some(e) if hit.normal.dot(hit.incident) < 0.0 => e,
        _ => Rgb::ZERO,
    }
}

/// The light in `lights` that samples the emissive object `object`, if any.
pub fn of_object(lights: &[Light], object: u32) -> Option<&Light> {
    lights.iter().find(|l| matches!(l, Light::Sphere(s) if s.object == object))
}

/// Next-event estimation over [`Context::lights`] for a path tracer at `hit`: one
/// sample per light, `f · |cos θi| · value`, weighted against BSDF sampling by the
/// power heuristic (point lights: weight 1). `eval(ωi)` gives the BSDF value and the
/// density with which the BSDF samples `ωi`; `n` is the normal for `cos θi`.
pub fn direct(
    hit: &SurfaceHit,
    n: DVec3,
    eval: impl Fn(DVec3) -> (Rgb, f64),
    ctx: &mut Context<'_>,
) -> Rgb {
    let mut l = Rgb::ZERO;
    for k in 0..ctx.lights().len() {
        let light = ctx.lights()[k];
        let u = ctx.sample_2d();
        let Some(s) = light.emitter().sample(hit.point, u) else { continue };
        let (f, pdf_b) = eval(s.dir);
        if f == Rgb::ZERO || !ctx.unoccluded(hit, s.dir, s.dist) {
            continue;
        }
        let w = if s.pdf > 0.0 { power_heuristic(s.pdf, pdf_b) } else { 1.0 };
        l += f * s.dir.dot(n).abs() * s.value * w;
    }
    l
}

/// The light a path brings back when the ray `ray`, drawn by BSDF sampling with
/// density `pdf` (`delta`: from a delta lobe), meets the surface of
/// light `n` of [`Scene::lights`] at distance `t`: its radiance, weighted against
/// [`direct`]'s sampling of it by the power heuristic.
pub fn reached(ctx: &Context<'_>, n: usize, ray: &Ray, t: f64, pdf: f64, delta: bool) -> Rgb {
    let Some(light) = ctx.lights().get(n) else { return Rgb::ZERO };
    let q = ray.at(t);
    let le = light.emitter().radiance(q, ray.dir);
    if delta || le == Rgb::ZERO {
        return le;
    }
    le * power_heuristic(pdf, light.emitter().pdf(ray.origin, q))
}

/// The emission a path brings back when a ray drawn from `from` by BSDF sampling
/// (density `pdf`; `delta`: a delta lobe) meets the surface `hit`: weighted against
/// [`direct`] when the surface is one of the sampled lights, else in full.
pub fn emitted(ctx: &Context<'_>, hit: &SurfaceHit, from: DVec3, pdf: f64, delta: bool) -> Rgb {
    let le = emission(hit);
    if delta || le == Rgb::ZERO {
        return le;
    }
    let HitId::Object(n) = hit.id else { return le };
    match of_object(ctx.lights(), n) {
        Some(light) => le * power_heuristic(pdf, light.emitter().pdf(from, hit.point)),
        None => le,
    }
}
