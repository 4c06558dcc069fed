//! Scene exporters: the same scene written for another renderer, so that rta can be
//! measured side by side with it on the same work (issue 8).
//!
//! - [`povray`] — a POV-Ray 3.7 scene (`rta export --to povray`).
//!
//! The registry is [`export`]: one `match` over [`crate::cli::ExportFormat`].

pub mod povray;

use crate::cli::ExportFormat;
use rta1::scene::Scene;

/// What an exported scene must reproduce beyond the scene itself: the render settings
/// that fix the amount of work.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Work {
    /// Image width the twin is meant to be rendered at.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Samples per pixel (a square n² becomes an n × n grid).
    pub spp: u32,
    /// Maximum recursion depth of mirror and refracted rays.
    pub max_depth: u32,
}

/// The text of `scene` in `format`.
pub fn export(scene: &Scene, format: ExportFormat, work: &Work) -> String {
    match format {
        ExportFormat::Povray => povray::write(scene, work),
    }
}
