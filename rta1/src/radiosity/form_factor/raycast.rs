//! Ray-cast area-to-area form factors with visibility (Wallace, Elmquist and Haines
//! 1989): the receiver is sampled at points xₖ with area weights wₖ, the source at
//! points yₗ with area weights aₗ, and each pair that sees each other adds the form
//! factor of a small disc of area aₗ seen from xₖ,
//!
//! ```text
//! Fᵢⱼ ≈ (1/Aᵢ) Σₖ wₖ Σₗ V(xₖ, yₗ) cos θᵢ cos θⱼ aₗ / (π r² + aₗ),
//! ```
//!
//! the disc's exact factor on its axis, `a/(πr² + a)`, which stays finite where the
//! point form `cos cos a/(π r²)` would blow up at small r (two patches sharing an edge).
//! Points are Gauss–Legendre over each patch's unit square (see [`Patch::quadrature`]).

use super::super::patch::Patch;
use super::super::visibility::Occluders;
use std::f64::consts::PI;

/// Fᵢⱼ by ray casting: `receiver × receiver` points on `i`, `source × source` on `j`.
pub fn form_factor(
    patches: &[Patch],
    occ: &Occluders<'_>,
    i: usize,
    j: usize,
    receiver: usize,
    source: usize,
) -> f64 {
    let (pi, pj) = (&patches[i], &patches[j]);
    let (ni, nj) = (pi.normal(), pj.normal());
    let ys = pj.quadrature(source);
    let mut sum = 0.0;
    for (x, w) in pi.quadrature(receiver) {
        let mut inner = 0.0;
        for &(y, a) in &ys {
            let d = y - x;
            let r2 = d.length_squared();
            if r2 == 0.0 {
                continue;
            }
            let r = r2.sqrt();
            let (ci, cj) = (ni.dot(d) / r, -nj.dot(d) / r);
            if ci <= 0.0 || cj <= 0.0 || !occ.clear(x, y, &[i, j]) {
                continue;
            }
            inner += ci * cj * a / (PI * r2 + a);
        }
        sum += w * inner;
    }
    sum / pi.area()
}
