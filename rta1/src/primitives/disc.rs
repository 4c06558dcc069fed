//! A disc: the part `x² + y² ≤ r²` of the plane `z = 0` of its frame, facing `+z`.
//!
//! As for the thesis's floor and [`super::plane`], the plane's one root is
//! `t = −o_z / d_z` (local coordinates, [`super::frame`]), kept when the point lies within
//! `r` of the centre; a ray in the plane (`d_z = 0`) misses. A disc bounds no solid:
//! it is seen from both sides, and it cannot be an operand of CSG.

use crate::primitives::frame::Frame;
use crate::primitives::{Shape, SurfacePoint};
use crate::ray::Ray;
use crate::trace::accel::bvh::Aabb;
use glam::DVec3;

/// The disc of radius `radius` around the local origin in the local plane `z = 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disc {
    /// Radius, > 0 (local units).
    pub radius: f64,
    /// Scene → local.
    pub frame: Frame,
}

impl Shape for Disc {
    fn roots(&self, ray: &Ray) -> Option<(f64, f64)> {
        let (o, d) = self.frame.ray(ray.origin, ray.dir);
        if d.z == 0.0 {
            return None;
        }
        let t = -o.z / d.z;
        let (x, y) = (o.x + t * d.x, o.y + t * d.y);
        (t.is_finite() && x * x + y * y <= self.radius * self.radius).then_some((t, t))
    }

    fn surface_at(&self, p: DVec3) -> SurfacePoint {
        let q = self.frame.to_local.transform_point3(p);
        let on = DVec3::new(q.x, q.y, 0.0);
        SurfacePoint {
            point: self.frame.point(on),
            normal: self.frame.normal(DVec3::Z),
            err: self.frame.point_error(DVec3::splat(self.radius)),
        }
    }

    fn bounds(&self) -> Option<Aabb> {
        let r = DVec3::new(self.radius, self.radius, 0.0);
        Some(self.frame.bounds(&Aabb { min: -r, max: r }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tilted_disc_is_hit_inside_its_radius_only() {
        // Turned 90° about x: the disc stands in the plane y = 0 facing −y.
        let m = Frame::placement(DVec3::ZERO, DVec3::new(90.0, 0.0, 0.0), DVec3::ONE);
        let d = Disc { radius: 1.0, frame: Frame::from_world(m).unwrap_or_default() };
        let r = Ray::new(DVec3::new(0.5, -3.0, 0.5), DVec3::Y);
        let t = d.intersect(&r, f64::INFINITY).unwrap_or_default();
        assert!((t - 3.0).abs() < 1e-15);
        let n = d.surface_at(r.at(t)).normal;
        assert!((n + DVec3::Y).length() < 1e-15, "{n}");
        assert_eq!(d.intersect(&Ray::new(DVec3::new(0.9, -3.0, 0.9), DVec3::Y), 10.0), None);
        assert_eq!(d.roots(&Ray::new(DVec3::new(0.0, 0.0, 0.0), DVec3::X)), None);
    }
}
