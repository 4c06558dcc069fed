//! Granite: `v(P) = Σ_{i<6} min(|noise(4·2ⁱ P)|, ½) / 2ⁱ`, POV-Ray 3.7's `granite` under
//! its default noise generator (2, "range corrected": `min(|1 − 2N|, ½)` of its noise `N` in
//! [0, 1], which is `min(|noise|, ½)` for noise in [−1, 1]), after the RenderMan
//! Companion's granite shader.

use super::noise::noise;
use glam::DVec3;

/// The value at `p`, in [0, 1) (clamped to 1 by the colour map).
pub fn value(p: DVec3) -> f64 {
    let mut sum = 0.0;
    let mut freq = 1.0;
    for _ in 0..6 {
        let q = 4.0 * freq * p;
        sum += noise(q.x, q.y, q.z).abs().min(0.5) / freq;
        freq *= 2.0;
    }
    sum
}
