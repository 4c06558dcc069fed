//! Atmospheric attenuation (thesis §3.5.2), composable with any illumination model.
//!
//! ```text
//! Warnock   f(d) = 1/d                       I = f(d) · I0
//! Romney    f(d) = 1/d^x                     (x = 2 in theory, other x in practice)
//! depth cue I(λ) = I0(λ)                          d < i
//!           I(λ) = (t−d)/(t−i) I0(λ) + (d−i)/(t−i) In(λ)   i ≤ d ≤ t
//!           I(λ) = In(λ)                          d > t
//! ```
//!
//! `d` is the distance the light travels from the surface towards the observer, `I0`
//! the light leaving the surface, `In` the fog colour and `i`, `t` the distances where
//! the blend begins and ends. The thesis measures `d` from the observer; in a ray
//! tracer each segment of a path (camera to surface, surface to the surface seen in its
//! mirror) attenuates the light it carries, which for the camera ray is exactly the
//! thesis's distance from the observer.
//!
//! **Reference distance.** `1/d` and `1/d^x` are not dimensionless: at `d < 1` they
//! would brighten a surface. Here they are `min(1, (d0/d)^x)`, with `d0` (default
//! [`DEFAULT_D0`]) the distance up to which the air is clear; `d0 = 1` gives the
//! thesis's formulas exactly beyond one unit.
//!
//! **Fog colour.** The scene's horizon colour, so that fog blends objects into the sky
//! behind them. Rays that miss everything see the sky unchanged.
//!
//! The tracer applies it ([`Tracer::atmosphere`](crate::trace::Tracer::atmosphere)) to
//! the light leaving every surface hit, whichever model (global or per-object) shaded
//! it. `rta render --atmosphere none|warnock[:D0]|romney:X[,D0]|fog:NEAR,FAR`.

use crate::Rgb;

/// Distance up to which Warnock's and Romney's attenuation leave light unchanged, by
/// default: a little less than the distance from the eye to the middle of the thesis's
/// scenes, so their foreground is unchanged and their background dims.
pub const DEFAULT_D0: f64 = 10.0;

/// The forms [`Atmosphere::parse`] accepts, for messages and `--help`.
pub const FORMS: &str = "none, warnock, warnock:D0, romney:X, romney:X,D0, fog:NEAR,FAR";

/// An atmospheric attenuation function.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Atmosphere {
    /// No attenuation.
    #[default]
    None,
    /// Warnock: `min(1, d0/d)`.
    Warnock {
        /// Clear-air distance `d0` (> 0).
        d0: f64,
    },
    /// Romney: `min(1, (d0/d)^x)`.
    Romney {
        /// The power `x` (≥ 0).
        x: f64,
        /// Clear-air distance `d0` (> 0).
        d0: f64,
    },
    /// Depth cue: linear blend into the fog colour between `near` and `far`.
    Fog {
        /// Distance `i` where the blend begins (≥ 0).
        near: f64,
        /// Distance `t` where only fog is left (> `near`).
        far: f64,
    },
}

impl Atmosphere {
    /// Light `i0` after travelling `d` through the air, with fog colour `fog`.
    pub fn apply(&self, i0: Rgb, d: f64, fog: Rgb) -> Rgb {
        match *self {
            Atmosphere::None => i0,
            Atmosphere::Warnock { d0 } => i0 * clear_fraction(d0, d, 1.0),
            Atmosphere::Romney { x, d0 } => i0 * clear_fraction(d0, d, x),
            Atmosphere::Fog { near, far } => {
                // (d − i)/(t − i), clamped: 0 before the fog, 1 beyond it.
                let w = ((d - near) / (far - near)).clamp(0.0, 1.0);
                if w.is_finite() {
                    i0.lerp(fog, w)
                } else {
                    i0
                }
            }
        }
    }

    /// [`apply`](Self::apply) as `i0 · clear + added`: the fraction of the light that
    /// crosses the distance `d` and what the atmosphere adds (fog's colour), for the
    /// record of a pixel's terms; `None` when it changes nothing.
    pub fn parts(&self, d: f64, fog: Rgb) -> Option<(f64, Rgb)> {
        match *self {
            Atmosphere::None => None,
            Atmosphere::Warnock { d0 } => Some((clear_fraction(d0, d, 1.0), Rgb::ZERO)),
            Atmosphere::Romney { x, d0 } => Some((clear_fraction(d0, d, x), Rgb::ZERO)),
            Atmosphere::Fog { near, far } => {
                let w = ((d - near) / (far - near)).clamp(0.0, 1.0);
                w.is_finite().then(|| (1.0 - w, fog * w))
            }
        }
    }

    /// Reads `none`, `warnock`, `warnock:D0`, `romney:X`, `romney:X,D0` or
    /// `fog:NEAR,FAR`. The message of an error names the accepted forms.
    pub fn parse(spec: &str) -> Result<Atmosphere, String> {
        let bad = |why: &str| format!("bad atmosphere \"{spec}\": {why}; expected one of: {FORMS}");
        let (name, args) = spec.split_once(':').unwrap_or((spec, ""));
        let nums: Vec<f64> = if args.is_empty() {
            Vec::new()
        } else {
            args.split(',')
                .map(|a| a.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
                .collect::<Option<Vec<f64>>>()
                .ok_or_else(|| bad("expected finite numbers after ':'"))?
        };
        match (name, nums.as_slice()) {
            ("none", []) => Ok(Atmosphere::None),
            ("warnock", []) => Ok(Atmosphere::Warnock { d0: DEFAULT_D0 }),
            ("warnock", [d0]) if *d0 > 0.0 => Ok(Atmosphere::Warnock { d0: *d0 }),
            ("romney", [x]) if *x >= 0.0 => Ok(Atmosphere::Romney { x: *x, d0: DEFAULT_D0 }),
            ("romney", [x, d0]) if *x >= 0.0 && *d0 > 0.0 => {
                Ok(Atmosphere::Romney { x: *x, d0: *d0 })
            }
            ("fog", [near, far]) if *near >= 0.0 && far > near => {
                Ok(Atmosphere::Fog { near: *near, far: *far })
            }
            ("none" | "warnock" | "romney" | "fog", _) => {
                Err(bad("wrong or out-of-range parameters"))
            }
            _ => Err(bad("unknown attenuation")),
        }
    }
}

/// `min(1, (d0/d)^x)`; 1 for a non-positive or non-finite distance.
fn clear_fraction(d0: f64, d: f64, x: f64) -> f64 {
    if d > d0 && d.is_finite() {
        (d0 / d).powf(x)
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const W: Rgb = Rgb::new(1.0, 0.5, 0.25);
    const FOG: Rgb = Rgb::new(0.8, 0.8, 0.9);

    #[test]
    fn warnock_halves_light_at_twice_the_clear_distance() {
        let a = Atmosphere::Warnock { d0: 5.0 };
        assert_eq!(a.apply(W, 10.0, FOG), W * 0.5);
        assert_eq!(a.apply(W, 4.0, FOG), W);
    }

    #[test]
    fn romney_with_x_2_is_the_inverse_square_law() {
        let a = Atmosphere::Romney { x: 2.0, d0: 1.0 };
        let got = a.apply(W, 3.0, FOG);
        assert!((got - W / 9.0).abs().max_element() < 1e-15);
    }

    #[test]
    fn fog_blends_linearly_between_near_and_far() {
        let a = Atmosphere::Fog { near: 10.0, far: 20.0 };
        assert_eq!(a.apply(W, 5.0, FOG), W);
        assert_eq!(a.apply(W, 25.0, FOG), FOG);
        // d = 12.5: (t−d)/(t−i) = 0.75 of the object, 0.25 of the fog.
        let got = a.apply(W, 12.5, FOG);
        assert!((got - (0.75 * W + 0.25 * FOG)).abs().max_element() < 1e-15);
    }

    #[test]
    fn parse_accepts_every_documented_form() {
        assert_eq!(Atmosphere::parse("none"), Ok(Atmosphere::None));
        assert_eq!(Atmosphere::parse("warnock"), Ok(Atmosphere::Warnock { d0: DEFAULT_D0 }));
        assert_eq!(Atmosphere::parse("warnock:3"), Ok(Atmosphere::Warnock { d0: 3.0 }));
        assert_eq!(
            Atmosphere::parse("romney:1.5"),
            Ok(Atmosphere::Romney { x: 1.5, d0: DEFAULT_D0 })
        );
        assert_eq!(Atmosphere::parse("romney:2,4"), Ok(Atmosphere::Romney { x: 2.0, d0: 4.0 }));
        assert_eq!(Atmosphere::parse("fog:5,30"), Ok(Atmosphere::Fog { near: 5.0, far: 30.0 }));
    }

    #[test]
    fn parse_errors_list_the_accepted_forms() {
        for bad in ["mist", "fog:5", "fog:30,5", "warnock:0", "romney:x", "romney:nan", "none:1"] {
            let e = Atmosphere::parse(bad).err().unwrap_or_default();
            assert!(e.starts_with(&format!("bad atmosphere \"{bad}\"")), "{e}");
            assert!(e.ends_with(FORMS), "{e}");
        }
    }
}
