//! The 3-D checker: `v(P) = (⌊x + ε⌋ + ⌊y + ε⌋ + ⌊z + ε⌋) mod 2`, unit cubes alternating
//! between the colour map's two ends (POV-Ray's `checker`, with its `ε = 10⁻¹⁰`, so that a
//! face lying on a cube boundary, such as the plane z = 0, takes the cube above it).

use glam::DVec3;

/// POV-Ray's `EPSILON`.
const EPS: f64 = 1e-10;

/// 0 or 1 at `p` (in cube units).
pub fn value(p: DVec3) -> f64 {
    let s = (p.x + EPS).floor() + (p.y + EPS).floor() + (p.z + EPS).floor();
    // rem_euclid of an integer-valued f64 is exact at any magnitude.
    s.rem_euclid(2.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alternates() {
        assert_eq!(value(DVec3::new(0.5, 0.5, 0.5)), 0.0);
        assert_eq!(value(DVec3::new(1.5, 0.5, 0.5)), 1.0);
        assert_eq!(value(DVec3::new(-0.5, 0.5, 0.5)), 1.0);
        assert_eq!(value(DVec3::new(-0.5, -0.5, 0.5)), 0.0);
        // On the boundary z = 0 the cube above counts.
        assert_eq!(value(DVec3::new(0.5, 0.5, 0.0)), 0.0);
        assert_eq!(value(DVec3::new(0.5, 0.5, -1e-12)), 0.0);
    }
}
