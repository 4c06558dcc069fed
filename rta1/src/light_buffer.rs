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

use crate::ray::Ray;
use crate::scene::{HitId, Primitive, Scene};
use crate::Rgb;
use glam::DVec3;

/// Light buffers for every lamp of a scene.
///
/// And one for the eye: every camera ray starts there, so the primitives a camera ray
/// can meet are known by its direction too ([`LightBuffers::closest`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LightBuffers {
    lamps: Vec<LightBuffer>,
    eye: Option<LightBuffer>,
}

/// Largest number of primitives for which buffers are built; beyond it the cells would
/// cost more to build than they save without a hierarchy, and shadow rays use
/// [`Scene::transmittance`].
pub const MAX_PRIMITIVES: usize = 4096;

/// Fewest primitives for which buffers are built: looking up a cell costs about as
/// much as testing three or four primitives, so a scene with fewer tests them all.
pub const MIN_PRIMITIVES: usize = 5;

impl LightBuffers {
    /// The buffers of `scene`'s lamps and eye (none when the scene has fewer than
    /// [`MIN_PRIMITIVES`] or more than [`MAX_PRIMITIVES`], or anything but the thesis's
    /// quadrics standing still).
    pub fn new(scene: &Scene) -> LightBuffers {
        let n = scene.objects.len();
        if !(MIN_PRIMITIVES..=MAX_PRIMITIVES).contains(&n) {
            return LightBuffers::default();
        }
        // The cells bound the thesis's quadrics at rest; scenes with meshes, planes,
        // finite cylinders or moving objects go through the scene's BVH instead.
        let thesis_like = scene.objects.iter().all(|o| {
            matches!(o.shape, Primitive::Sphere(_) | Primitive::Ellipsoid(_) | Primitive::Cylinder(_)) && o.velocity == DVec3::ZERO
        });
        if !thesis_like {
            return LightBuffers::default();
        }
        let res = if n <= 64 { 32 } else { 16 };
        // The cells' cones are the same around every apex: computed once.
        let mut cells = Vec::with_capacity(6 * res * res);
        for face in 0..6 {
            for j in 0..res {
                for i in 0..res {
                    cells.push(Cell::new(face, i, j, res));
                }
            }
        }
        LightBuffers {
            lamps: scene.lamps.iter().map(|l| LightBuffer::new(scene, l.position, res, &cells)).collect(),
            eye: Some(LightBuffer::new(scene, scene.camera.eye, res, &cells)),
        }
    }

    /// The nearest thing along `ray` closer than `t_max`: exactly [`Scene::closest`]'s
    /// answer. When the ray starts at the eye, only the primitives its direction can
    /// meet are tested (in scene order, with the same tie rule: the lower index keeps a
    /// tie); any other ray goes to [`Scene::closest`].
    pub fn closest(&self, scene: &Scene, ray: &Ray, t_max: f64, see_lamps: bool) -> Option<(f64, HitId)> {
        let Some(eye) = self.eye.as_ref().filter(|e| e.apex == ray.origin) else {
            return scene.closest(ray, t_max, see_lamps);
        };
        if !ray.is_valid() {
            return None;
        }
        let mut best: Option<(f64, HitId)> = None;
        let mut t_best = t_max;
        for &n in eye.candidates(ray.dir) {
            if let Some(t) = scene.objects[n as usize].shape.shape().intersect(ray, t_best) {
                t_best = t;
                best = Some((t, HitId::Object(n)));
            }
        }
        scene.floor_and_lamps(ray, best, t_best, see_lamps)
    }

    /// How much of lamp `lamp`'s light passes along the shadow ray `ray` (which runs
    /// towards the lamp) up to `t_max`: exactly [`Scene::transmittance`]'s answer.
    /// `from_lamp` is any vector from the lamp towards the ray's origin (`−ray.dir`, or
    /// the unnormalized vector the ray was made from: the cell is found without waiting
    /// for the normalization).
    pub fn transmittance(&self, scene: &Scene, lamp: usize, from_lamp: DVec3, ray: &Ray, t_max: f64, refraction: bool) -> Rgb {
        let mut none = u32::MAX;
        self.shadow(scene, lamp, from_lamp, ray, t_max, refraction, &mut none)
    }

    /// [`transmittance`](Self::transmittance), trying first the primitive `last` that
    /// blocked this lamp before (`u32::MAX`: none), and remembering the opaque blocker it
    /// finds. An opaque primitive on the segment makes the answer black whatever else
    /// lies there, so the answer is the same.
    #[allow(clippy::too_many_arguments)]
    pub fn shadow(&self, scene: &Scene, lamp: usize, from_lamp: DVec3, ray: &Ray, t_max: f64, refraction: bool, last: &mut u32) -> Rgb {
        if let Some(o) = scene.objects.get(*last as usize) {
            let opaque = !(refraction && o.material.surface.is_transparent());
            if opaque && ray.is_valid() && o.shape.shape().intersect(ray, t_max).is_some() {
                return Rgb::ZERO;
            }
        }
        let Some(buffer) = self.lamps.get(lamp) else {
            return scene.transmittance(ray, t_max, refraction);
        };
        if !ray.is_valid() {
            return Rgb::ZERO;
        }
        if scene.floor.as_ref().and_then(|f| f.intersect(ray, t_max)).is_some() {
            return Rgb::ZERO;
        }
        let mut through = Rgb::ONE;
        for &k in buffer.candidates(from_lamp) {
            let o = &scene.objects[k as usize];
            if o.shape.shape().intersect(ray, t_max).is_some() {
                if refraction && o.material.surface.is_transparent() {
                    through *= o.material.colour;
                } else {
                    *last = k;
                    return Rgb::ZERO;
                }
            }
        }
        through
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
}

/// Margin of the cone tests, in radians.
const MARGIN: f64 = 1e-7;

impl LightBuffer {
    fn new(scene: &Scene, apex: DVec3, res: usize, cells: &[Cell]) -> LightBuffer {
        // What each primitive covers of the directions from the apex.
        let covers: Vec<Cover> = scene.objects.iter().map(|o| Cover::of(&o.shape, apex)).collect();
        let mut start = Vec::with_capacity(cells.len() + 1);
        let mut items = Vec::new();
        for cell in cells {
            start.push(items.len() as u32);
            items.extend((0..covers.len() as u32).filter(|&k| covers[k as usize].may_meet(cell)));
        }
        start.push(items.len() as u32);
        LightBuffer { apex, res, start, items }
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
    fn of(p: &Primitive, apex: DVec3) -> Cover {
        let ball = |centre: DVec3, radius: f64| {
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
                if !(d > c.radius * (1.0 + 1e-6) + 1e-12) || !d.is_finite() {
                    return Cover::All;
                }
                Cover::Wedge { azimuth: to.y.atan2(to.x), half: (c.radius / d).asin() }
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
                alpha + cell.half >= std::f64::consts::PI || u.dot(cell.axis) >= cos_a * cell.cos - sin_a * cell.sin
            }
            Cover::Wedge { azimuth, half } => match cell.azimuths {
                None => true,
                Some((centre, spread)) => {
                    // Both azimuths are in [−π, π]: the angle between them is at most π.
                    let gap = (centre - azimuth).abs();
                    let gap = if gap > std::f64::consts::PI { std::f64::consts::TAU - gap } else { gap };
                    gap <= half + spread + MARGIN
                }
            },
        }
    }
}

/// A cell's cone of directions, with its margin.
struct Cell {
    axis: DVec3,
    /// Half-angle β of the cell's cone plus the margin, and its sine and cosine.
    half: f64,
    sin: f64,
    cos: f64,
    /// The azimuths of the cell's directions, as centre and half-width; `None` when the
    /// cone holds a vertical direction (every azimuth).
    azimuths: Option<(f64, f64)>,
}

impl Cell {
    fn new(face: usize, i: usize, j: usize, res: usize) -> Cell {
        let (axis, beta) = cell_cone(face, i, j, res);
        let half = beta + MARGIN;
        let (sin, cos) = half.sin_cos();
        // The polar angle θ of the axis; a cone of half-angle h around it that does not
        // hold a pole spans the azimuths φ ± asin(sin h / sin θ).
        let theta = axis.z.clamp(-1.0, 1.0).acos();
        let azimuths = (half < theta && half < std::f64::consts::PI - theta)
            .then(|| (axis.y.atan2(axis.x), (half.sin() / theta.sin()).min(1.0).asin()));
        Cell { axis, half, sin, cos, azimuths }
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
    let cell = |x: f64| (((x + 1.0) * 0.5 * res as f64) as usize).min(res - 1);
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
                Primitive::Mesh(_) | Primitive::Plane(_) | Primitive::CappedCylinder(_) => DVec3::ZERO,
            }
        }
    }

    #[test]
    fn every_direction_falls_in_a_cell_whose_cone_holds_it() {
        let mut rng = Rng::for_pixel(5, 6);
        for _ in 0..20_000 {
            let d = DVec3::new(rng.next_f64() - 0.5, rng.next_f64() - 0.5, rng.next_f64() - 0.5).normalize();
            let c = cell_of(d, 8);
            let (face, rest) = (c / 64, c % 64);
            let (axis, half) = cell_cone(face, rest % 8, rest / 8, 8);
            assert!(axis.dot(d).clamp(-1.0, 1.0).acos() <= half + 1e-12, "{d:?} outside its cell {c}");
        }
    }

    /// The buffer's answer equals `Scene::transmittance` on shadow rays from random
    /// points, through a scene of glass and opaque spheres, ellipsoids and cylinders.
    #[test]
    fn the_light_buffer_gives_the_same_shadows_as_the_full_loop() {
        let mut rng = Rng::for_pixel(9, 9);
        let mut u = || rng.next_f64();
        let mut objects = Vec::new();
        for k in 0..40 {
            let c = DVec3::new(u() * 10.0 - 5.0, u() * 10.0 - 5.0, u() * 3.0);
            let surface = if k % 3 == 0 { Surface::Transparent { ior: 1.5 } } else { Surface::Diffuse };
            let shape = match k % 5 {
                0 => Primitive::Ellipsoid(Ellipsoid { centre: c, radii: DVec3::new(0.3 + u(), 0.3 + u(), 0.3 + u()) }),
                1 if k < 10 => Primitive::Cylinder(Cylinder { centre: c, radius: 0.2 + 0.3 * u() }),
                _ => Primitive::Sphere(Sphere { centre: c, radius: 0.2 + u() }),
            };
            objects.push(Object { shape, material: Material { colour: DVec3::new(0.9, 0.5 + 0.4 * u(), 0.7), surface, ..Material::default() }, ..Object::default() });
        }
        let lamps = vec![
            Lamp { position: DVec3::new(4.0, -3.0, 9.0), colour: Rgb::ONE, radius: 0.0 },
            Lamp { position: DVec3::new(-1.0, 0.5, 1.5), colour: Rgb::ONE, radius: 0.0 },
        ];
        let scene = Scene { objects, lamps, floor: Some(Floor { colour1: Rgb::ONE, colour2: Rgb::ZERO }), ..Scene::default() };
        let buffers = LightBuffers::new(&scene);
        let (mut lit, mut dark, mut tinted) = (0, 0, 0);
        let mut cache = [u32::MAX; 2];
        for _ in 0..30_000 {
            let p = DVec3::new(u() * 14.0 - 7.0, u() * 14.0 - 7.0, u() * 4.0);
            for (n, lamp) in scene.lamps.iter().enumerate() {
                let ray = Ray::new(p, lamp.position - p);
                let t_max = (lamp.position - p).length();
                for refraction in [true, false] {
                    let want = scene.transmittance(&ray, t_max, refraction);
                    assert_eq!(buffers.transmittance(&scene, n, p - lamp.position, &ray, t_max, refraction), want, "{ray:?}");
                    // With the last blocker remembered across rays (the shadow cache).
                    assert_eq!(buffers.shadow(&scene, n, p - lamp.position, &ray, t_max, refraction, &mut cache[n]), want, "{ray:?}");
                    match want {
                        w if w == Rgb::ONE => lit += 1,
                        w if w == Rgb::ZERO => dark += 1,
                        _ => tinted += 1,
                    }
                }
            }
        }
        assert!(lit > 1000 && dark > 1000 && tinted > 1000, "all cases exercised: {lit} {dark} {tinted}");

        // Camera rays from an eye among the objects, and one inside a sphere: the eye's
        // buffer finds the same nearest hit as the full loop.
        for eye in [DVec3::new(0.5, -9.0, 2.0), DVec3::new(0.0, 0.0, 1.0), scene.objects[2].shape_centre()] {
            let scene = Scene { camera: crate::camera::Camera::thesis(eye, DVec3::Y, 1.0), ..scene.clone() };
            let buffers = LightBuffers::new(&scene);
            let mut hits = 0;
            for _ in 0..30_000 {
                let ray = Ray::new(eye, DVec3::new(u() - 0.5, u() - 0.5, u() - 0.5));
                let want = scene.closest(&ray, f64::INFINITY, false);
                assert_eq!(buffers.closest(&scene, &ray, f64::INFINITY, false), want, "{ray:?}");
                hits += usize::from(matches!(want, Some((_, HitId::Object(_)))));
            }
            assert!(hits > 1000, "camera rays hit objects: {hits}");
        }
    }
}
