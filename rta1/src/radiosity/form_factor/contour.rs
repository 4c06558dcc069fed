//! The analytic form factor between two unoccluded polygons, by the double contour
//! integral (Stokes' theorem applied twice to the thesis's area integral, §3.7.5):
//!
//! ```text
//! Aᵢ Fᵢⱼ = ∫_Aᵢ ∫_Aⱼ cos θᵢ cos θⱼ / (π r²) dAⱼ dAᵢ
//!        = 1/(2π) Σ_{edges e of i} Σ_{edges f of j} (ê·f̂) ∫_e ∫_f ln r  ds dt
//! ```
//!
//! (Sparrow 1963; Mitalas and Stephenson 1966; the closed forms of Schröder and Hanrahan
//! 1993 evaluate the same sum with dilogarithms). Both polygons run counter-clockwise
//! about the normals with which they face each other. The inner integral along `f` is
//! closed: with `u` the foot of the point along `f` and `h` its distance from `f`'s line,
//!
//! ```text
//! ∫₀ᴸ ln √((t−u)² + h²) dt = [ ½ (s ln(s² + h²) − 2s + 2h atan(s/h)) ]_{s=−u}^{L−u},
//! ```
//!
//! and the outer one is Gauss–Legendre along `e`. The sum is symmetric in `i` and `j`,
//! so `AᵢFᵢⱼ = AⱼFⱼᵢ` holds to rounding (reciprocity), and no visibility enters it:
//! this is the oracle for pairs that see each other whole.
//!
//! Parts of a polygon behind the other's plane see nothing of it (cos θ < 0), so each
//! polygon is first clipped by the other's plane (Sutherland–Hodgman); coplanar polygons
//! have factor 0.

use super::super::patch::{gauss_legendre, Patch};
use crate::DVec3;

/// Gauss–Legendre points along each edge of the outer integral.
pub const POINTS: usize = 24;

/// `Aᵢ Fᵢⱼ`: the area-weighted form factor between two patches, ignoring occlusion.
pub fn area_form_factor(i: &Patch, j: &Patch) -> f64 {
    let (ni, nj) = (i.normal(), j.normal());
    let pi = clip(&i.polygon(), nj, nj.dot(j.corners[0]));
    let pj = clip(&j.polygon(), ni, ni.dot(i.corners[0]));
    if pi.len() < 3 || pj.len() < 3 {
        return 0.0;
    }
    contour(&pi, &pj).max(0.0)
}

/// `1/(2π) Σ_e Σ_f (ê·f̂) ∫_e ∫_f ln r`, the double contour sum.
fn contour(p: &[DVec3], q: &[DVec3]) -> f64 {
    let g = gauss_legendre(POINTS);
    let mut total = 0.0;
    for (p0, e, le) in edges(p) {
        for (q0, f, lf) in edges(q) {
            let c = e.dot(f);
            if c.abs() < 1e-14 {
                continue;
            }
            let s: f64 =
                g.iter().map(|&(x, w)| w * line_log_integral(p0 + e * (x * le), q0, f, lf)).sum();
            total += c * s * le;
        }
    }
    total / (2.0 * std::f64::consts::PI)
}

/// A polygon's edges as (start, unit direction, length), without the zero-length ones.
fn edges(p: &[DVec3]) -> impl Iterator<Item = (DVec3, DVec3, f64)> + '_ {
    (0..p.len()).filter_map(move |a| {
        let (p0, p1) = (p[a], p[(a + 1) % p.len()]);
        let l = (p1 - p0).length();
        (l > 0.0).then(|| (p0, (p1 - p0) / l, l))
    })
}

/// `∫₀ᴸ ln |x − (q₀ + t f)| dt` in closed form (`f` a unit vector).
fn line_log_integral(x: DVec3, q0: DVec3, f: DVec3, l: f64) -> f64 {
    let d = x - q0;
    let u = d.dot(f);
    let h2 = (d.length_squared() - u * u).max(0.0);
    let h = h2.sqrt();
    let antiderivative = |t: f64| {
        let s = t - u;
        let r2 = s * s + h2;
        let mut v = -2.0 * s;
        if r2 > 0.0 {
            v += s * r2.ln();
        }
        if h > 0.0 {
            v += 2.0 * h * (s / h).atan();
        }
        0.5 * v
    };
    antiderivative(l) - antiderivative(0.0)
}

/// The part of the convex polygon `p` on the front side of the plane `n·x = d`
/// (Sutherland–Hodgman). A polygon lying in the plane (within a relative 1e-12) is
/// dropped: it sees nothing in front of it at a grazing angle.
fn clip(p: &[DVec3], n: DVec3, d: f64) -> Vec<DVec3> {
    let scale = p.iter().map(|x| x.abs().max_element()).fold(d.abs(), f64::max).max(1e-300);
    let side: Vec<f64> = p.iter().map(|&x| n.dot(x) - d).collect();
    if side.iter().all(|s| s.abs() <= 1e-12 * scale) {
        return Vec::new();
    }
    let mut out = Vec::with_capacity(p.len() + 1);
    for k in 0..p.len() {
        let (a, b) = (p[k], p[(k + 1) % p.len()]);
        let (sa, sb) = (side[k], side[(k + 1) % p.len()]);
        if sa >= 0.0 {
            out.push(a);
        }
        if (sa > 0.0 && sb < 0.0) || (sa < 0.0 && sb > 0.0) {
            out.push(a + (b - a) * (sa / (sa - sb)));
        }
    }
    out
}
