//! Hall and Greenberg's model (thesis §3.6.4–3.6.5), with Kay and Greenberg's
//! absorption and Hall's adaptive depth control.
//!
//! ```text
//! I = ka C IA + kd C Σn Sn (N·Ln) In
//!   + ks [ Fr Ir Ar^d + Σn Sn (N·Hn)^n  Fr In ]
//!   + kt [ Ft It At^d + Σn Sn (N·H'n)^n' Ft In ]
//! ```
//!
//! `In` is lamp n's light at the point (`In/|LPn|²`, the thesis's attenuation). `Fr`
//! is the Fresnel reflectance — exact for glass, Cook and Torrance's colour shift from
//! the surface colour for conductors — at `N·V` for the traced mirror ray `Ir` and at
//! `V·H` for the highlights; `Ft = 1 − Fr`. The second sum is the *incoherent
//! transmission* highlight: lamps behind a transparent surface, seen through it, with
//! `H'` the normal of a microfacet that refracts the lamp's light towards the viewer,
//! `H' ∝ −(nv V + nl L)` (`nv`, `nl` the indices on the viewer's and the lamp's side).
//!
//! **Absorption** (Kay–Greenberg): inside a transparent object light is attenuated by
//! `A^d`, `d` the path length in the material. Here `A` is the object's colour per
//! [`Hall::absorption_length`]: a hit seen from inside a glass multiplies the light it
//! sends back by `C^(t / absorption_length)`, `t` the length of the ray that found it —
//! that is `Ar^d` or `At^d` of the branch that travelled through the glass. (So glass is
//! coloured by absorption, not by multiplying `It` by `C`.)
//!
//! **Adaptive depth** (§3.6.5): every branch carries the product of the weights
//! (`ks Fr`, `kt Ft`) along its path; when it falls below [`Hall::min_weight`] — the
//! colour resolution of the output, 1/256 — the branch is not traced. This assumes, as
//! Hall does, that intensities do not exceed 1. Because Hall's rule bounds each branch
//! but not their sum (a glass splits every path in two), a sample drops branches only
//! while the weights it has dropped sum to less than `min_weight`
//! ([`Context::drop_branch`]). On `scenes/mirrors.rta` at 120 × 90, Hall's rule alone
//! differs from a depth-64 render by up to 1.66/256 in a pixel; with the sum bounded,
//! by 0.88/256, tracing 122,925 rays instead of 1,287,657 (test in `tests/models.rs`). `--stats` reports the rays saved; `min_weight = 0` traces down
//! to the fixed depth limit.
//!
//! | type | kd | ks | kt | F | traced |
//! |---|---|---|---|---|---|
//! | 0 diffuse | 1 | 0 (not evaluated) | 0 | — | — |
//! | 1 mirror | 0 | 1, n = `n_polished` | 0 | colour shift, F0 = C | mirror |
//! | 2 highlights | 1 | 1 (highlights only), n = `n` | 0 | colour shift, F0 = `glossy_f0` | — |
//! | 3 mixed | kd | ks, n = `n` | 0 | colour shift, F0 = C | mirror |
//! | 4 transparent | 0 | 1, n = `n_polished` | 1, n' = `n_transmission` | exact, η of the surface | mirror, refraction |
//!
//! A material's keys replace these (see [`PARAMS`]): `kd`, `ks`, `shininess` (n),
//! `f0` (F = colour shift from it), `ior` (F = exact dielectric, for a surface that is
//! not transparent) and `absorption` (`A^d = e^(−a d)`).

use super::microfacet::{fresnel, Fresnel};
use super::terms::{lamp_light, relative_eta, seen_from_inside, smooth_branches, view};
use super::{IlluminationModel, ModelEntry};
use crate::scene::material::Surface;
use crate::scene::SurfaceHit;
use crate::trace::record::Layer;
use crate::trace::Context;
use crate::Rgb;
use glam::DVec3;

/// The registry's entry: `rta models` lists it, `--model hall` picks it.
pub const ENTRY: ModelEntry = ModelEntry {
    name: "hall",
    section: "§3.6.4–3.6.5",
    description: "Hall–Greenberg: Fresnel-weighted reflection/transmission, transmission highlights, absorption, adaptive depth",
    create: || Box::new(Hall::default()),
};

/// Parameters of the Hall–Greenberg model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hall {
    /// Ambient coefficient `ka` (default 1).
    pub ka: f64,
    /// Highlight exponent of highlight and mixed surfaces (default 50).
    pub n: f64,
    /// Highlight exponent of mirrors and glass (default 300).
    pub n_polished: f64,
    /// Exponent `n'` of the incoherent transmission highlight (default 300).
    pub n_transmission: f64,
    /// Normal reflectance of type-2 surfaces, a glossy paint (default 0.3).
    pub glossy_f0: f64,
    /// Adaptive depth: branches whose path weight falls below this are not traced
    /// (default 1/256, an 8-bit output's resolution; 0 disables it).
    pub min_weight: f64,
    /// Length of glass over which light keeps the fraction `C` of itself (default 1).
    pub absorption_length: f64,
}

impl Default for Hall {
    fn default() -> Hall {
        Hall {
            ka: 1.0,
            n: 50.0,
            n_polished: 300.0,
            n_transmission: 300.0,
            glossy_f0: 0.3,
            min_weight: 1.0 / 256.0,
            absorption_length: 1.0,
        }
    }
}

/// The normal `H'` of a microfacet that refracts light from the lamp direction `l`
/// (in the medium of index `nl`) into the viewer's direction `v` (index `nv`):
/// `H' ∝ −(nv V + nl L)`, turned to the side of `n`; zero when `nv V + nl L` is zero.
pub fn transmission_half_vector(v: DVec3, l: DVec3, nv: f64, nl: f64, n: DVec3) -> DVec3 {
    let h = -(nv * v + nl * l).normalize_or_zero();
    if h.dot(n) < 0.0 {
        -h
    } else {
        h
    }
}

/// Coefficients of one surface type.
struct Coefficients {
    kd: f64,
    ks: f64,
    kt: f64,
    n: f64,
    f: Fresnel,
    mirror: bool,
}

/// The material keys the model reads: `kd`, `ks` and `shininess` (`n`) replace the
/// type's; `f0` makes F Cook and Torrance's colour shift from it, `ior` (of a surface
/// that is not transparent, without `f0`) the exact Fresnel of a dielectric of that
/// index; `absorption` a, per unit length and channel, makes glass absorb `e^(−a d)`
/// instead of `C^d`.
pub const PARAMS: &[&str] = &["kd", "ks", "shininess", "ior", "f0", "absorption"];

impl Hall {
    fn coefficients(&self, hit: &SurfaceHit) -> Coefficients {
        let mut k = self.type_coefficients(hit);
        let p = hit.params;
        k.kd = p.kd.unwrap_or(k.kd);
        k.ks = p.ks.unwrap_or(k.ks);
        k.n = p.shininess.unwrap_or(k.n);
        if let Some(f0) = p.f0 {
            k.f = Fresnel::ColourShift { f0 };
        } else if let Some(eta) = p.ior {
            k.f = Fresnel::Dielectric { eta };
        }
        k
    }

    fn type_coefficients(&self, hit: &SurfaceHit) -> Coefficients {
        let c = hit.colour;
        let shift = |f0| Fresnel::ColourShift { f0 };
        let (n, np) = (self.n, self.n_polished);
        match hit.surface {
            Surface::Diffuse => {
                Coefficients { kd: 1.0, ks: 0.0, kt: 0.0, n, f: shift(Rgb::ZERO), mirror: false }
            }
            Surface::Mirror => {
                Coefficients { kd: 0.0, ks: 1.0, kt: 0.0, n: np, f: shift(c), mirror: true }
            }
            Surface::Highlight => Coefficients {
                kd: 1.0,
                ks: 1.0,
                kt: 0.0,
                n,
                f: shift(Rgb::splat(self.glossy_f0)),
                mirror: false,
            },
            Surface::Mixed { ks, kd } => {
                Coefficients { kd, ks, kt: 0.0, n, f: shift(c), mirror: true }
            }
            Surface::Transparent { ior } => Coefficients {
                kd: 0.0,
                ks: 1.0,
                kt: 1.0,
                n: np,
                f: Fresnel::Dielectric { eta: relative_eta(hit, ior) },
                mirror: true,
            },
        }
    }
}

impl IlluminationModel for Hall {
    fn material_keys(&self) -> &'static [&'static str] {
        PARAMS
    }

    fn shade(&self, hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
        let k = self.coefficients(hit);
        let n = hit.facing_normal();
        let v = view(hit);
        let c = hit.colour;
        let t = ctx.terms();
        let mark = t.mark();
        let mut i = if k.kd > 0.0 {
            t.add(Layer::Ambient, "ambient", self.ka * c * ctx.scene().ambient)
        } else {
            Rgb::ZERO
        };
        if k.kd > 0.0 || k.ks > 0.0 {
            ctx.for_each_lamp(hit, |light| {
                let e = lamp_light(&light);
                if k.kd > 0.0 {
                    let d = k.kd * c * n.dot(light.dir).max(0.0) * e;
                    i += t.lamp(Layer::Diffuse, "diffuse", light.index, d);
                }
                if k.ks > 0.0 {
                    let h = (light.dir + v).normalize_or_zero();
                    let s = k.ks * n.dot(h).max(0.0).powf(k.n) * k.f.eval(v.dot(h)) * e;
                    i += t.lamp(Layer::Highlight, "highlight", light.index, s);
                }
            });
        }
        let fr = k.f.eval(n.dot(v));
        let ior = match hit.surface {
            Surface::Transparent { ior } => Some(ior),
            _ => None,
        };
        if let (true, Some(ior)) = (k.kt > 0.0, ior) {
            // Incoherent transmission: lamps on the far side, seen through the surface.
            let eta = relative_eta(hit, ior);
            let (nv, nl) = if hit.normal.dot(hit.incident) < 0.0 { (1.0, ior) } else { (ior, 1.0) };
            let n_exp = self.n_transmission;
            ctx.for_each_lamp_behind(hit, |light| {
                let h = transmission_half_vector(v, light.dir, nv, nl, n);
                let ft = 1.0 - fresnel(v.dot(h).abs(), eta);
                let s = k.kt * n.dot(h).max(0.0).powf(n_exp) * ft * lamp_light(&light);
                i += t.lamp(Layer::Highlight, "transmission highlight", light.index, s);
            });
        }
        let wr = if k.mirror { k.ks * fr } else { Rgb::ZERO };
        let wt = if k.kt > 0.0 { k.kt * (Rgb::ONE - fr) } else { Rgb::ZERO };
        i += smooth_branches(hit, wr, wt, ior, self.min_weight, ctx);
        if seen_from_inside(hit) {
            // A^d: the light crossed hit.t of the material to get back to the previous point.
            let kept = if let Some(a) = hit.params.absorption {
                let d = hit.t;
                Rgb::new((-a.x * d).exp(), (-a.y * d).exp(), (-a.z * d).exp())
            } else if self.absorption_length > 0.0 {
                let d = hit.t / self.absorption_length;
                Rgb::new(c.x.powf(d), c.y.powf(d), c.z.powf(d))
            } else {
                Rgb::ONE
            };
            if kept != Rgb::ONE {
                i *= kept;
                t.scale_since(mark, kept);
            }
        }
        i
    }

    fn layers(&self) -> &'static [Layer] {
        &[Layer::Ambient, Layer::Diffuse, Layer::Highlight, Layer::Reflection, Layer::Transmission]
    }

    fn parameters(&self) -> String {
        format!(
            "ka = {}, n = {}, n_polished = {}, n_transmission = {}, glossy_f0 = {}, min_weight = {}, absorption_length = {}",
            self.ka, self.n, self.n_polished, self.n_transmission, self.glossy_f0, self.min_weight, self.absorption_length
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Camera;
    use crate::optics::refract;
    use crate::primitives::quadric::Sphere;
    use crate::primitives::Primitive;
    use crate::scene::{Object, Scene};
    use crate::trace::{Frame, RayCounts, RayKind, Tracer};
    use std::sync::Mutex;

    /// Records, at each hit, the depth, the path weight, and at depth 0 the answers of
    /// five `drop_branch(0.001, 1/256)` calls; then traces one branch of weight 0.5.
    #[derive(Default)]
    struct Probe(Mutex<Vec<(u32, f64, Vec<bool>)>>);

    impl IlluminationModel for Probe {
        fn shade(&self, hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
            let drops = if ctx.depth() == 0 {
                (0..5).map(|_| ctx.drop_branch(0.001, 1.0 / 256.0)).collect()
            } else {
                Vec::new()
            };
            if let Ok(mut log) = self.0.lock() {
                log.push((ctx.depth(), ctx.weight(), drops));
            }
            if ctx.depth() == 0 {
                ctx.trace_weighted(hit.spawn(hit.facing_normal()), RayKind::Reflection, 0.5);
            }
            Rgb::ZERO
        }
    }

    #[test]
    fn branch_weights_multiply_and_drops_stop_once_their_sum_would_reach_the_threshold() {
        // The eye inside a large sphere: every ray hits it.
        let scene = Scene {
            camera: Camera::thesis(DVec3::ZERO, DVec3::Y, 1.0),
            objects: vec![Object {
                shape: Primitive::Sphere(Sphere { centre: DVec3::ZERO, radius: 10.0 }),
                ..Default::default()
            }],
            ..Default::default()
        };
        let probe = Probe::default();
        let mut counts = RayCounts::default();
        Tracer::new(&scene, &probe, 5).pixel(
            0,
            0,
            Frame { width: 1, height: 1, spp: 1, seed: 0 },
            &mut counts,
        );
        let log = probe.0.lock().map(|l| l.clone()).unwrap_or_default();
        // 0.001, 0.002, 0.003 stay below 1/256 = 0.0039; a fourth would reach 0.004.
        assert_eq!(log[0], (0, 1.0, vec![true, true, true, false, false]));
        assert_eq!(log[1], (1, 0.5, vec![]));
        assert_eq!(counts.adaptive_saved, 3);
        assert_eq!(counts.reflection, 1);
    }

    #[test]
    fn the_transmission_half_vector_is_the_normal_for_light_refracted_exactly_into_the_eye() {
        // The eye in air at 30° from the normal of glass (η = 1.5); its ray refracts to T
        // inside, so light from a lamp along T leaves towards the eye: H' = N.
        let n = DVec3::Z;
        let th: f64 = 30f64.to_radians();
        let v = DVec3::new(th.sin(), 0.0, th.cos());
        let t = refract(-v, n, 1.0 / 1.5).unwrap_or_default();
        let h = transmission_half_vector(v, t, 1.0, 1.5, n);
        assert!((h - n).length() < 1e-12, "{h}");
        // Seen from inside the glass looking out (15°, below the critical angle): the
        // indices swap, and the facing normal is −z.
        let th: f64 = 15f64.to_radians();
        let v_in = DVec3::new(th.sin(), 0.0, -th.cos());
        let t_out = refract(-v_in, -n, 1.5).unwrap_or_default();
        let h_in = transmission_half_vector(v_in, t_out, 1.5, 1.0, -n);
        assert!((h_in + n).length() < 1e-12, "{h_in}");
        // A lamp off the refracted direction gives a tilted microfacet.
        let off = (t + DVec3::new(0.2, 0.0, 0.0)).normalize();
        assert!(transmission_half_vector(v, off, 1.0, 1.5, n).dot(n) < 0.999);
    }
}
