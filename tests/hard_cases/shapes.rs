//! Rows Q1–Q2 (the torus's quartic) and G1–G3 (CSG) of the catalogue.
//!
//! Every torus row places the torus in a random rigid frame (turned and moved), builds
//! rays whose roots have a closed form in the torus's own frame (lines through its
//! axis, lines parallel to it, lines tangent to its equator), and counts NaN roots,
//! missed roots (fewer than the closed form has) and the largest relative root error.

use super::Row;
use glam::{DAffine3, DQuat, DVec3};
use rta1::primitives::capped::CappedCylinder;
use rta1::primitives::cone::Cone;
use rta1::primitives::csg::{Csg, Op};
use rta1::primitives::cuboid::Cuboid;
use rta1::primitives::frame::Frame;
use rta1::primitives::quadric::{Cylinder, Ellipsoid, Sphere};
use rta1::primitives::torus::Torus;
use rta1::primitives::{Primitive, Shape};
use rta1::ray::Ray;
use rta1::sampling::Rng;
use std::sync::Arc;

/// What a set of torus rays measured.
#[derive(Default)]
struct Tally {
    rays: usize,
    nan: usize,
    missed: usize,
    extra: usize,
    worst: f64,
}

impl Tally {
    /// The torus in frame `m` against the local ray `(o, d)` whose roots are `want`.
    fn check(&mut self, major: f64, minor: f64, m: DAffine3, o: DVec3, d: DVec3, want: &[f64]) {
        let torus = Torus { major, minor, frame: Frame::from_world(m).unwrap() };
        let ray = Ray { origin: m.transform_point3(o), dir: m.transform_vector3(d) };
        let got = torus.all_roots(&ray);
        let got = got.as_slice();
        self.rays += 1;
        self.nan += got.iter().filter(|t| !t.is_finite()).count();
        self.missed += want.len().saturating_sub(got.len());
        self.extra += got.len().saturating_sub(want.len());
        if got.len() == want.len() {
            for (g, w) in got.iter().zip(want) {
                self.worst = self.worst.max((g - w).abs() / w.abs());
            }
        }
    }

    fn rows(&self, case: &'static str, what: &str, rows: &mut Vec<Row>) {
        rows.push(Row::new(
            case,
            format!("{what}: largest relative root error ({} rays)", self.rays),
            self.worst,
            1e-9,
        ));
        rows.push(Row::new(
            case,
            format!(
                "{what}: NaN roots + missed roots + extra roots ({} + {} + {})",
                self.nan, self.missed, self.extra
            ),
            (self.nan + self.missed + self.extra) as f64,
            0.0,
        ));
    }
}

/// A random rigid placement within `reach` of the origin.
fn rigid(rng: &mut Rng, reach: f64) -> DAffine3 {
    let mut u = || rng.next_f64() * 2.0 - 1.0;
    let axis = DVec3::new(u(), u(), u()).normalize_or(DVec3::Z);
    let turn = DQuat::from_axis_angle(axis, 3.0 * u());
    DAffine3::from_rotation_translation(turn, reach * DVec3::new(u(), u(), u()))
}

/// Lines through the axis at height `z` (|z| < r), from distance `dist` before the
/// axis: four roots `dist ± (R ± w)`, `w = √((r − z)(r + z))`.
fn through_the_axis(t: &mut Tally, rng: &mut Rng, big: f64, small: f64, dist: f64, z: f64) {
    let phi = rng.next_f64() * std::f64::consts::TAU;
    let d = DVec3::new(phi.cos(), phi.sin(), 0.0);
    let o = DVec3::new(0.0, 0.0, z) - dist * d;
    let w = ((small - z) * (small + z)).sqrt();
    let want = [dist - big - w, dist - big + w, dist + big - w, dist + big + w];
    t.check(big, small, rigid(rng, 10.0), o, d, &want);
}

/// Q1: rays tangent-close to the outer equator and over the top of the tube.
fn u1_grazing(rows: &mut Vec<Row>) {
    let mut rng = Rng::for_pixel(21, 1);
    let mut t = Tally::default();
    let (big, small) = (1.0f64, 0.25f64);
    for k in 0..4000 {
        let delta = [1e-2, 1e-4, 1e-6, 1e-8][k % 4];
        // In the equator's plane at distance b from the axis (b > R − r): two roots.
        let b = (big + small) * (1.0 - delta);
        let h = ((big + small - b) * (big + small + b)).sqrt();
        let dist = 5.0;
        let o = DVec3::new(-dist, b, 0.0);
        t.check(big, small, rigid(&mut rng, 10.0), o, DVec3::X, &[dist - h, dist + h]);
        // Over the top of the tube, through the axis.
        through_the_axis(&mut t, &mut rng, big, small, dist, small * (1.0 - delta));
    }
    t.rows("Q1", "torus, grazing (equator and tube top, 1 − δ, δ to 1e-8)", rows);
}

/// Q1: rays parallel to the axis, through the tube and through the hole.
fn u2_along_the_axis(rows: &mut Vec<Row>) {
    let mut rng = Rng::for_pixel(21, 2);
    let mut t = Tally::default();
    let (big, small) = (1.0f64, 0.25f64);
    for k in 0..4000 {
        let s = [0.0, 0.5, -0.5, 0.99, -0.99, 1.0 - 1e-6, -(1.0 - 1e-6), 0.3][k % 8];
        let rho = big + small * s;
        let phi = rng.next_f64() * std::f64::consts::TAU;
        let dist = 3.0;
        let up = if k % 2 == 0 { 1.0 } else { -1.0 };
        let o = DVec3::new(rho * phi.cos(), rho * phi.sin(), -up * dist);
        let w = ((small - (rho - big)) * (small + (rho - big))).sqrt();
        t.check(big, small, rigid(&mut rng, 10.0), o, up * DVec3::Z, &[dist - w, dist + w]);
        // The axis itself and a line just inside the hole: no root.
        let hole = [0.0, big - small - 1e-9][k % 2];
        let o = DVec3::new(hole * phi.cos(), hole * phi.sin(), -dist);
        t.check(big, small, rigid(&mut rng, 10.0), o, DVec3::Z, &[]);
    }
    t.rows("Q1", "torus, rays along the axis (through the tube, the axis, the hole)", rows);
}

/// Q1: thin and fat tubes, minor radius 0.5, 1e-2 and 1e-4.
fn u3_thin_tube(rows: &mut Vec<Row>) {
    let mut rng = Rng::for_pixel(21, 3);
    let mut t = Tally::default();
    for k in 0..6000 {
        let (big, small) = (1.0f64, [0.5, 1e-2, 1e-4][k % 3]);
        let z = small * 0.99 * (rng.next_f64() * 2.0 - 1.0);
        through_the_axis(&mut t, &mut rng, big, small, 3.0, z);
        let s = 0.99 * (rng.next_f64() * 2.0 - 1.0);
        let rho = big + small * s;
        let o = DVec3::new(rho, 0.0, -2.0);
        let w = ((small - (rho - big)) * (small + (rho - big))).sqrt();
        t.check(big, small, rigid(&mut rng, 10.0), o, DVec3::Z, &[2.0 - w, 2.0 + w]);
    }
    t.rows("Q1", "torus, minor radius 0.5, 1e-2, 1e-4", rows);
}

/// Q2: the origin 1e6 away.
fn u4_far_origin(rows: &mut Vec<Row>) {
    let mut rng = Rng::for_pixel(21, 4);
    let mut t = Tally::default();
    for _ in 0..4000 {
        let z = 0.25 * 0.99 * (rng.next_f64() * 2.0 - 1.0);
        through_the_axis(&mut t, &mut rng, 1.0, 0.25, 1e6, z);
    }
    t.rows("Q2", "torus, origin at 1e6", rows);
    // The image of a turned torus under a lamp, and the same scene moved by 1e6.
    let image = |shift: DVec3| {
        let frame = DAffine3::from_rotation_translation(DQuat::from_rotation_x(1.0), shift);
        let torus = Torus { major: 1.0, minor: 0.3, frame: Frame::from_world(frame).unwrap() };
        let scene = rta1::scene::Scene {
            camera: rta1::camera::Camera::thesis(
                shift + DVec3::new(0.0, -4.0, 1.0),
                DVec3::new(0.0, 4.0, -1.0),
                1.0,
            ),
            objects: vec![super::opaque(Primitive::Torus(Arc::new(torus)))],
            lamps: vec![rta1::scene::Lamp {
                position: shift + DVec3::new(3.0, -3.0, 5.0),
                colour: DVec3::splat(40.0),
                radius: 0.0,
            }],
            ..rta1::scene::Scene::default()
        };
        super::render_image(&scene, 64, 64, 1, 2)
    };
    let (near, far) = (image(DVec3::ZERO), image(DVec3::new(1e6, -1e6, 1e6)));
    let differ = near
        .pixels
        .iter()
        .zip(&far.pixels)
        .filter(|(a, b)| a.iter().zip(b.iter()).any(|(x, y)| (x - y).abs() > 1.0 / 255.0))
        .count();
    let lit = near.pixels.iter().filter(|p| p.iter().any(|&v| v > 0.0)).count();
    assert!(lit > 200, "the torus is in view ({lit} pixels)");
    rows.push(Row::new(
        "Q2",
        format!("torus scene moved by 1e6 vs at the origin, 64²: share of pixels off by > 1/255 ({differ} of {}; 0 NaN: {})", near.pixels.len(), super::non_finite(&far)),
        differ as f64 / near.pixels.len() as f64 + f64::from(super::non_finite(&far)),
        1e-3,
    ));
}

// ---------------------------------------------------------------- CSG

/// G1: POV-Ray's coincident example `difference { box { -1, 1 } cylinder { -z, z, 0.5 } }`
/// (the hole along rta's z), 512² camera rays against the solid's closed form: the
/// box's faces outside the hole and the hole's wall. A speckle is a pixel whose hit
/// (or miss) differs from it.
fn g1_coincident_difference(rows: &mut Vec<Row>) {
    // As it stands (box and cutter compute the shared faces by the same formula, so the
    // tie is exact), and scaled, turned about z and moved (the box in its frame, the
    // cutter in the scene's: the tied distances differ by rounding, which is what the
    // tie rule is for). The closed form is the solid's in its own frame; a rigid map
    // times 1.1 scales every distance by 1.1, so a local distance is divided by it.
    let placements = [
        ("as it stands", DAffine3::IDENTITY),
        (
            "scaled by 1.1, turned 25° about z and moved",
            DAffine3::from_scale_rotation_translation(
                DVec3::splat(1.1),
                DQuat::from_rotation_z(25f64.to_radians()),
                DVec3::new(0.3, 0.1, 1.0),
            ),
        ),
    ];
    for (what, m) in placements {
        let csg = rta1::primitives::frame::place(&Primitive::Csg(Arc::new(pov_example())), m)
            .unwrap_or_else(|e| panic!("{e}"));
        let eye = m.transform_point3(DVec3::new(1.2, -1.9, 4.0));
        let cam = rta1::camera::Camera::thesis(eye, m.translation - eye, 1.2);
        let back = m.inverse();
        let n = 512;
        let mut speckles = 0;
        let mut hits = 0;
        for j in 0..n {
            for i in 0..n {
                let ray = cam.ray(i as f64 + 0.5, j as f64 + 0.5, n, n);
                let got = csg.intersect(&ray, f64::INFINITY);
                let dir = back.transform_vector3(ray.dir);
                let local = Ray { origin: back.transform_point3(ray.origin), dir: dir.normalize() };
                let want = closed_form_hit(&local).map(|t| t / dir.length());
                hits += usize::from(want.is_some());
                let same = match (got, want) {
                    (None, None) => true,
                    (Some(a), Some(b)) => (a - b).abs() <= 1e-9 * b,
                    _ => false,
                };
                speckles += usize::from(!same);
            }
        }
        assert!(hits > 10_000, "the camera sees the solid ({hits} hits)");
        rows.push(Row::new(
            "G1",
            format!("difference {{ box {{-1, 1}} cylinder {{-z, z, 0.5}} }} {what}, 512² rays: speckle pixels ({hits} hits)"),
            speckles as f64,
            0.0,
        ));
    }
}

fn pov_example() -> Csg {
    Csg::new(
        Op::Difference,
        vec![
            Primitive::Cuboid(Arc::new(Cuboid::aligned(DVec3::splat(-1.0), DVec3::ONE))),
            Primitive::CappedCylinder(CappedCylinder {
                centre: DVec3::ZERO,
                radius: 0.5,
                z0: -1.0,
                z1: 1.0,
                caps: true,
            }),
        ],
    )
}

/// The first hit of the box with a hole: a box face at a point outside the hole's
/// radius, or the hole's wall inside the box.
fn closed_form_hit(ray: &Ray) -> Option<f64> {
    let (o, d) = (ray.origin, ray.dir);
    let mut best = f64::INFINITY;
    for k in 0..3 {
        for side in [-1.0, 1.0] {
            let t = (side - o[k]) / d[k];
            let p = ray.at(t);
            let on_face = (0..3).all(|j| j == k || p[j].abs() <= 1.0);
            let outside_hole = k != 2 || p.x * p.x + p.y * p.y >= 0.25;
            if t > 0.0 && t.is_finite() && on_face && outside_hole {
                best = best.min(t);
            }
        }
    }
    let (a, b, c) = (d.x * d.x + d.y * d.y, o.x * d.x + o.y * d.y, o.x * o.x + o.y * o.y - 0.25);
    let disc = b * b - a * c;
    if a > 0.0 && disc >= 0.0 {
        for t in [(-b - disc.sqrt()) / a, (-b + disc.sqrt()) / a] {
            if t > 0.0 && ray.at(t).z.abs() <= 1.0 {
                best = best.min(t);
            }
        }
    }
    best.is_finite().then_some(best)
}

/// A random closed solid of any kind, within about 1 of the origin.
fn random_solid(rng: &mut Rng) -> Primitive {
    let mut u = || rng.next_f64() * 2.0 - 1.0;
    let c = DVec3::new(u(), u(), u()) * 0.8;
    let size = 0.4 + 0.3 * (u() + 1.0);
    let kind = ((u() + 1.0) * 4.0) as usize;
    let turn = DQuat::from_axis_angle(DVec3::new(u(), u(), u()).normalize_or(DVec3::X), 3.0 * u());
    let frame = Frame::from_world(DAffine3::from_rotation_translation(turn, c)).unwrap();
    match kind {
        0 => Primitive::Sphere(Sphere { centre: c, radius: size }),
        1 => Primitive::Ellipsoid(Ellipsoid {
            centre: c,
            radii: DVec3::new(size, 0.5 * size + 0.1, 0.8 * size),
        }),
        2 => {
            if u() > 0.6 {
                Primitive::Cylinder(Cylinder { centre: c, radius: 0.5 * size })
            } else {
                Primitive::CappedCylinder(CappedCylinder {
                    centre: c,
                    radius: 0.6 * size,
                    z0: c.z - size,
                    z1: c.z + size * 0.7,
                    caps: true,
                })
            }
        }
        3 => Primitive::Cuboid(Arc::new(Cuboid {
            lo: -DVec3::new(size, 0.7 * size, 0.5 * size),
            hi: DVec3::new(0.8 * size, size, 0.6 * size),
            frame,
        })),
        4 => Primitive::Torus(Arc::new(Torus { major: size, minor: 0.35 * size, frame })),
        5 => Primitive::Cone(Arc::new(Cone {
            r0: size,
            r1: if u() > 0.0 { 0.0 } else { 0.4 * size },
            height: 1.5 * size,
            caps: true,
            frame,
        })),
        6 => Primitive::Framed(Arc::new(rta1::primitives::framed::Framed {
            inner: Primitive::Ellipsoid(Ellipsoid {
                centre: DVec3::ZERO,
                radii: DVec3::new(size, 0.4 * size, 0.7 * size),
            }),
            frame,
        })),
        _ => Primitive::Csg(Arc::new(Csg::new(
            Op::Merge,
            vec![Primitive::Sphere(Sphere { centre: c, radius: 0.7 * size })],
        ))),
    }
}

/// A random tree of depth at most `depth`.
fn random_tree(rng: &mut Rng, depth: usize) -> Primitive {
    if depth == 0 || rng.next_f64() < 0.25 {
        return random_solid(rng);
    }
    let op = Op::ALL[(rng.next_f64() * 4.0) as usize % 4];
    let n = 2 + usize::from(rng.next_f64() < 0.3);
    let children = (0..n).map(|_| random_tree(rng, depth - 1)).collect();
    Primitive::Csg(Arc::new(Csg::new(op, children)))
}

/// Every leaf's span ends along the ray (the places where membership may change).
fn leaf_events(p: &Primitive, ray: &Ray, out: &mut Vec<f64>) {
    match p {
        Primitive::Csg(c) => c.children.iter().for_each(|k| leaf_events(k, ray, out)),
        _ => {
            let mut s = Vec::new();
            p.spans(ray, &mut s);
            out.extend(s.iter().flat_map(|&(a, b)| [a, b]).filter(|t| t.is_finite()));
        }
    }
}

/// G2: random trees (depth ≤ 4, every solid kind, every operation) × random rays: the
/// interval result against brute-force point membership (the operands' `contains`)
/// between every two consecutive surface crossings of any leaf, and the normal at each
/// visible hit against membership just behind and in front of it.
fn g2_random_trees(rows: &mut Vec<Row>) {
    let rays: usize =
        std::env::var("RTA_G2_RAYS").ok().and_then(|s| s.parse().ok()).unwrap_or(100_000);
    let per_tree = 100;
    let mut rng = Rng::for_pixel(21, 5);
    let (mut mismatches, mut normals, mut tested, mut visible) = (0usize, 0usize, 0usize, 0usize);
    for _ in 0..rays.div_ceil(per_tree) {
        let tree = random_tree(&mut rng, 4);
        for _ in 0..per_tree {
            let mut u = || rng.next_f64() * 2.0 - 1.0;
            let ray = Ray::new(DVec3::new(u(), u(), u()) * 3.0, DVec3::new(u(), u(), u()));
            if !ray.is_valid() {
                continue;
            }
            let mut spans = Vec::new();
            tree.spans(&ray, &mut spans);
            let mut events = Vec::new();
            leaf_events(&tree, &ray, &mut events);
            events.extend(spans.iter().flat_map(|&(a, b)| [a, b]).filter(|t| t.is_finite()));
            events.sort_by(f64::total_cmp);
            events.dedup();
            let inside_spans = |t: f64| spans.iter().any(|&(a, b)| a < t && t < b);
            let mut probes: Vec<f64> = events
                .windows(2)
                .filter(|w| w[1] - w[0] > 1e-7)
                .map(|w| 0.5 * (w[0] + w[1]))
                .collect();
            if let (Some(first), Some(last)) = (events.first(), events.last()) {
                probes.extend([first - 1.0, last + 1.0]);
            } else {
                probes.push(0.0);
            }
            for t in probes {
                tested += 1;
                mismatches += usize::from(inside_spans(t) != tree.contains(ray.at(t)));
            }
            // The normal at each visible hit that stands clear of other crossings.
            for &(a, b) in &spans {
                for t in [a, b] {
                    let clear = events.iter().all(|&e| e == t || (e - t).abs() > 1e-5);
                    if !t.is_finite() || !clear {
                        continue;
                    }
                    visible += 1;
                    let sp = tree.surface_at(ray.at(t));
                    let h = 1e-6;
                    let ok = tree.contains(sp.point - h * sp.normal)
                        && !tree.contains(sp.point + h * sp.normal);
                    normals += usize::from(!ok);
                }
            }
        }
    }
    rows.push(Row::new(
        "G2",
        format!("CSG, {rays} random rays × random trees (depth ≤ 4): interval result vs point membership, mismatches over {tested} probes (RTA_G2_RAYS sets the count)"),
        mismatches as f64,
        0.0,
    ));
    rows.push(Row::new(
        "G2",
        format!("CSG normals at {visible} visible hits pointing out of the result: wrong ones"),
        normals as f64,
        0.0,
    ));
}

/// G3: two overlapping glass spheres: a ray through their overlap refracts twice when
/// they are merged, four times as a union (the TOML loader's scenes, the tracer's counts).
fn g3_merge_refracts_twice(rows: &mut Vec<Row>) {
    let scene = |op: &str| {
        let text = format!(
            "[camera]\neye = [-6.0, 0.05, 0.02]\ndirection = [1.0, 0.0, 0.0]\nfocal = 1.0\n\
             [material.glass]\ncolour = [1, 1, 1]\nsurface = \"transparent\"\nior = 1.5\n\
             [[object]]\nkind = \"{op}\"\nmaterial = \"glass\"\n\
             [[object.operand]]\nkind = \"sphere\"\ncentre = [-0.5, 0, 0]\nradius = 1\n\
             [[object.operand]]\nkind = \"sphere\"\ncentre = [0.5, 0, 0]\nradius = 1\n"
        );
        rta::scene::toml_file::parse("g3.toml", &text, None).unwrap().scene
    };
    let model = rta1::illum::thesis::Thesis { glass_ks: 0.0, ..Default::default() };
    let refractions = |op: &str| {
        let s = scene(op);
        let tracer = rta1::trace::Tracer::new(&s, &model, 20);
        let mut counts = rta1::trace::RayCounts::default();
        tracer.pixel(
            0,
            0,
            rta1::trace::Frame { width: 1, height: 1, spp: 1, seed: 0 },
            &mut counts,
        );
        counts.refraction
    };
    let (merged, united) = (refractions("merge"), refractions("union"));
    rows.push(Row::new(
        "G3",
        format!("two overlapping glass spheres: refractions merged {merged} (want 2), as a union {united} (want 4); figure = |merged − 2| + |union − 4|"),
        (merged as f64 - 2.0).abs() + (united as f64 - 4.0).abs(),
        0.0,
    ));
}

/// G3: glass (1.5) made by CSG holding water (1.33): the angle of incidence where a ray
/// in the glass starts to be totally reflected at the water's surface, found by
/// bisection on the tracer's own decision (the medium beyond the surface, Snell's law).
fn g4_tir_in_csg_glass(rows: &mut Vec<Row>) {
    let text = "[camera]\neye = [0, 0, 10]\ndirection = [0, 0, -1]\nfocal = 1.0\n\
        [material.glass]\ncolour = [1, 1, 1]\nsurface = \"transparent\"\nior = 1.5\n\
        [material.water]\ncolour = [1, 1, 1]\nsurface = \"transparent\"\nior = 1.33\n\
        [[object]]\nkind = \"difference\"\nmaterial = \"glass\"\n\
        [[object.operand]]\nkind = \"box\"\nmin = [-3, -3, -3]\nmax = [3, 3, 3]\n\
        [[object.operand]]\nkind = \"sphere\"\ncentre = [2.5, 2.5, 2.5]\nradius = 0.3\n\
        [[object]]\nkind = \"sphere\"\ncentre = [0, 0, 0]\nradius = 1\nmaterial = \"water\"\n";
    let scene = rta::scene::toml_file::parse("g4.toml", text, None).unwrap().scene;
    let total = |theta: f64| {
        let ray = Ray::new(DVec3::new(-2.5, theta.to_radians().sin(), 0.0), DVec3::X);
        let (t, id) = scene.closest(&rta1::scene::Query::new(&ray)).unwrap();
        let hit = scene.surface_hit(&ray, t, id);
        assert_eq!(id, rta1::scene::HitId::Object(1), "the ray meets the water");
        let outside = rta1::scene::medium::ior_beyond(&scene, &hit);
        rta1::optics::refract(hit.incident, hit.normal, outside / 1.33).is_none()
    };
    let (mut lo, mut hi) = (50.0, 80.0);
    assert!(!total(lo) && total(hi));
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if total(mid) {
            hi = mid
        } else {
            lo = mid
        }
    }
    let exact = (1.33f64 / 1.5).asin().to_degrees();
    rows.push(Row::new(
        "G3",
        format!("TIR at water (1.33) inside CSG glass (1.5) starts at {hi:.4}° (asin(1.33/1.5) = {exact:.4}°); figure = |onset − 62.46°|"),
        (hi - 62.46).abs(),
        0.01,
    ));
}

/// The rows of this file, in catalogue order.
pub(super) fn all(rows: &mut Vec<Row>) {
    u1_grazing(rows);
    u2_along_the_axis(rows);
    u3_thin_tube(rows);
    u4_far_origin(rows);
    g1_coincident_difference(rows);
    g2_random_trees(rows);
    g3_merge_refracts_twice(rows);
    g4_tir_in_csg_glass(rows);
}
