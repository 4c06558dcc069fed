//! Packets of coherent rays: a camera tile's rays taken down the tree together as
//! intervals (interval arithmetic on the slab test), then each ray on its own from the
//! subtrees the packet enters — the same answers as [`MeshBvh::closest`], ray by ray.

use super::*;

impl MeshBvh {
    /// [`MeshBvh::closest`] for each ray of a coherent packet (rays of neighbouring pixels
    /// from one camera, in the world frame; `centre` is the mesh's), written to `out` (as
    /// long as `rays`), with the same results. The packet first descends the tree as a
    /// whole (interval arithmetic, see the module doc): a subtree no ray of the packet can
    /// enter is skipped for all of them at the cost of one box test, and the subtrees left
    /// (at most eight) are where each ray's own traversal starts.
    pub(crate) fn closest_packet(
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
}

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
