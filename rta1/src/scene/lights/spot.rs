//! A spot light: a point light whose intensity falls off from its axis.
//!
//! ```text
//! cos θ = −ωi · axis   (θ the angle between the axis and the direction to the lit point)
//! s = clamp((cos θ − cos θouter)/(cos θinner − cos θouter), 0, 1)
//! I(θ) = I · s²(3 − 2s)              (smoothstep in cos θ, as POV-Ray's spotlight)
//! ```
//!
//! Full intensity inside the inner cone, none outside the outer one, and a falloff with
//! no kink at either edge between them.

use super::{Emitter, Incident, SHORTEN};
use crate::Rgb;
use glam::DVec3;
use std::f64::consts::PI;

/// A spot light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spot {
    /// Position.
    pub position: DVec3,
    /// Unit direction of the axis.
    pub axis: DVec3,
    /// Intensity on the axis, in the lamps' unit.
    pub intensity: Rgb,
    /// Half-angle of the cone of full intensity, degrees, ≥ 0 (degrees, as scene files
    /// give it, so that a written scene reads back the same number).
    pub inner: f64,
    /// Half-angle of the cone outside which no light leaves, degrees, ≥ `inner` (equal:
    /// a hard edge), < 180.
    pub outer: f64,
}

impl Spot {
    /// The fraction of the axis intensity sent along the unit direction `d` away
    /// from the light.
    pub fn falloff(&self, d: DVec3) -> f64 {
        let c = d.dot(self.axis);
        let (ci, co) = (self.inner.to_radians().cos(), self.outer.to_radians().cos());
        if c <= co {
            return 0.0;
        }
        if c >= ci {
            return 1.0;
        }
        let s = ((c - co) / (ci - co)).clamp(0.0, 1.0);
        s * s * (3.0 - 2.0 * s)
    }
}

impl Emitter for Spot {
    fn sample(&self, p: DVec3, _u: (f64, f64)) -> Option<Incident> {
        let to = self.position - p;
        let d2 = to.length_squared();
        let d = d2.sqrt();
        let dir = to / d;
        let k = self.falloff(-dir);
        if !(k > 0.0) || !(d > 0.0) {
            return None;
        }
        Some(Incident { dir, dist: d * SHORTEN, value: self.intensity * (PI * k / d2), pdf: 0.0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_inside_the_inner_cone_none_outside_the_outer_smooth_between() {
        let s = Spot {
            position: DVec3::ZERO,
            axis: -DVec3::Z,
            intensity: Rgb::ONE,
            inner: 20.0,
            outer: 30.0,
        };
        let at = |deg: f64| {
            let a = f64::to_radians(deg);
            s.falloff(DVec3::new(a.sin(), 0.0, -a.cos()))
        };
        assert_eq!(at(0.0), 1.0);
        assert_eq!(at(19.9), 1.0);
        assert_eq!(at(30.1), 0.0);
        assert!(at(25.0) > 0.3 && at(25.0) < 0.7);
        assert!(at(21.0) > at(25.0) && at(25.0) > at(29.0));
        let lit = s
            .sample(DVec3::new(0.0, 0.0, -2.0), (0.0, 0.0))
            .unwrap_or_else(|| panic!("on the axis"));
        assert!((lit.value.x - PI / 4.0).abs() < 1e-15);
        assert!(s.sample(DVec3::new(0.0, 0.0, 2.0), (0.0, 0.0)).is_none());
    }
}
