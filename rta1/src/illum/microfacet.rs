//! The microfacet terms D, G and F (thesis §2.3.7, §3.6.1, §3.7.3).
//!
//! ```text
//! Is = F · D · G / ((N·L)(N·V))                       microfacet specular (§2.3.7)
//!
//! D  Gaussian          c · exp(−(α/m)²)
//!    Beckmann          exp(−(tan α / m)²) / (m² cos⁴ α)          (Blinn's form: peak 1/… see below)
//!    Cook–Torrance     exp(−(tan α / m)²) / (4 m² cos⁴ α)        (§3.7.3)
//!    Trowbridge–Reitz  [ m² / (cos² α (m² − 1) + 1) ]²            (Blinn's form, peak 1)
//!    Phong             cos^n α
//!    multi-scale       Σj wj D(mj),  Σ wj = 1
//! G  Torrance–Sparrow  min(1, 2(N·H)(N·V)/(V·H), 2(N·H)(N·L)/(V·H))
//! F  Fresnel (k = 0)   ½ (g−c)²/(g+c)² · (1 + [c(g+c)−1]² / [c(g−c)+1]²)
//!                      c = cos θ = V·H,  g² = η² + c² − 1
//!    from F0           η = (1 + √F0) / (1 − √F0)
//!    colour shift      F0 colour + (light colour − F0 colour) · (Fθ − F0)/(Fπ/2 − F0)
//! ```
//!
//! α is the angle between N and H, m the mean slope of the microfacets.
//!
//! **Normalisation.** Blinn's D's all peak at 1 (for H = N) and carry an arbitrary
//! constant; Beckmann's "gives the absolute magnitude of the reflectance without
//! arbitrary constants" (§2.3.7.2). The [`Distribution`]s here are the *normalised*
//! forms, `∫ D (N·H) dω_H = 1` over the hemisphere: the projected area of the
//! microfacets equals that of the surface. Each is its Blinn form divided by that
//! integral: Beckmann and Trowbridge–Reitz by `π m²`, Phong's `cosⁿ` by `2π/(n+2)`, the
//! Gaussian by `1/c` computed once by quadrature. Normalised, `D G F / (4 (N·L)(N·V))`
//! is a BRDF whose hemisphere energy never exceeds 1 — the check of §3.7.4. Cook and
//! Torrance's own form, with `1/(4 m² cos⁴ α)` and the `π` in `R_bd`, is the same
//! thing: `D_CT / π = D_Beckmann / 4`.

use crate::Rgb;
use std::cell::Cell;
use std::f64::consts::PI;

/// The shape of a normalised microfacet distribution `D(α)`: the `distribution` key of
/// a material, and the one D function of the crate ([`Distribution::eval`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Distribution {
    /// Beckmann: `exp(−(tan α / m)²) / (π m² cos⁴ α)` (Cook–Torrance's choice).
    #[default]
    Beckmann,
    /// Torrance–Sparrow's Gaussian `c · exp(−(α/m)²)`, `c` found by quadrature.
    Gaussian,
    /// Trowbridge–Reitz: `m² / (π (cos² α (m² − 1) + 1)²)` (today's "GGX").
    TrowbridgeReitz,
}

impl Distribution {
    /// The names scene files use, in order.
    pub const NAMES: &'static [&'static str] = &["beckmann", "gaussian", "trowbridge-reitz"];

    /// The distribution called `name`.
    pub fn from_name(name: &str) -> Option<Distribution> {
        match name {
            "beckmann" => Some(Distribution::Beckmann),
            "gaussian" => Some(Distribution::Gaussian),
            "trowbridge-reitz" => Some(Distribution::TrowbridgeReitz),
            _ => None,
        }
    }

    /// The name of this distribution, as scene files spell it.
    pub fn name(&self) -> &'static str {
        match self {
            Distribution::Beckmann => "beckmann",
            Distribution::Gaussian => "gaussian",
            Distribution::TrowbridgeReitz => "trowbridge-reitz",
        }
    }

    /// `D` of mean slope `m` (> 0) for `cos α = N·H`; 0 for microfacets facing away
    /// (`cos α ≤ 0`).
    pub fn eval(&self, cos_a: f64, m: f64) -> f64 {
        if cos_a <= 0.0 {
            return 0.0;
        }
        let cos_a = cos_a.min(1.0);
        match self {
            Distribution::Gaussian => gaussian_constant(m) * (-(cos_a.acos() / m).powi(2)).exp(),
            Distribution::Beckmann => beckmann(cos_a, m),
            Distribution::TrowbridgeReitz => trowbridge_reitz(cos_a, m),
        }
    }
}

/// The normalising constant of the Gaussian of slope `m`:
/// `c = 1 / (2π ∫₀^{π/2} exp(−(α/m)²) cos α sin α dα)`, by Simpson's rule. The last
/// few slopes asked on a thread are remembered: a render asks for a handful of slopes
/// (rough and polished surfaces, a material's own), millions of times.
pub fn gaussian_constant(m: f64) -> f64 {
    const KEPT: usize = 4;
    type Kept = [Option<(u64, f64)>; KEPT];
    thread_local!(static KNOWN: Cell<(Kept, usize)> = const { Cell::new(([None; KEPT], 0)) });
    KNOWN.with(|known| {
        let (mut slots, next) = known.get();
        if let Some((_, c)) = slots.iter().flatten().find(|(bits, _)| *bits == m.to_bits()) {
            return *c;
        }
        // Only the part of [0, π/2] where the integrand is not negligible (exp(−64) is
        // below f64's resolution relative to the peak).
        let top = (8.0 * m).min(PI / 2.0);
        let n = 2048;
        let h = top / f64::from(n);
        let f = |a: f64| (-(a / m).powi(2)).exp() * a.cos() * a.sin();
        let mut s = f(0.0) + f(top);
        for k in 1..n {
            s += f(f64::from(k) * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
        }
        let c = 1.0 / (2.0 * PI * s * h / 3.0);
        slots[next] = Some((m.to_bits(), c));
        known.set((slots, (next + 1) % KEPT));
        c
    })
}

/// The microfacets a model gives a surface: one [`Distribution`] with its slope, Phong's
/// lobe, or a weighted sum of several (several scales of roughness).
#[derive(Clone, Debug, PartialEq)]
pub enum Microfacets {
    /// One distribution of mean slope `m` (> 0).
    One(Distribution, f64),
    /// Phong's lobe as a distribution: `(n + 2)/(2π) · cosⁿ α`, exponent `n` ≥ 0.
    Phong(f64),
    /// Several scales of roughness: `Σj wj Dj` with `Σ wj = 1`.
    Sum(Vec<(f64, Microfacets)>),
}

impl std::fmt::Display for Microfacets {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Microfacets::One(d, m) => {
                let name = match d {
                    Distribution::Gaussian => "Gaussian",
                    Distribution::Beckmann => "Beckmann",
                    Distribution::TrowbridgeReitz => "Trowbridge–Reitz",
                };
                write!(f, "{name}(m = {m})")
            }
            Microfacets::Phong(n) => write!(f, "Phong(n = {n})"),
            Microfacets::Sum(terms) => {
                for (k, (w, d)) in terms.iter().enumerate() {
                    write!(f, "{}{w}·{d}", if k > 0 { " + " } else { "" })?;
                }
                Ok(())
            }
        }
    }
}

impl Microfacets {
    /// `D` for `cos α = N·H`; 0 for microfacets facing away (`cos α ≤ 0`).
    pub fn eval(&self, cos_a: f64) -> f64 {
        match self {
            Microfacets::One(d, m) => d.eval(cos_a, *m),
            Microfacets::Phong(n) => {
                if cos_a <= 0.0 {
                    return 0.0;
                }
                (n + 2.0) / (2.0 * PI) * cos_a.min(1.0).powf(*n)
            }
            Microfacets::Sum(terms) => terms.iter().map(|(w, d)| w * d.eval(cos_a)).sum(),
        }
    }

    /// These microfacets with a material's `distribution` and `roughness` where it gives
    /// them (`None`: this value is kept). A shape or a slope replaces Phong's lobe by
    /// one distribution (a slope `m` is Phong's `n = 2/m² − 2`); a slope replaces a sum
    /// by one distribution of its first term's shape.
    pub fn with(&self, shape: Option<Distribution>, slope: Option<f64>) -> Microfacets {
        match (self, shape, slope) {
            (_, None, None) => self.clone(),
            (Microfacets::One(d, m), s, r) => Microfacets::One(s.unwrap_or(*d), r.unwrap_or(*m)),
            (Microfacets::Phong(n), s, r) => Microfacets::One(
                s.unwrap_or_default(),
                r.unwrap_or_else(|| (2.0 / (n + 2.0)).sqrt()),
            ),
            (Microfacets::Sum(terms), s, None) => {
                Microfacets::Sum(terms.iter().map(|(w, d)| (*w, d.with(s, None))).collect())
            }
            (Microfacets::Sum(terms), s, Some(m)) => {
                let first = match terms.first() {
                    Some((_, Microfacets::One(d, _))) => *d,
                    _ => Distribution::default(),
                };
                Microfacets::One(s.unwrap_or(first), m)
            }
        }
    }
}

/// Beckmann's distribution, normalised: `exp(−tan²α / m²) / (π m² cos⁴ α)`.
pub fn beckmann(cos_a: f64, m: f64) -> f64 {
    if cos_a <= 0.0 {
        return 0.0;
    }
    let c2 = cos_a * cos_a;
    let tan2 = (1.0 - c2) / c2;
    (-tan2 / (m * m)).exp() / (PI * m * m * c2 * c2)
}

/// Trowbridge and Reitz's distribution (GGX), normalised:
/// `m² / (π (cos² α (m² − 1) + 1)²)`; 0 for `cos α ≤ 0`.
pub fn trowbridge_reitz(cos_a: f64, m: f64) -> f64 {
    if cos_a <= 0.0 {
        return 0.0;
    }
    let m2 = m * m;
    let d = cos_a * cos_a * (m2 - 1.0) + 1.0;
    m2 / (PI * d * d)
}

/// Beckmann's distribution in Cook and Torrance's form (§3.7.3):
/// `exp(−tan²α / m²) / (4 m² cos⁴ α)`, meant for `R_bd = D G F / (π (N·L)(N·V))`.
pub fn beckmann_cook_torrance(cos_a: f64, m: f64) -> f64 {
    if cos_a <= 0.0 {
        return 0.0;
    }
    let c2 = cos_a * cos_a;
    let tan2 = (1.0 - c2) / c2;
    (-tan2 / (m * m)).exp() / (4.0 * m * m * c2 * c2)
}

/// Torrance and Sparrow's geometric attenuation (V-grooves):
/// `G = min(1, 2(N·H)(N·V)/(V·H), 2(N·H)(N·L)/(V·H))`. Arguments are the cosines; all
/// must be positive for a lit, seen point (0 otherwise).
pub fn g_torrance_sparrow(n_h: f64, n_v: f64, n_l: f64, v_h: f64) -> f64 {
    if n_h <= 0.0 || n_v <= 0.0 || n_l <= 0.0 || v_h <= 0.0 {
        return 0.0;
    }
    (2.0 * n_h * n_v / v_h).min(2.0 * n_h * n_l / v_h).min(1.0)
}

/// Fresnel's reflectance of unpolarised light for a dielectric (`k = 0`) with relative
/// index `eta = n_t / n_i`, at `c = cos θ` of the angle of incidence:
/// `F = ½ (g−c)²/(g+c)² (1 + [c(g+c)−1]²/[c(g−c)+1]²)`, `g² = η² + c² − 1`.
/// A negative `c` is measured from the other side: the light arrives from inside, and
/// the index is `1/eta`. Beyond the critical angle (`g² < 0`, light inside a denser
/// medium) all light is reflected: 1. This is the one Fresnel function of the crate;
/// [`Fresnel`] builds the models' variants on it.
///
/// Note the convention: this `eta` (Cook and Torrance's) is the inverse of the one
/// [`crate::optics::refract`] and the thesis's §4.4 take (`n_i / n_t`): into glass of
/// index 1.5 it is 1.5 here and 1/1.5 there.
pub fn fresnel(c: f64, eta: f64) -> f64 {
    let (c, eta) = if c < 0.0 { (-c, 1.0 / eta) } else { (c, eta) };
    let c = c.min(1.0);
    let g2 = eta * eta + c * c - 1.0;
    if g2 < 0.0 {
        return 1.0;
    }
    let g = g2.sqrt();
    if g + c == 0.0 {
        return 1.0;
    }
    let a = (g - c) / (g + c);
    let b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);
    (0.5 * a * a * (1.0 + b * b)).min(1.0)
}

/// Reflectance at normal incidence of a relative index: `F0 = ((η − 1)/(η + 1))²`.
pub fn f0_from_eta(eta: f64) -> f64 {
    ((eta - 1.0) / (eta + 1.0)).powi(2)
}

/// The index that gives the normal reflectance `f0`: `η = (1 + √F0)/(1 − √F0)`.
/// `f0` is clamped to [0, 0.9999] so the index stays finite.
pub fn eta_from_f0(f0: f64) -> f64 {
    let s = f0.clamp(0.0, 0.9999).sqrt();
    (1.0 + s) / (1.0 - s)
}

/// Cook and Torrance's colour shift: the reflectance colour moves from `f0` (the
/// material's colour at normal incidence) to the light's colour (white) at grazing
/// incidence, with weight `(Fθ − F0)/(Fπ/2 − F0)` of the exact Fresnel curve of the mean
/// `F0` (`Fπ/2 = 1`).
pub fn colour_shift(f0: Rgb, c: f64) -> Rgb {
    let mean = (f0.x + f0.y + f0.z) / 3.0;
    let mean = mean.clamp(0.0, 0.9999);
    let eta = eta_from_f0(mean);
    let w = ((fresnel(c, eta) - mean) / (1.0 - mean)).clamp(0.0, 1.0);
    f0 + (Rgb::ONE - f0) * w
}

/// How a model gets `F` for a surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fresnel {
    /// Exact Fresnel of a dielectric of index `eta` (grey).
    Dielectric {
        /// Relative refractive index.
        eta: f64,
    },
    /// Exact Fresnel per channel with `η` from each channel's normal reflectance.
    FromF0 {
        /// Normal reflectance per channel.
        f0: Rgb,
    },
    /// Cook and Torrance's colour-shift approximation from the normal reflectance colour.
    ColourShift {
        /// Normal reflectance per channel.
        f0: Rgb,
    },
}

impl Fresnel {
    /// `F` at `c = cos θ`.
    pub fn eval(&self, c: f64) -> Rgb {
        match *self {
            Fresnel::Dielectric { eta } => Rgb::splat(fresnel(c, eta)),
            Fresnel::FromF0 { f0 } => Rgb::new(
                fresnel(c, eta_from_f0(f0.x)),
                fresnel(c, eta_from_f0(f0.y)),
                fresnel(c, eta_from_f0(f0.z)),
            ),
            Fresnel::ColourShift { f0 } => colour_shift(f0, c),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEG: f64 = PI / 180.0;

    /// `∫ D (N·H) dω` over the hemisphere, by the midpoint rule in θ (D depends on θ only).
    fn projected_area(d: &Microfacets) -> f64 {
        let n = 200_000;
        let h = (PI / 2.0) / f64::from(n);
        (0..n)
            .map(|k| {
                let th = (f64::from(k) + 0.5) * h;
                d.eval(th.cos()) * th.cos() * th.sin()
            })
            .sum::<f64>()
            * h
            * 2.0
            * PI
    }

    #[test]
    fn beckmann_matches_its_closed_form_at_30_degrees() {
        // tan² 30° = 1/3, cos⁴ 30° = 9/16; m = 0.5: exp(−4/3) / (π · 0.25 · 9/16).
        let want = (-4.0f64 / 3.0).exp() * 64.0 / (9.0 * PI);
        assert!((beckmann((30.0 * DEG).cos(), 0.5) - want).abs() < 1e-14);
        assert_eq!(
            Microfacets::One(Distribution::Beckmann, 0.5).eval((30.0 * DEG).cos()),
            beckmann((30.0 * DEG).cos(), 0.5)
        );
    }

    #[test]
    fn cook_torrance_beckmann_over_pi_is_a_quarter_of_the_normalised_one() {
        for (deg, m) in [(0.0, 0.2), (20.0, 0.3), (45.0, 0.7)] {
            let c = (deg * DEG).cos();
            let ct = beckmann_cook_torrance(c, m) / PI;
            assert!((ct - beckmann(c, m) / 4.0).abs() < 1e-12 * beckmann(c, m), "{deg} {m}");
        }
        // At α = 0 the Cook–Torrance form is 1/(4m²).
        assert!((beckmann_cook_torrance(1.0, 0.25) - 4.0).abs() < 1e-12);
    }

    #[test]
    fn trowbridge_reitz_matches_its_closed_form_at_45_degrees() {
        // cos² 45° = 1/2, m = 0.5: 0.25 / (π (0.5 · (−0.75) + 1)²) = 0.25 / (π · 0.625²) = 0.64/π.
        let d = Microfacets::One(Distribution::TrowbridgeReitz, 0.5).eval((45.0 * DEG).cos());
        assert!((d - 0.64 / PI).abs() < 1e-14, "{d}");
    }

    #[test]
    fn blinn_forms_peak_at_one_once_the_normalisation_is_removed() {
        for m in [0.1, 0.4, 0.9] {
            assert!(
                (Microfacets::One(Distribution::Beckmann, m).eval(1.0) * PI * m * m - 1.0).abs()
                    < 1e-14
            );
            assert!(
                (Microfacets::One(Distribution::TrowbridgeReitz, m).eval(1.0) * PI * m * m - 1.0)
                    .abs()
                    < 1e-14
            );
        }
        let n = 20.0;
        assert!((Microfacets::Phong(n).eval(1.0) * 2.0 * PI / (n + 2.0) - 1.0).abs() < 1e-14);
    }

    #[test]
    fn gaussian_falls_as_exp_of_minus_alpha_over_m_squared() {
        let d = Microfacets::One(Distribution::Gaussian, 0.3);
        let ratio = d.eval((15.0 * DEG).cos()) / d.eval(1.0);
        let want = (-(15.0 * DEG / 0.3).powi(2)).exp();
        assert!((ratio - want).abs() < 1e-12, "{ratio} {want}");
    }

    #[test]
    fn gaussian_constant_tends_to_one_over_pi_m_squared_for_small_slopes() {
        // For small m, ∫ exp(−α²/m²) α dα · 2π = π m²; the cos·sin/α correction is O(m²).
        let m = 0.02;
        let c = gaussian_constant(m);
        assert!((c * PI * m * m - 1.0).abs() < 1e-3, "{}", c * PI * m * m);
    }

    #[test]
    fn phong_distribution_matches_its_closed_form() {
        // n = 10 at 60°: 12/(2π) · 0.5¹⁰.
        let d = Microfacets::Phong(10.0).eval(0.5);
        assert!((d - 6.0 / PI / 1024.0).abs() < 1e-15);
    }

    #[test]
    fn every_distribution_is_normalised_over_the_hemisphere() {
        let mut all = Vec::new();
        for m in [0.05, 0.1, 0.3, 0.6, 1.0] {
            all.push(Microfacets::One(Distribution::Gaussian, m));
            all.push(Microfacets::One(Distribution::Beckmann, m));
            all.push(Microfacets::One(Distribution::TrowbridgeReitz, m));
        }
        for n in [1.0, 10.0, 100.0, 1000.0] {
            all.push(Microfacets::Phong(n));
        }
        all.push(Microfacets::Sum(vec![
            (0.6, Microfacets::One(Distribution::Beckmann, 0.15)),
            (0.3, Microfacets::One(Distribution::TrowbridgeReitz, 0.5)),
            (0.1, Microfacets::One(Distribution::Gaussian, 0.05)),
        ]));
        for d in &all {
            let a = projected_area(d);
            assert!((a - 1.0).abs() < 1e-4, "{d:?}: ∫ D (N·H) dω = {a}");
        }
    }

    #[test]
    fn distributions_vanish_for_microfacets_facing_away() {
        for d in [
            Microfacets::One(Distribution::Beckmann, 0.3),
            Microfacets::One(Distribution::TrowbridgeReitz, 0.3),
            Microfacets::One(Distribution::Gaussian, 0.3),
        ] {
            assert_eq!(d.eval(0.0), 0.0);
            assert_eq!(d.eval(-0.5), 0.0);
        }
    }

    /// Cosines for N = z, V and L at polar angles `tv`, `tl` (degrees) in one plane,
    /// on opposite sides of N when `opposite`.
    fn cosines(tv: f64, tl: f64, opposite: bool) -> (f64, f64, f64, f64) {
        let v = glam::DVec3::new((tv * DEG).sin(), 0.0, (tv * DEG).cos());
        let s = if opposite { -1.0 } else { 1.0 };
        let l = glam::DVec3::new(s * (tl * DEG).sin(), 0.0, (tl * DEG).cos());
        let h = (v + l).normalize();
        (h.z, v.z, l.z, v.dot(h))
    }

    #[test]
    fn torrance_sparrow_g_matches_closed_forms() {
        // Normal incidence and view: no masking.
        assert_eq!(g_torrance_sparrow(1.0, 1.0, 1.0, 1.0), 1.0);
        // Retro-reflection at 60°: H = V, N·H = N·V = 1/2, V·H = 1 → 2·½·½ = ½.
        let (nh, nv, nl, vh) = cosines(60.0, 60.0, false);
        assert!((g_torrance_sparrow(nh, nv, nl, vh) - 0.5).abs() < 1e-12);
        // V = N, L at 80°: H at 40°, N·H = V·H = cos 40°: G = 2 N·L = 2 cos 80°.
        let (nh, nv, nl, vh) = cosines(0.0, 80.0, false);
        assert!((g_torrance_sparrow(nh, nv, nl, vh) - 2.0 * (80.0 * DEG).cos()).abs() < 1e-12);
        // Mirror configuration at 80°: H = N, the grooves' walls neither mask nor shadow.
        let (nh, nv, nl, vh) = cosines(80.0, 80.0, true);
        assert!((g_torrance_sparrow(nh, nv, nl, vh) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn torrance_sparrow_g_is_symmetric_and_at_most_one() {
        for tv in [0.0, 10.0, 35.0, 60.0, 85.0] {
            for tl in [0.0, 20.0, 45.0, 70.0, 89.0] {
                for opp in [false, true] {
                    let (nh, nv, nl, vh) = cosines(tv, tl, opp);
                    let g = g_torrance_sparrow(nh, nv, nl, vh);
                    let g_swapped = g_torrance_sparrow(nh, nl, nv, vh);
                    assert!((0.0..=1.0).contains(&g));
                    assert_eq!(g, g_swapped);
                }
            }
        }
    }

    #[test]
    fn fresnel_at_normal_incidence_gives_the_thesis_indices() {
        // ((η−1)/(η+1))²: glass 1.5 → 0.04; water 1.33 → (0.33/2.33)²; crown glass 1.52 → (0.52/2.52)².
        assert!((fresnel(1.0, 1.5) - 0.04).abs() < 1e-15);
        assert!((fresnel(1.0, 1.33) - (0.33f64 / 2.33).powi(2)).abs() < 1e-15);
        assert!((fresnel(1.0, 1.33) - 0.020059).abs() < 1e-6);
        assert!((fresnel(1.0, 1.52) - 0.042580).abs() < 1e-6);
        assert!((f0_from_eta(1.5) - 0.04).abs() < 1e-15);
    }

    #[test]
    fn fresnel_matches_the_s_and_p_amplitudes_at_45_degrees() {
        // Independent form: Rs = ((cos i − η cos t)/(cos i + η cos t))², Rp = ((cos t − η cos i)/(cos t + η cos i))².
        for eta in [1.33, 1.5, 1.52, 2.4] {
            let ti: f64 = 45.0 * DEG;
            let tt = (ti.sin() / eta).asin();
            let rs = ((ti.cos() - eta * tt.cos()) / (ti.cos() + eta * tt.cos())).powi(2);
            let rp = ((tt.cos() - eta * ti.cos()) / (tt.cos() + eta * ti.cos())).powi(2);
            let f = fresnel(ti.cos(), eta);
            assert!((f - 0.5 * (rs + rp)).abs() < 1e-14, "η {eta}: {f} vs {}", 0.5 * (rs + rp));
        }
    }

    #[test]
    fn fresnel_is_total_at_grazing_incidence_and_beyond_the_critical_angle() {
        assert!((fresnel(0.0, 1.5) - 1.0).abs() < 1e-15);
        // Inside glass (η = 1/1.5) at 45° > critical angle 41.8°.
        assert_eq!(fresnel((45.0 * DEG).cos(), 1.0 / 1.5), 1.0);
        // Just inside the critical angle it is below 1.
        assert!(fresnel((41.0 * DEG).cos(), 1.0 / 1.5) < 1.0);
    }

    #[test]
    fn fresnel_from_inside_is_fresnel_of_the_inverse_index() {
        for (c, eta) in [(0.9, 1.5), (0.5, 1.33), (0.1, 2.4)] {
            assert_eq!(fresnel(-c, eta), fresnel(c, 1.0 / eta));
        }
        // Inside glass at 60° from the normal: beyond the critical angle.
        assert_eq!(fresnel(-0.5, 1.5), 1.0);
    }

    #[test]
    fn a_materials_shape_and_slope_replace_the_models_where_given() {
        let b = Microfacets::One(Distribution::Beckmann, 0.3);
        assert_eq!(b.with(None, None), b);
        assert_eq!(b.with(None, Some(0.1)), Microfacets::One(Distribution::Beckmann, 0.1));
        let tr = Some(Distribution::TrowbridgeReitz);
        assert_eq!(b.with(tr, None), Microfacets::One(Distribution::TrowbridgeReitz, 0.3));
        let sum = Microfacets::Sum(vec![
            (0.7, Microfacets::One(Distribution::Gaussian, 0.15)),
            (0.3, Microfacets::One(Distribution::Beckmann, 0.5)),
        ]);
        assert_eq!(sum.with(None, Some(0.2)), Microfacets::One(Distribution::Gaussian, 0.2));
        assert_eq!(
            sum.with(tr, None),
            Microfacets::Sum(vec![
                (0.7, Microfacets::One(Distribution::TrowbridgeReitz, 0.15)),
                (0.3, Microfacets::One(Distribution::TrowbridgeReitz, 0.5)),
            ])
        );
        // Phong's n = 2/m² − 2 and back.
        assert_eq!(
            Microfacets::Phong(2.0 / 0.25 - 2.0).with(tr, None),
            Microfacets::One(Distribution::TrowbridgeReitz, 0.5)
        );
        for name in Distribution::NAMES {
            assert_eq!(Distribution::from_name(name).map(|d| d.name()), Some(*name));
        }
    }

    #[test]
    fn eta_from_f0_inverts_f0_from_eta() {
        assert!((eta_from_f0(0.04) - 1.5).abs() < 1e-14);
        for eta in [1.1, 1.33, 1.52, 3.0, 10.0] {
            assert!((eta_from_f0(f0_from_eta(eta)) - eta).abs() < 1e-9 * eta);
        }
    }

    #[test]
    fn colour_shift_runs_from_the_material_colour_to_white() {
        let gold = Rgb::new(1.0, 0.78, 0.34);
        assert!((colour_shift(gold, 1.0) - gold).abs().max_element() < 1e-12);
        assert!((colour_shift(gold, 0.0) - Rgb::ONE).abs().max_element() < 1e-12);
        // In between it follows the exact curve of the mean F0, normalised.
        let copper = Rgb::new(0.4, 0.2, 0.1);
        let mean = 0.7 / 3.0;
        let w = (fresnel(0.2, eta_from_f0(mean)) - mean) / (1.0 - mean);
        assert!(w > 0.1 && w < 0.9, "{w}");
        let want = copper + (Rgb::ONE - copper) * w;
        assert!((colour_shift(copper, 0.2) - want).abs().max_element() < 1e-12);
    }

    #[test]
    fn fresnel_from_f0_reproduces_f0_at_normal_incidence() {
        let f0 = Rgb::new(0.04, 0.5, 0.9);
        let f = Fresnel::FromF0 { f0 }.eval(1.0);
        assert!((f - f0).abs().max_element() < 1e-12);
        assert_eq!(Fresnel::Dielectric { eta: 1.5 }.eval(1.0), Rgb::splat(fresnel(1.0, 1.5)));
    }
}
