//! Warps: uniform numbers in [0, 1)² turned into the distributions the tracer and the
//! models sample — a point on a disc (the lens, a disc lamp), a cosine-weighted or conical
//! direction (diffuse bounces, spherical lamps) — each with its density.
//!
//! ```text
//! cosine hemisphere: p(ω) = cos θ / π        uniform cone: p(ω) = 1 / (2π (1 − cos θmax))
//! ```

use glam::DVec3;
use std::f64::consts::PI;

/// A uniform point on the unit disc (Shirley–Chiu concentric map, which keeps strata
/// compact).
pub fn concentric_disc(u: (f64, f64)) -> (f64, f64) {
    let (a, b) = (2.0 * u.0 - 1.0, 2.0 * u.1 - 1.0);
    if a == 0.0 && b == 0.0 {
        return (0.0, 0.0);
    }
    let (r, phi) = if a.abs() > b.abs() {
        (a, PI / 4.0 * (b / a))
    } else {
        (b, PI / 2.0 - PI / 4.0 * (a / b))
    };
    (r * phi.cos(), r * phi.sin())
}

/// A cosine-distributed direction about the unit normal `n`; its density is
/// `cos θ / π` per unit solid angle.
pub fn cosine_hemisphere(n: DVec3, u: (f64, f64)) -> DVec3 {
    let (x, y) = concentric_disc(u);
    let z = (1.0 - x * x - y * y).max(0.0).sqrt();
    let (t, b) = basis(n);
    (x * t + y * b + z * n).normalize()
}

/// A uniform direction inside the cone about the unit axis `axis` whose half-angle has
/// cosine `cos_max`; its density is `1 / (2π (1 − cos_max))` per unit solid angle.
pub fn uniform_cone(axis: DVec3, cos_max: f64, u: (f64, f64)) -> DVec3 {
    let cos_t = 1.0 - u.0 * (1.0 - cos_max);
    let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
    let phi = 2.0 * PI * u.1;
    let (t, b) = basis(axis);
    (sin_t * phi.cos() * t + sin_t * phi.sin() * b + cos_t * axis).normalize()
}

/// Two unit vectors that complete the unit vector `n` to a right-handed orthonormal
/// basis (Duff et al., "Building an Orthonormal Basis, Revisited", JCGT 2017).
pub fn basis(n: DVec3) -> (DVec3, DVec3) {
    let sign = 1f64.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (
        DVec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
        DVec3::new(b, sign + n.y * n.y * a, -n.y),
    )
}

/// The cone of directions from `p` that hit the sphere `(centre, radius)`: the unit axis
/// towards the centre, the distance to it and the cosine of the half-angle, or `None`
/// when `p` is inside the sphere.
pub fn sphere_cone(p: DVec3, centre: DVec3, radius: f64) -> Option<(DVec3, f64, f64)> {
    let to = centre - p;
    let d2 = to.length_squared();
    if d2.is_nan() || d2 <= radius * radius {
        return None;
    }
    let d = d2.sqrt();
    let sin2 = radius * radius / d2;
    // 1 − √(1 − s) loses precision for a small, distant sphere; use s / (1 + √(1 − s)).
    let cos_max = 1.0 - sin2 / (1.0 + (1.0 - sin2).sqrt());
    Some((to / d, d, cos_max))
}

/// The density per unit solid angle of [`uniform_cone`] with `cos_max`.
pub fn cone_pdf(cos_max: f64) -> f64 {
    1.0 / (2.0 * PI * (1.0 - cos_max))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::sobol::{PathSampler, Sampling};

    #[test]
    fn cone_samples_stay_inside_the_cone() {
        let axis = DVec3::new(1.0, 2.0, -0.5).normalize();
        let mut s = PathSampler::new(Sampling::Independent, 0, 0);
        for _ in 0..1000 {
            let d = uniform_cone(axis, 0.9, s.next_2d());
            assert!(d.dot(axis) >= 0.9 - 1e-12 && (d.length() - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn the_basis_is_orthonormal_even_for_minus_z() {
        for n in [DVec3::Z, -DVec3::Z, DVec3::new(0.3, -0.4, 0.866).normalize()] {
            let (t, b) = basis(n);
            for (a, c, want) in [(t, t, 1.0), (b, b, 1.0), (t, b, 0.0), (t, n, 0.0), (b, n, 0.0)] {
                assert!((a.dot(c) - want).abs() < 1e-12);
            }
        }
    }
}
