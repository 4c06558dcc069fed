//! The thesis's loop over every primitive, for small scenes: each primitive's bounding
//! ball tested first (three dot products, no root), four primitives at a time, then the
//! exact test for the few a ray may meet.

use super::*;
use crate::primitives::quadric::{ball_r2, misses_ball_parts};

/// Every primitive's quick-rejection ball ([`crate::primitives::quadric`]'s `misses_ball`) in one
/// compact array: the loop over every primitive of a small scene, for rays that neither
/// start at the eye nor leave an object with cells. Only the primitives not rejected
/// get their full test, in scene order; the loop touches 48 bytes per primitive instead
/// of walking a tree.
///
/// **Same answer, to the bit.** The rejection is the very formula each primitive's
/// `intersect` starts with, on the same numbers in the same order
/// (`quadric::misses_ball_parts`): a primitive rejected here would have
/// returned `None` there. A cylinder's ball is its cross-section (its z components are
/// multiplied by 0, as its own test does); an ellipsoid flatter than its test's limit
/// gets an infinite ball, never rejected. (Testing four balls at a time in `[f64; 4]`
/// lanes was tried: the compiler vectorizes it, but with the lists this short it saved
/// nothing measurable, so the plain loop stays.)
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct BoundingBalls {
    balls: Vec<Ball>,
}

/// A ball: centre, weight of the z components (1, or 0 for a cylinder) and the
/// widened squared radius.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Ball {
    centre: [f64; 3],
    zw: f64,
    r2: f64,
}

impl BoundingBalls {
    /// The balls of `scene`'s objects, which must all be spheres, ellipsoids or
    /// cylinders (see [`LightBuffers::new`]); anything else gets a ball never rejected.
    pub(crate) fn new(scene: &Scene) -> BoundingBalls {
        let ball = |o: &crate::scene::Object| {
            let (centre, zw, r2) = match o.shape {
                Primitive::Sphere(s) => (s.centre, 1.0, ball_r2(s.radius)),
                Primitive::Ellipsoid(e) => {
                    let big = e.radii.max_element();
                    // The ellipsoid's own test skips the ball beyond 10⁴ : 1.
                    let r2 = if big <= 1e4 * e.radii.min_element() {
                        ball_r2(big)
                    } else {
                        f64::INFINITY
                    };
                    (e.centre, 1.0, r2)
                }
                Primitive::Cylinder(c) => (c.centre, 0.0, ball_r2(c.radius)),
                _ => (DVec3::ZERO, 1.0, f64::INFINITY),
            };
            Ball { centre: centre.to_array(), zw, r2 }
        };
        BoundingBalls { balls: scene.objects.iter().map(ball).collect() }
    }

    /// The nearest thing along `ray` closer than `t_max`: exactly [`Scene::closest`]'s
    /// answer (the loop over every object of [`Scene::closest`], which the BVH is tested to
    /// equal).
    pub(crate) fn closest(
        &self,
        scene: &Scene,
        ray: &Ray,
        t_max: f64,
        see_lamps: bool,
    ) -> Option<(f64, HitId)> {
        if !ray.is_valid() {
            return None;
        }
        let (o, d) = (ray.origin, ray.dir);
        let mut best: Option<(f64, HitId)> = None;
        let mut t_best = t_max;
        for (n, b) in self.balls.iter().enumerate() {
            // The primitive's own `misses_ball`: f = o − c and d, z components weighted.
            let f = [o.x - b.centre[0], o.y - b.centre[1], (o.z - b.centre[2]) * b.zw];
            if !misses_ball_parts(f, [d.x, d.y, d.z * b.zw], b.r2) {
                if let Some(t) = scene.objects[n].shape.shape().intersect(ray, t_best) {
                    t_best = t;
                    best = Some((t, HitId::Object(n as u32)));
                }
            }
        }
        scene.floor_and_lamps(ray, best, t_best, see_lamps)
    }
}
