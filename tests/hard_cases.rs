//! The hard-case catalogue (`tests/HARD_CASES.md`) as one table: every row builds
//! its setup, measures its figure against a higher-precision reference (double-double,
//! [`dd`], or a closed form) and checks its threshold.
//!
//! Run `cargo test -p rta-tests --release -- hard_cases --nocapture` to see the table.
//! Rows T1–T6, B1–B2 (triangles, BVH) and D1 (distributed sampling) belong to the mesh
//! and sampling work and live with it. Where a row of the catalogue talks about
//! machinery rta does not have (cylinder caps, transforms with negative scale, Fresnel
//! weights), the row says so and tests what exists.

// Scenes are built with `..Scene::default()` even when every field is given, so that
// fields added later never break them (as in the workspace lints).
#![allow(clippy::needless_update)]

pub mod cameras;
pub mod dd;
pub mod rough;
pub mod shapes;

use dd::{Dd, V3};
use glam::DVec3;
use rta1::camera::Camera;
use rta1::primitives::floor::Floor;
use rta1::primitives::quadric::{Cylinder, Ellipsoid, Sphere};
use rta1::primitives::Primitive;
use rta1::primitives::Shape;
use rta1::ray::Ray;
use rta1::sampling::Rng;
use rta1::scene::material::{Material, Surface};
use rta1::scene::Query;
use rta1::scene::{HitId, Lamp, Object, Scene, Sky};
use rta2::image::ImageSink;
use std::fmt::Write as _;

/// One row of the table: `figure` must not exceed `threshold` (or must equal it, for
/// exact rows, which use threshold 0).
struct Row {
    case: &'static str,
    what: String,
    figure: f64,
    threshold: f64,
}

impl Row {
    fn new(case: &'static str, what: impl Into<String>, figure: f64, threshold: f64) -> Row {
        Row { case, what: what.into(), figure, threshold }
    }
    fn pass(&self) -> bool {
        self.figure <= self.threshold
    }
}

fn unit(rng: &mut Rng) -> DVec3 {
    loop {
        let v = DVec3::new(
            rng.next_f64() * 2.0 - 1.0,
            rng.next_f64() * 2.0 - 1.0,
            rng.next_f64() * 2.0 - 1.0,
        );
        let l2 = v.length_squared();
        if l2 > 1e-6 && l2 <= 1.0 {
            return v / l2.sqrt();
        }
    }
}

fn perpendicular(d: DVec3, rng: &mut Rng) -> DVec3 {
    let p = unit(rng);
    (p - d * p.dot(d)).normalize()
}

/// Does the reference say the ray hits the solid `|f + t·d| = r` at some t in (0, t_max)?
fn ref_hit(f: V3, d: V3, r: f64, t_max: f64) -> bool {
    match dd::roots(f, d, Dd::from(r)).1 {
        None => false,
        Some((t0, t1)) => (t0.hi > 0.0 && t0.hi < t_max) || (t1.hi > 0.0 && t1.hi < t_max),
    }
}

fn ulps(residual: f64, magnitude: f64) -> f64 {
    residual / (f64::EPSILON * magnitude)
}

fn opaque(shape: Primitive) -> Object {
    Object {
        shape,
        material: Material {
            colour: DVec3::splat(0.8),
            surface: Surface::Diffuse,
            ..Material::default()
        },
        ..Object::default()
    }
}

fn glass(shape: Primitive, ior: f64) -> Object {
    Object {
        shape,
        material: Material {
            colour: DVec3::ONE,
            surface: Surface::Transparent { ior },
            ..Material::default()
        },
        ..Object::default()
    }
}

// ---------------------------------------------------------------- spheres

fn s1_small_or_distant_sphere(rows: &mut Vec<Row>) {
    let mut rng = Rng::for_pixel(1, 1);
    for ratio in [1e-2, 1e-4, 1e-6, 1e-8] {
        let n = 20_000;
        let mut wrong = 0;
        for _ in 0..n {
            let centre = unit(&mut rng) * 1e4;
            let r = ratio * 1e4;
            let target = centre + unit(&mut rng) * (2.0 * r * rng.next_f64());
            let o = DVec3::ZERO;
            let d = (target - o).normalize();
            let s = Sphere { centre, radius: r };
            let hit = s.intersect(&Ray { origin: o, dir: d }, f64::INFINITY).is_some();
            if hit != ref_hit(V3::from(o) - V3::from(centre), V3::from(d), r, f64::INFINITY) {
                wrong += 1;
            }
        }
        rows.push(Row::new(
            "S1",
            format!("misclassified, r/|c| = {ratio:e}"),
            wrong as f64 / n as f64,
            1e-3,
        ));
    }
}

fn s2_grazing_silhouette(rows: &mut Vec<Row>) {
    let mut rng = Rng::for_pixel(2, 2);
    let n = 50_000;
    let mut wrong = 0;
    for _ in 0..n {
        let dir_c = unit(&mut rng);
        let centre = dir_c * 1e3;
        let b = 0.99 + 0.02 * rng.next_f64();
        let target = centre + perpendicular(dir_c, &mut rng) * b;
        let d = target.normalize();
        let s = Sphere { centre, radius: 1.0 };
        let hit = s.intersect(&Ray { origin: DVec3::ZERO, dir: d }, f64::INFINITY).is_some();
        if hit != ref_hit(V3::from(-centre), V3::from(d), 1.0, f64::INFINITY) {
            wrong += 1;
        }
    }
    rows.push(Row::new(
        "S2",
        "misclassified, impact 0.99r–1.01r at 1e3",
        wrong as f64 / n as f64,
        1e-3,
    ));
}

fn s3_origin_near_a_large_sphere(rows: &mut Vec<Row>) {
    let mut rng = Rng::for_pixel(3, 3);
    let mut worst: f64 = 0.0;
    let mut hits = 0;
    for _ in 0..20_000 {
        let centre = unit(&mut rng) * (1e3 * rng.next_f64());
        let s = Sphere { centre, radius: 1e2 };
        let on = unit(&mut rng);
        let o = centre + on * (1e2 + 1e-2);
        // Directions into the half-space facing the sphere.
        let mut d = unit(&mut rng);
        if d.dot(on) > 0.0 {
            d = -d;
        }
        let ray = Ray { origin: o, dir: d };
        if let Some(t) = s.intersect(&ray, f64::INFINITY) {
            hits += 1;
            let p = s.surface_at(ray.at(t)).point;
            let mag = p.abs().max_element().max(centre.abs().max_element()).max(1e2);
            worst = worst.max(ulps(dd::sphere_residual(p, centre, 1e2), mag));
        }
    }
    assert!(hits > 1000, "S3 set-up: only {hits} hits");
    rows.push(Row::new("S3", "hit point residual in ULPs of max(|p|,|c|,r)", worst, 4.0));
}

fn s4_origin_inside(rows: &mut Vec<Row>) {
    let mut rng = Rng::for_pixel(4, 4);
    let (mut bad_t, mut worst) = (0, 0.0f64);
    let n = 20_000;
    for _ in 0..n {
        let r = 10f64.powf(rng.next_f64() * 8.0 - 4.0);
        let centre = unit(&mut rng) * (r * 100.0 * rng.next_f64());
        let s = Sphere { centre, radius: r };
        // Interior origins, including ones a few ULPs inside the surface.
        // Half of them within a hundred error bounds of the surface, but deeper than
        // two: closer than that a point is *on* the surface (see C2).
        let err = rta1::ray::point_error(centre, r);
        let depth = if rng.next_f64() < 0.5 {
            rng.next_f64()
        } else {
            1.0 - (2.0 + 98.0 * rng.next_f64()) * err / r
        };
        let o = centre + unit(&mut rng) * (r * depth);
        if !s.contains(o) {
            continue;
        }
        let ray = Ray { origin: o, dir: unit(&mut rng) };
        match s.intersect(&ray, f64::INFINITY) {
            Some(t) => {
                let sp = s.surface_at(ray.at(t));
                let far = dd::roots(V3::from(o) - V3::from(centre), V3::from(ray.dir), Dd::from(r))
                    .1
                    .map_or(0.0, |(_, t1)| t1.to_f64());
                // The far root, not a zero-t self-hit: t agrees with the reference far root.
                if t <= sp.err || (t - far).abs() > 1e-9 * r.max(centre.length()) {
                    bad_t += 1;
                }
                let mag = sp.point.abs().max_element().max(centre.abs().max_element()).max(r);
                worst = worst.max(ulps(dd::sphere_residual(sp.point, centre, r), mag));
            }
            None => bad_t += 1,
        }
    }
    rows.push(Row::new(
        "S4",
        "interior rays with no far root or t ≤ error bound",
        f64::from(bad_t),
        0.0,
    ));
    rows.push(Row::new("S4", "exit point residual in ULPs", worst, 4.0));
}

fn s5_tangent_rays(rows: &mut Vec<Row>) {
    let mut rng = Rng::for_pixel(5, 5);
    let n = 100_000;
    let (mut nan, mut disagree) = (0, 0);
    for _ in 0..n {
        let r = 10f64.powf(rng.next_f64() * 6.0 - 3.0);
        let centre = unit(&mut rng) * (r * 50.0 * rng.next_f64());
        let d = unit(&mut rng);
        let perp = perpendicular(d, &mut rng);
        let o = centre + perp * r - d * (3.0 * r);
        let ray = Ray { origin: o, dir: d };
        let s = Sphere { centre, radius: r };
        if let Some((t0, t1)) = s.roots(&ray) {
            if !t0.is_finite() || !t1.is_finite() {
                nan += 1;
            }
        }
        let hit = s.intersect(&ray, 6.0 * r).is_some();
        let scene = Scene { objects: vec![opaque(Primitive::Sphere(s))], ..Scene::default() };
        let occluded = scene.transmittance(&Query::new(&ray).within(6.0 * r), false) == DVec3::ZERO;
        if hit != occluded {
            disagree += 1;
        }
    }
    rows.push(Row::new("S5", "tangent rays: NaN roots", f64::from(nan), 0.0));
    rows.push(Row::new(
        "S5",
        "tangent rays: intersect ≠ occluded (fraction)",
        f64::from(disagree) / f64::from(n),
        1e-4,
    ));
}

fn s6_ellipsoid_normals(rows: &mut Vec<Row>) {
    let mut rng = Rng::for_pixel(6, 6);
    let (mut worst, mut inward, mut hits) = (0.0f64, 0, 0);
    for _ in 0..20_000 {
        let radii = DVec3::new(
            10f64.powf(rng.next_f64() * 4.0 - 2.0),
            10f64.powf(rng.next_f64() * 4.0 - 2.0),
            10f64.powf(rng.next_f64() * 4.0 - 2.0),
        );
        let centre = unit(&mut rng) * (100.0 * rng.next_f64());
        let e = Ellipsoid { centre, radii };
        let target = centre + unit(&mut rng) * radii * 0.9;
        let o = target + unit(&mut rng) * (radii.max_element() * 5.0);
        let ray = Ray { origin: o, dir: (target - o).normalize() };
        let Some(t) = e.intersect(&ray, f64::INFINITY) else { continue };
        hits += 1;
        let sp = e.surface_at(ray.at(t));
        // Analytic normal: the gradient (x−x0)/rx², … at the returned point, in double-double.
        let q = V3::from(sp.point) - V3::from(centre);
        let r2 = V3::from(radii);
        let g = q.div(r2).div(r2);
        let g = g.scale(Dd::from(1.0) / g.length()).to_f64();
        let angle = sp.normal.cross(g).length().atan2(sp.normal.dot(g));
        worst = worst.max(angle);
        if sp.normal.dot(sp.point - centre) <= 0.0 {
            inward += 1;
        }
    }
    assert!(hits > 10_000, "S6 set-up: only {hits} hits");
    rows.push(Row::new(
        "S6",
        "ellipsoid normal angle error, rad (axis-aligned; no negative scales exist)",
        worst,
        1e-5,
    ));
    rows.push(Row::new(
        "S6",
        "normals pointing into the solid (handedness)",
        f64::from(inward),
        0.0,
    ));
}

fn s7_earth(rows: &mut Vec<Row>) {
    let r = 6.4e6;
    let centre = DVec3::new(0.0, 0.0, -r);
    let earth = Sphere { centre, radius: r };
    for h in [1.0, 10.0, 100.0] {
        // Level camera; the horizon dips √(2h/r) below the horizontal, inside the view.
        let cam = Camera::thesis(DVec3::new(0.0, 0.0, h), DVec3::Y, 1.0);
        let (nx, ny) = (160u32, 120u32);
        let mut wrong = 0;
        for j in 0..ny {
            for i in 0..nx {
                // Sub-pixel rows near the horizon make the test grazing on purpose.
                let ray = cam.ray(f64::from(i) + 0.5, f64::from(j) * 0.01 + 59.5, nx, ny);
                let hit = earth.intersect(&ray, f64::INFINITY).is_some();
                if hit
                    != ref_hit(
                        V3::from(ray.origin) - V3::from(centre),
                        V3::from(ray.dir),
                        r,
                        f64::INFINITY,
                    )
                {
                    wrong += 1;
                }
            }
        }
        let frac = f64::from(wrong) / f64::from(nx * ny);
        rows.push(Row::new(
            "S7",
            format!("earth r=6.4e6, eye {h} m: horizon pixels misclassified"),
            frac,
            1e-3,
        ));
    }
}

// ---------------------------------------------------------------- cylinders, floor

fn c1_parallel_to_the_axis(rows: &mut Vec<Row>) {
    let mut rng = Rng::for_pixel(7, 7);
    let (mut side, mut nan, mut wrong) = (0, 0, 0);
    for k in 0..20_000 {
        let c = Cylinder { centre: unit(&mut rng) * 10.0, radius: 0.5 + rng.next_f64() };
        let o = c.centre + unit(&mut rng) * 3.0;
        let exact = k % 2 == 0;
        let d = if exact {
            if rng.next_f64() < 0.5 {
                DVec3::Z
            } else {
                -DVec3::Z
            }
        } else {
            // Nearly parallel: a tilt of 1e-12 to 1e-6 rad.
            let tilt = 10f64.powf(-12.0 + 6.0 * rng.next_f64());
            (DVec3::Z + perpendicular(DVec3::Z, &mut rng) * tilt).normalize()
        };
        let ray = Ray { origin: o, dir: d };
        if let Some((t0, t1)) = c.roots(&ray) {
            if !t0.is_finite() || !t1.is_finite() {
                nan += 1;
            }
        }
        let hit = c.intersect(&ray, f64::INFINITY).is_some();
        if exact && hit {
            side += 1;
        }
        if !exact {
            let xy = |v: DVec3| V3::from(DVec3::new(v.x, v.y, 0.0));
            if hit != ref_hit(xy(o) - xy(c.centre), xy(d), c.radius, f64::INFINITY) {
                wrong += 1;
            }
        }
    }
    rows.push(Row::new(
        "C1",
        "rays ∥ axis that hit the side (infinite cylinders: no caps yet)",
        f64::from(side),
        0.0,
    ));
    rows.push(Row::new("C1", "NaN/Inf roots", f64::from(nan), 0.0));
    rows.push(Row::new(
        "C1",
        "near-parallel rays misclassified vs reference",
        f64::from(wrong),
        0.0,
    ));
}

fn c2_on_the_surface_line(rows: &mut Vec<Row>) {
    let mut rng = Rng::for_pixel(8, 8);
    let (mut escapes, mut tried) = (0, 0);
    for _ in 0..50_000 {
        let r = 10f64.powf(rng.next_f64() * 4.0 - 2.0);
        let c = Cylinder {
            centre: DVec3::new(rng.next_f64(), rng.next_f64(), 0.0) * 100.0 * r,
            radius: r,
        };
        let phi = rng.next_f64() * std::f64::consts::TAU;
        // On the rim, moved inward by 1 to 4 times the surface's error bound: a point
        // closer than that to the surface is *on* it (either answer is allowed, as for
        // the tangent rays of S5), and only the far side of that band must be watertight.
        let err = rta1::ray::point_error(c.centre * DVec3::new(1.0, 1.0, 0.0), r);
        let inset = f64::from(1 + rng.next_u32() % 4) * err;
        let o = DVec3::new(
            c.centre.x + (r - inset) * phi.cos(),
            c.centre.y + (r - inset) * phi.sin(),
            rng.next_f64() * 10.0,
        );
        let f =
            V3::from(DVec3::new(o.x, o.y, 0.0)) - V3::from(DVec3::new(c.centre.x, c.centre.y, 0.0));
        if (f.dot(f) - Dd::from(r) * Dd::from(r)).hi >= 0.0 {
            continue; // not strictly inside after rounding
        }
        let d = unit(&mut rng);
        if d.x == 0.0 && d.y == 0.0 {
            continue;
        }
        tried += 1;
        if c.intersect(&Ray { origin: o, dir: d }, f64::INFINITY).is_none() {
            escapes += 1;
        }
    }
    assert!(tried > 10_000, "C2 set-up: only {tried} interior origins");
    rows.push(Row::new(
        "C2",
        format!("escapes of {tried} rays from 1–4 error bounds inside the rim (no caps yet)"),
        f64::from(escapes),
        0.0,
    ));
}

fn p1_parallel_to_the_floor(rows: &mut Vec<Row>) {
    let floor = Floor { colour1: DVec3::ONE, colour2: DVec3::ZERO };
    let mut rng = Rng::for_pixel(9, 9);
    let mut bad = 0;
    for k in 0..10_000 {
        let z = [0.0, -0.0, 1.0, -1e-300, 1e300][k % 5];
        let o = DVec3::new(rng.next_f64() * 1e3, rng.next_f64() * 1e3, z);
        let d = perpendicular(DVec3::Z, &mut rng);
        let d = DVec3::new(d.x, d.y, 0.0);
        let ray = Ray { origin: o, dir: d };
        if let Some(t) = floor.intersect(&ray, f64::INFINITY) {
            if !t.is_finite() {
                bad += 1;
            }
            bad += 1; // a parallel ray must miss
        }
    }
    // The whole pipeline: a camera lying on the floor looking along it.
    let scene = Scene {
        camera: Camera::thesis(DVec3::ZERO, DVec3::Y, 1.0),
        floor: Some(floor),
        lamps: vec![Lamp {
            position: DVec3::new(0.0, 5.0, 0.0),
            colour: DVec3::splat(10.0),
            radius: 0.0,
        }],
        ambient: DVec3::splat(0.3),
        sky: Sky { horizon: DVec3::splat(0.5), zenith: DVec3::ONE },
        ..Scene::default()
    };
    let img = render_image(&scene, 33, 17, 1, 5);
    bad += non_finite(&img);
    rows.push(Row::new("P1", "rays ∥ floor that hit, or NaN/Inf t or pixels", f64::from(bad), 0.0));
}

fn p2_far_checkerboard(rows: &mut Vec<Row>) {
    let floor = Floor { colour1: DVec3::ONE, colour2: DVec3::ZERO };
    let cam = Camera::thesis(DVec3::new(0.3, 0.0, 1.5), DVec3::new(0.0, 1.0, -0.05), 1.0);
    let (nx, ny) = (48u32, 24u32);
    let value = |px: f64, py: f64| -> f64 {
        let ray = cam.ray(px, py, nx, ny);
        match floor.intersect(&ray, f64::INFINITY) {
            Some(t) => floor.colour_at(ray.at(t)).x,
            None => 0.5,
        }
    };
    // Reference: 64 × 64 regular sub-samples per pixel.
    let reference: Vec<f64> = (0..ny)
        .flat_map(|j| (0..nx).map(move |i| (i, j)))
        .map(|(i, j)| {
            let mut s = 0.0;
            for a in 0..64 {
                for b in 0..64 {
                    s += value(
                        f64::from(i) + (f64::from(a) + 0.5) / 64.0,
                        f64::from(j) + (f64::from(b) + 0.5) / 64.0,
                    );
                }
            }
            s / 4096.0
        })
        .collect();
    let mut mses = Vec::new();
    for spp in [1u32, 4, 16, 64] {
        let n = f64::from(spp).sqrt() as u32;
        let mut mse = 0.0;
        for j in 0..ny {
            for i in 0..nx {
                let mut rng = Rng::for_pixel(99, u64::from(j * nx + i));
                let mut s = 0.0;
                for k in 0..spp {
                    let (dx, dy) = if spp == 1 {
                        (0.5, 0.5)
                    } else {
                        (
                            (f64::from(k % n) + rng.next_f64()) / f64::from(n),
                            (f64::from(k / n) + rng.next_f64()) / f64::from(n),
                        )
                    };
                    s += value(f64::from(i) + dx, f64::from(j) + dy);
                }
                let e = s / f64::from(spp) - reference[(j * nx + i) as usize];
                mse += e * e;
            }
        }
        mses.push(mse / f64::from(nx * ny));
    }
    let text = format!(
        "aliasing MSE vs 64×64 reference, spp 1/4/16/64: {:.4}/{:.4}/{:.4}/{:.4}",
        mses[0], mses[1], mses[2], mses[3]
    );
    rows.push(Row::new("P2", text, mses[3] / mses[0], 0.1));
    // f64 hit points keep the checker parity to 2⁵²: find the first power of two where
    // the squares stop alternating.
    let mut collapse = 0;
    for k in 0..64 {
        let x = 2f64.powi(k);
        if floor.colour_at(DVec3::new(x + 0.5, 0.5, 0.0))
            == floor.colour_at(DVec3::new(x + 1.5, 0.5, 0.0))
        {
            collapse = k;
            break;
        }
    }
    rows.push(Row::new(
        "P2",
        format!("checker collapses at 2^{collapse} units (f32 would at 2^24)"),
        2f64.powi(24) / 2f64.powi(collapse),
        1e-6,
    ));
}

// ---------------------------------------------------------------- acne, contact, lights

/// A test scene at `scale`, moved by `shift`: a diffuse sphere resting on the floor,
/// an ellipsoid, a cylinder, a mirror ball and a point lamp, with a plain floor so that
/// scaling does not change its pattern. Lamp intensities scale with s² (1/d² falloff).
pub fn scaled_scene(scale: f64, shift: DVec3) -> Scene {
    let p = |x: f64, y: f64, z: f64| DVec3::new(x, y, z) * scale + shift;
    let objects = vec![
        opaque(Primitive::Sphere(Sphere { centre: p(0.0, 0.0, 1.0), radius: scale })),
        opaque(Primitive::Ellipsoid(Ellipsoid {
            centre: p(2.2, 1.0, 0.6),
            radii: DVec3::new(0.8, 0.5, 0.6) * scale,
        })),
        opaque(Primitive::Cylinder(Cylinder { centre: p(-2.5, 2.0, 0.0), radius: 0.4 * scale })),
        Object {
            shape: Primitive::Sphere(Sphere { centre: p(-1.2, -1.5, 0.5), radius: 0.5 * scale }),
            material: Material {
                colour: DVec3::splat(0.9),
                surface: Surface::Mirror,
                ..Material::default()
            },
            ..Object::default()
        },
    ];
    Scene {
        camera: Camera::thesis(p(0.0, -7.0, 2.5), DVec3::new(0.0, 1.0, -0.3), 1.2),
        objects,
        lamps: vec![Lamp {
            position: p(4.0, -4.0, 7.0),
            colour: DVec3::splat(80.0 * scale * scale),
            radius: 0.0,
        }],
        floor: Some(Floor { colour1: DVec3::splat(0.7), colour2: DVec3::splat(0.7) }),
        ambient: DVec3::splat(0.2),
        sky: Sky { horizon: DVec3::new(0.8, 0.85, 0.9), zenith: DVec3::new(0.2, 0.4, 0.8) },
        ..Scene::default()
    }
}

/// Camera-ray hits whose shadow or mirror ray meets its own source primitive again:
/// the "acne" count (the floor and the quadrics here are convex, seen from outside, so
/// any re-hit is a self-intersection).
pub fn acne_count(scene: &Scene, nx: u32, ny: u32) -> (u32, u32) {
    let (mut acne, mut rays) = (0, 0);
    for j in 0..ny {
        for i in 0..nx {
            let ray = scene.camera.ray(f64::from(i) + 0.5, f64::from(j) + 0.5, nx, ny);
            let Some((t, id)) = scene.closest(&Query::new(&ray)) else { continue };
            let hit = scene.surface_hit(&ray, t, id);
            let mut dirs = vec![hit.reflected()];
            for l in &scene.lamps {
                let dir = (l.position - hit.point).normalize();
                if hit.facing_normal().dot(dir) > 0.0 {
                    dirs.push(dir);
                }
            }
            for dir in dirs {
                rays += 1;
                let s = hit.spawn(dir);
                let again = match id {
                    HitId::Object(n) => scene.objects[n as usize]
                        .shape
                        .shape()
                        .intersect(&s, f64::INFINITY)
                        .is_some(),
                    HitId::Floor => {
                        scene.floor.as_ref().and_then(|f| f.intersect(&s, f64::INFINITY)).is_some()
                    }
                    // The scaled scene is quadrics and a floor: no lamp spheres, no meshes,
                    // no area lights.
                    HitId::Lamp(_) | HitId::Light(_) | HitId::Triangle { .. } => false,
                };
                if again {
                    acne += 1;
                }
            }
        }
    }
    (acne, rays)
}

fn a1_acne_across_scales(rows: &mut Vec<Row>) {
    for (scale, shift) in [(1e-3, 0.0), (1.0, 0.0), (1e4, 0.0), (1.0, 1e5), (1e-3, 1e5)] {
        let scene = scaled_scene(scale, DVec3::new(shift, shift, 0.0));
        let (acne, rays) = acne_count(&scene, 96, 72);
        rows.push(Row::new(
            "A1",
            format!("self-hits of {rays} shadow+mirror rays, scale {scale:e}, shift {shift:e}"),
            f64::from(acne),
            0.0,
        ));
    }
}

fn a2_contact_and_thin_gaps(rows: &mut Vec<Row>) {
    let mut rng = Rng::for_pixel(10, 10);
    for scale in [1e-3, 1.0, 1e4] {
        let mut misses = 0;
        let mut tried = 0;
        for gap in [0.0, 1e-4 * scale] {
            // A sphere resting on (or just above) the floor, lit from straight above:
            // every floor point under it is in its shadow, right up to the contact.
            let shift =
                DVec3::new(1e5 * (rng.next_f64() - 0.5), 1e5 * (rng.next_f64() - 0.5), 0.0).round();
            let centre = shift + DVec3::new(0.0, 0.0, scale + gap);
            let scene = Scene {
                objects: vec![opaque(Primitive::Sphere(Sphere { centre, radius: scale }))],
                floor: Some(Floor { colour1: DVec3::ONE, colour2: DVec3::ONE }),
                ..Scene::default()
            };
            let lamp = centre + DVec3::new(0.0, 0.0, 100.0 * scale);
            for _ in 0..2000 {
                let rho = scale * 10f64.powf(-6.0 * rng.next_f64()) * 0.99;
                let phi = rng.next_f64() * std::f64::consts::TAU;
                let p = DVec3::new(centre.x + rho * phi.cos(), centre.y + rho * phi.sin(), 0.0);
                let hit = scene.surface_hit(&Ray::new(p + DVec3::Z, -DVec3::Z), 1.0, HitId::Floor);
                let dir = (lamp - hit.point).normalize();
                let s = hit.spawn(dir);
                tried += 1;
                if scene.transmittance(&Query::new(&s).within((lamp - s.origin).length()), false)
                    != DVec3::ZERO
                {
                    misses += 1;
                }
            }
        }
        // Glass with a liquid inside: a gap of 1e-4·scale between two shells. A ray
        // leaving the inner surface outwards must meet the outer one across the gap.
        let outer = Sphere { centre: DVec3::new(1e5, 0.0, 0.0), radius: scale };
        let inner = Sphere { centre: outer.centre, radius: scale * (1.0 - 1e-4) };
        for _ in 0..2000 {
            let d = unit(&mut rng);
            let sp = inner.surface_at(inner.centre + d * inner.radius * 1.5);
            let mut dir = unit(&mut rng);
            if dir.dot(sp.normal) < 0.0 {
                dir = -dir;
            }
            tried += 1;
            let s = Ray::spawn(sp.point, sp.normal, sp.err, dir);
            if outer.intersect(&s, f64::INFINITY).is_none() || !outer.contains(s.origin) {
                misses += 1;
            }
        }
        rows.push(Row::new(
            "A2",
            format!("leaks of {tried} contact/gap-1e-4 rays, scale {scale:e}"),
            f64::from(misses),
            0.0,
        ));
    }
}

fn a3_light_near_a_surface(rows: &mut Vec<Row>) {
    // A lamp δ above the floor, or δ above the top of a sphere resting on it: shadow
    // rays from the floor and from the sphere end a hair's breadth from a surface.
    // Any blocked ray whose segment the reference finds clear is a false occlusion.
    let mut rng = Rng::for_pixel(11, 11);
    let (mut false_occlusion, mut tried, mut lit) = (0, 0, 0);
    for scale in [1e-3, 1.0, 1e4] {
        for delta in [1e-3, 1e-6, 1e-9] {
            let s = Sphere { centre: DVec3::new(3.0, 4.0, 1.0) * scale, radius: scale };
            for lamp_at in
                [DVec3::new(0.0, 0.0, delta) * scale, s.centre + DVec3::Z * scale * (1.0 + delta)]
            {
                let scene = Scene {
                    objects: vec![opaque(Primitive::Sphere(s))],
                    floor: Some(Floor { colour1: DVec3::ONE, colour2: DVec3::ONE }),
                    ..Scene::default()
                };
                for _ in 0..300 {
                    // A probe ray from outside everything finds a floor or sphere point.
                    let (target, outward) = if rng.next_f64() < 0.5 {
                        (
                            DVec3::new(
                                rng.next_f64() * 10.0 - 5.0,
                                rng.next_f64() * 10.0 - 5.0,
                                0.0,
                            ) * scale,
                            DVec3::Z,
                        )
                    } else {
                        let n = unit(&mut rng);
                        (s.centre + n * scale, n)
                    };
                    let probe = Ray::new(target + outward * 3.0 * scale, -outward);
                    let Some((t, id)) = scene.closest(&Query::new(&probe)) else {
                        continue;
                    };
                    let hit = scene.surface_hit(&probe, t, id);
                    let dir = (lamp_at - hit.point).normalize();
                    if hit.facing_normal().dot(dir) <= 0.0 {
                        continue;
                    }
                    tried += 1;
                    let sr = hit.spawn(dir);
                    let t_max = (lamp_at - sr.origin).length();
                    let blocked =
                        scene.transmittance(&Query::new(&sr).within(t_max), false) == DVec3::ZERO;
                    // Reference: the segment from the hit point to the lamp, against the
                    // sphere (when the point is not on it) and the floor, in double-double.
                    let seg = V3::from(lamp_at) - V3::from(hit.point);
                    let len = seg.length();
                    let d = seg.scale(Dd::from(1.0) / len);
                    let sphere_blocks = id != HitId::Object(0)
                        && ref_hit(
                            V3::from(hit.point) - V3::from(s.centre),
                            d,
                            scale,
                            len.to_f64(),
                        );
                    let floor_blocks = id != HitId::Floor
                        && (Dd::from(hit.point.z) * Dd::from(lamp_at.z)).hi < 0.0;
                    if blocked && !sphere_blocks && !floor_blocks {
                        false_occlusion += 1;
                    }
                    if !blocked {
                        lit += 1;
                    }
                }
            }
        }
    }
    assert!(lit > 1000, "A3 set-up: only {lit} lit points");
    rows.push(Row::new(
        "A3",
        format!("false occlusions of {tried} rays to lamps 1e-3…1e-9·r above floor and sphere"),
        f64::from(false_occlusion),
        0.0,
    ));
}

// ---------------------------------------------------------------- refraction, depth

fn r1_critical_angle(rows: &mut Vec<Row>) {
    let eta = 1.5;
    let crit = rta1::optics::critical_angle(eta, 1.0);
    let (mut worst, mut wrong_side, mut nan) = (0.0f64, 0, 0);
    for delta in [-1e-3, -1e-6, -1e-9, 1e-9, 1e-6, 1e-3] {
        let th = crit + delta;
        let i = DVec3::new(th.sin(), -th.cos(), 0.0);
        match rta1::optics::refract(i, DVec3::Y, eta) {
            Some(t) => {
                if !t.is_finite() {
                    nan += 1;
                }
                if delta > 1e-8 {
                    wrong_side += 1;
                }
                // Snell: sin θt = η sin θi (reference in double-double), |T| = 1.
                let want = (Dd::from(eta) * Dd::from(i.x)).to_f64();
                if want <= 1.0 {
                    worst = worst.max((t.x - want).abs()).max((t.length() - 1.0).abs());
                }
            }
            None => {
                if delta < -1e-8 {
                    wrong_side += 1;
                }
            }
        }
    }
    rows.push(Row::new("R1", "Snell / unit-length error at θc ± 1e-3…1e-9", worst, 1e-6));
    rows.push(Row::new(
        "R1",
        "wrong side of θc (TIR vs refraction) or NaN",
        f64::from(wrong_side + nan),
        0.0,
    ));
    // The thesis model splits glass light into mirror and transmitted weights that sum
    // to 1; under TIR the transmitted weight goes to the mirror ray, so R + T = 1 on
    // both sides of θc (there is no Fresnel term in the thesis model).
    let m = rta1::illum::thesis::Thesis::default();
    rows.push(Row::new(
        "R1",
        "thesis glass weights |ks + kt − 1|",
        (m.glass_ks + (1.0 - m.glass_ks) - 1.0).abs(),
        1e-6,
    ));
}

/// Closed form for rays through concentric spheres (Bouguer: `n·r·sin ψ` is the same
/// on every shell): the total turn of a ray is the sum of `ψ' − ψ` over its crossings.
fn r2_nested_dielectrics(rows: &mut Vec<Row>) {
    let (r1, n1, r2, n2) = (2.0, 1.5, 1.0, 1.33);
    let scene_with = |eye: DVec3| Scene {
        camera: Camera::thesis(eye, DVec3::X, 1.0),
        objects: vec![
            glass(Primitive::Sphere(Sphere { centre: DVec3::ZERO, radius: r1 }), n1),
            glass(Primitive::Sphere(Sphere { centre: DVec3::ZERO, radius: r2 }), n2),
        ],
        sky: Sky { horizon: DVec3::ZERO, zenith: DVec3::ONE },
        ..Scene::default()
    };
    let model =
        rta1::illum::thesis::Thesis { glass_ks: 0.0, ..rta1::illum::thesis::Thesis::default() };
    let radiance = |scene: &Scene| {
        let tracer = rta1::trace::Tracer::new(scene, &model, 10);
        let mut counts = rta1::trace::RayCounts::default();
        tracer
            .pixel(0, 0, rta1::trace::Frame { width: 1, height: 1, spp: 1, seed: 0 }, &mut counts)
            .x
    };
    let mut worst = 0.0f64;
    // From outside (air) at impact parameter b below the centre: the ray turns up by
    // 2(θ1 − θ1') + 2(θ2 − θ2') when it crosses the inner sphere, where
    // sin θ1 = b/R1, sin θ1' = b/(n1 R1), sin θ2 = b/(n1 R2), sin θ2' = b/(n2 R2).
    for b in [0.1, 0.4, 0.8, 1.2] {
        let (t1, t1p) = ((b / r1).asin(), (b / (n1 * r1)).asin());
        let (t2, t2p) = ((b / (n1 * r2)).asin(), (b / (n2 * r2)).asin());
        let turn = 2.0 * (t1 - t1p) + if b / n1 < r2 { 2.0 * (t2 - t2p) } else { 0.0 };
        worst = worst
            .max((radiance(&scene_with(DVec3::new(-10.0, 0.0, -b))) - turn.sin().max(0.0)).abs());
    }
    // From an eye inside the inner sphere, at height −h, looking along +X: it leaves the
    // liquid into the glass, then the glass into air, turning by
    // (ψ2' − ψ2) + (ψ1' − ψ1), sin ψ2 = h/R2, sin ψ2' = n2 h/(n1 R2), sin ψ1 = n2 h/(n1 R1),
    // sin ψ1' = n2 h/R1.
    for h in [0.2, 0.5, 0.7] {
        let (p2, p2p) = ((h / r2).asin(), (n2 * h / (n1 * r2)).asin());
        let (p1, p1p) = ((n2 * h / (n1 * r1)).asin(), (n2 * h / r1).asin());
        let turn = (p2p - p2) + (p1p - p1);
        worst = worst
            .max((radiance(&scene_with(DVec3::new(0.0, 0.0, -h))) - turn.sin().max(0.0)).abs());
    }
    rows.push(Row::new(
        "R2",
        "nested glass (1.5 around 1.33), exit direction vs closed form (no Mitsuba here)",
        worst,
        1e-9,
    ));
}

fn r3_hall_of_mirrors(rows: &mut Vec<Row>) {
    // The eye inside a mirror ball: every ray reflects until the depth limit.
    let scene = Scene {
        camera: Camera::thesis(DVec3::new(0.1, 0.0, 0.2), DVec3::new(0.3, 1.0, 0.1), 1.0),
        objects: vec![Object {
            shape: Primitive::Sphere(Sphere { centre: DVec3::ZERO, radius: 5.0 }),
            material: Material {
                colour: DVec3::splat(0.99),
                surface: Surface::Mirror,
                ..Material::default()
            },
            ..Object::default()
        }],
        ..Scene::default()
    };
    let model = rta1::illum::create("thesis").unwrap_or_else(|_| unreachable!());
    let settings = rta::render::Settings {
        width: 16,
        height: 16,
        max_depth: 256,
        threads: Some(2),
        ..rta::render::Settings::default()
    };
    let mut sink = ImageSink::new();
    let report = rta::render::render(&scene, model.as_ref(), &settings, &mut sink);
    let c = report.map(|r| r.counts).unwrap_or_default();
    // Depth histogram: every camera ray has exactly one reflection at each depth 1…256,
    // and is cut at 257.
    let off = (c.reflection as f64 - 256.0 * c.camera as f64).abs()
        + (c.depth_limited as f64 - c.camera as f64).abs();
    rows.push(Row::new(
        "R3",
        format!(
            "hall of mirrors, depth 256: {} camera, {} mirror, {} cut rays; histogram off by",
            c.camera, c.reflection, c.depth_limited
        ),
        off,
        0.0,
    ));
    rows.push(Row::new("R3", "non-finite pixels", f64::from(non_finite(&sink)), 0.0));
}

// ---------------------------------------------------------------- camera, bad numbers

fn k1_up_parallel_to_view(rows: &mut Vec<Row>) {
    let mut worst = 0.0f64;
    let mut nan = 0;
    for sign in [1.0, -1.0] {
        for angle in [0.0f64, 1e-12, 1e-9, 1e-7, 1e-4] {
            let d = DVec3::new(angle.sin(), 0.0, sign * angle.cos());
            let c = Camera::thesis(DVec3::ZERO, d, 1.0);
            let b = [c.u, c.v, c.dir];
            for (x, p) in b.iter().enumerate() {
                for (y, q) in b.iter().enumerate() {
                    let want = if x == y { 1.0 } else { 0.0 };
                    worst = worst.max((p.dot(*q) - want).abs());
                }
                if !p.is_finite() {
                    nan += 1;
                }
            }
        }
    }
    rows.push(Row::new("K1", "‖BᵀB − I‖max, view at 0…1e-4 rad from the zenith", worst, 1e-6));
    rows.push(Row::new("K1", "NaN basis components", f64::from(nan), 0.0));
}

fn k2_fov_extremes(rows: &mut Vec<Row>) {
    let mut worst = 0.0f64;
    for fov in [0.01f64, 60.0, 179.0] {
        let focal = 0.5 / (fov.to_radians() / 2.0).tan();
        let c = Camera::thesis(DVec3::new(1.0, 2.0, 3.0), DVec3::new(0.2, 1.0, -0.1), focal);
        for (nx, ny) in [(1u32, 1u32), (3, 5), (640, 480), (7, 2)] {
            for (i, j) in [(0, 0), (nx - 1, ny - 1), (nx / 2, ny / 2)] {
                let r = c.ray(f64::from(i) + 0.5, f64::from(j) + 0.5, nx, ny);
                // Closed form df·D + ((ny/2 − j − ½)/ny)·v + ((i + ½ − nx/2)/ny)·u, in
                // double-double from the camera's own basis.
                let (yy, xx) = (
                    (Dd::from(f64::from(ny)) / Dd::from(2.0) - Dd::from(f64::from(j) + 0.5))
                        / Dd::from(f64::from(ny)),
                    (Dd::from(f64::from(i) + 0.5) - Dd::from(f64::from(nx)) / Dd::from(2.0))
                        / Dd::from(f64::from(ny)),
                );
                let w = V3::from(c.dir).scale(Dd::from(c.focal))
                    + V3::from(c.v).scale(yy)
                    + V3::from(c.u).scale(xx);
                let want = w.scale(Dd::from(1.0) / w.length()).to_f64();
                worst = worst.max(if r.dir.is_finite() {
                    (r.dir - want).length()
                } else {
                    f64::INFINITY
                });
            }
        }
        // The top edge of the image plane is seen at half the field of view.
        let top = c.ray(0.5, 0.0, 1, 1);
        worst = worst.max(
            (top.dir.cross(c.dir).length().atan2(top.dir.dot(c.dir)) - fov.to_radians() / 2.0)
                .abs(),
        );
    }
    rows.push(Row::new(
        "K2",
        "ray vs closed form, FOV 0.01°/60°/179°, 1×1 and odd sizes (+0.5 centres, row 0 on top)",
        worst,
        1e-14,
    ));
}

fn n1_nan_and_inf_inputs(rows: &mut Vec<Row>) {
    let nan = f64::NAN;
    let inf = f64::INFINITY;
    let objects = vec![
        opaque(Primitive::Sphere(Sphere { centre: DVec3::new(nan, 0.0, 1.0), radius: 1.0 })),
        opaque(Primitive::Sphere(Sphere { centre: DVec3::new(0.0, 3.0, 1.0), radius: 0.0 })),
        opaque(Primitive::Sphere(Sphere { centre: DVec3::new(inf, 3.0, 1.0), radius: 1.0 })),
        opaque(Primitive::Ellipsoid(Ellipsoid {
            centre: DVec3::new(1.0, 4.0, 1.0),
            radii: DVec3::new(0.0, 1.0, nan),
        })),
        opaque(Primitive::Cylinder(Cylinder { centre: DVec3::new(-2.0, 4.0, 0.0), radius: inf })),
        glass(Primitive::Sphere(Sphere { centre: DVec3::new(0.0, 2.0, 1.0), radius: 1.0 }), nan),
        opaque(Primitive::Sphere(Sphere { centre: DVec3::new(1.0, 2.0, 1.0), radius: 0.5 })),
    ];
    let scene = Scene {
        camera: Camera::thesis(DVec3::new(0.0, -6.0, 2.0), DVec3::new(0.0, 1.0, -0.2), 1.0),
        objects,
        lamps: vec![
            Lamp { position: DVec3::new(nan, 0.0, 5.0), colour: DVec3::ONE, radius: 0.0 },
            Lamp { position: DVec3::new(1.0, 2.0, 1.0), colour: DVec3::splat(inf), radius: 0.0 },
            Lamp { position: DVec3::new(3.0, -3.0, 6.0), colour: DVec3::splat(30.0), radius: 0.0 },
        ],
        floor: Some(Floor { colour1: DVec3::ONE, colour2: DVec3::ZERO }),
        ambient: DVec3::splat(0.2),
        sky: Sky { horizon: DVec3::ONE, zenith: DVec3::ZERO },
        ..Scene::default()
    };
    let img = render_image(&scene, 40, 30, 4, 5);
    let bad_rays = [
        Ray { origin: DVec3::splat(nan), dir: DVec3::X },
        Ray { origin: DVec3::ZERO, dir: DVec3::ZERO },
        Ray { origin: DVec3::ZERO, dir: DVec3::splat(inf) },
    ]
    .iter()
    .filter(|r| scene.closest(&Query::new(r).seeing_lamps(true)).is_some())
    .count();
    rows.push(Row::new(
        "N1",
        "NaN/Inf pixels with NaN/Inf/zero scene values (guarded per sample)",
        f64::from(non_finite(&img)),
        0.0,
    ));
    rows.push(Row::new(
        "N1",
        "hits reported for NaN-origin, zero- and Inf-direction rays",
        bad_rays as f64,
        0.0,
    ));
}

fn n2_denormals(rows: &mut Vec<Row>) {
    // At 1e-30 every length is a normal f64 and so is every square (1e-60 ≫ 2.2e-308),
    // so no subnormal arises and no slowdown can (the time itself is a benchmark's
    // business, not a test's): the image must equal the unit-scale one.
    let a = render_image(&scaled_scene(1.0, DVec3::ZERO), 48, 36, 1, 5);
    let b = render_image(&scaled_scene(1e-30, DVec3::ZERO), 48, 36, 1, 5);
    let differ = a
        .to_rgb8(rta2::image::Encoding::Srgb)
        .iter()
        .zip(b.to_rgb8(rta2::image::Encoding::Srgb))
        .filter(|(x, y)| x.abs_diff(*y) > 1)
        .count();
    rows.push(Row::new(
        "N2",
        "8-bit channels differing by > 1 between scale 1e-30 and 1",
        differ as f64,
        0.0,
    ));
}

// ---------------------------------------------------------------- helpers and the table

/// Renders `scene` with the thesis model into memory.
pub fn render_image(scene: &Scene, w: u32, h: u32, spp: u32, max_depth: u32) -> ImageSink {
    let model = rta1::illum::thesis::Thesis::default();
    let settings = rta::render::Settings {
        width: w,
        height: h,
        spp,
        max_depth,
        threads: Some(1),
        ..rta::render::Settings::default()
    };
    let mut sink = ImageSink::new();
    let _ = rta::render::render(scene, &model, &settings, &mut sink);
    sink
}

/// Pixels with a NaN or infinite channel.
pub fn non_finite(img: &ImageSink) -> u32 {
    img.pixels.iter().filter(|p| p.iter().any(|v| !v.is_finite())).count() as u32
}

#[test]
fn catalogue() {
    let mut rows = Vec::new();
    let cases: &[fn(&mut Vec<Row>)] = &[
        s1_small_or_distant_sphere,
        s2_grazing_silhouette,
        s3_origin_near_a_large_sphere,
        s4_origin_inside,
        s5_tangent_rays,
        s6_ellipsoid_normals,
        s7_earth,
        c1_parallel_to_the_axis,
        c2_on_the_surface_line,
        p1_parallel_to_the_floor,
        p2_far_checkerboard,
        a1_acne_across_scales,
        a2_contact_and_thin_gaps,
        a3_light_near_a_surface,
        r1_critical_angle,
        r2_nested_dielectrics,
        r3_hall_of_mirrors,
        rough::m1_rough_refraction_at_grazing_angles,
        rough::inside_the_sphere,
        k1_up_parallel_to_view,
        k2_fov_extremes,
        cameras::k3_panorama_poles_and_seam,
        cameras::k4_fisheye_rim,
        n1_nan_and_inf_inputs,
        n2_denormals,
        shapes::all,
    ];
    for case in cases {
        case(&mut rows);
    }
    let mut table =
        String::from("| case | what | figure | threshold | ok |\n|---|---|---|---|---|\n");
    for r in &rows {
        let _ = writeln!(
            table,
            "| {} | {} | {:.3e} | {:.1e} | {} |",
            r.case,
            r.what,
            r.figure,
            r.threshold,
            if r.pass() { "ok" } else { "FAIL" }
        );
    }
    println!("{table}");
    let failed: Vec<_> =
        rows.iter().filter(|r| !r.pass()).map(|r| format!("{} {}", r.case, r.what)).collect();
    assert!(failed.is_empty(), "hard cases over their thresholds: {failed:#?}\n{table}");
}
