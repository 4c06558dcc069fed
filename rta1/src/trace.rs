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

use crate::distributed::{concentric_disc, sphere_cone, uniform_cone, PathSampler, Sampling};
use crate::illum::atmosphere::Atmosphere;
use crate::illum::IlluminationModel;
use crate::light_buffer::{LightBuffers, ShadowMemo};
use crate::ray::Ray;
use crate::sampling::{PixelSampler, Rng};
use crate::scene::{HitId, Plan, Scene, SurfaceHit};
use crate::Rgb;
use glam::DVec3;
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
    /// Which primitives can shadow each lamp in each direction (same shadows as
    /// [`Scene::transmittance`], fewer tests).
    pub light_buffers: LightBuffers,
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
        scene.prepare();
        Tracer {
            scene,
            plan: scene.plan(),
            model,
            max_depth,
            light_buffers: LightBuffers::new(scene),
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
        let candidates = self.light_buffers.camera_candidates(self.scene, i, j, nx, ny);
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
                self.light_buffers.closest_among_each(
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

impl<'t> Context<'t> {
    /// The context of a camera ray (depth 0, weight 1), counted.
    fn camera(
        tracer: &'t Tracer<'t>,
        dropped: &'t mut f64,
        counts: &'t mut RayCounts,
        sampler: &'t mut PathSampler,
        time: f64,
        shadow_cache: &'t mut ShadowCache,
        camera_candidates: Option<&'t [u32]>,
    ) -> Context<'t> {
        counts.camera += 1;
        Context {
            tracer,
            depth: 0,
            weight: 1.0,
            dropped,
            counts,
            sampler,
            time,
            shadow_cache,
            camera_candidates,
            from_object: u32::MAX,
            shading_object: u32::MAX,
        }
    }
}

/// A lamp as seen from a surface point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LampLight {
    /// Index of the lamp in [`Scene::lamps`].
    pub index: usize,
    /// Unit vector from the point towards the lamp (`LP̂`).
    pub dir: DVec3,
    /// Squared distance to the lamp (`|LP|²`).
    pub dist2: f64,
    /// The lamp's intensity `I_n`.
    pub intensity: Rgb,
    /// The shadow function `S_n`: 1 in full light, 0 in shadow, a colour when the light
    /// passed through transparent objects.
    pub shadow: Rgb,
}

/// What an illumination model may ask of the tracer while it shades one hit.
pub struct Context<'t> {
    tracer: &'t Tracer<'t>,
    depth: u32,
    weight: f64,
    /// Sum of the path weights of the branches this sample dropped (adaptive depth).
    dropped: &'t mut f64,
    counts: &'t mut RayCounts,
    sampler: &'t mut PathSampler,
    time: f64,
    shadow_cache: &'t mut ShadowCache,
    /// For a camera ray from a pinhole camera: the primitives it can meet
    /// ([`LightBuffers::camera_candidates`]); `None` for every other ray.
    camera_candidates: Option<&'t [u32]>,
    /// The object whose surface this context's ray was spawned on (`u32::MAX`: none,
    /// or not an object), for [`LightBuffers::closest_from`].
    from_object: u32,
    /// The object this context is shading (`u32::MAX`: none): the `from_object` of the
    /// rays it traces.
    shading_object: u32,
}

/// What a ray cast by [`Context::cast`] met first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cast {
    /// Nothing: the ray leaves the scene and sees the sky.
    Sky,
    /// The sphere of lamp number `n` (of [`Scene::lamps`]) at distance `t`.
    Lamp(usize, f64),
    /// A surface.
    Surface(SurfaceHit),
}

/// What the shadow rays towards each lamp remember from one ray to the next
/// ([`ShadowMemo`]: the last blocker, tried first — POV-Ray's shadow cache — and the
/// last light-buffer cell): a pixel's samples land on nearly the same points, and so
/// do their mirror rays, and a neighbouring pixel's nearly so. Camera-ray hits and
/// deeper hits keep separate memos, so that the two do not evict each other. Only the
/// first [`ShadowCache::LAMPS`] lamps are remembered. What it holds never changes a
/// colour, only how fast it is found.
#[derive(Clone, Copy, Debug, Default)]
pub struct ShadowCache([[ShadowMemo; 2]; ShadowCache::LAMPS]);

impl ShadowCache {
    /// Lamps remembered.
    pub const LAMPS: usize = 8;
}

impl<'t> Context<'t> {
    /// The scene being rendered.
    pub fn scene(&self) -> &Scene {
        self.tracer.scene
    }

    /// What the scene needs.
    pub fn plan(&self) -> Plan {
        self.tracer.plan
    }

    /// Recursion depth of the ray being shaded (0 for a camera ray).
    pub fn depth(&self) -> u32 {
        self.depth
    }

    /// The render's depth limit (`--max-depth`).
    pub fn max_depth(&self) -> u32 {
        self.tracer.max_depth
    }

    /// The weight of the path being shaded: the product of the branch weights passed to
    /// [`trace_weighted`](Self::trace_weighted) on the way here (1 for a camera ray).
    /// It bounds how much this hit can change the pixel, when light does not exceed 1.
    pub fn weight(&self) -> f64 {
        self.weight
    }

    /// Hall's adaptive depth (thesis §3.6.5): decides whether to drop a branch of
    /// weight `weight` instead of tracing it, and counts it in
    /// [`RayCounts::adaptive_saved`] if so.
    ///
    /// A branch is dropped when its path weight (this path's [`weight`](Self::weight)
    /// times `weight`) is below `min_weight` — Hall's rule — *and* the path weights of
    /// all branches this sample has dropped, this one included, still sum to less than
    /// `min_weight`. Hall's rule alone bounds each branch, not their sum: in glass
    /// every hit splits into a reflected and a transmitted branch (`Fr + Ft = 1`), and a
    /// pixel can drop hundreds of branches each under the threshold. With the sum kept
    /// below it, the light a pixel loses is under `min_weight` whenever light does not
    /// exceed 1 — Hall's assumption of a normalised medium.
    pub fn drop_branch(&mut self, weight: f64, min_weight: f64) -> bool {
        let w = self.weight * weight;
        if w < min_weight && *self.dropped + w < min_weight {
            *self.dropped += w;
            self.counts.adaptive_saved += 1;
            true
        } else {
            false
        }
    }

    /// The ray counters.
    pub fn counts(&mut self) -> &mut RayCounts {
        self.counts
    }

    /// Follows a secondary ray one level deeper and returns the light it brings back;
    /// black once the depth limit is reached.
    pub fn trace(&mut self, ray: Ray, kind: RayKind) -> Rgb {
        self.trace_weighted(ray, kind, 1.0)
    }

    /// Like [`trace`](Self::trace), for a branch whose light will be scaled by `weight`
    /// (say `ks·Fr`): the new path's [`weight`](Self::weight) is this one's times it.
    pub fn trace_weighted(&mut self, ray: Ray, kind: RayKind, weight: f64) -> Rgb {
        if self.depth >= self.tracer.max_depth {
            self.counts.depth_limited += 1;
            return Rgb::ZERO;
        }
        match kind {
            RayKind::Reflection => self.counts.reflection += 1,
            RayKind::Refraction => self.counts.refraction += 1,
            RayKind::Scatter => self.counts.scattered += 1,
        }
        let weight = self.weight * weight;
        Context {
            tracer: self.tracer,
            depth: self.depth + 1,
            weight,
            dropped: &mut *self.dropped,
            counts: &mut *self.counts,
            shadow_cache: &mut *self.shadow_cache,
            sampler: &mut *self.sampler,
            time: self.time,
            camera_candidates: None,
            from_object: self.shading_object,
            shading_object: u32::MAX,
        }
        .radiance(&ray)
    }

    /// The next sample value in [0, 1) of this path (a new dimension each call).
    pub fn sample_1d(&mut self) -> f64 {
        self.sampler.next_1d()
    }

    /// The next sample point in [0, 1)² of this path (a new pair of dimensions each call).
    pub fn sample_2d(&mut self) -> (f64, f64) {
        self.sampler.next_2d()
    }

    /// The instant of the shutter interval this path sees (motion blur).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Finds what `ray` meets first, lamp spheres included, and counts it as a ray of
    /// `kind`. For models that follow a whole path themselves (a path tracer) rather
    /// than recursing through [`Context::trace`]; the depth limit does not apply.
    pub fn cast(&mut self, ray: &Ray, kind: RayKind) -> Cast {
        match kind {
            RayKind::Reflection => self.counts.reflection += 1,
            RayKind::Refraction => self.counts.refraction += 1,
            RayKind::Scatter => self.counts.scattered += 1,
        }
        let scene = self.tracer.scene;
        match scene.closest_at(ray, f64::INFINITY, true, self.time) {
            None => Cast::Sky,
            Some((t, HitId::Lamp(n))) => Cast::Lamp(n as usize, t),
            Some((t, id)) => Cast::Surface(scene.surface_hit_at(ray, t, id, self.time)),
        }
    }

    /// True when nothing opaque or transparent lies on the segment from `hit` along
    /// the unit direction `dir` for a distance `dist` (a shadow ray, counted). Lamp
    /// spheres do not block.
    pub fn unoccluded(&mut self, hit: &SurfaceHit, dir: DVec3, dist: f64) -> bool {
        self.counts.shadow += 1;
        let ray = hit.spawn(dir);
        let t_max = dist - (ray.origin - hit.point).length();
        self.tracer.scene.transmittance_at(&ray, t_max, false, self.time) != Rgb::ZERO
    }

    /// [`Context::for_each_lamp`] with lamps of radius > 0 treated as spherical area
    /// lights (distributed ray tracing, thesis fig. 3.5): the shadow ray goes to a point
    /// drawn uniformly from the lamp's visible cone, so the mean over a pixel's
    /// samples is the fraction of the lamp in view — a penumbra. `dir` points to the
    /// drawn point; `dist2` stays the squared distance to the centre, so a model's
    /// `1/|LP|²` falloff is unchanged. Point lamps behave as in `for_each_lamp`.
    pub fn for_each_lamp_area(&mut self, hit: &SurfaceHit, mut f: impl FnMut(LampLight)) {
        let n = hit.facing_normal();
        let scene = self.tracer.scene;
        for (index, lamp) in scene.lamps.iter().enumerate() {
            let Some((axis, dist, cos_max)) = sphere_cone(hit.point, lamp.position, lamp.radius)
            else {
                continue;
            };
            let dir = if lamp.radius > 0.0 {
                uniform_cone(axis, cos_max, self.sampler.next_2d())
            } else {
                axis
            };
            if n.dot(dir).is_nan() || n.dot(dir) <= 0.0 {
                continue;
            }
            self.counts.shadow += 1;
            let ray = hit.spawn(dir);
            // Up to the near side of the lamp's sphere along `dir`.
            let b = dir.dot(lamp.position - ray.origin);
            let c = (lamp.position - ray.origin).length_squared() - lamp.radius * lamp.radius;
            let t_max = (b - (b * b - c).max(0.0).sqrt()).max(0.0);
            let shadow =
                scene.transmittance_at(&ray, t_max, self.tracer.plan.refraction, self.time);
            if shadow != Rgb::ZERO {
                f(LampLight { index, dir, dist2: dist * dist, intensity: lamp.colour, shadow });
            }
        }
    }

    /// The sky colour along a unit direction.
    pub fn sky(&self, dir: DVec3) -> Rgb {
        match &self.tracer.scene.environment {
            Some(env) => env.colour(dir),
            None => self.tracer.scene.sky.colour(dir),
        }
    }

    /// Calls `f` for every lamp that lights `hit`: lamps on the lit side of the surface
    /// (behind it: no shadow ray is cast) whose shadow ray is not fully blocked.
    pub fn for_each_lamp(&mut self, hit: &SurfaceHit, f: impl FnMut(LampLight)) {
        self.lamps_on_side(hit, 1.0, f);
    }

    /// Calls `f` for every lamp *behind* `hit` as seen from the incoming ray, whose
    /// light reaches the point through the surface (a transparent surface's
    /// transmission highlights, Hall–Greenberg §3.6.4). The shadow ray starts on the
    /// far side, so the object's own colour filters it like any transparent blocker.
    pub fn for_each_lamp_behind(&mut self, hit: &SurfaceHit, f: impl FnMut(LampLight)) {
        self.lamps_on_side(hit, -1.0, f);
    }

    // Inlined into each model's `shade`, with the model's closure: the call and the
    // `LampLight` passed through memory cost more than the shadow test around them.
    #[inline(always)]
    fn lamps_on_side(&mut self, hit: &SurfaceHit, side: f64, mut f: impl FnMut(LampLight)) {
        let n = side * hit.facing_normal();
        let scene = self.tracer.scene;
        for (index, lamp) in scene.lamps.iter().enumerate() {
            let lp = lamp.position - hit.point;
            let dist2 = lp.length_squared();
            let dir = lp / dist2.sqrt();
            if !(n.dot(dir) > 0.0) {
                continue;
            }
            self.counts.shadow += 1;
            let ray = hit.spawn(dir);
            let t_max = (lamp.position - ray.origin).length();
            let refraction = self.tracer.plan.refraction;
            // The light buffers hold the objects at rest: an instant of a moving scene
            // asks the scene itself.
            let shadow = if self.time != 0.0 {
                scene.transmittance_at(&ray, t_max, refraction, self.time)
            } else {
                match self.shadow_cache.0.get_mut(index) {
                    Some(memos) => {
                        let memo = &mut memos[usize::from(self.depth > 0)];
                        self.tracer
                            .light_buffers
                            .shadow(scene, index, -lp, &ray, t_max, refraction, memo)
                    }
                    None => self
                        .tracer
                        .light_buffers
                        .transmittance(scene, index, -lp, &ray, t_max, refraction),
                }
            };
            if shadow != Rgb::ZERO {
                f(LampLight { index, dir, dist2, intensity: lamp.colour, shadow });
            }
        }
    }

    /// The light arriving along `ray` at this context's depth.
    fn radiance(&mut self, ray: &Ray) -> Rgb {
        let scene = self.tracer.scene;
        let see_lamps = self.tracer.plan.visible_lamps;
        let buffers = &self.tracer.light_buffers;
        let found = if self.time != 0.0 {
            scene.closest_at(ray, f64::INFINITY, see_lamps, self.time)
        } else if let Some(candidates) = self.camera_candidates.take() {
            buffers.closest_among(scene, candidates, ray, f64::INFINITY, see_lamps)
        } else {
            buffers.closest_from(scene, self.from_object, ray, f64::INFINITY, see_lamps)
        };
        self.light_from(ray, found)
    }

    /// The light arriving along `ray`, whose nearest hit is `found`.
    fn light_from(&mut self, ray: &Ray, found: Option<(f64, HitId)>) -> Rgb {
        let scene = self.tracer.scene;
        match found {
            None => self.sky(ray.dir),
            Some((_, HitId::Lamp(n))) => self.tracer.model.lamp_seen(&scene.lamps[n as usize]),
            Some((t, id)) => {
                self.shading_object = match id {
                    HitId::Object(n) => n,
                    _ => u32::MAX,
                };
                let hit = scene.surface_hit_at(ray, t, id, self.time);
                // Gouraud shading of a mesh: the model at the three vertices, blended.
                let model = self.tracer.model_for(id);
                let light = match scene.gouraud_corners(ray, &hit) {
                    Some(corners) => corners.iter().map(|(h, w)| *w * model.shade(h, self)).sum(),
                    None => model.shade(&hit, self),
                };
                self.tracer.atmosphere.apply(light, t, scene.sky.horizon)
            }
        }
    }
}
