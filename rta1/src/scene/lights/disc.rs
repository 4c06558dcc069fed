//! A disc area light of uniform radiance, emitting on the side of its normal.
//!
//! ```text
//! q = centre + r (x t + y b),  (x, y) = concentric_disc(u)   (t, b ⊥ n),  A = π r²
//! pdf_ω = d²/(A cos θe),  value = Le A cos θe/d²
//! ```

use super::quad::{area_pdf, area_sample, one_sided};
use super::{Emitter, Incident};
use crate::ray::Ray;
use crate::sampling::warps::{basis, concentric_disc};
use crate::Rgb;
use glam::DVec3;
use std::f64::consts::PI;

/// A disc light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disc {
    /// Centre.
    pub centre: DVec3,
    /// Unit normal: the side that emits.
    pub normal: DVec3,
    /// Radius, > 0.
    pub radius: f64,
    /// Emitted radiance.
    pub radiance: Rgb,
}

impl Disc {
    /// The area `π r²`.
    pub fn area(&self) -> f64 {
        PI * self.radius * self.radius
    }
}

impl Emitter for Disc {
    fn sample(&self, p: DVec3, u: (f64, f64)) -> Option<Incident> {
        let (x, y) = concentric_disc(u);
        let (t, b) = basis(self.normal);
        let q = self.centre + self.radius * (x * t + y * b);
        area_sample(p, q, self.normal, self.area(), self.radiance)
    }

    fn pdf(&self, p: DVec3, q: DVec3) -> f64 {
        area_pdf(p, q, self.normal, self.area())
    }

    fn intersect(&self, ray: &Ray, t_max: f64) -> Option<f64> {
        let dn = ray.dir.dot(self.normal);
        if dn == 0.0 || !dn.is_finite() {
            return None;
        }
        let t = (self.centre - ray.origin).dot(self.normal) / dn;
        let inside = (ray.at(t) - self.centre).length_squared() <= self.radius * self.radius;
        (t > 0.0 && t < t_max && inside).then_some(t)
    }

    fn normal(&self, _q: DVec3) -> DVec3 {
        self.normal
    }

    fn radiance(&self, _q: DVec3, dir: DVec3) -> Rgb {
        one_sided(self.radiance, self.normal, dir)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A disc of radius r facing a point on its axis at distance h: irradiance
    /// `π L r²/(r² + h²)` (cornell-box.md §8.4).
    #[test]
    fn the_mean_estimate_is_the_coaxial_form_factor() {
        let d = Disc {
            centre: DVec3::new(0.0, 0.0, 2.0),
            normal: -DVec3::Z,
            radius: 1.5,
            radiance: Rgb::ONE,
        };
        let n = 300;
        let mut e = 0.0;
        for i in 0..n {
            for j in 0..n {
                let u = ((f64::from(i) + 0.5) / f64::from(n), (f64::from(j) + 0.5) / f64::from(n));
                let s = d.sample(DVec3::ZERO, u).unwrap_or_else(|| panic!("the front side is lit"));
                e += s.value.x * s.dir.z / f64::from(n * n);
            }
        }
        let want = PI * 1.5 * 1.5 / (1.5 * 1.5 + 4.0);
        assert!((e - want).abs() < 1e-4 * want, "{e} vs {want}");
        let ray = Ray::new(DVec3::new(1.4, 0.0, 0.0), DVec3::Z);
        assert_eq!(d.intersect(&ray, 10.0), Some(2.0));
        assert_eq!(d.intersect(&Ray::new(DVec3::new(1.6, 0.0, 0.0), DVec3::Z), 10.0), None);
    }
}
