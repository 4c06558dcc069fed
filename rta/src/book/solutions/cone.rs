//! Chapter 2, exercise ②: a new primitive, the cone. It is a quadric like the thesis's
//! own, `(x−x0)² + (y−y0)² − k²(z−z0)² = 0` (apex at `(x0, y0, z0)`, axis along z,
//! `k = tan` of the half-angle), so the chapter's recipe applies unchanged: put the ray
//! `f + t·d` (with `f = o − apex`) into it, get `a t² + 2b t + c = 0` with
//!
//! ```text
//! a = dx² + dy² − k² dz²    b = fx dx + fy dy − k² fz dz    c = fx² + fy² − k² fz²
//! ```
//!
//! and take the roots the stable way, `q = −(b + sign(b)·√(b² − ac))`, `t = q/a` and
//! `c/q`; the normal is the normalised gradient `(fx, fy, −k² fz)`. In `rta1` a
//! primitive is one file of `rta1/src/primitives/` implementing [`Shape`] — two required
//! methods, `roots` and `surface_at`, and `bounds` for a bounded shape — plus one variant
//! of [`Primitive`] and its arm in the dispatch: the steps are
//! [`rta1::primitives::guide`]. This solution implements the trait outside `rta1`, where
//! it can be tested and traced directly.
//!
//! [`Primitive`]: rta1::primitives::Primitive

use rta1::primitives::{Shape, SurfacePoint};
use rta1::ray::Ray;
use rta1::DVec3;

/// A double cone along z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cone {
    /// The apex.
    pub apex: DVec3,
    /// `tan` of the half-angle.
    pub k: f64,
}

impl Shape for Cone {
    fn roots(&self, ray: &Ray) -> Option<(f64, f64)> {
        let (f, d, k2) = (ray.origin - self.apex, ray.dir, self.k * self.k);
        let a = d.x * d.x + d.y * d.y - k2 * d.z * d.z;
        let b = f.x * d.x + f.y * d.y - k2 * f.z * d.z;
        let c = f.x * f.x + f.y * f.y - k2 * f.z * f.z;
        let disc = b * b - a * c;
        if !(disc >= 0.0) || a == 0.0 {
            return None;
        }
        let q = -(b + b.signum() * disc.sqrt());
        if q == 0.0 {
            return Some((0.0, 0.0));
        }
        let (t0, t1) = (c / q, q / a);
        Some(if t0 <= t1 { (t0, t1) } else { (t1, t0) })
    }

    fn surface_at(&self, p: DVec3) -> SurfacePoint {
        let f = p - self.apex;
        let grad = DVec3::new(f.x, f.y, -self.k * self.k * f.z);
        // The error bound of a hit point grows with its distance from the apex.
        SurfacePoint { point: p, normal: grad.normalize_or_zero(), err: 1e-12 * f.length() }
    }
}
