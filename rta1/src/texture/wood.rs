//! Wood: `v(P) = tri(√(x² + y²) + τ·turb(P))`, rings about the z axis (the trunk) whose
//! radius turbulence disturbs (POV-Ray's `wood`: the distance from its axis through its
//! default triangle wave; POV-Ray bends x and y by a vector turbulence before measuring,
//! rta adds the scalar turbulence to the radius: the same rings, not the same wiggles).

use super::noise::turbulence;
use super::tri;
use glam::DVec3;

/// The value in [0, 1] at `p` with turbulence `tau`.
pub fn value(p: DVec3, tau: f64) -> f64 {
    let turb =
        if tau == 0.0 { 0.0 } else { tau * turbulence(p.x, p.y, p.z, super::marble::OCTAVES) };
    tri(p.x.hypot(p.y) + turb)
}
