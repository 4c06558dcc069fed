//! A shape's own frame: the affine map `x_local = A·x + b` from the scene into the
//! coordinates where the shape has its simple form (a box `[lo, hi]`, a torus around z).
//!
//! The ray `o + t·d` maps to `(A·o + b) + t·(A·d)`: the local direction is *not*
//! renormalized, so a root `t` found in the local frame is the same distance along the
//! scene's ray, with no conversion and no rounding. Normals go back by the inverse
//! transpose, `N = normalize(Aᵀ·n_local)`; points by the inverse map. A frame holds
//! both maps: the local → scene one as given (so a scene file written back gives the
//! same bits, `matrix` in the TOML format) and its inverse, computed once.
//!
//! The scene formats give a frame as `translate`, `rotate` (degrees about x, then y,
//! then z, the meshes' convention, [`Frame::placement`]) and `scale`, applied to the shape
//! in the order scale, rotate, translate.

use crate::primitives::capped::CappedCylinder;
use crate::primitives::cone::Cone;
use crate::primitives::csg::Csg;
use crate::primitives::cuboid::Cuboid;
use crate::primitives::disc::Disc;
use crate::primitives::framed::Framed;
use crate::primitives::plane::Plane;
use crate::primitives::quadric::{Cylinder, Ellipsoid, Sphere};
use crate::primitives::torus::Torus;
use crate::primitives::Primitive;
use crate::trace::accel::bvh::Aabb;
use glam::{DAffine3, DMat3, DVec3};
use std::sync::Arc;

/// The maps between the scene and a shape's local frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Scene → local: the inverse of `world`.
    pub to_local: DAffine3,
    /// Local → scene, as given.
    world: DAffine3,
}

impl Default for Frame {
    /// The identity: the local frame is the scene's.
    fn default() -> Frame {
        Frame { to_local: DAffine3::IDENTITY, world: DAffine3::IDENTITY }
    }
}

impl Frame {
    /// The frame whose local → scene map is `m`; `None` when `m` is singular or not
    /// finite.
    pub fn from_world(m: DAffine3) -> Option<Frame> {
        let det = m.matrix3.determinant();
        (det.is_finite() && det != 0.0 && m.translation.is_finite())
            .then(|| Frame { to_local: m.inverse(), world: m })
    }

    /// The local → scene map `T·R·S`: scale by `scale`, rotate by `rotate` (degrees about
    /// x, then y, then z), translate by `translate`.
    pub fn placement(translate: DVec3, rotate: DVec3, scale: DVec3) -> DAffine3 {
        let r = rotate;
        let rot = DMat3::from_euler(
            glam::EulerRot::ZYX,
            r.z.to_radians(),
            r.y.to_radians(),
            r.x.to_radians(),
        );
        DAffine3::from_mat3_translation(rot * DMat3::from_diagonal(scale), translate)
    }

    /// The local → scene map.
    pub fn to_world(&self) -> DAffine3 {
        self.world
    }

    /// The ray in local coordinates, with the same parameter `t`.
    #[inline]
    pub fn ray(&self, origin: DVec3, dir: DVec3) -> (DVec3, DVec3) {
        (self.to_local.transform_point3(origin), self.to_local.transform_vector3(dir))
    }

    /// The scene point of a local point.
    pub fn point(&self, local: DVec3) -> DVec3 {
        self.to_world().transform_point3(local)
    }

    /// The scene's unit normal of a local normal (the inverse transpose).
    pub fn normal(&self, local: DVec3) -> DVec3 {
        (self.to_local.matrix3.transpose() * local).normalize_or(DVec3::Z)
    }

    /// How much the local frame is enlarged in the scene: the largest column norm of
    /// the local → scene matrix (a bound on its largest stretch, up to √3).
    pub fn stretch(&self) -> f64 {
        let m = self.to_world().matrix3;
        m.x_axis.length().max(m.y_axis.length()).max(m.z_axis.length())
    }

    /// The factor by which volumes grow from local to scene, `|det|`.
    pub fn volume_factor(&self) -> f64 {
        self.to_world().matrix3.determinant().abs()
    }

    /// The scene box holding the local box `b` (its eight corners mapped), padded.
    pub fn bounds(&self, b: &Aabb) -> Aabb {
        let m = self.to_world();
        let mut out = Aabb::EMPTY;
        for k in 0..8 {
            let c = DVec3::new(
                if k & 1 == 0 { b.min.x } else { b.max.x },
                if k & 2 == 0 { b.min.y } else { b.max.y },
                if k & 4 == 0 { b.min.z } else { b.max.z },
            );
            let p = m.transform_point3(c);
            out = Aabb { min: out.min.min(p), max: out.max.max(p) };
        }
        // The mapped corners are rounded: widen by a relative margin of the box's size.
        let pad = 1e-12 * (out.max - out.min).max_element();
        Aabb { min: out.min - pad, max: out.max + pad }.padded()
    }

    /// The error bound of a scene point mapped from a local point `local` of an exact
    /// surface: a few ULPs of the magnitudes the map multiplies and adds.
    pub fn point_error(&self, local: DVec3) -> f64 {
        let m = self.to_world();
        let mag = m.translation.abs().max_element() + self.stretch() * local.abs().max_element();
        16.0 * f64::EPSILON * mag
    }
}

/// `shape` moved by the affine map `m` (scene → scene), or why it cannot be: the shapes
/// with a frame take any map; a thesis quadric stays one of its kind under the maps
/// that keep it (a sphere a similarity, an ellipsoid a scale along its axes, a cylinder
/// a map that keeps its axis vertical and its section round) and is [`Framed`] under
/// any other; a mesh is placed when it is read, not here.
pub fn place(shape: &Primitive, m: DAffine3) -> Result<Primitive, String> {
    let l = m.matrix3;
    let det = l.determinant();
    if !(det.is_finite() && det != 0.0 && m.translation.is_finite()) {
        return Err("expected a placement with no zero scale".into());
    }
    let to_local = m.inverse();
    // A shape in the scene's own frame takes `m` as it is (no product to round: a file
    // written back reads to the same bits).
    let moved = |f: &Frame| {
        let world = if f.world == DAffine3::IDENTITY { m } else { m * f.world };
        Frame::from_world(world).unwrap_or(*f)
    };
    let size = l.x_axis.length().max(l.y_axis.length()).max(l.z_axis.length());
    let tiny = |x: f64| x.abs() <= 1e-12 * size;
    let diagonal = tiny(l.x_axis.y)
        && tiny(l.x_axis.z)
        && tiny(l.y_axis.x)
        && tiny(l.y_axis.z)
        && tiny(l.z_axis.x)
        && tiny(l.z_axis.y);
    let gram = l.transpose() * l;
    let s2 = gram.x_axis.x;
    let similar = (gram - DMat3::from_diagonal(DVec3::splat(s2)))
        .to_cols_array()
        .iter()
        .all(|x| x.abs() <= 1e-12 * s2);
    // Keeps z vertical and the xy section round: a similarity of the xy plane.
    let upright = tiny(l.z_axis.x)
        && tiny(l.z_axis.y)
        && tiny(l.x_axis.z)
        && tiny(l.y_axis.z)
        && (l.x_axis.truncate().length_squared() - l.y_axis.truncate().length_squared()).abs()
            <= 1e-12 * s2.max(l.y_axis.length_squared())
        && l.x_axis.truncate().dot(l.y_axis.truncate()).abs() <= 1e-12 * size * size;
    let framed = |q: &Primitive| {
        Frame::from_world(m).map_or_else(
            || Err("expected a placement with no zero scale".to_owned()),
            |frame| Ok(Primitive::Framed(Arc::new(Framed { inner: q.clone(), frame }))),
        )
    };
    Ok(match shape {
        Primitive::Sphere(s) if similar => Primitive::Sphere(Sphere {
            centre: m.transform_point3(s.centre),
            radius: s.radius * s2.sqrt(),
        }),
        Primitive::Sphere(s) if diagonal => Primitive::Ellipsoid(Ellipsoid {
            centre: m.transform_point3(s.centre),
            radii: (s.radius * DVec3::new(l.x_axis.x, l.y_axis.y, l.z_axis.z)).abs(),
        }),
        Primitive::Sphere(_) => return framed(shape),
        Primitive::Ellipsoid(e) if diagonal => Primitive::Ellipsoid(Ellipsoid {
            centre: m.transform_point3(e.centre),
            radii: (e.radii * DVec3::new(l.x_axis.x, l.y_axis.y, l.z_axis.z)).abs(),
        }),
        Primitive::Ellipsoid(_) => return framed(shape),
        Primitive::Cylinder(c) if upright => Primitive::Cylinder(Cylinder {
            centre: m.transform_point3(c.centre) * DVec3::new(1.0, 1.0, 0.0),
            radius: c.radius * l.x_axis.truncate().length(),
        }),
        Primitive::CappedCylinder(c) if upright => {
            let a = m.transform_point3(DVec3::new(c.centre.x, c.centre.y, c.z0));
            let b = m.transform_point3(DVec3::new(c.centre.x, c.centre.y, c.z1));
            Primitive::CappedCylinder(CappedCylinder {
                centre: a * DVec3::new(1.0, 1.0, 0.0),
                radius: c.radius * l.x_axis.truncate().length(),
                z0: a.z.min(b.z),
                z1: a.z.max(b.z),
                caps: c.caps,
            })
        }
        Primitive::Cylinder(_) | Primitive::CappedCylinder(_) => return framed(shape),
        Primitive::Framed(f) => {
            Primitive::Framed(Arc::new(Framed { frame: moved(&f.frame), inner: f.inner.clone() }))
        }
        Primitive::Plane(p) => Primitive::Plane(Plane {
            point: m.transform_point3(p.point),
            normal: (to_local.matrix3.transpose() * p.normal).normalize(),
        }),
        Primitive::Mesh(_) => {
            return Err("expected no mesh here (a mesh is placed when read)".into())
        }
        Primitive::Cuboid(b) => {
            Primitive::Cuboid(Arc::new(Cuboid { frame: moved(&b.frame), ..**b }))
        }
        Primitive::Disc(d) => Primitive::Disc(Arc::new(Disc { frame: moved(&d.frame), ..**d })),
        Primitive::Torus(t) => Primitive::Torus(Arc::new(Torus { frame: moved(&t.frame), ..**t })),
        Primitive::Cone(c) => Primitive::Cone(Arc::new(Cone { frame: moved(&c.frame), ..**c })),
        Primitive::Csg(c) => {
            let children = c.children.iter().map(|k| place(k, m)).collect::<Result<_, _>>()?;
            Primitive::Csg(Arc::new(Csg::new(c.op, children)))
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_placed_frame_maps_points_there_and_back() {
        let m = Frame::placement(
            DVec3::new(1.0, 2.0, 3.0),
            DVec3::new(0.0, 0.0, 90.0),
            DVec3::new(2.0, 1.0, 1.0),
        );
        let f = Frame::from_world(m).unwrap_or_default();
        // x is scaled by 2, then turned onto y, then moved.
        let p = f.point(DVec3::X);
        assert!((p - DVec3::new(1.0, 4.0, 3.0)).length() < 1e-12, "{p}");
        let (o, _) = f.ray(p, DVec3::X);
        assert!((o - DVec3::X).length() < 1e-12);
        assert!((f.volume_factor() - 2.0).abs() < 1e-12);
        assert!(Frame::from_world(DAffine3::from_scale(DVec3::new(1.0, 0.0, 1.0))).is_none());
    }
}
