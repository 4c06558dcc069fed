//! An environment image for the sky: a latitude–longitude (equirectangular) map of the
//! light arriving from every direction, in linear RGB.
//!
//! The world is z-up (thesis `CENIT`): a direction `d` maps to longitude
//! `φ = atan2(d.y, d.x)` and polar angle `θ = acos(d.z)`, and to the image point
//! `u = 0.5 + φ/2π` (columns, left to right), `v = θ/π` (rows, top = zenith). The value is
//! interpolated bilinearly between pixel centres; columns wrap around.

use crate::Rgb;
use glam::DVec3;

/// A lat-long environment map.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Environment {
    width: usize,
    height: usize,
    pixels: Vec<Rgb>,
}

impl Environment {
    /// A map of `width × height` pixels, row by row from the top; `None` when the sizes
    /// do not match, either is 0, or a value is negative or not finite.
    pub fn new(width: usize, height: usize, pixels: Vec<Rgb>) -> Option<Environment> {
        let ok = width > 0
            && height > 0
            && pixels.len() == width * height
            && pixels.iter().all(|p| p.is_finite() && p.min_element() >= 0.0);
        ok.then_some(Environment { width, height, pixels })
    }

    /// The light arriving along the unit direction `dir` (from the sky towards `-dir`).
    pub fn colour(&self, dir: DVec3) -> Rgb {
        let d = dir.normalize_or(DVec3::Z);
        let u = 0.5 + d.y.atan2(d.x) / std::f64::consts::TAU;
        let v = d.z.clamp(-1.0, 1.0).acos() / std::f64::consts::PI;
        let x = u * self.width as f64 - 0.5;
        let y = (v * self.height as f64 - 0.5).clamp(0.0, (self.height - 1) as f64);
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let col = |i: f64| (i as i64).rem_euclid(self.width as i64) as usize;
        let row = |j: f64| (j as usize).min(self.height - 1);
        let at = |i: f64, j: f64| self.pixels[row(j) * self.width + col(i)];
        let top = at(x0, y0).lerp(at(x0 + 1.0, y0), fx);
        let bottom = at(x0, y0 + 1.0).lerp(at(x0 + 1.0, y0 + 1.0), fx);
        top.lerp(bottom, fy)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_zenith_is_the_top_row_and_the_nadir_the_bottom() {
        let px = vec![Rgb::X, Rgb::X, Rgb::Y, Rgb::Y, Rgb::Z, Rgb::Z];
        let e = Environment::new(2, 3, px).unwrap_or_default();
        assert_eq!(e.colour(DVec3::Z), Rgb::X);
        assert_eq!(e.colour(-DVec3::Z), Rgb::Z);
        assert!((e.colour(DVec3::X) - Rgb::Y).length() < 1e-12);
    }
}
