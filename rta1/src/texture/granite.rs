//! Granite: `v(P) = Σ_{i<6} |noise(4·2ⁱ P)| / 2ⁱ⁺¹ = turb(4P) / 2`, POV-Ray's `granite`
//! (`Σ |½ − N(4·2ⁱ P)| / 2ⁱ` with its noise `N` in [0, 1], which is `|noise|/2` for noise
//! in [−1, 1]), after the RenderMan Companion's granite shader.

use super::noise::turbulence;
use glam::DVec3;

/// The value at `p`, in [0, 1).
pub fn value(p: DVec3) -> f64 {
    let q = 4.0 * p;
    0.5 * turbulence(q.x, q.y, q.z, 6)
}
