//! Phong's empirical model (thesis §3.5.3): ambient, diffuse and a highlight from the
//! reflection of the viewer's vector.
//!
//! ```text
//! I = ka IA C + Σn Sn [ kd (N·Ln) C + ks (Rv·Ln)^n ] In / |LPn|²
//! ```
//!
//! `Rv` is the viewer's vector reflected in the normal (the mirror direction of the
//! incoming ray). The highlight does not depend on the surface colour, so it is the
//! colour of the lamp — white for white lamps, as in Phong's paper. The lamps are the
//! scene's, with the thesis's `1/|LP|²` attenuation and shadow function `Sn`.
//!
//! It is a local model: nothing is reflected or transmitted. `.rta` surface types map
//! to its coefficients as
//!
//! | type | kd | ks | n |
//! |---|---|---|---|
//! | 0 diffuse | 1 | 0 (not evaluated) | — |
//! | 1 mirror | 0.25 | 0.75 | [`Phong::n_polished`] |
//! | 2 highlights | 1 | 1 | [`Phong::n`] |
//! | 3 mixed | kd | ks | [`Phong::n`] |
//! | 4 transparent | 0.1 | 0.9 | [`Phong::n_polished`] |
//!
//! so a mirror renders as a polished surface of its colour. A material's `kd`, `ks` and
//! `shininess` replace the type's `kd`, `ks` and `n`.

use super::terms::{lamp_light, view};
use super::{IlluminationModel, ModelEntry};
use crate::optics::reflect;
use crate::scene::material::Surface;
use crate::scene::SurfaceHit;
use crate::trace::record::Layer;
use crate::trace::Context;
use crate::Rgb;

/// The registry's entry: `rta models` lists it, `--model phong` picks it.
pub const ENTRY: ModelEntry = ModelEntry {
    name: "phong",
    section: "§3.5.3",
    description: "ambient + Lambert + white highlights (R·L)^n, local",
    create: || Box::new(Phong::default()),
};

/// Parameters of Phong's model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Phong {
    /// Ambient coefficient `ka` (default 1).
    pub ka: f64,
    /// Highlight exponent of highlight and mixed surfaces (default 20).
    pub n: f64,
    /// Highlight exponent of mirrors and glass (default 200).
    pub n_polished: f64,
}

impl Default for Phong {
    fn default() -> Phong {
        Phong { ka: 1.0, n: 20.0, n_polished: 200.0 }
    }
}

/// The material keys the model reads: they replace the surface type's `kd`, `ks` and
/// `n` (shininess) of the table above.
pub const PARAMS: &[&str] = &["kd", "ks", "shininess"];

/// `(kd, ks, n)` of the hit: its surface type's, replaced by its material's `kd`, `ks`
/// and `shininess` where it gives them.
pub(crate) fn local_coefficients(hit: &SurfaceHit, n: f64, n_polished: f64) -> (f64, f64, f64) {
    let (kd, ks, n) = match hit.surface {
        Surface::Diffuse => (1.0, 0.0, n),
        Surface::Mirror => (0.25, 0.75, n_polished),
        Surface::Highlight => (1.0, 1.0, n),
        Surface::Mixed { ks, kd } => (kd, ks, n),
        Surface::Transparent { .. } => (0.1, 0.9, n_polished),
    };
    let p = hit.params;
    (p.kd.unwrap_or(kd), p.ks.unwrap_or(ks), p.shininess.unwrap_or(n))
}

impl IlluminationModel for Phong {
    fn material_keys(&self) -> &'static [&'static str] {
        PARAMS
    }

    fn shade(&self, hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
        let (kd, ks, n_exp) = local_coefficients(hit, self.n, self.n_polished);
        let n = hit.facing_normal();
        let c = hit.colour;
        let rv = reflect(-view(hit), n);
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
                let s = ks * rv.dot(light.dir).max(0.0).powf(n_exp) * e;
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
