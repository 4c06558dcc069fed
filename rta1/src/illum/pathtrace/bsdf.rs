//! The BSDFs of `pathtrace`: evaluation `f(ωo, ωi)`, sampling and densities.
//!
//! ```text
//! diffuse          f = ρ/π                                 ωi ~ cos θi / π
//! rough conductor  f = C F(ωo·h) D(h) G / (4 cos θo cos θi) h ~ visible normals; pdf = D_ωo(h) / (4 ωo·h)
//! coat             f = F(ωo·h) D G / (4 cos θo cos θi) + (1 − F(θi))(1 − F(θo)) ρ/π
//! rough dielectric (Walter et al. 2007), η = ηi/ηo the index ratio across the surface (ωi's over ωo's):
//!   reflection     f = F D G / (4 |cos θo cos θi|),  h = ωo + ωi;  pdf = F D_ωo(h) / (4 |ωo·h|)
//!   transmission   f = (1 − F) D G |ωi·h| |ωo·h| / (|cos θo cos θi| (ωo·h + η ωi·h)²),  h = ωo + η ωi
//!                  pdf = (1 − F) D_ωo(h) η² |ωi·h| / (ωo·h + η ωi·h)²
//! ```
//!
//! The transmission `f` is the radiance form: it carries the `1/η²` scaling of radiance
//! crossing into a denser medium (as Mitsuba's `roughdielectric` in radiance mode). `D`,
//! `G` and the sampled normals come from [`super::vndf`], conductor Fresnel from
//! [`super::conductor`].

use super::conductor::Fresnel;
use super::vndf::Microfacet;
use crate::illum::microfacet::fresnel;
use crate::optics::refract;
use crate::sampling::warps::cosine_hemisphere;
use crate::Rgb;
use glam::DVec3;
use std::f64::consts::PI;

/// A BSDF at one point: a lobe in the frame of the normal `n`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bsdf {
    /// The scattering lobe.
    pub lobe: Lobe,
    /// The frame's normal: facing the incoming ray for reflectors, out of the solid for
    /// dielectrics.
    pub n: DVec3,
}

/// A conductor: its colour, its Fresnel term and its microfacets (α = 0: a mirror).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conductor {
    /// The colour `C`, a factor on the reflectance.
    pub colour: Rgb,
    /// How the reflectance depends on the angle.
    pub fresnel: Fresnel,
    /// The microfacet distribution.
    pub facet: Microfacet,
}

/// The physical lobes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Lobe {
    /// Lambertian.
    Diffuse {
        /// Albedo ρ.
        albedo: Rgb,
    },
    /// A conductor: perfect mirror (α = 0) or rough.
    Conductor(Conductor),
    /// A rough dielectric coat over a Lambertian base.
    Coated {
        /// Albedo of the base.
        albedo: Rgb,
        /// The coat's microfacets.
        facet: Microfacet,
        /// Refractive index of the coat.
        ior: f64,
    },
    /// `ks` · conductor + `kd` · Lambertian of the conductor's colour.
    Mix {
        /// The conductor part (its colour is also the diffuse albedo).
        conductor: Conductor,
        /// Conductor weight.
        ks: f64,
        /// Diffuse weight.
        kd: f64,
    },
    /// A dielectric: smooth (α = 0) or rough.
    Dielectric {
        /// Transmission tint.
        tint: Rgb,
        /// Refractive index inside (outside: 1).
        ior: f64,
        /// The microfacets.
        facet: Microfacet,
    },
}

/// A sampled direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BsdfSample {
    /// The new direction, unit, away from the surface.
    pub wi: DVec3,
    /// `f · |cos θi| / pdf` (for a delta lobe: its weight over its selection probability).
    pub weight: Rgb,
    /// Density per unit solid angle (meaningless for a delta lobe).
    pub pdf: f64,
    /// True when the direction came from a delta (mirror or smooth glass) lobe.
    pub delta: bool,
    /// The factor `(ηi/ηt)²` by which `weight` scales radiance on crossing into a
    /// medium of another index (1 for a reflection).
    pub radiance_scale: f64,
}

impl Bsdf {
    /// True when the BSDF has only delta lobes (no light sampling can find them).
    pub fn is_delta(&self) -> bool {
        match self.lobe {
            Lobe::Conductor(c) => c.facet.is_smooth(),
            Lobe::Dielectric { facet, .. } => facet.is_smooth(),
            Lobe::Mix { conductor, kd, .. } => kd == 0.0 && conductor.facet.is_smooth(),
            _ => false,
        }
    }

    /// The non-delta part of `f(ωo, ωi)` and the density with which [`Bsdf::sample`]
    /// draws `ωi` (unit vectors pointing away from the surface).
    pub fn eval(&self, wo: DVec3, wi: DVec3) -> (Rgb, f64) {
        let n = self.n;
        let (co, ci) = (wo.dot(n), wi.dot(n));
        match self.lobe {
            Lobe::Diffuse { albedo } => {
                if co <= 0.0 || ci <= 0.0 {
                    return (Rgb::ZERO, 0.0);
                }
                (albedo / PI, ci / PI)
            }
            Lobe::Conductor(c) => c.eval(n, wo, wi),
            Lobe::Coated { albedo, facet, ior } => {
                if co <= 0.0 || ci <= 0.0 {
                    return (Rgb::ZERO, 0.0);
                }
                let (g, pdf_s, h) = reflection(&facet, n, wo, wi);
                let spec = if h == DVec3::ZERO { 0.0 } else { fresnel(wo.dot(h), ior) * g };
                let diff = (1.0 - fresnel(ci, ior)) * (1.0 - fresnel(co, ior)) / PI;
                let ps = coat_specular_probability(co, ior, albedo);
                (Rgb::splat(spec) + diff * albedo, ps * pdf_s + (1.0 - ps) * ci / PI)
            }
            Lobe::Mix { conductor, ks, kd } => {
                if co <= 0.0 || ci <= 0.0 || ks + kd <= 0.0 {
                    return (Rgb::ZERO, 0.0);
                }
                let pm = ks / (ks + kd);
                let (fc, pc) = conductor.eval(n, wo, wi);
                (ks * fc + kd * conductor.colour / PI, pm * pc + (1.0 - pm) * ci / PI)
            }
            Lobe::Dielectric { tint, ior, facet } => {
                if facet.is_smooth() || co == 0.0 || ci == 0.0 {
                    return (Rgb::ZERO, 0.0);
                }
                let (f, pdf, through) = rough_dielectric(&facet, n, wo, wi, ior);
                (if through { f * tint } else { Rgb::splat(f) }, pdf)
            }
        }
    }

    /// Draws a direction for `ωo` from the numbers `u_lobe` (which lobe) and `u` (where
    /// in it); `None` when the path ends here (absorbed, a rejected microfacet normal, or
    /// a direction below the surface).
    pub fn sample(&self, wo: DVec3, u_lobe: f64, u: (f64, f64)) -> Option<BsdfSample> {
        let n = self.n;
        let co = wo.dot(n);
        let wi = match self.lobe {
            Lobe::Diffuse { .. } => cosine_hemisphere(n, u),
            Lobe::Conductor(c) => {
                if c.facet.is_smooth() {
                    return Some(mirror(wo, n, c.colour * c.fresnel.eval(co)));
                }
                reflect_out(wo, c.facet.sample(n, wo, u)?)
            }
            Lobe::Coated { albedo, facet, ior } => {
                if u_lobe < coat_specular_probability(co, ior, albedo) {
                    reflect_out(wo, facet.sample(n, wo, u)?)
                } else {
                    cosine_hemisphere(n, u)
                }
            }
            Lobe::Mix { conductor, ks, kd } => {
                let pm = if ks + kd > 0.0 { ks / (ks + kd) } else { return None };
                if u_lobe < pm {
                    if conductor.facet.is_smooth() {
                        let f = conductor.colour * conductor.fresnel.eval(co);
                        return Some(mirror(wo, n, f * ks / pm));
                    }
                    reflect_out(wo, conductor.facet.sample(n, wo, u)?)
                } else {
                    cosine_hemisphere(n, u)
                }
            }
            Lobe::Dielectric { tint, ior, facet } => {
                if facet.is_smooth() {
                    return smooth_dielectric(n, wo, ior, tint, u_lobe);
                }
                let m = facet.sample(n, wo, u)?;
                // Fresnel reads its cosine from outside: positive when ωo is outside.
                let r = fresnel(if co > 0.0 { wo.dot(m) } else { -wo.dot(m) }, ior);
                let wi = if u_lobe < r {
                    reflect_out(wo, m)
                } else {
                    // `m` faces ωo; the index ratio is outside/inside when ωo is outside.
                    let eta = if co > 0.0 { 1.0 / ior } else { ior };
                    refract(-wo, m, eta)?
                };
                // A direction on the wrong side for its event has no density here: the
                // path ends (eval would read it as the other event).
                if (wi.dot(n) * co > 0.0) != (u_lobe < r) {
                    return None;
                }
                wi
            }
        };
        let (f, pdf) = self.eval(wo, wi);
        if pdf.is_nan() || pdf <= 0.0 || f == Rgb::ZERO {
            return None;
        }
        // Rough glass scales transmitted radiance by 1/η'² inside `f` (η' = ηt/ηi).
        let radiance_scale = match self.lobe {
            Lobe::Dielectric { ior, .. } if wi.dot(n) * co < 0.0 => {
                if co > 0.0 {
                    1.0 / (ior * ior)
                } else {
                    ior * ior
                }
            }
            _ => 1.0,
        };
        Some(BsdfSample {
            wi,
            weight: f * wi.dot(n).abs() / pdf,
            pdf,
            delta: false,
            radiance_scale,
        })
    }
}

impl Conductor {
    /// `f` and the sampling density of the rough part (zero for a mirror).
    fn eval(&self, n: DVec3, wo: DVec3, wi: DVec3) -> (Rgb, f64) {
        if self.facet.is_smooth() || wo.dot(n) <= 0.0 || wi.dot(n) <= 0.0 {
            return (Rgb::ZERO, 0.0);
        }
        let (g, pdf, h) = reflection(&self.facet, n, wo, wi);
        if h == DVec3::ZERO {
            return (Rgb::ZERO, 0.0);
        }
        (self.colour * self.fresnel.eval(wo.dot(h)) * g, pdf)
    }
}

/// A delta reflection of weight `weight`.
fn mirror(wo: DVec3, n: DVec3, weight: Rgb) -> BsdfSample {
    BsdfSample { wi: reflect_out(wo, n), weight, pdf: 0.0, delta: true, radiance_scale: 1.0 }
}

/// The probability of sampling the coat rather than the base: the coat's Fresnel
/// reflectance towards `ωo` against the light the base can return, kept in [0.1, 0.9].
fn coat_specular_probability(co: f64, ior: f64, albedo: Rgb) -> f64 {
    let fo = fresnel(co, ior);
    let base = (1.0 - fo) * albedo.max_element();
    (fo / (fo + base).max(1e-12)).clamp(0.1, 0.9)
}

/// `ωo` mirrored about the unit vector `m`: `2(ωo·m)m − ωo`.
pub fn reflect_out(wo: DVec3, m: DVec3) -> DVec3 {
    2.0 * wo.dot(m) * m - wo
}

/// Microfacet reflection without the Fresnel factor: `D G / (4 cos θo cos θi)`, the
/// density of drawing `ωi` by reflecting `ωo` about a sampled normal,
/// `pdf(h) / (4 |ωo·h|)`, and the half vector (zero when there is none). Both
/// directions are above the surface.
fn reflection(facet: &Microfacet, n: DVec3, wo: DVec3, wi: DVec3) -> (f64, f64, DVec3) {
    let h = (wo + wi).normalize_or_zero();
    let (co, ci, ch) = (wo.dot(n), wi.dot(n), h.dot(n));
    if h == DVec3::ZERO || ch <= 0.0 {
        return (0.0, 0.0, DVec3::ZERO);
    }
    let d = facet.d(ch);
    let g = facet.g1(wo, h, n) * facet.g1(wi, h, n);
    (d * g / (4.0 * co * ci), facet.pdf(n, wo, h) / (4.0 * wo.dot(h).abs()), h)
}

/// A rough dielectric (Walter et al. 2007): `f`, the density with which
/// [`Bsdf::sample`] draws `ωi`, and whether `ωi` is on the other side.
fn rough_dielectric(
    facet: &Microfacet,
    n: DVec3,
    wo: DVec3,
    wi: DVec3,
    ior: f64,
) -> (f64, f64, bool) {
    let (co, ci) = (wo.dot(n), wi.dot(n));
    let reflect = co * ci > 0.0;
    // The generalized half vector ωo + η ωi, η the index on ωi's side over ωo's.
    let eta = if reflect {
        1.0
    } else if co > 0.0 {
        ior
    } else {
        1.0 / ior
    };
    let m = wi * eta + wo;
    if m.length_squared() == 0.0 {
        return (0.0, 0.0, !reflect);
    }
    let mut m = m.normalize();
    if m.dot(n) < 0.0 {
        m = -m;
    }
    let (om, im) = (wo.dot(m), wi.dot(m));
    if im * ci <= 0.0 || om * co <= 0.0 {
        return (0.0, 0.0, !reflect);
    }
    let f_r = fresnel(om, ior);
    let d = facet.d(m.dot(n));
    let g = facet.g1(wo, m, n) * facet.g1(wi, m, n);
    let pdf_m = facet.pdf(n, wo, m);
    if reflect {
        let f = d * g * f_r / (4.0 * co * ci).abs();
        let pdf = pdf_m / (4.0 * om.abs()) * f_r;
        (f, pdf, false)
    } else {
        let denom = (om + eta * im) * (om + eta * im);
        let f = d * (1.0 - f_r) * g * (im * om / (denom * ci * co)).abs();
        let pdf = pdf_m * eta * eta * im.abs() / denom * (1.0 - f_r);
        (f, pdf, true)
    }
}

/// Smooth glass: reflect with the Fresnel probability, else refract (TIR has F = 1).
fn smooth_dielectric(n: DVec3, wo: DVec3, ior: f64, tint: Rgb, u: f64) -> Option<BsdfSample> {
    let co = wo.dot(n);
    let (nn, eta_it) = if co > 0.0 { (n, 1.0 / ior) } else { (-n, ior) };
    let f = fresnel(co, ior);
    if u < f {
        return Some(mirror(wo, nn, Rgb::ONE));
    }
    let wi = refract(-wo, nn, eta_it)?;
    // Radiance is scaled by (ηo/ηi)² on crossing, ηo the index on ωo's side: a camera
    // outside glass of index 1.5 sees the radiance inside divided by 1.5².
    let scale = eta_it * eta_it;
    Some(BsdfSample { wi, weight: tint * scale, pdf: 0.0, delta: true, radiance_scale: scale })
}
