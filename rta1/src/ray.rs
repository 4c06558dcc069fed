//! Rays, and how a new ray leaves a surface without hitting it again.
//!
//! A hit point computed in floating point lies *near* the surface, on either side.
//! A secondary ray started exactly there may meet the same surface again at a tiny
//! `t` ("shadow acne"). Instead of a fixed epsilon, which is too small far from the
//! origin and too large in a small scene, every hit carries an absolute bound `err`
//! on its distance from the true surface, and [`Ray::spawn`] moves the origin along the
//! normal by a little more than that bound, to the side the new ray travels
//! (pbrt-v4 `OffsetRayOrigin`; Wächter & Binder, Ray Tracing Gems ch. 6).
//!
//! ## The offset floor
//!
//! A quadric's hit point carries `err = 8ε(‖c‖∞ + r)` ([`point_error`]; the floor's is 0
//! because its z is set exactly), and [`offset_origin`] moves by `2·err + 4ε‖p‖∞`. With
//! `M` the magnitude of the coordinates involved, the offset is therefore about
//! `20ε·M ≈ 4.4·10⁻¹⁵·M`: at `M = 10⁵` a ray starts some `4·10⁻¹⁰` units off its surface.
//! This is the **offset floor**, and what follows from it is a limit of `f64`, not of
//! the method:
//!
//! - two surfaces closer than the floor (a gap, a shell, a contact) can be jumped over
//!   by a spawned ray; anything wider is resolved — the test suite checks gaps of
//!   `10⁻⁴·scale` at scales `10⁻³…10⁴` moved `10⁵` from the origin (hard case A2), and
//!   shows images of a scene translated by `10⁵` or scaled by `10⁻³`/`10⁴` equal to the
//!   original within 1 in 8 bits (`tests/robustness.rs`);
//! - a point within `err` of a surface is *on* it: a ray that starts in that band may
//!   find the surface or not (hard case C2), and a ray exactly tangent to a surface may
//!   hit or miss (S5) — but `intersect` and the shadow test always agree.

use glam::DVec3;

/// A ray `origin + t · dir`; `dir` has unit length, so `t` is a distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Where the ray starts.
    pub origin: DVec3,
    /// Unit direction.
    pub dir: DVec3,
}

impl Ray {
    /// A ray from `origin` along `dir`, which is normalized here.
    pub fn new(origin: DVec3, dir: DVec3) -> Ray {
        Ray { origin, dir: dir.normalize_or_zero() }
    }

    /// The point at distance `t` along the ray.
    pub fn at(&self, t: f64) -> DVec3 {
        self.origin + t * self.dir
    }

    /// True when origin and direction are finite and the direction is not zero:
    /// only such rays are traced; anything else is treated as a miss.
    pub fn is_valid(&self) -> bool {
        self.origin.is_finite() && self.dir.is_finite() && self.dir != DVec3::ZERO
    }

    /// A ray leaving the surface point `p` (normal `n`, error bound `err`) along the
    /// unit direction `dir`, offset to the side of the surface `dir` points into.
    pub fn spawn(p: DVec3, n: DVec3, err: f64, dir: DVec3) -> Ray {
        Ray { origin: offset_origin(p, n, err, dir), dir }
    }
}

/// The origin for a ray leaving `p` along `dir`: `p` moved along `±n` by twice the
/// hit-point error bound plus the rounding of the move itself (a few ULPs of `|p|`).
pub fn offset_origin(p: DVec3, n: DVec3, err: f64, dir: DVec3) -> DVec3 {
    let rounding = 4.0 * f64::EPSILON * p.abs().max_element();
    let d = 2.0 * err + rounding;
    let side = if n.dot(dir) < 0.0 { -1.0 } else { 1.0 };
    p + n * (side * d)
}

/// `n · ε` bound helper: the error of a point computed as `c + q` where `|q| ≤ extent`,
/// a few rounding steps each of at most one ULP of the largest magnitude involved.
pub fn point_error(centre: DVec3, extent: f64) -> f64 {
    8.0 * f64::EPSILON * (centre.abs().max_element() + extent)
}
