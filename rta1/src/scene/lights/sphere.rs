//! An emissive sphere object as a light, sampled by the cone it subtends.
//!
//! ```text
//! sin θmax = r/d,  ωi uniform in the cone:  pdf_ω = 1/(2π (1 − cos θmax)),  value = Le/pdf_ω
//! as a lamp at its centre: the sphere's radiant intensity L π r², i.e. a lamp of I = L r²
//! ```

use super::{Emitter, Incident, SHORTEN};
use crate::primitives::quadric::Sphere;
use crate::sampling::warps::{cone_pdf, sphere_cone, uniform_cone};
use crate::Rgb;
use glam::DVec3;

/// The light of an emissive sphere object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmissiveSphere {
    /// The sphere.
    pub sphere: Sphere,
    /// Its emission (radiance leaving its outside).
    pub radiance: Rgb,
    /// The object's index in [`crate::scene::Scene::objects`].
    pub object: u32,
}

impl EmissiveSphere {
    /// The distance from `p` along the unit `dir` to the near side of the sphere.
    fn near(&self, p: DVec3, dir: DVec3) -> f64 {
        let to = self.sphere.centre - p;
        let b = dir.dot(to);
        let r = self.sphere.radius;
        b - (b * b - to.length_squared() + r * r).max(0.0).sqrt()
    }
}

impl Emitter for EmissiveSphere {
    fn sample(&self, p: DVec3, u: (f64, f64)) -> Option<Incident> {
        let (axis, _, cos_max) = sphere_cone(p, self.sphere.centre, self.sphere.radius)?;
        let dir = uniform_cone(axis, cos_max, u);
        let pdf = cone_pdf(cos_max);
        Some(Incident { dir, dist: self.near(p, dir) * SHORTEN, value: self.radiance / pdf, pdf })
    }

    fn at_centre(&self, p: DVec3) -> Option<Incident> {
        let (axis, d, _) = sphere_cone(p, self.sphere.centre, self.sphere.radius)?;
        let r = self.sphere.radius;
        let value = self.radiance * (std::f64::consts::PI * r * r / (d * d));
        // The shadow ray ends on the near side; whatever distance a model reads,
        // the lamp of `Incident::as_lamp` keeps intensity/d² = value/π.
        Some(Incident { dir: axis, dist: (d - r) * SHORTEN, value, pdf: 0.0 })
    }

    fn pdf(&self, p: DVec3, _q: DVec3) -> f64 {
        sphere_cone(p, self.sphere.centre, self.sphere.radius)
            .map_or(0.0, |(_, _, cos_max)| cone_pdf(cos_max))
    }
}
