//! A bounding volume hierarchy: binned SAH build, robust slab test, ordered traversal
//! and early-exit any-hit queries.
//!
//! The thesis's scene database is a list walked once per ray (§4.3: "for every
//! primitive, intersect, keep the nearest"). That is linear in the number of
//! primitives; many objects need a tree of boxes. This `Bvh` is the tree over the
//! scene's bounded objects (spheres, ellipsoids, meshes) in [`crate::scene`]; the
//! triangles of each mesh have an 8-wide tree made for them, [`crate::trace::accel::mesh_bvh`]. Infinite
//! primitives (the thesis cylinder, the floor) have no box and stay outside it.
//!
//! **Build** (Wald, "On fast construction of SAH-based BVHs", 2007): at each node the
//! primitives' centroids are sorted into `BINS` bins along each axis, and the split
//! plane with the least surface-area-heuristic cost
//! `C = C_trav + (A_L·N_L + A_R·N_R)/A` is taken; a node becomes a leaf when splitting
//! costs more than intersecting its `N` primitives and `N ≤` `MAX_LEAF`. Subtrees with
//! many primitives are built in parallel (`rayon::join`); the tree is the same whatever
//! the number of threads, because every split depends only on the primitives.
//!
//! **Slab test** (Ize, "Robust BVH Ray Traversal", JCGT 2013): the exit distance is
//! multiplied by `1 + 2γ3`, which makes the test conservative under rounding. A zero
//! direction component gives an infinite inverse; an origin exactly on a slab plane
//! then gives `0·∞ = NaN`, which `f64::max`/`min` ignore, so that slab counts as
//! unbounded — the ray lies in the plane of a face and is kept (hard case B1).
//!
//! **Traversal**: front to back (the nearer child first); a box entered beyond the best
//! hit so far is skipped. Ties at equal distance go to the lower key, so the answer is
//! exactly the brute-force loop's. Shadow rays use `Bvh::any`, which stops at the
//! first blocker.

use crate::ray::Ray;
use glam::DVec3;

/// Number of bins per axis in the SAH build.
pub(crate) const BINS: usize = 16;

/// Most primitives in a leaf.
pub(crate) const MAX_LEAF: usize = 4;

/// Cost of visiting a node, relative to one primitive test.
const TRAVERSAL_COST: f64 = 1.0;

/// Subtrees with at least this many primitives are built in parallel.
const PARALLEL_MIN: usize = 4096;

/// An axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Lower corner.
    pub min: DVec3,
    /// Upper corner.
    pub max: DVec3,
}

impl Default for Aabb {
    /// The empty box.
    fn default() -> Aabb {
        Aabb::EMPTY
    }
}

impl Aabb {
    /// The empty box (it contains nothing; the union with any box is that box).
    pub const EMPTY: Aabb =
        Aabb { min: DVec3::splat(f64::INFINITY), max: DVec3::splat(f64::NEG_INFINITY) };

    /// The smallest box containing both.
    pub fn union(&self, o: &Aabb) -> Aabb {
        Aabb { min: self.min.min(o.min), max: self.max.max(o.max) }
    }

    /// The box grown to contain `p`.
    pub(crate) fn grow(&self, p: DVec3) -> Aabb {
        Aabb { min: self.min.min(p), max: self.max.max(p) }
    }

    /// The box widened by a few ULPs of its largest coordinate, so that it contains the
    /// points a primitive test may report after rounding.
    pub fn padded(&self) -> Aabb {
        let m = self.min.abs().max(self.max.abs()).max_element();
        let pad = 8.0 * f64::EPSILON * m;
        Aabb { min: self.min - pad, max: self.max + pad }
    }

    /// Centre.
    pub fn centre(&self) -> DVec3 {
        0.5 * (self.min + self.max)
    }

    /// Half the surface area (enough for SAH ratios); 0 for an empty box.
    pub(crate) fn half_area(&self) -> f64 {
        let d = self.max - self.min;
        if d.min_element() < 0.0 {
            0.0
        } else {
            d.x * d.y + d.y * d.z + d.z * d.x
        }
    }
}

/// A node: its box, and either two children (`count == 0`: left child at the next
/// index, right child at `start`) or a leaf of `count` primitives from `start` in the
/// primitive order. The box is stored in `f32`, rounded outward, so that it still
/// contains the `f64` box (32 bytes a node instead of 56).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Node {
    min: [f32; 3],
    max: [f32; 3],
    start: u32,
    count: u32,
}

impl Node {
    fn new(b: &Aabb, start: u32, count: u32) -> Node {
        Node { min: b.min.to_array().map(down), max: b.max.to_array().map(up), start, count }
    }
}

/// The largest `f32` not above `x`.
fn down(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) > x {
        step(f, false)
    } else {
        f
    }
}

/// The smallest `f32` not below `x`.
fn up(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) < x {
        step(f, true)
    } else {
        f
    }
}

/// The next `f32` above (`up`) or below a finite `f`.
fn step(f: f32, up: bool) -> f32 {
    if f == 0.0 {
        let tiny = f32::from_bits(1);
        return if up { tiny } else { -tiny };
    }
    let b = f.to_bits();
    f32::from_bits(if (f > 0.0) == up { b + 1 } else { b - 1 })
}

/// A bounding volume hierarchy over primitives numbered `0..n`.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Bvh {
    nodes: Vec<Node>,
    order: Vec<u32>,
}

/// A ray prepared for slab tests: origin, inverse direction, and which corner is near.
#[derive(Clone, Copy, Debug)]
pub struct SlabRay {
    origin: DVec3,
    inv: DVec3,
    neg: [bool; 3],
}

impl SlabRay {
    /// Prepares `ray`.
    pub fn new(ray: &Ray) -> SlabRay {
        let inv = DVec3::ONE / ray.dir;
        SlabRay {
            origin: ray.origin,
            inv,
            neg: [inv.x.is_sign_negative(), inv.y.is_sign_negative(), inv.z.is_sign_negative()],
        }
    }

    /// Entry distance into `b` if the ray meets it within `[0, t_max]` (Ize's robust test).
    #[inline]
    pub fn enter(&self, b: &Aabb, t_max: f64) -> Option<f64> {
        self.enter_arrays(b.min.to_array(), b.max.to_array(), t_max)
    }

    /// [`SlabRay::enter`] on a box given by its corners, one axis after the other
    /// (written out: indexing a vector by a variable axis costs a branch per access).
    #[inline(always)]
    fn enter_arrays(&self, lo: [f64; 3], hi: [f64; 3], t_max: f64) -> Option<f64> {
        let slab = |k: usize, o: f64, inv: f64| {
            let (near, far) = if self.neg[k] { (hi[k], lo[k]) } else { (lo[k], hi[k]) };
            ((near - o) * inv, (far - o) * inv * ROBUST)
        };
        let (nx, fx) = slab(0, self.origin.x, self.inv.x);
        let (ny, fy) = slab(1, self.origin.y, self.inv.y);
        let (nz, fz) = slab(2, self.origin.z, self.inv.z);
        // NaN (origin on the plane, direction 0) is ignored by max/min.
        let t0 = 0.0f64.max(nx).max(ny).max(nz);
        let t1 = t_max.min(fx).min(fy).min(fz);
        (t0 <= t1).then_some(t0)
    }

    /// [`SlabRay::enter`] on a node's `f32` box.
    #[inline(always)]
    fn enter_node(&self, n: &Node, t_max: f64) -> Option<f64> {
        self.enter_arrays(n.min.map(f64::from), n.max.map(f64::from), t_max)
    }
}

/// Ize's factor `1 + 2γ3` on exit distances.
const ROBUST: f64 = 1.0 + 2.0 * ((3.0 * f64::EPSILON * 0.5) / (1.0 - 3.0 * f64::EPSILON * 0.5));

/// Distances within this relative margin of the best hit are still searched, so that a
/// primitive tying with it (and of lower key) is never pruned by rounding. The margin is
/// that of the meshes' own trees (`mesh_bvh::traverse::prune_limit`): a mesh reports the
/// `f32` distance of its triangle test, which may lie below the exact one by more than
/// `f64` rounding, and a mesh whose box is entered just beyond it may hold a tie.
fn prune_limit(t: f64) -> f64 {
    t * (1.0 + 1.0 / 4096.0)
}

impl Bvh {
    /// Builds the tree over primitives with the given boxes (empty boxes are allowed
    /// and never hit).
    pub fn build(boxes: &[Aabb]) -> Bvh {
        if boxes.is_empty() {
            return Bvh::default();
        }
        let mut refs: Vec<Ref> = boxes
            .iter()
            .enumerate()
            .map(|(i, b)| Ref { index: i as u32, bounds: *b, centre: b.centre() })
            .collect();
        let nodes = build_node(&mut refs);
        Bvh { nodes, order: refs.iter().map(|r| r.index).collect() }
    }

    /// Renumbers the primitives in leaf order (primitive `k` becomes the `k`-th one the
    /// leaves list) and returns, for each new number, the old one: a caller that stores
    /// its primitives in that order reads them contiguously during traversal.
    pub(crate) fn renumber(&mut self) -> Vec<u32> {
        let old = std::mem::take(&mut self.order);
        self.order = (0..old.len() as u32).collect();
        old
    }

    /// The nearest hit: `hit(prim, t_limit)` returns the primitive's nearest hit with
    /// `0 < t ≤ t_limit` and its key; among hits at equal `t` the lowest key wins.
    pub fn closest(
        &self,
        ray: &SlabRay,
        t_max: f64,
        mut hit: impl FnMut(u32, f64) -> Option<(f64, u64)>,
    ) -> Option<(f64, u64)> {
        let mut best: Option<(f64, u64)> = None;
        let mut limit = t_max;
        let root = self.nodes.first()?;
        ray.enter_node(root, limit)?;
        let mut stack = [0u32; 128];
        let mut sp = 0usize;
        let mut at = 0usize;
        loop {
            let node = &self.nodes[at];
            if node.count > 0 {
                let s = node.start as usize;
                for &p in &self.order[s..s + node.count as usize] {
                    if let Some((t, key)) = hit(p, limit) {
                        let better = match best {
                            None => true,
                            Some((bt, bk)) => t < bt || (t == bt && key < bk),
                        };
                        if better {
                            best = Some((t, key));
                            limit = t;
                        }
                    }
                }
            } else {
                let (l, r) = (at + 1, node.start as usize);
                let lim = prune_limit(limit);
                let tl = ray.enter_node(&self.nodes[l], lim);
                let tr = ray.enter_node(&self.nodes[r], lim);
                match (tl, tr) {
                    (Some(a), Some(b)) => {
                        let (near, far) = if b < a { (r, l) } else { (l, r) };
                        if sp < stack.len() {
                            stack[sp] = far as u32;
                            sp += 1;
                            at = near;
                            continue;
                        }
                        // Deeper than the stack (not reached by SAH trees of sane
                        // inputs): finish the far side by recursion.
                        if let Some(h) = self.closest_from(far, ray, limit, &mut hit) {
                            best = pick(best, h);
                            limit = best.map_or(limit, |b| b.0);
                        }
                        at = near;
                        continue;
                    }
                    (Some(_), None) => {
                        at = l;
                        continue;
                    }
                    (None, Some(_)) => {
                        at = r;
                        continue;
                    }
                    (None, None) => {}
                }
            }
            // Pop the next node still worth visiting.
            loop {
                if sp == 0 {
                    return best;
                }
                sp -= 1;
                let n = stack[sp] as usize;
                if ray.enter_node(&self.nodes[n], prune_limit(limit)).is_some() {
                    at = n;
                    break;
                }
            }
        }
    }

    /// [`Bvh::closest`] restricted to the subtree at `node` (used only on stack overflow).
    fn closest_from(
        &self,
        node: usize,
        ray: &SlabRay,
        t_max: f64,
        hit: &mut impl FnMut(u32, f64) -> Option<(f64, u64)>,
    ) -> Option<(f64, u64)> {
        let n = &self.nodes[node];
        ray.enter_node(n, prune_limit(t_max))?;
        if n.count > 0 {
            let s = n.start as usize;
            let mut best = None;
            let mut limit = t_max;
            for &p in &self.order[s..s + n.count as usize] {
                if let Some(h) = hit(p, limit) {
                    best = pick(best, h);
                    limit = best.map_or(limit, |b| b.0);
                }
            }
            return best;
        }
        let a = self.closest_from(node + 1, ray, t_max, hit);
        let limit = a.map_or(t_max, |h| h.0);
        let b = self.closest_from(n.start as usize, ray, limit, hit);
        match (a, b) {
            (Some(x), Some(y)) => Some(pick(Some(x), y).unwrap_or(x)),
            (x, None) => x,
            (None, y) => y,
        }
    }

    /// Visits primitives whose boxes the ray meets within `[0, t_max]` until `f`
    /// returns true (a blocker was found); returns whether it did.
    pub fn any(&self, ray: &SlabRay, t_max: f64, mut f: impl FnMut(u32) -> bool) -> bool {
        let Some(root) = self.nodes.first() else { return false };
        let lim = prune_limit(t_max);
        if ray.enter_node(root, lim).is_none() {
            return false;
        }
        let mut stack: Vec<u32> = Vec::new();
        let mut at = 0usize;
        loop {
            let node = &self.nodes[at];
            if node.count > 0 {
                let s = node.start as usize;
                for &p in &self.order[s..s + node.count as usize] {
                    if f(p) {
                        return true;
                    }
                }
            } else {
                let (l, r) = (at + 1, node.start as usize);
                let hl = ray.enter_node(&self.nodes[l], lim).is_some();
                let hr = ray.enter_node(&self.nodes[r], lim).is_some();
                match (hl, hr) {
                    (true, true) => {
                        stack.push(r as u32);
                        at = l;
                        continue;
                    }
                    (true, false) => {
                        at = l;
                        continue;
                    }
                    (false, true) => {
                        at = r;
                        continue;
                    }
                    (false, false) => {}
                }
            }
            match stack.pop() {
                Some(n) => at = n as usize,
                None => return false,
            }
        }
    }
}

fn pick(best: Option<(f64, u64)>, h: (f64, u64)) -> Option<(f64, u64)> {
    match best {
        Some((bt, bk)) if !(h.0 < bt || (h.0 == bt && h.1 < bk)) => Some((bt, bk)),
        _ => Some(h),
    }
}

/// A primitive during the build.
#[derive(Clone, Copy)]
struct Ref {
    index: u32,
    bounds: Aabb,
    centre: DVec3,
}

/// Builds the subtree over `refs` (reordered in place); child and leaf indices in the
/// result are relative to the start of the returned vector and of `refs`. Large
/// subtrees build their two halves in parallel and are joined by shifting indices;
/// small ones are built serially into one vector.
fn build_node(refs: &mut [Ref]) -> Vec<Node> {
    if refs.len() < PARALLEL_MIN {
        let mut nodes = Vec::with_capacity(refs.len());
        build_serial(refs, 0, &mut nodes);
        return nodes;
    }
    let bounds = refs.iter().fold(Aabb::EMPTY, |b, r| b.union(&r.bounds));
    let mid = split_or_halve(refs, &bounds).unwrap_or(refs.len() / 2);
    let (left, right) = refs.split_at_mut(mid);
    let (ln, rn) = rayon::join(|| build_node(left), || build_node(right));
    let mut nodes = Vec::with_capacity(1 + ln.len() + rn.len());
    let right_at = 1 + ln.len() as u32;
    nodes.push(Node::new(&bounds, right_at, 0));
    for node in ln {
        nodes.push(if node.count > 0 { node } else { Node { start: node.start + 1, ..node } });
    }
    for node in rn {
        nodes.push(if node.count > 0 {
            Node { start: node.start + mid as u32, ..node }
        } else {
            Node { start: node.start + right_at, ..node }
        });
    }
    nodes
}

/// Appends the subtree over `refs` (which start at primitive `first`) to `nodes`, with
/// absolute indices.
fn build_serial(refs: &mut [Ref], first: u32, nodes: &mut Vec<Node>) {
    let bounds = refs.iter().fold(Aabb::EMPTY, |b, r| b.union(&r.bounds));
    let n = refs.len();
    let Some(mid) = (if n <= 1 { None } else { split_or_halve(refs, &bounds) }) else {
        nodes.push(Node::new(&bounds, first, n as u32));
        return;
    };
    let at = nodes.len();
    nodes.push(Node::new(&bounds, 0, 0));
    let (left, right) = refs.split_at_mut(mid);
    build_serial(left, first, nodes);
    nodes[at].start = nodes.len() as u32;
    build_serial(right, first + mid as u32, nodes);
}

/// Where to split `refs` (at least 2): the SAH split, or `None` for a leaf; a leaf too
/// big for [`MAX_LEAF`] whose primitives cannot be separated by their centroids is
/// halved in index order, which keeps the build deterministic.
fn split_or_halve(refs: &mut [Ref], bounds: &Aabb) -> Option<usize> {
    match split(refs, bounds) {
        Some(mid) => Some(mid),
        None if refs.len() <= MAX_LEAF => None,
        None => {
            refs.sort_unstable_by_key(|r| r.index);
            Some(refs.len() / 2)
        }
    }
}

/// The best binned-SAH split of `refs`: partitions them and returns the size of the
/// left part, or `None` when a leaf is cheaper (and allowed) or no split separates them.
fn split(refs: &mut [Ref], bounds: &Aabb) -> Option<usize> {
    let n = refs.len();
    let cb = refs.iter().fold(Aabb::EMPTY, |b, r| b.grow(r.centre));
    let extent = cb.max - cb.min;
    let area = bounds.half_area();
    let mut best: Option<(f64, usize, usize)> = None; // (cost, axis, bins left of the plane)
                                                      // Bin along the axis of largest centroid extent (Wald 2007).
    let axis = if extent.x >= extent.y && extent.x >= extent.z {
        0
    } else if extent.y >= extent.z {
        1
    } else {
        2
    };
    if extent[axis] > 0.0 {
        let scale = BINS as f64 / extent[axis];
        let bin_of = |r: &Ref| (((r.centre[axis] - cb.min[axis]) * scale) as usize).min(BINS - 1);
        let mut counts = [0usize; BINS];
        let mut boxes = [Aabb::EMPTY; BINS];
        for r in refs.iter() {
            let b = bin_of(r);
            counts[b] += 1;
            boxes[b] = boxes[b].union(&r.bounds);
        }
        // Sweep from the right, then from the left.
        let mut right_area = [0.0; BINS];
        let mut right_count = [0usize; BINS];
        let (mut acc, mut cnt) = (Aabb::EMPTY, 0);
        for i in (1..BINS).rev() {
            acc = acc.union(&boxes[i]);
            cnt += counts[i];
            right_area[i] = acc.half_area();
            right_count[i] = cnt;
        }
        let (mut acc, mut cnt) = (Aabb::EMPTY, 0);
        for i in 0..BINS - 1 {
            acc = acc.union(&boxes[i]);
            cnt += counts[i];
            if cnt == 0 || right_count[i + 1] == 0 {
                continue;
            }
            let cost = TRAVERSAL_COST
                + (acc.half_area() * cnt as f64 + right_area[i + 1] * right_count[i + 1] as f64)
                    / area.max(f64::MIN_POSITIVE);
            if best.is_none_or(|b| cost < b.0) {
                best = Some((cost, axis, i + 1));
            }
        }
    }
    let (cost, axis, split_bin) = best?;
    if cost >= n as f64 && n <= MAX_LEAF {
        return None;
    }
    let scale = BINS as f64 / extent[axis];
    let mut i = 0;
    for j in 0..n {
        let b = (((refs[j].centre[axis] - cb.min[axis]) * scale) as usize).min(BINS - 1);
        if b < split_bin {
            refs.swap(i, j);
            i += 1;
        }
    }
    (i > 0 && i < n).then_some(i)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ray_in_the_plane_of_a_flat_box_still_enters_it() {
        let b = Aabb { min: DVec3::new(0.0, 0.0, 0.0), max: DVec3::new(1.0, 1.0, 0.0) };
        let r = SlabRay::new(&Ray::new(DVec3::new(-1.0, 0.5, 0.0), DVec3::X));
        assert_eq!(r.enter(&b, f64::INFINITY), Some(1.0));
        let r = SlabRay::new(&Ray::new(DVec3::new(-1.0, 0.0, 0.0), DVec3::X));
        assert_eq!(r.enter(&b, f64::INFINITY), Some(1.0));
        let r = SlabRay::new(&Ray::new(DVec3::new(-1.0, 0.5, 1e-300), DVec3::X));
        assert_eq!(r.enter(&b, f64::INFINITY), None);
    }

    #[test]
    fn every_primitive_is_in_exactly_one_leaf() {
        let boxes: Vec<Aabb> = (0..1000)
            .map(|i| {
                let p = DVec3::new((i % 10) as f64, ((i / 10) % 10) as f64, (i / 100) as f64);
                Aabb { min: p, max: p + 0.5 }
            })
            .collect();
        let bvh = Bvh::build(&boxes);
        let mut seen = bvh.order.clone();
        seen.sort_unstable();
        assert_eq!(seen, (0..1000).collect::<Vec<u32>>());
        let leaves: usize =
            bvh.nodes.iter().filter(|n| n.count > 0).map(|n| n.count as usize).sum();
        assert_eq!(leaves, 1000);
    }
}
