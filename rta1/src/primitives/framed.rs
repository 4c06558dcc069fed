//! A thesis quadric — sphere, ellipsoid, cylinder, finite cylinder — placed by a frame:
//! the placements that would change its kind (a turned ellipsoid, a tilted cylinder, a
//! sphere scaled after turning).
//!
//! The quadric keeps its own equation (§4.3.5) in its local frame ([`super::frame`]): the
//! ray `o + t·d` maps to `A·o + b + t·A·d` with the same `t`, and the quadric's own
//! `roots` and `intersect` solve it there (they take any direction length: `a = d·d`).
//! The normal is the local gradient mapped by the inverse transpose `Aᵀ` (§4.3.6 in the
//! placed frame), the point by the frame's inverse.

use crate::primitives::frame::Frame;
use crate::primitives::{Primitive, Shape, SurfacePoint};
use crate::ray::Ray;
use crate::trace::accel::bvh::Aabb;
use glam::DVec3;

/// A quadric in its frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Framed {
    /// The quadric, in local coordinates: a sphere, an ellipsoid, a cylinder or a finite
    /// cylinder.
    pub inner: Primitive,
    /// Scene → local.
    pub frame: Frame,
}

impl Framed {
    fn local(&self, ray: &Ray) -> Ray {
        let (origin, dir) = self.frame.ray(ray.origin, ray.dir);
        Ray { origin, dir }
    }
}

impl Shape for Framed {
    fn roots(&self, ray: &Ray) -> Option<(f64, f64)> {
        self.inner.roots(&self.local(ray))
    }

    fn intersect(&self, ray: &Ray, t_max: f64) -> Option<f64> {
        self.inner.intersect(&self.local(ray), t_max)
    }

    fn spans(&self, ray: &Ray, out: &mut Vec<(f64, f64)>) {
        self.inner.spans(&self.local(ray), out);
    }

    fn surface_at(&self, p: DVec3) -> SurfacePoint {
        let sp = self.inner.surface_at(self.frame.to_local.transform_point3(p));
        SurfacePoint {
            point: self.frame.point(sp.point),
            normal: self.frame.normal(sp.normal),
            err: self.frame.point_error(sp.point) + self.frame.stretch() * sp.err,
        }
    }

    fn contains(&self, p: DVec3) -> bool {
        self.inner.contains(self.frame.to_local.transform_point3(p))
    }

    fn volume(&self) -> f64 {
        self.inner.volume() * self.frame.volume_factor()
    }

    fn bounds(&self) -> Option<Aabb> {
        self.inner.bounds().map(|b| self.frame.bounds(&b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives::quadric::{Cylinder, Ellipsoid};
    use glam::DAffine3;

    #[test]
    fn a_turned_ellipsoid_is_met_where_its_turned_axes_say() {
        // Radii (2, 1, 1) turned 90° about z: the long axis now lies along y.
        let m = Frame::placement(DVec3::ZERO, DVec3::new(0.0, 0.0, 90.0), DVec3::ONE);
        let e = Framed {
            inner: Primitive::Ellipsoid(Ellipsoid {
                centre: DVec3::ZERO,
                radii: DVec3::new(2.0, 1.0, 1.0),
            }),
            frame: Frame::from_world(m).unwrap_or_default(),
        };
        let along_y = Ray::new(DVec3::new(0.0, -5.0, 0.0), DVec3::Y);
        let t = e.intersect(&along_y, f64::INFINITY).unwrap_or_default();
        assert!((t - 3.0).abs() < 1e-14, "{t}");
        let n = e.surface_at(along_y.at(t)).normal;
        assert!((n + DVec3::Y).length() < 1e-12, "{n}");
        assert!(e.contains(DVec3::new(0.0, 1.5, 0.0)) && !e.contains(DVec3::new(1.5, 0.0, 0.0)));
        assert!((e.volume() - 4.0 / 3.0 * std::f64::consts::PI * 2.0).abs() < 1e-12);
    }

    #[test]
    fn a_tilted_infinite_cylinder_stays_unbounded_and_is_met_across_its_axis() {
        // The z cylinder of radius 1 laid along x.
        let m = DAffine3::from_rotation_y(std::f64::consts::FRAC_PI_2);
        let c = Framed {
            inner: Primitive::Cylinder(Cylinder { centre: DVec3::ZERO, radius: 1.0 }),
            frame: Frame::from_world(m).unwrap_or_default(),
        };
        assert_eq!(c.bounds(), None);
        let down = Ray::new(DVec3::new(7.0, 0.0, 4.0), -DVec3::Z);
        let t = c.intersect(&down, f64::INFINITY).unwrap_or_default();
        assert!((t - 3.0).abs() < 1e-12, "{t}");
    }
}
