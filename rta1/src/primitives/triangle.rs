//! Where a ray meets a triangle: the watertight test of Woop, Benthin and Wald
//! ("Watertight Ray/Triangle Intersection", JCGT 2013), as pbrt-v4 writes it.
//!
//! The thesis had only quadrics (§4.3.5); a mesh of triangles is the surface a modern
//! scene brings. The test works in a frame where the ray starts at the origin and runs
//! along +z:
//!
//! ```text
//! kz = the axis of the largest |d| component, kx = kz+1, ky = kx+1 (mod 3)
//! A = P0 − O, B = P1 − O, C = P2 − O        (permuted to kx, ky, kz)
//! shear:  x ← x − (dx/dz)·z,   y ← y − (dy/dz)·z      (the ray becomes the +z axis)
//! edge functions  U = Cx·By − Cy·Bx,  V = Ax·Cy − Ay·Cx,  W = Bx·Ay − By·Ax
//! hit ⇔ U, V, W all ≥ 0 or all ≤ 0, and det = U + V + W ≠ 0
//! t = (U·Az + V·Bz + W·Cz)/(dz · det),  barycentrics (U, V, W)/det
//! ```
//!
//! **Why it is watertight.** A vertex's translated and sheared coordinates depend only
//! on the vertex and the ray, so two triangles sharing an edge see the same two
//! transformed points, and the edge function of that edge is the same two rounded
//! products subtracted in opposite orders: one triangle's value is exactly the
//! negation of the other's. An exact zero (the ray through the edge, or a
//! cancellation) is recomputed with a difference of products that has the exact sign
//! (Kahan's FMA form), the analogue of the paper's fallback to double precision. A ray
//! through a shared edge is therefore inside one triangle or the other — or both when
//! it lies exactly on the edge — and never slips between them (hard case T1). A
//! triangle with zero area has `det = 0` and is never hit (T4).
//!
//! **Distance bound.** `t` is accepted only when it exceeds the bound on its own
//! rounding error (pbrt-v4 `IntersectTriangle`), so a ray spawned from the triangle
//! cannot re-hit it at its origin (T2).

use crate::ray::Ray;
use glam::DVec3;

/// A ray prepared for triangle tests: its permutation and shear (computed once per ray).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct RayShear {
    /// Ray origin.
    pub origin: DVec3,
    /// Axis indices `kx, ky, kz`.
    pub k: [usize; 3],
    /// Shear constants `Sx = −dx/dz`, `Sy = −dy/dz`, `Sz = 1/dz`.
    pub s: [f64; 3],
}

impl RayShear {
    /// The shear of `ray`; the direction must not be zero (rays are checked by
    /// [`Ray::is_valid`] before any test).
    pub fn new(ray: &Ray) -> RayShear {
        let a = ray.dir.abs();
        let kz = if a.x > a.y && a.x > a.z {
            0
        } else if a.y > a.z {
            1
        } else {
            2
        };
        let kx = (kz + 1) % 3;
        let ky = (kx + 1) % 3;
        let d = ray.dir;
        RayShear {
            origin: ray.origin,
            k: [kx, ky, kz],
            s: [-d[kx] / d[kz], -d[ky] / d[kz], 1.0 / d[kz]],
        }
    }
}

/// A hit on a triangle: distance and barycentric weights of the three vertices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleHit {
    /// Distance along the ray (the ray's direction has unit length).
    pub t: f64,
    /// Weights `b0, b1, b2` of `p0, p1, p2`, each in [0, 1], summing to 1.
    pub b: [f64; 3],
}

/// The watertight test of the ray `r` against the triangle `p0 p1 p2`: a hit with
/// `0 < t ≤ t_max` (inclusive, so that ties at equal distance are decided by index), or
/// `None`.
pub(crate) fn intersect(
    r: &RayShear,
    p0: DVec3,
    p1: DVec3,
    p2: DVec3,
    t_max: f64,
) -> Option<TriangleHit> {
    let [sx, sy, sz] = r.s;
    let kz = r.k[2];
    let tr = |p: DVec3| {
        let q = permute(p - r.origin, kz);
        DVec3::new(q.x + sx * q.z, q.y + sy * q.z, q.z)
    };
    let (a, b, c) = (tr(p0), tr(p1), tr(p2));
    let e0 = edge(b.x, c.y, b.y, c.x);
    let e1 = edge(c.x, a.y, c.y, a.x);
    let e2 = edge(a.x, b.y, a.y, b.x);
    if (e0 < 0.0 || e1 < 0.0 || e2 < 0.0) && (e0 > 0.0 || e1 > 0.0 || e2 > 0.0) {
        return None;
    }
    let det = e0 + e1 + e2;
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let (az, bz, cz) = (a.z * sz, b.z * sz, c.z * sz);
    let t_scaled = e0 * az + e1 * bz + e2 * cz;
    // Early rejection without the division, with a margin of a few ULPs so that it
    // never rejects a t that rounds to exactly t_max (ties are decided by index, and
    // must be seen); the exact test on t follows.
    let bound = t_max * det * (1.0 + 4.0 * f64::EPSILON);
    if det < 0.0 && (t_scaled >= 0.0 || t_scaled < bound) {
        return None;
    }
    if det > 0.0 && (t_scaled <= 0.0 || t_scaled > bound) {
        return None;
    }
    let inv = 1.0 / det;
    let t = t_scaled * inv;
    // The bound on t's rounding error (pbrt-v4, after Woop et al. §4): reject hits that
    // could be at t ≤ 0.
    let max_zt = az.abs().max(bz.abs()).max(cz.abs());
    let max_xt = a.x.abs().max(b.x.abs()).max(c.x.abs());
    let max_yt = a.y.abs().max(b.y.abs()).max(c.y.abs());
    let delta_z = gamma(3) * max_zt;
    let delta_x = gamma(5) * (max_xt + max_zt);
    let delta_y = gamma(5) * (max_yt + max_zt);
    let delta_e = 2.0 * (gamma(2) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
    let max_e = e0.abs().max(e1.abs()).max(e2.abs());
    let delta_t =
        3.0 * (gamma(3) * max_e * max_zt + delta_e * max_zt + delta_z * max_e) * inv.abs();
    if t.is_nan() || t <= delta_t || t > t_max {
        return None;
    }
    Some(TriangleHit { t, b: [e0 * inv, e1 * inv, e2 * inv] })
}

/// `v` with its axes in the order `kx, ky, kz` (`kz` the ray's dominant axis).
#[inline]
fn permute(v: DVec3, kz: usize) -> DVec3 {
    match kz {
        0 => DVec3::new(v.y, v.z, v.x),
        1 => DVec3::new(v.z, v.x, v.y),
        _ => v,
    }
}

/// An edge function `a·b − c·d`. Evaluated plainly it is already consistent between
/// the two triangles of a shared edge — their products are the same two rounded
/// numbers subtracted in the opposite order, and rounding is symmetric, so one result
/// is exactly the negation of the other. Only an exact zero (the ray through the edge,
/// or a cancellation) is recomputed with the exact-sign difference of products, as
/// Woop et al. fall back to higher precision.
#[inline]
fn edge(a: f64, b: f64, c: f64, d: f64) -> f64 {
    let e = a * b - c * d;
    if e == 0.0 {
        difference_of_products(a, b, c, d)
    } else {
        e
    }
}

/// The point with barycentric weights `b` and the bound on its rounding error
/// (pbrt-v4: `γ7 · Σ|bi·pi|`, taken as its largest component).
pub fn point_at(b: [f64; 3], p0: DVec3, p1: DVec3, p2: DVec3) -> (DVec3, f64) {
    let p = b[0] * p0 + b[1] * p1 + b[2] * p2;
    let abs_sum = (b[0] * p0).abs() + (b[1] * p1).abs() + (b[2] * p2).abs();
    (p, gamma(7) * abs_sum.max_element())
}

/// The unit geometric normal `(p1 − p0) × (p2 − p0)` (counter-clockwise faces point
/// at the viewer), or `None` for a zero-area triangle.
pub(crate) fn geometric_normal(p0: DVec3, p1: DVec3, p2: DVec3) -> Option<DVec3> {
    (p1 - p0).cross(p2 - p0).try_normalize()
}

/// `a·b − c·d` with an error of at most 1.5 ULP and the exact sign (Kahan's algorithm
/// with a fused multiply-add; pbrt-v4 `DifferenceOfProducts`).
pub(crate) fn difference_of_products(a: f64, b: f64, c: f64, d: f64) -> f64 {
    let cd = c * d;
    let err = (-c).mul_add(d, cd);
    let dop = a.mul_add(b, -cd);
    dop + err
}

/// pbrt's `γn = n·ε / (1 − n·ε)` with ε half an ULP of 1: the bound on the relative
/// error of `n` rounded operations.
pub(crate) const fn gamma(n: u32) -> f64 {
    let e = n as f64 * (f64::EPSILON * 0.5);
    e / (1.0 - e)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shear(o: DVec3, d: DVec3) -> RayShear {
        RayShear::new(&Ray::new(o, d))
    }

    #[test]
    fn a_ray_through_the_centroid_hits_with_equal_weights() {
        let (p0, p1, p2) =
            (DVec3::new(-1.0, -1.0, 5.0), DVec3::new(2.0, -1.0, 5.0), DVec3::new(-1.0, 2.0, 5.0));
        let h = intersect(&shear(DVec3::ZERO, DVec3::Z), p0, p1, p2, f64::INFINITY);
        let h = h.map(|h| (h.t, h.b));
        assert_eq!(h.map(|h| h.0), Some(5.0));
        let b = h.map(|h| h.1).unwrap_or_default();
        for w in b {
            assert!((w - 1.0 / 3.0).abs() < 1e-15);
        }
    }

    #[test]
    fn the_pbrt_bad_case_misses() {
        // pbrt-v4 tests/shapes.cpp "BadCases" (hard case T3).
        let p0 = DVec3::new(-1113.45459, -79.049614, -56.2431908);
        let p1 = DVec3::new(-1113.45459, -87.0922699, -56.2431908);
        let p2 = DVec3::new(-1113.45459, -79.2090149, -56.2431908);
        let o = DVec3::new(-1081.47925, 99.9999542, 87.7701111);
        let d = DVec3::new(-32.1072998, -183.355865, -144.607635);
        let len = d.length();
        let r = RayShear::new(&Ray { origin: o, dir: d / len });
        assert_eq!(intersect(&r, p0, p1, p2, 0.9999 * len), None);
    }

    #[test]
    fn zero_area_triangles_are_never_hit() {
        let p = DVec3::new(0.0, 0.0, 3.0);
        let q = DVec3::new(1.0, 0.0, 3.0);
        let r = shear(DVec3::new(0.5, 0.0, 0.0), DVec3::Z);
        assert_eq!(intersect(&r, p, q, 2.0 * q - p, f64::INFINITY), None);
        assert_eq!(intersect(&r, p, p, p, f64::INFINITY), None);
    }
}
