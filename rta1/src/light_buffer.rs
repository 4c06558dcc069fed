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
//!   whose cone meets the block's cone of directions ([`LightBuffers::camera_candidates`]),
//!   looked up once per pixel by its integer coordinates.
//! - **Mirror and glass rays** start on the surface of the object they leave: around
//!   each such object's ball, cells whose lists hold what a ray from anywhere in the
//!   ball can meet ([`LightBuffers::closest_from`]).
//! - **Shadow rays of neighbouring points** fall in the same cell: the last cell's cone is
//!   tested first (no division), with the last blocker ([`ShadowMemo`]).
//! - **Anything else** in a scene of at most [`FLAT_PRIMITIVES`] objects loops over every
//!   primitive's quick-rejection ball ([`Balls`]) instead of walking the BVH.

use crate::quadric::{ball_r2, misses_ball_parts};
use crate::ray::Ray;
use crate::scene::{HitId, Primitive, Scene};
use crate::Rgb;
use glam::DVec3;
use std::sync::OnceLock;

/// Light buffers for every lamp of a scene.
///
/// And one for the eye: every camera ray starts there, so the primitives a camera ray
/// can meet are known by its direction too ([`LightBuffers::closest`]), and, finer, by
/// the block of pixels it leaves through ([`LightBuffers::camera_candidates`]).
/// Secondary rays of a small scene go through [`Balls`], the thesis's loop over every
/// primitive with the quick rejections done four primitives at a time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LightBuffers {
    lamps: Vec<LightBuffer>,
    eye: Option<LightBuffer>,
    /// The scene holds only the thesis's quadrics, standing still, at most
    /// [`MAX_PRIMITIVES`] of them: what every structure here assumes.
    thesis_like: bool,
    /// Every object, for the flat loop of a small scene (at most [`FLAT_PRIMITIVES`]).
    flat: Option<Balls>,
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
pub const MAX_PRIMITIVES: usize = 4096;

/// Fewest primitives for which buffers are built: looking up a cell costs about as
/// much as testing three or four primitives, so a scene with fewer tests them all.
pub const MIN_PRIMITIVES: usize = 5;

/// Largest number of primitives for which rays that do not start at the eye loop over
/// every primitive ([`Balls`]) rather than walk the scene's BVH: a quick rejection costs
/// a few instructions per primitive, four at a time, and a BVH walk of a few dozen
/// primitives costs more than that loop (measured on `pcrt`: ~1 700 instructions per
/// mirror ray through the BVH of 22 primitives against ~400 for the loop).
pub const FLAT_PRIMITIVES: usize = 64;

/// Side, in pixels, of the square blocks of [`LightBuffers::camera_candidates`].
pub const EYE_BLOCK: u32 = 8;

impl LightBuffers {
    /// The buffers of `scene`'s lamps and eye (none when the scene has fewer than
    /// [`MIN_PRIMITIVES`] or more than [`MAX_PRIMITIVES`], or anything but the thesis's
    /// quadrics standing still), and its flat loop when it has at most
    /// [`FLAT_PRIMITIVES`].
    pub fn new(scene: &Scene) -> LightBuffers {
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
        let flat = (n <= FLAT_PRIMITIVES).then(|| Balls::new(scene));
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
    /// [`LightBuffers::new`]), for a camera with a lens, and for an image size other
    /// than the first one asked (the blocks are built for that one, on first use).
    pub fn camera_candidates(
        &self,
        scene: &Scene,
        i: u32,
        j: u32,
        nx: u32,
        ny: u32,
    ) -> Option<&[u32]> {
        if !self.thesis_like || scene.camera.aperture > 0.0 || nx == 0 || ny == 0 {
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
    pub fn closest_among(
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
    pub fn closest_among_each(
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
            let shape = scene.objects[n as usize].shape;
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
    pub fn closest(
        &self,
        scene: &Scene,
        ray: &Ray,
        t_max: f64,
        see_lamps: bool,
    ) -> Option<(f64, HitId)> {
        match (self.eye.as_ref().filter(|e| e.apex == ray.origin), &self.flat) {
            (Some(eye), _) => {
                self.closest_among(scene, eye.candidates(ray.dir), ray, t_max, see_lamps)
            }
            (None, Some(flat)) => flat.closest(scene, ray, t_max, see_lamps),
            (None, None) => scene.closest(ray, t_max, see_lamps),
        }
    }

    /// [`closest`](Self::closest) for a ray spawned on the surface of object `from` (a
    /// mirror or glass ray): when that object has cells and the ray starts within its
    /// bounding ball, only the primitives the ray's direction can meet from anywhere in
    /// the ball are tested. Exactly [`Scene::closest`]'s answer.
    pub fn closest_from(
        &self,
        scene: &Scene,
        from: u32,
        ray: &Ray,
        t_max: f64,
        see_lamps: bool,
    ) -> Option<(f64, HitId)> {
        match self.object_buffer(scene, from as usize) {
            Some(b) if (ray.origin - b.cells.apex).length_squared() <= b.limit2 => {
                self.closest_among(scene, b.cells.candidates(ray.dir), ray, t_max, see_lamps)
            }
            _ => self.closest(scene, ray, t_max, see_lamps),
        }
    }

    /// How much of lamp `lamp`'s light passes along the shadow ray `ray` (which runs
    /// towards the lamp) up to `t_max`: exactly [`Scene::transmittance`]'s answer.
    /// `from_lamp` is any vector from the lamp towards the ray's origin (`−ray.dir`, or
    /// the unnormalized vector the ray was made from: the cell is found without waiting
    /// for the normalization).
    pub fn transmittance(
        &self,
        scene: &Scene,
        lamp: usize,
        from_lamp: DVec3,
        ray: &Ray,
        t_max: f64,
        refraction: bool,
    ) -> Rgb {
        self.shadow(scene, lamp, from_lamp, ray, t_max, refraction, &mut ShadowMemo::default())
    }

    /// [`transmittance`](Self::transmittance) with what the previous shadow rays towards
    /// this lamp left in `memo`: the primitive that blocked the lamp last is tried first,
    /// and the last cell is used again when this ray's direction lies in its cone. Both
    /// give the same answer: an opaque primitive on the segment makes it black whatever
    /// else lies there, and a cell's list holds every primitive any direction of its
    /// cone can meet.
    #[allow(clippy::too_many_arguments)]
    pub fn shadow(
        &self,
        scene: &Scene,
        lamp: usize,
        from_lamp: DVec3,
        ray: &Ray,
        t_max: f64,
        refraction: bool,
        memo: &mut ShadowMemo,
    ) -> Rgb {
        let valid = ray.is_valid();
        if let Some(o) = scene.objects.get(memo.blocker as usize) {
            let opaque = !(refraction && o.material.surface.is_transparent());
            if opaque && valid && o.shape.shape().intersect(ray, t_max).is_some() {
                return Rgb::ZERO;
            }
        }
        let candidates = match self.lamps.get(lamp) {
            Some(buffer) => buffer.candidates_near(from_lamp, memo),
            // A scene too small for buffers tests every primitive, in the same loop.
            None if !self.all.is_empty() => &self.all,
            None => return scene.transmittance(ray, t_max, refraction),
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
                    memo.blocker = k;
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

/// Every cell of a cube of `res × res` cells per face, in [`cell_of`]'s order.
fn cube_cells(res: usize) -> Vec<Cell> {
    let mut cells = Vec::with_capacity(6 * res * res);
    for face in 0..6 {
        for j in 0..res {
            for i in 0..res {
                let (axis, beta) = cell_cone(face, i, j, res);
                cells.push(Cell::around(axis, beta));
            }
        }
    }
    cells
}

/// Every primitive's quick-rejection ball ([`crate::quadric`]'s `misses_ball`) in one
/// compact array: the loop over every primitive of a small scene, for rays that neither
/// start at the eye nor leave an object with cells. Only the primitives not rejected
/// get their full test, in scene order; the loop touches 48 bytes per primitive instead
/// of walking a tree.
///
/// **Same answer, to the bit.** The rejection is the very formula each primitive's
/// `intersect` starts with, on the same numbers in the same order
/// (`quadric::misses_ball_parts`): a primitive rejected here would have
/// returned `None` there. A cylinder's ball is its cross-section (its z components are
/// multiplied by 0, as its own test does); an ellipsoid flatter than its test's limit
/// gets an infinite ball, never rejected. (Testing four balls at a time in `[f64; 4]`
/// lanes was tried: the compiler vectorizes it, but with the lists this short it saved
/// nothing measurable, so the plain loop stays.)
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Balls {
    balls: Vec<Ball>,
}

/// A ball: centre, weight of the z components (1, or 0 for a cylinder) and the
/// widened squared radius.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Ball {
    centre: [f64; 3],
    zw: f64,
    r2: f64,
}

impl Balls {
    /// The balls of `scene`'s objects, which must all be spheres, ellipsoids or
    /// cylinders (see [`LightBuffers::new`]); anything else gets a ball never rejected.
    pub fn new(scene: &Scene) -> Balls {
        let ball = |o: &crate::scene::Object| {
            let (centre, zw, r2) = match o.shape {
                Primitive::Sphere(s) => (s.centre, 1.0, ball_r2(s.radius)),
                Primitive::Ellipsoid(e) => {
                    let big = e.radii.max_element();
                    // The ellipsoid's own test skips the ball beyond 10⁴ : 1.
                    let r2 = if big <= 1e4 * e.radii.min_element() {
                        ball_r2(big)
                    } else {
                        f64::INFINITY
                    };
                    (e.centre, 1.0, r2)
                }
                Primitive::Cylinder(c) => (c.centre, 0.0, ball_r2(c.radius)),
                _ => (DVec3::ZERO, 1.0, f64::INFINITY),
            };
            Ball { centre: centre.to_array(), zw, r2 }
        };
        Balls { balls: scene.objects.iter().map(ball).collect() }
    }

    /// The nearest thing along `ray` closer than `t_max`: exactly [`Scene::closest`]'s
    /// answer (the loop of [`Scene::closest_brute_force`], which the BVH is tested to
    /// equal).
    pub fn closest(
        &self,
        scene: &Scene,
        ray: &Ray,
        t_max: f64,
        see_lamps: bool,
    ) -> Option<(f64, HitId)> {
        if !ray.is_valid() {
            return None;
        }
        let (o, d) = (ray.origin, ray.dir);
        let mut best: Option<(f64, HitId)> = None;
        let mut t_best = t_max;
        for (n, b) in self.balls.iter().enumerate() {
            // The primitive's own `misses_ball`: f = o − c and d, z components weighted.
            let f = [o.x - b.centre[0], o.y - b.centre[1], (o.z - b.centre[2]) * b.zw];
            if !misses_ball_parts(f, [d.x, d.y, d.z * b.zw], b.r2) {
                if let Some(t) = scene.objects[n].shape.shape().intersect(ray, t_best) {
                    t_best = t;
                    best = Some((t, HitId::Object(n as u32)));
                }
            }
        }
        scene.floor_and_lamps(ray, best, t_best, see_lamps)
    }
}

/// The camera's candidates per block of [`EYE_BLOCK`]² pixels of one image size.
#[derive(Clone, Debug, Default, PartialEq)]
struct EyeGrid {
    nx: u32,
    ny: u32,
    /// Blocks per row.
    cols: u32,
    /// Block `c` lists `items[start[c]..start[c + 1]]`.
    start: Vec<u32>,
    items: Vec<u32>,
}

impl EyeGrid {
    fn new(scene: &Scene, nx: u32, ny: u32) -> EyeGrid {
        let camera = &scene.camera;
        let covers: Vec<Cover> =
            scene.objects.iter().map(|o| Cover::of(&o.shape, camera.eye, 0.0)).collect();
        let (cols, rows) = (nx.div_ceil(EYE_BLOCK), ny.div_ceil(EYE_BLOCK));
        let mut start = Vec::with_capacity((cols * rows) as usize + 1);
        let mut items = Vec::new();
        for by in 0..rows {
            for bx in 0..cols {
                // The block's rays leave through the image-plane rectangle of its pixels;
                // their directions lie in the cone around the centre's direction that
                // holds the four corners' (the set of directions within an angle of an
                // axis meets the image plane in a convex region).
                let x0 = f64::from(bx * EYE_BLOCK);
                let x1 = f64::from(((bx + 1) * EYE_BLOCK).min(nx));
                let y0 = f64::from(by * EYE_BLOCK);
                let y1 = f64::from(((by + 1) * EYE_BLOCK).min(ny));
                let dir = |x: f64, y: f64| camera.ray(x, y, nx, ny).dir;
                let axis = dir(0.5 * (x0 + x1), 0.5 * (y0 + y1));
                let beta = [(x0, y0), (x1, y0), (x0, y1), (x1, y1)]
                    .iter()
                    .map(|&(x, y)| {
                        let c = dir(x, y);
                        axis.cross(c).length().atan2(axis.dot(c))
                    })
                    .fold(0.0, f64::max);
                let cell = Cell::around(axis, beta);
                start.push(items.len() as u32);
                items.extend(
                    (0..covers.len() as u32).filter(|&k| covers[k as usize].may_meet(&cell)),
                );
            }
        }
        start.push(items.len() as u32);
        EyeGrid { nx, ny, cols, start, items }
    }
}

/// What the shadow rays towards one lamp remember from one ray to the next (the
/// shadow rays of a pixel's samples leave nearly the same point): the last opaque
/// blocker (POV-Ray's shadow cache) and the last cell, with its cone, so that a ray in
/// the same cone finds its list without the division and rounding of `cell_of`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowMemo {
    /// The primitive that blocked the lamp last (`u32::MAX`: none).
    blocker: u32,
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
        ShadowMemo { blocker: u32::MAX, first: 0, end: 0, axis: DVec3::ZERO, cos2: f64::INFINITY }
    }
}

/// One lamp's cells.
#[derive(Clone, Debug, Default, PartialEq)]
struct LightBuffer {
    /// The lamp (or the eye) the directions start from.
    apex: DVec3,
    res: usize,
    /// Cell `c` lists `items[start[c]..start[c + 1]]`.
    start: Vec<u32>,
    items: Vec<u32>,
    /// Cell `c`'s unit axis and the squared cosine of its half-angle β (no margin).
    cones: Vec<(DVec3, f64)>,
}

/// Margin of the cone tests, in radians.
const MARGIN: f64 = 1e-7;

impl LightBuffer {
    /// The cells around `apex` for rays that start within `spread` of it: each
    /// primitive's bound is widened by `spread` (a ray from `p`, `|p − apex| ≤ spread`,
    /// that meets a bound of radius `r` runs parallel to a ray from the apex that meets
    /// the same bound widened to `r + spread`). 0 for a lamp or the eye.
    fn new(scene: &Scene, apex: DVec3, spread: f64, res: usize, cells: &[Cell]) -> LightBuffer {
        // What each primitive covers of the directions from the apex.
        let covers: Vec<Cover> =
            scene.objects.iter().map(|o| Cover::of(&o.shape, apex, spread)).collect();
        let mut start = Vec::with_capacity(cells.len() + 1);
        let mut items = Vec::new();
        for cell in cells {
            start.push(items.len() as u32);
            items.extend((0..covers.len() as u32).filter(|&k| covers[k as usize].may_meet(cell)));
        }
        start.push(items.len() as u32);
        let cones = cells.iter().map(|c| (c.axis, c.beta_cos * c.beta_cos)).collect();
        LightBuffer { apex, res, start, items, cones }
    }

    /// [`candidates`](Self::candidates), through `memo`: when `dir` lies in the cone
    /// of the cell found last, that cell's list (`d·a ≥ cos β·|d|`, squared: no square
    /// root, no division); otherwise the cell of `dir`, remembered.
    #[inline]
    fn candidates_near(&self, dir: DVec3, memo: &mut ShadowMemo) -> &[u32] {
        let along = dir.dot(memo.axis);
        if !(along > 0.0 && along * along >= memo.cos2 * dir.length_squared()) {
            let c = cell_of(dir, self.res);
            let (axis, cos2) = self.cones[c];
            (memo.first, memo.end, memo.axis, memo.cos2) =
                (self.start[c], self.start[c + 1], axis, cos2);
        }
        &self.items[memo.first as usize..memo.end as usize]
    }

    /// The primitives that may block light leaving the lamp along `dir`.
    #[inline]
    fn candidates(&self, dir: DVec3) -> &[u32] {
        let c = cell_of(dir, self.res);
        let (a, b) = (self.start[c] as usize, self.start[c + 1] as usize);
        &self.items[a..b]
    }
}

/// The directions from the apex in which a primitive may be met.
#[derive(Clone, Copy, Debug)]
enum Cover {
    /// Any direction (the apex is inside the primitive's bound, or it has none).
    All,
    /// The cone of a bounding ball: unit axis, half-angle α, sin α, cos α.
    Ball(DVec3, f64, f64, f64),
    /// An infinite z cylinder: directions whose azimuth lies within `half` of `azimuth`
    /// (the azimuth of the axis seen from the apex), i.e. whose vertical plane meets it.
    Wedge { azimuth: f64, half: f64 },
}

impl Cover {
    /// What `p`'s bound, widened by `spread`, covers of the directions from `apex`.
    fn of(p: &Primitive, apex: DVec3, spread: f64) -> Cover {
        let ball = |centre: DVec3, radius: f64| {
            let radius = radius + spread;
            let to = centre - apex;
            let d = to.length();
            if !(d > radius * (1.0 + 1e-6) + 1e-12) || !d.is_finite() {
                return Cover::All;
            }
            let alpha = (radius / d).asin();
            let (sin_a, cos_a) = alpha.sin_cos();
            Cover::Ball(to / d, alpha, sin_a, cos_a)
        };
        match p {
            Primitive::Sphere(s) => ball(s.centre, s.radius),
            Primitive::Ellipsoid(e) => ball(e.centre, e.radii.max_element()),
            Primitive::Cylinder(c) => {
                let to = (c.centre - apex).truncate();
                let d = to.length();
                let radius = c.radius + spread;
                if !(d > radius * (1.0 + 1e-6) + 1e-12) || !d.is_finite() {
                    return Cover::All;
                }
                Cover::Wedge { azimuth: to.y.atan2(to.x), half: (radius / d).asin() }
            }
            #[allow(unreachable_patterns)]
            _ => Cover::All,
        }
    }

    /// False only when no direction of `cell` meets the primitive (with a margin).
    fn may_meet(&self, cell: &Cell) -> bool {
        match *self {
            Cover::All => true,
            Cover::Ball(u, alpha, sin_a, cos_a) => {
                // angle(u, axis) ≤ α + β  ⇔  u·axis ≥ cos(α + β), for α + β < π.
                alpha + cell.half >= std::f64::consts::PI
                    || u.dot(cell.axis) >= cos_a * cell.cos - sin_a * cell.sin
            }
            Cover::Wedge { azimuth, half } => match cell.azimuths {
                None => true,
                Some((centre, spread)) => {
                    // Both azimuths are in [−π, π]: the angle between them is at most π.
                    let gap = (centre - azimuth).abs();
                    let gap =
                        if gap > std::f64::consts::PI { std::f64::consts::TAU - gap } else { gap };
                    gap <= half + spread + MARGIN
                }
            },
        }
    }
}

/// A cell's cone of directions, with its margin.
#[derive(Clone, Debug, PartialEq)]
struct Cell {
    axis: DVec3,
    /// The cosine of the half-angle β without the margin.
    beta_cos: f64,
    /// Half-angle β of the cell's cone plus the margin, and its sine and cosine.
    half: f64,
    sin: f64,
    cos: f64,
    /// The azimuths of the cell's directions, as centre and half-width; `None` when the
    /// cone holds a vertical direction (every azimuth).
    azimuths: Option<(f64, f64)>,
}

impl Cell {
    /// The cell of the directions within `beta` of the unit `axis`, widened by the margin.
    fn around(axis: DVec3, beta: f64) -> Cell {
        let beta_cos = beta.cos();
        let half = beta + MARGIN;
        let (sin, cos) = half.sin_cos();
        // The polar angle θ of the axis; a cone of half-angle h around it that does not
        // hold a pole spans the azimuths φ ± asin(sin h / sin θ).
        let theta = axis.z.clamp(-1.0, 1.0).acos();
        let azimuths = (half < theta && half < std::f64::consts::PI - theta)
            .then(|| (axis.y.atan2(axis.x), (half.sin() / theta.sin()).min(1.0).asin()));
        Cell { axis, beta_cos, half, sin, cos, azimuths }
    }
}

/// Face and in-face coordinates of a direction: the face of its largest component
/// (`2·axis + negative`), and the other two components divided by it, in [−1, 1].
#[inline]
fn face_coords(d: DVec3) -> (usize, f64, f64) {
    // One reciprocal instead of two divisions (a cell index needs no more accuracy than
    // the 1e-7 rad margin of the cells), started before the face is known.
    let a = d.abs();
    let q = d * (1.0 / a.max_element());
    if a.x >= a.y && a.x >= a.z {
        (usize::from(d.x < 0.0), q.y, q.z)
    } else if a.y >= a.z {
        (2 + usize::from(d.y < 0.0), q.x, q.z)
    } else {
        (4 + usize::from(d.z < 0.0), q.x, q.y)
    }
}

/// The direction on `face` at in-face coordinates `(s, t)`.
fn face_dir(face: usize, s: f64, t: f64) -> DVec3 {
    let sign = if face % 2 == 1 { -1.0 } else { 1.0 };
    match face / 2 {
        0 => DVec3::new(sign, s, t),
        1 => DVec3::new(s, sign, t),
        _ => DVec3::new(s, t, sign),
    }
}

/// The cell a direction falls in. A NaN direction goes to cell 0; the ray is invalid
/// and never tested.
#[inline]
fn cell_of(d: DVec3, res: usize) -> usize {
    let (face, s, t) = face_coords(d);
    // Through i32, not usize: the conversion to a signed 32-bit integer is one
    // instruction plus a clamp, the one to usize a dozen. The value is in [0, res] (or
    // a rounding below 0, or NaN, both of which become 0), so truncation is the floor.
    let cell = |x: f64| (((x + 1.0) * 0.5 * res as f64) as i32).clamp(0, res as i32 - 1) as usize;
    (face * res + cell(t)) * res + cell(s)
}

/// A cone holding every direction of cell `(i, j)` of `face`: the axis through its
/// centre and the largest angle to its corners.
fn cell_cone(face: usize, i: usize, j: usize, res: usize) -> (DVec3, f64) {
    let at = |k: f64| 2.0 * k / res as f64 - 1.0;
    let (s0, s1, t0, t1) = (at(i as f64), at(i as f64 + 1.0), at(j as f64), at(j as f64 + 1.0));
    let axis = face_dir(face, 0.5 * (s0 + s1), 0.5 * (t0 + t1)).normalize();
    let half = [(s0, t0), (s1, t0), (s0, t1), (s1, t1)]
        .iter()
        .map(|&(s, t)| axis.dot(face_dir(face, s, t).normalize()).clamp(-1.0, 1.0).acos())
        .fold(0.0, f64::max);
    (axis, half)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::floor::Floor;
    use crate::material::{Material, Surface};
    use crate::quadric::{Cylinder, Ellipsoid, Sphere};
    use crate::sampling::Rng;
    use crate::scene::{Lamp, Object};

    impl Object {
        fn shape_centre(&self) -> DVec3 {
            match self.shape {
                Primitive::Sphere(s) => s.centre,
                Primitive::Ellipsoid(e) => e.centre,
                Primitive::Cylinder(c) => c.centre,
                // The test scenes hold quadrics only.
                Primitive::Mesh(_) | Primitive::Plane(_) | Primitive::CappedCylinder(_) => {
                    DVec3::ZERO
                }
            }
        }
    }

    #[test]
    fn every_direction_falls_in_a_cell_whose_cone_holds_it() {
        let mut rng = Rng::for_pixel(5, 6);
        for _ in 0..20_000 {
            let d = DVec3::new(rng.next_f64() - 0.5, rng.next_f64() - 0.5, rng.next_f64() - 0.5)
                .normalize();
            let c = cell_of(d, 8);
            let (face, rest) = (c / 64, c % 64);
            let (axis, half) = cell_cone(face, rest % 8, rest / 8, 8);
            assert!(
                axis.dot(d).clamp(-1.0, 1.0).acos() <= half + 1e-12,
                "{d:?} outside its cell {c}"
            );
        }
    }

    /// `count` random spheres, ellipsoids and two cylinders: glass, mirrors and diffuse.
    fn random_scene(count: usize, rng: &mut Rng) -> Scene {
        let mut u = || rng.next_f64();
        let mut objects = Vec::new();
        for k in 0..count {
            let c = DVec3::new(u() * 10.0 - 5.0, u() * 10.0 - 5.0, u() * 3.0);
            let surface = match k % 3 {
                0 => Surface::Transparent { ior: 1.5 },
                1 if k % 2 == 0 => Surface::Mirror,
                _ => Surface::Diffuse,
            };
            let shape = match k % 5 {
                0 => Primitive::Ellipsoid(Ellipsoid {
                    centre: c,
                    radii: DVec3::new(0.3 + u(), 0.3 + u(), 0.3 + u()),
                }),
                1 if k < 10 => Primitive::Cylinder(Cylinder { centre: c, radius: 0.2 + 0.3 * u() }),
                _ => Primitive::Sphere(Sphere { centre: c, radius: 0.2 + u() }),
            };
            objects.push(Object {
                shape,
                material: Material {
                    colour: DVec3::new(0.9, 0.5 + 0.4 * u(), 0.7),
                    surface,
                    ..Material::default()
                },
                ..Object::default()
            });
        }
        let lamps = vec![
            Lamp { position: DVec3::new(4.0, -3.0, 9.0), colour: Rgb::ONE, radius: 0.0 },
            Lamp { position: DVec3::new(-1.0, 0.5, 1.5), colour: Rgb::ONE, radius: 0.0 },
        ];
        Scene {
            objects,
            lamps,
            floor: Some(Floor { colour1: Rgb::ONE, colour2: Rgb::ZERO }),
            ..Scene::default()
        }
    }

    /// The buffer's answer equals `Scene::transmittance` on shadow rays from random
    /// points, through a scene of glass and opaque spheres, ellipsoids and cylinders.
    #[test]
    fn the_light_buffer_gives_the_same_shadows_as_the_full_loop() {
        let mut rng = Rng::for_pixel(9, 9);
        // Three objects: too few for buffers, shadow rays test them all in one loop.
        for (scene, least) in [(random_scene(40, &mut rng), 1000), (random_scene(3, &mut rng), 100)]
        {
            shadows_match(&scene, least, &mut rng);
        }
    }

    /// Shadow rays from random points, and camera rays from three eyes: the buffers'
    /// answers equal the full loop's, each kind of answer seen at least `least` times.
    fn shadows_match(scene: &Scene, least: usize, rng: &mut Rng) {
        let mut u = || rng.next_f64();
        let buffers = LightBuffers::new(scene);
        let (mut lit, mut dark, mut tinted) = (0, 0, 0);
        let mut cache = [ShadowMemo::default(); 2];
        let mut last = DVec3::ZERO;
        for k in 0..30_000 {
            // Every third point near the one before, as a pixel's samples are: the memo's
            // last cell is then used again, near the cell's edge too.
            let p = match k % 3 {
                0 => DVec3::new(u() * 14.0 - 7.0, u() * 14.0 - 7.0, u() * 4.0),
                _ => last + DVec3::new(u() - 0.5, u() - 0.5, u() - 0.5) * 0.05,
            };
            last = p;
            for (n, lamp) in scene.lamps.iter().enumerate() {
                let ray = Ray::new(p, lamp.position - p);
                let t_max = (lamp.position - p).length();
                for refraction in [true, false] {
                    let want = scene.transmittance(&ray, t_max, refraction);
                    assert_eq!(
                        buffers.transmittance(scene, n, p - lamp.position, &ray, t_max, refraction),
                        want,
                        "{ray:?}"
                    );
                    // With the last blocker remembered across rays (the shadow cache).
                    assert_eq!(
                        buffers.shadow(
                            scene,
                            n,
                            p - lamp.position,
                            &ray,
                            t_max,
                            refraction,
                            &mut cache[n]
                        ),
                        want,
                        "{ray:?}"
                    );
                    match want {
                        w if w == Rgb::ONE => lit += 1,
                        w if w == Rgb::ZERO => dark += 1,
                        _ => tinted += 1,
                    }
                }
            }
        }
        assert!(
            lit > least && dark > least && tinted > least,
            "all cases exercised: {lit} {dark} {tinted}"
        );

        // Camera rays from an eye among the objects, and one inside a sphere: the eye's
        // buffer finds the same nearest hit as the full loop.
        for eye in
            [DVec3::new(0.5, -9.0, 2.0), DVec3::new(0.0, 0.0, 1.0), scene.objects[2].shape_centre()]
        {
            let scene = Scene {
                camera: crate::camera::Camera::thesis(eye, DVec3::Y, 1.0),
                ..scene.clone()
            };
            let buffers = LightBuffers::new(&scene);
            let mut hits = 0;
            for _ in 0..30_000 {
                let ray = Ray::new(eye, DVec3::new(u() - 0.5, u() - 0.5, u() - 0.5));
                let want = scene.closest(&ray, f64::INFINITY, false);
                assert_eq!(buffers.closest(&scene, &ray, f64::INFINITY, false), want, "{ray:?}");
                hits += usize::from(matches!(want, Some((_, HitId::Object(_)))));
            }
            assert!(hits > least, "camera rays hit objects: {hits}");
        }
    }

    /// The pixel blocks' lists: camera rays through random points of random pixels
    /// (their corners included) of an image whose sides are not multiples of the block,
    /// from an eye outside the objects and one inside a sphere.
    #[test]
    fn camera_rays_through_a_pixel_meet_only_its_blocks_candidates() {
        let mut rng = Rng::for_pixel(11, 3);
        let base = random_scene(40, &mut rng);
        let (nx, ny) = (203, 141);
        for eye in [DVec3::new(0.5, -9.0, 2.0), base.objects[2].shape_centre()] {
            let scene = Scene {
                camera: crate::camera::Camera::thesis(eye, DVec3::new(0.1, 1.0, -0.2), 0.8),
                ..base.clone()
            };
            let buffers = LightBuffers::new(&scene);
            let (mut hits, mut listed) = (0, 0);
            for n in 0..40_000 {
                let (i, j) = (
                    (rng.next_f64() * f64::from(nx)) as u32,
                    (rng.next_f64() * f64::from(ny)) as u32,
                );
                let (dx, dy) = match n % 4 {
                    0 => (0.0, 0.0),
                    1 => (1.0, 1.0),
                    _ => (rng.next_f64(), rng.next_f64()),
                };
                let ray = scene.camera.ray(f64::from(i) + dx, f64::from(j) + dy, nx, ny);
                let Some(candidates) = buffers.camera_candidates(&scene, i, j, nx, ny) else {
                    panic!("no lists")
                };
                let want = scene.closest(&ray, f64::INFINITY, false);
                assert_eq!(
                    buffers.closest_among(&scene, candidates, &ray, f64::INFINITY, false),
                    want,
                    "{ray:?}"
                );
                hits += usize::from(matches!(want, Some((_, HitId::Object(_)))));
                listed += candidates.len();
            }
            assert!(hits > 1000, "camera rays hit objects: {hits}");
            // The lists are short: a block sees a small part of the scene.
            assert!(listed < 40_000 * 8, "{listed} candidates listed for 40 000 rays");
            // Another image size, or a lens: no lists.
            assert_eq!(buffers.camera_candidates(&scene, 0, 0, nx + 1, ny), None);
            let lens = Scene {
                camera: crate::camera::Camera { aperture: 0.1, ..scene.camera },
                ..scene.clone()
            };
            assert_eq!(LightBuffers::new(&lens).camera_candidates(&lens, 0, 0, nx, ny), None);
        }
    }

    /// Mirror and glass rays leaving the surfaces of the objects with cells, and rays
    /// from anywhere through the flat loop: the same nearest hit as the full loop.
    #[test]
    fn secondary_rays_meet_the_same_nearest_hit_as_the_full_loop() {
        let mut rng = Rng::for_pixel(2, 7);
        let scene = random_scene(40, &mut rng);
        let buffers = LightBuffers::new(&scene);
        let mut u = || rng.next_f64() - 0.5;
        let (mut from_cells, mut hits) = (0, 0);
        for (k, o) in scene.objects.iter().enumerate() {
            let with_cells = buffers.object_buffer(&scene, k).is_some();
            assert_eq!(
                with_cells,
                !matches!(o.shape, Primitive::Cylinder(_))
                    && o.material.surface != Surface::Diffuse,
                "object {k}"
            );
            for _ in 0..2_000 {
                // A surface point, and a ray leaving it to either side.
                let sp = o.shape.shape().surface_at(o.shape_centre() + DVec3::new(u(), u(), u()));
                let ray =
                    Ray::spawn(sp.point, sp.normal, sp.err, DVec3::new(u(), u(), u()).normalize());
                let want = scene.closest(&ray, f64::INFINITY, false);
                assert_eq!(
                    buffers.closest_from(&scene, k as u32, &ray, f64::INFINITY, false),
                    want,
                    "object {k}, {ray:?}"
                );
                let b = buffers.object_buffer(&scene, k);
                from_cells += usize::from(
                    b.is_some_and(|b| (ray.origin - b.cells.apex).length_squared() <= b.limit2),
                );
                hits += usize::from(matches!(want, Some((_, HitId::Object(n))) if n as usize != k));
            }
        }
        assert!(
            from_cells > 20_000 && hits > 5_000,
            "{from_cells} rays used cells, {hits} met another object"
        );
        assert!(buffers.flat.is_some(), "40 objects: the flat loop");
        for _ in 0..30_000 {
            let ray = Ray::new(DVec3::new(u(), u(), 0.3 + u()) * 12.0, DVec3::new(u(), u(), u()));
            let want = scene.closest(&ray, f64::INFINITY, false);
            assert_eq!(buffers.closest(&scene, &ray, f64::INFINITY, false), want, "{ray:?}");
        }
    }
}
