//! The thesis's floor: the plane z = 0 with a checkerboard of unit squares in two colours.
//!
//! The hit point's z is set to exactly 0, so its error bound is zero (the x and y errors
//! only move it along the plane). The checker parity is taken from `⌊x⌋ + ⌊y⌋` in `f64`,
//! which keeps fractional bits out to 2⁵² units; the far field therefore aliases rather
//! than collapsing (hard case P2).

use crate::primitives::SurfacePoint;
use crate::ray::Ray;
use crate::Rgb;
use glam::DVec3;

/// The floor plane z = 0 and its two colours.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Floor {
    /// Colour of the squares where `⌊x⌋ + ⌊y⌋` is even.
    pub colour1: Rgb,
    /// Colour of the other squares.
    pub colour2: Rgb,
}

impl Floor {
    /// Distance along the ray to the plane, if it lies in `(0, t_max)`. A ray parallel
    /// to the plane misses (hard case P1).
    pub fn intersect(&self, ray: &Ray, t_max: f64) -> Option<f64> {
        let (z, dz) = (ray.origin.z, ray.dir.z);
        // A ray that does not move towards the plane has t = −z/dz ≤ 0 (or NaN): no hit,
        // known without the division (most shadow rays leave the floor upwards).
        if (z >= 0.0 && dz >= 0.0) || (z <= 0.0 && dz <= 0.0) {
            return None;
        }
        let t = -z / dz;
        (t > 0.0 && t < t_max).then_some(t)
    }

    /// The exact point on the plane below or above `p`, with the normal facing the side
    /// `from` lies on (the floor has two sides).
    pub fn surface_at(&self, p: DVec3, from: DVec3) -> SurfacePoint {
        let normal = if from.z < 0.0 { -DVec3::Z } else { DVec3::Z };
        SurfacePoint { point: DVec3::new(p.x, p.y, 0.0), normal, err: 0.0 }
    }

    /// The checker colour at `p`.
    pub fn colour_at(&self, p: DVec3) -> Rgb {
        // Below 2⁵² both floors and their sum are exact integers, so the parity of
        // their sum in i64 is the same as in f64, without libm's floor and fmod calls.
        const EXACT: f64 = 4_503_599_627_370_496.0;
        if p.x.abs() < EXACT && p.y.abs() < EXACT {
            let floor = |v: f64| {
                let t = v as i64;
                t - i64::from((t as f64) > v)
            };
            let odd = (floor(p.x) + floor(p.y)) & 1 == 1;
            return if odd { self.colour2 } else { self.colour1 };
        }
        let parity = (p.x.floor() + p.y.floor()).rem_euclid(2.0);
        if parity < 1.0 {
            self.colour1
        } else {
            self.colour2
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ray_parallel_to_the_floor_misses_on_and_off_the_plane() {
        let f = Floor { colour1: Rgb::ONE, colour2: Rgb::ZERO };
        assert_eq!(
            f.intersect(&Ray::new(DVec3::new(0.0, 0.0, 1.0), DVec3::X), f64::INFINITY),
            None
        );
        assert_eq!(f.intersect(&Ray::new(DVec3::ZERO, DVec3::X), f64::INFINITY), None);
    }

    #[test]
    fn squares_alternate_across_unit_edges() {
        let f = Floor { colour1: Rgb::ONE, colour2: Rgb::ZERO };
        assert_eq!(f.colour_at(DVec3::new(0.5, 0.5, 0.0)), Rgb::ONE);
        assert_eq!(f.colour_at(DVec3::new(1.5, 0.5, 0.0)), Rgb::ZERO);
        assert_eq!(f.colour_at(DVec3::new(-0.5, 0.5, 0.0)), Rgb::ZERO);
        assert_eq!(f.colour_at(DVec3::new(-0.5, -0.5, 0.0)), Rgb::ONE);
    }

    #[test]
    fn the_integer_parity_agrees_with_the_floating_point_one() {
        let f = Floor { colour1: Rgb::ONE, colour2: Rgb::ZERO };
        let reference = |x: f64, y: f64| {
            if (x.floor() + y.floor()).rem_euclid(2.0) < 1.0 {
                Rgb::ONE
            } else {
                Rgb::ZERO
            }
        };
        let edges = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            -0.5,
            1e-300,
            -1e-300,
            2.0 - 1e-15,
            -(2.0 - 1e-15),
            123456.75,
            -9.0e15,
            4.5e15 - 1.0,
            -4.5e15 + 0.5,
        ];
        for &x in &edges {
            for &y in &edges {
                assert_eq!(f.colour_at(DVec3::new(x, y, 0.0)), reference(x, y), "({x}, {y})");
            }
        }
    }
}
