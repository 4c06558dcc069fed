//! Seeing inside a pixel: the record of its ray tree and of every term of the
//! illumination model (`rta inspect`, `rta render --aov`).
//!
//! ```text
//! I(ray) = Σ terms of the hit the ray found          (every ray of the tree)
//! pixel  = (1/n) Σ_samples I(camera ray of the sample)
//! layer ℓ = (1/n) Σ_samples Σ { terms of the camera ray's hit in layer ℓ }
//! ```
//!
//! A model names its terms as its documentation writes them — the thesis's ambient
//! `[(N·ZENITH)+k1]k2·IA·C`, each lamp's diffuse term with its shadow factor, the
//! highlights, the mirror and transmission branches — through the [`Terms`] its
//! [`Context`](super::Context) lends it ([`Context::terms`](super::Context::terms)):
//! `i += t.add(Layer::Ambient, "ambient", value)` returns the value it records, so the
//! formula reads as before. The tracer records the rest: each ray with its hit (or the
//! sky it saw), the shadow rays towards each lamp, why a branch stopped (the depth limit,
//! Hall's adaptive cutoff, Russian roulette), the sky and the lamps seen, the emission of
//! emissive surfaces, and the atmosphere, which scales the terms of the hit behind it.
//! A model that names none of its terms, or not all, still gets a true tree: what its
//! `shade` returned beyond the terms it named is recorded as the term `unattributed`
//! (layer [`Layer::Other`]); every model of the catalogue names everything, which
//! `tests/inspect.rs` checks.
//!
//! Each term belongs to one lighting [`Layer`]; the layers of the camera ray's terms sum
//! to the pixel, and `--aov` writes them as image layers. Terms of deeper rays are inside
//! the branch term (mirror, transmission) of the hit that traced them.
//!
//! Recording never changes a colour: the same code traces the pixel with or without it
//! (the terms are copies of values the model computes anyway), so an inspected pixel is
//! the rendered pixel to the bit. Without a record (a render), [`Terms`] is `None`
//! inside and each call is one branch.

use crate::ray::Ray;
use crate::scene::{HitId, Scene, SurfaceHit};
use crate::Rgb;
use glam::DVec3;
use std::cell::RefCell;

/// The lighting layer a term belongs to (`--aov`'s lighting layers; they sum to the image).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Layer {
    /// Ambient light: the thesis's `[(N·ZENITH)+k1]k2·IA·C`, or a model's `ka·IA·C`.
    Ambient,
    /// Diffuse light from the lamps (Lambert's term); under `pathtrace`, all the light
    /// the first hit gathers directly from the lamps and lights.
    Diffuse,
    /// Highlights: the specular term from the lamps (Phong, Blinn, the microfacet lobes,
    /// the thesis's 13° zone, Hall's transmission highlights).
    Highlight,
    /// Light arriving along the mirror direction (or, under `pathtrace`, along every path
    /// whose first bounce reflects).
    Reflection,
    /// Light arriving through a transparent surface (or along paths whose first bounce
    /// refracts).
    Transmission,
    /// Light emitted by what the camera ray meets: a lamp's sphere, an area light, an
    /// emissive surface; radiosity's own emission.
    Emission,
    /// The sky seen by the camera ray.
    Sky,
    /// What the atmosphere adds along the camera ray (fog's colour).
    Atmosphere,
    /// What a model's `shade` returned beyond the terms it named.
    Other,
}

impl Layer {
    /// Every layer, in the order `--aov` and `rta models` list them.
    pub const ALL: [Layer; 9] = [
        Layer::Ambient,
        Layer::Diffuse,
        Layer::Highlight,
        Layer::Reflection,
        Layer::Transmission,
        Layer::Emission,
        Layer::Sky,
        Layer::Atmosphere,
        Layer::Other,
    ];

    /// The layers the tracer itself may add to any model's: the sky and the emitters a
    /// camera ray sees, and the atmosphere.
    pub const TRACER: [Layer; 3] = [Layer::Emission, Layer::Sky, Layer::Atmosphere];

    /// The layer's name (`--aov ambient`, the EXR layer `ambient.R`).
    pub fn name(self) -> &'static str {
        match self {
            Layer::Ambient => "ambient",
            Layer::Diffuse => "diffuse",
            Layer::Highlight => "highlight",
            Layer::Reflection => "reflection",
            Layer::Transmission => "transmission",
            Layer::Emission => "emission",
            Layer::Sky => "sky",
            Layer::Atmosphere => "atmosphere",
            Layer::Other => "other",
        }
    }

    /// The layer called `name`.
    pub fn from_name(name: &str) -> Option<Layer> {
        Layer::ALL.into_iter().find(|l| l.name() == name)
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// What a ray of the tree is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// From the eye through the pixel.
    Camera,
    /// Along the mirror direction ([`RayKind::Reflection`](super::RayKind::Reflection)).
    Reflection,
    /// Through a transparent surface.
    Refraction,
    /// Scattered by a distributed effect (a glossy lobe, a path).
    Scatter,
    /// Towards a lamp or light, testing what blocks it.
    Shadow,
    /// A mirror or refraction branch Hall's adaptive depth did not trace.
    Branch,
    /// A segment of a path a model follows itself ([`Context::cast`](super::Context::cast)).
    Segment,
}

impl Role {
    /// The role's name, as `rta inspect` prints it.
    pub fn name(self) -> &'static str {
        match self {
            Role::Camera => "camera",
            Role::Reflection => "reflection",
            Role::Refraction => "refraction",
            Role::Scatter => "scatter",
            Role::Shadow => "shadow",
            Role::Branch => "branch",
            Role::Segment => "path segment",
        }
    }
}

/// Why a ray brought back no more than it did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stop {
    /// It met nothing: the sky.
    Sky,
    /// It met a lamp's sphere or a light's surface.
    Emitter,
    /// It was not traced: the depth limit (`--max-depth`) was reached.
    DepthLimit,
    /// It was not traced: Hall's adaptive depth dropped a branch of this path weight.
    AdaptiveCutoff(f64),
    /// The path ended by Russian roulette after this segment.
    Roulette,
    /// The path ended here: the surface scattered no direction (or a zero weight).
    Absorbed,
}

impl Stop {
    /// How `rta inspect` says it.
    pub fn describe(self) -> String {
        match self {
            Stop::Sky => "miss → sky".to_owned(),
            Stop::Emitter => "emitter".to_owned(),
            Stop::DepthLimit => "depth limit".to_owned(),
            Stop::AdaptiveCutoff(w) => format!("Hall's adaptive cutoff (path weight {w:.3e})"),
            Stop::Roulette => "Russian roulette".to_owned(),
            Stop::Absorbed => "absorbed (no direction scattered)".to_owned(),
        }
    }

    /// The stop's name in the JSON form.
    pub fn key(self) -> &'static str {
        match self {
            Stop::Sky => "sky",
            Stop::Emitter => "emitter",
            Stop::DepthLimit => "depth-limit",
            Stop::AdaptiveCutoff(_) => "adaptive-cutoff",
            Stop::Roulette => "roulette",
            Stop::Absorbed => "absorbed",
        }
    }
}

/// What a ray met.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HitRecord {
    /// What was hit.
    pub id: HitId,
    /// The kind of primitive (`sphere`, `floor`, `mesh`, …).
    pub kind: &'static str,
    /// Distance along the ray.
    pub t: f64,
    /// The point.
    pub point: DVec3,
    /// The outward unit normal.
    pub normal: DVec3,
    /// The surface colour `C` there.
    pub colour: Rgb,
    /// The refractive index `η` of a transparent surface.
    pub ior: Option<f64>,
}

impl HitRecord {
    pub(super) fn of(scene: &Scene, hit: &SurfaceHit) -> HitRecord {
        let kind = match hit.id {
            HitId::Object(n) | HitId::Triangle { object: n, .. } => {
                scene.objects.get(n as usize).map_or("object", |o| o.shape.kind())
            }
            HitId::Floor => "floor",
            HitId::Lamp(_) => "lamp",
            HitId::Light(_) => "light",
        };
        HitRecord {
            id: hit.id,
            kind,
            t: hit.t,
            point: hit.point,
            normal: hit.normal,
            colour: hit.colour,
            ior: super::super::illum::terms::ior(&hit.surface),
        }
    }
}

/// One ray of the tree.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayRecord {
    /// The ray that spawned it (`None`: the camera ray of a sample).
    pub parent: Option<usize>,
    /// What it is.
    pub role: Role,
    /// Recursion depth (0: the camera ray).
    pub depth: u32,
    /// Origin.
    pub origin: DVec3,
    /// Unit direction.
    pub dir: DVec3,
    /// The path weight ([`Context::weight`](super::Context::weight)) of the ray.
    pub weight: f64,
    /// What it met first, if anything; for a shadow ray, the lamp it tests sits at
    /// [`RayRecord::t_max`].
    pub hit: Option<HitRecord>,
    /// A shadow ray's lamp (an index into the scene's lamps, then its lights), or the
    /// lamp or light a ray met.
    pub lamp: Option<usize>,
    /// A shadow ray's length.
    pub t_max: Option<f64>,
    /// A shadow ray's transmittance: the shadow function `S_n` (1 in full light, 0 in
    /// shadow, a colour through transparent objects).
    pub shadow: Option<Rgb>,
    /// Why it ended.
    pub stop: Option<Stop>,
    /// The light it brought back (`None` for shadow rays and path segments, whose light
    /// is in the terms of the hit that cast them).
    pub value: Option<Rgb>,
}

/// One term of a model's formula at one hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TermRecord {
    /// The ray whose hit the term belongs to (an index into [`Record::rays`]).
    pub ray: usize,
    /// Its lighting layer.
    pub layer: Layer,
    /// Its name, as the model's documentation writes it.
    pub name: &'static str,
    /// The lamp it comes from, for per-lamp terms.
    pub lamp: Option<usize>,
    /// The path vertex it was gathered at (0: the camera ray's hit), for a model that
    /// follows paths itself.
    pub vertex: Option<u32>,
    /// Its value: the light it adds to the ray's.
    pub value: Rgb,
}

/// One sample of the pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampleRecord {
    /// Its camera ray (`None`: the sample lies outside a fisheye's circle, black).
    pub ray: Option<usize>,
    /// Its colour as the pixel's mean takes it (black when it was not finite).
    pub value: Rgb,
    /// False when the traced colour was NaN or infinite (counted in `--stats`).
    pub finite: bool,
}

/// The record of one pixel: every sample's ray tree and terms, in the order traced.
#[derive(Clone, Debug, Default)]
pub struct Record {
    /// Every ray, parents before children.
    pub rays: Vec<RayRecord>,
    /// Every term.
    pub terms: Vec<TermRecord>,
    /// Every sample.
    pub samples: Vec<SampleRecord>,
    /// The rays being traced, innermost last (`None`: a ray not kept).
    stack: Vec<Option<usize>>,
    /// The role of the next ray [`begin`](Self::begin) sees (set by the context that
    /// traces it); `None`: a camera ray.
    pending: Option<Role>,
    /// Keep only the camera rays and their terms (the layers of `--aov`), not the tree.
    camera_only: bool,
}

/// Where a hit's terms start, to scale or sum them afterwards.
#[derive(Clone, Copy, Debug)]
pub(super) struct Mark {
    terms: usize,
    ray: Option<usize>,
}

impl Record {
    /// A record of the whole tree, for `rta inspect`.
    pub fn tree() -> Record {
        Record::default()
    }

    /// A record of the camera rays and their terms only, for image layers.
    pub fn camera_only() -> Record {
        Record { camera_only: true, ..Record::default() }
    }

    /// Forgets everything (the next pixel).
    pub fn clear(&mut self) {
        self.rays.clear();
        self.terms.clear();
        self.samples.clear();
        self.stack.clear();
        self.pending = None;
    }

    /// The terms of ray `ray`, in order.
    pub fn terms_of(&self, ray: usize) -> impl Iterator<Item = &TermRecord> {
        self.terms.iter().filter(move |t| t.ray == ray)
    }

    /// The rays spawned by ray `ray`, in order.
    pub fn children_of(&self, ray: usize) -> impl Iterator<Item = (usize, &RayRecord)> {
        self.rays.iter().enumerate().filter(move |(_, r)| r.parent == Some(ray))
    }

    /// The pixel's value in each lighting layer ([`Layer::ALL`]'s order): the mean over
    /// its samples of their camera rays' terms, as [`Tracer::pixel`](super::Tracer::pixel)
    /// takes the mean of their colours. A sample that was not finite adds nothing, as it
    /// adds nothing to the pixel.
    pub fn layers(&self) -> [Rgb; Layer::ALL.len()] {
        let mut sum = [Rgb::ZERO; Layer::ALL.len()];
        // A sample that was not finite is rare: only then are its rays looked up.
        let dropped: Vec<usize> =
            self.samples.iter().filter(|s| !s.finite).filter_map(|s| s.ray).collect();
        for t in &self.terms {
            if self.rays[t.ray].depth == 0 && !dropped.contains(&t.ray) {
                sum[t.layer.index()] += t.value;
            }
        }
        let n = self.samples.len().max(1) as f64;
        sum.map(|s| s / n)
    }

    fn top(&self) -> Option<usize> {
        self.stack.last().copied().flatten()
    }

    fn keeps(&self, depth: u32) -> bool {
        !self.camera_only || depth == 0
    }

    /// A ray starts being traced.
    pub(super) fn begin(&mut self, ray: &Ray, depth: u32, weight: f64) {
        let role = self.pending.take().unwrap_or(Role::Camera);
        let kept = self.keeps(depth).then(|| {
            self.rays.push(RayRecord {
                parent: self.top(),
                role,
                depth,
                origin: ray.origin,
                dir: ray.dir,
                weight,
                hit: None,
                lamp: None,
                t_max: None,
                shadow: None,
                stop: None,
                value: None,
            });
            self.rays.len() - 1
        });
        self.stack.push(kept);
    }

    /// The ray being traced met `hit`.
    pub(super) fn hit(&mut self, scene: &Scene, hit: &SurfaceHit) {
        if let Some(r) = self.top() {
            self.rays[r].hit = Some(HitRecord::of(scene, hit));
        }
    }

    /// The ray being traced stops for `why` (met the sky, an emitter), with `lamp`.
    pub(super) fn stop(&mut self, why: Stop, lamp: Option<usize>) {
        if let Some(r) = self.top() {
            self.rays[r].stop = Some(why);
            self.rays[r].lamp = self.rays[r].lamp.or(lamp);
        }
    }

    /// The ray being traced is done and brought back `value`.
    pub(super) fn end(&mut self, value: Rgb) {
        if let Some(Some(r)) = self.stack.pop() {
            self.rays[r].value = Some(value);
        }
    }

    /// The next ray traced is a secondary ray of `role`.
    pub(super) fn next_role(&mut self, role: Role) {
        self.pending = Some(role);
    }

    /// A ray of `role` that was not traced (depth limit, adaptive cutoff), or a ray a
    /// model cast itself (a path segment, a shadow ray), as a child of the current ray.
    pub(super) fn leaf(&mut self, leaf: RayRecord) {
        if self.keeps(leaf.depth) && self.top().is_some() {
            self.rays.push(RayRecord { parent: self.top(), ..leaf });
        }
    }

    /// The last ray recorded, if it is a child of the current ray: a path segment whose
    /// path has just ended.
    pub(super) fn stop_last_child(&mut self, why: Stop) {
        let top = self.top();
        match self.rays.last_mut() {
            Some(r) if top.is_some() && r.parent == top && r.role == Role::Segment => {
                r.stop = Some(why)
            }
            _ => self.stop(why, None),
        }
    }

    /// Where the current ray's terms recorded from now on start.
    pub(super) fn mark(&self) -> Mark {
        Mark { terms: self.terms.len(), ray: self.top() }
    }

    /// The sum of the current ray's terms since `mark`.
    pub(super) fn sum_since(&self, mark: Mark) -> Rgb {
        self.terms[mark.terms..].iter().filter(|t| Some(t.ray) == mark.ray).map(|t| t.value).sum()
    }

    /// Scales the current ray's terms since `mark` by `f` (a Gouraud corner's weight,
    /// the atmosphere's clear fraction, absorption inside glass).
    pub(super) fn scale_since(&mut self, mark: Mark, f: Rgb) {
        for t in &mut self.terms[mark.terms..] {
            if Some(t.ray) == mark.ray {
                t.value *= f;
            }
        }
    }

    /// Records a term of the current ray, unless it is zero (a term a hit does not have:
    /// no lights to sample, a lobe without a specular part).
    fn term(&mut self, t: TermRecord) {
        if t.value == Rgb::ZERO {
            return;
        }
        if let Some(ray) = self.top() {
            self.terms.push(TermRecord { ray, ..t });
        }
    }

    /// A sample starts.
    pub(super) fn begin_sample(&mut self) {
        self.stack.clear();
        self.pending = None;
    }

    /// A sample ended with `value` (its camera ray the last one begun at depth 0).
    pub(super) fn end_sample(&mut self, traced: bool, value: Rgb, finite: bool) {
        let ray = if traced { self.rays.iter().rposition(|r| r.parent.is_none()) } else { None };
        self.samples.push(SampleRecord { ray, value, finite });
    }
}

/// What a model records its terms through: a handle lent by
/// [`Context::terms`](super::Context::terms), which a closure given to
/// [`Context::for_each_lamp`](super::Context::for_each_lamp) can keep (it is `Copy` and
/// borrows the record, not the context). Each method returns the value it records.
#[derive(Clone, Copy, Debug, Default)]
pub struct Terms<'r>(pub(super) Option<&'r RefCell<Record>>);

impl Terms<'_> {
    /// True when terms are being recorded (a model may skip work only a record needs).
    pub fn recording(self) -> bool {
        self.0.is_some()
    }

    /// Records the term `name` of `layer` with `value`, and returns `value`.
    #[inline(always)]
    pub fn add(self, layer: Layer, name: &'static str, value: Rgb) -> Rgb {
        if let Some(r) = self.0 {
            record(r, TermRecord { ray: 0, layer, name, lamp: None, vertex: None, value });
        }
        value
    }

    /// Records the term `name` of `layer` coming from lamp `lamp` (a
    /// [`LampLight::index`](super::LampLight::index)), and returns `value`.
    #[inline(always)]
    pub fn lamp(self, layer: Layer, name: &'static str, lamp: usize, value: Rgb) -> Rgb {
        if let Some(r) = self.0 {
            let lamp = Some(lamp);
            record(r, TermRecord { ray: 0, layer, name, lamp, vertex: None, value });
        }
        value
    }

    /// Records the term `name` of `layer` gathered at path vertex `vertex`, and returns
    /// `value`.
    #[inline(always)]
    pub fn vertex(self, layer: Layer, name: &'static str, vertex: u32, value: Rgb) -> Rgb {
        if let Some(r) = self.0 {
            let vertex = Some(vertex);
            record(r, TermRecord { ray: 0, layer, name, lamp: None, vertex, value });
        }
        value
    }

    /// Says why the path a model follows itself ended (on its last segment).
    pub fn path_end(self, why: Stop) {
        if let Some(r) = self.0 {
            r.borrow_mut().stop_last_child(why);
        }
    }

    /// Scales the terms the current hit recorded since `mark` by `f` (a model that
    /// multiplies its whole sum, say by absorption).
    pub fn scale_since(self, mark: TermsMark, f: Rgb) {
        if let (Some(r), Some(m)) = (self.0, mark.0) {
            r.borrow_mut().scale_since(m, f);
        }
    }

    /// Where the current hit's terms recorded from now on start.
    pub fn mark(self) -> TermsMark {
        TermsMark(self.0.map(|r| r.borrow().mark()))
    }
}

/// Records `t` in `r`: out of the way of the render, which never comes here (a call
/// kept out of line leaves a model's formula as compact as it was without the record).
#[cold]
#[inline(never)]
fn record(r: &RefCell<Record>, t: TermRecord) {
    r.borrow_mut().term(t);
}

/// A place in the current hit's terms ([`Terms::mark`]).
#[derive(Clone, Copy, Debug)]
pub struct TermsMark(Option<Mark>);
