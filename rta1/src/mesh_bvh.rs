//! The acceleration structure of one mesh: an 8-wide BVH whose leaves are runs of up to
//! six blocks of four triangles stored in leaf order, and the 4-lane watertight
//! ray/triangle test over a block.
//!
//! The generic binary tree of [`crate::bvh`] serves the scene's few hundred objects; a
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
//! - **Leaves** are runs of one to six [`Block`]s: four triangles' corners copied in `f32`,
//!   lane by lane, with their original indices. A leaf test reads contiguous blocks, with
//!   no index buffer in between. A node's part of up to 24 triangles is a leaf rather than
//!   a node of a few small leaves: one dependent load less, and testing a block a ray
//!   passes by (most stop after the edge functions) costs less than a node.
//! - **Geometry frame**: corners are stored relative to the mesh's centre `c`
//!   ([`Mesh`](crate::mesh::Mesh) keeps it), so `f32` keeps the precision of the mesh's size wherever the mesh
//!   stands (a mesh moved 10⁵ from the origin loses nothing). The mesh's own positions are
//!   these same numbers (`c + local`), so the `f32` triangles are exactly the mesh.
//!
//! **Build.** Binned SAH (16 bins on each of the three axes, Wald 2007) with the cost counted in blocks
//! (`⌈n/4⌉`, as Embree does), and every split rounded to a multiple of four triangles
//! (the chosen plane moves by at most two triangles): every leaf but the last is then a
//! full block, which keeps memory at about 40 bytes a triangle for the blocks. A node is
//! split in two, then its larger children again, until it has eight; subtrees of at least
//! [`PARALLEL_MIN`] triangles are built in parallel (rayon). Ties between equal
//! centroids are broken by triangle index, so the tree is the same for any number of
//! threads.
//!
//! **Slab test** (Ize, "Robust BVH Ray Traversal", JCGT 2013), in `f32` but conservative
//! for the `f64` ray: the origin is bracketed by the `f32` neighbours of its rounding, the
//! near plane uses the bracket end that makes the distance smaller and the far plane the
//! other, and exit distances are scaled by [`ROBUST`]. A zero direction component gives an
//! infinite inverse; an origin on the slab plane gives `0·∞ = NaN`, which the lane-wise
//! `max`/`min` (this module's, SSE's rule on every target) ignore, so that slab counts as
//! unbounded (hard case B1).
//!
//! **Triangle test** (Woop, Benthin, Wald 2013, as pbrt-v4's `Triangle::Intersect` writes
//! it; see [`crate::triangle`] for the derivation), all in `f32`. The ray origin is kept as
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
//! margin, [`prune_limit`], that keeps equal-distance ties) is skipped; among equal `t` the
//! lowest original index wins. Shadow rays stop at the first blocker. A ray's preparation
//! is split in three, each part made only when needed: the `f64` ray ([`WideRay`]) and
//! one `f64` test against the mesh's box (most camera rays miss it, and stop there); the
//! `f32` slab constants before the root; the triangle test's shear and origin split
//! ([`Woop`]) when the first leaf is reached (most rays that enter the box still miss
//! the mesh after a few nodes).
//!
//! **Packets** ([`Wide::closest_packet`]): coherent rays (a camera's rays through a tile
//! of pixels) are first taken down the tree together, as intervals of origins and
//! inverse directions (interval arithmetic on the slab test, in `f64`, with a margin
//! [`FRUSTUM_MARGIN`] wider than the single-ray test's own widening, so the packet
//! enters every box one of its rays would). A subtree the packet cannot enter is skipped
//! for all its rays at once; a packet that enters nothing is a miss for every ray,
//! without preparing any of them; otherwise the (at most eight) subtrees it enters form
//! the node each ray's own traversal starts from. The results are those of
//! [`Wide::closest`], ray by ray (test B1, packets).

use crate::ray::Ray;
use glam::{DVec3, Vec4};
use rayon::prelude::*;

/// Triangles per block.
pub const LANES: usize = 4;

/// Children per node: eight, as Embree's BVH8, so that a ray reaches a leaf through
/// fewer nodes than in a 4-wide tree: fewer dependent loads to wait for and fewer turns
/// of the loop. A node's eight boxes are tested in two four-lane halves.
pub const WIDTH: usize = 8;

/// Subtrees with at least this many triangles are built in parallel.
pub const PARALLEL_MIN: usize = 4096;

/// Bins per axis in the SAH build.
const BINS: usize = 16;

/// A child slot with nothing in it.
const EMPTY: u32 = u32::MAX;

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
pub const ROBUST: f32 = 1.0 + 8.0 * f32::EPSILON;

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
/// frame, with their original indices (`u32::MAX` and zero corners for an empty lane: a
/// zero-area triangle is never hit).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(16))]
pub struct Block {
    v: [[Vec4; 3]; 3],
    id: [u32; LANES],
}

impl Block {
    /// The block of triangles `ids` (at most four) of a mesh with local corner positions
    /// `local` and index buffer `triangles`.
    pub fn new(
        ids: impl IntoIterator<Item = u32>,
        local: &[[f32; 3]],
        triangles: &[[u32; 3]],
    ) -> Block {
        let mut b = Block { v: [[Vec4::ZERO; 3]; 3], id: [u32::MAX; LANES] };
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
pub struct WideRay {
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
pub struct Woop {
    /// Origin in the mesh frame rounded to `f32`, permuted to `kx, ky, kz` …
    o: [Vec4; 3],
    /// … and what that rounding left out (`origin = o + r`, to `f64` precision).
    r: [Vec4; 3],
    /// Axis permutation: `kz` is the direction's largest component.
    k: [usize; 3],
    /// Shear `Sx = −dx/dz`, `Sy = −dy/dz`, `Sz = 1/dz`.
    s: [Vec4; 3],
}

impl WideRay {
    /// `ray` in the frame centred at `centre`; `None` for a ray that is not
    /// [valid](Ray::is_valid) or whose origin is beyond `f32` range in that frame (the sum
    /// of its coordinates' magnitudes at least `f32::MAX / 4`): such a ray is a miss.
    #[inline(always)]
    pub fn new(ray: &Ray, centre: DVec3) -> Option<WideRay> {
        // `origin − centre` is rounded in f64 (2⁻⁵³ relative, far inside every f32 margin).
        let o = (ray.origin - centre).to_array();
        let d = ray.dir.to_array();
        // One test for every ray that cannot be traced (sums propagate NaN and ∞): a
        // non-finite coordinate, a zero direction, an origin beyond f32 range.
        let (so, sd) = (o[0].abs() + o[1].abs() + o[2].abs(), d[0].abs() + d[1].abs() + d[2].abs());
        if !(so < f64::from(f32::MAX) / 4.0 && sd > 0.0 && sd < f64::INFINITY) {
            return None;
        }
        Some(WideRay { o, d, inv64: [1.0 / d[0], 1.0 / d[1], 1.0 / d[2]] })
    }

    /// The box half of the ray's preparation.
    #[inline(always)]
    fn slabs(&self) -> Slabs {
        let (o, inv) = (self.o, self.inv64.map(|i| i as f32));
        let near = [0, 1, 2].map(|a| usize::from(inv[a].is_sign_negative()));
        // The f32 neighbours of the rounded origin bracket the exact one.
        let o4 = [o[0] as f32, o[1] as f32, o[2] as f32, 0.0];
        let (lo, hi) = (lanes(|l| -next_up(-o4[l])), lanes(|l| next_up(o4[l])));
        let near_o = [0, 1, 2].map(|a| if near[a] == 1 { lo[a] } else { hi[a] });
        let far_o = [0, 1, 2].map(|a| if near[a] == 1 { hi[a] } else { lo[a] });
        Slabs {
            near_o: near_o.map(Vec4::splat),
            far_o: far_o.map(Vec4::splat),
            inv: inv.map(Vec4::splat),
            inv_far: inv.map(|i| Vec4::splat(i * ROBUST)),
            near,
        }
    }

    /// The triangle-test half of the ray's preparation.
    #[inline]
    pub fn woop(&self) -> Woop {
        let (o, d) = (self.o, self.d);
        let ad = [d[0].abs(), d[1].abs(), d[2].abs()];
        let kz = if ad[0] > ad[1] && ad[0] > ad[2] {
            0
        } else if ad[1] > ad[2] {
            1
        } else {
            2
        };
        let k = [[1, 2, 0], [2, 0, 1], [0, 1, 2]][kz];
        let [kx, ky, kz] = k;
        let o32 = [o[kx] as f32, o[ky] as f32, o[kz] as f32];
        let inv_z = 1.0 / d[kz];
        Woop {
            o: o32.map(Vec4::splat),
            r: [0, 1, 2].map(|i| Vec4::splat((o[k[i]] - f64::from(o32[i])) as f32)),
            k,
            s: [(-d[kx] * inv_z) as f32, (-d[ky] * inv_z) as f32, inv_z as f32].map(Vec4::splat),
        }
    }

    /// Whether the ray may enter `reach` (the tree's box, in `f64`): one slab test, wider
    /// than the `f32` node test by [`REACH_MARGIN`] in space and in distance, so that it
    /// never turns away a ray the root node would take. A camera ray that misses the
    /// mesh's box (most of them) then costs one box, not a node of eight.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // the axis indexes four arrays
    fn may_enter(&self, reach: &[[f64; 3]; 2]) -> bool {
        let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
        for a in 0..3 {
            // A direction too small for an `f32` inverse is left to the node test (which
            // counts its NaN slabs as unbounded); the others give finite distances.
            if !(self.d[a].abs() >= 1e-30) {
                continue;
            }
            // Relative to the coordinates, and never below the f32 grain near zero (the
            // node test brackets an origin there by a denormal step).
            let m = (reach[0][a].abs() + reach[1][a].abs() + self.o[a].abs()) * REACH_MARGIN
                + REACH_FLOOR;
            let (lo, hi) = (
                (reach[0][a] - m - self.o[a]) * self.inv64[a],
                (reach[1][a] + m - self.o[a]) * self.inv64[a],
            );
            let (near, far) = if self.inv64[a] < 0.0 { (hi, lo) } else { (lo, hi) };
            t0 = t0.max(near);
            t1 = t1.min(far);
        }
        t0 <= t1 + t1.abs() * REACH_MARGIN
    }
}

impl Slabs {
    /// Entry distances into the eight boxes of `n` if entered within `[0, limit]`, else
    /// [`MISS`], and the bit mask of the children entered.
    #[inline(always)]
    fn enter(&self, n: &Node, limit: f32) -> ([f32; WIDTH], u32) {
        let (a, ma) = self.enter4(&n.half[0], limit);
        let (b, mb) = self.enter4(&n.half[1], limit);
        let (a, b) = (a.to_array(), b.to_array());
        ([a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3]], ma | mb << 4)
    }

    /// [`Slabs::enter`] for one half of a node, in one `Vec4` (one SSE register).
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // the axis indexes five arrays
    fn enter4(&self, half: &[[Vec4; 3]; 2], limit: f32) -> (Vec4, u32) {
        let (mut t0, mut t1) = (Vec4::ZERO, Vec4::splat(limit));
        for a in 0..3 {
            let k = self.near[a] & 1;
            let (near, far) = (half[k][a], half[k ^ 1][a]);
            t0 = max((near - self.near_o[a]) * self.inv[a], t0);
            t1 = min((far - self.far_o[a]) * self.inv_far[a], t1);
        }
        let inside = t0.cmple(t1);
        (Vec4::select(inside, t0, Vec4::splat(MISS)), inside.bitmask())
    }
}

impl Woop {
    /// The watertight test against the four triangles of `b`: per lane the hit distance
    /// with `δt < t ≤ t_max`, or `+∞` for a miss, and the bit mask of the lanes hit.
    #[inline(always)]
    pub fn hit(&self, b: &Block, t_max: f32) -> (Vec4, u32) {
        let (ax, ay, az) = self.transform(&b.v[0]);
        let (bx, by, bz) = self.transform(&b.v[1]);
        let (cx, cy, cz) = self.transform(&b.v[2]);
        let mut e0 = bx * cy - by * cx;
        let mut e1 = cx * ay - cy * ax;
        let mut e2 = ax * by - ay * bx;
        // Inside: no edge function of either sign against the others. Most blocks a ray
        // reaches have no triangle it passes through; they stop here. (A zero counts as
        // both signs, so fixing zeros below can only move a lane out, never in.)
        let inside_of = |e0: Vec4, e1: Vec4, e2: Vec4| {
            min(min(e0, e1), e2).cmpge(Vec4::ZERO) | max(max(e0, e1), e2).cmple(Vec4::ZERO)
        };
        let mut inside = inside_of(e0, e1, e2);
        if !inside.any() {
            return (Vec4::splat(MISS), 0);
        }
        if (e0.cmpeq(Vec4::ZERO) | e1.cmpeq(Vec4::ZERO) | e2.cmpeq(Vec4::ZERO)).any() {
            // Only the zero ones: an edge's value must depend on that edge alone, so that
            // its two triangles see exact negations of each other.
            let exact = |e: Vec4, a: Vec4, b: Vec4, c: Vec4, d: Vec4| {
                let (e, a, b, c, d) =
                    (e.to_array(), a.to_array(), b.to_array(), c.to_array(), d.to_array());
                Vec4::from_array(lanes(|l| {
                    if e[l] == 0.0 {
                        exact_edge(a[l], b[l], c[l], d[l])
                    } else {
                        e[l]
                    }
                }))
            };
            e0 = exact(e0, bx, cy, by, cx);
            e1 = exact(e1, cx, ay, cy, ax);
            e2 = exact(e2, ax, by, ay, bx);
            inside = inside_of(e0, e1, e2);
        }
        let sz = self.s[2];
        let (az, bz, cz) = (sz * az, sz * bz, sz * cz);
        let det = e0 + e1 + e2;
        let inv = Vec4::ONE / det;
        let t = (e0 * az + e1 * bz + e2 * cz) * inv;
        // pbrt-v4's bound on the rounding error of t.
        let max_zt = max(max(az.abs(), bz.abs()), cz.abs());
        let max_xt = max(max(ax.abs(), bx.abs()), cx.abs());
        let max_yt = max(max(ay.abs(), by.abs()), cy.abs());
        let max_e = max(max(e0.abs(), e1.abs()), e2.abs());
        let delta_z = gamma(5) * max_zt;
        let delta_x = gamma(7) * (max_xt + max_zt);
        let delta_y = gamma(7) * (max_yt + max_zt);
        let delta_e = 2.0 * (gamma(3) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
        let delta_t =
            3.0 * (gamma(4) * max_e * max_zt + delta_e * max_zt + delta_z * max_e) * inv.abs();
        let hit = inside & det.cmpne(Vec4::ZERO) & t.cmpgt(delta_t) & t.cmple(Vec4::splat(t_max));
        (Vec4::select(hit, t, Vec4::splat(MISS)), hit.bitmask())
    }

    /// A block corner translated to the ray origin, permuted and sheared. The origin is
    /// `o + r` (`o` in `f32`, `r` what its rounding left out): subtracting `o`, then `r`,
    /// gives the translated corner within two roundings of the exact one, so a spawned ray
    /// starts where the `f64` origin says, not where `f32` would put it.
    #[inline(always)]
    fn transform(&self, c: &[Vec4; 3]) -> (Vec4, Vec4, Vec4) {
        let [sx, sy, _] = self.s;
        let [ox, oy, oz] = self.o;
        let [rx, ry, rz] = self.r;
        // The permutation written out (the same branch for every block of a ray).
        let (cx, cy, cz) = match self.k[2] {
            0 => (&c[1], &c[2], &c[0]),
            1 => (&c[2], &c[0], &c[1]),
            _ => (&c[0], &c[1], &c[2]),
        };
        let z = (*cz - oz) - rz;
        let x = (*cx - ox) - rx;
        let y = (*cy - oy) - ry;
        (x + sx * z, y + sy * z, z)
    }
}

/// Four lanes `f(0) … f(3)`, written out so that LLVM's straight-line vectoriser sees
/// four identical operations.
#[inline(always)]
fn lanes(f: impl Fn(usize) -> f32) -> [f32; LANES] {
    [f(0), f(1), f(2), f(3)]
}

/// The lane-wise `a < b ? a : b`, so that a NaN `a` gives `b`: a NaN slab distance
/// leaves the interval as it is. That is SSE's `minps`, which `Vec4::min` is on x86; on
/// other targets `Vec4::min` may return the NaN, so the select is written out.
#[inline(always)]
fn min(a: Vec4, b: Vec4) -> Vec4 {
    if cfg!(target_feature = "sse2") {
        a.min(b)
    } else {
        Vec4::select(a.cmplt(b), a, b)
    }
}

/// The lane-wise `a > b ? a : b` (SSE's `maxps`; see [`min`]).
#[inline(always)]
fn max(a: Vec4, b: Vec4) -> Vec4 {
    if cfg!(target_feature = "sse2") {
        a.max(b)
    } else {
        Vec4::select(a.cmpgt(b), a, b)
    }
}

/// `a·b − c·d` of `f32` values with the exact sign: the products are exact in `f64` and
/// their difference is rounded once.
#[inline]
fn exact_edge(a: f32, b: f32, c: f32, d: f32) -> f32 {
    (f64::from(a) * f64::from(b) - f64::from(c) * f64::from(d)) as f32
}

/// The next `f32` above a finite `x` (for `±0`, the smallest positive one), without the
/// branches of `f32::next_up`, which a ray's setup would pay six times.
#[inline(always)]
fn next_up(x: f32) -> f32 {
    let x = x + 0.0; // −0 becomes +0
    let b = x.to_bits();
    f32::from_bits(if x >= 0.0 { b + 1 } else { b - 1 })
}

/// The largest `f32` not above `x`.
fn f32_down(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) > x {
        f.next_down()
    } else {
        f
    }
}

/// The relative widening of `WideRay::may_enter`'s box and exit distance: far above
/// the `f32` node test's own rounding (a few `2⁻²⁴`) and widening ([`ROBUST`] and the
/// origin's bracket), so the `f64` test is the looser one.
pub const REACH_MARGIN: f64 = 1.0 / 65536.0;

/// The least widening of `WideRay::may_enter`'s box: eight times the smallest normal
/// `f32`, above every `f32` step near zero.
pub const REACH_FLOOR: f64 = 8.0 * f32::MIN_POSITIVE as f64;

/// Boxes entered up to this distance are still searched when the best hit is at `t`: the
/// entry distance is overestimated by up to γ and a triangle's `t` carries its own
/// rounding error, so a box entered a little beyond `t` may still hold a hit at `t` (a tie
/// of lower index) or before it.
#[inline(always)]
pub fn prune_limit(t: f32) -> f32 {
    (t * (1.0 + 1.0 / 4096.0)).min(f32::MAX)
}

/// The 8-wide BVH of a mesh and its triangle blocks.
#[derive(Clone, Debug, PartialEq)]
pub struct Wide {
    nodes: Vec<Node>,
    blocks: Vec<Block>,
    root: u32,
    /// The box of every triangle, in `f64` (lower, upper), for `WideRay::may_enter`.
    reach: [[f64; 3]; 2],
}

impl Default for Wide {
    /// The tree of no triangles.
    fn default() -> Wide {
        Wide { nodes: Vec::new(), blocks: Vec::new(), root: EMPTY, reach: [[0.0; 3]; 2] }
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

impl Wide {
    /// Builds the tree over `triangles` (indices into `local`, whose corners are finite).
    pub fn build(local: &[[f32; 3]], triangles: &[[u32; 3]]) -> Wide {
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
            return Wide::default();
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
        Wide { nodes, blocks, root, reach }
    }

    /// Bytes held by the nodes and blocks.
    pub fn bytes(&self) -> usize {
        self.nodes.capacity() * std::mem::size_of::<Node>()
            + self.blocks.capacity() * std::mem::size_of::<Block>()
    }

    /// Number of nodes and of blocks.
    pub fn counts(&self) -> (usize, usize) {
        (self.nodes.len(), self.blocks.len())
    }

    /// The nearest hit with `0 < t ≤ t_max`: `(t, original index)`; ties go to the lower
    /// index.
    pub fn closest(&self, ray: &WideRay, t_max: f64) -> Option<(f32, u32)> {
        if self.root == EMPTY || !ray.may_enter(&self.reach) {
            return None;
        }
        self.closest_from(ray, &ray.slabs(), t_max, self.root, None)
    }

    /// [`Wide::closest`] for each ray of a coherent packet (rays of neighbouring pixels
    /// from one camera, in the world frame; `centre` is the mesh's), written to `out` (as
    /// long as `rays`), with the same results. The packet first descends the tree as a
    /// whole (interval arithmetic, see the module doc): a subtree no ray of the packet can
    /// enter is skipped for all of them at the cost of one box test, and the subtrees left
    /// (at most eight) are where each ray's own traversal starts.
    pub fn closest_packet(
        &self,
        rays: &[Ray],
        centre: DVec3,
        t_max: f64,
        out: &mut [Option<(f32, u32)>],
    ) {
        let start = match Frustum::new(rays, centre) {
            _ if self.root == EMPTY => Start::Miss,
            Some(f) if self.root & LEAF == 0 => self.cut(&f, t_max),
            _ => Start::Root,
        };
        for (r, o) in rays.iter().zip(out.iter_mut()) {
            // Each ray is prepared only when its packet is not culled as a whole.
            *o = match (&start, WideRay::new(r, centre)) {
                (Start::Miss, _) | (_, None) => None,
                (Start::Root, Some(r)) => self.closest_from(&r, &r.slabs(), t_max, self.root, None),
                (Start::Node(n), Some(r)) => {
                    self.closest_from(&r, &r.slabs(), t_max, EMPTY, Some(n))
                }
            };
        }
    }

    /// Where a packet's rays start: the subtrees (at most eight, as the lanes of one
    /// node) that the packet's frustum enters, found by descending from the root as long
    /// as the subtrees entered still fit in eight lanes.
    fn cut(&self, f: &Frustum, t_max: f64) -> Start {
        // (box, child, expanded as far as it goes).
        let mut cands: Vec<(Bounds, u32, bool)> = Vec::with_capacity(2 * WIDTH);
        f.surviving(&self.nodes[self.root as usize], t_max, &mut cands);
        for _ in 0..8 {
            let Some(k) = cands.iter().position(|c| !c.2 && c.1 & LEAF == 0) else { break };
            let len = cands.len();
            f.surviving(&self.nodes[cands[k].1 as usize], t_max, &mut cands);
            if len - 1 + (cands.len() - len) <= WIDTH {
                cands.swap_remove(k);
            } else {
                cands.truncate(len);
                cands[k].2 = true;
            }
        }
        if cands.is_empty() {
            return Start::Miss;
        }
        let mut n = Node::EMPTY;
        for (lane, c) in cands.iter().enumerate() {
            n.set(lane, &c.0, c.1);
        }
        Start::Node(n)
    }

    /// The nearest hit from the subtree `at`, or from the children of `first` when given.
    #[inline(always)]
    fn closest_from(
        &self,
        ray: &WideRay,
        slabs: &Slabs,
        t_max: f64,
        mut at: u32,
        first: Option<&Node>,
    ) -> Option<(f32, u32)> {
        let (mut best_t, mut best_id) = (inclusive_limit(t_max), u32::MAX);
        let mut box_limit = prune_limit(best_t);
        let mut stack = Stack::new();
        // The triangle test's preparation, made when the first leaf is reached.
        let mut woop: Option<Woop> = None;
        if let Some(n) = first {
            at = descend(n, slabs.enter(n, box_limit), &mut stack);
            if at == EMPTY {
                return None;
            }
        }
        loop {
            if at & LEAF != 0 {
                let w = woop.get_or_insert_with(|| ray.woop());
                for b in self.leaf(at) {
                    // Most blocks a ray reaches it passes by: one mask says so.
                    let (t, hit) = w.hit(b, best_t);
                    if hit != 0 {
                        keep_nearest(&t.to_array(), &b.id, &mut best_t, &mut best_id);
                    }
                }
                box_limit = prune_limit(best_t);
            } else {
                let n = &self.nodes[at as usize];
                at = descend(n, slabs.enter(n, box_limit), &mut stack);
                if at != EMPTY {
                    continue;
                }
            }
            // Pop the next subtree still worth visiting.
            loop {
                match stack.pop() {
                    None => return (best_id != u32::MAX).then_some((best_t, best_id)),
                    Some((d, c)) if d <= box_limit => {
                        at = c;
                        break;
                    }
                    Some(_) => {}
                }
            }
        }
    }

    /// The blocks of leaf `at` (one to [`LEAF_BLOCKS`]).
    #[inline(always)]
    fn leaf(&self, at: u32) -> &[Block] {
        let first = (at & BLOCK) as usize;
        &self.blocks[first..first + 1 + (at >> COUNT_SHIFT & 7) as usize]
    }

    /// True when some triangle is hit with `0 < t < t_max`.
    pub fn occludes(&self, ray: &WideRay, t_max: f64) -> bool {
        // The largest f32 strictly below t_max: `t < t_max ⇔ t ≤ limit` for f32 t.
        let below = inclusive_limit(t_max);
        let limit = if f64::from(below) == t_max { below.next_down() } else { below };
        let box_limit = prune_limit(limit);
        if self.root == EMPTY || !ray.may_enter(&self.reach) {
            return false;
        }
        let slabs = ray.slabs();
        let mut stack = Stack::new();
        let mut woop: Option<Woop> = None;
        let mut at = self.root;
        loop {
            if at & LEAF != 0 {
                let w = woop.get_or_insert_with(|| ray.woop());
                if self.leaf(at).iter().any(|b| w.hit(b, limit).1 != 0) {
                    return true;
                }
            } else {
                let n = &self.nodes[at as usize];
                let mut mask = slabs.enter(n, box_limit).1;
                if mask != 0 {
                    at = n.child[mask.trailing_zeros() as usize];
                    mask &= mask - 1;
                    while mask != 0 {
                        stack.push((0.0, n.child[mask.trailing_zeros() as usize]));
                        mask &= mask - 1;
                    }
                    continue;
                }
            }
            match stack.pop() {
                None => return false,
                Some((_, c)) => at = c,
            }
        }
    }
}

/// The children of `n` entered at distances `d` ([`MISS`] for not entered): pushes all
/// but the nearest, farthest first, and returns the nearest ([`EMPTY`] for none).
#[inline(always)]
fn descend(n: &Node, (d, mut mask): ([f32; WIDTH], u32), stack: &mut Stack) -> u32 {
    if mask == 0 {
        return EMPTY;
    }
    // Nearest child first; the common cases (one or two entered) by hand.
    let l0 = mask.trailing_zeros() as usize;
    mask &= mask - 1;
    if mask == 0 {
        return n.child[l0];
    }
    let l1 = mask.trailing_zeros() as usize;
    mask &= mask - 1;
    let (mut a, mut b) = ((d[l0], n.child[l0]), (d[l1], n.child[l1]));
    if b.0 < a.0 {
        std::mem::swap(&mut a, &mut b);
    }
    if mask == 0 {
        stack.push(b);
        return a.1;
    }
    let mut hits = [(0.0, 0); WIDTH];
    (hits[0], hits[1]) = (a, b);
    let mut count = 2;
    while mask != 0 {
        let l = mask.trailing_zeros() as usize;
        mask &= mask - 1;
        let mut j = count;
        hits[j] = (d[l], n.child[l]);
        while j > 0 && hits[j].0 < hits[j - 1].0 {
            hits.swap(j, j - 1);
            j -= 1;
        }
        count += 1;
    }
    for &h in hits[1..count].iter().rev() {
        stack.push(h);
    }
    hits[0].1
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
pub const FRUSTUM_MARGIN: f64 = 1e-5;

impl Frustum {
    /// The packet of `rays` in the frame centred at `centre` (`None` for no rays). A ray
    /// with a NaN coordinate or a zero direction leaves its axis unbounded or its origin
    /// out of the interval; such a ray is not [valid](Ray::is_valid) and misses anyway.
    fn new(rays: &[Ray], centre: DVec3) -> Option<Frustum> {
        let sign = rays.first()?.dir.to_array().map(|x| if x < 0.0 { -1.0 } else { 1.0 });
        let mut f = Frustum {
            sign,
            bounded: [true; 3],
            o_lo: [f64::INFINITY; 3],
            o_hi: [f64::NEG_INFINITY; 3],
            inv_lo: [f64::INFINITY; 3],
            inv_hi: [f64::NEG_INFINITY; 3],
        };
        for r in rays {
            let (o, d) = ((r.origin - centre).to_array(), r.dir.to_array());
            for a in 0..3 {
                let (o, d) = (sign[a] * o[a], sign[a] * d[a]);
                f.bounded[a] &= d > 0.0;
                f.o_lo[a] = f.o_lo[a].min(o);
                f.o_hi[a] = f.o_hi[a].max(o);
                f.inv_lo[a] = f.inv_lo[a].min(1.0 / d);
                f.inv_hi[a] = f.inv_hi[a].max(1.0 / d);
            }
        }
        for a in 0..3 {
            f.inv_lo[a] *= 1.0 - FRUSTUM_MARGIN;
            f.inv_hi[a] *= 1.0 + FRUSTUM_MARGIN;
        }
        Some(f)
    }

    /// Appends the children of `n` that some ray of the packet may enter within
    /// `[0, t_max]`, with their boxes.
    fn surviving(&self, n: &Node, t_max: f64, out: &mut Vec<(Bounds, u32, bool)>) {
        for l in 0..WIDTH {
            if n.child[l] == EMPTY {
                continue;
            }
            let b = n.bounds(l);
            let (mut t0, mut t1) = (0.0f64, t_max);
            for a in 0..3 {
                if !self.bounded[a] {
                    continue;
                }
                let (lo, hi) = (f64::from(b.lo[a]), f64::from(b.hi[a]));
                let (near, far) = if self.sign[a] > 0.0 { (lo, hi) } else { (-hi, -lo) };
                // The earliest entry and the latest exit over all rays of the packet.
                let m = FRUSTUM_MARGIN
                    * (near.abs() + far.abs() + self.o_lo[a].abs() + self.o_hi[a].abs());
                let enter = near - self.o_hi[a] - m;
                let exit = far - self.o_lo[a] + m;
                t0 = t0.max(enter * if enter >= 0.0 { self.inv_lo[a] } else { self.inv_hi[a] });
                t1 = t1.min(exit * if exit >= 0.0 { self.inv_hi[a] } else { self.inv_lo[a] });
            }
            if t0 <= t1 {
                out.push((b, n.child[l], false));
            }
        }
    }
}

/// The nearest hit with `0 < t ≤ t_max` among triangles `triangles` (indices into
/// `local`), testing every one in index order with the same block test as the tree.
pub fn brute_force(
    ray: &WideRay,
    t_max: f64,
    local: &[[f32; 3]],
    triangles: &[[u32; 3]],
) -> Option<(f32, u32)> {
    let (mut best_t, mut best_id) = (inclusive_limit(t_max), u32::MAX);
    let w = ray.woop();
    for start in (0..triangles.len() as u32).step_by(LANES) {
        let b =
            Block::new(start..(start + LANES as u32).min(triangles.len() as u32), local, triangles);
        keep_nearest(&w.hit(&b, best_t).0.to_array(), &b.id, &mut best_t, &mut best_id);
    }
    (best_id != u32::MAX).then_some((best_t, best_id))
}

/// The `f32` limit `l` with `t ≤ l ⇔ t ≤ t_max` for every `f32` `t` (at most `f32::MAX`).
fn inclusive_limit(t_max: f64) -> f32 {
    f32_down(t_max.min(f64::from(f32::MAX)))
}

/// Takes lane hits `t` of triangles `id` into the best hit so far: nearer wins, and at
/// equal distance the lower index.
#[inline(always)]
fn keep_nearest(t: &[f32; LANES], id: &[u32; LANES], best_t: &mut f32, best_id: &mut u32) {
    for l in 0..LANES {
        if t[l] < *best_t || (t[l] == *best_t && id[l] < *best_id) {
            *best_t = t[l];
            *best_id = id[l];
        }
    }
}

/// The traversal stack of `(entry distance, child)` packed in `u64`s: a small fixed array
/// (cheap to clear: one ray's traversal rarely holds more), spilling to the heap beyond it.
struct Stack {
    fixed: [u64; 16],
    len: usize,
    spill: Vec<u64>,
}

impl Stack {
    #[inline(always)]
    fn new() -> Stack {
        Stack { fixed: [0; 16], len: 0, spill: Vec::new() }
    }

    #[inline(always)]
    fn push(&mut self, (d, c): (f32, u32)) {
        let e = (u64::from(d.to_bits()) << 32) | u64::from(c);
        if self.len < self.fixed.len() {
            self.fixed[self.len] = e;
            self.len += 1;
        } else {
            self.spill.push(e);
        }
    }

    #[inline(always)]
    fn pop(&mut self) -> Option<(f32, u32)> {
        let e = match self.spill.pop() {
            Some(e) => e,
            None if self.len == 0 => return None,
            None => {
                self.len -= 1;
                self.fixed[self.len]
            }
        };
        Some((f32::from_bits((e >> 32) as u32), e as u32))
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

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(n: u32) -> (Vec<[f32; 3]>, Vec<[u32; 3]>) {
        let mut v = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                v.push([i as f32, j as f32, ((i * 7 + j * 3) % 5) as f32 * 0.1]);
            }
        }
        (v, crate::mesh::grid_triangles(n))
    }

    #[test]
    fn every_triangle_is_in_exactly_one_block_and_blocks_are_full() {
        let (v, f) = grid(90);
        let w = Wide::build(&v, &f);
        let mut ids: Vec<u32> =
            w.blocks.iter().flat_map(|b| b.id).filter(|&i| i != u32::MAX).collect();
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
            .map(|p| p.install(|| Wide::build(&v, &f)));
        let many = rayon::ThreadPoolBuilder::new()
            .num_threads(4)
            .build()
            .map(|p| p.install(|| Wide::build(&v, &f)));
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
        for (k, w) in (0..200_000).zip([Wide::build(&v, &f), Wide::build(&flat, &f)].iter().cycle())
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
