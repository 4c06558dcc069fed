//! What a model may ask while it shades a hit: the lamps that light the point (with their
//! shadow rays), secondary rays, the sky, samples for distributed effects and the path's
//! weight. The framework owns the loop; a model writes `shade` and gets recursion,
//! shadows, the sky and the depth limit from here.

use super::record::{HitRecord, Layer, Mark, RayRecord, Record, Role, Stop, Terms};
use super::*;
use crate::scene::Query;
use std::cell::RefCell;

impl<'t> Context<'t> {
    /// The context of a camera ray (depth 0, weight 1), counted.
    pub(super) fn camera(
        tracer: &'t Tracer<'t>,
        sample: Sample<'t>,
        time: f64,
        camera_candidates: Option<&'t [u32]>,
    ) -> Context<'t> {
        sample.counts.camera += 1;
        Context {
            tracer,
            depth: 0,
            weight: 1.0,
            sample,
            time,
            camera_candidates,
            from_object: None,
            shading_object: None,
        }
    }
}

/// What one sample changes while it is traced, lent to each context of its ray tree in
/// turn: its ray counts, its path sampler (a new dimension each call), the shadow memos
/// a pixel's samples share, and the path weight the adaptive depth dropped.
pub(super) struct Sample<'t> {
    /// Sum of the path weights of the branches this sample dropped (adaptive depth).
    pub(super) dropped: &'t mut f64,
    pub(super) counts: &'t mut RayCounts,
    pub(super) sampler: &'t mut PathSampler,
    pub(super) shadow_cache: &'t mut ShadowCache,
    /// The pixel's record, when it is inspected or its layers are wanted.
    pub(super) record: Option<&'t RefCell<Record>>,
}

impl Sample<'_> {
    /// The same state lent to a child context (a secondary ray).
    fn reborrow(&mut self) -> Sample<'_> {
        Sample {
            dropped: &mut *self.dropped,
            counts: &mut *self.counts,
            sampler: &mut *self.sampler,
            shadow_cache: &mut *self.shadow_cache,
            record: self.record,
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
    /// The state the sample's whole ray tree shares.
    sample: Sample<'t>,
    time: f64,
    /// For a camera ray from a pinhole camera: the primitives it can meet
    /// ([`LightBuffers::camera_candidates`]); `None` for every other ray.
    camera_candidates: Option<&'t [u32]>,
    /// The object whose surface this context's ray was spawned on (`None`: the camera,
    /// or not an object), for [`LightBuffers::closest_from`].
    from_object: Option<u32>,
    /// The object this context is shading (`None`: not an object): the `from_object` of
    /// the rays it traces.
    shading_object: Option<u32>,
}

/// What a ray cast by [`Context::cast`] met first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cast<'s> {
    /// Nothing: the ray leaves the scene and sees the sky.
    Sky,
    /// The sphere of lamp number `n` (of [`Scene::lamps`]) at distance `t`.
    Lamp(usize, f64),
    /// The surface of light number `n` (of [`Scene::lights`]) at distance `t`.
    Light(usize, f64),
    /// A surface.
    Surface(SurfaceHit<'s>),
}

/// What the shadow rays towards each lamp remember from one ray to the next
/// (`ShadowMemo`: the last blocker, tried first — POV-Ray's shadow cache — and the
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
        if w < min_weight && *self.sample.dropped + w < min_weight {
            *self.sample.dropped += w;
            self.sample.counts.adaptive_saved += 1;
            self.leaf(Role::Branch, None, Some(Stop::AdaptiveCutoff(w)));
            true
        } else {
            false
        }
    }

    /// The ray counters.
    pub fn counts(&mut self) -> &mut RayCounts {
        self.sample.counts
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
            self.sample.counts.depth_limited += 1;
            self.leaf(role(kind), Some(&ray), Some(Stop::DepthLimit));
            return Rgb::ZERO;
        }
        match kind {
            RayKind::Reflection => self.sample.counts.reflection += 1,
            RayKind::Refraction => self.sample.counts.refraction += 1,
            RayKind::Scatter => self.sample.counts.scattered += 1,
        }
        if let Some(r) = self.sample.record {
            r.borrow_mut().next_role(role(kind));
        }
        let weight = self.weight * weight;
        Context {
            tracer: self.tracer,
            depth: self.depth + 1,
            weight,
            sample: self.sample.reborrow(),
            time: self.time,
            camera_candidates: None,
            from_object: self.shading_object,
            shading_object: None,
        }
        .radiance(&ray)
    }

    /// The next sample value in [0, 1) of this path (a new dimension each call).
    pub fn sample_1d(&mut self) -> f64 {
        self.sample.sampler.next_1d()
    }

    /// The next sample point in [0, 1)² of this path (a new pair of dimensions each call).
    pub fn sample_2d(&mut self) -> (f64, f64) {
        self.sample.sampler.next_2d()
    }

    /// The instant of the shutter interval this path sees (motion blur).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Finds what `ray` meets first, lamp spheres included, and counts it as a ray of
    /// `kind`. For models that follow a whole path themselves (a path tracer) rather
    /// than recursing through [`Context::trace`]; the depth limit does not apply.
    pub fn cast(&mut self, ray: &Ray, kind: RayKind) -> Cast<'t> {
        match kind {
            RayKind::Reflection => self.sample.counts.reflection += 1,
            RayKind::Refraction => self.sample.counts.refraction += 1,
            RayKind::Scatter => self.sample.counts.scattered += 1,
        }
        let scene = self.tracer.scene;
        let cast =
            match self.tracer.index.closest(&Query::new(ray).seeing_lamps(true).at(self.time)) {
                None => Cast::Sky,
                Some((t, HitId::Lamp(n))) => Cast::Lamp(n as usize, t),
                Some((t, HitId::Light(n))) => Cast::Light(n as usize, t),
                Some((t, id)) => {
                    Cast::Surface(scene.surface_hit_at(ray, t, id, self.time, self.tracer.shading))
                }
            };
        if self.sample.record.is_some() {
            self.record_segment(ray, &cast);
        }
        cast
    }

    /// Records the path segment `ray`, which met `cast`.
    #[cold]
    #[inline(never)]
    fn record_segment(&self, ray: &Ray, cast: &Cast<'_>) {
        let scene = self.tracer.scene;
        if let Some(r) = self.sample.record {
            let (hit, lamp, stop) = match cast {
                Cast::Sky => (None, None, Some(Stop::Sky)),
                Cast::Lamp(n, _) => (None, Some(*n), Some(Stop::Emitter)),
                Cast::Light(n, _) => (None, Some(scene.lamps.len() + n), Some(Stop::Emitter)),
                Cast::Surface(h) => (Some(HitRecord::of(scene, h)), None, None),
            };
            let mut leaf = self.leaf_record(Role::Segment, Some(ray), stop);
            leaf.hit = hit;
            leaf.lamp = lamp;
            r.borrow_mut().leaf(leaf);
        }
    }

    /// The handle a model records its terms through (see [`super::record`]): every
    /// term the model adds to its colour, named as its documentation writes it. Without
    /// a record (a render) its calls do nothing but return their value.
    pub fn terms(&self) -> Terms<'t> {
        Terms(self.sample.record)
    }

    /// A ray of this context's tree that is not traced further: `role`, along `ray`.
    fn leaf_record(&self, role: Role, ray: Option<&Ray>, stop: Option<Stop>) -> RayRecord {
        RayRecord {
            parent: None,
            role,
            depth: self.depth + 1,
            origin: ray.map_or(DVec3::ZERO, |r| r.origin),
            dir: ray.map_or(DVec3::ZERO, |r| r.dir),
            weight: self.weight,
            hit: None,
            lamp: None,
            t_max: None,
            shadow: None,
            stop,
            value: None,
        }
    }

    /// Records a ray that is not traced further (depth limit, adaptive cutoff).
    #[inline(always)]
    fn leaf(&self, role: Role, ray: Option<&Ray>, stop: Option<Stop>) {
        if self.sample.record.is_some() {
            self.record_leaf(role, ray, stop);
        }
    }

    #[cold]
    #[inline(never)]
    fn record_leaf(&self, role: Role, ray: Option<&Ray>, stop: Option<Stop>) {
        if let Some(r) = self.sample.record {
            let leaf = self.leaf_record(role, ray, stop);
            r.borrow_mut().leaf(leaf);
        }
    }

    /// Records the shadow ray `ray` towards lamp `lamp` (of length `t_max`), which let
    /// through `shadow`.
    #[inline(always)]
    fn note_shadow(&self, lamp: Option<usize>, ray: &Ray, t_max: f64, shadow: Rgb) {
        if self.sample.record.is_some() {
            self.record_shadow(lamp, ray, t_max, shadow);
        }
    }

    #[cold]
    #[inline(never)]
    fn record_shadow(&self, lamp: Option<usize>, ray: &Ray, t_max: f64, shadow: Rgb) {
        if let Some(r) = self.sample.record {
            let mut leaf = self.leaf_record(Role::Shadow, Some(ray), None);
            (leaf.lamp, leaf.t_max, leaf.shadow) = (lamp, Some(t_max), Some(shadow));
            r.borrow_mut().leaf(leaf);
        }
    }

    /// True when nothing opaque or transparent lies on the segment from `hit` along
    /// the unit direction `dir` for a distance `dist` (a shadow ray, counted). Lamp
    /// spheres do not block.
    pub fn unoccluded(&mut self, hit: &SurfaceHit, dir: DVec3, dist: f64) -> bool {
        self.sample.counts.shadow += 1;
        let ray = hit.spawn(dir);
        let t_max = dist - (ray.origin - hit.point).length();
        let q = Query::new(&ray).within(t_max).at(self.time);
        let shadow = self.tracer.index.transmittance(&q, false);
        self.note_shadow(None, &ray, t_max, shadow);
        shadow != Rgb::ZERO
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
                uniform_cone(axis, cos_max, self.sample.sampler.next_2d())
            } else {
                axis
            };
            if n.dot(dir).is_nan() || n.dot(dir) <= 0.0 {
                continue;
            }
            self.sample.counts.shadow += 1;
            let ray = hit.spawn(dir);
            // Up to the near side of the lamp's sphere along `dir`.
            let b = dir.dot(lamp.position - ray.origin);
            let c = (lamp.position - ray.origin).length_squared() - lamp.radius * lamp.radius;
            let t_max = (b - (b * b - c).max(0.0).sqrt()).max(0.0);
            let q = Query::new(&ray).within(t_max).at(self.time);
            let shadow = self.tracer.index.transmittance(&q, self.tracer.plan.refraction);
            self.note_shadow(Some(index), &ray, t_max, shadow);
            if shadow != Rgb::ZERO {
                f(LampLight { index, dir, dist2: dist * dist, intensity: lamp.colour, shadow });
            }
        }
        self.lights_on_side(hit, 1.0, true, f);
    }

    /// The lights of [`Tracer::lights`] as lamps (after the scene's lamps, whose
    /// indices they continue): each one as a lamp at its centre, or at a point drawn on
    /// it when `sampled` ([`crate::scene::lights`] says what each kind gives).
    // Inlined, and calling the model's closure only here: a closure handed to a function
    // that is not inlined has its captured state kept in memory, which slowed every
    // model's lamp loop by a fifth even in scenes without lights.
    #[inline(always)]
    fn lights_on_side(
        &mut self,
        hit: &SurfaceHit,
        side: f64,
        sampled: bool,
        mut f: impl FnMut(LampLight),
    ) {
        for k in 0..self.tracer.lights.len() {
            if let Some(light) = self.light_as_lamp(hit, side, k, sampled) {
                f(light);
            }
        }
    }

    /// Light number `k` of [`Tracer::lights`] as a lamp for `hit`, on the side `side` of
    /// its facing normal, if its shadow ray is not fully blocked.
    fn light_as_lamp(
        &mut self,
        hit: &SurfaceHit,
        side: f64,
        k: usize,
        sampled: bool,
    ) -> Option<LampLight> {
        let n = side * hit.facing_normal();
        let e = self.tracer.lights.get(k)?.emitter();
        let s = if sampled {
            e.sample(hit.point, self.sample.sampler.next_2d())
        } else {
            e.at_centre(hit.point)
        }?;
        if !(n.dot(s.dir) > 0.0) {
            return None;
        }
        self.sample.counts.shadow += 1;
        let ray = hit.spawn(s.dir);
        let t_max = s.dist - (ray.origin - hit.point).length();
        let q = Query::new(&ray).within(t_max).at(self.time);
        let shadow = self.tracer.index.transmittance(&q, self.tracer.plan.refraction);
        let (intensity, dist2) = s.as_lamp();
        let index = self.tracer.scene.lamps.len() + k;
        self.note_shadow(Some(index), &ray, t_max, shadow);
        (shadow != Rgb::ZERO).then_some(LampLight { index, dir: s.dir, dist2, intensity, shadow })
    }

    /// The lights sampled besides the lamps ([`Tracer::lights`]).
    pub fn lights(&self) -> &[crate::scene::lights::Light] {
        &self.tracer.lights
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
            self.sample.counts.shadow += 1;
            // A shadow cone (`--aa cone`): the fraction of the lamp in view.
            if let Some(shadow) = self.tracer.cone_shadow(hit, lamp) {
                if shadow != Rgb::ZERO {
                    f(LampLight { index, dir, dist2, intensity: lamp.colour, shadow });
                }
                continue;
            }
            let ray = hit.spawn(dir);
            let t_max = (lamp.position - ray.origin).length();
            let refraction = self.tracer.plan.refraction;
            // The light buffers hold the objects at rest: an instant of a moving scene
            // asks the scene itself.
            let shadow = if self.time != 0.0 {
                self.tracer
                    .index
                    .transmittance(&Query::new(&ray).within(t_max).at(self.time), refraction)
            } else {
                match self.sample.shadow_cache.0.get_mut(index) {
                    Some(memos) => {
                        let memo = &mut memos[usize::from(self.depth > 0)];
                        let ix = &self.tracer.index;
                        ix.light_buffers.shadow(ix, index, -lp, &ray, t_max, refraction, memo)
                    }
                    None => {
                        let ix = &self.tracer.index;
                        ix.light_buffers.transmittance(ix, index, -lp, &ray, t_max, refraction)
                    }
                }
            };
            self.note_shadow(Some(index), &ray, t_max, shadow);
            if shadow != Rgb::ZERO {
                f(LampLight { index, dir, dist2, intensity: lamp.colour, shadow });
            }
        }
        if !self.tracer.lights.is_empty() {
            self.lights_on_side(hit, side, false, f);
        }
    }

    /// The light arriving along `ray` at this context's depth.
    pub(super) fn radiance(&mut self, ray: &Ray) -> Rgb {
        let scene = self.tracer.scene;
        let see_lamps = self.tracer.plan.visible_lamps;
        let ix = &self.tracer.index;
        let buffers = &ix.light_buffers;
        let found = if self.time != 0.0 {
            ix.closest(&Query::new(ray).seeing_lamps(see_lamps).at(self.time))
        } else if let Some(candidates) = self.camera_candidates.take() {
            buffers.closest_among(scene, candidates, ray, f64::INFINITY, see_lamps)
        } else {
            buffers.closest_from(ix, self.from_object, ray, f64::INFINITY, see_lamps)
        };
        self.light_from(ray, found)
    }

    /// The light arriving along `ray`, whose nearest hit is `found`.
    pub(super) fn light_from(&mut self, ray: &Ray, found: Option<(f64, HitId)>) -> Rgb {
        let Some(record) = self.sample.record else {
            return self.light_unrecorded(ray, found);
        };
        record.borrow_mut().begin(ray, self.depth, self.weight);
        let light = self.light_recorded(record, ray, found);
        record.borrow_mut().end(light);
        light
    }

    /// [`light_from`](Self::light_from) without a record: a render.
    #[inline(always)]
    fn light_unrecorded(&mut self, ray: &Ray, found: Option<(f64, HitId)>) -> Rgb {
        let scene = self.tracer.scene;
        match found {
            None => self.sky(ray.dir),
            Some((_, HitId::Lamp(n))) => self.tracer.model.lamp_seen(&scene.lamps[n as usize]),
            Some((t, HitId::Light(n))) => {
                scene.lights[n as usize].emitter().radiance(ray.at(t), ray.dir)
            }
            Some((t, id)) => {
                let hit = self.surface(ray, t, id);
                let model = self.tracer.model_for(id);
                let light = match self.gouraud_corners(ray, &hit) {
                    Some(corners) => corners.iter().map(|(h, w)| *w * model.shade(h, self)).sum(),
                    None => model.shade(&hit, self),
                };
                let light = light + crate::scene::lights::emission(&hit);
                self.tracer.atmosphere.apply(light, t, scene.sky.horizon)
            }
        }
    }

    /// The surface `id` at distance `t` along `ray`, which this context then shades.
    fn surface(&mut self, ray: &Ray, t: f64, id: HitId) -> SurfaceHit<'t> {
        self.shading_object = match id {
            HitId::Object(n) => Some(n),
            _ => None,
        };
        self.tracer.scene.surface_hit_at(ray, t, id, self.time, self.tracer.shading)
    }

    /// Gouraud shading of a mesh: the model at the three vertices, to be blended.
    fn gouraud_corners(
        &self,
        ray: &Ray,
        hit: &SurfaceHit<'t>,
    ) -> Option<[(SurfaceHit<'t>, f64); 3]> {
        match self.tracer.shading {
            Shading::Gouraud => self.tracer.scene.gouraud_corners(ray, hit),
            _ => None,
        }
    }

    /// [`light_from`](Self::light_from) with every term recorded: the same colour, by
    /// the same operations, as [`light_unrecorded`](Self::light_unrecorded).
    #[inline(never)]
    fn light_recorded(
        &mut self,
        record: &RefCell<Record>,
        ray: &Ray,
        found: Option<(f64, HitId)>,
    ) -> Rgb {
        let scene = self.tracer.scene;
        let terms = self.terms();
        let stop = |why, lamp| record.borrow_mut().stop(why, lamp);
        match found {
            None => {
                stop(Stop::Sky, None);
                terms.add(Layer::Sky, "sky", self.sky(ray.dir))
            }
            Some((_, HitId::Lamp(n))) => {
                stop(Stop::Emitter, Some(n as usize));
                let seen = self.tracer.model.lamp_seen(&scene.lamps[n as usize]);
                terms.lamp(Layer::Emission, "lamp seen", n as usize, seen)
            }
            Some((t, HitId::Light(n))) => {
                stop(Stop::Emitter, Some(scene.lamps.len() + n as usize));
                let seen = scene.lights[n as usize].emitter().radiance(ray.at(t), ray.dir);
                terms.lamp(Layer::Emission, "light seen", scene.lamps.len() + n as usize, seen)
            }
            Some((t, id)) => {
                let hit = self.surface(ray, t, id);
                record.borrow_mut().hit(scene, &hit);
                let model = self.tracer.model_for(id);
                let start = record.borrow().mark();
                let light = match self.gouraud_corners(ray, &hit) {
                    Some(corners) => corners
                        .iter()
                        .map(|(h, w)| {
                            let mark = record.borrow().mark();
                            let light = *w * self.shade_named(record, model, h);
                            record.borrow_mut().scale_since(mark, Rgb::splat(*w));
                            light
                        })
                        .sum(),
                    None => self.shade_named(record, model, &hit),
                };
                let light = light
                    + terms.add(Layer::Emission, "emission", crate::scene::lights::emission(&hit));
                let out = self.tracer.atmosphere.apply(light, t, scene.sky.horizon);
                if let Some((clear, added)) = self.tracer.atmosphere.parts(t, scene.sky.horizon) {
                    record.borrow_mut().scale_since(start, Rgb::splat(clear));
                    terms.add(Layer::Atmosphere, "atmosphere", added);
                }
                out
            }
        }
    }

    /// `model.shade(hit)`, and what it returned beyond the terms it named recorded as
    /// `unattributed` (see [`super::record`]).
    fn shade_named(
        &mut self,
        record: &RefCell<Record>,
        model: &dyn IlluminationModel,
        hit: &SurfaceHit,
    ) -> Rgb {
        let mark: Mark = record.borrow().mark();
        let light = model.shade(hit, self);
        let rest = light - record.borrow().sum_since(mark);
        // Rounding of the same sum in another order stays far under this.
        if rest.abs().max_element() > 1e-9 * light.abs().max_element().max(1e-300) {
            self.terms().add(Layer::Other, "unattributed", rest);
        }
        light
    }
}

/// The tree's role of a secondary ray of `kind`.
fn role(kind: RayKind) -> Role {
    match kind {
        RayKind::Reflection => Role::Reflection,
        RayKind::Refraction => Role::Refraction,
        RayKind::Scatter => Role::Scatter,
    }
}
