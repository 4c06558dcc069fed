//! Cook and Torrance's energy formulation (thesis §3.7.1–3.7.4).
//!
//! ```text
//! I   = ka IA Ra + Σn In dωn (N·Ln) (kd Rd + ks Rbd)
//! Rd  = C / π,   Ra = π Rd = C
//! Rbd = D G F / (π (N·Ln)(N·V))
//! D   = exp(−(tan α / m)²) / (4 m² cos⁴ α)        Beckmann, Cook–Torrance form
//! G   = Torrance–Sparrow,   F = colour shift (Cook–Torrance)
//! ```
//!
//! The model works with energy, not intensity: a lamp of intensity `In` seen from the
//! point under the solid angle `dωn ≈ A cos / r²` delivers `In dωn` per unit area
//! facing it. For the thesis's point lamps, whose intensity already falls as `1/|LP|²`,
//! `In dωn = π Sn In / |LPn|²` (see [`illum`](super) "Lamps as energy"): with it
//! `kd Rd` gives the thesis's Lambert term and the two models agree on diffuse
//! surfaces. The Fresnel term uses Cook and Torrance's colour shift from the
//! reflectance colour at normal incidence, which makes a metal's highlight take the
//! metal's colour and whiten towards grazing angles.
//!
//! Energy balance (§3.7.4): `∫ (kd Rd + ks Rbd) cos θ dω ≤ 1` when `kd + ks = 1` — the
//! test below integrates it over a grid of slopes and incidences.
//!
//! Smooth surfaces (mirrors and glass) trace their mirror and refraction directions,
//! weighted by F(N·V), as in [`torrance_sparrow`](super::torrance_sparrow):
//!
//! | type | kd | ks | m | F0 (colour shift) | traced |
//! |---|---|---|---|---|---|
//! | 0 diffuse | 1 | 0 (not evaluated) | — | — | — |
//! | 1 mirror | 0 | 1 | `m_polished` | C (a polished conductor) | mirror · F |
//! | 2 highlights | 1 | 1 | `m` | `plastic_f0` | — |
//! | 3 mixed | kd | ks | `m` | C | — |
//! | 4 transparent | 0 | 1 | `m_polished` | from η: ((η−1)/(η+1))², exact F | mirror · F, refraction · (1 − F) C |
//!
//! A material's `kd` and `ks` replace the weights, its `roughness` the slope `m`, its
//! `distribution` the shape of D (Beckmann in Cook and Torrance's own form, any other
//! as `π/4` times the normalised D), its `f0` the F (colour shift from it).

use super::microfacet::{
    beckmann_cook_torrance, f0_from_eta, g_torrance_sparrow, Distribution, Fresnel,
};
use super::terms::{fresnel_branches, lamp_light, relative_eta, view};
use super::{IlluminationModel, ModelEntry};
use crate::scene::material::Surface;
use crate::scene::SurfaceHit;
use crate::trace::record::Layer;
use crate::trace::Context;
use crate::Rgb;
use glam::DVec3;
use std::f64::consts::PI;

/// The registry's entry: `rta models` lists it, `--model cook-torrance` picks it.
pub const ENTRY: ModelEntry = ModelEntry {
    name: "cook-torrance",
    section: "§3.7",
    description: "energy formulation: Rbd = D G F / (π (N·L)(N·V)), Beckmann D, colour-shift F",
    create: || Box::new(CookTorrance::default()),
};

/// Parameters of the Cook–Torrance model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CookTorrance {
    /// Ambient coefficient `ka` (default 1).
    pub ka: f64,
    /// Beckmann slope `m` of rough surfaces, types 2 and 3 (default 0.3).
    pub m: f64,
    /// Slope of smooth surfaces, types 1 and 4 (default 0.05).
    pub m_polished: f64,
    /// Normal reflectance of type-2 surfaces (default 0.04, a plastic of η = 1.5).
    pub plastic_f0: f64,
}

impl Default for CookTorrance {
    fn default() -> CookTorrance {
        CookTorrance { ka: 1.0, m: 0.3, m_polished: 0.05, plastic_f0: 0.04 }
    }
}

/// One surface's reflectance in the Cook–Torrance model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CtLobe {
    /// Diffuse weight `kd`.
    pub kd: f64,
    /// Specular weight `ks`.
    pub ks: f64,
    /// Surface colour `C` (so `Rd = C/π`).
    pub colour: Rgb,
    /// Shape of D (Beckmann in Cook and Torrance's paper).
    pub d: Distribution,
    /// Slope `m` of D.
    pub m: f64,
    /// Fresnel term.
    pub f: Fresnel,
}

impl CtLobe {
    /// D in Cook and Torrance's form, `π/4` times the normalised one: their own
    /// formula for Beckmann (§3.7.3), the normalised D of another shape scaled.
    fn d_ct(&self, cos_a: f64) -> f64 {
        match self.d {
            Distribution::Beckmann => beckmann_cook_torrance(cos_a, self.m),
            other => PI / 4.0 * other.eval(cos_a, self.m),
        }
    }

    /// `kd Rd + ks Rbd` for unit `n`, `l` (to the light) and `v` (to the viewer).
    pub fn brdf(&self, n: DVec3, l: DVec3, v: DVec3) -> Rgb {
        let (diffuse, specular) = self.brdf_parts(n, l, v);
        diffuse + specular
    }

    /// The BRDF's diffuse part `kd Rd` and specular part `ks Rbd`.
    pub fn brdf_parts(&self, n: DVec3, l: DVec3, v: DVec3) -> (Rgb, Rgb) {
        let (nl, nv) = (n.dot(l), n.dot(v));
        if nl <= 0.0 || nv <= 0.0 {
            return (Rgb::ZERO, Rgb::ZERO);
        }
        let diffuse = self.kd * self.colour / PI;
        if self.ks > 0.0 {
            let h = (l + v).normalize();
            let (nh, vh) = (n.dot(h), v.dot(h));
            let dg = self.d_ct(nh) * g_torrance_sparrow(nh, nv, nl, vh);
            (diffuse, self.ks * dg * self.f.eval(vh) / (PI * nl * nv))
        } else {
            (diffuse, Rgb::ZERO)
        }
    }
}

impl CookTorrance {
    /// The lobe of the hit's surface type (the table above), with the material's `kd`,
    /// `ks`, `roughness`, `distribution` and `f0` (colour shift) where it gives them, and
    /// whether it is smooth.
    pub fn lobe(&self, hit: &SurfaceHit) -> (CtLobe, bool) {
        let c = hit.colour;
        let p = hit.params;
        let lobe = |kd: f64, ks: f64, m: f64, f: Fresnel| CtLobe {
            kd: p.kd.unwrap_or(kd),
            ks: p.ks.unwrap_or(ks),
            colour: c,
            d: p.distribution.unwrap_or_default(),
            m: p.roughness.unwrap_or(m),
            f: p.f0.map_or(f, |f0| Fresnel::ColourShift { f0 }),
        };
        match hit.surface {
            Surface::Diffuse => {
                (lobe(1.0, 0.0, self.m, Fresnel::ColourShift { f0: Rgb::ZERO }), false)
            }
            Surface::Mirror => {
                (lobe(0.0, 1.0, self.m_polished, Fresnel::ColourShift { f0: c }), true)
            }
            Surface::Highlight => (
                lobe(1.0, 1.0, self.m, Fresnel::ColourShift { f0: Rgb::splat(self.plastic_f0) }),
                false,
            ),
            Surface::Mixed { ks, kd } => {
                (lobe(kd, ks, self.m, Fresnel::ColourShift { f0: c }), false)
            }
            Surface::Transparent { ior } => {
                let eta = relative_eta(hit, ior);
                debug_assert!(f0_from_eta(eta) >= 0.0);
                (lobe(0.0, 1.0, self.m_polished, Fresnel::Dielectric { eta }), true)
            }
        }
    }
}

/// The material keys the model reads (see [`CookTorrance::lobe`]).
pub const PARAMS: &[&str] = &["kd", "ks", "roughness", "distribution", "f0"];

impl IlluminationModel for CookTorrance {
    fn material_keys(&self) -> &'static [&'static str] {
        PARAMS
    }

    fn shade(&self, hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
        let (lobe, smooth) = self.lobe(hit);
        let n = hit.facing_normal();
        let v = view(hit);
        // Ra = π Rd = C.
        let t = ctx.terms();
        let mut i = if lobe.kd > 0.0 {
            t.add(Layer::Ambient, "ambient", self.ka * ctx.scene().ambient * hit.colour)
        } else {
            Rgb::ZERO
        };
        ctx.for_each_lamp(hit, |light| {
            let in_dw = PI * lamp_light(&light);
            let (diffuse, specular) = lobe.brdf_parts(n, light.dir, v);
            let e = in_dw * n.dot(light.dir);
            i += t.lamp(Layer::Diffuse, "diffuse", light.index, e * diffuse);
            i += t.lamp(Layer::Highlight, "specular", light.index, e * specular);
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
            "ka = {}, m = {}, m_polished = {}, plastic_f0 = {}, D = Beckmann (Cook–Torrance form), G = Torrance–Sparrow, F = colour shift",
            self.ka, self.m, self.m_polished, self.plastic_f0
        )
    }
}

#[cfg(test)]
mod tests {
    use super::super::microfacet::Microfacets;
    use super::super::torrance_sparrow::tests::{albedo, ANGLES, SLOPES};
    use super::super::torrance_sparrow::Lobe;
    use super::*;

    #[test]
    fn hemisphere_energy_never_exceeds_one_over_a_grid_of_slopes_and_incidences() {
        let mut worst: f64 = 0.0;
        for m in SLOPES {
            for deg in ANGLES {
                for (kd, ks, f0) in [
                    (0.0, 1.0, Rgb::ONE),
                    (0.5, 0.5, Rgb::splat(0.04)),
                    (0.3, 0.7, Rgb::new(1.0, 0.78, 0.34)),
                ] {
                    let lobe = CtLobe {
                        kd,
                        ks,
                        colour: Rgb::ONE,
                        d: Distribution::Beckmann,
                        m,
                        f: Fresnel::ColourShift { f0 },
                    };
                    let a = albedo(&|n, l, v| lobe.brdf(n, l, v), deg.to_radians()).max_element();
                    worst = worst.max(a);
                    assert!(a <= 1.0 + 1e-3, "m {m} at {deg}° (kd {kd}, ks {ks}): energy {a}");
                }
            }
        }
        assert!(worst > 0.9, "{worst}");
    }

    #[test]
    fn rbd_equals_the_normalised_microfacet_brdf_for_every_distribution() {
        // D_CT/π = D/4, so Cook and Torrance's Rbd is Torrance–Sparrow's BRDF: their own
        // Beckmann formula, and any other shape a material names.
        let f = Fresnel::ColourShift { f0: Rgb::new(0.9, 0.6, 0.3) };
        for shape in [Distribution::Beckmann, Distribution::Gaussian, Distribution::TrowbridgeReitz]
        {
            let d = Microfacets::One(shape, 0.25);
            let ct = CtLobe { kd: 0.0, ks: 1.0, colour: Rgb::ONE, d: shape, m: 0.25, f };
            let ts = Lobe { kd: 0.0, ks: 1.0, colour: Rgb::ONE, d: &d, f };
            let n = DVec3::Z;
            for (l, v) in [
                (DVec3::new(0.3, 0.1, 1.0), DVec3::new(-0.2, 0.0, 1.0)),
                (DVec3::new(1.0, 0.0, 0.4), DVec3::new(-1.0, 0.2, 0.5)),
            ] {
                let (l, v) = (l.normalize(), v.normalize());
                let (a, b) = (ct.brdf(n, l, v), ts.brdf(n, l, v));
                assert!(
                    (a - b).abs().max_element() < 1e-12 * a.max_element(),
                    "{shape:?}: {a} {b}"
                );
            }
        }
    }
}
