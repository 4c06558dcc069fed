//! # Adding a primitive
//!
//! The thesis's primitives are quadrics (§4.3.5): substituting the ray `o + t·d` into the
//! surface's equation gives the distances `t` where the ray meets it, and the normal is the
//! equation's gradient there (§4.3.6). A new primitive answers the same two questions, the
//! required methods of [`Shape`](super::Shape):
//!
//! - `roots(ray)` — where the ray's *line* meets the surface, nearest first (both may be
//!   negative: the tracer keeps the nearest `0 < t < t_max`);
//! - `surface_at(p)` — the exact point on the surface nearest `p`, its outward unit normal,
//!   and a bound on the point's error (what the spawned rays' offsets are made of, see
//!   [`crate::ray`]).
//!
//! Its defaulted hooks say more when the shape can: `bounds` (a box, so it goes into the
//! BVH rather than being tested by every ray), `contains` and `volume` (a solid, so nested
//! glass knows the medium inside it, [`crate::scene::medium`]), and `spans` (the intervals
//! of the ray inside the solid, for CSG, [`super::csg`]: the default, one interval between
//! the two roots, is right for a convex solid; a torus gives two). A shape placed by a
//! [`super::frame::Frame`] works in its local coordinates and gets any scale, rotation
//! and translation from the loader's `translate`/`rotate`/`scale` keys; the shipped
//! [`super::disc`] is the example below in a frame.
//!
//! ## 1. The shape
//!
//! A disc of radius `r` in the plane `z = h`, facing up: the plane gives one root
//! `t = (h − o_z) / d_z`, kept when the point lies within `r` of the axis.
//!
//! ```text
//! t = (h − o_z) / d_z,   |(o + t·d)_xy − c_xy| ≤ r,   N = (0, 0, 1)
//! ```
//!
//! ```
//! use rta1::trace::accel::bvh::Aabb;
//! use rta1::primitives::{Shape, SurfacePoint};
//! use rta1::ray::Ray;
//! use rta1::DVec3;
//!
//! /// A horizontal disc facing up.
//! pub struct Disc {
//!     pub centre: DVec3,
//!     pub radius: f64,
//! }
//!
//! impl Shape for Disc {
//!     fn roots(&self, ray: &Ray) -> Option<(f64, f64)> {
//!         let t = (self.centre.z - ray.origin.z) / ray.dir.z;
//!         let p = ray.origin + t * ray.dir - self.centre;
//!         // A ray parallel to the disc gives t = ±∞ or NaN, and the test below is false.
//!         (p.x * p.x + p.y * p.y <= self.radius * self.radius).then_some((t, t))
//!     }
//!
//!     fn surface_at(&self, p: DVec3) -> SurfacePoint {
//!         let point = DVec3::new(p.x, p.y, self.centre.z);
//!         // The point is rounded to the plane's height: a few ULPs of its magnitude.
//!         let err = 4.0 * f64::EPSILON * point.abs().max_element();
//!         SurfacePoint { point, normal: DVec3::Z, err }
//!     }
//!
//!     fn bounds(&self) -> Option<Aabb> {
//!         let r = DVec3::new(self.radius, self.radius, 0.0);
//!         Some(Aabb { min: self.centre - r, max: self.centre + r }.padded())
//!     }
//! }
//!
//! let disc = Disc { centre: DVec3::new(0.0, 0.0, 1.0), radius: 0.5 };
//! let down = Ray { origin: DVec3::new(0.2, 0.1, 3.0), dir: -DVec3::Z };
//! assert_eq!(disc.intersect(&down, f64::INFINITY), Some(2.0));
//! let beside = Ray { origin: DVec3::new(0.6, 0.0, 3.0), dir: -DVec3::Z };
//! assert_eq!(disc.intersect(&beside, f64::INFINITY), None);
//! ```
//!
//! `intersect`, the nearest root in `(0, t_max)`, comes from the trait: the shape is now
//! usable on its own, by tests and by hand.
//!
//! ## 2. The places to touch
//!
//! To make it part of scenes:
//!
//! 1. **Its file**, `rta1/src/primitives/disc.rs`, with the formula and the section on top
//!    (as [`quadric`](super::quadric) does) and its unit tests; `pub mod disc;` in
//!    `primitives/mod.rs`.
//! 2. **The dispatch list** in `primitives/mod.rs`: a variant of
//!    [`Primitive`](super::Primitive), its name in `Primitive::kind`, and one arm in each
//!    method of `impl Shape for Primitive` — the compiler lists every `match` that misses
//!    it. The BVH, shadows, the light buffers, nested glass and every illumination model
//!    then use it with no further change.
//! 3. **Its loader keys**: the TOML reader (`rta/src/scene/toml_file/objects.rs`) gets
//!    the table's keys and their `path:line:col` errors; the exporters
//!    (`rta/src/export/`) write its twin or refuse the scene by name; `rta convert` to
//!    `.rta` refuses it (the thesis's format has no disc).
//! 4. **Its hard cases**: a row in `tests/HARD_CASES.md` and its test (grazing rays, a far
//!    origin, a tiny radius), as every primitive has.
