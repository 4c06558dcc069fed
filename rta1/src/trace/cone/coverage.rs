//! Exact coverage fractions: how much of a cone's cross-section a primitive covers
//! (Amanatides 1984, §3: "the fraction of the cone's cross-section the object covers").
//!
//! ```text
//! two caps on the unit sphere (radii a, b, centres θ apart), Mazonka (2012), eq. (21):
//!   Ω(a, b, θ) = 2 [π − γ − γa cos a − γb cos b]
//!              = 2 [γa (1 − cos a) + γb (1 − cos b) − E]
//!   γa, γb, γ: the angles at the centres and at a crossing of the rims of the
//!   triangle with sides a, b, θ; E = γ + γa + γb − π its spherical excess
//! a disc of radius r and a half-plane at signed distance d from its centre:
//!   area beyond the line = r² acos(d/r) − d √(r² − d²)
//! a disc and a polygon: Σ over the edges (p, q) of the disc ∩ triangle (0, p, q), signed
//! ```
//!
//! A sphere seen from a point is a cap of the sphere of directions, and so is the cone:
//! their overlap is [`cap_overlap`], exact in solid angle. A plane through the cone's
//! apex (the floor's horizon, a checker edge seen from the eye, the side of a cylinder)
//! is a great circle, a straight line in the cone's gnomonic cross-section (the plane
//! at unit distance along the axis, where the cone is the disc of radius tan α): its
//! coverage is [`segment`], and a checker square's is [`disc_polygon`]. The gnomonic
//! disc weighs directions by cos³ of their angle from the axis: for a pixel's cone
//! (α ≈ 0.005) the weights differ from uniform by 4·10⁻⁵ at the rim.
//!
//! Cancellation is avoided: the angles come from the half-angle formulas
//! (`tan(γa/2) = √(sin(s−θ) sin(s−a) / (sin s sin(s−b)))`, `s` the half perimeter), the
//! excess from L'Huilier's theorem (`tan(E/4) = √(tan(s/2) tan((s−a)/2) tan((s−b)/2)
//! tan((s−θ)/2))`) and `1 − cos a` as `2 sin²(a/2)`: the direct form loses all digits of
//! a pixel's cone (10⁻⁸ sr) at tangency, this one keeps them (hard case V1).

use std::f64::consts::PI;

/// The solid angle of a cap of angular radius `a`: `2π(1 − cos a)`.
pub fn cap_area(a: f64) -> f64 {
    let s = (0.5 * a.clamp(0.0, PI)).sin();
    4.0 * PI * s * s
}

/// The solid angle of the intersection of two caps of angular radii `a` and `b` whose
/// centres are `theta` apart (all in radians; caps up to a hemisphere).
pub fn cap_overlap(a: f64, b: f64, theta: f64) -> f64 {
    let (a, b, theta) = (a.clamp(0.0, PI / 2.0), b.clamp(0.0, PI / 2.0), theta.clamp(0.0, PI));
    if a == 0.0 || b == 0.0 || theta >= a + b {
        return 0.0;
    }
    if theta <= (a - b).abs() {
        return cap_area(a.min(b));
    }
    // The triangle of the two centres and a point where the rims cross: sides a, b
    // and θ; its angles at the centres by the half-angle formulas and its spherical
    // excess by L'Huilier's theorem, all free of cancellation at tangency.
    let half = 0.5 * (a + b + theta);
    let (sa, sb, st) = (half - a, half - b, half - theta);
    let ratio = |x: f64, y: f64| (x / y).max(0.0).sqrt();
    let ga = 2.0 * ratio(st.sin() * sa.sin(), half.sin() * sb.sin()).atan();
    let gb = 2.0 * ratio(st.sin() * sb.sin(), half.sin() * sa.sin()).atan();
    let excess = 4.0
        * ((0.5 * half).tan() * (0.5 * sa).tan() * (0.5 * sb).tan() * (0.5 * st).tan())
            .max(0.0)
            .sqrt()
            .atan();
    let one_minus = |x: f64| 2.0 * (0.5 * x).sin().powi(2);
    let omega = 2.0 * (ga * one_minus(a) + gb * one_minus(b) - excess);
    omega.clamp(0.0, cap_area(a.min(b)))
}

/// The fraction of a cap of radius `a` covered by a cap of radius `b` whose centre is
/// `theta` away: `Ω(a, b, θ) / (2π(1 − cos a))`.
pub fn cap_fraction(a: f64, b: f64, theta: f64) -> f64 {
    let whole = cap_area(a);
    if whole == 0.0 {
        return 0.0;
    }
    (cap_overlap(a, b, theta) / whole).clamp(0.0, 1.0)
}

/// The fraction of a disc of radius `r` beyond a line at signed distance `d` from its
/// centre (`d < 0`: the line passes beyond the centre, more than half is covered).
pub fn segment(d: f64, r: f64) -> f64 {
    if r <= 0.0 || d >= r {
        return 0.0;
    }
    if d <= -r {
        return 1.0;
    }
    let x = d / r;
    ((x.acos() - x * (1.0 - x * x).max(0.0).sqrt()) / PI).clamp(0.0, 1.0)
}

/// A point of the cross-section plane.
pub type P2 = (f64, f64);

fn cross(p: P2, q: P2) -> f64 {
    p.0 * q.1 - p.1 * q.0
}

fn dot(p: P2, q: P2) -> f64 {
    p.0 * q.0 + p.1 * q.1
}

/// The signed area of the disc of radius `r` about the origin within the triangle
/// `(0, p, q)` (positive when `p → q` turns anticlockwise).
fn disc_triangle(p: P2, q: P2, r: f64) -> f64 {
    // Where the segment p → q crosses the circle: |p + t(q − p)|² = r².
    let d = (q.0 - p.0, q.1 - p.1);
    let (a, b, c) = (dot(d, d), 2.0 * dot(p, d), dot(p, p) - r * r);
    let mut cuts = [0.0, 1.0, 1.0, 1.0];
    let mut n = 1;
    if a > 0.0 {
        let disc = b * b - 4.0 * a * c;
        if disc > 0.0 {
            let s = disc.sqrt();
            // The stable pair of roots.
            let k = -0.5 * (b + b.signum() * s);
            let (mut t0, mut t1) = (k / a, if k != 0.0 { c / k } else { -k / a });
            if t0 > t1 {
                std::mem::swap(&mut t0, &mut t1);
            }
            for t in [t0, t1] {
                if t > 0.0 && t < 1.0 {
                    cuts[n] = t;
                    n += 1;
                }
            }
        }
    }
    cuts[n] = 1.0;
    let at = |t: f64| (p.0 + t * d.0, p.1 + t * d.1);
    let mut sum = 0.0;
    for w in cuts[..=n].windows(2) {
        let (u, v) = (at(w[0]), at(w[1]));
        let m = at(0.5 * (w[0] + w[1]));
        sum += if dot(m, m) <= r * r {
            0.5 * cross(u, v)
        } else {
            0.5 * r * r * cross(u, v).atan2(dot(u, v))
        };
    }
    sum
}

/// The area of the disc of radius `r` about the origin inside the polygon `poly`
/// (any simple polygon; its orientation sets the sign, so the absolute value is taken).
pub fn disc_polygon(poly: &[P2], r: f64) -> f64 {
    if poly.len() < 3 || r <= 0.0 {
        return 0.0;
    }
    if poly.iter().all(|&p| dot(p, p) <= r * r) {
        // Inside the (convex) disc: the polygon's own area.
        return polygon_area(poly);
    }
    let mut sum = 0.0;
    for k in 0..poly.len() {
        sum += disc_triangle(poly[k], poly[(k + 1) % poly.len()], r);
    }
    sum.abs()
}

/// The convex polygon `poly` cut to the half-plane `n · p ≤ c` (Sutherland–Hodgman).
pub fn clip(poly: &[P2], n: P2, c: f64) -> Vec<P2> {
    let mut out = Vec::with_capacity(poly.len() + 1);
    for k in 0..poly.len() {
        let (p, q) = (poly[k], poly[(k + 1) % poly.len()]);
        let (fp, fq) = (dot(n, p) - c, dot(n, q) - c);
        if fp <= 0.0 {
            out.push(p);
        }
        if (fp < 0.0 && fq > 0.0) || (fp > 0.0 && fq < 0.0) {
            let t = fp / (fp - fq);
            out.push((p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1)));
        }
    }
    out
}

/// The area of a polygon (absolute).
pub fn polygon_area(poly: &[P2]) -> f64 {
    let mut s = 0.0;
    for k in 0..poly.len() {
        s += cross(poly[k], poly[(k + 1) % poly.len()]);
    }
    0.5 * s.abs()
}

/// The mean of a polygon's vertices: a point inside a convex polygon.
pub fn vertex_mean(poly: &[P2]) -> P2 {
    let n = poly.len().max(1) as f64;
    let (x, y) = poly.iter().fold((0.0, 0.0), |(x, y), p| (x + p.0, y + p.1));
    (x / n, y / n)
}

/// The regular `n`-gon about the origin whose edges touch the circle of radius `r`
/// (it holds the disc), anticlockwise.
pub fn circumscribed(n: usize, r: f64) -> Vec<P2> {
    let big = r / (PI / n as f64).cos();
    (0..n)
        .map(|k| {
            let phi = 2.0 * PI * (k as f64 + 0.5) / n as f64;
            (big * phi.cos(), big * phi.sin())
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;
    use glam::DVec3;

    /// A unit direction `angle` from +z towards +x.
    fn tilt(angle: f64) -> DVec3 {
        DVec3::new(angle.sin(), 0.0, angle.cos())
    }

    #[test]
    fn cap_overlap_agrees_with_monte_carlo() {
        let mut rng = Rng::for_pixel(7, 3);
        for &(a, b, theta) in &[
            (0.3f64, 0.2f64, 0.25f64),
            (0.3, 0.2, 0.25),
            (0.5, 0.5, 0.9),
            (0.2, std::f64::consts::FRAC_PI_2, 1.5),
            (0.01, 0.02, 0.025),
            (0.4, 0.1, 0.1),
        ] {
            let (ca, cb) = (DVec3::Z, tilt(theta));
            let n = 400_000;
            let mut hits = 0u32;
            for _ in 0..n {
                // Uniform in the cap of radius a about z.
                let d = crate::sampling::warps::uniform_cone(
                    ca,
                    a.cos(),
                    (rng.next_f64(), rng.next_f64()),
                );
                if d.dot(cb) >= b.cos() {
                    hits += 1;
                }
            }
            let mc = f64::from(hits) / f64::from(n);
            let exact = cap_fraction(a, b, theta);
            assert!((mc - exact).abs() < 0.004, "a {a} b {b} θ {theta}: {exact} vs {mc}");
        }
    }

    #[test]
    fn tiny_caps_keep_their_digits() {
        // Two equal caps half a radius apart, 1e-4 rad: the planar lens formula.
        let (r, d) = (1e-4f64, 1e-4f64);
        let lens = 2.0 * r * r * (d / (2.0 * r)).acos() - 0.5 * d * (4.0 * r * r - d * d).sqrt();
        let f = cap_fraction(r, r, d);
        assert!((f - lens / (PI * r * r)).abs() < 1e-6, "{f}");
    }

    #[test]
    fn half_plane_and_polygon_areas() {
        assert!((segment(0.0, 2.0) - 0.5).abs() < 1e-15);
        let square = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
        assert!((disc_polygon(&square, 0.5) - PI * 0.25).abs() < 1e-12, "disc inside");
        assert!((disc_polygon(&square, 10.0) - 4.0).abs() < 1e-12, "square inside");
        // The half-plane x ≥ 0.3 as a big rectangle: the segment beyond d = 0.3.
        let right = [(0.3, -5.0), (5.0, -5.0), (5.0, 5.0), (0.3, 5.0)];
        let want = segment(0.3, 1.0) * PI;
        assert!((disc_polygon(&right, 1.0) - want).abs() < 1e-12);
        let cut = clip(&square, (1.0, 0.0), 0.0);
        assert!((polygon_area(&cut) - 2.0).abs() < 1e-15);
    }
}
