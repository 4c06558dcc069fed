//! Building a mesh's BVH: binned SAH over blocks of four triangles, splits rounded to
//! whole blocks, eight children a node, subtrees built in parallel — the same tree for any
//! number of threads (the module doc of [`super`] gives the costs).

use super::*;
use rayon::prelude::*;

impl MeshBvh {
    /// Builds the tree over `triangles` (indices into `local`, whose corners are finite).
    pub(crate) fn build(local: &[[f32; 3]], triangles: &[[u32; 3]]) -> MeshBvh {
        let mut refs: Vec<Ref> = triangles
            .par_iter()
            .enumerate()
            .map(|(i, t)| {
                let mut b = Bounds::EMPTY;
                for &v in t {
                    b.add(&local[v as usize], &local[v as usize]);
                }
                Ref {
                    lo: b.lo,
                    hi: b.hi,
                    c: std::array::from_fn(|a| 0.5 * b.lo[a] + 0.5 * b.hi[a]),
                    index: i as u32,
                }
            })
            .collect();
        if refs.is_empty() {
            return MeshBvh::default();
        }
        let (nodes, root) = build_parallel(&mut refs, 0);
        let blocks = refs
            .par_chunks(LANES)
            .map(|c| Block::new(c.iter().map(|r| r.index), local, triangles))
            .collect();
        // The root's children already bound every triangle (empty lanes add nothing); a
        // root that is a leaf has a few triangles.
        let b = if root & LEAF == 0 { nodes[root as usize].union() } else { Bounds::of(&refs) };
        let reach = [b.lo.map(f64::from), b.hi.map(f64::from)];
        MeshBvh { nodes, blocks, root, reach }
    }
}

/// Builds the subtree over `refs` (which start at triangle `first` of the leaf order, a
/// multiple of four): its nodes, with inner-child indices relative to the returned
/// vector, and its root. Large subtrees build their children in parallel and are joined
/// by shifting the children's node indices.
fn build_parallel(refs: &mut [Ref], first: usize) -> (Vec<Node>, u32) {
    if refs.len() < PARALLEL_MIN {
        let mut nodes = Vec::with_capacity(refs.len() / 8 + 1);
        let root = build_serial(refs, first, &mut nodes);
        return (nodes, root);
    }
    let parts = split_node(refs);
    let mut slices = Vec::with_capacity(WIDTH);
    let mut rest = &mut *refs;
    let mut taken = 0;
    for p in &parts {
        let (s, r) = rest.split_at_mut(p.1 - taken);
        slices.push((first + p.0, s, p.2));
        taken = p.1;
        rest = r;
    }
    let subs: Vec<(Vec<Node>, u32, Bounds)> = slices
        .into_par_iter()
        .map(|(f, s, b)| {
            let (n, r) = build_parallel(s, f);
            (n, r, b)
        })
        .collect();
    let mut nodes = Vec::with_capacity(1 + subs.iter().map(|s| s.0.len()).sum::<usize>());
    nodes.push(Node::EMPTY);
    for (lane, (sub, root, bounds)) in subs.into_iter().enumerate() {
        let shift = nodes.len() as u32;
        let inner = |c: u32| c != EMPTY && c & LEAF == 0;
        nodes.extend(sub.into_iter().map(|mut n| {
            for c in &mut n.child {
                if inner(*c) {
                    *c += shift;
                }
            }
            n
        }));
        nodes[0].set(lane, &bounds, if inner(root) { root + shift } else { root });
    }
    (nodes, 0)
}

/// Appends the subtree over `refs` (starting at leaf-order triangle `first`) to `nodes`
/// with absolute indices, and returns its root.
fn build_serial(refs: &mut [Ref], first: usize, nodes: &mut Vec<Node>) -> u32 {
    if refs.len() <= LEAF_BLOCKS * LANES {
        let count = refs.len().div_ceil(LANES) as u32;
        return LEAF | (count - 1) << COUNT_SHIFT | (first / LANES) as u32;
    }
    let parts = split_node(refs);
    let at = nodes.len();
    nodes.push(Node::EMPTY);
    for (lane, &(start, end, bounds)) in parts.iter().enumerate() {
        let child = build_serial(&mut refs[start..end], first + start, nodes);
        nodes[at].set(lane, &bounds, child);
    }
    at as u32
}

/// Splits `refs` (more than four) into two to eight parts, each a multiple of four
/// triangles long except the last: `(start, end, bounds)`, in order. The part with
/// the largest area is split next, as long as one has more than four triangles.
fn split_node(refs: &mut [Ref]) -> Vec<(usize, usize, Bounds)> {
    let mut parts = vec![(0, refs.len(), Bounds::of(refs))];
    while parts.len() < WIDTH {
        let Some(k) =
            (0..parts.len()).filter(|&k| parts[k].1 - parts[k].0 > LANES).max_by(|&a, &b| {
                parts[a].2.half_area().total_cmp(&parts[b].2.half_area()).then(b.cmp(&a))
            })
        else {
            break;
        };
        let (s, e, _) = parts[k];
        let mid = s + split2(&mut refs[s..e]);
        parts[k] = (s, mid, Bounds::of(&refs[s..mid]));
        parts.insert(k + 1, (mid, e, Bounds::of(&refs[mid..e])));
    }
    parts
}

/// The binned-SAH split of `refs` (more than four), rounded to a multiple of four:
/// reorders them so that the first `k` are left of the plane and returns `k`.
fn split2(refs: &mut [Ref]) -> usize {
    let n = refs.len();
    let mut cb = Bounds::EMPTY;
    for r in refs.iter() {
        cb.add(&r.c, &r.c);
    }
    let extent: [f32; 3] = std::array::from_fn(|a| cb.hi[a] - cb.lo[a]);
    // (cost, axis, triangles left of the plane); without any spread, halve along x.
    let mut best = (f64::INFINITY, 0, n / 2);
    for axis in (0..3).filter(|&a| extent[a] > 0.0) {
        let scale = BINS as f32 / extent[axis];
        let mut counts = [0usize; BINS];
        let mut boxes = [Bounds::EMPTY; BINS];
        for r in refs.iter() {
            let b = (((r.c[axis] - cb.lo[axis]) * scale) as usize).min(BINS - 1);
            counts[b] += 1;
            boxes[b].add(&r.lo, &r.hi);
        }
        let blocks = |c: usize| c.div_ceil(LANES) as f64;
        let mut right_cost = [0.0; BINS];
        let mut right_count = [0usize; BINS];
        let (mut acc, mut cnt) = (Bounds::EMPTY, 0);
        for i in (1..BINS).rev() {
            acc.add(&boxes[i].lo, &boxes[i].hi);
            cnt += counts[i];
            right_cost[i] = acc.half_area() * blocks(cnt);
            right_count[i] = cnt;
        }
        let (mut acc, mut cnt) = (Bounds::EMPTY, 0);
        for i in 0..BINS - 1 {
            acc.add(&boxes[i].lo, &boxes[i].hi);
            cnt += counts[i];
            if cnt == 0 || right_count[i + 1] == 0 {
                continue;
            }
            let cost = acc.half_area() * blocks(cnt) + right_cost[i + 1];
            if cost < best.0 {
                best = (cost, axis, cnt);
            }
        }
    }
    let (_, axis, left) = best;
    // Round to whole blocks, keeping at least one triangle on the right.
    let k = ((left + LANES / 2) / LANES * LANES).clamp(LANES, (n - 1) / LANES * LANES);
    refs.select_nth_unstable_by(k, |a, b| {
        a.c[axis].total_cmp(&b.c[axis]).then(a.index.cmp(&b.index))
    });
    k
}
