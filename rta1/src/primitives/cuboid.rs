//! A box: the slab intersection `[lo, hi]` of three pairs of planes, in its own frame
//! (axis-aligned when the frame is the identity; any affine placement otherwise).
//!
//! In the local frame (§4.3.5's substitution, one axis at a time) the ray meets the
//! planes `x_k = lo_k` and `x_k = hi_k` at `t = (lo_k − o_k)/d_k` and `(hi_k − o_k)/d_k`;
//! the box is the intersection of the three slabs, so the line is inside it for
//! `max_k t_near,k ≤ t ≤ min_k t_far,k` (Kay and Kajiya 1986). A direction component of
//! 0 leaves that slab's interval the whole line when the origin lies in the slab, and
//! empty otherwise (the division is never made). The normal is the outward axis of the
//! nearest face, mapped back by the frame's inverse transpose ([`super::frame`]).

use crate::primitives::frame::Frame;
use crate::primitives::{Shape, SurfacePoint};
use crate::ray::Ray;
use crate::trace::accel::bvh::Aabb;
use glam::DVec3;

/// The box `lo ≤ x ≤ hi` of the local frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cuboid {
    /// Lower corner (local).
    pub lo: DVec3,
    /// Upper corner (local), above `lo` on every axis.
    pub hi: DVec3,
    /// Scene → local.
    pub frame: Frame,
}

impl Cuboid {
    /// The axis-aligned box between two corners.
    pub fn aligned(lo: DVec3, hi: DVec3) -> Cuboid {
        Cuboid { lo: lo.min(hi), hi: lo.max(hi), frame: Frame::default() }
    }
}

impl Shape for Cuboid {
    fn roots(&self, ray: &Ray) -> Option<(f64, f64)> {
        let (o, d) = self.frame.ray(ray.origin, ray.dir);
        let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
        for k in 0..3 {
            let (lo, hi, o, d) = (self.lo[k], self.hi[k], o[k], d[k]);
            if d == 0.0 {
                if o < lo || o > hi || o.is_nan() {
                    return None;
                }
                continue;
            }
            let (a, b) = ((lo - o) / d, (hi - o) / d);
            t0 = t0.max(a.min(b));
            t1 = t1.min(a.max(b));
        }
        (t0 <= t1 && t0.is_finite() && t1.is_finite()).then_some((t0, t1))
    }

    fn surface_at(&self, p: DVec3) -> SurfacePoint {
        let q = self.frame.to_local.transform_point3(p);
        // The nearest of the six faces; ties keep the lower axis, then the low face.
        let mut best = (f64::INFINITY, 0, false);
        for k in 0..3 {
            for (high, plane) in [(false, self.lo[k]), (true, self.hi[k])] {
                let d = (q[k] - plane).abs();
                if d < best.0 {
                    best = (d, k, high);
                }
            }
        }
        let (_, k, high) = best;
        let mut on = q.clamp(self.lo, self.hi);
        on[k] = if high { self.hi[k] } else { self.lo[k] };
        let mut n = DVec3::ZERO;
        n[k] = if high { 1.0 } else { -1.0 };
        let err = self.frame.point_error(self.lo.abs().max(self.hi.abs()));
        SurfacePoint { point: self.frame.point(on), normal: self.frame.normal(n), err }
    }

    fn contains(&self, p: DVec3) -> bool {
        let q = self.frame.to_local.transform_point3(p);
        q.cmpgt(self.lo).all() && q.cmplt(self.hi).all()
    }

    fn volume(&self) -> f64 {
        (self.hi - self.lo).element_product() * self.frame.volume_factor()
    }

    fn bounds(&self) -> Option<Aabb> {
        Some(self.frame.bounds(&Aabb { min: self.lo, max: self.hi }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives::frame::Frame;

    #[test]
    fn a_ray_through_an_aligned_box_enters_and_leaves_at_its_faces() {
        let b = Cuboid::aligned(DVec3::splat(-1.0), DVec3::splat(1.0));
        let r = Ray::new(DVec3::new(0.25, 0.5, -5.0), DVec3::Z);
        assert_eq!(b.roots(&r), Some((4.0, 6.0)));
        let sp = b.surface_at(r.at(4.0));
        assert_eq!(sp.normal, -DVec3::Z);
        assert_eq!(sp.point, DVec3::new(0.25, 0.5, -1.0));
        // In the plane of a face, outside the slab: no division, a miss.
        assert_eq!(b.roots(&Ray::new(DVec3::new(1.5, 0.0, -5.0), DVec3::Z)), None);
        assert!(b.contains(DVec3::ZERO) && !b.contains(DVec3::new(0.0, 0.0, 1.0)));
        assert_eq!(b.volume(), 8.0);
    }

    #[test]
    fn a_turned_box_is_met_where_its_turned_faces_are() {
        // The unit cube turned 45° about z: its corner now points along +x at √2/2.
        let m = Frame::placement(DVec3::ZERO, DVec3::new(0.0, 0.0, 45.0), DVec3::ONE);
        let b = Cuboid {
            lo: DVec3::splat(-0.5),
            hi: DVec3::splat(0.5),
            frame: Frame::from_world(m).unwrap_or_default(),
        };
        let r = Ray::new(DVec3::new(5.0, 0.0, 0.0), -DVec3::X);
        let (t0, t1) = b.roots(&r).unwrap_or_default();
        let h = 0.5f64.sqrt();
        assert!((t0 - (5.0 - h)).abs() < 1e-14 && (t1 - (5.0 + h)).abs() < 1e-14);
        let r = Ray::new(DVec3::new(5.0, 0.3, 0.0), -DVec3::X);
        let t = b.intersect(&r, f64::INFINITY).unwrap_or_default();
        let n = b.surface_at(r.at(t)).normal;
        assert!((n - DVec3::new(h, h, 0.0)).length() < 1e-14, "{n}");
        assert!((b.volume() - 1.0).abs() < 1e-14);
    }
}
