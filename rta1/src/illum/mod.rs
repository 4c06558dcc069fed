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
//! The registry is [`create`]: one `match` over [`NAMES`]. `rta models` lists them;
//! `rta render --model NAME` picks one for a render, and
//! [`Tracer::object_models`](crate::trace::Tracer::object_models) one per object (from
//! the command line, per `.rta` surface type: `--surface-model 4=hall`).
//! Atmospheric attenuation ([`atmosphere`]) composes with any of them.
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
//!
//! ## `.rta` surface types in every model
//!
//! The `.rta` format gives each surface a type (see [`Surface`](crate::material::Surface)),
//! not a model's parameters. Every model maps each type to its own parameters with one
//! exhaustive `match`, so every model renders every `.rta` scene (until a scene format
//! gives objects their own parameters, these are the per-surface-type defaults). The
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

pub mod atmosphere;
pub mod blinn;
pub mod bouknight;
pub mod cook_torrance;
pub mod guide;
pub mod hall;
pub mod microfacet;
pub mod pathtrace;
pub mod phong;
pub mod terms;
pub mod thesis;
pub mod torrance_sparrow;
pub mod whitted;

use crate::scene::SurfaceHit;
use crate::trace::Context;
use crate::Rgb;
use microfacet::Distribution;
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

    /// What a camera ray that meets a lamp's sphere shows. Defaults to the lamp's glow
    /// (its colour scaled to a largest channel of 1); a physical model shows radiance.
    fn lamp_seen(&self, lamp: &crate::scene::Lamp) -> Rgb {
        lamp.glow()
    }

    /// The depth limit when the user gives none: 5 (recursion of mirror and refracted
    /// rays); a path tracer asks for more.
    fn default_max_depth(&self) -> u32 {
        5
    }
}

/// The names [`create`] knows, in the order `rta models` lists them.
pub const NAMES: &[&str] = &[
    "thesis",
    "bouknight",
    "phong",
    "blinn",
    "torrance-sparrow",
    "torrance-sparrow-gaussian",
    "torrance-sparrow-trowbridge-reitz",
    "torrance-sparrow-multiscale",
    "cook-torrance",
    "whitted",
    "hall",
    "pathtrace",
];

/// One line about each model: its description and thesis section.
pub fn describe(name: &str) -> Option<(&'static str, &'static str)> {
    match name {
        "thesis" => Some(("the thesis's own model: zenith ambient, Lambert, 13° highlights, mirror, glass", "§4.4")),
        "bouknight" => Some(("ambient + Lambert, one light at infinity behind the eye", "§3.5.1")),
        "phong" => Some(("ambient + Lambert + white highlights (R·L)^n, local", "§3.5.3")),
        "blinn" => Some(("ambient + Lambert + half-vector highlights (N·H)^n, coloured lamps anywhere", "§3.5.4")),
        "torrance-sparrow" => Some(("Blinn's physically based specular D·G·F/(N·V), Beckmann D", "§3.6.1, §2.3.7")),
        "torrance-sparrow-gaussian" => Some(("torrance-sparrow with Torrance–Sparrow's Gaussian D", "§3.6.1, §2.3.7.2")),
        "torrance-sparrow-trowbridge-reitz" => Some(("torrance-sparrow with Trowbridge–Reitz's D", "§3.6.1")),
        "torrance-sparrow-multiscale" => Some(("torrance-sparrow with a weighted sum of two Beckmann D (two scales of roughness)", "§2.3.7.2")),
        "cook-torrance" => Some(("energy formulation: Rbd = D G F / (π (N·L)(N·V)), Beckmann D, colour-shift F", "§3.7")),
        "whitted" => Some(("local Phong-style term + ks·reflected + kt·refracted, depth limit", "§3.6.3")),
        "hall" => Some(("Hall–Greenberg: Fresnel-weighted reflection/transmission, transmission highlights, absorption, adaptive depth", "§3.6.4–3.6.5")),
        "pathtrace" => Some(("physically based reference: unbiased path tracing, NEE + MIS, Russian roulette", "§3.7")),
        _ => None,
    }
}

/// The model called `name`, with its default parameters.
pub fn create(name: &str) -> Result<Box<dyn IlluminationModel>, UnknownModel> {
    match name {
        "thesis" => Ok(Box::new(thesis::Thesis::default())),
        "bouknight" => Ok(Box::new(bouknight::Bouknight::default())),
        "phong" => Ok(Box::new(phong::Phong::default())),
        "blinn" => Ok(Box::new(blinn::Blinn::default())),
        "torrance-sparrow" => Ok(Box::new(torrance_sparrow::TorranceSparrow::default())),
        "torrance-sparrow-gaussian" => Ok(Box::new(torrance_sparrow::TorranceSparrow::with(
            Distribution::gaussian(0.3),
            Distribution::gaussian(0.05),
        ))),
        "torrance-sparrow-trowbridge-reitz" => {
            Ok(Box::new(torrance_sparrow::TorranceSparrow::with(
                Distribution::TrowbridgeReitz { m: 0.3 },
                Distribution::TrowbridgeReitz { m: 0.05 },
            )))
        }
        "torrance-sparrow-multiscale" => Ok(Box::new(torrance_sparrow::TorranceSparrow::with(
            Distribution::Sum(vec![
                (0.7, Distribution::Beckmann { m: 0.15 }),
                (0.3, Distribution::Beckmann { m: 0.5 }),
            ]),
            Distribution::Beckmann { m: 0.05 },
        ))),
        "cook-torrance" => Ok(Box::new(cook_torrance::CookTorrance::default())),
        "whitted" => Ok(Box::new(whitted::Whitted::default())),
        "hall" => Ok(Box::new(hall::Hall::default())),
        "pathtrace" => Ok(Box::new(pathtrace::PathTrace::default())),
        _ => Err(UnknownModel(name.to_owned())),
    }
}

/// A model name that is not in [`NAMES`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownModel(pub String);

impl fmt::Display for UnknownModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown illumination model \"{}\"; known models: {}", self.0, NAMES.join(", "))
    }
}

impl std::error::Error for UnknownModel {}
