//! Illumination models: how a hit becomes a colour.
//!
//! This is the extension point the thesis was written for ("a system in which the
//! illumination model in use is under control and can be modified easily"). A model
//! implements one method, [`IlluminationModel::shade`]; the tracer gives it a
//! [`Context`](crate::trace::Context) that follows secondary rays, finds the lamps that
//! light a point (with their shadow rays) and knows the sky and the depth limit.
//! Shared pieces of formulas live in [`terms`] as free functions, so that each model's
//! file reads like its formula.
//!
//! The registry is [`create`]: one `match` over [`NAMES`].

pub mod terms;
pub mod thesis;

use crate::scene::SurfaceHit;
use crate::trace::Context;
use crate::Rgb;
use std::fmt;

/// An illumination model.
pub trait IlluminationModel: Send + Sync {
    /// The light leaving `hit` towards the incoming ray's origin.
    fn shade(&self, hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb;
}

/// The names [`create`] knows, in the order `rta models` lists them.
pub const NAMES: &[&str] = &["thesis"];

/// One line about each model: its description and thesis section.
pub fn describe(name: &str) -> Option<(&'static str, &'static str)> {
    match name {
        "thesis" => Some(("the thesis's own model: zenith ambient, Lambert, 13° highlights, mirror, glass", "§4.4")),
        _ => None,
    }
}

/// The model called `name`, with its default parameters.
pub fn create(name: &str) -> Result<Box<dyn IlluminationModel>, UnknownModel> {
    match name {
        "thesis" => Ok(Box::new(thesis::Thesis::default())),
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
