//! Whitted's recursive model (thesis §3.6.3): a local Phong-style term plus the light
//! arriving from the mirror direction and from Snell's refraction direction.
//!
//! ```text
//! I = ka IA C + Σn Sn [ kd (N·Ln) C + ks (N·Hn)^n ] In / |LPn|² + ks S C + kt T C
//! ```
//!
//! `S` is the light traced along the mirror direction, `T` along the refraction
//! direction (the mirror one under total internal reflection); the recursion stops at
//! the tracer's maximum depth (`--max-depth`), "chosen empirically before the image is
//! computed". Only reflecting surfaces trace `S` and only transparent ones `T`.
//!
//! | type | kd | ks (highlight and S) | kt | n |
//! |---|---|---|---|---|
//! | 0 diffuse | 1 | 0 | 0 | — |
//! | 1 mirror | 0 | 1 | 0 | [`Whitted::n_polished`] |
//! | 2 highlights | 1 | highlight only, [`Whitted::highlight_ks`] | 0 | [`Whitted::n`] |
//! | 3 mixed | kd | ks | 0 | [`Whitted::n`] |
//! | 4 transparent | 0 | [`Whitted::glass_ks`] | 1 − glass_ks | [`Whitted::n_polished`] |
//!
//! A material's `kd`, `ks` and `shininess` replace the type's kd, ks (both the
//! highlight's and S's; glass then transmits `kt = 1 − ks`) and n.

use super::terms::{lamp_light, mirror, transmitted, view};
use super::{IlluminationModel, ModelEntry};
use crate::scene::material::Surface;
use crate::scene::SurfaceHit;
use crate::trace::record::Layer;
use crate::trace::Context;
use crate::Rgb;

/// The registry's entry: `rta models` lists it, `--model whitted` picks it.
pub const ENTRY: ModelEntry = ModelEntry {
    name: "whitted",
    section: "§3.6.3",
    description: "local Phong-style term + ks·reflected + kt·refracted, depth limit",
    create: || Box::new(Whitted::default()),
};

/// Parameters of Whitted's model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Whitted {
    /// Ambient coefficient `ka` (default 1).
    pub ka: f64,
    /// Highlight exponent of highlight and mixed surfaces (default 50).
    pub n: f64,
    /// Highlight exponent of mirrors and glass (default 300).
    pub n_polished: f64,
    /// Highlight weight of type-2 surfaces, which reflect nothing else (default 0.8).
    pub highlight_ks: f64,
    /// `ks` of glass (default 0.1); `kt = 1 − ks`.
    pub glass_ks: f64,
}

impl Default for Whitted {
    fn default() -> Whitted {
        Whitted { ka: 1.0, n: 50.0, n_polished: 300.0, highlight_ks: 0.8, glass_ks: 0.1 }
    }
}

/// Coefficients of one surface type.
struct Coefficients {
    kd: f64,
    kh: f64,
    ks: f64,
    kt: f64,
    n: f64,
}

/// The material keys the model reads: `kd`, `ks` (the highlight's and S's weight; glass
/// then transmits `kt = 1 − ks`) and `shininess` (`n`) replace the type's.
pub const PARAMS: &[&str] = &["kd", "ks", "shininess"];

impl Whitted {
    fn coefficients(&self, hit: &SurfaceHit) -> Coefficients {
        let mut k = self.type_coefficients(&hit.surface);
        let p = hit.params;
        k.kd = p.kd.unwrap_or(k.kd);
        if let Some(ks) = p.ks {
            (k.kh, k.ks) = (ks, ks);
            if hit.surface.is_transparent() {
                k.kt = 1.0 - ks;
            }
        }
        k.n = p.shininess.unwrap_or(k.n);
        k
    }

    fn type_coefficients(&self, surface: &Surface) -> Coefficients {
        let (n, np) = (self.n, self.n_polished);
        match *surface {
            Surface::Diffuse => Coefficients { kd: 1.0, kh: 0.0, ks: 0.0, kt: 0.0, n },
            Surface::Mirror => Coefficients { kd: 0.0, kh: 1.0, ks: 1.0, kt: 0.0, n: np },
            Surface::Highlight => {
                Coefficients { kd: 1.0, kh: self.highlight_ks, ks: 0.0, kt: 0.0, n }
            }
            Surface::Mixed { ks, kd } => Coefficients { kd, kh: ks, ks, kt: 0.0, n },
            Surface::Transparent { .. } => {
                Coefficients { kd: 0.0, kh: 1.0, ks: self.glass_ks, kt: 1.0 - self.glass_ks, n: np }
            }
        }
    }
}

impl IlluminationModel for Whitted {
    fn material_keys(&self) -> &'static [&'static str] {
        PARAMS
    }

    fn shade(&self, hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
        let k = self.coefficients(hit);
        let n = hit.facing_normal();
        let v = view(hit);
        let c = hit.colour;
        let t = ctx.terms();
        let mut i = if k.kd > 0.0 {
            t.add(Layer::Ambient, "ambient", self.ka * ctx.scene().ambient * c)
        } else {
            Rgb::ZERO
        };
        if k.kd > 0.0 || k.kh > 0.0 {
            ctx.for_each_lamp(hit, |light| {
                let e = lamp_light(&light);
                if k.kd > 0.0 {
                    let d = k.kd * light.dir.dot(n).max(0.0) * e * c;
                    i += t.lamp(Layer::Diffuse, "diffuse", light.index, d);
                }
                if k.kh > 0.0 {
                    let h = (light.dir + v).normalize_or_zero();
                    let s = k.kh * n.dot(h).max(0.0).powf(k.n) * e;
                    i += t.lamp(Layer::Highlight, "highlight", light.index, s);
                }
            });
        }
        if k.ks > 0.0 {
            i += t.add(Layer::Reflection, "mirror", k.ks * mirror(hit, ctx) * c);
        }
        if k.kt > 0.0 {
            if let Surface::Transparent { ior } = hit.surface {
                let tr = k.kt * transmitted(hit, ior, ctx) * c;
                i += t.add(Layer::Transmission, "transmission", tr);
            }
        }
        i
    }

    fn layers(&self) -> &'static [Layer] {
        &[Layer::Ambient, Layer::Diffuse, Layer::Highlight, Layer::Reflection, Layer::Transmission]
    }

    fn parameters(&self) -> String {
        format!(
            "ka = {}, n = {}, n_polished = {}, highlight_ks = {}, glass_ks = {}, depth limit = --max-depth",
            self.ka, self.n, self.n_polished, self.highlight_ks, self.glass_ks
        )
    }
}
