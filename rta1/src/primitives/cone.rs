//! A cone or truncated cone along the local z axis, from radius `r0` at `z = 0` to
//! radius `r1` at `z = h`, open or closed by two discs (caps).
//!
//! ```text
//! x² + y² = (r0 + k·z)²,   k = (r1 − r0) / h,   0 ≤ z ≤ h
//! ```
//!
//! The side is a quadric (§4.3.5): with the ray `o + t·d` (local, [`super::frame`]),
//! `a t² + 2b t + c = 0` with `a = d_x² + d_y² − k²d_z²`,
//! `b = o_x d_x + o_y d_y − k(r0 + k o_z) d_z`, `c = o_x² + o_y² − (r0 + k o_z)²`, solved
//! by the stable `q` form after moving the origin to the line's point nearest the local
//! origin (a far origin then costs no accuracy); `a = 0` (a ray parallel to the side)
//! leaves the one root `−c/2b`. Side roots count between the caps' planes. A closed cone
//! is convex: its chord runs from the first to the last of the side and cap roots. The
//! side's outward normal is `(h·x/ρ, h·y/ρ, r0 − r1)` normalized (§4.3.6's gradient on
//! the cone, scaled).

use crate::primitives::frame::Frame;
use crate::primitives::{Shape, SurfacePoint};
use crate::ray::Ray;
use crate::trace::accel::bvh::Aabb;
use glam::{DVec2, DVec3};

/// A truncated cone along the local z axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cone {
    /// Radius at `z = 0`, ≥ 0.
    pub r0: f64,
    /// Radius at `z = h`, ≥ 0 (not both 0).
    pub r1: f64,
    /// Height `h`, > 0.
    pub height: f64,
    /// Closed by discs at both ends.
    pub caps: bool,
    /// Scene → local.
    pub frame: Frame,
}

impl Cone {
    /// The roots of the side (up to two) and of the caps (when closed) within the
    /// cone's extent, unsorted; the count is the second value.
    fn candidates(&self, ray: &Ray) -> ([f64; 4], usize) {
        let mut out = ([0.0; 4], 0);
        let mut push = |t: f64| {
            if t.is_finite() && out.1 < 4 {
                out.0[out.1] = t;
                out.1 += 1;
            }
        };
        let (o, d) = self.frame.ray(ray.origin, ray.dir);
        let dd = d.length_squared();
        if !(dd > 0.0) || !dd.is_finite() || !o.is_finite() {
            return out;
        }
        let h = self.height;
        let k = (self.r1 - self.r0) / h;
        let shift = -o.dot(d) / dd;
        let p = o + shift * d;
        let rz = self.r0 + k * p.z;
        let a = d.x * d.x + d.y * d.y - k * k * d.z * d.z;
        let b = p.x * d.x + p.y * d.y - k * rz * d.z;
        let c = p.x * p.x + p.y * p.y - rz * rz;
        let side_ok = |s: f64| {
            let z = p.z + s * d.z;
            (0.0..=h).contains(&z)
        };
        if a != 0.0 {
            let disc = b * b - a * c;
            if disc >= 0.0 {
                let q = -(b + b.signum() * disc.sqrt());
                for s in [q / a, if q != 0.0 { c / q } else { f64::NAN }] {
                    if side_ok(s) {
                        push(s + shift);
                    }
                }
            }
        } else if b != 0.0 {
            let s = -c / (2.0 * b);
            if side_ok(s) {
                push(s + shift);
            }
        }
        if self.caps && d.z != 0.0 {
            for (z, r) in [(0.0, self.r0), (h, self.r1)] {
                let s = (z - p.z) / d.z;
                let (x, y) = (p.x + s * d.x, p.y + s * d.y);
                if x * x + y * y <= r * r {
                    push(s + shift);
                }
            }
        }
        out
    }
}

impl Shape for Cone {
    fn roots(&self, ray: &Ray) -> Option<(f64, f64)> {
        let (t, n) = self.candidates(ray);
        if n == 0 {
            return None;
        }
        let lo = t[..n].iter().copied().fold(f64::INFINITY, f64::min);
        let hi = t[..n].iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if self.caps || n >= 2 {
            Some((lo, hi))
        } else {
            Some((lo, lo))
        }
    }

    fn intersect(&self, ray: &Ray, t_max: f64) -> Option<f64> {
        if self.caps {
            return super::nearest(self.roots(ray)?, t_max);
        }
        let (t, n) = self.candidates(ray);
        t[..n].iter().copied().filter(|&t| t > 0.0 && t < t_max).reduce(f64::min)
    }

    fn surface_at(&self, p: DVec3) -> SurfacePoint {
        let q = self.frame.to_local.transform_point3(p);
        let (h, r0, r1) = (self.height, self.r0, self.r1);
        let rho = q.truncate().length();
        let radial = if rho > 0.0 { DVec3::new(q.x / rho, q.y / rho, 0.0) } else { DVec3::X };
        // In the half plane (ρ, z): the side is the segment from (r0, 0) to (r1, h).
        let (a, e) = (DVec2::new(r0, 0.0), DVec2::new(r1 - r0, h));
        let w = DVec2::new(rho, q.z);
        let s = ((w - a).dot(e) / e.length_squared()).clamp(0.0, 1.0);
        let on_side = a + s * e;
        let to_side = (w - on_side).length();
        let err = self.frame.point_error(DVec3::new(r0.max(r1), r0.max(r1), h));
        if self.caps {
            let to_bottom = q.z.abs() + (rho - r0).max(0.0);
            let to_top = (q.z - h).abs() + (rho - r1).max(0.0);
            if to_bottom.min(to_top) < to_side {
                let (z, n) = if to_bottom <= to_top { (0.0, -DVec3::Z) } else { (h, DVec3::Z) };
                let on = DVec3::new(q.x, q.y, z);
                return SurfacePoint {
                    point: self.frame.point(on),
                    normal: self.frame.normal(n),
                    err,
                };
            }
        }
        let n2 = DVec2::new(h, r0 - r1).normalize();
        let n = radial * n2.x + DVec3::Z * n2.y;
        let on = radial * on_side.x + DVec3::Z * on_side.y;
        SurfacePoint { point: self.frame.point(on), normal: self.frame.normal(n), err }
    }

    fn contains(&self, p: DVec3) -> bool {
        if !self.caps {
            return false;
        }
        let q = self.frame.to_local.transform_point3(p);
        let r = self.r0 + (self.r1 - self.r0) * q.z / self.height;
        q.z > 0.0 && q.z < self.height && q.truncate().length() < r
    }

    fn volume(&self) -> f64 {
        if !self.caps {
            return f64::INFINITY;
        }
        let (a, b) = (self.r0, self.r1);
        std::f64::consts::PI * self.height / 3.0
            * (a * a + a * b + b * b)
            * self.frame.volume_factor()
    }

    fn bounds(&self) -> Option<Aabb> {
        let r = self.r0.max(self.r1);
        Some(
            self.frame
                .bounds(&Aabb { min: DVec3::new(-r, -r, 0.0), max: DVec3::new(r, r, self.height) }),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cone(caps: bool) -> Cone {
        Cone { r0: 1.0, r1: 0.0, height: 2.0, caps, frame: Frame::default() }
    }

    #[test]
    fn a_horizontal_ray_meets_the_side_where_the_radius_shrinks_linearly() {
        // At z = 1 the radius is 0.5.
        let c = cone(true);
        let r = Ray::new(DVec3::new(-5.0, 0.0, 1.0), DVec3::X);
        let (t0, t1) = c.roots(&r).unwrap_or_default();
        assert!((t0 - 4.5).abs() < 1e-14 && (t1 - 5.5).abs() < 1e-14, "{t0} {t1}");
        let n = c.surface_at(r.at(t0)).normal;
        let want = DVec3::new(-2.0, 0.0, 1.0).normalize();
        assert!((n - want).length() < 1e-14, "{n}");
    }

    #[test]
    fn a_ray_up_the_axis_meets_the_base_cap_only_when_closed() {
        let r = Ray::new(DVec3::new(0.2, 0.0, -1.0), DVec3::Z);
        let closed = cone(true);
        assert_eq!(closed.intersect(&r, f64::INFINITY), Some(1.0));
        assert_eq!(closed.surface_at(r.at(1.0)).normal, -DVec3::Z);
        // Open: the side, from inside, at the height where the radius is 0.2.
        let t = cone(false).intersect(&r, f64::INFINITY).unwrap_or_default();
        assert!((t - 2.6).abs() < 1e-14, "{t}");
        assert!(closed.contains(DVec3::new(0.0, 0.0, 1.0)));
        let v = std::f64::consts::PI * 2.0 / 3.0;
        assert!((closed.volume() - v).abs() < 1e-14);
    }
}
