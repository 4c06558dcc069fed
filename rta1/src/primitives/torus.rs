//! A torus around the local z axis: major radius `R` (centre of the tube to the axis),
//! minor radius `r < R` (the tube).
//!
//! ```text
//! f(x) = (|x|² + R² − r²)² − 4R²(x² + y²) = 0
//!      = [(ρ − R)² + z² − r²] · [(ρ + R)² + z² − r²],   ρ = √(x² + y²)
//! ```
//!
//! Substituting the ray gives a quartic in `t` (§4.3.5's method, degree 4). The
//! closed forms (Ferrari, Descartes) lose roots to cancellation for grazing rays, thin
//! tubes and far origins, so the roots are found by **bracketing** instead (Yuksel,
//! "High-Performance Polynomial Root Finding for Graphics", HPG 2022): the roots of the
//! quadratic `f''` split the line into pieces where `f'` is monotone; the roots of `f'`
//! found there split it into pieces where `f` is monotone, and each piece whose ends
//! differ in sign holds exactly one root of `f`, found by a safeguarded Newton
//! iteration. The last step does not evaluate the expanded quartic: `sign f = sign g`
//! with `g = √((ρ − R)² + z²) − r`, the exact distance to the tube (the second factor
//! is positive when `r < R`), which keeps full accuracy where the expanded polynomial
//! cancels (`|∇g| = 1`, so a root is as accurate as the point it lands on).
//!
//! The quartic is set up in a conditioned frame: the ray is moved to the point of its
//! line nearest the centre and measured in units of `R` along its unit direction, so
//! every coefficient is of order 1 and a root's absolute error is a few ULPs of `R`
//! whatever the origin's distance (hard cases Q1–Q2 in `tests/HARD_CASES.md`). Every
//! root lies within `R + r` of that point, which bounds the search.

use crate::primitives::frame::Frame;
use crate::primitives::{Shape, SurfacePoint};
use crate::ray::Ray;
use crate::trace::accel::bvh::Aabb;
use glam::DVec3;

/// A torus around the local z axis through the local origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Torus {
    /// Major radius `R`, > `minor`.
    pub major: f64,
    /// Minor radius `r`, > 0.
    pub minor: f64,
    /// Scene → local.
    pub frame: Frame,
}

/// Up to four roots along a line, sorted.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Roots {
    /// The roots; the first `n` are valid.
    pub t: [f64; 4],
    /// How many.
    pub n: usize,
}

impl Roots {
    fn push(&mut self, t: f64) {
        if self.n < 4 {
            self.t[self.n] = t;
            self.n += 1;
        }
    }

    /// The valid roots.
    pub fn as_slice(&self) -> &[f64] {
        &self.t[..self.n]
    }
}

impl Torus {
    /// Every root of the ray's line, sorted, as distances along the scene's ray.
    pub fn all_roots(&self, ray: &Ray) -> Roots {
        let mut out = Roots::default();
        let (o, d) = self.frame.ray(ray.origin, ray.dir);
        let s = d.length();
        if !(s > 0.0) || !s.is_finite() || !o.is_finite() {
            return out;
        }
        let u = d / s;
        // The conditioned frame: p is the line's point nearest the centre, in units of R.
        let big = self.major;
        let tau0 = -o.dot(u);
        let p = (o + tau0 * u) / big;
        let rho = self.minor / big;
        let reach = 1.0 + rho;
        let pp = p.length_squared();
        if pp >= reach * reach {
            return out;
        }
        let g = |tau: f64| tube_distance(p + tau * u, rho);
        let dg = |tau: f64| tube_gradient(p + tau * u).dot(u);
        // The quartic f(τ) = τ⁴ + c3τ³ + c2τ² + c1τ + c0 of the conditioned line.
        let b = p.dot(u);
        let e = pp + 1.0 - rho * rho;
        let uxy = u.x * u.x + u.y * u.y;
        let pu = p.x * u.x + p.y * u.y;
        let c3 = 4.0 * b;
        let c2 = 4.0 * b * b + 2.0 * e - 4.0 * uxy;
        let c1 = 4.0 * b * e - 8.0 * pu;
        // f'(τ) = 4τ³ + 3c3τ² + 2c2τ + c1, f''(τ) = 12τ² + 6c3τ + 2c2.
        let f1 = |x: f64| ((4.0 * x + 3.0 * c3) * x + 2.0 * c2) * x + c1;
        let f2 = |x: f64| (12.0 * x + 6.0 * c3) * x + 2.0 * c2;
        let half = (reach * reach - pp).max(0.0).sqrt();
        let (lo, hi) = (-half * 1.01 - 1e-9, half * 1.01 + 1e-9);
        let mut cuts = [lo; 6];
        let mut nc = 1;
        if let Some((q0, q1)) = quadratic(12.0, 6.0 * c3, 2.0 * c2) {
            for q in [q0, q1] {
                if q > lo && q < hi {
                    cuts[nc] = q;
                    nc += 1;
                }
            }
        }
        cuts[nc] = hi;
        nc += 1;
        // The critical points of f: the roots of f' between the roots of f''.
        let mut crit = [lo; 6];
        let mut nk = 1;
        for w in cuts[..nc].windows(2) {
            if let Some(x) = bracketed(w[0], w[1], f1, f2) {
                crit[nk] = x;
                nk += 1;
            }
        }
        crit[nk] = hi;
        nk += 1;
        for w in crit[..nk].windows(2) {
            if let Some(tau) = bracketed(w[0], w[1], g, dg) {
                out.push((tau0 + big * tau) / s);
            }
        }
        out
    }
}

/// The roots of `a x² + b x + c` (`a ≠ 0`), by the stable `q` form, sorted.
fn quadratic(a: f64, b: f64, c: f64) -> Option<(f64, f64)> {
    let disc = b * b - 4.0 * a * c;
    if !(disc >= 0.0) {
        return None;
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    if q == 0.0 {
        return Some((0.0, 0.0));
    }
    let (x0, x1) = (q / a, c / q);
    Some((x0.min(x1), x0.max(x1)))
}

/// The one root of `f` in `[a, b]` when `f(a)` and `f(b)` differ in sign (a zero at the
/// right end counts, one at the left end does not: neighbouring pieces share their
/// ends), by Newton steps kept inside the shrinking bracket, a bisection whenever a
/// step would leave it or shrink it too slowly (`rtsafe`, Numerical Recipes §9.4).
fn bracketed(a: f64, b: f64, f: impl Fn(f64) -> f64, df: impl Fn(f64) -> f64) -> Option<f64> {
    let (fa, fb) = (f(a), f(b));
    if fb == 0.0 {
        return Some(b);
    }
    if fa == 0.0 || fa.is_nan() || fb.is_nan() || (fa < 0.0) == (fb < 0.0) {
        return None;
    }
    // f(neg) < 0 < f(pos).
    let (mut neg, mut pos) = if fa < 0.0 { (a, b) } else { (b, a) };
    let mut dx_old = (b - a).abs();
    let mut dx = dx_old;
    let mut x = 0.5 * (a + b);
    let (mut fx, mut dfx) = (f(x), df(x));
    for _ in 0..200 {
        if fx == 0.0 {
            return Some(x);
        }
        let tol = 2.0 * f64::EPSILON * x.abs().max(1e-300);
        let outside = ((x - pos) * dfx - fx) * ((x - neg) * dfx - fx) > 0.0;
        if outside || !dfx.is_finite() || (2.0 * fx).abs() > (dx_old * dfx).abs() {
            dx_old = dx;
            dx = 0.5 * (pos - neg);
            x = neg + dx;
            if x == neg || x == pos {
                return Some(x);
            }
        } else {
            dx_old = dx;
            dx = fx / dfx;
            let before = x;
            x -= dx;
            if x == before {
                return Some(x);
            }
        }
        if dx.abs() <= tol {
            return Some(x);
        }
        fx = f(x);
        dfx = df(x);
        if fx < 0.0 {
            neg = x;
        } else {
            pos = x;
        }
    }
    Some(x)
}

/// `g(x) = √((ρ − 1)² + z²) − r`: the signed distance to the tube of the torus with
/// major radius 1 and minor radius `r` (negative inside), `ρ = √(x² + y²)`.
#[inline]
fn tube_distance(x: DVec3, r: f64) -> f64 {
    let rho = (x.x * x.x + x.y * x.y).sqrt();
    (rho - 1.0).hypot(x.z) - r
}

/// The gradient of [`tube_distance`]: the unit vector from the tube's core circle to `x`.
#[inline]
fn tube_gradient(x: DVec3) -> DVec3 {
    let rho = (x.x * x.x + x.y * x.y).sqrt();
    let radial = if rho > 0.0 { DVec3::new(x.x / rho, x.y / rho, 0.0) } else { DVec3::X };
    let w = (rho - 1.0) * radial + DVec3::new(0.0, 0.0, x.z);
    w.normalize_or(DVec3::Z)
}

impl Shape for Torus {
    /// The first and the last root.
    fn roots(&self, ray: &Ray) -> Option<(f64, f64)> {
        let r = self.all_roots(ray);
        (r.n > 0).then(|| (r.t[0], r.t[r.n - 1]))
    }

    fn intersect(&self, ray: &Ray, t_max: f64) -> Option<f64> {
        self.all_roots(ray).as_slice().iter().copied().find(|&t| t > 0.0 && t < t_max)
    }

    fn spans(&self, ray: &Ray, out: &mut Vec<(f64, f64)>) {
        let r = self.all_roots(ray);
        for pair in r.as_slice().chunks_exact(2) {
            out.push((pair[0], pair[1]));
        }
    }

    fn surface_at(&self, p: DVec3) -> SurfacePoint {
        let q = self.frame.to_local.transform_point3(p);
        let rho = q.truncate().length();
        let radial = if rho > 0.0 { DVec3::new(q.x / rho, q.y / rho, 0.0) } else { DVec3::X };
        let core = radial * self.major;
        let n = (q - core).normalize_or(radial);
        let on = core + n * self.minor;
        SurfacePoint {
            point: self.frame.point(on),
            normal: self.frame.normal(n),
            err: self.frame.point_error(DVec3::splat(self.major + self.minor)),
        }
    }

    fn contains(&self, p: DVec3) -> bool {
        let q = self.frame.to_local.transform_point3(p) / self.major;
        tube_distance(q, self.minor / self.major) < 0.0
    }

    fn volume(&self) -> f64 {
        2.0 * std::f64::consts::PI.powi(2)
            * self.major
            * self.minor.powi(2)
            * self.frame.volume_factor()
    }

    fn bounds(&self) -> Option<Aabb> {
        let e = self.major + self.minor;
        let b = Aabb { min: DVec3::new(-e, -e, -self.minor), max: DVec3::new(e, e, self.minor) };
        Some(self.frame.bounds(&b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn torus(major: f64, minor: f64) -> Torus {
        Torus { major, minor, frame: Frame::default() }
    }

    #[test]
    fn a_ray_along_x_through_the_centre_meets_the_tube_four_times() {
        let t = torus(2.0, 0.5);
        let r = Ray::new(DVec3::new(-10.0, 0.0, 0.0), DVec3::X);
        let roots = t.all_roots(&r);
        let want = [7.5, 8.5, 11.5, 12.5];
        assert_eq!(roots.n, 4);
        for (a, b) in roots.as_slice().iter().zip(want) {
            assert!((a - b).abs() <= 1e-14 * b, "{a} vs {b}");
        }
        assert_eq!(t.intersect(&r, f64::INFINITY), roots.t.first().copied());
        let mut spans = Vec::new();
        t.spans(&r, &mut spans);
        assert_eq!(spans.len(), 2);
    }

    #[test]
    fn the_axis_passes_through_the_hole_and_a_parallel_line_through_the_tube() {
        let t = torus(1.0, 0.25);
        assert_eq!(t.all_roots(&Ray::new(DVec3::new(0.0, 0.0, -5.0), DVec3::Z)).n, 0);
        let r = Ray::new(DVec3::new(1.0, 0.0, -5.0), DVec3::Z);
        let roots = t.all_roots(&r);
        assert_eq!(roots.n, 2);
        assert!((roots.t[0] - 4.75).abs() < 1e-14 && (roots.t[1] - 5.25).abs() < 1e-14);
        let sp = t.surface_at(r.at(roots.t[0]));
        assert!((sp.normal + DVec3::Z).length() < 1e-12, "{}", sp.normal);
        assert!(t.contains(DVec3::X) && !t.contains(DVec3::ZERO));
    }
}
