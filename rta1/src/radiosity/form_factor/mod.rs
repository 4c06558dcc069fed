//! Form factors: the fraction Fᵢⱼ of the power leaving patch i diffusely that arrives
//! at patch j (thesis §3.7.5),
//!
//! ```text
//! Fᵢⱼ = (1/Aᵢ) ∫_Aᵢ ∫_Aⱼ V cos θᵢ cos θⱼ / (π r²) dAⱼ dAᵢ,   AᵢFᵢⱼ = AⱼFⱼᵢ,   Σⱼ Fᵢⱼ = 1 (closed),
//! ```
//!
//! "a function of the geometry only: once computed for a scene they stay valid while
//! the geometry does not change; reflectances and emissivities can be changed without
//! touching them". Three ways to compute them, one file each:
//!
//! | [`Method`] | file | visibility | use |
//! |---|---|---|---|
//! | `Contour` | [`contour`] | none (every pair sees the other whole) | the oracle for unoccluded pairs; exact to quadrature |
//! | `RayCast` | [`raycast`] | a ray per point pair | area to area with shadows (Wallace et al. 1989) |
//! | `Hemicube` | [`hemicube`] | a ray per cell | Cohen and Greenberg 1985 |

pub mod contour;
pub mod hemicube;
pub mod raycast;

use super::patch::Patch;
use super::visibility::Occluders;
use crate::DVec3;
use rayon::prelude::*;

/// How to compute the form factors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// The double contour integral, without occlusion.
    Contour,
    /// Area-to-area ray casting: Gauss–Legendre points per side on the receiver and on
    /// the source.
    RayCast {
        /// Points per side on the receiver.
        receiver: usize,
        /// Points per side on the source.
        source: usize,
    },
    /// Hemicubes of `resolution` cells across, at `placements × placements` points of
    /// each receiver.
    Hemicube {
        /// Cells across the top face.
        resolution: usize,
        /// Hemicubes per side over the receiver.
        placements: usize,
    },
}

/// The dense matrix Fᵢⱼ, row by row (row i: what patch i sees). Rows are computed in
/// parallel and independently, so the matrix does not depend on the thread count.
pub fn matrix(patches: &[Patch], method: Method) -> Vec<Vec<f64>> {
    let occ = Occluders::new(patches);
    (0..patches.len()).into_par_iter().map(|i| row(patches, &occ, i, method)).collect()
}

/// Row i of the matrix.
pub fn row(patches: &[Patch], occ: &Occluders<'_>, i: usize, method: Method) -> Vec<f64> {
    match method {
        Method::Contour => {
            let a = patches[i].area();
            patches
                .iter()
                .enumerate()
                .map(
                    |(j, q)| {
                        if j == i {
                            0.0
                        } else {
                            contour::area_form_factor(&patches[i], q) / a
                        }
                    },
                )
                .collect()
        }
        Method::RayCast { receiver, source } => (0..patches.len())
            .map(|j| {
                if j == i {
                    0.0
                } else {
                    raycast::form_factor(patches, occ, i, j, receiver, source)
                }
            })
            .collect(),
        Method::Hemicube { resolution, placements } => {
            let seen = |x: DVec3, d: DVec3| {
                let eps = 1e-9 * x.abs().max_element().max(1.0);
                occ.first_hit(x, d, eps, f64::INFINITY, &[i]).map(|h| h.0)
            };
            hemicube::row(&patches[i], patches.len(), &seen, resolution, placements)
        }
    }
}
