//! The hemicube (Cohen and Greenberg 1985; thesis §3.7.5: "any two patches with the same
//! projection on the hemisphere have the same form factor"): a half cube of side 2 over
//! a point of the receiver, its faces cut into cells, each cell's delta form factor the
//! factor of that cell seen from the point,
//!
//! ```text
//! top face (z = 1):            ΔF = ΔA / (π (x² + y² + 1)²)
//! side face (x = 1, 0 < z ≤ 1): ΔF = z ΔA / (π (y² + z² + 1)²),    ΔA = (2/R)²,
//! ```
//!
//! and each cell credits its ΔF to the patch seen through its centre (here by casting
//! that ray — the item buffer of the paper, without its rasteriser). The factors of all
//! cells sum to 1 up to the discretisation. One hemicube gives the factor from a point;
//! the factor from the patch is the area-weighted mean over hemicubes at the receiver's
//! Gauss–Legendre points (`placements` per side; 1 is the paper's single hemicube at
//! the centre).

use super::super::patch::Patch;
use crate::DVec3;
use rayon::prelude::*;
use std::f64::consts::PI;

/// Row `i` of the form-factor matrix by hemicubes of `resolution` cells across the top
/// face, at `placements × placements` points of patch `p`; `seen(origin, direction)` is
/// the patch (among `count`) that a ray from a point of `p` meets first, if any.
pub fn row(
    p: &Patch,
    count: usize,
    seen: &(dyn Fn(DVec3, DVec3) -> Option<usize> + Sync),
    resolution: usize,
    placements: usize,
) -> Vec<f64> {
    let n = p.normal();
    let (t, b) = n.any_orthonormal_pair();
    let r = resolution.max(2) & !1;
    let cell = 2.0 / r as f64;
    let da = cell * cell;
    let area = p.area();
    let mut out = vec![0.0; count];
    for (x, w) in p.quadrature(placements) {
        // One strip of cells per `a` (the top face's column a and the sides' cells
        // along it), traced in parallel; the strips' credits are then added in strip
        // order, so the row does not depend on the thread count.
        let strips: Vec<Vec<(usize, f64)>> = (0..r)
            .into_par_iter()
            .map(|a| {
                let mut credits = Vec::new();
                let mut credit = |dir: DVec3, df: f64| {
                    if let Some(j) = seen(x, dir) {
                        credits.push((j, df));
                    }
                };
                let u = -1.0 + (a as f64 + 0.5) * cell;
                for c in 0..r {
                    let v = -1.0 + (c as f64 + 0.5) * cell;
                    let s = u * u + v * v + 1.0;
                    credit(t * u + b * v + n, da / (PI * s * s));
                }
                // The four sides, each r cells along the edge and r/2 up.
                for c in 0..r / 2 {
                    let z = (c as f64 + 0.5) * cell;
                    let s = u * u + z * z + 1.0;
                    let df = z * da / (PI * s * s);
                    for side in [t, -t, b, -b] {
                        let along = if side.dot(t).abs() > 0.5 { b } else { t };
                        credit(side + along * u + n * z, df);
                    }
                }
                credits
            })
            .collect();
        for (j, df) in strips.into_iter().flatten() {
            out[j] += w / area * df;
        }
    }
    out
}
