//! Which medium light travels in: nested glass (hard case R2).
//!
//! The thesis's glass has air on its outside. When one transparent solid sits inside
//! another (a liquid in a glass, a bubble in a lens), the surface between them separates
//! two glasses, and Snell's law needs the ratio of *their* indices,
//! `η = n_i / n_t`. Rather than carry a stack of media along every ray (which breaks
//! for rays that start inside an object, such as an eye under water), the medium is
//! found from the geometry: the medium at a point is **the smallest transparent solid
//! that contains it**, or air (index 1) when none does. For properly nested solids this
//! is the innermost one; overlapping solids get a deterministic answer (the smaller,
//! then the lower index in the scene).

use crate::scene::{HitId, Scene, SurfaceHit};

/// The refractive index of the air around everything.
pub const AIR: f64 = 1.0;

/// The refractive index on the far side of the surface of object `own` at `hit`: the
/// medium of the smallest transparent solid other than `own` containing the hit point.
pub fn ior_beyond(scene: &Scene, hit: &SurfaceHit) -> f64 {
    let own = match hit.id {
        HitId::Object(n) => Some(n as usize),
        _ => None,
    };
    let mut best: Option<(f64, f64)> = None;
    for (n, o) in scene.objects.iter().enumerate() {
        let crate::scene::material::Surface::Transparent { ior } = o.material.surface else {
            continue;
        };
        if own == Some(n) {
            continue;
        }
        let shape = o.shape.shape();
        if !shape.contains(hit.point) {
            continue;
        }
        let v = shape.volume();
        if best.is_none_or(|(bv, _)| v < bv) {
            best = Some((v, ior));
        }
    }
    best.map_or(AIR, |(_, ior)| ior)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives::quadric::Sphere;
    use crate::primitives::Primitive;
    use crate::scene::material::{Material, Surface};
    use crate::scene::Object;
    use glam::DVec3;

    fn glass(r: f64, ior: f64) -> Object {
        Object {
            shape: Primitive::Sphere(Sphere { centre: DVec3::ZERO, radius: r }),
            material: Material {
                colour: DVec3::ONE,
                surface: Surface::Transparent { ior },
                ..Material::default()
            },
            ..Object::default()
        }
    }

    #[test]
    fn the_inner_of_two_nested_glasses_sees_the_outer_one_beyond_its_surface() {
        let scene = Scene { objects: vec![glass(2.0, 1.5), glass(1.0, 1.33)], ..Scene::default() };
        let hit = scene.surface_hit(
            &crate::ray::Ray::new(DVec3::new(-5.0, 0.0, 0.0), DVec3::X),
            4.0,
            HitId::Object(1),
        );
        assert_eq!(ior_beyond(&scene, &hit), 1.5);
        let hit = scene.surface_hit(
            &crate::ray::Ray::new(DVec3::new(-5.0, 0.0, 0.0), DVec3::X),
            3.0,
            HitId::Object(0),
        );
        assert_eq!(ior_beyond(&scene, &hit), AIR);
    }
}
