//! Hard cases V1–V3 of `tests/HARD_CASES.md`: cone tracing's coverage where it is
//! hardest — a cone tangent to a sphere (inside and out), a cone on the floor's horizon at
//! eye heights from 10⁻³ to 10³, and a cylinder far thinner than the cone. Each test
//! prints its figure and asserts the threshold.

use glam::DVec3;
use rta1::primitives::quadric::{Cylinder, Sphere};
use rta1::primitives::Shape;
use rta1::ray::Ray;
use rta1::trace::cone::coverage::segment;
use rta1::trace::cone::{cylinder_cover, floor_cover, sphere_cover, Cover, PixelCone};

fn fraction(c: Cover) -> f64 {
    match c {
        Cover::Part { fraction, .. } => fraction,
        Cover::Miss => 0.0,
        Cover::Unsupported => f64::NAN,
    }
}

/// The share of `cone`'s `n × n` stratified directions (uniform in solid angle) for
/// which `hit` holds.
fn supersample(cone: &PixelCone, n: u32, hit: impl Fn(DVec3) -> bool) -> f64 {
    let mut k = 0u64;
    for a in 0..n {
        for b in 0..n {
            let (s, t) = ((f64::from(a) + 0.5) / f64::from(n), (f64::from(b) + 0.5) / f64::from(n));
            if hit(cone.sample(s, t)) {
                k += 1;
            }
        }
    }
    k as f64 / f64::from(n * n)
}

/// The area of two discs' overlap (radii `a`, `b`, centres `d` apart) over πa²: the
/// small-angle limit of two caps' overlap.
fn lens(a: f64, b: f64, d: f64) -> f64 {
    use std::f64::consts::PI;
    if d >= a + b {
        return 0.0;
    }
    if d <= (a - b).abs() {
        return (a.min(b) / a).powi(2);
    }
    let x = ((d * d + a * a - b * b) / (2.0 * d * a)).clamp(-1.0, 1.0).acos();
    let y = ((d * d + b * b - a * a) / (2.0 * d * b)).clamp(-1.0, 1.0).acos();
    let k = 0.5 * ((-d + a + b) * (d + a - b) * (d - a + b) * (d + a + b)).max(0.0).sqrt();
    (a * a * x + b * b * y - k) / (PI * a * a)
}

#[test]
fn v1_cone_tangent_to_a_sphere() {
    // A pixel's cone (α = 10⁻⁴) against spheres whose caps are β = 0.5α and 3α, their
    // edges moved across the cone's rim by δ ∈ ±{10⁻⁹, 10⁻⁶, 10⁻³, 10⁻¹}·α, tangent from
    // outside (θ = α + β + δ) and from inside (θ = |β − α| + δ).
    let alpha: f64 = 1e-4;
    let (mut worst, mut non_finite, mut wrong_side) = (0.0f64, 0, 0);
    for beta_over in [0.5, 3.0] {
        let beta = beta_over * alpha;
        for base in [alpha + beta, (beta - alpha).abs()] {
            for k in [-1e-1, -1e-3, -1e-6, -1e-9, 0.0, 1e-9, 1e-6, 1e-3, 1e-1] {
                let theta = base + k * alpha;
                let cone = PixelCone::new(DVec3::ZERO, DVec3::Y, alpha);
                let dir = DVec3::new(theta.sin(), theta.cos(), 0.0);
                let dist = 1e3;
                let s = Sphere { centre: dir * dist, radius: dist * beta.sin() };
                let f = fraction(sphere_cover(&cone, &s));
                if !f.is_finite() {
                    non_finite += 1;
                    continue;
                }
                // Beyond the outer tangency nothing is covered; inside the inner one all
                // of the smaller cap.
                // At the tangency itself (k = 0) either side is allowed, within rounding.
                let slack = if k == 0.0 { 1e-9 } else { 0.0 };
                if (base == alpha + beta && k >= 0.0 && f > slack)
                    || (base < alpha + beta
                        && k <= 0.0
                        && (f - (beta.min(alpha) / alpha).powi(2)).abs() > 1e-8 + slack)
                {
                    wrong_side += 1;
                }
                worst = worst.max((f - lens(alpha, beta, theta)).abs());
            }
        }
    }
    println!(
        "V1 cone tangent to a sphere: largest |cap overlap − lens| = {worst:.2e} (bound 1e-6), non-finite {non_finite}, wrong side of a tangency {wrong_side}"
    );
    assert_eq!(non_finite, 0);
    assert_eq!(wrong_side, 0);
    assert!(worst <= 1e-6, "{worst}");
}

#[test]
fn v2_cone_on_the_horizon_of_the_floor() {
    // Cones of α = 0.01 from eyes 10⁻³, 1 and 10³ above the floor, their axes at
    // elevations 0, ±α/2, ±α, ±2α: the floor's share against a 512 × 512 supersample,
    // and the shares of the pieces summing to it.
    let alpha: f64 = 0.01;
    let (mut worst, mut non_finite, mut far) = (0.0f64, 0, 0);
    for h in [1e-3, 1.0, 1e3] {
        for e in [-2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0] {
            let elevation = e * alpha;
            let axis =
                DVec3::new(0.3 * elevation.cos(), elevation.cos(), elevation.sin()).normalize();
            let cone = PixelCone::new(DVec3::new(0.37, -2.0, h), axis, alpha);
            let pieces = floor_cover(&cone).map(|(p, _)| p).unwrap_or_default();
            let share: f64 = pieces.iter().map(|p| p.fraction).sum();
            if !share.is_finite() || pieces.iter().any(|p| !p.aim.is_finite()) {
                non_finite += 1;
                continue;
            }
            far += pieces.iter().filter(|p| p.colour == 0).count();
            let reference = supersample(&cone, 512, |d| d.z < 0.0);
            worst = worst.max((share - reference).abs());
        }
    }
    println!(
        "V2 cone on the horizon: largest |floor share − 512×512| = {worst:.2e} (bound 2e-3), non-finite {non_finite}, far-field pieces {far}"
    );
    assert_eq!(non_finite, 0);
    assert!(far > 0, "the horizon's squares are the far field's");
    assert!(worst <= 2e-3, "{worst}");
}

#[test]
fn v3_cylinder_much_thinner_than_the_cone() {
    // A cylinder of radius 10⁻¹ … 10⁻⁶ of the cone's width at distance 10, through the
    // centre and near the rim: its strip's share against the closed form of a disc
    // between two lines, and against a 512 × 512 supersample at the widest.
    let alpha: f64 = 0.005;
    let (mut worst, mut non_finite) = (0.0f64, 0);
    for rel in [1e-1, 1e-3, 1e-6] {
        let radius = rel * alpha * 10.0;
        for offset in [0.0, 0.5, 0.9] {
            let cone = PixelCone::new(DVec3::new(0.0, 0.0, 1.0), DVec3::Y, alpha);
            let c = Cylinder { centre: DVec3::new(offset * alpha * 10.0, 10.0, 0.0), radius };
            let f = fraction(cylinder_cover(&cone, &c));
            if !f.is_finite() {
                non_finite += 1;
                continue;
            }
            // The strip between the two tangent planes, at angles φ ± γ off the axis: in
            // the cross-section the lines x = tan(φ ± γ), and the disc between them.
            let phi = c.centre.x.atan2(c.centre.y);
            let gamma = (radius / c.centre.x.hypot(c.centre.y)).asin();
            let r = alpha.tan();
            let want = segment((phi - gamma).tan(), r) - segment((phi + gamma).tan(), r);
            worst = worst.max((f - want).abs() / want);
            if rel == 1e-1 && offset == 0.0 {
                let ss = supersample(&cone, 512, |d| {
                    c.roots(&Ray::new(cone.apex, d)).is_some_and(|(t0, t1)| t0 > 0.0 || t1 > 0.0)
                });
                println!("V3 widest strip: cone {f:.5}, 512×512 supersample {ss:.5}");
                assert!((f - ss).abs() <= 2e-3, "{f} against {ss}");
            }
        }
    }
    println!("V3 thin cylinder: largest relative error of the strip's share = {worst:.2e} (bound 1e-3), non-finite {non_finite}");
    assert_eq!(non_finite, 0);
    assert!(worst <= 1e-3, "{worst}");
}
