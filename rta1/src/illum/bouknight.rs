//! Bouknight's model (thesis §3.5.1): ambient light plus Lambert's diffuse term, with
//! one light at infinity behind the eye.
//!
//! ```text
//! I = ka IA C + kd (N·L) I C,     L = V (the light is behind the observer)
//! ```
//!
//! Because the light shines from the eye, every visible point is lit and no shadow ray
//! is needed; the scene's lamps are not used. The model knows one kind of surface, so
//! every `.rta` surface type is shaded as a diffuse surface of its colour:
//!
//! | type | shading |
//! |---|---|
//! | 0 – 4 | `ka IA C + kd (N·L) I C` (type 3 too: its ks part is lost) |
//!
//! A material's `kd` replaces the model's.

use super::terms::view;
use super::{IlluminationModel, ModelEntry};
use crate::scene::SurfaceHit;
use crate::trace::record::Layer;
use crate::trace::Context;
use crate::Rgb;

/// The registry's entry: `rta models` lists it, `--model bouknight` picks it.
pub const ENTRY: ModelEntry = ModelEntry {
    name: "bouknight",
    section: "§3.5.1",
    description: "ambient + Lambert, one light at infinity behind the eye",
    create: || Box::new(Bouknight::default()),
};

/// Parameters of Bouknight's model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bouknight {
    /// Ambient coefficient `ka` (default 1; `IA` is the scene's ambient light).
    pub ka: f64,
    /// Diffuse coefficient `kd` (default 0.8).
    pub kd: f64,
    /// Intensity `I` of the light behind the eye (default white, 1).
    pub light: Rgb,
}

impl Default for Bouknight {
    fn default() -> Bouknight {
        Bouknight { ka: 1.0, kd: 0.8, light: Rgb::ONE }
    }
}

/// The material keys the model reads: `kd` replaces [`Bouknight::kd`].
pub const PARAMS: &[&str] = &["kd"];

impl IlluminationModel for Bouknight {
    fn material_keys(&self) -> &'static [&'static str] {
        PARAMS
    }

    fn shade(&self, hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
        let n = hit.facing_normal();
        let l = view(hit);
        let c = hit.colour;
        let kd = hit.params.kd.unwrap_or(self.kd);
        let t = ctx.terms();
        t.add(Layer::Ambient, "ambient", self.ka * ctx.scene().ambient * c)
            + t.add(Layer::Diffuse, "diffuse", kd * n.dot(l).max(0.0) * self.light * c)
    }

    fn layers(&self) -> &'static [Layer] {
        &[Layer::Ambient, Layer::Diffuse]
    }

    fn parameters(&self) -> String {
        format!("ka = {}, kd = {}, light = {}", self.ka, self.kd, self.light)
    }
}
