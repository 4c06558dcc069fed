//! # rta's whole-system tests
//!
//! One test binary; each module below is one topic, roughly in the order a reader meets
//! the system. Unit tests of single functions live beside the code in each crate.
//!
//! Run everything with `cargo test --release`; one topic with
//! `cargo test --release -p rta-tests -- closed_form`.

// Running the `rta` command, scratch directories, reading images back.
mod support;

// A diffuse sphere under one lamp: every pixel equals cos θ / d² · I · C (thesis §4.3.9).
mod closed_form;

// The `.rta` format: every field, and the exact `path:line:col` message for a bad value.
mod rta_format;

// `rta render` and `rta check` as a user runs them: outputs, determinism, stats, errors.
mod render_cli;

// The invariants written in ARCHITECTURE.md that a test can check.
mod architecture;

// RTA2, the display layer: screens and palettes in indexed PNGs, dithering, the window
// under Xvfb, the terminal's ANSI text, the example display outside rta2, rta2 ⊥ rta1.
mod display;

// The illumination-model catalogue: every model renders, Hall's adaptive depth, example 07.
mod models;

// `rta export --to povray`: every scene's POV-Ray twin renders, through the same camera.
mod povray_twins;
