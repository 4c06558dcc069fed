//! A finite cylinder along z, `z0 ≤ z ≤ z1`, open or closed by two discs.
//!
//! The side is the thesis cylinder (§4.3.5, `c = 0`) cut to the slab; the caps are the
//! discs `|xy − c| ≤ r` on the planes `z = z0` and `z = z1`. A closed cylinder is a solid:
//! its roots are the entry and exit of the intersection of the infinite cylinder's
//! interval with the slab's (like a box's slab test), so a ray along the axis meets
//! the caps and a ray along the rim cannot slip through the seam (hard cases C1, C2).
//! An open one is a tube: only side roots inside the slab count.

use crate::primitives::quadric::unit_roots;
use crate::primitives::{Shape, SurfacePoint};
use crate::ray::{point_error, Ray};
use crate::trace::accel::bvh::Aabb;
use glam::DVec3;

/// A cylinder of radius `radius` around the vertical line through `centre` (x, y),
/// between heights `z0 < z1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CappedCylinder {
    /// A point on the axis; only x and y matter.
    pub centre: DVec3,
    /// Radius, > 0.
    pub radius: f64,
    /// Bottom height.
    pub z0: f64,
    /// Top height, > `z0`.
    pub z1: f64,
    /// Closed by discs at both ends.
    pub caps: bool,
}

impl Shape for CappedCylinder {
    fn bounds(&self) -> Option<Aabb> {
        let r = DVec3::new(self.radius, self.radius, 0.0);
        let axis = self.centre * DVec3::new(1.0, 1.0, 0.0);
        let (lo, hi) = (axis - r, axis + r);
        Some(
            Aabb { min: DVec3::new(lo.x, lo.y, self.z0), max: DVec3::new(hi.x, hi.y, self.z1) }
                .padded(),
        )
    }

    fn roots(&self, ray: &Ray) -> Option<(f64, f64)> {
        let xy = DVec3::new(1.0, 1.0, 0.0);
        let f = (ray.origin - self.centre) * xy;
        let d = ray.dir * xy;
        let side = unit_roots(f, d, self.radius);
        let dz = ray.dir.z;
        let (s0, s1) = if dz != 0.0 {
            let a = (self.z0 - ray.origin.z) / dz;
            let b = (self.z1 - ray.origin.z) / dz;
            (a.min(b), a.max(b))
        } else if ray.origin.z >= self.z0 && ray.origin.z <= self.z1 {
            (f64::NEG_INFINITY, f64::INFINITY)
        } else {
            return None;
        };
        if self.caps {
            // Parallel to the axis: inside the radius, the whole slab interval.
            let (c0, c1) = match side {
                Some(r) => r,
                None if d == DVec3::ZERO && f.length() <= self.radius => {
                    (f64::NEG_INFINITY, f64::INFINITY)
                }
                None => return None,
            };
            let (t0, t1) = (c0.max(s0), c1.min(s1));
            (t0 <= t1).then_some((t0, t1))
        } else {
            let (c0, c1) = side?;
            let inside = |t: f64| t >= s0 && t <= s1;
            match (inside(c0), inside(c1)) {
                (true, true) => Some((c0, c1)),
                (true, false) => Some((c0, c0)),
                (false, true) => Some((f64::NEG_INFINITY, c1)),
                (false, false) => None,
            }
        }
    }

    fn surface_at(&self, p: DVec3) -> SurfacePoint {
        let q = DVec3::new(p.x - self.centre.x, p.y - self.centre.y, 0.0);
        let rho = q.length();
        let to_side = (rho - self.radius).abs();
        let (to_cap, zc) = if (p.z - self.z0).abs() < (p.z - self.z1).abs() {
            ((p.z - self.z0).abs(), self.z0)
        } else {
            ((p.z - self.z1).abs(), self.z1)
        };
        let err = point_error(
            self.centre * DVec3::new(1.0, 1.0, 0.0),
            self.radius.max(self.z0.abs()).max(self.z1.abs()),
        );
        if self.caps && to_cap < to_side {
            let normal = if zc == self.z1 { DVec3::Z } else { -DVec3::Z };
            return SurfacePoint { point: DVec3::new(p.x, p.y, zc), normal, err };
        }
        let normal = q.normalize_or(DVec3::X);
        let on = self.centre.truncate() + normal.truncate() * self.radius;
        SurfacePoint { point: DVec3::new(on.x, on.y, p.z.clamp(self.z0, self.z1)), normal, err }
    }

    /// A closed cylinder is a solid (nested glass, CSG); an open one bounds none.
    fn contains(&self, p: DVec3) -> bool {
        self.caps
            && p.z > self.z0
            && p.z < self.z1
            && (p - self.centre).truncate().length_squared() < self.radius * self.radius
    }

    fn volume(&self) -> f64 {
        if self.caps {
            std::f64::consts::PI * self.radius * self.radius * (self.z1 - self.z0)
        } else {
            f64::INFINITY
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ray_along_the_axis_meets_the_caps_only_when_closed() {
        let mut c =
            CappedCylinder { centre: DVec3::ZERO, radius: 1.0, z0: 1.0, z1: 3.0, caps: true };
        let r = Ray::new(DVec3::new(0.5, 0.0, 0.0), DVec3::Z);
        assert_eq!(c.intersect(&r, f64::INFINITY), Some(1.0));
        assert_eq!(c.surface_at(r.at(1.0)).normal, -DVec3::Z);
        c.caps = false;
        assert_eq!(c.intersect(&r, f64::INFINITY), None);
    }

    #[test]
    fn a_tube_seen_from_outside_shows_its_inner_back_wall_through_the_open_end() {
        let c = CappedCylinder { centre: DVec3::ZERO, radius: 1.0, z0: 0.0, z1: 1.0, caps: false };
        // Enters through the open top at a steep angle: the first side root is above
        // the top (t0 outside the slab), the back wall inside.
        let r = Ray::new(DVec3::new(-0.5, 0.0, 2.0), DVec3::new(1.0, 0.0, -1.0));
        let t = c.intersect(&r, f64::INFINITY).unwrap_or_default();
        let p = r.at(t);
        assert!((p.x - 1.0).abs() < 1e-12 && p.z > 0.0 && p.z < 1.0, "{p}");
    }
}
