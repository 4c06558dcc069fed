//! An infinite plane with a material (the thesis floor is the special plane z = 0 with
//! a checkerboard, [`crate::primitives::floor`]; this one takes any position and orientation).
//!
//! `(o + t·d − q)·n = 0` gives `t = (q − o)·n / (d·n)`; a ray parallel to the plane
//! (`d·n = 0`) misses (hard case P1). The hit point is projected back onto the plane.

use crate::primitives::{Shape, SurfacePoint};
use crate::ray::{point_error, Ray};
use glam::DVec3;

/// The plane through `point` with unit normal `normal`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// A point on the plane.
    pub point: DVec3,
    /// Unit normal (the side it points to is the "outside").
    pub normal: DVec3,
}

impl Shape for Plane {
    fn roots(&self, ray: &Ray) -> Option<(f64, f64)> {
        let dn = ray.dir.dot(self.normal);
        let t = (self.point - ray.origin).dot(self.normal) / dn;
        (dn != 0.0 && t.is_finite()).then_some((t, t))
    }

    fn surface_at(&self, p: DVec3) -> SurfacePoint {
        let off = (p - self.point).dot(self.normal);
        let q = p - off * self.normal;
        SurfacePoint {
            point: q,
            normal: self.normal,
            err: point_error(self.point, (q - self.point).length()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tilted_plane_is_hit_where_the_formula_says() {
        let pl = Plane {
            point: DVec3::new(0.0, 0.0, 2.0),
            normal: DVec3::new(0.0, 1.0, 1.0).normalize(),
        };
        let r = Ray::new(DVec3::ZERO, DVec3::Z);
        assert_eq!(pl.intersect(&r, f64::INFINITY), Some(2.0));
        assert_eq!(pl.roots(&Ray::new(DVec3::ZERO, DVec3::X)), None);
    }
}
