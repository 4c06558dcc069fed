//! A parallelogram area light of uniform radiance, emitting on one side.
//!
//! ```text
//! q(u, v) = corner + u·edge1 + v·edge2,   (u, v) ∈ [0, 1)²,   A = |edge1 × edge2|
//! n = (edge1 × edge2)/A  (the emitting side)
//! area sampling: pdf_A = 1/A,  pdf_ω = d²/(A cos θe),  value = Le/pdf_ω = Le A cos θe/d²
//! ```

use super::{Emitter, Incident, SHORTEN};
use crate::ray::Ray;
use crate::Rgb;
use glam::DVec3;

/// A quad light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quad {
    /// One corner.
    pub corner: DVec3,
    /// The edge from the corner to its first neighbour.
    pub edge1: DVec3,
    /// The edge from the corner to its other neighbour; `edge1 × edge2` is the side
    /// that emits.
    pub edge2: DVec3,
    /// Emitted radiance.
    pub radiance: Rgb,
}

impl Quad {
    /// `edge1 × edge2`: the normal scaled by the area.
    fn cross(&self) -> DVec3 {
        self.edge1.cross(self.edge2)
    }

    /// The area.
    pub fn area(&self) -> f64 {
        self.cross().length()
    }

    /// The centre.
    pub fn centre(&self) -> DVec3 {
        self.corner + 0.5 * (self.edge1 + self.edge2)
    }
}

/// Light from the point `q` of a flat emitter of unit normal `n`, area `area` and
/// radiance `le` arriving at `p`, for a point drawn uniformly over the area (shared by
/// the quad and the disc).
pub(super) fn area_sample(p: DVec3, q: DVec3, n: DVec3, area: f64, le: Rgb) -> Option<Incident> {
    let to = q - p;
    let d2 = to.length_squared();
    let d = d2.sqrt();
    let dir = to / d;
    let cos_e = -dir.dot(n);
    if !(cos_e > 0.0) || !(d > 0.0) {
        return None;
    }
    let pdf = d2 / (area * cos_e);
    Some(Incident { dir, dist: d * SHORTEN, value: le / pdf, pdf })
}

/// The radiance a flat emitter of normal `n` and radiance `le` sends along `-dir`: `le`
/// on the emitting side, nothing behind (shared by the quad and the disc).
pub(super) fn one_sided(le: Rgb, n: DVec3, dir: DVec3) -> Rgb {
    if dir.dot(n) < 0.0 {
        le
    } else {
        Rgb::ZERO
    }
}

/// The density of [`area_sample`] for the point `q`.
pub(super) fn area_pdf(p: DVec3, q: DVec3, n: DVec3, area: f64) -> f64 {
    let to = q - p;
    let d2 = to.length_squared();
    let cos_e = -to.dot(n) / d2.sqrt();
    if cos_e > 0.0 {
        d2 / (area * cos_e)
    } else {
        0.0
    }
}

impl Emitter for Quad {
    fn sample(&self, p: DVec3, u: (f64, f64)) -> Option<Incident> {
        let q = self.corner + u.0 * self.edge1 + u.1 * self.edge2;
        area_sample(p, q, self.normal(q), self.area(), self.radiance)
    }

    fn pdf(&self, p: DVec3, q: DVec3) -> f64 {
        area_pdf(p, q, self.normal(q), self.area())
    }

    fn intersect(&self, ray: &Ray, t_max: f64) -> Option<f64> {
        let n = self.cross();
        let dn = ray.dir.dot(n);
        if dn == 0.0 || !dn.is_finite() {
            return None;
        }
        let t = (self.corner - ray.origin).dot(n) / dn;
        if !(t > 0.0 && t < t_max) {
            return None;
        }
        // The point's coordinates along the edges, by the dual basis of the plane.
        let w = ray.at(t) - self.corner;
        let nn = n.length_squared();
        let a = w.cross(self.edge2).dot(n) / nn;
        let b = self.edge1.cross(w).dot(n) / nn;
        ((0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&b)).then_some(t)
    }

    fn normal(&self, _q: DVec3) -> DVec3 {
        self.cross().normalize_or_zero()
    }

    fn radiance(&self, q: DVec3, dir: DVec3) -> Rgb {
        one_sided(self.radiance, self.normal(q), dir)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit square at height 1 facing down onto the origin: the mean of the estimate
    /// over its area is the irradiance's integrand, `L ∫ cos θ cos θe / d² dA`, which is
    /// π L F with F the corner form factor of a unit square at distance 1 summed over
    /// the four quarters (the square centred above the point).
    #[test]
    fn the_mean_estimate_is_the_form_factor() {
        let q = Quad {
            corner: DVec3::new(-0.5, -0.5, 1.0),
            edge1: DVec3::new(0.0, 1.0, 0.0),
            edge2: DVec3::new(1.0, 0.0, 0.0),
            radiance: Rgb::ONE,
        };
        assert!(q.normal(DVec3::ZERO).z < 0.0);
        let n = 400;
        let mut e = 0.0;
        for i in 0..n {
            for j in 0..n {
                let u = ((f64::from(i) + 0.5) / f64::from(n), (f64::from(j) + 0.5) / f64::from(n));
                let s = q.sample(DVec3::ZERO, u).unwrap_or_else(|| panic!("the front side is lit"));
                e += s.value.x * s.dir.z / f64::from(n * n);
                assert!(
                    (s.pdf - q.pdf(DVec3::ZERO, DVec3::ZERO + s.dir * s.dist / SHORTEN)).abs()
                        < 1e-9 * s.pdf
                );
            }
        }
        // F for a point under the centre of a 1 × 1 square at c = 1: four corner
        // rectangles of 0.5 × 0.5 (cornell-box.md §8.5).
        let (a, b) = (0.5f64, 0.5f64);
        let corner = (a / (1.0 + a * a).sqrt() * (b / (1.0 + a * a).sqrt()).atan()
            + b / (1.0 + b * b).sqrt() * (a / (1.0 + b * b).sqrt()).atan())
            / (2.0 * std::f64::consts::PI);
        let want = std::f64::consts::PI * 4.0 * corner;
        assert!((e - want).abs() < 1e-4 * want, "{e} vs {want}");
        // The back side emits nothing.
        assert!(q.sample(DVec3::new(0.0, 0.0, 2.0), (0.5, 0.5)).is_none());
    }

    #[test]
    fn rays_meet_the_parallelogram_and_nothing_beside_it() {
        let q = Quad {
            corner: DVec3::ZERO,
            edge1: DVec3::new(2.0, 0.0, 0.0),
            edge2: DVec3::new(1.0, 1.0, 0.0),
            radiance: Rgb::ONE,
        };
        let down = |x: f64, y: f64| Ray::new(DVec3::new(x, y, 3.0), -DVec3::Z);
        assert_eq!(q.intersect(&down(1.5, 0.5), 10.0), Some(3.0));
        assert_eq!(q.intersect(&down(0.2, 0.5), 10.0), None);
        assert_eq!(q.intersect(&down(2.9, 0.95), 10.0), Some(3.0));
        assert_eq!(q.intersect(&down(1.5, 0.5), 2.0), None);
        // Seen from above (its front, +z), it shows its radiance; from below, black.
        assert_eq!(q.radiance(DVec3::new(1.5, 0.5, 0.0), -DVec3::Z), Rgb::ONE);
        assert_eq!(q.radiance(DVec3::new(1.5, 0.5, 0.0), DVec3::Z), Rgb::ZERO);
    }
}
