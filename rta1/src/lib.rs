//! # RTA1 — primitives, vectors, tracing and illumination
//!
//! This crate is the thesis's module RTA1: "the data structures for the graphic
//! primitives, the scene, the observer and a flat surface, and all the routines for
//! ray tracing, illumination and vectors. *This is the module to edit when one wants
//! to change the illumination model.*" (thesis §4.3).
//!
//! Reading order for a first visit — the thesis's sentence, "primitives, vectors, tracing
//! and illumination", one folder each:
//!
//! 1. [`camera`], [`ray`], [`optics`] — the vectors: how a pixel becomes a ray (thesis
//!    §4.3.1–4.3.3), rays, reflection and refraction.
//! 2. [`primitives`] — where a ray meets a surface (§4.3.5–4.3.6): the [`primitives::Shape`]
//!    trait and one file per shape.
//! 3. [`scene`] — the scene database the tracer walks: objects, materials, lamps, the sky,
//!    and its [`scene::Plan`].
//! 4. [`trace`] — the tracer, which owns recursion, shadows, the sky and the depth limit,
//!    and the [`trace::Context`] a model asks for them.
//! 5. [`illum`] — illumination models; [`illum::thesis`] is the thesis's own (§4.4).
//! 6. [`sampling`] — pixel samples, Sobol sequences and warps for distributed ray tracing.
//! 7. [`radiosity`] — the thesis's §3.7.5 and its future work: patches, form factors and
//!    the diffuse system `Bᵢ = Eᵢ + ρᵢ Σⱼ Fᵢⱼ Bⱼ`, solved independently of the camera.
//! 8. [`texture`] — procedural solid textures (Perlin's noise; checker, marble, wood,
//!    granite) that give a hit its colour.
//!
//! [`trace::accel`] holds the acceleration structures: speed only — every answer equals
//! the plain loop's; skip it on a first reading. It sits inside `trace` because only the
//! tracer uses it, so the crate's module list reads as the thesis's sentence.
//!
//! The walkthrough (`rta::book` in `cargo doc --open -p rta`, English and Spanish) tours this
//! crate in its chapter 2, with runnable programs in `rta/examples/`.
//!
//! ## Precision
//!
//! Geometry and shading use `f64` ([`glam::DVec3`]). The thesis's scenes mix a floor that
//! runs to the horizon with small spheres; in `f32` a checkerboard loses its fractional
//! bits beyond 2²³ units, a sphere of radius 1e-2 at distance 1e4 is misclassified by the
//! textbook quadratic, and hit points far from the origin need offsets larger than the
//! features they separate. In `f64` all of these move out past any scene a user writes,
//! and the cost on a CPU is small: the hot loops are bound by branches and memory, not by
//! vector width. Pixels leave this crate as `f32` linear RGB.
//!
//! One exception, by measurement: triangle meshes ([`primitives::mesh`], [`trace::accel::mesh_bvh`]) keep their
//! vertices in `f32` about the mesh's centre — the precision of the OBJ and glTF files
//! they come from — and trace them in four-lane `f32`, with the same watertightness and
//! self-intersection guarantees (`f32` error bounds) and the ray origin kept to `f64`
//! precision. Half the memory and four lanes per SSE register make a million-triangle
//! mesh several times faster to trace.
//!
//! ## What this crate promises
//!
//! It does no I/O and does not fail: every function returns a value or an `Option`.
//! Non-finite inputs (a NaN in a ray) give "no hit", never a NaN pixel.

pub mod camera;
pub mod optics;
pub mod ray;

pub mod primitives;

pub mod scene;

pub mod texture;

pub mod trace;

pub mod illum;

pub mod sampling;

pub mod radiosity;

pub use glam::DVec3;

/// A linear RGB colour (or intensity) in `f64`.
///
/// Colours are plain vectors so that the illumination formulas read as in the thesis:
/// `kd * c * i` is a component-wise product.
pub type Rgb = DVec3;

/// The world's up direction: the thesis's scenes are z-up (`CENIT = (0, 0, 1)`).
pub const ZENITH: DVec3 = DVec3::Z;
