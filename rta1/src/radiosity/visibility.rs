//! Which patch a ray meets first, and whether a segment between two patches is clear:
//! the visibility term V that the thesis's form-factor integral leaves implicit and
//! Cohen and Greenberg's hemicube (1985) adds ("it considers the shadows in the scene").
//!
//! A ray `o + t d` meets the plane of a patch at `t = n·(c₀ − o)/(n·d)`; the point is on
//! the patch when it lies on the inner side of every edge (the patch is convex). Every
//! patch is tested, in order, so the answer does not depend on any acceleration
//! structure.
//!
//! Performance: the loop is brute force, O(patches) per ray — enough for the closed
//! forms and the small scenes of the tests; a scene-sized solution wants the tracer's
//! BVH here.

use super::patch::Patch;
use crate::DVec3;

/// The patches of a scene as occluders.
pub struct Occluders<'a> {
    patches: &'a [Patch],
    planes: Vec<(DVec3, f64)>,
}

impl<'a> Occluders<'a> {
    /// Prepares the patches' planes.
    pub fn new(patches: &'a [Patch]) -> Occluders<'a> {
        let planes = patches.iter().map(|p| (p.normal(), p.normal().dot(p.corners[0]))).collect();
        Occluders { patches, planes }
    }

    /// The first patch other than `skip` that the ray from `o` along `d` meets at
    /// `t_min < t < t_max`, with its `t`.
    pub fn first_hit(
        &self,
        o: DVec3,
        d: DVec3,
        t_min: f64,
        t_max: f64,
        skip: &[usize],
    ) -> Option<(usize, f64)> {
        let mut best: Option<(usize, f64)> = None;
        for (k, p) in self.patches.iter().enumerate() {
            if skip.contains(&k) {
                continue;
            }
            let (n, dist) = self.planes[k];
            let nd = n.dot(d);
            if nd == 0.0 {
                continue;
            }
            let t = (dist - n.dot(o)) / nd;
            if !(t > t_min && t < best.map_or(t_max, |b| b.1)) {
                continue;
            }
            if inside(p, n, o + d * t) {
                best = Some((k, t));
            }
        }
        best
    }

    /// Whether the segment from `a` to `b` crosses no patch other than those in `skip`
    /// (its ends excluded by a relative margin, so the patches the ends lie on do not
    /// count).
    pub fn clear(&self, a: DVec3, b: DVec3, skip: &[usize]) -> bool {
        self.first_hit(a, b - a, 1e-9, 1.0 - 1e-9, skip).is_none()
    }
}

/// Whether `x`, on the plane of `p` (normal `n`), is inside the convex patch.
fn inside(p: &Patch, n: DVec3, x: DVec3) -> bool {
    let c = &p.corners;
    (0..4).all(|k| {
        let (a, b) = (c[k], c[(k + 1) % 4]);
        a == b || (b - a).cross(x - a).dot(n) >= 0.0
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nearest_patch_is_found_and_a_clear_segment_is_clear() {
        let square = |z: f64| {
            Patch::new([
                DVec3::new(0.0, 0.0, z),
                DVec3::new(1.0, 0.0, z),
                DVec3::new(1.0, 1.0, z),
                DVec3::new(0.0, 1.0, z),
            ])
        };
        let ps = [square(1.0), square(2.0)];
        let occ = Occluders::new(&ps);
        let o = DVec3::new(0.5, 0.5, 0.0);
        assert_eq!(occ.first_hit(o, DVec3::Z, 0.0, f64::INFINITY, &[]), Some((0, 1.0)));
        assert_eq!(occ.first_hit(o, DVec3::Z, 0.0, f64::INFINITY, &[0]), Some((1, 2.0)));
        assert_eq!(occ.first_hit(DVec3::new(1.5, 0.5, 0.0), DVec3::Z, 0.0, 9.0, &[]), None);
        assert!(!occ.clear(o, DVec3::new(0.5, 0.5, 2.0), &[1]));
        assert!(occ.clear(DVec3::new(0.5, 0.5, 1.0), DVec3::new(0.5, 0.5, 2.0), &[0, 1]));
    }
}
