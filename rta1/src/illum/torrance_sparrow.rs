//! Blinn's physically based specular term after Torrance and Sparrow (thesis §3.6.1,
//! §2.3.7).
//!
//! ```text
//! Is = D G F / (N·V)                                      Blinn, §3.6.1
//!
//! I  = ka IA C + Σn π Sn In/|LPn|² (N·Ln) [ kd C/π + ks D G F / (4 (N·Ln)(N·V)) ]
//! ```
//!
//! D is selectable ([`Microfacets`]: Gaussian, Beckmann, Trowbridge–Reitz, Phong, or
//! a weighted sum for several scales of roughness), G is Torrance and Sparrow's
//! ([`g_torrance_sparrow`]) and F exact Fresnel (from η, or from F0 per channel) or
//! Cook and Torrance's colour shift ([`ConductorFresnel`]), evaluated at `c = V·H`.
//!
//! **From Blinn's form to a BRDF.** With the normalised D of [`microfacet`](super::microfacet),
//! `ks D G F / (4 (N·L)(N·V))` is a bidirectional reflectance: times `(N·L)` and the
//! light arriving, it is Blinn's `D G F / (N·V)` up to the constant `1/4` (the
//! Jacobian of the half vector), so its hemisphere energy can be checked (§3.7.4,
//! test below). The light arriving from lamp n is `π Sn In / |LPn|²` so that the
//! diffuse part `kd C/π` equals the thesis's Lambert term (see the crate's
//! [`illum`](super) docs, "Lamps as energy").
//!
//! **Smooth surfaces** (mirrors and glass) have microfacets too small to resolve: their
//! lobe (the `polished` D) gives the lamps' glints, and the light of the mirror and
//! refraction directions is traced, weighted by `F(N·V)` and `1 − F(N·V)`.
//!
//! | type | kd | ks | D | F | traced |
//! |---|---|---|---|---|---|
//! | 0 diffuse | 1 | 0 (not evaluated) | — | — | — |
//! | 1 mirror | 0 | 1 | `polished` | conductor, F0 = C | mirror · F |
//! | 2 highlights | 1 | 1 | `distribution` | dielectric, η = `plastic_eta` | — |
//! | 3 mixed | kd | ks | `distribution` | conductor, F0 = C | — |
//! | 4 transparent | 0 | 1 | `polished` | dielectric, η = the surface's | mirror · F, refraction · (1 − F) C |
//!
//! A material's `kd` and `ks` replace the weights, its `roughness` and `distribution`
//! the slope and shape of the type's D ([`Microfacets::with`]), its `f0` the F (exact
//! from F0 per channel, or the colour shift, as for conductors).

use super::microfacet::{g_torrance_sparrow, Distribution, Fresnel, Microfacets};
use super::terms::{fresnel_branches, lamp_light, relative_eta, view};
use super::{IlluminationModel, ModelEntry};
use crate::scene::material::Surface;
use crate::scene::SurfaceHit;
use crate::trace::record::Layer;
use crate::trace::Context;
use crate::Rgb;
use glam::DVec3;
use std::f64::consts::PI;

/// How conductors (mirrors, mixed surfaces) get F from their colour.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ConductorFresnel {
    /// Exact Fresnel per channel, with η from the channel's F0 (k taken as 0).
    #[default]
    Exact,
    /// Cook and Torrance's colour-shift approximation.
    ColourShift,
}

/// The registry's entry: `rta models` lists it, `--model torrance-sparrow` picks it.
pub const ENTRY: ModelEntry = ModelEntry {
    name: "torrance-sparrow",
    section: "§3.6.1, §2.3.7",
    description: "Blinn's physically based specular D·G·F/(N·V), Beckmann D",
    create: || Box::new(TorranceSparrow::default()),
};

/// The registry's entry for `--model torrance-sparrow-gaussian`.
pub const GAUSSIAN: ModelEntry = ModelEntry {
    name: "torrance-sparrow-gaussian",
    section: "§3.6.1, §2.3.7.2",
    description: "torrance-sparrow with Torrance–Sparrow's Gaussian D",
    create: || {
        Box::new(TorranceSparrow::with(
            Microfacets::One(Distribution::Gaussian, 0.3),
            Microfacets::One(Distribution::Gaussian, 0.05),
        ))
    },
};

/// The registry's entry for `--model torrance-sparrow-trowbridge-reitz`.
pub const TROWBRIDGE_REITZ: ModelEntry = ModelEntry {
    name: "torrance-sparrow-trowbridge-reitz",
    section: "§3.6.1",
    description: "torrance-sparrow with Trowbridge–Reitz's D",
    create: || {
        Box::new(TorranceSparrow::with(
            Microfacets::One(Distribution::TrowbridgeReitz, 0.3),
            Microfacets::One(Distribution::TrowbridgeReitz, 0.05),
        ))
    },
};

/// The registry's entry for `--model torrance-sparrow-multiscale`.
pub const MULTISCALE: ModelEntry = ModelEntry {
    name: "torrance-sparrow-multiscale",
    section: "§2.3.7.2",
    description: "torrance-sparrow with a weighted sum of two Beckmann D (two scales of roughness)",
    create: || {
        Box::new(TorranceSparrow::with(
            Microfacets::Sum(vec![
                (0.7, Microfacets::One(Distribution::Beckmann, 0.15)),
                (0.3, Microfacets::One(Distribution::Beckmann, 0.5)),
            ]),
            Microfacets::One(Distribution::Beckmann, 0.05),
        ))
    },
};

/// Parameters of the Torrance–Sparrow model.
#[derive(Clone, Debug, PartialEq)]
pub struct TorranceSparrow {
    /// Ambient coefficient `ka` (default 1).
    pub ka: f64,
    /// D of rough surfaces, types 2 and 3 (default Beckmann, m = 0.3).
    pub distribution: Microfacets,
    /// D of smooth surfaces, types 1 and 4 (default Beckmann, m = 0.05).
    pub polished: Microfacets,
    /// F of conductors (default exact).
    pub conductor_fresnel: ConductorFresnel,
    /// Refractive index of type-2 surfaces (default 1.5, a plastic).
    pub plastic_eta: f64,
}

impl Default for TorranceSparrow {
    fn default() -> TorranceSparrow {
        TorranceSparrow::with(
            Microfacets::One(Distribution::Beckmann, 0.3),
            Microfacets::One(Distribution::Beckmann, 0.05),
        )
    }
}

/// One surface's reflectance: the weights, colour, D and F of its lobe.
#[derive(Clone, Copy, Debug)]
pub struct Lobe<'a> {
    /// Diffuse weight.
    pub kd: f64,
    /// Specular weight.
    pub ks: f64,
    /// Surface colour `C`.
    pub colour: Rgb,
    /// Microfacet distribution.
    pub d: &'a Microfacets,
    /// Fresnel term.
    pub f: Fresnel,
}

impl Lobe<'_> {
    /// The BRDF `kd C/π + ks D G F / (4 (N·L)(N·V))` for unit `n`, `l` (to the light)
    /// and `v` (to the viewer); 0 unless both are above the surface.
    pub fn brdf(&self, n: DVec3, l: DVec3, v: DVec3) -> Rgb {
        let (diffuse, specular) = self.brdf_parts(n, l, v);
        diffuse + specular
    }

    /// The BRDF's diffuse part `kd C/π` and specular part `ks D G F / (4 (N·L)(N·V))`.
    pub fn brdf_parts(&self, n: DVec3, l: DVec3, v: DVec3) -> (Rgb, Rgb) {
        let (nl, nv) = (n.dot(l), n.dot(v));
        if nl <= 0.0 || nv <= 0.0 {
            return (Rgb::ZERO, Rgb::ZERO);
        }
        let diffuse = self.kd * self.colour / PI;
        if self.ks > 0.0 {
            let h = (l + v).normalize();
            let (nh, vh) = (n.dot(h), v.dot(h));
            let dg = self.d.eval(nh) * g_torrance_sparrow(nh, nv, nl, vh);
            (diffuse, self.ks * dg * self.f.eval(vh) / (4.0 * nl * nv))
        } else {
            (diffuse, Rgb::ZERO)
        }
    }
}

impl TorranceSparrow {
    /// The model with D `distribution` for rough and `polished` for smooth surfaces,
    /// other parameters at their defaults.
    pub fn with(distribution: Microfacets, polished: Microfacets) -> TorranceSparrow {
        TorranceSparrow {
            ka: 1.0,
            distribution,
            polished,
            conductor_fresnel: ConductorFresnel::Exact,
            plastic_eta: 1.5,
        }
    }

    fn conductor(&self, f0: Rgb) -> Fresnel {
        match self.conductor_fresnel {
            ConductorFresnel::Exact => Fresnel::FromF0 { f0 },
            ConductorFresnel::ColourShift => Fresnel::ColourShift { f0 },
        }
    }

    /// The lobe of a surface type (the table above) for the hit, with the material's
    /// `kd`, `ks`, `roughness`, `distribution` and `f0` where it gives them, and whether
    /// the surface is smooth (traces its mirror and refraction directions). Microfacets
    /// the material makes of the model's are kept in `own`.
    pub fn lobe<'a>(
        &'a self,
        hit: &SurfaceHit,
        own: &'a mut Option<Microfacets>,
    ) -> (Lobe<'a>, bool) {
        let c = hit.colour;
        let p = hit.params;
        let smooth = matches!(hit.surface, Surface::Mirror | Surface::Transparent { .. });
        let base = if smooth { &self.polished } else { &self.distribution };
        let d: &Microfacets = if p.distribution.is_some() || p.roughness.is_some() {
            own.insert(base.with(p.distribution, p.roughness))
        } else {
            base
        };
        let lobe = |kd: f64, ks: f64, f: Fresnel| Lobe {
            kd: p.kd.unwrap_or(kd),
            ks: p.ks.unwrap_or(ks),
            colour: c,
            d,
            f: p.f0.map_or(f, |f0| self.conductor(f0)),
        };
        let lobe = match hit.surface {
            Surface::Diffuse => lobe(1.0, 0.0, Fresnel::Dielectric { eta: 1.0 }),
            Surface::Mirror => lobe(0.0, 1.0, self.conductor(c)),
            Surface::Highlight => lobe(1.0, 1.0, Fresnel::Dielectric { eta: self.plastic_eta }),
            Surface::Mixed { ks, kd } => lobe(kd, ks, self.conductor(c)),
            Surface::Transparent { ior } => {
                lobe(0.0, 1.0, Fresnel::Dielectric { eta: relative_eta(hit, ior) })
            }
        };
        (lobe, smooth)
    }
}

/// The material keys the model reads (see [`TorranceSparrow::lobe`]).
pub const PARAMS: &[&str] = &["kd", "ks", "roughness", "distribution", "f0"];

impl IlluminationModel for TorranceSparrow {
    fn material_keys(&self) -> &'static [&'static str] {
        PARAMS
    }

    fn shade(&self, hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
        let mut own = None;
        let (lobe, smooth) = self.lobe(hit, &mut own);
        let n = hit.facing_normal();
        let v = view(hit);
        let t = ctx.terms();
        let mut i = if lobe.kd > 0.0 {
            t.add(Layer::Ambient, "ambient", self.ka * ctx.scene().ambient * hit.colour)
        } else {
            Rgb::ZERO
        };
        ctx.for_each_lamp(hit, |light| {
            let (diffuse, specular) = lobe.brdf_parts(n, light.dir, v);
            let e = (n.dot(light.dir) * PI) * lamp_light(&light);
            i += t.lamp(Layer::Diffuse, "diffuse", light.index, diffuse * e);
            i += t.lamp(Layer::Highlight, "specular", light.index, specular * e);
        });
        if smooth {
            i += fresnel_branches(hit, lobe.f.eval(n.dot(v)), ctx);
        }
        i
    }

    fn layers(&self) -> &'static [Layer] {
        &[Layer::Ambient, Layer::Diffuse, Layer::Highlight, Layer::Reflection, Layer::Transmission]
    }

    fn parameters(&self) -> String {
        format!(
            "ka = {}, D = {}, polished D = {}, conductor F = {:?}, plastic η = {}, G = Torrance–Sparrow",
            self.ka, self.distribution, self.polished, self.conductor_fresnel, self.plastic_eta
        )
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The directional albedo `∫ f(l, v) (N·l) dω_l` over the hemisphere, for N = z and
    /// v at polar angle `theta_v`, integrated over the half vector
    /// (`dω_l = 4 (v·h) dω_h`) on a grid dense near h = N where the lobe peaks.
    pub(crate) fn albedo(f: &dyn Fn(DVec3, DVec3, DVec3) -> Rgb, theta_v: f64) -> Rgb {
        let n = DVec3::Z;
        let v = DVec3::new(theta_v.sin(), 0.0, theta_v.cos());
        let (nu, nphi) = (800, 180);
        let mut sum = Rgb::ZERO;
        for a in 0..nu {
            // θ_h = (π/2) u², dθ = π u du.
            let u = (f64::from(a) + 0.5) / f64::from(nu);
            let th = 0.5 * PI * u * u;
            let dth = PI * u / f64::from(nu);
            for b in 0..nphi {
                let ph = (f64::from(b) + 0.5) / f64::from(nphi) * 2.0 * PI;
                let h = DVec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
                let vh = v.dot(h);
                if vh <= 0.0 {
                    continue;
                }
                let l = 2.0 * vh * h - v;
                let nl = l.dot(n);
                if nl <= 0.0 {
                    continue;
                }
                let dw_h = th.sin() * dth * (2.0 * PI / f64::from(nphi));
                sum += f(n, l, v) * nl * 4.0 * vh * dw_h;
            }
        }
        sum
    }

    pub(crate) const ANGLES: [f64; 6] = [0.0, 20.0, 45.0, 60.0, 75.0, 88.0];
    pub(crate) const SLOPES: [f64; 5] = [0.05, 0.1, 0.3, 0.6, 1.0];

    #[test]
    fn the_albedo_integrator_finds_one_for_a_white_lambertian_surface() {
        let d = Microfacets::One(Distribution::Beckmann, 0.3);
        let lobe =
            Lobe { kd: 1.0, ks: 0.0, colour: Rgb::ONE, d: &d, f: Fresnel::Dielectric { eta: 1.5 } };
        for deg in ANGLES {
            let a = albedo(&|n, l, v| lobe.brdf(n, l, v), deg.to_radians());
            assert!((a.x - 1.0).abs() < 1e-3, "{deg}°: {a}");
        }
    }

    #[test]
    fn hemisphere_energy_never_exceeds_one_for_any_d_slope_or_incidence() {
        let mut worst: f64 = 0.0;
        for m in SLOPES {
            let ds = [
                Microfacets::One(Distribution::Gaussian, m),
                Microfacets::One(Distribution::Beckmann, m),
                Microfacets::One(Distribution::TrowbridgeReitz, m),
                Microfacets::Sum(vec![
                    (0.7, Microfacets::One(Distribution::Beckmann, m)),
                    (0.3, Microfacets::One(Distribution::Beckmann, 2.0 * m)),
                ]),
            ];
            for d in &ds {
                // Worst case: all light reflected by the facets (F = 1), no diffuse part;
                // and a plastic: kd + ks = 1 with F of glass.
                let mirror = Lobe {
                    kd: 0.0,
                    ks: 1.0,
                    colour: Rgb::ONE,
                    d,
                    f: Fresnel::ColourShift { f0: Rgb::ONE },
                };
                let plastic = Lobe {
                    kd: 0.5,
                    ks: 0.5,
                    colour: Rgb::ONE,
                    d,
                    f: Fresnel::Dielectric { eta: 1.5 },
                };
                for deg in ANGLES {
                    for lobe in [mirror, plastic] {
                        let a =
                            albedo(&|n, l, v| lobe.brdf(n, l, v), deg.to_radians()).max_element();
                        worst = worst.max(a);
                        assert!(a <= 1.0 + 1e-3, "{d:?} at {deg}°: energy {a}");
                    }
                }
            }
        }
        assert!(
            worst > 0.9,
            "the grid reaches the mirror limit, where the energy is close to 1: {worst}"
        );
    }
}
