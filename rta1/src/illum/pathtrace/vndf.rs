//! The microfacet distributions of `pathtrace` and how it samples them, both by their
//! distribution of visible normals: Trowbridge–Reitz (GGX) as Heitz 2018 ("Sampling the
//! GGX Distribution of Visible Normals", JCGT 7(4)), Beckmann as Heitz and d'Eon 2014
//! ("Importance Sampling Microfacet-Based BSDFs using the Distribution of Visible
//! Normals") with the numerical inversion of pbrt-v3's `BeckmannSample11`.
//!
//! ```text
//! GGX:       D(m) = α² / (π cos⁴θm (α² + tan²θm)²)     Λ(v) = (√(1 + α² tan²θv) − 1) / 2
//! Beckmann:  D(m) = exp(−tan²θm / α²) / (π α² cos⁴θm)   G1(v) = Walter et al. 2007, eq. 27:
//!            a = 1/(α tan θv);  G1 = (3.535 a + 2.181 a²) / (1 + 2.276 a + 2.577 a²) (a < 1.6), else 1
//! Smith:     G1(v, m) = 1/(1 + Λ(v)) when (v·m)(v·n) > 0, else 0;  G = G1(ωo, m) G1(ωi, m)
//! visible normals of ωo:   D_ωo(m) = G1*(ωo, m) |ωo·m| D(m) / |ωo·n|     (the sampling density)
//!   with G1* the exact Smith term: GGX as above; Beckmann 1/(1 + Λ),
//!   Λ = (erf(a) − 1)/2 + exp(−a²)/(2a√π)
//! ```
//!
//! The densities are those of the samplers (up to the inversion's tolerance, 1e-12 in
//! the CDF), so `f cos θi / pdf` is unbiased, and no sampled normal faces away from ωo,
//! which is what keeps rough glass at grazing angles and seen from inside from gaining
//! or losing energy. Beckmann's `G1` in the BSDF is Walter's rational fit, as Mitsuba
//! 3's `MicrofacetDistribution` evaluates it, so the twins compute the same BSDF; its
//! sampling density uses the exact Λ the sampler follows.

use crate::illum::microfacet::{beckmann, trowbridge_reitz};
use glam::DVec3;
use std::f64::consts::PI;

/// Which normal distribution.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Kind {
    /// Trowbridge–Reitz (GGX): the default of `pathtrace`.
    #[default]
    Ggx,
    /// Beckmann.
    Beckmann,
}

/// A microfacet distribution of roughness α; α = 0 is a smooth (delta) surface.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Microfacet {
    /// The distribution.
    pub kind: Kind,
    /// Its roughness α (Beckmann: the RMS slope; GGX: Walter's α).
    pub alpha: f64,
}

impl Microfacet {
    /// Roughness below which a surface is treated as smooth (the density would exceed
    /// what `f64` sampling resolves).
    pub const SMOOTH_BELOW: f64 = 1e-3;

    /// A distribution of `kind`, smooth when `alpha` is below [`Microfacet::SMOOTH_BELOW`].
    pub fn new(kind: Kind, alpha: f64) -> Microfacet {
        Microfacet { kind, alpha: if alpha < Self::SMOOTH_BELOW { 0.0 } else { alpha } }
    }

    /// True for a smooth surface.
    pub fn is_smooth(&self) -> bool {
        self.alpha == 0.0
    }

    /// `D(m)` for `cos_m = m·n`.
    pub fn d(&self, cos_m: f64) -> f64 {
        if cos_m <= 0.0 {
            return 0.0;
        }
        // The crate's one copy of each D (`illum::microfacet`), with m = α.
        match self.kind {
            Kind::Ggx => trowbridge_reitz(cos_m, self.alpha),
            Kind::Beckmann => beckmann(cos_m, self.alpha),
        }
    }

    /// Smith's masking `G1(v, m)` about the normal `n`: zero when `v` sees the back of
    /// the microfacet `m`.
    pub fn g1(&self, v: DVec3, m: DVec3, n: DVec3) -> f64 {
        let cv = v.dot(n);
        if v.dot(m) * cv <= 0.0 {
            return 0.0;
        }
        let c2 = (cv * cv).min(1.0);
        let tan2 = (1.0 - c2) / c2;
        if tan2 == 0.0 {
            return 1.0;
        }
        match self.kind {
            Kind::Ggx => 2.0 / (1.0 + (1.0 + self.alpha * self.alpha * tan2).sqrt()),
            Kind::Beckmann => {
                let a = 1.0 / (self.alpha * tan2.sqrt());
                if a >= 1.6 {
                    1.0
                } else {
                    (3.535 * a + 2.181 * a * a) / (1.0 + 2.276 * a + 2.577 * a * a)
                }
            }
        }
    }

    /// A microfacet normal for the direction `wo` about the normal `n` (world space;
    /// `n` is turned to `wo`'s side first), from the numbers `u`; `None` for a rejected
    /// (back-facing) Beckmann normal. The result faces `wo`'s side of the surface.
    pub fn sample(&self, n: DVec3, wo: DVec3, u: (f64, f64)) -> Option<DVec3> {
        let n = if wo.dot(n) < 0.0 { -n } else { n };
        let (t, b) = crate::sampling::warps::basis(n);
        let local = DVec3::new(wo.dot(t), wo.dot(b), wo.dot(n));
        let m = match self.kind {
            Kind::Ggx => ggx_visible(local, self.alpha, u),
            Kind::Beckmann => beckmann_visible(local, self.alpha, u),
        };
        let m = (m.x * t + m.y * b + m.z * n).normalize();
        (m.dot(wo) > 0.0).then_some(m)
    }

    /// The density with which [`Microfacet::sample`] draws `m` for `wo` about `n`
    /// (per unit solid angle of `m`; `m` on either side, it is turned to `wo`'s).
    pub fn pdf(&self, n: DVec3, wo: DVec3, m: DVec3) -> f64 {
        let co = wo.dot(n);
        if co == 0.0 {
            return 0.0;
        }
        let (n, co) = if co < 0.0 { (-n, -co) } else { (n, co) };
        let m = if m.dot(n) < 0.0 { -m } else { m };
        let om = wo.dot(m);
        if om <= 0.0 {
            return 0.0;
        }
        let cos_m = m.dot(n);
        match self.kind {
            Kind::Ggx => self.g1(wo, m, n) * om * self.d(cos_m) / co,
            Kind::Beckmann => {
                let tan = (1.0 - co * co).max(0.0).sqrt() / co;
                let lambda =
                    if tan == 0.0 { 0.0 } else { beckmann_lambda(1.0 / (self.alpha * tan)) };
                om * self.d(cos_m) / (co * (1.0 + lambda))
            }
        }
    }
}

/// Heitz's visible-normal sample for `v` in the local frame (z up, v.z ≥ 0): stretch
/// `v` to the unit-roughness configuration, sample the projected hemisphere disc
/// (the half of it behind `v` shrunk by (1 + cos θv)/2), lift and unstretch.
fn ggx_visible(v: DVec3, alpha: f64, u: (f64, f64)) -> DVec3 {
    let vh = DVec3::new(alpha * v.x, alpha * v.y, v.z.max(0.0)).normalize();
    let lensq = vh.x * vh.x + vh.y * vh.y;
    let t1 = if lensq > 0.0 { DVec3::new(-vh.y, vh.x, 0.0) / lensq.sqrt() } else { DVec3::X };
    let t2 = vh.cross(t1);
    let r = u.0.sqrt();
    let (s, c) = (2.0 * PI * u.1).sin_cos();
    let p1 = r * c;
    let h = 0.5 * (1.0 + vh.z);
    let p2 = (1.0 - h) * (1.0 - p1 * p1).max(0.0).sqrt() + h * r * s;
    let nh = p1 * t1 + p2 * t2 + (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt() * vh;
    DVec3::new(alpha * nh.x, alpha * nh.y, nh.z.max(1e-12)).normalize()
}

/// Smith's Λ of Beckmann's distribution at `a = 1/(α tan θ)`, exactly.
fn beckmann_lambda(a: f64) -> f64 {
    if a > 6.0 {
        return 0.0;
    }
    0.5 * (-erfc(a)) + (-a * a).exp() / (2.0 * a * PI.sqrt())
}

/// The visible-normal sample of Beckmann's distribution for `v` (local frame, v.z ≥ 0):
/// stretch to α = 1, draw the slopes of the visible normals (Heitz and d'Eon's
/// inversion of the slope CDF, solved by safeguarded Newton steps in the erf domain as
/// pbrt-v3's `BeckmannSample11`), rotate to `v`'s azimuth and unstretch.
fn beckmann_visible(v: DVec3, alpha: f64, u: (f64, f64)) -> DVec3 {
    let vs = DVec3::new(alpha * v.x, alpha * v.y, v.z.max(0.0)).normalize();
    let cos_t = vs.z;
    let (sx, sy) = if cos_t > 0.9999 {
        let r = (-(1.0 - u.0).max(1e-300).ln()).sqrt();
        let (s, c) = (2.0 * PI * u.1).sin_cos();
        (r * c, r * s)
    } else {
        let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
        let tan_t = sin_t / cos_t;
        let cot_t = 1.0 / tan_t;
        let (mut lo, mut hi) = (-1.0, erf(cot_t));
        let x = u.0.clamp(1e-12, 1.0 - 1e-12);
        let theta = cos_t.acos();
        let fit = 1.0 + theta * (-0.876 + theta * (0.4265 - 0.0594 * theta));
        let mut b = hi - (1.0 + hi) * (1.0 - x).powf(fit);
        let inv_sqrt_pi = 1.0 / PI.sqrt();
        let norm = 1.0 / (1.0 + hi + inv_sqrt_pi * tan_t * (-cot_t * cot_t).exp());
        for _ in 0..64 {
            if !(b >= lo && b <= hi) {
                b = 0.5 * (lo + hi);
            }
            let e = erf_inv(b);
            let value = norm * (1.0 + b + inv_sqrt_pi * tan_t * (-e * e).exp()) - x;
            if value.abs() < 1e-12 {
                break;
            }
            if value > 0.0 {
                hi = b;
            } else {
                lo = b;
            }
            b -= value / (norm * (1.0 - e * tan_t));
        }
        (erf_inv(b), erf_inv(2.0 * u.1.clamp(1e-12, 1.0 - 1e-12) - 1.0))
    };
    let phi_len = (vs.x * vs.x + vs.y * vs.y).sqrt();
    let (cp, sp) = if phi_len > 0.0 { (vs.x / phi_len, vs.y / phi_len) } else { (1.0, 0.0) };
    let (rx, ry) = (cp * sx - sp * sy, sp * sx + cp * sy);
    DVec3::new(-alpha * rx, -alpha * ry, 1.0).normalize()
}

/// `erf(x)` to about 1e-15: the series `2/√π e^(−x²) Σ (2x²)ⁿ x / (2n+1)!!` (positive
/// terms, no cancellation) below 3, `1 − erfc` above.
fn erf(x: f64) -> f64 {
    if x < 0.0 {
        return -erf(-x);
    }
    if x >= 3.0 {
        return 1.0 - erfc(x);
    }
    let (mut term, mut sum, x2) = (x, x, 2.0 * x * x);
    for n in 0..200 {
        term *= x2 / f64::from(2 * n + 3);
        sum += term;
        if term < 1e-17 * sum {
            break;
        }
    }
    2.0 / PI.sqrt() * (-x * x).exp() * sum
}

/// `erfc(x)`: `1 − erf` below 3, the continued fraction
/// `e^(−x²)/√π · 1/(x + ½/(x + 1/(x + (3/2)/(x + …))))` (60 levels) above.
fn erfc(x: f64) -> f64 {
    if x < 3.0 {
        return 1.0 - erf(x);
    }
    let mut f = x;
    for k in (1..=60).rev() {
        f = x + f64::from(k) / 2.0 / f;
    }
    (-x * x).exp() / (PI.sqrt() * f)
}

/// The inverse of [`erf`] on (−1, 1): Giles's single-precision approximation
/// ("Approximating the erfinv function", GPU Computing Gems, 2011) refined by three
/// Newton steps on `erf`.
fn erf_inv(y: f64) -> f64 {
    let y = y.clamp(-1.0 + 1e-15, 1.0 - 1e-15);
    let w = -((1.0 - y) * (1.0 + y)).ln();
    let mut x = if w < 5.0 {
        let w = w - 2.5;
        let mut p = 2.810_226_36e-08;
        for c in [
            3.432_739_39e-07,
            -3.523_387_7e-06,
            -4.391_506_54e-06,
            0.000_218_580_87,
            -0.001_253_725_03,
            -0.004_177_681_64,
            0.246_640_727,
            1.501_409_41,
        ] {
            p = c + p * w;
        }
        p * y
    } else {
        let w = w.sqrt() - 3.0;
        let mut p = -0.000_200_214_257;
        for c in [
            0.000_100_950_558,
            0.001_349_343_22,
            -0.003_673_428_44,
            0.005_739_507_73,
            -0.007_622_461_3,
            0.009_438_870_47,
            1.001_674_06,
            2.832_976_82,
        ] {
            p = c + p * w;
        }
        p * y
    };
    for _ in 0..3 {
        let d = 2.0 / PI.sqrt() * (-x * x).exp();
        if d <= 0.0 {
            break;
        }
        x -= (erf(x) - y) / d;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;

    fn dir(theta_deg: f64) -> DVec3 {
        let t = theta_deg.to_radians();
        DVec3::new(t.sin(), 0.0, t.cos())
    }

    /// `∫ D(m) cos θm dm = 1` and the projected area seen from `v`,
    /// `∫ G1(v, m) max(0, v·m) D(m) dm = cos θv` (the visible normals' normalization),
    /// by a midpoint quadrature over the hemisphere.
    #[test]
    fn distributions_are_normalized_and_visible_areas_add_up() {
        for kind in [Kind::Ggx, Kind::Beckmann] {
            for alpha in [0.1, 0.3, 0.6] {
                let f = Microfacet::new(kind, alpha);
                let (nt, np) = (4000, 64);
                let (mut area, mut seen) = (0.0, [0.0; 3]);
                let views = [dir(0.0), dir(60.0), dir(85.0)];
                for a in 0..nt {
                    let th = (f64::from(a) + 0.5) / f64::from(nt) * PI / 2.0;
                    for b in 0..np {
                        let ph = (f64::from(b) + 0.5) / f64::from(np) * 2.0 * PI;
                        let m = DVec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
                        let dw = th.sin() * (PI / 2.0 / f64::from(nt)) * (2.0 * PI / f64::from(np));
                        area += f.d(m.z) * m.z * dw;
                        for (k, v) in views.iter().enumerate() {
                            seen[k] += f.g1(*v, m, DVec3::Z) * v.dot(m).max(0.0) * f.d(m.z) * dw;
                        }
                    }
                }
                assert!((area - 1.0).abs() < 2e-3, "{kind:?} α {alpha}: ∫ D cos = {area}");
                for (k, v) in views.iter().enumerate() {
                    // Beckmann's rational G1 is a fit (Walter: within about 0.4 %).
                    let tol = if kind == Kind::Ggx { 2e-3 } else { 6e-3 };
                    let err = (seen[k] / v.z - 1.0).abs();
                    assert!(err < tol, "{kind:?} α {alpha} view {k}: {} vs {}", seen[k], v.z);
                }
            }
        }
    }

    /// erf against known values, and its inverse against it.
    #[test]
    fn erf_and_its_inverse_are_accurate() {
        for (x, want) in [
            (0.5, 0.520_499_877_813_046_5),
            (1.0, 0.842_700_792_949_714_9),
            (2.0, 0.995_322_265_018_952_7),
            (3.5, 0.999_999_256_901_627_7),
        ] {
            assert!((erf(x) - want).abs() < 1e-14, "erf({x}) = {}", erf(x));
            assert!((erf(-x) + want).abs() < 1e-14);
        }
        assert!((erfc(4.0) - 1.541_725_790_028_002e-8).abs() < 1e-20);
        for y in [-0.999_999, -0.9, -0.3, 0.0, 0.1, 0.7, 0.99, 0.999_999_9] {
            assert!((erf(erf_inv(y)) - y).abs() < 1e-14, "erf(erf_inv({y}))");
        }
    }

    /// The sampler draws normals with the density [`Microfacet::pdf`]: a histogram of
    /// cos θm over 200 000 draws matches the integral of the pdf over each bin.
    #[test]
    fn samples_follow_their_density() {
        let mut rng = Rng::for_pixel(5, 0);
        for kind in [Kind::Ggx, Kind::Beckmann] {
            for (alpha, view) in [(0.3, 40.0), (0.6, 80.0), (0.1, 88.0)] {
                let f = Microfacet::new(kind, alpha);
                let wo = dir(view);
                let bins = 20;
                let mut hist = vec![0.0; bins];
                let n = 200_000;
                for _ in 0..n {
                    if let Some(m) = f.sample(DVec3::Z, wo, (rng.next_f64(), rng.next_f64())) {
                        assert!(m.dot(wo) > 0.0 && m.z > 0.0);
                        hist[((1.0 - m.z) * bins as f64).min(bins as f64 - 1.0) as usize] += 1.0;
                    }
                }
                let (nt, np) = (bins * 100, 256);
                let mut want = vec![0.0; bins];
                for a in 0..nt {
                    let c = 1.0 - (a as f64 + 0.5) / nt as f64;
                    let s = (1.0 - c * c).sqrt();
                    for b in 0..np {
                        let ph = (b as f64 + 0.5) / np as f64 * 2.0 * PI;
                        let m = DVec3::new(s * ph.cos(), s * ph.sin(), c);
                        want[a / 100] += f.pdf(DVec3::Z, wo, m) / nt as f64 * 2.0 * PI / np as f64;
                    }
                }
                for k in 0..bins {
                    let got = hist[k] / n as f64;
                    let sigma = (want[k] / n as f64).sqrt();
                    assert!(
                        (got - want[k]).abs() <= 5.0 * sigma + 2e-3 * want[k] + 1e-5,
                        "{kind:?} α {alpha} view {view}° bin {k}: {got} vs {}",
                        want[k]
                    );
                }
            }
        }
    }
}
