//! Whole-system tests.

// The illumination-model catalogue: every model renders, Hall's adaptive depth, example 07.
mod models;
