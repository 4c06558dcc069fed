//! Procedural solid textures: the surface colour `C` as a function of the hit point in the
//! object's space (Perlin 1985, Peachey 1985), by POV-Ray's pattern definitions.
//!
//! A pattern gives a value `v(P/s)` of the point `P` in the object's space (its placement
//! frame when it has one: a turned box carries its grain) scaled by the texture's `size`
//! `s`; the colour map turns it into a colour, linearly between the material's colour
//! `C₁` at 0 and the texture's second colour `C₂` at 1:
//!
//! `C(P) = (1 − v) C₁ + v C₂`,  `v` clamped to [0, 1].
//!
//! | pattern | file | `v(P)` |
//! |---|---|---|
//! | [`Pattern::Checker`] | [`checker`] | `(⌊x⌋ + ⌊y⌋ + ⌊z⌋) mod 2` |
//! | [`Pattern::Marble`] | [`marble`] | `tri(x + τ·turb(P))` |
//! | [`Pattern::Wood`] | [`wood`] | `tri(√(x² + y²) + τ·turb(P))` |
//! | [`Pattern::Granite`] | [`granite`] | `Σ_{i<6} min(|noise(4·2ⁱ P)|, ½) / 2ⁱ` |
//!
//! with `tri` POV-Ray's triangle wave ([`tri`]), `τ` the texture's `turbulence` and
//! `turb` Perlin's turbulence ([`noise::turbulence`], six octaves). The patterns are
//! POV-Ray 3.7's (`source/core/material/pattern.cpp`), with one difference: its noise is its
//! own lattice noise in [0, 1] and its turbulence a sum of signed octaves, rta's are Perlin's
//! improved noise in [−1, 1] and the sum of `|noise|` octaves; so `checker` is the same
//! image, the noise patterns the same look and statistics, not the same pixels.
//!
//! A lookup is a pure function of the point: no cache, the same colour whatever the thread
//! or tile. Only the colour is textured (not `ks`, `kd`, roughness, emission or the normal).

pub mod checker;
pub mod granite;
pub mod marble;
pub mod noise;
pub mod wood;

use crate::Rgb;
use glam::DVec3;

/// A solid pattern.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pattern {
    /// 3-D checker: unit cubes alternating between the two colours.
    Checker,
    /// Marble: bands across x, disturbed by turbulence.
    Marble,
    /// Wood: rings about the z axis, disturbed by turbulence.
    Wood,
    /// Granite: six octaves of `|noise|` (each at most ½) at four times the frequency.
    Granite,
}

impl Pattern {
    /// Every pattern, as scene files spell them, in variant order.
    pub const NAMES: &'static [&'static str] = &["checker", "marble", "wood", "granite"];

    /// The pattern of a scene file's name.
    pub fn from_name(name: &str) -> Option<Pattern> {
        match name {
            "checker" => Some(Pattern::Checker),
            "marble" => Some(Pattern::Marble),
            "wood" => Some(Pattern::Wood),
            "granite" => Some(Pattern::Granite),
            _ => None,
        }
    }

    /// The name scene files (and POV-Ray) spell.
    pub fn name(self) -> &'static str {
        Pattern::NAMES[self as usize]
    }
}

/// A solid texture on a material's colour: the pattern, its colour at 1 (the material's
/// colour is its colour at 0), its size and turbulence.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Texture {
    /// The pattern.
    pub pattern: Pattern,
    /// `C₂`, the colour where the pattern is 1.
    pub colour: Rgb,
    /// `s` > 0: the pattern is evaluated at `P / s` (a checker's cube edge).
    pub size: f64,
    /// `τ` ≥ 0, the turbulence of marble and wood (checker and granite have none).
    pub turbulence: f64,
}

impl Texture {
    /// The pattern's value at the object-space point `p`, in [0, 1].
    pub fn value(&self, p: DVec3) -> f64 {
        let q = p / self.size;
        let v = match self.pattern {
            Pattern::Checker => checker::value(q),
            Pattern::Marble => marble::value(q, self.turbulence),
            Pattern::Wood => wood::value(q, self.turbulence),
            Pattern::Granite => granite::value(q),
        };
        if v.is_finite() {
            v.clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    /// The colour at the object-space point `p` of a material whose colour is `base`.
    pub fn colour_at(&self, base: Rgb, p: DVec3) -> Rgb {
        let v = self.value(p);
        base * (1.0 - v) + self.colour * v
    }
}

/// POV-Ray's triangle wave: `2·frac(v)` rising to 1 at ½ and back to 0, period 1.
pub fn tri(v: f64) -> f64 {
    let f = v - v.floor();
    if f >= 0.5 {
        2.0 * (1.0 - f)
    } else {
        2.0 * f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tex(pattern: Pattern) -> Texture {
        Texture { pattern, colour: Rgb::new(0.0, 0.5, 1.0), size: 0.5, turbulence: 0.7 }
    }

    #[test]
    fn colour_map_ends() {
        let t = tex(Pattern::Checker);
        let base = Rgb::new(1.0, 1.0, 0.0);
        assert_eq!(t.colour_at(base, DVec3::new(0.25, 0.25, 0.25)), base);
        assert_eq!(t.colour_at(base, DVec3::new(0.75, 0.25, 0.25)), t.colour);
    }

    #[test]
    fn triangle_wave() {
        assert_eq!(tri(0.0), 0.0);
        assert_eq!(tri(0.5), 1.0);
        assert_eq!(tri(0.25), 0.5);
        assert_eq!(tri(-0.25), 0.5);
        assert_eq!(tri(3.75), 0.5);
    }

    #[test]
    fn names_round_trip() {
        for &n in Pattern::NAMES {
            assert_eq!(Pattern::from_name(n).map(Pattern::name), Some(n));
        }
        assert_eq!(Pattern::from_name("bozo"), None);
    }

    #[test]
    fn values_in_range_everywhere_and_deterministic() {
        // Hard case: far from the origin (1e6) and non-finite points: no NaN, in [0, 1].
        for p in [Pattern::Checker, Pattern::Marble, Pattern::Wood, Pattern::Granite] {
            let t = tex(p);
            let (mut lo, mut hi) = (1.0f64, 0.0f64);
            for k in 0..5000 {
                let s = k as f64 * 0.0173;
                for q in
                    [DVec3::new(s, 0.3 * s, -s), DVec3::splat(1e6 + s), DVec3::new(-1e6, s, 1e6)]
                {
                    let v = t.value(q);
                    assert!((0.0..=1.0).contains(&v), "{p:?} at {q}: {v}");
                    assert_eq!(v.to_bits(), t.value(q).to_bits());
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
            assert!(hi - lo > 0.3, "{p:?} is nearly constant");
            assert!(t.value(DVec3::new(f64::NAN, 0.0, f64::INFINITY)).is_finite());
        }
    }
}
