//! The thesis's illumination model (thesis §4.1, §4.3.7–4.3.9, §4.4).
//!
//! ```text
//! I = [(N·ZENITH + k1) k2] IA C
//!   + Kd Σn Sn [ (1 − Bn) (LPn·N)/|LPn|² C + Bn ] In
//!   + Ks Iref C
//!   + Kt Itra C
//! ```
//!
//! `Sn` is the shadow function of lamp n (light through transparent objects is filtered
//! by their colour), `Bn` the highlight function (1 when `LP̂n · R̂ > cos 13°`), `Iref` the
//! light traced along the mirror direction and `Itra` along the refracted one.
//!
//! The model is split into its procedures, and a surface computes only the ones its
//! type has:
//!
//! | type | ambient | Kd | highlights | Ks | Kt |
//! |---|---|---|---|---|---|
//! | 0 diffuse | yes | 1 | — | 0 | 0 |
//! | 1 mirror | — | 0 | — | 1 | 0 |
//! | 2 diffuse + highlights | yes | 1 | yes | 0 | 0 |
//! | 3 mixed | yes | kd | — | ks | 0 |
//! | 4 transparent | — | 0 | yes, weight 1 | [`Thesis::glass_ks`] | 1 − glass_ks |
//!
//! A material's `kd` and `ks` replace the type's Kd and Ks (glass then transmits
//! `Kt = 1 − ks`); the thesis's own scenes give none.
//!
//! A glass surface has no diffuse part, so its highlight term `Bn In` is weighted 1
//! rather than by `Kd`: a polished glass ball shows the lamps' glints.
//!
//! **k1 and k2.** `N·ZENITH` runs from −1 (facing down) to 1 (facing up). The defaults
//! `k1 = 1`, `k2 = 0.5` map that to an ambient factor from 0 to 1: a surface facing up
//! receives the full ambient light `IA`, a vertical one half, one facing down none.

use super::terms::{ambient, in_highlight, lambert, mirror, transmitted};
use super::{IlluminationModel, ModelEntry};
use crate::scene::material::Surface;
use crate::scene::SurfaceHit;
use crate::trace::record::Layer;
use crate::trace::Context;
use crate::Rgb;
use std::cell::Cell;

/// The registry's entry: `rta models` lists it, `--model thesis` picks it.
pub const ENTRY: ModelEntry = ModelEntry {
    name: "thesis",
    section: "§4.4",
    description: "the thesis's own model: zenith ambient, Lambert, 13° highlights, mirror, glass",
    create: || Box::new(Thesis::default()),
};

/// Parameters of the thesis model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thesis {
    /// Ambient offset `k1` (default 1).
    pub k1: f64,
    /// Ambient scale `k2` (default 0.5).
    pub k2: f64,
    /// Half-angle of the highlight zone in degrees (default 13, thesis §4.3.8).
    pub highlight_degrees: f64,
    /// Mirror weight of a transparent surface (default 0.1); it transmits the rest.
    pub glass_ks: f64,
}

impl Default for Thesis {
    fn default() -> Thesis {
        Thesis { k1: 1.0, k2: 0.5, highlight_degrees: 13.0, glass_ks: 0.1 }
    }
}

/// The weights of the procedures a surface type uses.
struct Weights {
    ambient: bool,
    kd: f64,
    kh: f64,
    ks: f64,
    kt: f64,
}

/// The material keys the model reads: `kd` replaces the type's Kd (the Lambert term's
/// weight), `ks` its Ks (the mirror ray's; glass then transmits `1 − ks`).
pub const PARAMS: &[&str] = &["kd", "ks"];

impl Thesis {
    fn weights(&self, hit: &SurfaceHit) -> Weights {
        let mut w = self.type_weights(&hit.surface);
        if let Some(kd) = hit.params.kd {
            w.kd = kd;
        }
        if let Some(ks) = hit.params.ks {
            w.ks = ks;
            if hit.surface.is_transparent() {
                w.kt = 1.0 - ks;
            }
        }
        w
    }

    fn type_weights(&self, surface: &Surface) -> Weights {
        match *surface {
            Surface::Diffuse => Weights { ambient: true, kd: 1.0, kh: 0.0, ks: 0.0, kt: 0.0 },
            Surface::Mirror => Weights { ambient: false, kd: 0.0, kh: 0.0, ks: 1.0, kt: 0.0 },
            Surface::Highlight => Weights { ambient: true, kd: 1.0, kh: 1.0, ks: 0.0, kt: 0.0 },
            Surface::Mixed { ks, kd } => Weights { ambient: true, kd, kh: 0.0, ks, kt: 0.0 },
            Surface::Transparent { .. } => Weights {
                ambient: false,
                kd: 0.0,
                kh: 1.0,
                ks: self.glass_ks,
                kt: 1.0 - self.glass_ks,
            },
        }
    }
}

/// The cosine of an angle in degrees, remembered for the last angle asked on this
/// thread: every hit asks for the same one, so libm's `cos` runs once per thread
/// instead of once per highlight-surface hit.
fn cos_degrees(degrees: f64) -> f64 {
    thread_local!(static LAST: Cell<Option<(u64, f64)>> = const { Cell::new(None) });
    LAST.with(|last| match last.get() {
        Some((bits, cos)) if bits == degrees.to_bits() => cos,
        _ => {
            let cos = degrees.to_radians().cos();
            last.set(Some((degrees.to_bits(), cos)));
            cos
        }
    })
}

impl IlluminationModel for Thesis {
    fn material_keys(&self) -> &'static [&'static str] {
        PARAMS
    }

    fn shade(&self, hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
        let w = self.weights(hit);
        let n = hit.facing_normal();
        let c = hit.colour;
        let t = ctx.terms();
        let mut i = Rgb::ZERO;
        if w.ambient {
            i += t.add(
                Layer::Ambient,
                "ambient",
                ambient(n, self.k1, self.k2, ctx.scene().ambient, c),
            );
        }
        if w.kd > 0.0 || w.kh > 0.0 {
            let r = crate::optics::reflect(hit.incident, n);
            // Only surfaces with highlights need the cosine (a libm call per hit).
            let cos_limit = if w.kh > 0.0 { cos_degrees(self.highlight_degrees) } else { 1.0 };
            ctx.for_each_lamp(hit, |light| {
                if w.kh > 0.0 && in_highlight(light.dir, r, cos_limit) {
                    i += t.lamp(
                        Layer::Highlight,
                        "highlight",
                        light.index,
                        w.kh * light.shadow * light.intensity,
                    );
                } else if w.kd > 0.0 {
                    i += t.lamp(
                        Layer::Diffuse,
                        "diffuse",
                        light.index,
                        w.kd * lambert(&light, n, c),
                    );
                }
            });
        }
        if w.ks > 0.0 {
            i += t.add(Layer::Reflection, "mirror", w.ks * mirror(hit, ctx) * c);
        }
        if w.kt > 0.0 {
            if let Some(ior) = super::terms::ior(&hit.surface) {
                i += t.add(
                    Layer::Transmission,
                    "transmission",
                    w.kt * transmitted(hit, ior, ctx) * c,
                );
            }
        }
        i
    }

    fn layers(&self) -> &'static [Layer] {
        &[Layer::Ambient, Layer::Diffuse, Layer::Highlight, Layer::Reflection, Layer::Transmission]
    }

    fn parameters(&self) -> String {
        format!(
            "k1 = {}, k2 = {}, highlight_degrees = {}, glass_ks = {}",
            self.k1, self.k2, self.highlight_degrees, self.glass_ks
        )
    }
}
