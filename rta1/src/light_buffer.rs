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
use crate::scene::{Primitive, Scene};
use crate::Rgb;
use glam::DVec3;

/// Light buffers for every lamp of a scene.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LightBuffers {
    lamps: Vec<LightBuffer>,
}

/// Largest number of primitives for which buffers are built; beyond it the cells would
/// cost more to build than they save without a hierarchy, and shadow rays use
/// [`Scene::transmittance`].
pub const MAX_PRIMITIVES: usize = 4096;

impl LightBuffers {
    /// The buffers of `scene`'s lamps (none when the scene has no primitives or more
    /// than [`MAX_PRIMITIVES`]).
    pub fn new(scene: &Scene) -> LightBuffers {
        let n = scene.objects.len();
        if n == 0 || n > MAX_PRIMITIVES {
            return LightBuffers::default();
        }
        let res = if n <= 64 { 32 } else { 16 };
        LightBuffers { lamps: scene.lamps.iter().map(|l| LightBuffer::new(scene, l.position, res)).collect() }
    }

    /// How much of lamp `lamp`'s light passes along the shadow ray `ray` (which runs
    /// towards the lamp) up to `t_max`: exactly [`Scene::transmittance`]'s answer.
    pub fn transmittance(&self, scene: &Scene, lamp: usize, ray: &Ray, t_max: f64, refraction: bool) -> Rgb {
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
        for &k in buffer.candidates(-ray.dir) {
            let o = &scene.objects[k as usize];
            if o.shape.shape().intersect(ray, t_max).is_some() {
                if refraction && o.material.surface.is_transparent() {
                    through *= o.material.colour;
                } else {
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
    res: usize,
    /// Cell `c` lists `items[start[c]..start[c + 1]]`.
    start: Vec<u32>,
    items: Vec<u32>,
}

/// Margin of the cone tests, in radians.
const MARGIN: f64 = 1e-7;

impl LightBuffer {
    fn new(scene: &Scene, lamp: DVec3, res: usize) -> LightBuffer {
        // Each primitive's cone from the lamp: unit axis and half-angle, or None when
        // it must be in every cell.
        let cones: Vec<Option<(DVec3, f64, f64, f64)>> = scene
            .objects
            .iter()
            .map(|o| {
                let (centre, radius) = bounding_ball(&o.shape)?;
                let to = centre - lamp;
                let d = to.length();
                if !(d > radius * (1.0 + 1e-6) + 1e-12) || !d.is_finite() {
                    return None;
                }
                let alpha = (radius / d).asin();
                let (sin_a, cos_a) = alpha.sin_cos();
                Some((to / d, alpha, sin_a, cos_a))
            })
            .collect();
        let mut start = Vec::with_capacity(6 * res * res + 1);
        let mut items = Vec::new();
        for face in 0..6 {
            for j in 0..res {
                for i in 0..res {
                    start.push(items.len() as u32);
                    let (axis, half) = cell_cone(face, i, j, res);
                    let (sin_b, cos_b) = (half + MARGIN).sin_cos();
                    for (k, cone) in cones.iter().enumerate() {
                        // angle(u, axis) ≤ α + β  ⇔  u·axis ≥ cos(α + β), for α + β < π.
                        let keep = match cone {
                            None => true,
                            Some((u, alpha, sin_a, cos_a)) => {
                                alpha + half + MARGIN >= std::f64::consts::PI || u.dot(axis) >= cos_a * cos_b - sin_a * sin_b
                            }
                        };
                        if keep {
                            items.push(k as u32);
                        }
                    }
                }
            }
        }
        start.push(items.len() as u32);
        LightBuffer { res, start, items }
    }

    /// The primitives that may block light leaving the lamp along `dir`.
    fn candidates(&self, dir: DVec3) -> &[u32] {
        let c = cell_of(dir, self.res);
        let (a, b) = (self.start[c] as usize, self.start[c + 1] as usize);
        &self.items[a..b]
    }
}

/// A ball holding the primitive, or `None` for an unbounded one.
fn bounding_ball(p: &Primitive) -> Option<(DVec3, f64)> {
    match p {
        Primitive::Sphere(s) => Some((s.centre, s.radius)),
        Primitive::Ellipsoid(e) => Some((e.centre, e.radii.max_element())),
        _ => None,
    }
}

/// Face and in-face coordinates of a direction: the face of its largest component
/// (`2·axis + negative`), and the other two components divided by it, in [−1, 1].
fn face_coords(d: DVec3) -> (usize, f64, f64) {
    let a = d.abs();
    if a.x >= a.y && a.x >= a.z {
        (usize::from(d.x < 0.0), d.y / a.x, d.z / a.x)
    } else if a.y >= a.z {
        (2 + usize::from(d.y < 0.0), d.x / a.y, d.z / a.y)
    } else {
        (4 + usize::from(d.z < 0.0), d.x / a.z, d.y / a.z)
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
            objects.push(Object { shape, material: Material { colour: DVec3::new(0.9, 0.5 + 0.4 * u(), 0.7), surface } });
        }
        let lamps = vec![
            Lamp { position: DVec3::new(4.0, -3.0, 9.0), colour: Rgb::ONE, radius: 0.0 },
            Lamp { position: DVec3::new(-1.0, 0.5, 1.5), colour: Rgb::ONE, radius: 0.0 },
        ];
        let scene = Scene { objects, lamps, floor: Some(Floor { colour1: Rgb::ONE, colour2: Rgb::ZERO }), ..Scene::default() };
        let buffers = LightBuffers::new(&scene);
        let (mut lit, mut dark, mut tinted) = (0, 0, 0);
        for _ in 0..30_000 {
            let p = DVec3::new(u() * 14.0 - 7.0, u() * 14.0 - 7.0, u() * 4.0);
            for (n, lamp) in scene.lamps.iter().enumerate() {
                let ray = Ray::new(p, lamp.position - p);
                let t_max = (lamp.position - p).length();
                for refraction in [true, false] {
                    let want = scene.transmittance(&ray, t_max, refraction);
                    assert_eq!(buffers.transmittance(&scene, n, &ray, t_max, refraction), want, "{ray:?}");
                    match want {
                        w if w == Rgb::ONE => lit += 1,
                        w if w == Rgb::ZERO => dark += 1,
                        _ => tinted += 1,
                    }
                }
            }
        }
        assert!(lit > 1000 && dark > 1000 && tinted > 1000, "all cases exercised: {lit} {dark} {tinted}");
    }
}
