//! A patch: a flat piece of an ideal diffuse surface with one radiosity (thesis §3.7.5,
//! Goral et al. 1984: "the patches or sections of the objects in the scene").
//!
//! A patch is a planar convex quadrilateral given by its four corners, counter-clockwise
//! seen from the side it lights (the side its normal points to); a triangle repeats its
//! last corner. Points on it are the bilinear map of the unit square,
//!
//! ```text
//! x(u, v) = (1−u)(1−v) c₀ + u(1−v) c₁ + u v c₂ + (1−u) v c₃,   dA = |∂x/∂u × ∂x/∂v| du dv,
//! ```
//!
//! which covers a triangle too (its last edge has length 0), so the form-factor
//! integrals over a patch are integrals over the unit square with that Jacobian.

use crate::{DVec3, Rgb};

/// A planar convex quadrilateral (or a triangle with its last corner repeated) with its
/// diffuse reflectance ρ and its emitted radiosity E.
#[derive(Clone, Debug, PartialEq)]
pub struct Patch {
    /// Corners, counter-clockwise seen from the lit side.
    pub corners: [DVec3; 4],
    /// Diffuse reflectance ρ per channel, in [0, 1): the thesis's `R_d`.
    pub reflectance: Rgb,
    /// Emitted radiosity E per channel (power per unit area; radiance E/π): the thesis's
    /// emissivity ε.
    pub emission: Rgb,
}

impl Patch {
    /// A patch that neither emits nor reflects (give it `reflectance` and `emission`).
    pub fn new(corners: [DVec3; 4]) -> Patch {
        Patch { corners, reflectance: Rgb::ZERO, emission: Rgb::ZERO }
    }

    /// A triangle, as a patch whose last corner repeats its third.
    pub fn triangle(a: DVec3, b: DVec3, c: DVec3) -> Patch {
        Patch::new([a, b, c, c])
    }

    /// The unit normal on the lit side (from the diagonals, so a triangle gets it too).
    pub fn normal(&self) -> DVec3 {
        let [a, b, c, d] = self.corners;
        (c - a).cross(d - b).normalize_or_zero()
    }

    /// The area: half the cross product of the diagonals.
    pub fn area(&self) -> f64 {
        let [a, b, c, d] = self.corners;
        0.5 * (c - a).cross(d - b).length()
    }

    /// The centroid of the area (the mean of the bilinear map, weighted by dA).
    pub fn centre(&self) -> DVec3 {
        let mut sum = DVec3::ZERO;
        let mut w = 0.0;
        for (p, a) in self.quadrature(4) {
            sum += p * a;
            w += a;
        }
        if w > 0.0 {
            sum / w
        } else {
            self.corners[0]
        }
    }

    /// The point at `(u, v)` of the unit square and the Jacobian `|∂x/∂u × ∂x/∂v|`.
    pub fn point(&self, u: f64, v: f64) -> (DVec3, f64) {
        let [a, b, c, d] = self.corners;
        let p =
            a * ((1.0 - u) * (1.0 - v)) + b * (u * (1.0 - v)) + c * (u * v) + d * ((1.0 - u) * v);
        let du = (b - a) * (1.0 - v) + (c - d) * v;
        let dv = (d - a) * (1.0 - u) + (c - b) * u;
        (p, du.cross(dv).length())
    }

    /// `n × n` Gauss–Legendre points over the patch with their area weights, which sum
    /// to the area (exactly for a parallelogram or a triangle, whose Jacobians are
    /// polynomials of degree ≤ 1 in each variable).
    pub fn quadrature(&self, n: usize) -> Vec<(DVec3, f64)> {
        let g = gauss_legendre(n);
        let mut out = Vec::with_capacity(n * n);
        for &(u, wu) in &g {
            for &(v, wv) in &g {
                let (p, j) = self.point(u, v);
                out.push((p, j * wu * wv));
            }
        }
        out
    }

    /// The corners as a polygon without repeated corners.
    pub fn polygon(&self) -> Vec<DVec3> {
        let mut out: Vec<DVec3> = Vec::with_capacity(4);
        for &c in &self.corners {
            if out.last() != Some(&c) && (out.len() < 3 || out[0] != c) {
                out.push(c);
            }
        }
        out
    }
}

/// Gauss–Legendre nodes and weights on [0, 1] (`n` ≥ 1 points, exact for polynomials of
/// degree 2n − 1): Newton's iteration on the Legendre polynomial Pₙ from the Chebyshev
/// guesses, as in Numerical Recipes' `gauleg`.
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let n = n.max(1);
    let mut out = vec![(0.0, 0.0); n];
    for i in 0..n.div_ceil(2) {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, 0.0);
            for k in 0..n {
                let p2 = p1;
                p1 = p0;
                p0 = ((2 * k + 1) as f64 * z * p1 - k as f64 * p2) / (k + 1) as f64;
            }
            dp = n as f64 * (z * p0 - p1) / (z * z - 1.0);
            let dz = p0 / dp;
            z -= dz;
            if dz.abs() < 1e-15 {
                break;
            }
        }
        let w = 2.0 / ((1.0 - z * z) * dp * dp);
        // From [−1, 1] to [0, 1]: nodes (1 ± z)/2, weights w/2.
        out[i] = ((1.0 - z) / 2.0, w / 2.0);
        out[n - 1 - i] = ((1.0 + z) / 2.0, w / 2.0);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_integrates_polynomials_of_degree_2n_minus_1_exactly() {
        for n in 1..=24 {
            let g = gauss_legendre(n);
            for k in 0..2 * n {
                let q: f64 = g.iter().map(|&(x, w)| w * x.powi(k as i32)).sum();
                let exact = 1.0 / (k + 1) as f64;
                assert!((q - exact).abs() < 1e-13, "n {n} degree {k}: {q} vs {exact}");
            }
        }
    }

    #[test]
    fn a_patch_knows_its_area_normal_and_centre() {
        let q = Patch::new([
            DVec3::ZERO,
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(2.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
        ]);
        assert_eq!(q.area(), 2.0);
        assert_eq!(q.normal(), DVec3::Z);
        assert!((q.centre() - DVec3::new(1.0, 0.5, 0.0)).length() < 1e-14);
        let w: f64 = q.quadrature(3).iter().map(|p| p.1).sum();
        assert!((w - 2.0).abs() < 1e-13, "{w}");
        let t = Patch::triangle(DVec3::ZERO, DVec3::X, DVec3::Y);
        assert_eq!(t.area(), 0.5);
        assert_eq!(t.polygon().len(), 3);
        let w: f64 = t.quadrature(3).iter().map(|p| p.1).sum();
        assert!((w - 0.5).abs() < 1e-14, "{w}");
        assert!((t.centre() - DVec3::new(1.0 / 3.0, 1.0 / 3.0, 0.0)).length() < 1e-14);
    }
}
