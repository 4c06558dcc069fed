//! Marble: `v(P) = tri(x + τ·turb(P))`, bands across x whose edges turbulence bends
//! (POV-Ray's `marble`: the x coordinate plus turbulence, through its default triangle
//! wave; Perlin 1985's marble with a triangle for the sine).

use super::noise::turbulence;
use super::tri;
use glam::DVec3;

/// Octaves of the turbulence (POV-Ray's default).
pub const OCTAVES: u32 = 6;

/// The value in [0, 1] at `p` with turbulence `tau`.
pub fn value(p: DVec3, tau: f64) -> f64 {
    let turb = if tau == 0.0 { 0.0 } else { tau * turbulence(p.x, p.y, p.z, OCTAVES) };
    tri(p.x + turb)
}
