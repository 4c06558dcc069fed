//! The observer: how pixel `(i, j)` becomes a ray (thesis §4.3.1–4.3.3).
//!
//! ```text
//! u = normalize(DIRVISION × ZENITH)
//! v = u × DIRVISION                        (DIRVISION normalized)
//! O = EYE + df · DIRVISION                 centre of the image plane
//! x = (i − nx/2) · tx,   y = (ny/2 − j) · ty      (i, j at the pixel centre: +0.5)
//! P = O + y·v + x·u;     ray: EYE + t (P − EYE), t > 0
//! ```
//!
//! The image plane is one unit tall with square pixels, `tx = ty = 1/ny`, so the
//! vertical field of view is `2·atan(1 / (2·df))` and a wider image sees more at the
//! sides, never a stretched picture. Rows run top to bottom (`j = 0` is the top row),
//! columns left to right.
//!
//! **Looking straight up or down.** `DIRVISION × ZENITH` vanishes when the eye looks
//! along the zenith. Then (and whenever the cross product is shorter than 1e-9, an
//! angle below 1e-9 rad) the camera uses +Y as its up vector instead: `u =
//! normalize(DIRVISION × Y)`. The result is a deterministic, orthonormal basis.
//!
//! **Projections.** Besides the thesis's perspective, [`Projection`] offers the other
//! cameras a POV-Ray, pbrt or Mitsuba user expects, on the same basis `(u, v, DIRVISION)`
//! and with the same pixel coordinates (`sx = px − nx/2`, `sy = ny/2 − py`):
//!
//! ```text
//! orthographic  origin = EYE + (sx·u + sy·v) · h/ny,  direction DIRVISION   (h: view height)
//! panorama      φ = 2π·px/nx − π,  λ = π/2 − π·py/ny                        (longitude, latitude)
//!               direction = cos λ (cos φ · DIRVISION + sin φ · u) + sin λ · v
//! fisheye       (x, y) = (sx, sy) / (ny/2),  ρ = √(x² + y²),  θ = ρ · fov/2   (equidistant)
//!               direction = cos θ · DIRVISION + sin θ (x·u + y·v)/ρ;  ρ > 1: no ray
//! ```
//!
//! The panorama covers the whole sphere whatever the image's shape (2:1 keeps it
//! undistorted), the centre of the image looking along `DIRVISION`. The fisheye's image
//! circle is as tall as the image; outside it [`Camera::covers`] is false and the
//! pixel is black with alpha 0, as in POV-Ray (which traces no ray there).

use crate::ray::Ray;
use crate::ZENITH;
use glam::DVec3;

/// How image-plane points become rays (see the [module docs](self)).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Projection {
    /// The thesis's pinhole camera: rays from the eye through an image plane one unit
    /// tall at distance [`Camera::focal`].
    #[default]
    Perspective,
    /// Parallel rays along the view direction from a rectangle through the eye,
    /// `height` world units tall (the width follows the image: square pixels).
    Orthographic {
        /// The view's height in world units, > 0.
        height: f64,
    },
    /// The equirectangular (longitude–latitude) panorama: 360° across, 180° down.
    Panorama,
    /// The equidistant fisheye: the angle from the view direction grows linearly with
    /// the distance from the image's centre, reaching `fov/2` on the image circle.
    Fisheye {
        /// The image circle's full angle in degrees, in (0, 360].
        fov: f64,
    },
}

impl Projection {
    /// The names the scene formats use: `perspective`, `orthographic`, `panorama`,
    /// `fisheye`.
    pub const NAMES: [&'static str; 4] = ["perspective", "orthographic", "panorama", "fisheye"];

    /// This projection's name, one of [`Projection::NAMES`].
    pub fn name(&self) -> &'static str {
        match self {
            Projection::Perspective => "perspective",
            Projection::Orthographic { .. } => "orthographic",
            Projection::Panorama => "panorama",
            Projection::Fisheye { .. } => "fisheye",
        }
    }
}

/// The thesis camera: eye, viewing direction and focal distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position (`EYE`).
    pub eye: DVec3,
    /// Unit viewing direction (`DIRVISION`).
    pub dir: DVec3,
    /// The viewing direction as the scene gave it, before normalization; kept so that a
    /// scene is written back exactly as it was read.
    pub look: DVec3,
    /// Right vector `u` of the image plane.
    pub u: DVec3,
    /// Up vector `v` of the image plane.
    pub v: DVec3,
    /// Focal distance `df`, > 0.
    pub focal: f64,
    /// Lens radius for depth of field (distributed ray tracing, §3.6.6); 0: a pinhole.
    pub aperture: f64,
    /// Distance along `dir` of the plane in sharp focus; used when `aperture` > 0.
    pub focus_distance: f64,
    /// Shutter interval `[open, close]` for motion blur; equal: an instant (no blur).
    pub shutter: (f64, f64),
    /// The projection; [`Camera::focal`] and the lens belong to the perspective one.
    pub projection: Projection,
}

impl Default for Camera {
    /// The thesis camera at the origin looking along +Y with focal distance 1.
    fn default() -> Camera {
        Camera::thesis(DVec3::ZERO, DVec3::Y, 1.0)
    }
}

impl Camera {
    /// The camera of a `.rta` scene. `dir` must be non-zero and `focal` > 0 (the scene
    /// loader checks both); `dir` need not be normalized.
    pub fn thesis(eye: DVec3, look: DVec3, focal: f64) -> Camera {
        let dir = look.normalize_or(DVec3::Y);
        let mut u = dir.cross(ZENITH);
        if u.length() < 1e-9 {
            u = dir.cross(DVec3::Y);
        }
        let u = u.normalize();
        let v = u.cross(dir).normalize();
        Camera {
            eye,
            dir,
            look,
            u,
            v,
            focal,
            aperture: 0.0,
            focus_distance: 1.0,
            shutter: (0.0, 0.0),
            projection: Projection::Perspective,
        }
    }

    /// True when the eye looks along the zenith and the +Y fallback up vector is used.
    pub fn uses_fallback_up(&self) -> bool {
        self.dir.cross(ZENITH).length() < 1e-9
    }

    /// The vertical field of view in degrees, `2·atan(1 / (2·df))`.
    pub fn vertical_fov_degrees(&self) -> f64 {
        2.0 * (0.5 / self.focal).atan().to_degrees()
    }

    /// The ray through the image-plane point at continuous pixel coordinates `(px, py)`
    /// of an `nx × ny` image: `(i + 0.5, j + 0.5)` is the centre of pixel `(i, j)`.
    /// Always finite; where [`Camera::covers`] is false (outside a fisheye's circle) it
    /// is the formula carried on, and the tracer does not follow it.
    pub fn ray(&self, px: f64, py: f64, nx: u32, ny: u32) -> Ray {
        let t = 1.0 / f64::from(ny);
        let x = (px - f64::from(nx) / 2.0) * t;
        let y = (f64::from(ny) / 2.0 - py) * t;
        match self.projection {
            // `P − EYE` without forming `P`: adding the eye and subtracting it again would
            // lose the direction's small components to the eye's magnitude (hard case K2).
            Projection::Perspective => {
                Ray::new(self.eye, self.focal * self.dir + y * self.v + x * self.u)
            }
            Projection::Orthographic { height } => {
                Ray::new(self.eye + height * (x * self.u + y * self.v), self.dir)
            }
            Projection::Panorama => {
                let lon = std::f64::consts::TAU * (px / f64::from(nx) - 0.5);
                let lat = std::f64::consts::PI * (0.5 - py / f64::from(ny));
                let (sin_lon, cos_lon) = lon.sin_cos();
                let (sin_lat, cos_lat) = lat.sin_cos();
                // At the poles cos λ is 0 (or 6e-17) and the direction is ±v: finite,
                // never NaN, whatever the longitude.
                Ray::new(
                    self.eye,
                    cos_lat * (cos_lon * self.dir + sin_lon * self.u) + sin_lat * self.v,
                )
            }
            Projection::Fisheye { fov } => {
                // The image circle is as tall as the image: (x, y) in units of its radius.
                let (x, y) = (2.0 * x, 2.0 * y);
                let rho = x.hypot(y);
                if rho == 0.0 {
                    return Ray::new(self.eye, self.dir);
                }
                let (sin_t, cos_t) = (rho * 0.5 * fov.to_radians()).sin_cos();
                Ray::new(self.eye, cos_t * self.dir + (sin_t / rho) * (x * self.u + y * self.v))
            }
        }
    }

    /// Whether the camera sees through `(px, py)`: false only outside a fisheye's image
    /// circle (`ρ > 1`), where the pixel is black and uncovered.
    pub fn covers(&self, px: f64, py: f64, nx: u32, ny: u32) -> bool {
        match self.projection {
            Projection::Fisheye { .. } => {
                let r = f64::from(ny) / 2.0;
                (px - f64::from(nx) / 2.0).hypot(r - py) <= r
            }
            _ => true,
        }
    }

    /// The ray through `(px, py)` from the point `lens` of the unit disc on a thin lens
    /// of radius [`Camera::aperture`] (Cook 1984; Potmesil & Chakravarty 1981): it
    /// passes through the point where the pinhole ray meets the focus plane, at
    /// distance [`Camera::focus_distance`] along `dir`, so that plane stays sharp.
    /// Only the perspective camera has a lens (the loaders refuse one on the others);
    /// any other projection gives its pinhole ray.
    pub fn ray_through_lens(&self, px: f64, py: f64, nx: u32, ny: u32, lens: (f64, f64)) -> Ray {
        let pin = self.ray(px, py, nx, ny);
        let perspective = self.projection == Projection::Perspective;
        if !perspective || self.aperture.is_nan() || self.aperture <= 0.0 {
            return pin;
        }
        let focus = pin.at(self.focus_distance / pin.dir.dot(self.dir));
        let origin = self.eye + self.aperture * (lens.0 * self.u + lens.1 * self.v);
        Ray::new(origin, focus - origin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_centre_pixel_ray_of_an_odd_image_looks_along_the_view_direction() {
        let c = Camera::thesis(DVec3::new(0.0, -10.0, 2.0), DVec3::Y, 1.0);
        let r = c.ray(1.5, 1.5, 3, 3);
        assert!((r.dir - DVec3::Y).length() < 1e-15);
    }

    #[test]
    fn u_points_right_and_v_points_up_for_a_level_camera() {
        let c = Camera::thesis(DVec3::ZERO, DVec3::Y, 1.0);
        assert_eq!(c.u, DVec3::X);
        assert_eq!(c.v, DVec3::Z);
    }

    #[test]
    fn looking_straight_up_or_down_gives_an_orthonormal_basis() {
        for d in [DVec3::Z, -DVec3::Z, DVec3::new(1e-12, 0.0, 1.0)] {
            let c = Camera::thesis(DVec3::ZERO, d, 1.0);
            assert!(c.uses_fallback_up());
            for (a, b, want) in [
                (c.u, c.u, 1.0),
                (c.v, c.v, 1.0),
                (c.dir, c.dir, 1.0),
                (c.u, c.v, 0.0),
                (c.u, c.dir, 0.0),
                (c.v, c.dir, 0.0),
            ] {
                assert!((a.dot(b) - want).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn the_field_of_view_follows_the_focal_distance() {
        let c = Camera::thesis(DVec3::ZERO, DVec3::Y, 0.5);
        assert!((c.vertical_fov_degrees() - 90.0).abs() < 1e-12);
    }

    /// A level camera at `eye` looking along +Y: `u` = +X, `v` = +Z.
    fn level(eye: DVec3, projection: Projection) -> Camera {
        Camera { projection, ..Camera::thesis(eye, DVec3::Y, 1.0) }
    }

    #[test]
    fn an_orthographic_camera_maps_a_world_point_to_its_pixel_with_parallel_rays() {
        let eye = DVec3::new(3.0, -7.0, 2.0);
        let c = level(eye, Projection::Orthographic { height: 4.0 });
        let (nx, ny) = (40, 20);
        // Pixel (30, 5)'s centre: 10.5 pixels right of the centre and 4.5 up, at
        // 4/20 = 0.2 world units a pixel; any point along +Y from there.
        let p = eye + DVec3::new(10.5 * 0.2, 12.0, 4.5 * 0.2);
        let r = c.ray(30.5, 5.5, nx, ny);
        assert_eq!(r.dir, DVec3::Y);
        let t = (p - r.origin).dot(r.dir);
        assert!((r.at(t) - p).length() < 1e-12, "{:?} misses {p:?}", r.at(t));
        for (px, py) in [(0.0, 0.0), (40.0, 20.0), (7.25, 13.5)] {
            assert_eq!(c.ray(px, py, nx, ny).dir, DVec3::Y);
            assert!(c.covers(px, py, nx, ny));
        }
    }

    #[test]
    fn a_panorama_pixel_looks_along_its_longitude_and_latitude() {
        let c = level(DVec3::ZERO, Projection::Panorama);
        let (nx, ny) = (64, 32);
        for (px, py) in [(0.5, 0.5), (16.5, 8.5), (32.0, 16.0), (47.5, 30.5), (63.5, 31.5)] {
            let lon = std::f64::consts::TAU * (px / 64.0 - 0.5);
            let lat = std::f64::consts::PI * (0.5 - py / 32.0);
            let want = DVec3::new(lat.cos() * lon.sin(), lat.cos() * lon.cos(), lat.sin());
            assert!((c.ray(px, py, nx, ny).dir - want).length() < 1e-15, "({px}, {py})");
        }
        // The centre looks along the view direction, a quarter across to the left.
        assert!((c.ray(32.0, 16.0, nx, ny).dir - DVec3::Y).length() < 1e-15);
        assert!((c.ray(16.0, 16.0, nx, ny).dir + DVec3::X).length() < 1e-15);
    }

    #[test]
    fn a_panorama_s_poles_are_straight_up_and_down_for_every_longitude() {
        let c = level(DVec3::ZERO, Projection::Panorama);
        for k in 0..=8 {
            let px = 8.0 * f64::from(k);
            let (top, bottom) = (c.ray(px, 0.0, 64, 32).dir, c.ray(px, 32.0, 64, 32).dir);
            assert!(top.is_finite() && bottom.is_finite());
            assert!((top - DVec3::Z).length() < 1e-15 && (bottom + DVec3::Z).length() < 1e-15);
        }
    }

    #[test]
    fn a_fisheye_turns_the_distance_from_the_centre_into_the_angle_from_the_axis() {
        for fov in [180.0, 120.0, 360.0] {
            let c = level(DVec3::ZERO, Projection::Fisheye { fov });
            let (nx, ny) = (30, 20);
            for (px, py) in [(15.0, 10.0), (25.0, 10.0), (15.0, 0.0), (20.0, 14.0), (9.0, 3.0)] {
                let rho = (px - 15.0_f64).hypot(10.0 - py) / 10.0;
                let dir = c.ray(px, py, nx, ny).dir;
                let angle = dir.dot(DVec3::Y).clamp(-1.0, 1.0).acos();
                let want = rho * (fov / 2.0_f64).to_radians();
                assert!((angle - want).abs() < 1e-7, "fov {fov}, ({px}, {py}): {angle} ≠ {want}");
                assert!(c.covers(px, py, nx, ny));
                if rho > 0.0 {
                    // The direction leans the way the pixel lies from the centre.
                    let side = DVec3::new(px - 15.0, 0.0, 10.0 - py).normalize();
                    let lean = (dir - dir.dot(DVec3::Y) * DVec3::Y).normalize();
                    assert!(want >= std::f64::consts::PI || (lean - side).length() < 1e-9);
                }
            }
            assert!(!c.covers(0.5, 0.5, nx, ny) && !c.covers(15.0, 20.01, nx, ny));
            assert!(c.ray(0.0, 0.0, nx, ny).dir.is_finite());
        }
    }

    #[test]
    fn a_lens_belongs_to_the_perspective_camera_alone() {
        let mut c = level(DVec3::ZERO, Projection::Panorama);
        c.aperture = 0.5;
        assert_eq!(c.ray_through_lens(3.5, 2.5, 8, 4, (0.7, 0.1)), c.ray(3.5, 2.5, 8, 4));
    }
}
