//! Radiosity as an illumination model (thesis §3.7.5): the light leaving a diffuse
//! surface is the radiosity of its patch, solved once for the whole scene before the
//! first ray, and shown through the tracer's camera rays,
//!
//! ```text
//! L(x) = B(x)/π = (B(x) − E)/π + Lₑ,   B interpolated between the patch's corners (Gouraud),
//! Bᵢ = Eᵢ + ρᵢ Σⱼ Fᵢⱼ Bⱼ   solved by progressive refinement with hemicubes.
//! ```
//!
//! The solve is this model's [`prepare`](IlluminationModel::prepare) step, which the
//! render's plan runs for it; `shade` only looks the solution up (the tracer adds a
//! surface's own emission Lₑ = E/π, as for every model). Every surface is
//! ideal diffuse of its colour ρ: a material's other keys are reported as unused, and
//! the surface types' mirrors and glass are not traced (the two-pass hybrid with ray
//! tracing is the next step). What the solver cannot cut into patches is refused by name
//! ([`crate::radiosity::scene`]).

use super::{IlluminationModel, ModelEntry};
use crate::radiosity::scene::{Options, Solution};
use crate::scene::{Scene, SurfaceHit};
use crate::trace::record::Layer;
use crate::trace::Context;
use crate::Rgb;
use std::sync::Arc;

/// The registry's entry: `rta models` lists it, `--model radiosity` picks it.
pub const ENTRY: ModelEntry = ModelEntry {
    name: "radiosity",
    section: "§3.7.5",
    description: "diffuse interreflection: patches, hemicube form factors, progressive refinement, Gouraud display",
    create: || Box::new(Radiosity::default()),
};

/// The model: its options and, once prepared, the scene's solution.
#[derive(Default)]
pub struct Radiosity {
    /// How the scene is cut and solved.
    pub options: Options,
    /// The solution, after [`prepare`](IlluminationModel::prepare).
    pub solution: Option<Arc<Solution>>,
}

impl IlluminationModel for Radiosity {
    fn shade(&self, hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
        let b = self.solution.as_ref().and_then(|s| s.radiance(hit.id, hit.point));
        ctx.terms().add(Layer::Diffuse, "reflected radiosity (B − E)/π", b.unwrap_or(Rgb::ZERO))
    }

    fn layers(&self) -> &'static [Layer] {
        &[Layer::Diffuse]
    }

    fn parameters(&self) -> String {
        let size = self
            .options
            .patch_size
            .map_or("a 24th of the scene's diagonal".to_owned(), |s| s.to_string());
        let mut out = format!(
            "patch size {size}, hemicube {}², until the unshot power ≤ {} of the emitted, ambient term {}",
            self.options.resolution,
            self.options.threshold,
            if self.options.ambient { "on" } else { "off" }
        );
        if let Some(s) = self.solution.as_ref().filter(|s| s.unshot.is_empty()) {
            out.push_str(&format!("; restored from a cache: {} patches", s.patches.len()));
        } else if let Some(s) = &self.solution {
            out.push_str(&format!(
                "; solved: {} patches of at most {:.4}, {} shots",
                s.patches.len(),
                s.patch_size,
                s.unshot.len()
            ));
        }
        out
    }

    fn set_option(&mut self, name: &str, value: &str) -> Result<(), String> {
        let number = |what: &str| -> Result<f64, String> {
            value
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v > 0.0)
                .ok_or_else(|| format!("expects {what} for {name}, found \"{value}\""))
        };
        match name {
            "patch-size" => self.options.patch_size = Some(number("a positive length")?),
            "hemicube" => {
                let r = number("a cell count of at least 2")?;
                if r < 2.0 || r.fract() != 0.0 {
                    return Err(format!(
                        "expects a whole cell count of at least 2 for hemicube, found \"{value}\""
                    ));
                }
                self.options.resolution = r as usize;
            }
            "threshold" => self.options.threshold = number("a positive fraction")?,
            "ambient" => {
                self.options.ambient = match value {
                    "on" => true,
                    "off" => false,
                    _ => return Err(format!("expects on or off for ambient, found \"{value}\"")),
                }
            }
            _ => {
                return Err(format!(
                    "has no option {name} (it has patch-size, hemicube, threshold, ambient)"
                ))
            }
        }
        Ok(())
    }

    fn prepare(&mut self, scene: &Scene) -> Result<(), String> {
        self.solution = Some(Arc::new(Solution::solve(scene, &self.options)?));
        Ok(())
    }

    /// The patches' radiosity, three little-endian `f64` per patch: the patches
    /// themselves follow from the scene and the options.
    fn prepared_state(&self) -> Option<Vec<u8>> {
        let s = self.solution.as_ref()?;
        Some(s.b.iter().flat_map(|b| b.to_array()).flat_map(f64::to_le_bytes).collect())
    }

    fn restore(&mut self, scene: &Scene, state: &[u8]) -> Result<(), String> {
        if !state.len().is_multiple_of(24) {
            return Err(format!(
                "{} bytes is not a whole number of patches (24 bytes each)",
                state.len()
            ));
        }
        let f = |k: usize| {
            let mut w = [0u8; 8];
            w.copy_from_slice(&state[8 * k..8 * k + 8]);
            f64::from_le_bytes(w)
        };
        let b: Vec<Rgb> =
            (0..state.len() / 24).map(|i| Rgb::new(f(3 * i), f(3 * i + 1), f(3 * i + 2))).collect();
        if b.iter().any(|v| !v.is_finite()) {
            return Err("a patch radiosity is not finite".to_owned());
        }
        self.solution = Some(Arc::new(Solution::with_radiosity(scene, &self.options, b)?));
        Ok(())
    }
}
