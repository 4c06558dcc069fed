//! The light buffer (Haines & Greenberg, "The Light Buffer: a Shadow-Testing
//! Accelerator", IEEE CG&A 1986): for each lamp, which primitives can stand between
//! it and a point seen from it in a given direction.
//!
//! Shadow rays are most of the rays of the thesis's scenes (two per hit point with two
//! lamps), and every one of them used to be tested against every primitive. All the
//! shadow rays towards one lamp meet at the lamp, so the primitives that can block them
//! are known per *direction from the lamp*. The directions are cut into the cells of a
//! cube around the lamp (6 faces × `res` × `res`); each cell lists, in scene order, the
//! primitives whose bounding ball's cone, seen from the lamp, overlaps the cell's cone.
//! A shadow ray looks up its cell and tests only those.
//!
//! **Same answer, to the bit.** A primitive left out of a cell cannot meet any segment
//! from the lamp in that cell's directions (its ball's cone misses the cell's cone by a
//! margin of 1e-7 rad, far above the rounding of the lookup), so its `intersect` would
//! have returned `None`. The listed ones are tested in scene order with the same rules
//! as [`Scene::transmittance`] (the floor first, the first opaque blocker ends the
//! search, transparent colours multiply in scene order), so the result is the same
//! colour. Primitives without a bounding ball (infinite cylinders), and balls that hold
//! the lamp, are in every cell.
//!
//! The same idea serves the other rays of such a scene:
//!
//! - **Camera rays** all start at the eye: per block of 8 × 8 pixels, the primitives
//!   whose cone meets the block's cone of directions (`LightBuffers::camera_candidates`),
//!   looked up once per pixel by its integer coordinates.
//! - **Mirror and glass rays** start on the surface of the object they leave: around
//!   each such object's ball, cells whose lists hold what a ray from anywhere in the
//!   ball can meet (`LightBuffers::closest_from`).
//! - **Shadow rays of neighbouring points** fall in the same cell: the last cell's cone is
//!   tested first (no division), with the last blocker (`ShadowMemo`).
//! - **Anything else** in a scene of at most `FLAT_PRIMITIVES` objects loops over every
//!   primitive's quick-rejection ball (`BoundingBalls`) instead of walking the BVH.

mod balls;
mod cells;
#[cfg(test)]
mod tests;

use crate::primitives::Primitive;
use crate::ray::Ray;
use crate::scene::{HitId, Query, Scene};
use crate::trace::accel::SceneIndex;
use crate::Rgb;
use balls::BoundingBalls;
use cells::{cube_cells, Cell, EyeGrid, LightBuffer};
use glam::DVec3;
use std::sync::OnceLock;

/// Light buffers for every lamp of a scene.
///
/// And one for the eye: every camera ray starts there, so the primitives a camera ray
/// can meet are known by its direction too ([`LightBuffers::closest`]), and, finer, by
/// the block of pixels it leaves through ([`LightBuffers::camera_candidates`]).
/// Secondary rays of a small scene go through [`BoundingBalls`], the thesis's loop over every
/// primitive with the quick rejections done four primitives at a time.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct LightBuffers {
    lamps: Vec<LightBuffer>,
    eye: Option<LightBuffer>,
    /// The scene holds only the thesis's quadrics, standing still, at most
    /// [`MAX_PRIMITIVES`] of them: what every structure here assumes.
    thesis_like: bool,
    /// Every object, for the flat loop of a small scene (at most [`FLAT_PRIMITIVES`]).
    flat: Option<BoundingBalls>,
    /// `0, 1, …, n − 1`: the candidates of a shadow ray in a scene too small for lamp
    /// buffers (fewer than [`MIN_PRIMITIVES`]).
    all: Vec<u32>,
    /// The camera's candidates per block of pixels, for the image size first asked.
    grid: OnceLock<EyeGrid>,
    /// Per object of a small scene: the cells for the rays that leave it, if it
    /// reflects or transmits ([`LightBuffers::closest_from`]); each built when a ray
    /// first leaves that object, so a render pays only for the mirrors it sees.
    objects: Vec<OnceLock<Option<ObjectBuffer>>>,
    /// The cube cells of every object's buffer, made with the first of them.
    object_cells: OnceLock<Vec<Cell>>,
}

/// The cells around an object's bounding ball for the rays spawned on its surface.
#[derive(Clone, Debug, Default, PartialEq)]
struct ObjectBuffer {
    /// Rays whose origin lies within this squared distance of the apex may use the cells.
    limit2: f64,
    cells: LightBuffer,
}

/// Cells per cube-face side of an [`ObjectBuffer`]: coarser than a lamp's, since a
/// neighbour seen from a mirror ball spans a wide angle anyway, and there is one buffer
/// per mirror.
const OBJECT_RES: usize = 16;

/// Largest number of primitives for which buffers are built; beyond it the cells would
/// cost more to build than they save without a hierarchy, and shadow rays use
/// [`Scene::transmittance`].
pub(crate) const MAX_PRIMITIVES: usize = 4096;

/// Fewest primitives for which buffers are built: looking up a cell costs about as
/// much as testing three or four primitives, so a scene with fewer tests them all.
pub(crate) const MIN_PRIMITIVES: usize = 5;

/// Largest number of primitives for which rays that do not start at the eye loop over
/// every primitive ([`BoundingBalls`]) rather than walk the scene's BVH: a quick rejection costs
/// a few instructions per primitive, four at a time, and a BVH walk of a few dozen
/// primitives costs more than that loop (measured on `pcrt`: ~1 700 instructions per
/// mirror ray through the BVH of 22 primitives against ~400 for the loop).
pub(crate) const FLAT_PRIMITIVES: usize = 64;

/// Side, in pixels, of the square blocks of [`LightBuffers::camera_candidates`].
pub(crate) const EYE_BLOCK: u32 = 8;

impl LightBuffers {
    /// The buffers of `scene`'s lamps and eye (none when the scene has fewer than
    /// [`MIN_PRIMITIVES`] or more than [`MAX_PRIMITIVES`], or anything but the thesis's
    /// quadrics standing still), and its flat loop when it has at most
    /// [`FLAT_PRIMITIVES`].
    pub(crate) fn new(scene: &Scene) -> LightBuffers {
        let n = scene.objects.len();
        // The cells bound the thesis's quadrics at rest; scenes with meshes, planes,
        // finite cylinders or moving objects go through the scene's BVH instead.
        let thesis_like = n <= MAX_PRIMITIVES
            && scene.objects.iter().all(|o| {
                matches!(
                    o.shape,
                    Primitive::Sphere(_) | Primitive::Ellipsoid(_) | Primitive::Cylinder(_)
                ) && o.velocity == DVec3::ZERO
            });
        if !thesis_like {
            return LightBuffers::default();
        }
        let flat = (n <= FLAT_PRIMITIVES).then(|| BoundingBalls::new(scene));
        if n < MIN_PRIMITIVES {
            return LightBuffers {
                thesis_like,
                flat,
                all: (0..n as u32).collect(),
                ..LightBuffers::default()
            };
        }
        let res = if n <= 64 { 32 } else { 16 };
        // The cells' cones are the same around every apex: computed once.
        let cells = cube_cells(res);
        let objects = if n <= FLAT_PRIMITIVES {
            (0..n).map(|_| OnceLock::new()).collect()
        } else {
            Vec::new()
        };
        LightBuffers {
            lamps: scene
                .lamps
                .iter()
                .map(|l| LightBuffer::new(scene, l.position, 0.0, res, &cells))
                .collect(),
            eye: Some(LightBuffer::new(scene, scene.camera.eye, 0.0, res, &cells)),
            thesis_like,
            flat,
            all: Vec::new(),
            grid: OnceLock::new(),
            objects,
            object_cells: OnceLock::new(),
        }
    }

    /// The primitives a camera ray through any point of pixel `(i, j)` of an `nx × ny`
    /// image can meet, in scene order: those whose bounding ball's cone, seen from the
    /// eye, overlaps the cone of the pixel's block of [`EYE_BLOCK`]² pixels (with the
    /// cells' margin). One lookup serves every sample of the pixel, and the lists are
    /// far shorter than the eye's cube cells (a block of a 1024-pixel-high image spans
    /// a fraction of a degree). `None` when the scene has no such lists (see
    /// [`LightBuffers::new`]), for a camera with a lens or another projection than the
    /// perspective (whose blocks are not cones from the eye), and for an image size other
    /// than the first one asked (the blocks are built for that one, on first use).
    pub(crate) fn camera_candidates(
        &self,
        scene: &Scene,
        i: u32,
        j: u32,
        nx: u32,
        ny: u32,
    ) -> Option<&[u32]> {
        let pinhole = scene.camera.projection == crate::camera::Projection::Perspective
            && scene.camera.aperture <= 0.0;
        if !self.thesis_like || !pinhole || nx == 0 || ny == 0 {
            return None;
        }
        let grid = self.grid.get_or_init(|| EyeGrid::new(scene, nx, ny));
        if (grid.nx, grid.ny) != (nx, ny) || i >= nx || j >= ny {
            return None;
        }
        let c = ((j / EYE_BLOCK) * grid.cols + i / EYE_BLOCK) as usize;
        Some(&grid.items[grid.start[c] as usize..grid.start[c + 1] as usize])
    }

    /// The nearest thing along the camera ray `ray` closer than `t_max`, testing only
    /// `candidates` (from [`LightBuffers::camera_candidates`] for the pixel the ray
    /// leaves through): exactly [`Scene::closest`]'s answer.
    pub(crate) fn closest_among(
        &self,
        scene: &Scene,
        candidates: &[u32],
        ray: &Ray,
        t_max: f64,
        see_lamps: bool,
    ) -> Option<(f64, HitId)> {
        if !ray.is_valid() {
            return None;
        }
        let mut best: Option<(f64, HitId)> = None;
        let mut t_best = t_max;
        for &n in candidates {
            if let Some(t) = scene.objects[n as usize].shape.shape().intersect(ray, t_best) {
                t_best = t;
                best = Some((t, HitId::Object(n)));
            }
        }
        scene.floor_and_lamps(ray, best, t_best, see_lamps)
    }

    /// [`closest_among`](Self::closest_among) for each of several camera rays through
    /// one pixel (`found[l]` for `rays[l]`, no `t_max`): each candidate is tested against
    /// every ray in turn, so that the processor works on the rays' independent tests
    /// at once. Each ray meets the candidates in the same order as alone: the same
    /// answers.
    pub(crate) fn closest_among_each(
        &self,
        scene: &Scene,
        candidates: &[u32],
        rays: &[Ray],
        see_lamps: bool,
        found: &mut [Option<(f64, HitId)>],
    ) {
        let found = &mut found[..rays.len()];
        let mut t_best = [f64::INFINITY; 4];
        let t_best = &mut t_best[..rays.len().min(4)];
        if rays.len() > 4 || rays.iter().any(|r| !r.is_valid()) {
            for (ray, f) in rays.iter().zip(found) {
                *f = self.closest_among(scene, candidates, ray, f64::INFINITY, see_lamps);
            }
            return;
        }
        found.fill(None);
        for &n in candidates {
            let shape = &scene.objects[n as usize].shape;
            for ((ray, t_best), f) in rays.iter().zip(t_best.iter_mut()).zip(found.iter_mut()) {
                if let Some(t) = shape.shape().intersect(ray, *t_best) {
                    *t_best = t;
                    *f = Some((t, HitId::Object(n)));
                }
            }
        }
        for ((ray, &t_best), f) in rays.iter().zip(t_best.iter()).zip(found.iter_mut()) {
            *f = scene.floor_and_lamps(ray, *f, t_best, see_lamps);
        }
    }

    /// The nearest thing along `ray` closer than `t_max`: exactly [`Scene::closest`]'s
    /// answer. When the ray starts at the eye, only the primitives its direction can
    /// meet are tested (in scene order, with the same tie rule: the lower index keeps a
    /// tie); any other ray goes through the flat loop of a small scene, else to
    /// [`Scene::closest`].
    pub(crate) fn closest(
        &self,
        index: &SceneIndex<'_>,
        ray: &Ray,
        t_max: f64,
        see_lamps: bool,
    ) -> Option<(f64, HitId)> {
        let scene = index.scene;
        match (self.eye.as_ref().filter(|e| e.apex == ray.origin), &self.flat) {
            (Some(eye), _) => {
                self.closest_among(scene, eye.candidates(ray.dir), ray, t_max, see_lamps)
            }
            (None, Some(flat)) => flat.closest(scene, ray, t_max, see_lamps),
            (None, None) => index.closest(&Query::new(ray).within(t_max).seeing_lamps(see_lamps)),
        }
    }

    /// [`closest`](Self::closest) for a ray spawned on the surface of object `from` (a
    /// mirror or glass ray): when that object has cells and the ray starts within its
    /// bounding ball, only the primitives the ray's direction can meet from anywhere in
    /// the ball are tested. Exactly [`Scene::closest`]'s answer.
    pub(crate) fn closest_from(
        &self,
        index: &SceneIndex<'_>,
        from: Option<u32>,
        ray: &Ray,
        t_max: f64,
        see_lamps: bool,
    ) -> Option<(f64, HitId)> {
        let scene = index.scene;
        match from.and_then(|k| self.object_buffer(scene, k as usize)) {
            Some(b) if (ray.origin - b.cells.apex).length_squared() <= b.limit2 => {
                self.closest_among(scene, b.cells.candidates(ray.dir), ray, t_max, see_lamps)
            }
            _ => self.closest(index, ray, t_max, see_lamps),
        }
    }

    /// How much of lamp `lamp`'s light passes along the shadow ray `ray` (which runs
    /// towards the lamp) up to `t_max`: exactly [`Scene::transmittance`]'s answer.
    /// `from_lamp` is any vector from the lamp towards the ray's origin (`−ray.dir`, or
    /// the unnormalized vector the ray was made from: the cell is found without waiting
    /// for the normalization).
    pub(crate) fn transmittance(
        &self,
        index: &SceneIndex<'_>,
        lamp: usize,
        from_lamp: DVec3,
        ray: &Ray,
        t_max: f64,
        refraction: bool,
    ) -> Rgb {
        self.shadow(index, lamp, from_lamp, ray, t_max, refraction, &mut ShadowMemo::default())
    }

    /// [`transmittance`](Self::transmittance) with what the previous shadow rays towards
    /// this lamp left in `memo`: the primitive that blocked the lamp last is tried first,
    /// and the last cell is used again when this ray's direction lies in its cone. Both
    /// give the same answer: an opaque primitive on the segment makes it black whatever
    /// else lies there, and a cell's list holds every primitive any direction of its
    /// cone can meet.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn shadow(
        &self,
        index: &SceneIndex<'_>,
        lamp: usize,
        from_lamp: DVec3,
        ray: &Ray,
        t_max: f64,
        refraction: bool,
        memo: &mut ShadowMemo,
    ) -> Rgb {
        let scene = index.scene;
        let valid = ray.is_valid();
        if let Some(o) = memo.blocker.and_then(|k| scene.objects.get(k as usize)) {
            let opaque = !(refraction && o.material.surface.is_transparent());
            if opaque && valid && o.shape.shape().intersect(ray, t_max).is_some() {
                return Rgb::ZERO;
            }
        }
        let candidates = match self.lamps.get(lamp) {
            Some(buffer) => buffer.candidates_near(from_lamp, memo),
            // A scene too small for buffers tests every primitive, in the same loop.
            None if !self.all.is_empty() => &self.all,
            None => return index.transmittance(&Query::new(ray).within(t_max), refraction),
        };
        if !valid {
            return Rgb::ZERO;
        }
        if scene.floor.as_ref().and_then(|f| f.intersect(ray, t_max)).is_some() {
            return Rgb::ZERO;
        }
        let mut through = Rgb::ONE;
        for &k in candidates {
            let o = &scene.objects[k as usize];
            if o.shape.shape().intersect(ray, t_max).is_some() {
                if refraction && o.material.surface.is_transparent() {
                    through *= o.material.colour;
                } else {
                    memo.blocker = Some(k);
                    return Rgb::ZERO;
                }
            }
        }
        through
    }
}

impl LightBuffers {
    /// The buffer of object `k` (built on first use), if it spawns secondary rays
    /// (mirrors, mixed and glass surfaces with a bounding ball): apex at the ball's
    /// centre. A ray from such an object starts on its surface, within a radius `r`
    /// (plus rounding) of the centre; the cells widen every bound by `r·(1 + 10⁻⁶)`,
    /// and a ray is let use them only when it starts within `r·(1 + 10⁻⁶)·(1 − 10⁻⁹)`
    /// of the centre.
    fn object_buffer(&self, scene: &Scene, k: usize) -> Option<&ObjectBuffer> {
        let slot = self.objects.get(k)?;
        slot.get_or_init(|| {
            let o = scene.objects.get(k)?;
            let s = o.material.surface;
            if !(s.reflects() || s.is_transparent()) {
                return None;
            }
            let (apex, r) = match o.shape {
                Primitive::Sphere(b) => (b.centre, b.radius),
                Primitive::Ellipsoid(e) => (e.centre, e.radii.max_element()),
                _ => return None,
            };
            let cells = self.object_cells.get_or_init(|| cube_cells(OBJECT_RES));
            let spread = r * (1.0 + 1e-6);
            let limit2 = spread * spread * (1.0 - 1e-9);
            Some(ObjectBuffer {
                limit2,
                cells: LightBuffer::new(scene, apex, spread, OBJECT_RES, cells),
            })
        })
        .as_ref()
    }
}

/// What the shadow rays towards one lamp remember from one ray to the next (the
/// shadow rays of a pixel's samples leave nearly the same point): the last opaque
/// blocker (POV-Ray's shadow cache) and the last cell, with its cone, so that a ray in
/// the same cone finds its list without the division and rounding of `cell_of`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ShadowMemo {
    /// The primitive that blocked the lamp last, if any.
    blocker: Option<u32>,
    /// The last cell's list, `items[first..end]` (`end == 0`: no cell yet).
    first: u32,
    end: u32,
    /// The last cell's axis and the squared cosine of its half-angle (its cone without
    /// the margin: a direction found inside it, even with a few roundings, is well
    /// inside the cone its list was made for).
    axis: DVec3,
    cos2: f64,
}

impl Default for ShadowMemo {
    fn default() -> ShadowMemo {
        ShadowMemo { blocker: None, first: 0, end: 0, axis: DVec3::ZERO, cos2: f64::INFINITY }
    }
}
