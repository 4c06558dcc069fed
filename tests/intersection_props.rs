//! Property tests (proptest) of the intersection invariants, over spheres, ellipsoids
//! and cylinders of radii 1e-3…1e3 anywhere within 1e5 of the origin:
//!
//! 1. a hit point lies on the surface within the error bound the hit carries
//!    (measured in double-double);
//! 2. a ray spawned from a hit away from the solid never meets its surface again, and
//!    one spawned into the solid meets only its far side (the far root of its own line,
//!    in double-double), never itself at its origin.

use crate::hard_cases::dd::{Dd, V3};
use glam::DVec3;
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;
use rta1::primitives::quadric::{Cylinder, Ellipsoid, Sphere};
use rta1::primitives::Shape;
use rta1::ray::Ray;

fn magnitude() -> impl Strategy<Value = f64> {
    (-3.0f64..3.0).prop_map(|e| 10f64.powf(e))
}

fn unit() -> impl Strategy<Value = DVec3> {
    (0.0f64..std::f64::consts::TAU, -1.0f64..1.0).prop_map(|(phi, z)| {
        let r = (1.0 - z * z).sqrt();
        DVec3::new(r * phi.cos(), r * phi.sin(), z)
    })
}

fn position() -> impl Strategy<Value = DVec3> {
    (unit(), 0.0f64..1e5).prop_map(|(d, r)| d * r)
}

#[derive(Clone, Copy, Debug)]
enum Solid {
    Sphere(Sphere),
    Ellipsoid(Ellipsoid),
    Cylinder(Cylinder),
}

impl Solid {
    fn shape(&self) -> &dyn Shape {
        match self {
            Solid::Sphere(s) => s,
            Solid::Ellipsoid(e) => e,
            Solid::Cylinder(c) => c,
        }
    }
    fn size(&self) -> f64 {
        match self {
            Solid::Sphere(s) => s.radius,
            Solid::Ellipsoid(e) => e.radii.max_element(),
            Solid::Cylinder(c) => c.radius,
        }
    }
    fn centre(&self) -> DVec3 {
        match self {
            Solid::Sphere(s) => s.centre,
            Solid::Ellipsoid(e) => e.centre,
            Solid::Cylinder(c) => c.centre,
        }
    }
    /// Reference distance of `p` from the surface: the implicit function's value over
    /// its gradient's length, in double-double (exact to first order near the surface).
    fn residual(&self, p: DVec3) -> f64 {
        let one = Dd::from(1.0);
        let (q, radii) = match self {
            Solid::Sphere(s) => {
                return crate::hard_cases::dd::sphere_residual(p, s.centre, s.radius)
            }
            Solid::Ellipsoid(e) => (V3::from(p) - V3::from(e.centre), V3::from(e.radii)),
            Solid::Cylinder(c) => {
                let q = V3::from(DVec3::new(p.x, p.y, 0.0))
                    - V3::from(DVec3::new(c.centre.x, c.centre.y, 0.0));
                return (q.length() - Dd::from(c.radius)).abs().to_f64();
            }
        };
        let u = q.div(radii);
        let f = u.dot(u) - one;
        let g = u.div(radii).scale(Dd::from(2.0)).length();
        (f / g).abs().to_f64()
    }
}

fn solid() -> impl Strategy<Value = Solid> {
    prop_oneof![
        (position(), magnitude())
            .prop_map(|(centre, radius)| Solid::Sphere(Sphere { centre, radius })),
        (position(), magnitude(), magnitude(), magnitude()).prop_map(|(centre, a, b, c)| {
            Solid::Ellipsoid(Ellipsoid { centre, radii: DVec3::new(a, b, c) })
        }),
        (position(), magnitude())
            .prop_map(|(centre, radius)| Solid::Cylinder(Cylinder { centre, radius })),
    ]
}

/// A ray from outside aimed at a point inside the solid, and the hit it makes.
fn aimed_ray(
    s: &Solid,
    aim: DVec3,
    from: DVec3,
    dist: f64,
) -> Option<(Ray, rta1::primitives::SurfacePoint)> {
    let scale = match s {
        Solid::Ellipsoid(e) => e.radii,
        _ => DVec3::splat(s.size()),
    };
    let target = s.centre() + aim * scale * 0.9;
    let origin = target + from * (s.size() * dist);
    let ray = Ray { origin, dir: (target - origin).normalize() };
    if s.shape().contains(origin) {
        return None;
    }
    let t = s.shape().intersect(&ray, f64::INFINITY)?;
    Some((ray, s.shape().surface_at(ray.at(t))))
}

proptest! {
    // Failing cases found so far are kept in tests/data/proptest/ (cargo runs the tests
    // from the `tests/` directory) and re-run first.
    #![proptest_config(ProptestConfig {
        cases: 4000,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct("data/proptest/intersection_props.txt"))),
        ..ProptestConfig::default()
    })]

    #[test]
    fn hit_points_lie_on_the_surface_within_their_error_bound(s in solid(), aim in unit(), from in unit(), dist in 2.0f64..1e3) {
        let aim = aim * 0.99;
        if let Some((_, sp)) = aimed_ray(&s, aim, from, dist) {
            let r = s.residual(sp.point);
            prop_assert!(r <= sp.err, "residual {r:e} over the bound {:e} for {s:?}", sp.err);
        }
    }

    #[test]
    fn a_spawned_ray_never_hits_its_own_surface_at_its_origin(s in solid(), aim in unit(), from in unit(), dist in 2.0f64..1e3, w in unit()) {
        if let Some((ray, sp)) = aimed_ray(&s, aim * 0.99, from, dist) {
            let shape = s.shape();
            // Away from the solid (the reflected ray, a shadow ray): a convex surface is
            // never met again.
            let out = if w.dot(sp.normal) > 0.0 { w } else { -w };
            for dir in [out, rta1::optics::reflect(ray.dir, sp.normal)] {
                if dir.dot(sp.normal) > 1e-9 {
                    let again = shape.intersect(&Ray::spawn(sp.point, sp.normal, sp.err, dir), f64::INFINITY);
                    prop_assert!(again.is_none(), "outgoing ray re-hit at t = {again:?} for {s:?}");
                }
            }
            // Into the solid (a refracted ray): the next hit is the far side, at least a
            // chord's length away, the chord computed in double-double.
            let inward = -out;
            let spawned = Ray::spawn(sp.point, sp.normal, sp.err, inward);
            prop_assert!(shape.contains(spawned.origin), "inward origin left outside for {s:?}");
            if let Some(t) = shape.intersect(&spawned, f64::INFINITY) {
                // The far root of the spawned ray itself, from its actual origin.
                let f = V3::from(spawned.origin) - V3::from(s.centre());
                let (f, d, r) = match &s {
                    Solid::Sphere(x) => (f, V3::from(inward), Dd::from(x.radius)),
                    Solid::Ellipsoid(e) => (f.div(V3::from(e.radii)), V3::from(inward).div(V3::from(e.radii)), Dd::from(1.0)),
                    Solid::Cylinder(c) => {
                        let xy = |v: V3| V3 { z: Dd::ZERO, ..v };
                        (xy(f), xy(V3::from(inward)), Dd::from(c.radius))
                    }
                };
                let far = crate::hard_cases::dd::roots(f, d, r).1.map_or(0.0, |(_, t1)| t1.to_f64());
                prop_assert!(t > sp.err, "inward ray met its origin's surface at t = {t:e} for {s:?}");
                prop_assert!((t - far).abs() <= 1e-6 * far + 16.0 * sp.err, "inward ray stopped at {t:e}, not at the far side {far:e}, for {s:?}");
            }
        }
    }
}

/// The properties above are only as good as the rays that hit: check that the
/// generated set-ups almost always do (so the properties are not vacuous).
#[test]
fn the_generated_rays_nearly_always_hit() {
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let strategy = (solid(), unit(), unit(), 2.0f64..1e3);
    let n = 2000;
    let hits = (0..n)
        .filter(|_| {
            let (s, aim, from, dist) = strategy
                .new_tree(&mut runner)
                .map(|t| t.current())
                .unwrap_or_else(|_| unreachable!());
            aimed_ray(&s, aim * 0.99, from, dist).is_some()
        })
        .count();
    println!("{hits} of {n} generated rays hit their solid");
    assert!(hits * 10 >= n * 9, "only {hits} of {n} generated rays hit");
}
