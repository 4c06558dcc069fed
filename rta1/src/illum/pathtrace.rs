//! `pathtrace` — the physically based reference: an unbiased path tracer with
//! next-event estimation (NEE), multiple importance sampling (MIS) and Russian roulette
//! (Kajiya 1986; Veach 1997; the thesis's energy-based models, §3.7, and distributed
//! ray tracing, §3.6.6–3.6.7, carried to their limit).
//!
//! ```text
//! L(x → ωo) = Le + ∫ f(ωo, ωi) L(x ← ωi) |cos θi| dωi          (rendering equation)
//!
//! per vertex:  L += β · Σ_lamps f · |cos θi| · Le / p_lamp · w_lamp        (NEE)
//!              ωi ~ p_bsdf;  β ← β · f |cos θi| / p_bsdf                 (continue)
//!              ray hits a lamp:  L += β · w_bsdf · Le;   escapes: L += β · sky(ωi)
//!              w = p² / (p_lamp² + p_bsdf²)                              (power heuristic)
//!              after RR_START bounces: survive with q = min(max β / s, 0.95), β ← β / q
//!              (s the product of the glass crossings' radiance scalings (ηi/ηt)²: 1/η²
//!              inside glass of index η, so q looks at β · η² there, as Mitsuba's)
//! ```
//!
//! ## How `.rta` surfaces become physical materials
//!
//! | t | material | BSDF |
//! |---|---|---|
//! | 0 | diffuse | Lambertian, albedo ρ = C: `f = C/π` |
//! | 1 | conductor | perfect mirror of reflectance C (`F = C` at all angles); with `roughness` α > 0 a rough conductor, Trowbridge–Reitz (GGX) `D`, separable Smith `G`, `f = C·D·G / (4 cos θo cos θi)` |
//! | 2 | coated diffuse | a GGX dielectric coat (index 1.5, α = `roughness` or 0.2 — about the thesis's 13° highlight cone) over a Lambertian base: `f = F·D·G/(4 cos θo cos θi) + (1 − F(θi))(1 − F(θo)) C/π` |
//! | 3 | mix | `ks` · perfect mirror of reflectance C + `kd` · Lambertian C |
//! | 4 | dielectric | smooth glass of index `ior`, exact unpolarized Fresnel, total internal reflection; transmission tinted by C at each crossing and scaled by `(ηi/ηt)²` (radiance); with `roughness` α > 0 a rough dielectric (Walter et al. 2007) — translucency |
//!
//! The floor is diffuse with its checker colour. **Lamps** are spherical area lights of
//! uniform radiance `Le = I/r²` (radius r > 0), or point lights of radiant intensity
//! `π I` (r = 0): both give a white Lambertian surface facing the lamp at distance d the
//! radiance `I/d²`, the thesis's `(LP·N)/|LP|² · I` term, so the thesis model and this
//! one agree on direct diffuse light and `rta compare` compares like with like. **The
//! sky** is an environment light: a ray that leaves the scene brings back the sky colour
//! as radiance. The thesis's ambient light `IA` has no physical counterpart (the sky
//! and the interreflections are its physical cause) and is ignored.
//!
//! Notes: a camera ray that sees a lamp sphere directly shows the lamp's glow (the
//! tracer's rule, before any model runs); lamp spheres do not block shadow rays to other
//! lamps; light reaching a point through glass arrives only along sampled paths (no
//! caustics from point lamps, which no path can hit). Only Trowbridge–Reitz is
//! implemented (no Beckmann).

use super::{IlluminationModel, ModelEntry};
use crate::optics::refract;
use crate::sampling::warps::{cone_pdf, cosine_hemisphere, sphere_cone, uniform_cone};
use crate::scene::material::Surface;
use crate::scene::{HitId, Lamp, SurfaceHit};
use crate::trace::{Cast, Context, RayKind};
use crate::Rgb;
use glam::DVec3;
use std::f64::consts::PI;

/// The registry's entry: `rta models` lists it, `--model pathtrace` picks it.
pub const ENTRY: ModelEntry = ModelEntry {
    name: "pathtrace",
    section: "§3.7",
    description: "physically based reference: unbiased path tracing, NEE + MIS, Russian roulette",
    create: || Box::new(PathTrace::default()),
};

/// Parameters of the path tracer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathTrace {
    /// Hard limit on the bounces of a path (Russian roulette ends nearly all before).
    pub max_bounces: u32,
    /// Bounces before Russian roulette starts: 5, Mitsuba's `rr_depth`. Starting
    /// after 3 saved little work on the Mitsuba cross-check scenes and cost more in
    /// variance (time to equal error: glass and rough conductors about 20 % longer).
    pub rr_start: u32,
    /// Refractive index of the type 2 coat.
    pub coat_ior: f64,
    /// Roughness α of the type 2 coat when the material gives none.
    pub coat_roughness: f64,
}

impl Default for PathTrace {
    fn default() -> PathTrace {
        PathTrace { max_bounces: 256, rr_start: 5, coat_ior: 1.5, coat_roughness: 0.2 }
    }
}

impl IlluminationModel for PathTrace {
    fn shade(&self, first: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
        let mut l = Rgb::ZERO;
        let mut beta = Rgb::ONE;
        // The product of the radiance scalings (ηi/ηt)² of the glass crossings so far:
        // roulette looks at β without them, so that a path inside glass (β shrunk by
        // 1/η², restored on leaving) is not ended for a weight it will get back.
        let mut crossings = 1.0;
        let mut hit = *first;
        for bounce in 0..self.max_bounces {
            let wo = -hit.incident;
            let bsdf = self.bsdf(&hit, ctx);
            if !bsdf.is_delta() {
                l += beta * direct(&hit, &bsdf, wo, ctx);
            }
            let (u_lobe, u) = (ctx.sample_1d(), ctx.sample_2d());
            let Some(s) = bsdf.sample(wo, u_lobe, u) else { break };
            beta *= s.weight;
            crossings *= s.radiance_scale;
            if beta == Rgb::ZERO || !beta.is_finite() {
                break;
            }
            if bounce + 1 >= self.rr_start {
                let q = (beta.max_element() / crossings).min(0.95);
                if ctx.sample_1d() >= q {
                    break;
                }
                beta /= q;
            }
            let through = s.wi.dot(hit.normal) * wo.dot(hit.normal) < 0.0;
            let kind = match (s.delta, through) {
                (false, _) => RayKind::Scatter,
                (true, true) => RayKind::Refraction,
                (true, false) => RayKind::Reflection,
            };
            let ray = hit.spawn(s.wi);
            match ctx.cast(&ray, kind) {
                Cast::Sky => {
                    l += beta * ctx.sky(s.wi);
                    break;
                }
                Cast::Lamp(n, _) => {
                    let lamp = ctx.scene().lamps[n];
                    let w = if s.delta {
                        1.0
                    } else {
                        sphere_cone(hit.point, lamp.position, lamp.radius)
                            .map_or(1.0, |(_, _, cos_max)| {
                                power_heuristic(s.pdf, cone_pdf(cos_max))
                            })
                    };
                    l += beta * w * emitted(&lamp);
                    break;
                }
                Cast::Surface(h) => hit = h,
            }
        }
        l
    }

    fn parameters(&self) -> String {
        format!(
            "max_bounces = {}, rr_start = {}, coat_ior = {}, coat_roughness = {} (NEE + MIS, Russian roulette)",
            self.max_bounces, self.rr_start, self.coat_ior, self.coat_roughness
        )
    }
}

impl PathTrace {
    /// The physical material at `hit` (see the table in the module documentation).
    pub fn bsdf(&self, hit: &SurfaceHit, ctx: &Context<'_>) -> Bsdf {
        let roughness = match hit.id {
            HitId::Object(n) => ctx
                .scene()
                .objects
                .get(n as usize)
                .map_or(0.0, |o| o.material.params.roughness.unwrap_or(0.0)),
            _ => 0.0,
        };
        self.bsdf_for(hit.surface, hit.colour, roughness, hit.facing_normal(), hit.normal)
    }

    /// The material of surface type `surface` with colour `c` and roughness `alpha`;
    /// `facing` is the normal on the side of the incoming ray, `outward` the normal
    /// pointing out of the solid.
    pub fn bsdf_for(
        &self,
        surface: Surface,
        c: Rgb,
        alpha: f64,
        facing: DVec3,
        outward: DVec3,
    ) -> Bsdf {
        let lobe = match surface {
            Surface::Diffuse => Lobe::Diffuse { albedo: c },
            Surface::Mirror => Lobe::Conductor { reflectance: c, alpha: smooth_below(alpha) },
            Surface::Highlight => Lobe::Coated {
                albedo: c,
                alpha: if alpha > 0.0 { alpha } else { self.coat_roughness },
                ior: self.coat_ior,
            },
            Surface::Mixed { ks, kd } => Lobe::Mix { colour: c, ks: ks.max(0.0), kd: kd.max(0.0) },
            Surface::Transparent { ior } => {
                Lobe::Dielectric { tint: c, ior, alpha: smooth_below(alpha) }
            }
        };
        let n = if matches!(lobe, Lobe::Dielectric { .. }) { outward } else { facing };
        Bsdf { lobe, n }
    }
}

/// A BSDF at one point: a lobe in the frame of the normal `n`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bsdf {
    /// The scattering lobe.
    pub lobe: Lobe,
    /// The frame's normal: facing the incoming ray for reflectors, out of the solid for
    /// dielectrics.
    pub n: DVec3,
}

/// The physical lobes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Lobe {
    /// Lambertian.
    Diffuse {
        /// Albedo ρ.
        albedo: Rgb,
    },
    /// A conductor: perfect mirror (α = 0) or GGX.
    Conductor {
        /// Reflectance `F`, constant over angles.
        reflectance: Rgb,
        /// GGX roughness α (0: smooth).
        alpha: f64,
    },
    /// A GGX dielectric coat over a Lambertian base.
    Coated {
        /// Albedo of the base.
        albedo: Rgb,
        /// Roughness of the coat.
        alpha: f64,
        /// Refractive index of the coat.
        ior: f64,
    },
    /// `ks` · mirror + `kd` · Lambertian, both coloured.
    Mix {
        /// Colour of both parts.
        colour: Rgb,
        /// Mirror weight.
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
        /// GGX roughness α (0: smooth).
        alpha: f64,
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
            Lobe::Conductor { alpha, .. } | Lobe::Dielectric { alpha, .. } => alpha == 0.0,
            Lobe::Mix { kd, .. } => kd == 0.0,
            _ => false,
        }
    }

    /// The non-delta part of `f(ωo, ωi)` and the density with which [`Bsdf::sample`]
    /// draws `ωi` (unit vectors pointing away from the surface).
    pub fn eval(&self, wo: DVec3, wi: DVec3) -> (Rgb, f64) {
        let (co, ci) = (wo.dot(self.n), wi.dot(self.n));
        match self.lobe {
            Lobe::Diffuse { albedo } => {
                if co <= 0.0 || ci <= 0.0 {
                    return (Rgb::ZERO, 0.0);
                }
                (albedo / PI, ci / PI)
            }
            Lobe::Conductor { reflectance, alpha } => {
                if alpha == 0.0 || co <= 0.0 || ci <= 0.0 {
                    return (Rgb::ZERO, 0.0);
                }
                let (f, pdf) = ggx_reflection(self.n, wo, wi, alpha);
                (reflectance * f, pdf)
            }
            Lobe::Coated { albedo, alpha, ior } => {
                if co <= 0.0 || ci <= 0.0 {
                    return (Rgb::ZERO, 0.0);
                }
                let h = (wo + wi).normalize();
                let (g, pdf_s) = ggx_reflection(self.n, wo, wi, alpha);
                let spec = fresnel(wo.dot(h), ior) * g;
                let diff = (1.0 - fresnel(ci, ior)) * (1.0 - fresnel(co, ior)) / PI;
                let ps = coat_specular_probability(co, ior, albedo);
                (Rgb::splat(spec) + diff * albedo, ps * pdf_s + (1.0 - ps) * ci / PI)
            }
            Lobe::Mix { colour, ks, kd } => {
                if co <= 0.0 || ci <= 0.0 || kd == 0.0 {
                    return (Rgb::ZERO, 0.0);
                }
                (kd * colour / PI, kd / (ks + kd) * ci / PI)
            }
            Lobe::Dielectric { tint, ior, alpha } => {
                if alpha == 0.0 || co == 0.0 || ci == 0.0 {
                    return (Rgb::ZERO, 0.0);
                }
                let (f, pdf, through) = rough_dielectric(self.n, wo, wi, ior, alpha);
                (if through { f * tint } else { Rgb::splat(f) }, pdf)
            }
        }
    }

    /// Draws a direction for `ωo` from the numbers `u_lobe` (which lobe) and `u` (where
    /// in it); `None` when the path ends here (absorbed, or a direction below the
    /// surface).
    pub fn sample(&self, wo: DVec3, u_lobe: f64, u: (f64, f64)) -> Option<BsdfSample> {
        let n = self.n;
        let co = wo.dot(n);
        let mirror = |weight: Rgb| BsdfSample {
            wi: reflect_out(wo, n),
            weight,
            pdf: 0.0,
            delta: true,
            radiance_scale: 1.0,
        };
        let wi = match self.lobe {
            Lobe::Diffuse { .. } => cosine_hemisphere(n, u),
            Lobe::Conductor { reflectance, alpha } => {
                if alpha == 0.0 {
                    return Some(mirror(reflectance));
                }
                reflect_out(wo, local_to_world(n, sample_ggx(alpha, u)))
            }
            Lobe::Coated { albedo, alpha, ior } => {
                if u_lobe < coat_specular_probability(co, ior, albedo) {
                    reflect_out(wo, local_to_world(n, sample_ggx(alpha, u)))
                } else {
                    cosine_hemisphere(n, u)
                }
            }
            Lobe::Mix { colour, ks, kd } => {
                let pm = if ks + kd > 0.0 { ks / (ks + kd) } else { return None };
                if u_lobe < pm {
                    return Some(mirror(colour * ks / pm));
                }
                cosine_hemisphere(n, u)
            }
            Lobe::Dielectric { tint, ior, alpha } => {
                if alpha == 0.0 {
                    return smooth_dielectric(n, wo, ior, tint, u_lobe);
                }
                let m = local_to_world(n, sample_ggx(alpha, u));
                let r = fresnel(wo.dot(m), ior);
                // A direction on the wrong side for its event has no density here: the
                // path ends (eval would read it as the other event).
                let wi = if u_lobe < r {
                    reflect_out(wo, m)
                } else {
                    let entering = wo.dot(m) > 0.0;
                    let (mm, eta) = if entering { (m, 1.0 / ior) } else { (-m, ior) };
                    refract(-wo, mm, eta)?
                };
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

/// Fresnel reflectance of a dielectric interface for unpolarized light (exact):
/// `cos_i` is measured on the side the light arrives from when positive, from inside
/// when negative; `eta = ηt/ηi` for light arriving from outside.
pub fn fresnel(cos_i: f64, eta: f64) -> f64 {
    let (c, eta) = if cos_i < 0.0 { (-cos_i, 1.0 / eta) } else { (cos_i, eta) };
    let c = c.min(1.0);
    let sin2_t = (1.0 - c * c) / (eta * eta);
    if sin2_t >= 1.0 {
        return 1.0;
    }
    let ct = (1.0 - sin2_t).sqrt();
    let r_par = (eta * c - ct) / (eta * c + ct);
    let r_perp = (c - eta * ct) / (c + eta * ct);
    0.5 * (r_par * r_par + r_perp * r_perp)
}

/// The Trowbridge–Reitz (GGX) normal distribution `D(m) = α² / (π ((m·n)²(α² − 1) + 1)²)`.
pub fn ggx_d(cos_m: f64, alpha: f64) -> f64 {
    if cos_m <= 0.0 {
        return 0.0;
    }
    let a2 = alpha * alpha;
    let t = cos_m * cos_m * (a2 - 1.0) + 1.0;
    a2 / (PI * t * t)
}

/// Smith's masking for GGX, `G1(v) = 2 / (1 + √(1 + α² tan²θv))`, zero when `v` sees
/// the back of the microfacet `m`.
pub fn ggx_g1(v: DVec3, m: DVec3, n: DVec3, alpha: f64) -> f64 {
    let cv = v.dot(n);
    if v.dot(m) * cv <= 0.0 {
        return 0.0;
    }
    let c2 = cv * cv;
    let tan2 = (1.0 - c2).max(0.0) / c2;
    2.0 / (1.0 + (1.0 + alpha * alpha * tan2).sqrt())
}

/// The radiance of a lamp's sphere, `Le = I/r²` (zero for a point lamp, which no ray hits).
fn emitted(lamp: &Lamp) -> Rgb {
    if lamp.radius > 0.0 {
        lamp.colour / (lamp.radius * lamp.radius)
    } else {
        Rgb::ZERO
    }
}

/// Next-event estimation: light from every lamp reaching `hit`.
fn direct(hit: &SurfaceHit, bsdf: &Bsdf, wo: DVec3, ctx: &mut Context<'_>) -> Rgb {
    let mut l = Rgb::ZERO;
    let lamps = ctx.scene().lamps.len();
    for k in 0..lamps {
        let lamp = ctx.scene().lamps[k];
        let u = ctx.sample_2d();
        if lamp.radius > 0.0 {
            let Some((axis, _, cos_max)) = sphere_cone(hit.point, lamp.position, lamp.radius)
            else {
                continue;
            };
            let wi = uniform_cone(axis, cos_max, u);
            let (f, pdf_b) = bsdf.eval(wo, wi);
            if f == Rgb::ZERO {
                continue;
            }
            let to = lamp.position - hit.point;
            let b = wi.dot(to);
            let dist =
                b - (b * b - to.length_squared() + lamp.radius * lamp.radius).max(0.0).sqrt();
            if !ctx.unoccluded(hit, wi, dist) {
                continue;
            }
            let pdf_l = cone_pdf(cos_max);
            l +=
                f * wi.dot(bsdf.n).abs() * emitted(&lamp) * (power_heuristic(pdf_l, pdf_b) / pdf_l);
        } else {
            let to = lamp.position - hit.point;
            let d2 = to.length_squared();
            let wi = to / d2.sqrt();
            let (f, _) = bsdf.eval(wo, wi);
            if f == Rgb::ZERO || !ctx.unoccluded(hit, wi, d2.sqrt()) {
                continue;
            }
            l += f * wi.dot(bsdf.n).abs() * (PI * lamp.colour / d2);
        }
    }
    l
}

/// Veach's power heuristic (β = 2) for the strategy of density `a` against `b`.
fn power_heuristic(a: f64, b: f64) -> f64 {
    let (a2, b2) = (a * a, b * b);
    if a2 + b2 > 0.0 {
        a2 / (a2 + b2)
    } else {
        0.0
    }
}

/// Roughness below which a microfacet surface is treated as smooth (the GGX density
/// would exceed what `f64` sampling resolves).
fn smooth_below(alpha: f64) -> f64 {
    if alpha < 1e-3 {
        0.0
    } else {
        alpha
    }
}

/// The probability of sampling the coat rather than the base: the coat's Fresnel
/// reflectance towards `ωo` against the light the base can return, kept in [0.1, 0.9].
fn coat_specular_probability(co: f64, ior: f64, albedo: Rgb) -> f64 {
    let fo = fresnel(co, ior);
    let base = (1.0 - fo) * albedo.max_element();
    (fo / (fo + base).max(1e-12)).clamp(0.1, 0.9)
}

/// `ωo` mirrored about the unit vector `m`: `2(ωo·m)m − ωo`.
fn reflect_out(wo: DVec3, m: DVec3) -> DVec3 {
    2.0 * wo.dot(m) * m - wo
}

/// A GGX microfacet normal in the local frame (z = normal), distributed as
/// `D(m) cos θm`: `tan²θm = α² u / (1 − u)`.
fn sample_ggx(alpha: f64, u: (f64, f64)) -> DVec3 {
    let tan2 = alpha * alpha * u.0 / (1.0 - u.0).max(1e-300);
    let cos_t = 1.0 / (1.0 + tan2).sqrt();
    let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
    let phi = 2.0 * PI * u.1;
    DVec3::new(sin_t * phi.cos(), sin_t * phi.sin(), cos_t)
}

fn local_to_world(n: DVec3, v: DVec3) -> DVec3 {
    let (t, b) = crate::sampling::warps::basis(n);
    (v.x * t + v.y * b + v.z * n).normalize()
}

/// GGX reflection without the Fresnel factor: `D G / (4 cos θo cos θi)` and the density
/// of drawing `ωi` by reflecting `ωo` about a normal drawn from `D(m) cos θm`,
/// `D(m) cos θm / (4 |ωo·m|)`. Both directions are above the surface.
fn ggx_reflection(n: DVec3, wo: DVec3, wi: DVec3, alpha: f64) -> (f64, f64) {
    let h = (wo + wi).normalize_or_zero();
    let (co, ci, ch) = (wo.dot(n), wi.dot(n), h.dot(n));
    if h == DVec3::ZERO || ch <= 0.0 {
        return (0.0, 0.0);
    }
    let d = ggx_d(ch, alpha);
    let g = ggx_g1(wo, h, n, alpha) * ggx_g1(wi, h, n, alpha);
    (d * g / (4.0 * co * ci), d * ch / (4.0 * wo.dot(h).abs()))
}

/// A rough dielectric (Walter et al. 2007, as pbrt-v4's `DielectricBxDF`): `f`, the
/// density with which [`Bsdf::sample`] draws `ωi`, and whether `ωi` is on the other side.
fn rough_dielectric(n: DVec3, wo: DVec3, wi: DVec3, ior: f64, alpha: f64) -> (f64, f64, bool) {
    let (co, ci) = (wo.dot(n), wi.dot(n));
    let reflect = co * ci > 0.0;
    // The generalized half vector ηi ωo + ηt ωi, with etap = ηt/ηi for ωo's side.
    let etap = if reflect {
        1.0
    } else if co > 0.0 {
        ior
    } else {
        1.0 / ior
    };
    let m = wi * etap + wo;
    if m.length_squared() == 0.0 {
        return (0.0, 0.0, !reflect);
    }
    let mut m = m.normalize();
    if m.dot(n) < 0.0 {
        m = -m;
    }
    let (om, im) = (wo.dot(m), wi.dot(m));
    if im * ci < 0.0 || om * co < 0.0 {
        return (0.0, 0.0, !reflect);
    }
    let f_r = fresnel(om, ior);
    let d = ggx_d(m.dot(n), alpha);
    let g = ggx_g1(wo, m, n, alpha) * ggx_g1(wi, m, n, alpha);
    let pdf_m = d * m.dot(n);
    if reflect {
        let f = d * g * f_r / (4.0 * co * ci).abs();
        let pdf = pdf_m / (4.0 * om.abs()) * f_r;
        (f, pdf, false)
    } else {
        let denom = (im + om / etap) * (im + om / etap);
        let f = d * (1.0 - f_r) * g * (im * om / (denom * ci * co)).abs() / (etap * etap);
        let pdf = pdf_m * im.abs() / denom * (1.0 - f_r);
        (f, pdf, true)
    }
}

/// Smooth glass: reflect with the Fresnel probability, else refract (TIR has F = 1).
fn smooth_dielectric(n: DVec3, wo: DVec3, ior: f64, tint: Rgb, u: f64) -> Option<BsdfSample> {
    let co = wo.dot(n);
    let (nn, eta_it) = if co > 0.0 { (n, 1.0 / ior) } else { (-n, ior) };
    let f = fresnel(co, ior);
    if u < f {
        return Some(BsdfSample {
            wi: reflect_out(wo, nn),
            weight: Rgb::ONE,
            pdf: 0.0,
            delta: true,
            radiance_scale: 1.0,
        });
    }
    let wi = refract(-wo, nn, eta_it)?;
    // Radiance is scaled by (ηo/ηi)² on crossing, ηo the index on ωo's side: a camera
    // outside glass of index 1.5 sees the radiance inside divided by 1.5².
    let scale = eta_it * eta_it;
    Some(BsdfSample { wi, weight: tint * scale, pdf: 0.0, delta: true, radiance_scale: scale })
}
