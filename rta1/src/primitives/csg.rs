//! Constructive solid geometry by interval lists along the ray (Roth, "Ray Casting
//! for Modeling Solids", 1982).
//!
//! A closed solid meets a ray's line in a list of **spans**, the parameter intervals
//! `[t_in, t_out]` where the line is inside it ([`Shape::spans`]: one for a convex
//! solid, up to two for a torus). A CSG node combines its operands' sorted lists by the
//! set operation, span by span:
//!
//! ```text
//! merge:         S = S₁ ∪ S₂ ∪ …        intersection:  S = S₁ ∩ S₂ ∩ …
//! difference:    S = S₁ − (S₂ ∪ S₃ ∪ …)  union:         S as merge; surfaces of all
//! ```
//!
//! and the visible surfaces are the ends of the resulting spans: the nearest end with
//! `0 < t < t_max` is the hit. `union` (POV-Ray's) keeps every operand's surfaces,
//! interior ones included (what transparent objects show); `merge` keeps only the
//! solid's boundary. As an operand of another operation a union acts as the solid it
//! bounds (its interior surfaces are inside the result or outside it).
//!
//! **Tie rule.** Two surfaces closer along the ray than `ε = 10⁻⁹·(|o − c| + R)` (the
//! node's bounding sphere `c, R` seen from the origin `o`; far above the roots' rounding,
//! far below any feature a pixel shows) are the same surface: spans that touch within `ε`
//! are joined and pieces shorter than `ε` are dropped. So POV-Ray's coincident example
//! `difference { box { -1, 1 } cylinder { -z, z, 0.5 } }` has a clean hole with no
//! speckle where the cylinder's caps lie on the box's faces (hard case G1).
//!
//! **Normals.** [`Shape::surface_at`] knows only the point: it asks every operand for
//! its surface point there, turns the normals of subtracted operands inward, and keeps
//! the nearest one that really bounds the result — inside just behind it, outside just
//! in front of it — so that of two coincident surfaces the one the result shows wins.
//!
//! **Bounds.** A node's box is its operands' (merge, union), the overlap of theirs
//! (intersection) or its first operand's (difference); the ray is tested against it
//! before any operand, so a tree costs one box test where rays miss it.
//!
//! The medium inside a CSG solid (nested glass, [`crate::scene::medium`]) is found by
//! [`Shape::contains`], the set operation on the operands' memberships; its
//! [`Shape::volume`] is an upper bound (the sum, the smallest, or the first operand's).

use crate::primitives::{Primitive, Shape, SurfacePoint};
use crate::ray::Ray;
use crate::trace::accel::bvh::{Aabb, SlabRay};
use glam::DVec3;

/// A set operation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    /// Every operand's surfaces (POV-Ray's `union`).
    Union,
    /// The boundary of the operands' union (POV-Ray's `merge`).
    Merge,
    /// The boundary of the common part.
    Intersection,
    /// The first operand without the others.
    Difference,
}

impl Op {
    /// The operation's name, as the scene formats spell it.
    pub fn name(self) -> &'static str {
        match self {
            Op::Union => "union",
            Op::Merge => "merge",
            Op::Intersection => "intersection",
            Op::Difference => "difference",
        }
    }

    /// The operations, by name.
    pub const ALL: [Op; 4] = [Op::Union, Op::Merge, Op::Intersection, Op::Difference];
}

/// A CSG node: an operation over closed solids (quadrics, finite cylinders with caps,
/// boxes, tori, closed cones, and CSG nodes).
#[derive(Clone, Debug, PartialEq)]
pub struct Csg {
    /// The operation.
    pub op: Op,
    /// The operands, at least one.
    pub children: Vec<Primitive>,
    bounds: Option<Aabb>,
}

/// Spans along a line, sorted and disjoint.
pub type Spans = Vec<(f64, f64)>;

impl Csg {
    /// The node `op` over `children`, with its bounding box.
    pub fn new(op: Op, children: Vec<Primitive>) -> Csg {
        let boxes: Vec<Option<Aabb>> = children.iter().map(Shape::bounds).collect();
        let bounds = match op {
            Op::Union | Op::Merge => {
                boxes.iter().try_fold(Aabb::EMPTY, |acc, b| b.map(|b| acc.union(&b)))
            }
            Op::Intersection => boxes
                .iter()
                .flatten()
                .copied()
                .reduce(|a, b| Aabb { min: a.min.max(b.min), max: a.max.min(b.max) }),
            Op::Difference => boxes.first().copied().flatten(),
        };
        Csg { op, children, bounds }
    }

    /// The tie distance `ε` for rays from `origin` (see the module's tie rule).
    fn eps(&self, origin: DVec3) -> f64 {
        match self.bounds {
            Some(b) if b.min.x <= b.max.x => {
                let c = b.centre();
                1e-9 * ((origin - c).length() + 0.5 * (b.max - b.min).length())
            }
            _ => 1e-9 * (origin.length() + 1.0),
        }
    }

    /// The node's spans along the ray's whole line, with the tie distance `eps`.
    pub fn spans_eps(&self, ray: &Ray, eps: f64) -> Spans {
        let mut acc: Spans = Vec::new();
        for (k, c) in self.children.iter().enumerate() {
            let s = operand_spans(c, ray, eps);
            acc = if k == 0 {
                s
            } else {
                match self.op {
                    Op::Union | Op::Merge => union(&acc, &s, eps),
                    Op::Intersection => intersection(&acc, &s, eps),
                    Op::Difference => difference(&acc, &s, eps),
                }
            };
            if acc.is_empty() && self.op != Op::Union && self.op != Op::Merge {
                break;
            }
        }
        if self.op == Op::Union || self.op == Op::Merge {
            acc = union(&acc, &[], eps);
        }
        acc
    }

    /// Every visible surface along the ray's line, sorted (duplicates possible for a
    /// union's coincident surfaces).
    pub fn hits(&self, ray: &Ray) -> Vec<f64> {
        self.hits_eps(ray, self.eps(ray.origin))
    }

    fn hits_eps(&self, ray: &Ray, eps: f64) -> Vec<f64> {
        let mut out = Vec::new();
        if self.op == Op::Union {
            for c in &self.children {
                match c {
                    Primitive::Csg(n) => out.extend(n.hits_eps(ray, eps)),
                    _ => {
                        for (a, b) in operand_spans(c, ray, eps) {
                            out.extend([a, b]);
                        }
                    }
                }
            }
        } else {
            for (a, b) in self.spans_eps(ray, eps) {
                out.extend([a, b]);
            }
        }
        out.retain(|t| t.is_finite());
        out.sort_by(f64::total_cmp);
        out
    }

    /// True when the point is inside the node's solid.
    fn inside(&self, p: DVec3) -> bool {
        let mut c = self.children.iter();
        match self.op {
            Op::Union | Op::Merge => c.any(|c| c.contains(p)),
            Op::Intersection => c.all(|c| c.contains(p)),
            Op::Difference => {
                c.next().is_some_and(|first| first.contains(p)) && !c.any(|c| c.contains(p))
            }
        }
    }

    fn size(&self) -> f64 {
        self.bounds.map_or(1.0, |b| {
            let d = (b.max - b.min).length();
            if d.is_finite() {
                d
            } else {
                1.0
            }
        })
    }
}

/// An operand's spans: a node's own, or a solid's.
fn operand_spans(c: &Primitive, ray: &Ray, eps: f64) -> Spans {
    match c {
        Primitive::Csg(n) => n.spans_eps(ray, eps),
        _ => {
            let mut s = Vec::new();
            c.spans(ray, &mut s);
            s
        }
    }
}

/// `a ∪ b`, spans closer than `eps` joined.
pub fn union(a: &[(f64, f64)], b: &[(f64, f64)], eps: f64) -> Spans {
    let mut all: Spans = a.iter().chain(b).copied().collect();
    all.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut out: Spans = Vec::with_capacity(all.len());
    for s in all {
        match out.last_mut() {
            Some(last) if s.0 <= last.1 + eps => last.1 = last.1.max(s.1),
            _ => out.push(s),
        }
    }
    out
}

/// `a ∩ b`, pieces not longer than `eps` dropped.
pub fn intersection(a: &[(f64, f64)], b: &[(f64, f64)], eps: f64) -> Spans {
    let (mut i, mut j) = (0, 0);
    let mut out = Vec::new();
    while i < a.len() && j < b.len() {
        let lo = a[i].0.max(b[j].0);
        let hi = a[i].1.min(b[j].1);
        if hi - lo > eps {
            out.push((lo, hi));
        }
        if a[i].1 < b[j].1 {
            i += 1;
        } else {
            j += 1;
        }
    }
    out
}

/// `a − b`, pieces not longer than `eps` dropped.
pub fn difference(a: &[(f64, f64)], b: &[(f64, f64)], eps: f64) -> Spans {
    let mut out = Vec::new();
    for &(a0, a1) in a {
        let mut start = a0;
        for &(b0, b1) in b {
            if b1 <= start || b0 >= a1 {
                continue;
            }
            if b0 - start > eps {
                out.push((start, b0));
            }
            start = start.max(b1);
        }
        if a1 - start > eps {
            out.push((start, a1));
        }
    }
    out
}

impl Shape for Csg {
    /// The first and the last visible surface.
    fn roots(&self, ray: &Ray) -> Option<(f64, f64)> {
        let h = self.hits(ray);
        Some((*h.first()?, *h.last()?))
    }

    fn intersect(&self, ray: &Ray, t_max: f64) -> Option<f64> {
        if let Some(b) = &self.bounds {
            SlabRay::new(ray).enter(b, t_max)?;
        }
        self.hits(ray).into_iter().find(|&t| t > 0.0 && t < t_max)
    }

    fn spans(&self, ray: &Ray, out: &mut Vec<(f64, f64)>) {
        out.extend(self.spans_eps(ray, self.eps(ray.origin)));
    }

    fn surface_at(&self, p: DVec3) -> SurfacePoint {
        let probe = 1e-7 * (p.abs().max_element() + self.size());
        let mut best: Option<(bool, f64, SurfacePoint)> = None;
        for (k, c) in self.children.iter().enumerate() {
            let mut sp = c.surface_at(p);
            if self.op == Op::Difference && k > 0 {
                sp.normal = -sp.normal;
            }
            let d = (sp.point - p).length();
            let bounds_result = self.op == Op::Union
                || (self.inside(sp.point - probe * sp.normal)
                    && !self.inside(sp.point + probe * sp.normal));
            let better = match &best {
                None => true,
                Some((ok, bd, _)) => (bounds_result && !ok) || (bounds_result == *ok && d < *bd),
            };
            if better {
                best = Some((bounds_result, d, sp));
            }
        }
        best.map_or(SurfacePoint { point: p, normal: DVec3::Z, err: 0.0 }, |b| b.2)
    }

    fn contains(&self, p: DVec3) -> bool {
        self.inside(p)
    }

    fn volume(&self) -> f64 {
        let v = self.children.iter().map(Shape::volume);
        match self.op {
            Op::Union | Op::Merge => v.sum(),
            Op::Intersection => v.fold(f64::INFINITY, f64::min),
            Op::Difference => self.children.first().map_or(0.0, Shape::volume),
        }
    }

    fn bounds(&self) -> Option<Aabb> {
        self.bounds
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives::capped::CappedCylinder;
    use crate::primitives::cuboid::Cuboid;
    use crate::primitives::quadric::Sphere;
    use std::sync::Arc;

    fn pov_example() -> Csg {
        Csg::new(
            Op::Difference,
            vec![
                Primitive::Cuboid(Arc::new(Cuboid::aligned(DVec3::splat(-1.0), DVec3::ONE))),
                Primitive::CappedCylinder(CappedCylinder {
                    centre: DVec3::ZERO,
                    radius: 0.5,
                    z0: -1.0,
                    z1: 1.0,
                    caps: true,
                }),
            ],
        )
    }

    #[test]
    fn a_ray_down_the_hole_of_a_coincident_difference_passes_through() {
        let c = pov_example();
        for x in [0.0, 0.1, 0.3, 0.497] {
            let r = Ray::new(DVec3::new(x, 0.05, 5.0), -DVec3::Z);
            assert_eq!(c.intersect(&r, f64::INFINITY), None, "x = {x}: {:?}", c.hits(&r));
        }
        let r = Ray::new(DVec3::new(0.7, 0.0, 5.0), -DVec3::Z);
        assert_eq!(c.intersect(&r, f64::INFINITY), Some(4.0));
        assert_eq!(c.surface_at(r.at(4.0)).normal, DVec3::Z);
        // Through the wall of the hole: the cylinder's side, turned inward.
        let r = Ray::new(DVec3::new(-5.0, 0.0, 0.0), DVec3::X);
        assert_eq!(c.hits(&r), vec![4.0, 4.5, 5.5, 6.0]);
        let n = c.surface_at(r.at(4.5)).normal;
        assert!((n - DVec3::X).length() < 1e-12, "{n}");
    }

    #[test]
    fn merge_drops_the_interior_surfaces_that_union_keeps() {
        let a = Primitive::Sphere(Sphere { centre: DVec3::new(-0.5, 0.0, 0.0), radius: 1.0 });
        let b = Primitive::Sphere(Sphere { centre: DVec3::new(0.5, 0.0, 0.0), radius: 1.0 });
        let r = Ray::new(DVec3::new(-5.0, 0.0, 0.0), DVec3::X);
        assert_eq!(Csg::new(Op::Merge, vec![a.clone(), b.clone()]).hits(&r).len(), 2);
        assert_eq!(Csg::new(Op::Union, vec![a.clone(), b.clone()]).hits(&r).len(), 4);
        let i = Csg::new(Op::Intersection, vec![a, b]);
        assert_eq!(i.hits(&r), vec![4.5, 5.5]);
        assert!(i.contains(DVec3::ZERO) && !i.contains(DVec3::new(-1.2, 0.0, 0.0)));
    }
}
