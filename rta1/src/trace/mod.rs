//! The tracer: it owns the loop, recursion, shadow rays, the sky and the depth limit;
//! an illumination model only says how a hit becomes a colour (thesis §4.3.4).
//!
//! ```text
//! trace(ray, depth):
//!     depth > max_depth            → black
//!     nearest hit among primitives → model.shade(hit, context)
//!     no hit                       → sky(ray direction)
//! ```
//!
//! A model asks the [`Context`] for everything beyond its own formula: secondary rays
//! ([`Context::trace`]), the lamps that light a point ([`Context::for_each_lamp`]) and
//! the sky. The context counts the rays it follows, by kind, for `--stats`.
//!
//! Two services compose with any model: a per-object model table
//! ([`Tracer::object_models`], used instead of the global model where set) and the
//! atmospheric attenuation of [`Tracer::atmosphere`], applied to every surface hit.
//! A path also carries a weight ([`Context::weight`]), the product of the branch
//! weights given to [`Context::trace_weighted`], for Hall's adaptive depth control.

pub mod atmosphere;
mod context;
mod counts;

pub use context::{Cast, Context, LampLight, ShadowCache};
pub use counts::{RayCounts, RayKind};

use crate::accel::light_buffer::ShadowMemo;
use crate::accel::SceneIndex;
use crate::illum::IlluminationModel;
use crate::ray::Ray;
use crate::sampling::sobol::{PathSampler, Sampling};
use crate::sampling::warps::{concentric_disc, sphere_cone, uniform_cone};
use crate::sampling::{PixelSampler, Rng};
use crate::scene::{HitId, Plan, Scene, SurfaceHit};
use crate::trace::atmosphere::Atmosphere;
use crate::Rgb;
use glam::DVec3;

/// What a render traces: the scene, its plan, the model and the depth limit.
pub struct Tracer<'a> {
    /// The scene database.
    pub scene: &'a Scene,
    /// What the scene needs.
    pub plan: Plan,
    /// The illumination model.
    pub model: &'a dyn IlluminationModel,
    /// Maximum recursion depth: a camera ray has depth 0, and secondary rays deeper
    /// than this are not traced.
    pub max_depth: u32,
    /// The scene's prepared index: its BVH and light buffers (the same answers as
    /// [`Scene::closest`] and [`Scene::transmittance`], fewer tests).
    pub index: SceneIndex<'a>,
    /// Per-object models, indexed like [`Scene::objects`]: where an entry is `Some`,
    /// that object is shaded by it instead of [`Tracer::model`]. Empty by default.
    pub object_models: Vec<Option<Box<dyn IlluminationModel>>>,
    /// Atmospheric attenuation applied to the light leaving every surface hit, whatever
    /// model shaded it (thesis §3.5.2). [`Atmosphere::None`] by default.
    pub atmosphere: Atmosphere,
    /// How the dimensions of distributed ray tracing are sampled.
    pub sampling: Sampling,
}

impl<'a> Tracer<'a> {
    /// A tracer for `scene` with `model`.
    pub fn new(scene: &'a Scene, model: &'a dyn IlluminationModel, max_depth: u32) -> Tracer<'a> {
        Tracer {
            scene,
            plan: scene.plan(),
            model,
            max_depth,
            index: SceneIndex::new(scene),
            object_models: Vec::new(),
            atmosphere: Atmosphere::None,
            sampling: Sampling::default(),
        }
    }

    /// The model that shades what `id` names: the object's own model if it has one.
    pub fn model_for(&self, id: HitId) -> &dyn IlluminationModel {
        match id {
            HitId::Object(n) | HitId::Triangle { object: n, .. } => {
                match self.object_models.get(n as usize) {
                    Some(Some(m)) => m.as_ref(),
                    _ => self.model,
                }
            }
            _ => self.model,
        }
    }

    /// The colour of pixel `(i, j)` of an `nx × ny` image: the mean of `spp` samples
    /// placed by [`PixelSampler`], drawn from the pixel's own generator.
    ///
    /// Distributed ray tracing: each sample also draws, from the pixel's
    /// [`PathSampler`], a point on the lens (when the camera has an aperture) and an
    /// instant in the shutter interval (when it is not empty); models draw further
    /// dimensions through [`Context::sample_2d`].
    #[allow(clippy::too_many_arguments)]
    pub fn pixel(
        &self,
        i: u32,
        j: u32,
        nx: u32,
        ny: u32,
        spp: u32,
        seed: u64,
        counts: &mut RayCounts,
    ) -> Rgb {
        self.pixel_with(i, j, nx, ny, spp, seed, counts, &mut ShadowCache::default())
    }

    /// [`pixel`](Self::pixel) with a [`ShadowCache`] kept by the caller from one pixel
    /// to the next (neighbouring pixels' shadow rays meet the same blockers and cells).
    /// The colour is the same whatever the cache holds.
    #[allow(clippy::too_many_arguments)]
    pub fn pixel_with(
        &self,
        i: u32,
        j: u32,
        nx: u32,
        ny: u32,
        spp: u32,
        seed: u64,
        counts: &mut RayCounts,
        shadow_cache: &mut ShadowCache,
    ) -> Rgb {
        let index = u64::from(j) * u64::from(nx) + u64::from(i);
        let mut rng = Rng::for_pixel(seed, index);
        let sampler = PixelSampler::new(spp, &mut rng);
        let mut path = PathSampler::new(self.sampling, seed, index);
        let camera = &self.scene.camera;
        let mut sum = Rgb::ZERO;
        // The stratified pixel positions are indexed by k; the Sobol points by a
        // per-pixel random permutation of k, so that the two are not correlated (the
        // leading bits of Owen-scrambled Sobol coordinates follow the low bits of the
        // index, which would pick the grid column).
        let shuffle =
            Rng::for_pixel(seed.rotate_left(32) ^ 0x5851_F42D_4C95_7F2D, index).next_u32();
        // Every sample of a pinhole camera leaves the eye through this pixel: the
        // primitives they can meet are looked up once.
        let candidates = self.index.light_buffers.camera_candidates(self.scene, i, j, nx, ny);
        let (open, close) = camera.shutter;
        if let (Some(candidates), Sampling::Sobol, false, false) =
            (candidates, self.sampling, camera.aperture > 0.0, close > open || open != 0.0)
        {
            // A pinhole camera at the instant 0, with stratified pixel positions: the
            // camera rays need nothing from the path sampler, so a packet of them is
            // made and traced together — each primitive of the pixel's list meets four
            // rays in a row (four independent computations the processor overlaps) —
            // and the samples are then shaded one by one, as below.
            const PACKET: u32 = 4;
            let n = spp.max(1);
            for first in (0..n).step_by(PACKET as usize) {
                let m = PACKET.min(n - first);
                let mut rays = [Ray { origin: camera.eye, dir: DVec3::ZERO }; PACKET as usize];
                for (l, ray) in rays.iter_mut().enumerate().take(m as usize) {
                    let (dx, dy) = sampler.offset(first + l as u32, &mut rng);
                    *ray = camera.ray(f64::from(i) + dx, f64::from(j) + dy, nx, ny);
                }
                let mut found = [None; PACKET as usize];
                let see_lamps = self.plan.visible_lamps;
                self.index.light_buffers.closest_among_each(
                    self.scene,
                    candidates,
                    &rays[..m as usize],
                    see_lamps,
                    &mut found,
                );
                for l in 0..m as usize {
                    path.start(crate::sampling::permute(first + l as u32, n, shuffle));
                    let mut dropped = 0.0;
                    let mut ctx = Context::camera(
                        self,
                        &mut dropped,
                        counts,
                        &mut path,
                        0.0,
                        shadow_cache,
                        None,
                    );
                    let c = ctx.light_from(&rays[l], found[l]);
                    sum += finite_or_counted(c, counts);
                }
            }
            return sum / f64::from(n);
        }
        for k in 0..spp.max(1) {
            path.start(crate::sampling::permute(k, spp.max(1), shuffle));
            let (dx, dy) = match self.sampling {
                Sampling::Independent => path.next_2d(),
                Sampling::Sobol => sampler.offset(k, &mut rng),
            };
            let (px, py) = (f64::from(i) + dx, f64::from(j) + dy);
            let ray = if camera.aperture > 0.0 {
                let lens = concentric_disc(path.next_2d());
                camera.ray_through_lens(px, py, nx, ny, lens)
            } else {
                camera.ray(px, py, nx, ny)
            };
            let time = if close > open { open + (close - open) * path.next_1d() } else { open };
            let mut dropped = 0.0;
            let c = Context::camera(
                self,
                &mut dropped,
                counts,
                &mut path,
                time,
                shadow_cache,
                candidates,
            )
            .radiance(&ray);
            sum += finite_or_counted(c, counts);
        }
        sum / f64::from(spp.max(1))
    }
}

/// A sample's colour, or black (counted in [`RayCounts::non_finite`]) when it is not
/// finite.
fn finite_or_counted(c: Rgb, counts: &mut RayCounts) -> Rgb {
    if c.is_finite() {
        c
    } else {
        counts.non_finite += 1;
        Rgb::ZERO
    }
}
