//! Radiosity for diffuse environments (thesis §3.7.5; its conclusion's "future work"):
//! every surface cut into patches of one radiosity each, light exchanged between them
//! through form factors, and the linear system solved once for the whole scene —
//! independent of the camera.
//!
//! ```text
//! Bᵢ = Eᵢ + ρᵢ Σⱼ Fᵢⱼ Bⱼ,        Fᵢⱼ = (1/Aᵢ) ∫_Aᵢ ∫_Aⱼ V cos θᵢ cos θⱼ / (π r²) dAⱼ dAᵢ
//! ```
//!
//! B is radiosity (power leaving per unit area; an ideal diffuse surface of radiosity B
//! has radiance B/π in every direction), E the emitted part (the thesis's emissivity ε),
//! ρ the diffuse reflectance (its `R_d`), F the form factor.
//!
//! Reading order: [`patch`] (what a patch is, and the quadrature over it),
//! [`form_factor`] (three ways to compute F: the contour integral, ray casting and the
//! hemicube), [`solve`] (Jacobi, Gauss–Seidel, progressive refinement), and
//! [`visibility`] (the V in F).
//!
//! This module is the solver alone: the patches come from the caller, and nothing here
//! is wired into a render yet.

pub mod form_factor;
pub mod patch;
pub mod scene;
pub mod solve;
pub mod visibility;

pub use patch::Patch;
