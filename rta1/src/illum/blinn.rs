//! Blinn's empirical model (thesis §3.5.4): Phong's model with the half vector, for
//! coloured lights anywhere in the scene.
//!
//! ```text
//! I = ka IA C + Σn Sn [ kd (N·Ln) C + ks (N·Hn)^n ] In / |LPn|²,    Hn = (Ln + V)/|Ln + V|
//! ```
//!
//! `H` is the normal of a surface that would mirror the light to the observer, so
//! `(N·H)^n` measures how many microfacets face that way. Each lamp's colour `In`
//! colours its highlight. For a highlight of about the size of Phong's with exponent
//! `n`, Blinn's exponent is about `4n`; the defaults keep Phong's numbers, so Blinn's
//! highlights are broader.
//!
//! Surface types map to `(kd, ks, n)` exactly as for [`phong`](super::phong), and a
//! material's `kd`, `ks` and `shininess` replace them as there:
//!
//! | type | kd | ks | n |
//! |---|---|---|---|
//! | 0 diffuse | 1 | 0 (not evaluated) | — |
//! | 1 mirror | 0.25 | 0.75 | [`Blinn::n_polished`] |
//! | 2 highlights | 1 | 1 | [`Blinn::n`] |
//! | 3 mixed | kd | ks | [`Blinn::n`] |
//! | 4 transparent | 0.1 | 0.9 | [`Blinn::n_polished`] |

use super::phong::local_coefficients;
use super::terms::{lamp_light, view};
use super::{IlluminationModel, ModelEntry};
use crate::scene::SurfaceHit;
use crate::trace::record::Layer;
use crate::trace::Context;
use crate::Rgb;

/// The registry's entry: `rta models` lists it, `--model blinn` picks it.
pub const ENTRY: ModelEntry = ModelEntry {
    name: "blinn",
    section: "§3.5.4",
    description: "ambient + Lambert + half-vector highlights (N·H)^n, coloured lamps anywhere",
    create: || Box::new(Blinn::default()),
};

/// Parameters of Blinn's model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Blinn {
    /// Ambient coefficient `ka` (default 1).
    pub ka: f64,
    /// Highlight exponent of highlight and mixed surfaces (default 20).
    pub n: f64,
    /// Highlight exponent of mirrors and glass (default 200).
    pub n_polished: f64,
}

impl Default for Blinn {
    fn default() -> Blinn {
        Blinn { ka: 1.0, n: 20.0, n_polished: 200.0 }
    }
}

/// The material keys the model reads: Phong's, through the same coefficients.
pub const PARAMS: &[&str] = super::phong::PARAMS;

impl IlluminationModel for Blinn {
    fn material_keys(&self) -> &'static [&'static str] {
        PARAMS
    }

    fn shade(&self, hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
        let (kd, ks, n_exp) = local_coefficients(hit, self.n, self.n_polished);
        let n = hit.facing_normal();
        let v = view(hit);
        let c = hit.colour;
        let t = ctx.terms();
        let mut i = t.add(Layer::Ambient, "ambient", self.ka * ctx.scene().ambient * c);
        ctx.for_each_lamp(hit, |light| {
            let e = lamp_light(&light);
            i += t.lamp(
                Layer::Diffuse,
                "diffuse",
                light.index,
                kd * light.dir.dot(n).max(0.0) * e * c,
            );
            if ks > 0.0 {
                let h = (light.dir + v).normalize_or_zero();
                let s = ks * n.dot(h).max(0.0).powf(n_exp) * e;
                i += t.lamp(Layer::Highlight, "specular", light.index, s);
            }
        });
        i
    }

    fn layers(&self) -> &'static [Layer] {
        &[Layer::Ambient, Layer::Diffuse, Layer::Highlight]
    }

    fn parameters(&self) -> String {
        format!("ka = {}, n = {}, n_polished = {}", self.ka, self.n, self.n_polished)
    }
}
