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

pub mod accel;
pub mod adaptive;
pub mod atmosphere;
pub mod cone;
mod context;
mod counts;
pub mod record;

use context::Sample;
pub use context::{Cast, Context, LampLight, ShadowCache};
pub use counts::{RayCounts, RayKind};

use crate::illum::IlluminationModel;
use crate::primitives::mesh::Shading;
use crate::ray::Ray;
use crate::sampling::sobol::{PathSampler, Sampling};
use crate::sampling::warps::{concentric_disc, sphere_cone, uniform_cone};
use crate::sampling::{PixelSampler, Rng};
use crate::scene::lights::Light;
use crate::scene::{HitId, Plan, Scene, SurfaceHit};
use crate::trace::atmosphere::Atmosphere;
use crate::Rgb;
use accel::light_buffer::ShadowMemo;
use accel::SceneIndex;
use glam::DVec3;
use record::Record;
use std::cell::RefCell;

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
    /// How triangle meshes are shaded (thesis §3.5.5–3.5.6; quadrics always have their
    /// exact normal). [`Shading::Phong`] by default.
    pub shading: Shading,
    /// The lights sampled besides the lamps: the scene's, then its emissive spheres
    /// ([`crate::scene::lights::collect`]).
    pub lights: Vec<Light>,
    /// Shadow cones towards lamps with a radius (`--aa cone`, [`cone`]): the fraction
    /// of the lamp in view instead of one shadow ray. Off by default.
    pub cone_shadows: bool,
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
            shading: Shading::default(),
            lights: crate::scene::lights::collect(scene),
            cone_shadows: false,
        }
    }

    /// The model that shades what `id` names: the object's own model if it has one.
    pub(crate) fn model_for(&self, id: HitId) -> &dyn IlluminationModel {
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
    pub fn pixel(&self, i: u32, j: u32, frame: Frame, counts: &mut RayCounts) -> Rgb {
        self.pixel_with(i, j, frame, counts, &mut ShadowCache::default())
    }

    /// [`pixel`](Self::pixel) with a [`ShadowCache`] kept by the caller from one pixel
    /// to the next (neighbouring pixels' shadow rays meet the same blockers and cells).
    /// The colour is the same whatever the cache holds.
    pub fn pixel_with(
        &self,
        i: u32,
        j: u32,
        frame: Frame,
        counts: &mut RayCounts,
        shadow_cache: &mut ShadowCache,
    ) -> Rgb {
        let mut px = PixelSamples::new(self, i, j, frame);
        let n = px.n;
        self.pixel_samples(&mut px, n, counts, shadow_cache);
        px.mean()
    }

    /// [`pixel_with`](Self::pixel_with), recording into `record` every sample's ray
    /// tree and the terms of the model at each hit ([`record`]): the same colour, to the
    /// bit. `record` is cleared first.
    pub fn pixel_recorded(
        &self,
        i: u32,
        j: u32,
        frame: Frame,
        counts: &mut RayCounts,
        shadow_cache: &mut ShadowCache,
        record: &mut Record,
    ) -> Rgb {
        record.clear();
        let cell = RefCell::new(std::mem::take(record));
        let mut px = PixelSamples::new(self, i, j, frame);
        let n = px.n;
        self.samples_into(&mut px, n, counts, shadow_cache, Some(&cell));
        *record = cell.into_inner();
        px.mean()
    }

    /// Takes the samples of `px`'s pixel from the next one not yet taken up to `until`
    /// (of its `spp`), adding them to its sum: a progressive render takes a few samples
    /// of every pixel per pass. Samples taken in any number of calls give the same bits
    /// as [`pixel_with`](Self::pixel_with) taking them all at once: each draws from the
    /// same place of the pixel's generators, and the sum adds them in the same order.
    pub fn pixel_samples(
        &self,
        px: &mut PixelSamples,
        until: u32,
        counts: &mut RayCounts,
        shadow_cache: &mut ShadowCache,
    ) {
        self.samples_into(px, until, counts, shadow_cache, None);
    }

    /// [`pixel_samples`](Self::pixel_samples), recording into `record` when there is one.
    #[inline(always)]
    fn samples_into(
        &self,
        px: &mut PixelSamples,
        until: u32,
        counts: &mut RayCounts,
        shadow_cache: &mut ShadowCache,
        record: Option<&RefCell<Record>>,
    ) {
        let (i, j, frame) = (px.i, px.j, px.frame);
        let (n, samples) = (px.n, px.taken..until.min(px.n));
        if samples.is_empty() {
            return;
        }
        px.taken = samples.end;
        let camera = &self.scene.camera;
        // Every sample of a pinhole camera leaves the eye through this pixel: the
        // primitives they can meet are looked up once.
        let candidates =
            self.index.light_buffers.camera_candidates(self.scene, i, j, frame.width, frame.height);
        let (open, close) = camera.shutter;
        if let (Some(candidates), Sampling::Sobol, false, false) =
            (candidates, self.sampling, camera.aperture > 0.0, close > open || open != 0.0)
        {
            return self.pinhole_packets(px, samples, candidates, counts, shadow_cache, record);
        }
        for k in samples {
            if let Some(r) = record {
                r.borrow_mut().begin_sample();
            }
            px.path.start(crate::sampling::permute(k, n, px.shuffle));
            let (dx, dy) = match self.sampling {
                Sampling::Independent => px.path.next_2d(),
                Sampling::Sobol => px.sampler.offset(k, &mut px.rng),
            };
            let (x, y) = (f64::from(i) + dx, f64::from(j) + dy);
            if !camera.covers(x, y, frame.width, frame.height) {
                // Outside a fisheye's circle no ray is traced: the sample is black.
                if let Some(r) = record {
                    r.borrow_mut().end_sample(false, Rgb::ZERO, true);
                }
                continue;
            }
            let ray = if camera.aperture > 0.0 {
                let lens = concentric_disc(px.path.next_2d());
                camera.ray_through_lens(x, y, frame.width, frame.height, lens)
            } else {
                camera.ray(x, y, frame.width, frame.height)
            };
            let time = if close > open { open + (close - open) * px.path.next_1d() } else { open };
            let mut dropped = 0.0;
            let sample = Sample {
                dropped: &mut dropped,
                counts,
                sampler: &mut px.path,
                shadow_cache,
                record,
            };
            let traced = Context::camera(self, sample, time, candidates).radiance(&ray);
            let c = finite_or_counted(traced, counts);
            if let Some(r) = record {
                r.borrow_mut().end_sample(true, c, traced.is_finite());
            }
            px.sum += c;
        }
    }

    /// The samples of a pinhole camera at the instant 0, with stratified pixel positions:
    /// the camera rays need nothing from the path sampler, so a packet of them is made and
    /// traced together — each primitive of the pixel's list meets four rays in a row (four
    /// independent computations the processor overlaps) — and the samples are then shaded
    /// one by one, as [`pixel_samples`](Self::pixel_samples) shades them. The same colour.
    fn pinhole_packets(
        &self,
        px: &mut PixelSamples,
        samples: std::ops::Range<u32>,
        candidates: &[u32],
        counts: &mut RayCounts,
        shadow_cache: &mut ShadowCache,
        record: Option<&RefCell<Record>>,
    ) {
        const PACKET: u32 = 4;
        let camera = &self.scene.camera;
        let n = px.n;
        for first in samples.clone().step_by(PACKET as usize) {
            let m = PACKET.min(samples.end - first);
            let mut rays = [Ray { origin: camera.eye, dir: DVec3::ZERO }; PACKET as usize];
            for (l, ray) in rays.iter_mut().enumerate().take(m as usize) {
                let (dx, dy) = px.sampler.offset(first + l as u32, &mut px.rng);
                let (x, y) = (f64::from(px.i) + dx, f64::from(px.j) + dy);
                *ray = camera.ray(x, y, px.frame.width, px.frame.height);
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
                px.path.start(crate::sampling::permute(first + l as u32, n, px.shuffle));
                if let Some(r) = record {
                    r.borrow_mut().begin_sample();
                }
                let mut dropped = 0.0;
                let sample = Sample {
                    dropped: &mut dropped,
                    counts,
                    sampler: &mut px.path,
                    shadow_cache,
                    record,
                };
                let mut ctx = Context::camera(self, sample, 0.0, None);
                let traced = ctx.light_from(&rays[l], found[l]);
                let c = finite_or_counted(traced, counts);
                if let Some(r) = record {
                    r.borrow_mut().end_sample(true, c, traced.is_finite());
                }
                px.sum += c;
            }
        }
    }
}

/// The image a pixel belongs to and how it is sampled: what every pixel of a render shares.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Frame {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Samples per pixel (0 is taken as 1).
    pub spp: u32,
    /// The render seed: a pixel's samples depend only on it and the pixel's index.
    pub seed: u64,
}

/// The generators of one pixel, all seeded from the render seed and the pixel's index
/// only, so a pixel is the same bits whichever thread renders it and whatever the split;
/// and the sum of the samples taken so far, so a progressive render can take them a few
/// at a time ([`Tracer::pixel_samples`]).
#[derive(Clone, Debug)]
pub struct PixelSamples {
    i: u32,
    j: u32,
    frame: Frame,
    /// Samples to take (at least 1).
    n: u32,
    rng: Rng,
    sampler: PixelSampler,
    path: PathSampler,
    /// The stratified pixel positions are indexed by k; the Sobol points by a per-pixel
    /// random permutation of k (this seed), so that the two are not correlated (the
    /// leading bits of Owen-scrambled Sobol coordinates follow the low bits of the index,
    /// which would pick the grid column).
    shuffle: u32,
    sum: Rgb,
    taken: u32,
}

impl PixelSamples {
    /// Pixel `(i, j)` of `frame`, before its first sample, for `tracer`.
    pub fn new(tracer: &Tracer<'_>, i: u32, j: u32, frame: Frame) -> PixelSamples {
        let Frame { width, spp, seed, .. } = frame;
        let index = u64::from(j) * u64::from(width) + u64::from(i);
        let mut rng = Rng::for_pixel(seed, index);
        let sampler = PixelSampler::new(spp, &mut rng);
        let path = PathSampler::new(tracer.sampling, seed, index);
        let shuffle =
            Rng::for_pixel(seed.rotate_left(32) ^ 0x5851_F42D_4C95_7F2D, index).next_u32();
        let n = spp.max(1);
        PixelSamples { i, j, frame, n, rng, sampler, path, shuffle, sum: Rgb::ZERO, taken: 0 }
    }

    /// Samples taken so far.
    pub fn taken(&self) -> u32 {
        self.taken
    }

    /// The mean of the samples taken so far (black before the first): after the last,
    /// the pixel's colour.
    pub fn mean(&self) -> Rgb {
        self.sum / f64::from(self.taken.max(1))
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
