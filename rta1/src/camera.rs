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

use crate::ray::Ray;
use crate::ZENITH;
use glam::DVec3;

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
    pub fn ray(&self, px: f64, py: f64, nx: u32, ny: u32) -> Ray {
        let t = 1.0 / f64::from(ny);
        let x = (px - f64::from(nx) / 2.0) * t;
        let y = (f64::from(ny) / 2.0 - py) * t;
        // `P − EYE` without forming `P`: adding the eye and subtracting it again would
        // lose the direction's small components to the eye's magnitude (hard case K2).
        Ray::new(self.eye, self.focal * self.dir + y * self.v + x * self.u)
    }

    /// The ray through `(px, py)` from the point `lens` of the unit disc on a thin lens
    /// of radius [`Camera::aperture`] (Cook 1984; Potmesil & Chakravarty 1981): it
    /// passes through the point where the pinhole ray meets the focus plane, at
    /// distance [`Camera::focus_distance`] along `dir`, so that plane stays sharp.
    pub fn ray_through_lens(&self, px: f64, py: f64, nx: u32, ny: u32, lens: (f64, f64)) -> Ray {
        let pin = self.ray(px, py, nx, ny);
        if self.aperture.is_nan() || self.aperture <= 0.0 {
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
}
