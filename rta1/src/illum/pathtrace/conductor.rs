//! Conductor Fresnel reflectance of `pathtrace`: a constant colour, or the exact
//! unpolarized reflectance of a complex index `η + i k` against air (per RGB channel),
//! and a few named metals.
//!
//! ```text
//! a² + b² = √((η² − k² − sin²θ)² + 4 η² k²),   a = √((a² + b² + η² − k² − sin²θ) / 2)
//! Rs = (a² + b² + cos²θ − 2a cosθ) / (a² + b² + cos²θ + 2a cosθ)
//! Rp = Rs (cos²θ (a² + b²) + sin⁴θ − 2a cosθ sin²θ) / (cos²θ (a² + b²) + sin⁴θ + 2a cosθ sin²θ)
//! F = (Rs + Rp) / 2
//! ```
//!
//! (the form of Mitsuba 3's `fresnel_conductor` and pbrt-v3's `FrConductor`). With
//! `k = 0` it is the dielectric Fresnel of index η, which is how an `f0` becomes an index:
//! `η = (1 + √f0)/(1 − √f0)` reproduces `F(0°) = f0` exactly.

use crate::Rgb;

/// The optical constants of the named metals, at 650, 550 and 450 nm (red, green, blue):
/// RefractiveIndex.INFO's "3D" data (Rakić 1995 for aluminium; Johnson and Christy 1972
/// for copper, gold and silver), as tabulated by C. Hindefjord, "RGB IOR values for
/// common metals", chris.hindefjord.se/resources/rgb-ior-metals.
pub const METALS: &[(&str, [f64; 3], [f64; 3])] = &[
    ("Al", [1.34560, 0.96521, 0.61722], [7.47460, 6.39950, 5.30310]),
    ("Au", [0.18299, 0.42108, 1.37340], [3.42420, 2.34590, 1.77040]),
    ("Ag", [0.15943, 0.14512, 0.13547], [3.92910, 3.19000, 2.38080]),
    ("Cu", [0.27105, 0.67693, 1.31640], [3.60920, 2.62480, 2.29210]),
];

/// The complex index `(η, k)` of the metal called `name` (one of [`METALS`]).
pub fn metal(name: &str) -> Option<(Rgb, Rgb)> {
    METALS
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, eta, k)| (Rgb::from_array(*eta), Rgb::from_array(*k)))
}

/// The real index whose normal-incidence reflectance is `f0`, per channel (f0 < 1).
pub fn eta_from_f0(f0: Rgb) -> Rgb {
    let s = f0.clamp(Rgb::ZERO, Rgb::splat(0.9999)).to_array().map(f64::sqrt);
    Rgb::from_array(s.map(|s| (1.0 + s) / (1.0 - s)))
}

/// How a conductor's reflectance depends on the angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fresnel {
    /// The same at every angle: the colour alone (`.rta` type 1).
    Constant,
    /// The complex index `η + i k` per channel.
    Complex {
        /// Real part η.
        eta: Rgb,
        /// Extinction coefficient k.
        k: Rgb,
    },
}

impl Fresnel {
    /// The reflectance for light meeting the (micro)surface at `cos_i` (> 0).
    pub fn eval(&self, cos_i: f64) -> Rgb {
        match *self {
            Fresnel::Constant => Rgb::ONE,
            Fresnel::Complex { eta, k } => Rgb::new(
                complex(cos_i, eta.x, k.x),
                complex(cos_i, eta.y, k.y),
                complex(cos_i, eta.z, k.z),
            ),
        }
    }
}

/// The unpolarized reflectance of the index `eta + i k` at `cos_i` (see the formula
/// at the top).
pub fn complex(cos_i: f64, eta: f64, k: f64) -> f64 {
    let c = cos_i.abs().min(1.0);
    let (c2, s2) = (c * c, 1.0 - c * c);
    let t0 = eta * eta - k * k - s2;
    let a2b2 = (t0 * t0 + 4.0 * eta * eta * k * k).sqrt();
    let a = (0.5 * (a2b2 + t0)).max(0.0).sqrt();
    let t1 = a2b2 + c2;
    let t2 = 2.0 * c * a;
    let rs = (t1 - t2) / (t1 + t2);
    let t3 = c2 * a2b2 + s2 * s2;
    let t4 = t2 * s2;
    let rp = rs * (t3 - t4) / (t3 + t4);
    let f = 0.5 * (rs + rp);
    if f.is_finite() {
        f.clamp(0.0, 1.0)
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Normal incidence has the closed form `((η − 1)² + k²) / ((η + 1)² + k²)`; k = 0
    /// is the dielectric Fresnel of index η at every angle; grazing light reflects fully.
    #[test]
    fn complex_fresnel_matches_its_limits() {
        for (eta, k) in [(0.18299, 3.4242), (1.3456, 7.4746), (1.5, 0.0), (2.9, 3.1)] {
            let want = ((eta - 1.0) * (eta - 1.0) + k * k) / ((eta + 1.0) * (eta + 1.0) + k * k);
            assert!((complex(1.0, eta, k) - want).abs() < 1e-12, "{eta} {k}");
            assert!((complex(1e-9, eta, k) - 1.0).abs() < 1e-6);
        }
        for deg in [0.0, 30.0, 60.0, 80.0, 89.0] {
            let c = f64::to_radians(deg).cos();
            let d = crate::illum::microfacet::fresnel(c, 1.5);
            assert!((complex(c, 1.5, 0.0) - d).abs() < 1e-12, "{deg}°");
        }
        let f0 = Rgb::new(0.04, 0.5, 0.9);
        let eta = eta_from_f0(f0);
        for (e, f) in eta.to_array().iter().zip(f0.to_array()) {
            assert!((complex(1.0, *e, 0.0) - f).abs() < 1e-12);
        }
        let (eta, k) = metal("Au").unwrap_or_default();
        let gold = Fresnel::Complex { eta, k }.eval(1.0);
        assert!(gold.x > gold.y && gold.y > gold.z, "gold is yellow: {gold:?}");
    }
}
