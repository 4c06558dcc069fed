//! Illumination models: how a hit becomes a colour.
//!
//! This is the extension point the thesis was written for ("a system in which the
//! illumination model in use is under control and can be modified easily"). A model
//! implements one method, [`IlluminationModel::shade`]; the tracer gives it a
//! [`Context`] that follows secondary rays, finds the lamps that
//! light a point (with their shadow rays) and knows the sky and the depth limit.
//! Shared pieces of formulas live in [`terms`] (free functions) and [`microfacet`] (the
//! D, G and F terms), so that each model's file reads like its formula. The chapter
//! [`guide`] walks through changing the model, as the thesis's §4.4 does.
//!
//! The registry is [`MODELS`], one table whose entries each model file declares beside
//! its code; [`create`] looks a name up in it. `rta models` lists them;
//! `rta render --model NAME` picks one for a render, and
//! [`Tracer::object_models`](crate::trace::Tracer::object_models) one per object (from
//! the command line, per `.rta` surface type: `--surface-model 4=hall`).
//! Atmospheric attenuation ([`crate::trace::atmosphere`]) composes with any of them.
//!
//! | name | file | thesis |
//! |---|---|---|
//! | `thesis` | [`thesis`] | §4.4 |
//! | `bouknight` | [`bouknight`] | §3.5.1 |
//! | `phong` | [`phong`] | §3.5.3 |
//! | `blinn` | [`blinn`] | §3.5.4 |
//! | `torrance-sparrow` (Beckmann D), `-gaussian`, `-trowbridge-reitz`, `-multiscale` | [`torrance_sparrow`] | §3.6.1, §2.3.7 |
//! | `cook-torrance` | [`cook_torrance`] | §3.7 |
//! | `whitted` | [`whitted`] | §3.6.3 |
//! | `hall` | [`hall`] | §3.6.4–3.6.5 |
//! | `radiosity` | [`radiosity`] | §3.7.5 |
//!
//! ## `.rta` surface types in every model
//!
//! The `.rta` format gives each surface a type (see [`Surface`](crate::scene::material::Surface)),
//! not a model's parameters. Every model maps each type to its own parameters with one
//! exhaustive `match`, so every model renders every `.rta` scene. These are the
//! per-surface-type defaults: a material's explicit keys ([`crate::scene::material::Params`],
//! which every [`SurfaceHit`] carries) replace them in the models that read them, each
//! model declaring which in its file (a `PARAMS` list, returned by
//! [`IlluminationModel::material_keys`]; `rta models --params` prints the table). The
//! table of each model is in its file; in short:
//!
//! | type | thesis | bouknight | phong, blinn | whitted | torrance-sparrow, cook-torrance | hall |
//! |---|---|---|---|---|---|---|
//! | 0 diffuse | ambient + Lambert | ambient + Lambert | kd = 1, ks = 0 | kd = 1 | kd = 1, ks = 0 | kd = 1 |
//! | 1 mirror | Ks = 1 | diffuse | kd 0.25, ks 0.75, n 200 | ks = 1 (S and highlight) | polished conductor, F0 = C, m = 0.05, mirror ray · F | ks = 1, F colour shift F0 = C, mirror ray |
//! | 2 highlights | Lambert + 13° highlights | diffuse | kd = ks = 1, n 20 | kd = 1, highlight 0.8 | kd = ks = 1, plastic η = 1.5 (CT: F0 = 0.04), m = 0.3 | kd = 1, highlights F0 = 0.3 |
//! | 3 mixed ks kd | ks·mirror + kd·Lambert | diffuse | kd, ks, n 20 | kd, ks (S and highlight) | kd, ks, conductor F0 = C, m = 0.3 | kd, ks, F0 = C, mirror ray |
//! | 4 transparent η | 0.1 mirror + 0.9 refraction | diffuse | kd 0.1, ks 0.9, n 200 | ks 0.1, kt 0.9 | dielectric η, m = 0.05, mirror · F + refraction · (1 − F) C | Fresnel mirror + refraction, transmission highlight, absorption C^d |
//!
//! Only what a surface has is computed: an ideal diffuse surface never evaluates a
//! specular term or spawns a reflection ray under any model (a test in
//! `tests/models.rs` counts the rays).
//!
//! ## Lamps as energy
//!
//! The `.rta` lamps have an intensity `In` whose light falls off as `1/|LP|²`; the
//! thesis's Lambert term is `(LP̂·N) In C / |LP|²`. The energy-based models
//! ([`torrance_sparrow`], [`cook_torrance`]) need the energy arriving per unit area,
//! Cook and Torrance's `In dωn`. They take `In dωn = π Sn In / |LPn|²`: then the diffuse
//! BRDF `C/π` reproduces the thesis's Lambert term exactly, the same `.rta` scene has
//! the same diffuse brightness under every model, and the BRDFs themselves stay
//! physical (hemisphere energy ≤ 1, tested in each file).

pub mod blinn;
pub mod bouknight;
pub mod cook_torrance;
pub mod guide;
pub mod hall;
pub mod microfacet;
pub mod pathtrace;
pub mod phong;
pub mod radiosity;
pub mod terms;
pub mod thesis;
pub mod torrance_sparrow;
pub mod whitted;

use crate::scene::SurfaceHit;
use crate::trace::Context;
use crate::Rgb;
use std::fmt;

/// An illumination model.
pub trait IlluminationModel: Send + Sync {
    /// The light leaving `hit` towards the incoming ray's origin.
    fn shade(&self, hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb;

    /// The model's parameters and their values, one line, for `rta models`.
    /// Defaults to nothing, so a model needs only [`shade`](Self::shade).
    fn parameters(&self) -> String {
        String::new()
    }

    /// The material keys ([`crate::scene::material::KEYS`]) this model reads from a hit's
    /// [`params`](crate::scene::SurfaceHit::params); a scene that gives another one to an
    /// object shaded by this model gets a warning naming it. Defaults to none, so a
    /// model that reads no material parameters need not say so.
    fn material_keys(&self) -> &'static [&'static str] {
        &[]
    }

    /// What a camera ray that meets a lamp's sphere shows. Defaults to the lamp's glow
    /// (its colour scaled to a largest channel of 1); a physical model shows radiance.
    fn lamp_seen(&self, lamp: &crate::scene::Lamp) -> Rgb {
        lamp.glow()
    }

    /// Sets one of the model's options by name (`rta render --model-option NAME=VALUE`).
    /// Defaults to refusing every name, so a model without options needs nothing; the
    /// error completes the sentence "model NAME …".
    fn set_option(&mut self, name: &str, _value: &str) -> Result<(), String> {
        Err(format!("has no option {name}"))
    }

    /// Work the model does once per scene, before the first ray: radiosity solves its
    /// system here. The render's plan calls it for every model it renders with; an error
    /// is the user's (a scene the model cannot handle). Defaults to nothing.
    fn prepare(&mut self, _scene: &crate::scene::Scene) -> Result<(), String> {
        Ok(())
    }

    /// What [`prepare`](Self::prepare) computed, as bytes a cache can keep (radiosity's
    /// solution), or `None` when the model prepares nothing worth keeping. Defaults to
    /// `None`.
    fn prepared_state(&self) -> Option<Vec<u8>> {
        None
    }

    /// Takes back what [`prepared_state`](Self::prepared_state) gave for this scene,
    /// instead of preparing again; an error names what does not fit. Defaults to
    /// refusing, for a model with nothing to restore.
    fn restore(&mut self, _scene: &crate::scene::Scene, _state: &[u8]) -> Result<(), String> {
        Err("has no prepared state to restore".to_owned())
    }

    /// The lighting layers ([`Layer`](crate::trace::record::Layer)) the model's terms
    /// belong to, for `rta models` and `--aov` (the tracer adds the sky, the emitters
    /// seen and the atmosphere to any model's: [`Layer::TRACER`](crate::trace::record::Layer::TRACER)).
    /// Defaults to none: a model that names no terms has all its light in the layer
    /// `other` (see [`crate::trace::record`]).
    fn layers(&self) -> &'static [crate::trace::record::Layer] {
        &[]
    }

    /// The depth limit when the user gives none: 5 (recursion of mirror and refracted
    /// rays); a path tracer asks for more.
    fn default_max_depth(&self) -> u32 {
        5
    }
}

/// One illumination model in the registry: declared in its model's file, beside its code,
/// so that a model cannot be half-registered.
#[derive(Clone, Copy, Debug)]
pub struct ModelEntry {
    /// The name `--model` takes.
    pub name: &'static str,
    /// The thesis section it follows.
    pub section: &'static str,
    /// One line about it, for `rta models`.
    pub description: &'static str,
    /// The model with its default parameters.
    pub create: fn() -> Box<dyn IlluminationModel>,
}

/// Every model, in the order `rta models` lists them. Adding a model is its file (with its
/// `ENTRY`), its `mod` line above and one line here.
pub const MODELS: &[ModelEntry] = &[
    thesis::ENTRY,
    bouknight::ENTRY,
    phong::ENTRY,
    blinn::ENTRY,
    torrance_sparrow::ENTRY,
    torrance_sparrow::GAUSSIAN,
    torrance_sparrow::TROWBRIDGE_REITZ,
    torrance_sparrow::MULTISCALE,
    cook_torrance::ENTRY,
    whitted::ENTRY,
    hall::ENTRY,
    pathtrace::ENTRY,
    radiosity::ENTRY,
];

/// The names of [`MODELS`], in order.
pub fn names() -> Vec<&'static str> {
    MODELS.iter().map(|e| e.name).collect()
}

/// The registry's entry called `name`.
pub fn entry(name: &str) -> Option<&'static ModelEntry> {
    MODELS.iter().find(|e| e.name == name)
}

/// The model called `name`, with its default parameters.
pub fn create(name: &str) -> Result<Box<dyn IlluminationModel>, UnknownModel> {
    entry(name).map(|e| (e.create)()).ok_or_else(|| UnknownModel(name.to_owned()))
}

/// A model name that is not in [`MODELS`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownModel(pub String);

impl fmt::Display for UnknownModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown illumination model \"{}\"; known models: {}", self.0, names().join(", "))
    }
}

impl std::error::Error for UnknownModel {}
