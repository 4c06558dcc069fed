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
//!              inside absorbing glass: β ← β · exp(−σ t) over the segment's length t
//!              after RR_START bounces: survive with q = min(max β / s, 0.95), β ← β / q
//!              (s the product of the glass crossings' radiance scalings (ηi/ηt)²: 1/η²
//!              inside glass of index η, so q looks at β · η² there, as Mitsuba's)
//! ```
//!
//! ## How a scene becomes physical materials
//!
//! `C` is the surface colour; the parameters are the material's (`[[material]]` keys of
//! a TOML scene, glTF and MTL values as their loaders map them; a `.rta` file has none).
//! `roughness` α with `distribution` gives the microfacets: `trowbridge-reitz` (GGX, the
//! default when none is named) or `beckmann` (α = RMS slope, Mitsuba's `alpha`);
//! `gaussian` is read as Beckmann (the Gaussian of slopes, equal to Torrance–Sparrow's
//! Gaussian of angles for small m). α < 10⁻³ is smooth. The conductor Fresnel `F` is
//! `eta` + i `k` (per channel, or a named metal `Al`, `Au`, `Ag`, `Cu` of
//! [`conductor::METALS`]), else the real index `η = (1 + √f0)/(1 − √f0)` of an `f0`,
//! else 1 at every angle; it multiplies `C`.
//!
//! | t | material | BSDF (`pathtrace/bsdf.rs`) |
//! |---|---|---|
//! | 0 | diffuse | Lambertian, albedo ρ = C: `f = C/π` |
//! | 1 | conductor | `C·F(θ)` — a mirror; with α > 0 `f = C·F(ωo·h)·D·G / (4 cos θo cos θi)` |
//! | 2 | coated diffuse | a dielectric coat (index `ior` or 1.5, α = `roughness` or 0.2 — about the thesis's 13° highlight cone) over a Lambertian base: `f = F·D·G/(4 cos θo cos θi) + (1 − F(θi))(1 − F(θo)) C/π` |
//! | 3 | mix | `ks` · the type 1 conductor + `kd` · Lambertian C |
//! | 4 | dielectric | glass of index `ior` inside, 1 (air) outside; exact unpolarized Fresnel, total internal reflection; transmission tinted by C at each crossing and scaled by `(ηi/ηt)²` (radiance); with α > 0 a rough dielectric (Walter et al. 2007) — translucency; `absorption` σ (per unit length, per channel) attenuates light inside by `exp(−σ t)` (Beer–Lambert) |
//!
//! `kd`, `ks` and `shininess` outside type 3, `f0`/`eta`/`k` outside types 1 and 3 and
//! `ior` on types 0, 1 and 3 are not physical parameters of those materials and are not
//! read; `emission` is the emissive-surface work's. The floor is diffuse with its checker
//! colour. The thesis's ambient light `IA` has no physical counterpart (the sky and the
//! interreflections are its physical cause) and is ignored.
//!
//! ## Conventions a twin needs
//!
//! - **Pixels**: box filter — each sample a uniform position in its pixel, the pixel the
//!   plain mean of its samples (Mitsuba: `<rfilter type="box"/>`).
//! - **Lamps**: a lamp of radius r > 0 is a sphere that emits the uniform radiance
//!   `Le = I/r²` from its outside and reflects nothing (a black area light): it is seen
//!   with that radiance by camera and path rays, it blocks path rays, and it blocks the
//!   shadow rays towards the other lamps. A lamp of radius 0 is a point light of radiant
//!   intensity `π I` (W/sr per unit of I), invisible. Both give a white Lambertian surface
//!   facing the lamp at distance d the radiance `I/d²`, the thesis's `(LP·N)/|LP|² · I`,
//!   so the thesis model and this one agree on direct diffuse light.
//! - **Sky**: an environment light at infinity: a ray that leaves the scene brings back
//!   the sky colour as radiance; below the horizon it is the horizon colour (or the
//!   environment map's value there).
//! - **Depth**: `--max-depth D` limits a path to D bounces after the camera's hit: the
//!   vertices 0…D (0 the camera's hit) gather lamp light, and the rays they scatter are
//!   followed only to the lamp or sky they see. It is Mitsuba's `max_depth = D + 2`
//!   (D = 0: direct light only). Without the flag `pathtrace` uses D = 256, and Russian
//!   roulette ends the paths long before (Mitsuba: `max_depth = -1`).
//!
//! - **Area lights, spots and emissive surfaces** ([`crate::scene::lights`]) are
//!   sampled at each vertex too, with the power heuristic against BSDF sampling where
//!   both strategies can find the light; a path that meets an emitter adds its radiance
//!   so weighted (at the last vertex too: an emitter is light the ray sees).
//!
//! Light reaching a point through glass arrives only along sampled paths (no caustics
//! from point lamps, which no path can hit).

mod bsdf;
pub mod conductor;
pub mod vndf;

pub use bsdf::{reflect_out, Bsdf, BsdfSample, Conductor, Lobe};

use super::microfacet::Distribution;
use super::{IlluminationModel, ModelEntry};
use crate::sampling::warps::{cone_pdf, sphere_cone, uniform_cone};
use crate::scene::lights;
use crate::scene::material::{Params, Surface};
use crate::scene::{Lamp, SurfaceHit};
use crate::trace::record::{Layer, Stop};
use crate::trace::{Cast, Context, RayKind};
use crate::Rgb;
use conductor::Fresnel;
use glam::DVec3;
use std::f64::consts::PI;
use vndf::{Kind, Microfacet};

/// The registry's entry: `rta models` lists it, `--model pathtrace` picks it.
pub const ENTRY: ModelEntry = ModelEntry {
    name: "pathtrace",
    section: "§3.7",
    description: "physically based reference: unbiased path tracing, NEE + MIS, Russian roulette; GGX and Beckmann by visible normals",
    create: || Box::new(PathTrace::default()),
};

/// Parameters of the path tracer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathTrace {
    /// Bounces before Russian roulette starts: 5, Mitsuba's `rr_depth`. Starting
    /// after 3 saved little work on the Mitsuba cross-check scenes and cost more in
    /// variance (time to equal error: glass and rough conductors about 20 % longer).
    pub rr_start: u32,
    /// Refractive index of the type 2 coat when the material gives none.
    pub coat_ior: f64,
    /// Roughness α of the type 2 coat when the material gives none.
    pub coat_roughness: f64,
}

impl Default for PathTrace {
    fn default() -> PathTrace {
        PathTrace { rr_start: 5, coat_ior: 1.5, coat_roughness: 0.2 }
    }
}

/// The depth limit `pathtrace` takes when none is given: the largest `--max-depth`.
pub const DEFAULT_MAX_DEPTH: u32 = 256;

/// The material keys the model reads.
pub const PARAMS: &[&str] =
    &["roughness", "distribution", "ior", "f0", "absorption", "eta", "k", "emission"];

impl IlluminationModel for PathTrace {
    fn material_keys(&self) -> &'static [&'static str] {
        PARAMS
    }

    fn shade(&self, first: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
        let mut l = Rgb::ZERO;
        let mut beta = Rgb::ONE;
        // The product of the radiance scalings (ηi/ηt)² of the glass crossings so far:
        // roulette looks at β without them, so that a path inside glass (β shrunk by
        // 1/η², restored on leaving) is not ended for a weight it will get back.
        let mut crossings = 1.0;
        let limit = ctx.max_depth().saturating_sub(ctx.depth());
        let mut hit = *first;
        // The record's names (see `crate::trace::record`): the light gathered at the
        // first hit is its direct light; everything later came along the first bounce,
        // a reflection or a transmission.
        let t = ctx.terms();
        let mut layer = Layer::Diffuse;
        for bounce in 0..=limit {
            let wo = -hit.incident;
            let bsdf = self.bsdf(&hit);
            if !bsdf.is_delta() {
                let lamps = beta * direct(&hit, &bsdf, wo, ctx);
                l += t.vertex(layer, "lamps (NEE)", bounce, lamps);
                let lit = beta * lights::direct(&hit, bsdf.n, |wi| bsdf.eval(wo, wi), ctx);
                l += t.vertex(layer, "lights (NEE)", bounce, lit);
            }
            let (u_lobe, u) = (ctx.sample_1d(), ctx.sample_2d());
            let Some(s) = bsdf.sample(wo, u_lobe, u) else {
                t.path_end(Stop::Absorbed);
                break;
            };
            beta *= s.weight;
            crossings *= s.radiance_scale;
            if beta == Rgb::ZERO || !beta.is_finite() {
                t.path_end(Stop::Absorbed);
                break;
            }
            if bounce + 1 >= self.rr_start {
                let q = (beta.max_element() / crossings).min(0.95);
                if ctx.sample_1d() >= q {
                    t.path_end(Stop::Roulette);
                    break;
                }
                beta /= q;
            }
            let through = s.wi.dot(hit.normal) * wo.dot(hit.normal) < 0.0;
            if bounce == 0 {
                layer = if through { Layer::Transmission } else { Layer::Reflection };
            }
            let kind = match (s.delta, through) {
                (false, _) => RayKind::Scatter,
                (true, true) => RayKind::Refraction,
                (true, false) => RayKind::Reflection,
            };
            // The new segment runs inside the glass when it leaves against the outward
            // normal (refracted in, or reflected inside).
            let sigma = match (bsdf.lobe, hit.params.absorption) {
                (Lobe::Dielectric { .. }, Some(a)) if s.wi.dot(hit.normal) < 0.0 => Some(a),
                _ => None,
            };
            let ray = hit.spawn(s.wi);
            let cast = ctx.cast(&ray, kind);
            if let Some(sigma) = sigma {
                let t = match cast {
                    Cast::Sky => f64::INFINITY,
                    Cast::Lamp(_, t) | Cast::Light(_, t) => t,
                    Cast::Surface(h) => h.t,
                };
                beta *= beer_lambert(sigma, t);
            }
            let vertex = bounce + 1;
            match cast {
                Cast::Sky => {
                    l += t.vertex(layer, "sky", vertex, beta * ctx.sky(s.wi));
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
                    l += t.vertex(layer, "lamp reached (MIS)", vertex, beta * w * emitted(&lamp));
                    break;
                }
                Cast::Light(n, d) => {
                    let e = beta * lights::reached(ctx, n, &ray, d, s.pdf, s.delta);
                    l += t.vertex(layer, "light reached (MIS)", vertex, e);
                    break;
                }
                Cast::Surface(h) => {
                    let e = beta * lights::emitted(ctx, &h, hit.point, s.pdf, s.delta);
                    l += t.vertex(layer, "emission reached (MIS)", vertex, e);
                    // A ray scattered at the last vertex brings only the light it sees.
                    if bounce == limit {
                        t.path_end(Stop::DepthLimit);
                        break;
                    }
                    hit = h;
                }
            }
        }
        l
    }

    fn parameters(&self) -> String {
        format!(
            "max_depth = {DEFAULT_MAX_DEPTH} unless given, rr_start = {}, coat_ior = {}, coat_roughness = {} (NEE + MIS, Russian roulette)",
            self.rr_start, self.coat_ior, self.coat_roughness
        )
    }

    fn lamp_seen(&self, lamp: &Lamp) -> Rgb {
        emitted(lamp)
    }

    fn layers(&self) -> &'static [Layer] {
        &[Layer::Diffuse, Layer::Reflection, Layer::Transmission]
    }

    fn default_max_depth(&self) -> u32 {
        DEFAULT_MAX_DEPTH
    }
}

impl PathTrace {
    /// The physical material at `hit` (see the table in the module documentation).
    pub fn bsdf(&self, hit: &SurfaceHit) -> Bsdf {
        self.bsdf_for(hit.surface, hit.colour, hit.params, hit.facing_normal(), hit.normal)
    }

    /// The material of surface type `surface` with colour `c` and parameters `p`;
    /// `facing` is the normal on the side of the incoming ray, `outward` the normal
    /// pointing out of the solid.
    pub fn bsdf_for(
        &self,
        surface: Surface,
        c: Rgb,
        p: &Params,
        facing: DVec3,
        outward: DVec3,
    ) -> Bsdf {
        let kind = match p.distribution {
            None | Some(Distribution::TrowbridgeReitz) => Kind::Ggx,
            Some(Distribution::Beckmann | Distribution::Gaussian) => Kind::Beckmann,
        };
        let facet = Microfacet::new(kind, p.roughness.unwrap_or(0.0));
        let conductor = Conductor { colour: c, fresnel: conductor_fresnel(p), facet };
        let lobe = match surface {
            Surface::Diffuse => Lobe::Diffuse { albedo: c },
            Surface::Mirror => Lobe::Conductor(conductor),
            Surface::Highlight => Lobe::Coated {
                albedo: c,
                facet: Microfacet::new(kind, p.roughness.unwrap_or(self.coat_roughness)),
                ior: p.ior.unwrap_or(self.coat_ior),
            },
            Surface::Mixed { ks, kd } => Lobe::Mix { conductor, ks: ks.max(0.0), kd: kd.max(0.0) },
            Surface::Transparent { ior } => Lobe::Dielectric { tint: c, ior, facet },
        };
        let n = if matches!(lobe, Lobe::Dielectric { .. }) { outward } else { facing };
        Bsdf { lobe, n }
    }
}

/// The conductor Fresnel term the parameters ask for: `eta`/`k`, else an `f0`'s real
/// index, else none (the colour alone).
fn conductor_fresnel(p: &Params) -> Fresnel {
    match (p.eta, p.k, p.f0) {
        (None, None, None) => Fresnel::Constant,
        (None, None, Some(f0)) => {
            Fresnel::Complex { eta: conductor::eta_from_f0(f0), k: Rgb::ZERO }
        }
        (eta, k, _) => Fresnel::Complex { eta: eta.unwrap_or(Rgb::ONE), k: k.unwrap_or(Rgb::ZERO) },
    }
}

/// `exp(−σ t)` per channel; a channel that does not absorb passes everything, even
/// along an infinite segment.
fn beer_lambert(sigma: Rgb, t: f64) -> Rgb {
    let a = |s: f64| if s > 0.0 { (-s * t).exp() } else { 1.0 };
    Rgb::new(a(sigma.x), a(sigma.y), a(sigma.z))
}

/// The radiance of a lamp's sphere, `Le = I/r²` (zero for a point lamp, which no ray hits).
fn emitted(lamp: &Lamp) -> Rgb {
    if lamp.radius > 0.0 {
        lamp.colour / (lamp.radius * lamp.radius)
    } else {
        Rgb::ZERO
    }
}

/// True when the sphere of a lamp other than number `except` lies across the segment
/// from `origin` along the unit `dir` for `dist`: lamp spheres are opaque to the light
/// of the other lamps.
fn another_lamp_blocks(
    lamps: &[Lamp],
    except: usize,
    origin: DVec3,
    dir: DVec3,
    dist: f64,
) -> bool {
    lamps.iter().enumerate().any(|(j, l)| {
        if j == except || l.radius <= 0.0 {
            return false;
        }
        let oc = l.position - origin;
        let b = dir.dot(oc);
        // The squared distance of the centre from the line, in the stable form.
        let perp = (oc - b * dir).length_squared();
        let r2 = l.radius * l.radius;
        if perp > r2 {
            return false;
        }
        let h = (r2 - perp).sqrt();
        b + h > 0.0 && b - h < dist
    })
}

/// Next-event estimation: light from every lamp reaching `hit`.
fn direct(hit: &SurfaceHit, bsdf: &Bsdf, wo: DVec3, ctx: &mut Context<'_>) -> Rgb {
    let mut l = Rgb::ZERO;
    let lamps = ctx.scene().lamps.len();
    for k in 0..lamps {
        let lamp = ctx.scene().lamps[k];
        let u = ctx.sample_2d();
        let (wi, dist, le) = if lamp.radius > 0.0 {
            let Some((axis, _, cos_max)) = sphere_cone(hit.point, lamp.position, lamp.radius)
            else {
                continue;
            };
            let wi = uniform_cone(axis, cos_max, u);
            let to = lamp.position - hit.point;
            let b = wi.dot(to);
            let dist =
                b - (b * b - to.length_squared() + lamp.radius * lamp.radius).max(0.0).sqrt();
            (wi, dist, Some(cos_max))
        } else {
            let to = lamp.position - hit.point;
            let d = to.length();
            (to / d, d, None)
        };
        let (f, pdf_b) = bsdf.eval(wo, wi);
        if f == Rgb::ZERO
            || another_lamp_blocks(&ctx.scene().lamps, k, hit.point, wi, dist)
            || !ctx.unoccluded(hit, wi, dist)
        {
            continue;
        }
        let cos = wi.dot(bsdf.n).abs();
        l += match le {
            Some(cos_max) => {
                let pdf_l = cone_pdf(cos_max);
                f * cos * emitted(&lamp) * (power_heuristic(pdf_l, pdf_b) / pdf_l)
            }
            None => f * cos * (PI * lamp.colour / (dist * dist)),
        };
    }
    l
}

/// Veach's power heuristic (β = 2) for the strategy of density `a` against `b`.
pub fn power_heuristic(a: f64, b: f64) -> f64 {
    let (a2, b2) = (a * a, b * b);
    if a2 + b2 > 0.0 {
        a2 / (a2 + b2)
    } else {
        0.0
    }
}
