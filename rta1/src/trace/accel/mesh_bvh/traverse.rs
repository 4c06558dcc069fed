//! Single-ray traversal of a mesh's BVH: the `f64` ray and its box pretest, the robust
//! `f32` slab test, the 4-lane watertight triangle test over a block, and the ordered
//! closest-hit and early-exit any-hit walks (the module doc of [`super`] derives them).

use super::*;

impl WideRay {
    /// `ray` in the frame centred at `centre`; `None` for a ray that is not
    /// [valid](Ray::is_valid) or whose origin is beyond `f32` range in that frame (the sum
    /// of its coordinates' magnitudes at least `f32::MAX / 4`): such a ray is a miss.
    #[inline(always)]
    pub(crate) fn new(ray: &Ray, centre: DVec3) -> Option<WideRay> {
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
    pub(super) fn slabs(&self) -> Slabs {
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
    pub(crate) fn woop(&self) -> Woop {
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
    pub(super) fn may_enter(&self, reach: &[[f64; 3]; 2]) -> bool {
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
    pub(super) fn enter(&self, n: &Node, limit: f32) -> ([f32; WIDTH], u32) {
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
    pub(crate) fn hit(&self, b: &Block, t_max: f32) -> (Vec4, u32) {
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
pub(super) fn min(a: Vec4, b: Vec4) -> Vec4 {
    if cfg!(target_feature = "sse2") {
        a.min(b)
    } else {
        Vec4::select(a.cmplt(b), a, b)
    }
}

/// The lane-wise `a > b ? a : b` (SSE's `maxps`; see [`min`]).
#[inline(always)]
pub(super) fn max(a: Vec4, b: Vec4) -> Vec4 {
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

/// Boxes entered up to this distance are still searched when the best hit is at `t`: the
/// entry distance is overestimated by up to γ and a triangle's `t` carries its own
/// rounding error, so a box entered a little beyond `t` may still hold a hit at `t` (a tie
/// of lower index) or before it.
#[inline(always)]
pub(crate) fn prune_limit(t: f32) -> f32 {
    (t * (1.0 + 1.0 / 4096.0)).min(f32::MAX)
}

impl MeshBvh {
    /// The nearest hit with `0 < t ≤ t_max`: `(t, original index)`; ties go to the lower
    /// index.
    pub(crate) fn closest(&self, ray: &WideRay, t_max: f64) -> Option<(f32, u32)> {
        if self.root == EMPTY || !ray.may_enter(&self.reach) {
            return None;
        }
        self.closest_from(ray, &ray.slabs(), t_max, self.root, None)
    }

    /// The nearest hit from the subtree `at`, or from the children of `first` when given.
    #[inline(always)]
    pub(super) fn closest_from(
        &self,
        ray: &WideRay,
        slabs: &Slabs,
        t_max: f64,
        mut at: u32,
        first: Option<&Node>,
    ) -> Option<(f32, u32)> {
        let (mut best_t, mut best_id) = (inclusive_limit(t_max), None);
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
                    None => return best_id.map(|id| (best_t, id)),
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
    pub(super) fn leaf(&self, at: u32) -> &[Block] {
        let first = (at & BLOCK) as usize;
        &self.blocks[first..first + 1 + (at >> COUNT_SHIFT & 7) as usize]
    }

    /// True when some triangle is hit with `0 < t < t_max`.
    pub(crate) fn occludes(&self, ray: &WideRay, t_max: f64) -> bool {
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

/// The nearest hit with `0 < t ≤ t_max` among triangles `triangles` (indices into
/// `local`), testing every one in index order with the same block test as the tree.
pub(crate) fn brute_force(
    ray: &WideRay,
    t_max: f64,
    local: &[[f32; 3]],
    triangles: &[[u32; 3]],
) -> Option<(f32, u32)> {
    let (mut best_t, mut best_id) = (inclusive_limit(t_max), None);
    let w = ray.woop();
    for start in (0..triangles.len() as u32).step_by(LANES) {
        let b =
            Block::new(start..(start + LANES as u32).min(triangles.len() as u32), local, triangles);
        keep_nearest(&w.hit(&b, best_t).0.to_array(), &b.id, &mut best_t, &mut best_id);
    }
    best_id.map(|id| (best_t, id))
}

/// The `f32` limit `l` with `t ≤ l ⇔ t ≤ t_max` for every `f32` `t` (at most `f32::MAX`).
fn inclusive_limit(t_max: f64) -> f32 {
    f32_down(t_max.min(f64::from(f32::MAX)))
}

/// Takes lane hits `t` of triangles `id` into the best hit so far: nearer wins, and at
/// equal distance the lower index.
#[inline(always)]
fn keep_nearest(t: &[f32; LANES], id: &[u32; LANES], best_t: &mut f32, best_id: &mut Option<u32>) {
    for l in 0..LANES {
        // Equal distances go to the lower index. A miss is +∞ and `best_t` at most
        // `f32::MAX`, so a missed lane (an empty one included) never ties.
        if t[l] < *best_t || (t[l] == *best_t && best_id.is_none_or(|b| id[l] < b)) {
            *best_t = t[l];
            *best_id = Some(id[l]);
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
