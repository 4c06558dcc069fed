//! The acceleration structure of one mesh: an 8-wide BVH whose leaves are runs of up to
//! six blocks of four triangles stored in leaf order, and the 4-lane watertight
//! ray/triangle test over a block.
//!
//! The generic binary tree of [`crate::trace::accel::bvh`] serves the scene's few hundred objects; a
//! mesh of a million triangles needs a layout made for it (the design of Embree's BVH8
//! with `Triangle4` leaves: Wald, Woop et al., "Embree: a kernel framework for efficient
//! CPU ray tracing", 2014):
//!
//! - **Nodes** hold eight children's boxes as structure-of-arrays `f32` (for each half of
//!   four children, one glam `Vec4` per axis and bound), so one step reads 224 contiguous
//!   bytes and tests eight boxes, four at a time (a `Vec4` is one SSE2 register on
//!   baseline x86-64: no `unsafe` here, no target flags; each half's "entered" flags come
//!   out of one `movmskps`, and so does the triangle test's "any lane inside?"). Eight
//!   children rather than four halve the depth, and so the chain of dependent node loads
//!   a ray waits on.
//! - **Leaves** are runs of one to six `Block`s: four triangles' corners copied in `f32`,
//!   lane by lane, with their original indices. A leaf test reads contiguous blocks, with
//!   no index buffer in between. A node's part of up to 24 triangles is a leaf rather than
//!   a node of a few small leaves: one dependent load less, and testing a block a ray
//!   passes by (most stop after the edge functions) costs less than a node.
//! - **Geometry frame**: corners are stored relative to the mesh's centre `c`
//!   ([`Mesh`](crate::primitives::mesh::Mesh) keeps it), so `f32` keeps the precision of the mesh's size wherever the mesh
//!   stands (a mesh moved 10⁵ from the origin loses nothing). The mesh's own positions are
//!   these same numbers (`c + local`), so the `f32` triangles are exactly the mesh.
//!
//! **Build.** Binned SAH (16 bins on each of the three axes, Wald 2007) with the cost counted in blocks
//! (`⌈n/4⌉`, as Embree does), and every split rounded to a multiple of four triangles
//! (the chosen plane moves by at most two triangles): every leaf but the last is then a
//! full block, which keeps memory at about 40 bytes a triangle for the blocks. A node is
//! split in two, then its larger children again, until it has eight; subtrees of at least
//! `PARALLEL_MIN` triangles are built in parallel (rayon). Ties between equal
//! centroids are broken by triangle index, so the tree is the same for any number of
//! threads.
//!
//! **Slab test** (Ize, "Robust BVH Ray Traversal", JCGT 2013), in `f32` but conservative
//! for the `f64` ray: the origin is bracketed by the `f32` neighbours of its rounding, the
//! near plane uses the bracket end that makes the distance smaller and the far plane the
//! other, and exit distances are scaled by `ROBUST`. A zero direction component gives an
//! infinite inverse; an origin on the slab plane gives `0·∞ = NaN`, which the lane-wise
//! `max`/`min` (this module's, SSE's rule on every target) ignore, so that slab counts as
//! unbounded (hard case B1).
//!
//! **Triangle test** (Woop, Benthin, Wald 2013, as pbrt-v4's `Triangle::Intersect` writes
//! it; see [`crate::primitives::triangle`] for the derivation), all in `f32`. The ray origin is kept as
//! an `f32` value plus the residual its rounding left out, and each corner minus the origin
//! is the corner minus the first, minus the second: within two roundings of the exact
//! translation, so the test sees the `f64` origin (a spawned ray is not moved to the
//! nearest `f32` point, which could lie on the other side of its triangle). Transformed corners depend only on the corner and the ray,
//! so two triangles sharing an edge evaluate that edge's function from the same two
//! rounded products in opposite orders: the test is watertight. An edge function that is
//! exactly zero is recomputed in `f64`, where the product of two `f32` is exact, so its
//! sign is exact (the paper's fallback to double); only that edge, so that an edge's value
//! never depends on the triangle's other edges. A hit is accepted only when `t`
//! exceeds pbrt-v4's bound on its own rounding error (`t > δt`, each γ two steps larger for
//! the second rounding of the translation and the `f64`-to-`f32` shear constants), so a ray spawned from a triangle never
//! re-hits it (hard case T2).
//!
//! **Traversal**: nearest child first; a child entered beyond the best hit so far (plus a
//! margin, `traverse::prune_limit`, that keeps equal-distance ties) is skipped; among equal `t` the
//! lowest original index wins. Shadow rays stop at the first blocker. A ray's preparation
//! is split in three, each part made only when needed: the `f64` ray (`WideRay`) and
//! one `f64` test against the mesh's box (most camera rays miss it, and stop there); the
//! `f32` slab constants before the root; the triangle test's shear and origin split
//! (`Woop`) when the first leaf is reached (most rays that enter the box still miss
//! the mesh after a few nodes).
//!
//! **Packets** (`MeshBvh::closest_packet`): coherent rays (a camera's rays through a tile
//! of pixels) are first taken down the tree together, as intervals of origins and
//! inverse directions (interval arithmetic on the slab test, in `f64`, with a margin
//! `FRUSTUM_MARGIN` wider than the single-ray test's own widening, so the packet
//! enters every box one of its rays would). A subtree the packet cannot enter is skipped
//! for all its rays at once; a packet that enters nothing is a miss for every ray,
//! without preparing any of them; otherwise the (at most eight) subtrees it enters form
//! the node each ray's own traversal starts from. The results are those of
//! `MeshBvh::closest`, ray by ray (test B1, packets).

use crate::ray::Ray;
use glam::{DVec3, Vec4};

mod build;
mod packet;
mod traverse;

pub(crate) use traverse::brute_force;

/// Triangles per block.
pub(crate) const LANES: usize = 4;

/// Children per node: eight, as Embree's BVH8, so that a ray reaches a leaf through
/// fewer nodes than in a 4-wide tree: fewer dependent loads to wait for and fewer turns
/// of the loop. A node's eight boxes are tested in two four-lane halves.
pub(crate) const WIDTH: usize = 8;

/// Subtrees with at least this many triangles are built in parallel.
pub(crate) const PARALLEL_MIN: usize = 4096;

/// Bins per axis in the SAH build.
const BINS: usize = 16;

/// A child slot with nothing in it.
const EMPTY: u32 = u32::MAX;

/// The index in a block's lane that holds no triangle (its corners are zero, so it is
/// never hit; a lane keeps a plain `u32` so that a block stays four words of ids).
const EMPTY_LANE: u32 = u32::MAX;

/// The bit that marks a child as a leaf (bits 28–30 are its number of blocks less one,
/// the rest its first block).
const LEAF: u32 = 1 << 31;

/// Where a leaf's block count (less one) starts.
const COUNT_SHIFT: u32 = 28;

/// The first block of a leaf (2²⁸ blocks: a billion triangles, far beyond what fits in
/// memory at 69 bytes a triangle).
const BLOCK: u32 = (1 << COUNT_SHIFT) - 1;

/// Blocks in a leaf at most: a node's part of up to this many blocks of triangles is a
/// leaf of consecutive blocks rather than a node of a few leaves. Measured against two,
/// four and eight (bench `bvh`, `rta1/benches/results.md`): fewer nodes visited, faster
/// than four on the height field and on random rays and no slower on the bunny's primary
/// rays, and 69 bytes a triangle instead of 74 with two.
const LEAF_BLOCKS: usize = 6;

/// A miss, in the lane arrays of distances.
const MISS: f32 = f32::INFINITY;

/// Ize's factor on exit distances: `1 + 2γ` with room for the rounding of the inverse
/// direction from `f64` to `f32` and of the product itself (`1 + 16·2⁻²⁴`).
pub(crate) const ROBUST: f32 = 1.0 + 8.0 * f32::EPSILON;

/// pbrt's `γn = n·ε/(1 − n·ε)` for `f32` (ε = 2⁻²⁴), rounded up.
const fn gamma(n: u32) -> f32 {
    let e = n as f64 * (f32::EPSILON as f64 * 0.5);
    (e / (1.0 - e) * (1.0 + 1e-6)) as f32
}

/// A node: eight children's boxes (structure of arrays, in two halves of four lanes) and
/// the children: an inner node's index, [`LEAF`]` | block` (with a count for several
/// blocks), or [`EMPTY`] (whose box is empty and never entered). `half[h][0]` holds the
/// lower corners of children `4h … 4h + 3`, `half[h][1]` the upper ones (224 bytes).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
struct Node {
    half: [[[Vec4; 3]; 2]; 2],
    child: [u32; WIDTH],
}

impl Node {
    const EMPTY: Node =
        Node { half: [[[Vec4::INFINITY; 3], [Vec4::NEG_INFINITY; 3]]; 2], child: [EMPTY; WIDTH] };

    fn set(&mut self, lane: usize, b: &Bounds, child: u32) {
        let (h, l) = (lane / LANES, lane % LANES);
        for a in 0..3 {
            self.half[h][0][a][l] = b.lo[a];
            self.half[h][1][a][l] = b.hi[a];
        }
        self.child[lane] = child;
    }

    /// The box of child `lane`.
    fn bounds(&self, lane: usize) -> Bounds {
        let (h, l) = (lane / LANES, lane % LANES);
        Bounds {
            lo: [0, 1, 2].map(|a| self.half[h][0][a][l]),
            hi: [0, 1, 2].map(|a| self.half[h][1][a][l]),
        }
    }

    /// The box of all the children.
    fn union(&self) -> Bounds {
        (0..WIDTH).fold(Bounds::EMPTY, |mut u, l| {
            let c = self.bounds(l);
            u.add(&c.lo, &c.hi);
            u
        })
    }
}

/// Four triangles, corner by corner, axis by axis, lane by lane, in the mesh's local `f32`
/// frame, with their original indices ([`EMPTY_LANE`] and zero corners for an empty lane: a
/// zero-area triangle is never hit).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(16))]
pub(crate) struct Block {
    v: [[Vec4; 3]; 3],
    id: [u32; LANES],
}

impl Block {
    /// The block of triangles `ids` (at most four) of a mesh with local corner positions
    /// `local` and index buffer `triangles`.
    pub(crate) fn new(
        ids: impl IntoIterator<Item = u32>,
        local: &[[f32; 3]],
        triangles: &[[u32; 3]],
    ) -> Block {
        let mut b = Block { v: [[Vec4::ZERO; 3]; 3], id: [EMPTY_LANE; LANES] };
        for (l, i) in ids.into_iter().take(LANES).enumerate() {
            b.id[l] = i;
            for (k, &vi) in triangles[i as usize].iter().enumerate() {
                for (a, &x) in local[vi as usize].iter().enumerate() {
                    b.v[k][a][l] = x;
                }
            }
        }
        b
    }
}

/// A ray in one mesh's frame, in `f64`: the box test of `WideRay::may_enter` uses it as
/// it is; the slab constants of the node test and the triangle test's preparation
/// ([`WideRay::woop`]) are made from it when a traversal gets that far.
#[derive(Clone, Copy, Debug)]
pub(crate) struct WideRay {
    /// Origin in the mesh frame, direction and inverse direction, in `f64`.
    o: [f64; 3],
    d: [f64; 3],
    inv64: [f64; 3],
}

/// The slab-test constants of a ray ([`WideRay::slabs`]), made once the ray is known to
/// reach the mesh's box.
#[derive(Clone, Copy, Debug)]
struct Slabs {
    /// Per axis, the end of the origin's `f32` bracket used against the near plane, in
    /// every lane.
    near_o: [Vec4; 3],
    /// Per axis, the end used against the far plane.
    far_o: [Vec4; 3],
    /// Inverse direction.
    inv: [Vec4; 3],
    /// Inverse direction times [`ROBUST`] (for exit distances; the two roundings this
    /// adds are within the factor's margin).
    inv_far: [Vec4; 3],
    /// Per axis, which bound is the near plane: 1 (the upper) for a negative direction.
    near: [usize; 3],
}

/// A ray prepared for the triangle test: the Woop shear and the origin split in two
/// `f32` parts, in the mesh's frame.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Woop {
    /// Origin in the mesh frame rounded to `f32`, permuted to `kx, ky, kz` …
    o: [Vec4; 3],
    /// … and what that rounding left out (`origin = o + r`, to `f64` precision).
    r: [Vec4; 3],
    /// Axis permutation: `kz` is the direction's largest component.
    k: [usize; 3],
    /// Shear `Sx = −dx/dz`, `Sy = −dy/dz`, `Sz = 1/dz`.
    s: [Vec4; 3],
}

/// The relative widening of `WideRay::may_enter`'s box and exit distance: far above
/// the `f32` node test's own rounding (a few `2⁻²⁴`) and widening ([`ROBUST`] and the
/// origin's bracket), so the `f64` test is the looser one.
pub(crate) const REACH_MARGIN: f64 = 1.0 / 65536.0;

/// The least widening of `WideRay::may_enter`'s box: eight times the smallest normal
/// `f32`, above every `f32` step near zero.
pub(crate) const REACH_FLOOR: f64 = 8.0 * f32::MIN_POSITIVE as f64;

/// The 8-wide BVH of a mesh and its triangle blocks.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct MeshBvh {
    nodes: Vec<Node>,
    blocks: Vec<Block>,
    root: u32,
    /// The box of every triangle, in `f64` (lower, upper), for `WideRay::may_enter`.
    reach: [[f64; 3]; 2],
}

impl Default for MeshBvh {
    /// The tree of no triangles.
    fn default() -> MeshBvh {
        MeshBvh { nodes: Vec::new(), blocks: Vec::new(), root: EMPTY, reach: [[0.0; 3]; 2] }
    }
}

/// One triangle during the build: its box and centroid in the local frame.
#[derive(Clone, Copy)]
struct Ref {
    lo: [f32; 3],
    hi: [f32; 3],
    c: [f32; 3],
    index: u32,
}

/// A box in the local `f32` frame.
#[derive(Clone, Copy)]
struct Bounds {
    lo: [f32; 3],
    hi: [f32; 3],
}

impl Bounds {
    const EMPTY: Bounds = Bounds { lo: [f32::INFINITY; 3], hi: [f32::NEG_INFINITY; 3] };

    fn add(&mut self, lo: &[f32; 3], hi: &[f32; 3]) {
        for a in 0..3 {
            self.lo[a] = self.lo[a].min(lo[a]);
            self.hi[a] = self.hi[a].max(hi[a]);
        }
    }

    fn of(refs: &[Ref]) -> Bounds {
        let mut b = Bounds::EMPTY;
        for r in refs {
            b.add(&r.lo, &r.hi);
        }
        b
    }

    /// Half the surface area (in f64: the SAH sums many of them); 0 when empty.
    fn half_area(&self) -> f64 {
        let d: [f64; 3] = std::array::from_fn(|a| f64::from(self.hi[a]) - f64::from(self.lo[a]));
        if d.iter().any(|&x| x < 0.0) {
            0.0
        } else {
            d[0] * d[1] + d[1] * d[2] + d[2] * d[0]
        }
    }
}

impl MeshBvh {
    /// Bytes held by the nodes and blocks.
    pub(crate) fn bytes(&self) -> usize {
        self.nodes.capacity() * std::mem::size_of::<Node>()
            + self.blocks.capacity() * std::mem::size_of::<Block>()
    }
}

/// Where the rays of a packet start their traversal (one per packet, on the stack).
#[allow(clippy::large_enum_variant)]
enum Start {
    /// No ray of the packet can hit the mesh.
    Miss,
    /// At the root, as single rays do.
    Root,
    /// At the children of this node (made of the subtrees the packet enters).
    Node(Node),
}

/// A packet of rays as intervals, for a box test that holds for all of them at once
/// (interval arithmetic on the slab test: Wald, Boulos, Shirley, "Ray tracing deformable
/// scenes using dynamic bounding volume hierarchies", 2007). Each axis is mirrored so
/// that the packet's directions are positive; an axis on which the directions' signs
/// differ, or one is zero, is left out (the test is then looser, never wrong).
struct Frustum {
    /// +1 or −1 per axis: the mirroring.
    sign: [f64; 3],
    /// Whether the axis takes part.
    bounded: [bool; 3],
    /// The mirrored origins' lowest and highest coordinates.
    o_lo: [f64; 3],
    o_hi: [f64; 3],
    /// The mirrored inverse directions' lowest and highest (positive).
    inv_lo: [f64; 3],
    inv_hi: [f64; 3],
}

/// The frustum test's relative margin: far above the rounding of the `f64` test, and
/// above the `f32` single-ray test's own widening ([`ROBUST`] and the origin's bracket),
/// so that every box a ray of the packet would enter alone, the packet enters.
pub(crate) const FRUSTUM_MARGIN: f64 = 1e-5;

#[cfg(test)]
mod tests {
    use super::traverse::{max, min};
    use super::*;

    fn grid(n: u32) -> (Vec<[f32; 3]>, Vec<[u32; 3]>) {
        let mut v = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                v.push([i as f32, j as f32, ((i * 7 + j * 3) % 5) as f32 * 0.1]);
            }
        }
        (v, crate::primitives::mesh::grid_triangles(n))
    }

    #[test]
    fn every_triangle_is_in_exactly_one_block_and_blocks_are_full() {
        let (v, f) = grid(90);
        let w = MeshBvh::build(&v, &f);
        let mut ids: Vec<u32> =
            w.blocks.iter().flat_map(|b| b.id).filter(|&i| i != EMPTY_LANE).collect();
        ids.sort_unstable();
        assert_eq!(ids, (0..f.len() as u32).collect::<Vec<_>>());
        assert_eq!(w.blocks.len(), f.len().div_ceil(LANES));
        // The pretest's box is the box of every corner.
        let corner = |pick: fn(f32, f32) -> f32, a: usize| {
            f64::from(v.iter().map(|p| p[a]).reduce(pick).unwrap_or(0.0))
        };
        assert_eq!(
            w.reach,
            [[0, 1, 2].map(|a| corner(f32::min, a)), [0, 1, 2].map(|a| corner(f32::max, a))]
        );
        // The leaves' runs of blocks cover every block once, none longer than LEAF_BLOCKS.
        let mut runs: Vec<(usize, usize)> = w
            .nodes
            .iter()
            .flat_map(|n| n.child)
            .filter(|&c| c != EMPTY && c & LEAF != 0)
            .map(|c| {
                let first = (c & BLOCK) as usize;
                (first, w.leaf(c).len())
            })
            .collect();
        runs.sort_unstable();
        assert!(runs.iter().all(|r| (1..=LEAF_BLOCKS).contains(&r.1)));
        assert!(runs.windows(2).all(|p| p[0].0 + p[0].1 == p[1].0) && runs[0].0 == 0);
        assert_eq!(runs.last().map(|r| r.0 + r.1), Some(w.blocks.len()));
    }

    #[test]
    fn the_tree_is_the_same_on_one_thread_and_on_many() {
        let (v, f) = grid(120);
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .map(|p| p.install(|| MeshBvh::build(&v, &f)));
        let many = rayon::ThreadPoolBuilder::new()
            .num_threads(4)
            .build()
            .map(|p| p.install(|| MeshBvh::build(&v, &f)));
        assert!(one.is_ok() && one.ok() == many.ok());
    }

    #[test]
    fn the_box_pretest_never_turns_away_a_ray_the_root_would_take() {
        // Rays aimed at points on and near the mesh box's faces, edges and corners, from
        // near and far (up to 10⁶ box sizes), some along the axes or with directions far
        // below f32 range on one axis, some starting 10⁻³⁰⁰ off the lowest face: every ray
        // the root node's f32 test lets in must pass the f64 pretest.
        let (v, f) = grid(40);
        // The bumpy grid, and the same grid flat at z = 0 (a box of zero height there).
        let flat: Vec<[f32; 3]> = v.iter().map(|p| [p[0], p[1], 0.0]).collect();
        let (mut entered, mut turned_away) = (0, 0);
        for (k, w) in
            (0..200_000).zip([MeshBvh::build(&v, &f), MeshBvh::build(&flat, &f)].iter().cycle())
        {
            let root = &w.nodes[w.root as usize];
            let [lo, hi] = w.reach;
            let mut rng = crate::sampling::Rng::for_pixel(5, k);
            // A target on the box surface: each coordinate at a bound or inside, nudged by
            // a few f32 ulps either way.
            let target: [f64; 3] = std::array::from_fn(|a| {
                let x = match (rng.next_f64() * 3.0) as u32 {
                    0 => lo[a],
                    1 => hi[a],
                    _ => lo[a] + (hi[a] - lo[a]) * rng.next_f64(),
                };
                x + (rng.next_f64() - 0.5) * 8.0 * f64::from(f32::EPSILON) * (1.0 + x.abs())
            });
            let dist = 10f64.powf(rng.next_f64() * 8.0 - 2.0) * (hi[0] - lo[0]);
            let mut d =
                DVec3::new(rng.next_f64() - 0.5, rng.next_f64() - 0.5, rng.next_f64() - 0.5)
                    .normalize();
            match k % 5 {
                0 => d = DVec3::new(0.0, 0.0, d.z.signum()),
                1 => d.x = 1e-35 * d.x.signum(),
                _ => {}
            }
            let d = d.normalize();
            let mut o = DVec3::from_array(target) - dist * d;
            if k % 7 == 3 {
                // An origin closer to a face than f32 can tell (a denormal bracket).
                o = DVec3::from_array(target);
                o.z = lo[2] + if rng.next_f64() < 0.5 { 1e-300 } else { -1e-300 };
            }
            let Some(r) = WideRay::new(&Ray { origin: o, dir: d }, DVec3::ZERO) else { continue };
            let root_takes = r.slabs().enter(root, f32::MAX).1 != 0;
            entered += usize::from(root_takes);
            turned_away += usize::from(root_takes && !r.may_enter(&w.reach));
        }
        assert!(
            entered > 50_000 && turned_away == 0,
            "{turned_away} of {entered} rays the root takes are turned away"
        );
    }

    #[test]
    fn lane_min_and_max_give_the_second_operand_for_a_nan_first() {
        let (nan, b) =
            (Vec4::new(f32::NAN, 1.0, f32::NAN, -0.0), Vec4::new(2.0, 3.0, f32::INFINITY, 0.0));
        assert_eq!(min(nan, b).to_array(), [2.0, 1.0, f32::INFINITY, 0.0]);
        assert_eq!(max(nan, b).to_array(), [2.0, 3.0, f32::INFINITY, 0.0]);
        // Equal operands (here −0 and +0) give the second, as `a < b ? a : b` says.
        assert!(
            min(nan, b).to_array()[3].is_sign_positive()
                && max(nan, b).to_array()[3].is_sign_positive()
        );
    }

    #[test]
    fn a_ray_in_the_plane_of_a_flat_box_still_enters_it() {
        let mut n = Node::EMPTY;
        n.set(0, &Bounds { lo: [0.0, 0.0, 0.0], hi: [1.0, 1.0, 0.0] }, LEAF);
        let enter = |o: DVec3| {
            WideRay::new(&Ray::new(o, DVec3::X), DVec3::ZERO)
                .map(|r| r.slabs().enter(&n, f32::MAX).0[0])
        };
        // The origin is bracketed by its f32 neighbours: the entry is at most one ULP early.
        let near_one =
            |t: Option<f32>| t.is_some_and(|t| (1.0 - 2.0 * f32::EPSILON..=1.0).contains(&t));
        assert!(near_one(enter(DVec3::new(-1.0, 0.5, 0.0))));
        assert!(near_one(enter(DVec3::new(-1.0, 0.0, 0.0))));
        assert_eq!(enter(DVec3::new(-1.0, 0.5, 1e-30)), Some(MISS));
    }
}
