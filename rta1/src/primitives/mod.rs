//! The primitives: where a ray meets a surface (thesis §4.3.5–4.3.6).
//!
//! A primitive answers three questions, the methods of [`Shape`]: where does the ray's
//! line meet the surface (`roots`, nearest first), what are the exact point and the
//! outward normal there (`surface_at`), and what box holds it (`bounds`). Everything
//! else — the nearest hit of a scene, shadows, the BVH — is built on these.
//!
//! One file per shape: [`quadric`] (the thesis's sphere, ellipsoid and infinite cylinder,
//! one stable root finder for all three), [`floor`] (the checkerboard plane z = 0),
//! [`plane`], [`capped`] (a finite cylinder), [`triangle`] (the watertight test),
//! [`mesh`] (indexed triangles), [`cuboid`] (a box), [`disc`], [`torus`] (bracketed
//! quartic roots), [`cone`] (a truncated cone), and [`csg`] (set operations over closed
//! solids by interval lists). The last five are placed by a [`frame`] (scale, rotate,
//! translate), and so is a quadric in [`framed`] when a placement would change its kind. [`Primitive`] is the closed list the scene stores, and
//! its `impl Shape` is the one dispatch `match`: adding a primitive means its file, a
//! variant here, and its keys in the loaders (the chapter "Adding a primitive" in
//! [`guide`]).

pub mod capped;
pub mod cone;
pub mod csg;
pub mod cuboid;
pub mod disc;
pub mod floor;
pub mod frame;
pub mod framed;
pub mod guide;
pub mod mesh;
pub mod plane;
pub mod quadric;
pub mod torus;
pub mod triangle;

use crate::ray::Ray;
use crate::trace::accel::bvh::Aabb;
use capped::CappedCylinder;
use cone::Cone;
use csg::Csg;
use cuboid::Cuboid;
use disc::Disc;
use framed::Framed;
use glam::DVec3;
use mesh::Mesh;
use plane::Plane;
use quadric::{Cylinder, Ellipsoid, Sphere};
use std::sync::Arc;
use torus::Torus;

/// The surface point a ray hit, with the outward unit normal and an error bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// The hit point, projected onto the surface.
    pub point: DVec3,
    /// Unit normal pointing out of the solid.
    pub normal: DVec3,
    /// Bound on the distance of `point` from the true surface.
    pub err: f64,
}

/// A shape the tracer can intersect.
pub trait Shape {
    /// The two parametric distances where the ray's line meets the surface, nearest
    /// first, or `None` when it does not.
    fn roots(&self, ray: &Ray) -> Option<(f64, f64)>;

    /// Where, exactly, on the surface the ray's point `p` lies, and its normal.
    fn surface_at(&self, p: DVec3) -> SurfacePoint;

    /// True when `p` lies strictly inside the solid the surface bounds. Used to find
    /// the medium around a point (nested glass, [`crate::scene::medium`]); a shape that
    /// bounds no solid keeps the default, `false`.
    fn contains(&self, _p: DVec3) -> bool {
        false
    }

    /// The volume of the solid (infinite for an unbounded one): of two nested solids
    /// the smaller is the inner one.
    fn volume(&self) -> f64 {
        f64::INFINITY
    }

    /// The shape's axis-aligned box, padded for rounding, or `None` when it is unbounded
    /// (the thesis's infinite cylinders and planes): the acceleration structures put
    /// bounded shapes in a BVH and test the others on every ray.
    fn bounds(&self) -> Option<Aabb> {
        None
    }

    /// The nearest hit with `0 < t < t_max`.
    fn intersect(&self, ray: &Ray, t_max: f64) -> Option<f64> {
        nearest(self.roots(ray)?, t_max)
    }

    /// The parameter intervals of the ray's whole line inside the solid, sorted and
    /// disjoint, appended to `out`: what CSG combines ([`csg`]). The default, for a
    /// convex solid, is the one interval between the two roots, or the whole line when
    /// there is none and the origin is inside (a ray along an infinite cylinder).
    fn spans(&self, ray: &Ray, out: &mut Vec<(f64, f64)>) {
        match self.roots(ray) {
            Some((t0, t1)) => out.push((t0, t1)),
            None if self.contains(ray.origin) => out.push((f64::NEG_INFINITY, f64::INFINITY)),
            None => {}
        }
    }
}

/// The nearest of two roots (nearest first) with `0 < t < t_max`.
pub(crate) fn nearest((t0, t1): (f64, f64), t_max: f64) -> Option<f64> {
    if t0 > 0.0 && t0 < t_max {
        Some(t0)
    } else if t1 > 0.0 && t1 < t_max {
        Some(t1)
    } else {
        None
    }
}

/// The thesis's three quadrics, triangle meshes, and the shapes and CSG nodes added
/// since. Shapes with a [`frame`] sit behind an `Arc`, so that the list the BVH walks
/// stays as compact as the thesis's primitives need.
#[derive(Clone, Debug, PartialEq)]
pub enum Primitive {
    /// A sphere.
    Sphere(Sphere),
    /// An axis-aligned ellipsoid.
    Ellipsoid(Ellipsoid),
    /// An infinite cylinder along z.
    Cylinder(Cylinder),
    /// The triangle mesh number `n` of [`Scene::meshes`](crate::scene::Scene::meshes).
    Mesh(u32),
    /// An infinite plane.
    Plane(Plane),
    /// A cylinder along z cut to a height range, open or with caps.
    CappedCylinder(CappedCylinder),
    /// A box, axis-aligned or placed by its frame.
    Cuboid(Arc<Cuboid>),
    /// A disc.
    Disc(Arc<Disc>),
    /// A torus.
    Torus(Arc<Torus>),
    /// A cone or truncated cone.
    Cone(Arc<Cone>),
    /// A CSG node.
    Csg(Arc<Csg>),
    /// A thesis quadric placed by a frame (turned or scaled out of its kind).
    Framed(Arc<Framed>),
}

impl Default for Primitive {
    /// A unit sphere at the origin.
    fn default() -> Primitive {
        Primitive::Sphere(Sphere { centre: DVec3::ZERO, radius: 1.0 })
    }
}

impl Primitive {
    /// The kind's name, as the scene formats spell it.
    pub fn kind(&self) -> &'static str {
        match self {
            Primitive::Sphere(_) => "sphere",
            Primitive::Ellipsoid(_) => "ellipsoid",
            Primitive::Cylinder(_) => "cylinder",
            Primitive::Mesh(_) => "mesh",
            Primitive::Plane(_) => "plane",
            Primitive::CappedCylinder(_) => "finite cylinder",
            Primitive::Cuboid(_) => "box",
            Primitive::Disc(_) => "disc",
            Primitive::Torus(_) => "torus",
            Primitive::Cone(_) => "cone",
            Primitive::Csg(c) => c.op.name(),
            Primitive::Framed(f) => match f.inner {
                Primitive::Sphere(_) => "placed sphere",
                Primitive::Ellipsoid(_) => "placed ellipsoid",
                Primitive::Cylinder(_) => "placed cylinder",
                _ => "placed finite cylinder",
            },
        }
    }

    /// The shape behind the variant.
    ///
    /// This is the primitive itself, whose [`Shape`] methods are one `match` over the
    /// variants: the vtable is then always the same one, so the compiler calls
    /// `Primitive::intersect` directly and inlines each variant's test into it, instead
    /// of an indirect call per primitive per ray.
    #[inline]
    pub fn shape(&self) -> &dyn Shape {
        self
    }

    /// The point `p` of the scene in the primitive's own space, where a solid texture is
    /// evaluated: through the placement frame of a placed shape (box, disc, torus, cone,
    /// placed quadric), so the texture moves and turns with it; `p` itself otherwise.
    pub fn texture_point(&self, p: DVec3) -> DVec3 {
        let frame = match self {
            Primitive::Cuboid(c) => &c.frame,
            Primitive::Disc(d) => &d.frame,
            Primitive::Torus(t) => &t.frame,
            Primitive::Cone(c) => &c.frame,
            Primitive::Framed(f) => &f.frame,
            _ => return p,
        };
        frame.to_local.transform_point3(p)
    }

    /// The primitive's box, or `None` when it is unbounded; a mesh's box comes from
    /// `meshes`, the scene's list its index points into.
    pub(crate) fn bounds_in(&self, meshes: &[Arc<Mesh>]) -> Option<Aabb> {
        match self {
            Primitive::Mesh(m) => {
                Some(meshes.get(*m as usize).map_or(Aabb::EMPTY, |m| m.bounds().padded()))
            }
            _ => self.bounds(),
        }
    }
}

impl Shape for Primitive {
    #[inline]
    fn roots(&self, ray: &Ray) -> Option<(f64, f64)> {
        match self {
            Primitive::Sphere(s) => s.roots(ray),
            Primitive::Ellipsoid(e) => e.roots(ray),
            Primitive::Cylinder(c) => c.roots(ray),
            Primitive::Mesh(_) => MeshShape.roots(ray),
            Primitive::Plane(q) => q.roots(ray),
            Primitive::CappedCylinder(c) => c.roots(ray),
            Primitive::Cuboid(b) => b.roots(ray),
            Primitive::Disc(d) => d.roots(ray),
            Primitive::Torus(t) => t.roots(ray),
            Primitive::Cone(c) => c.roots(ray),
            Primitive::Csg(c) => c.roots(ray),
            Primitive::Framed(f) => f.roots(ray),
        }
    }

    #[inline]
    fn surface_at(&self, p: DVec3) -> SurfacePoint {
        match self {
            Primitive::Sphere(s) => s.surface_at(p),
            Primitive::Ellipsoid(e) => e.surface_at(p),
            Primitive::Cylinder(c) => c.surface_at(p),
            Primitive::Mesh(_) => MeshShape.surface_at(p),
            Primitive::Plane(q) => q.surface_at(p),
            Primitive::CappedCylinder(c) => c.surface_at(p),
            Primitive::Cuboid(b) => b.surface_at(p),
            Primitive::Disc(d) => d.surface_at(p),
            Primitive::Torus(t) => t.surface_at(p),
            Primitive::Cone(c) => c.surface_at(p),
            Primitive::Csg(c) => c.surface_at(p),
            Primitive::Framed(f) => f.surface_at(p),
        }
    }

    fn contains(&self, p: DVec3) -> bool {
        match self {
            Primitive::Sphere(s) => s.contains(p),
            Primitive::Ellipsoid(e) => e.contains(p),
            Primitive::Cylinder(c) => c.contains(p),
            Primitive::Mesh(_) => MeshShape.contains(p),
            Primitive::Plane(q) => q.contains(p),
            Primitive::CappedCylinder(c) => c.contains(p),
            Primitive::Cuboid(b) => b.contains(p),
            Primitive::Disc(d) => d.contains(p),
            Primitive::Torus(t) => t.contains(p),
            Primitive::Cone(c) => c.contains(p),
            Primitive::Csg(c) => c.contains(p),
            Primitive::Framed(f) => f.contains(p),
        }
    }

    fn volume(&self) -> f64 {
        match self {
            Primitive::Sphere(s) => s.volume(),
            Primitive::Ellipsoid(e) => e.volume(),
            Primitive::Cylinder(c) => c.volume(),
            Primitive::Mesh(_) => MeshShape.volume(),
            Primitive::Plane(q) => q.volume(),
            Primitive::CappedCylinder(c) => c.volume(),
            Primitive::Cuboid(b) => b.volume(),
            Primitive::Disc(d) => d.volume(),
            Primitive::Torus(t) => t.volume(),
            Primitive::Cone(c) => c.volume(),
            Primitive::Csg(c) => c.volume(),
            Primitive::Framed(f) => f.volume(),
        }
    }

    fn bounds(&self) -> Option<Aabb> {
        match self {
            Primitive::Sphere(s) => s.bounds(),
            Primitive::Ellipsoid(e) => e.bounds(),
            Primitive::Cylinder(c) => c.bounds(),
            Primitive::Mesh(_) => MeshShape.bounds(),
            Primitive::Plane(q) => q.bounds(),
            Primitive::CappedCylinder(c) => c.bounds(),
            Primitive::Cuboid(b) => b.bounds(),
            Primitive::Disc(d) => d.bounds(),
            Primitive::Torus(t) => t.bounds(),
            Primitive::Cone(c) => c.bounds(),
            Primitive::Csg(c) => c.bounds(),
            Primitive::Framed(f) => f.bounds(),
        }
    }

    fn spans(&self, ray: &Ray, out: &mut Vec<(f64, f64)>) {
        match self {
            Primitive::Torus(t) => t.spans(ray, out),
            Primitive::Csg(c) => c.spans(ray, out),
            Primitive::Framed(f) => f.spans(ray, out),
            Primitive::Mesh(_) => {}
            _ => match self.roots(ray) {
                Some((t0, t1)) => out.push((t0, t1)),
                None if self.contains(ray.origin) => out.push((f64::NEG_INFINITY, f64::INFINITY)),
                None => {}
            },
        }
    }

    #[inline]
    fn intersect(&self, ray: &Ray, t_max: f64) -> Option<f64> {
        match self {
            Primitive::Sphere(s) => s.intersect(ray, t_max),
            Primitive::Ellipsoid(e) => e.intersect(ray, t_max),
            Primitive::Cylinder(c) => c.intersect(ray, t_max),
            Primitive::Mesh(_) => MeshShape.intersect(ray, t_max),
            Primitive::Plane(q) => q.intersect(ray, t_max),
            Primitive::CappedCylinder(c) => c.intersect(ray, t_max),
            Primitive::Cuboid(b) => b.intersect(ray, t_max),
            Primitive::Disc(d) => d.intersect(ray, t_max),
            Primitive::Torus(t) => t.intersect(ray, t_max),
            Primitive::Cone(c) => c.intersect(ray, t_max),
            Primitive::Csg(c) => c.intersect(ray, t_max),
            Primitive::Framed(f) => f.intersect(ray, t_max),
        }
    }
}

/// What [`Primitive::shape`] returns for a mesh: an empty shape. A mesh's triangles live
/// in the scene ([`Scene::meshes`](crate::scene::Scene::meshes)), so only the scene can
/// intersect them; code that loops over `objects` calling `shape()` sees no mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshShape;

impl Shape for MeshShape {
    fn roots(&self, _: &Ray) -> Option<(f64, f64)> {
        None
    }

    fn surface_at(&self, p: DVec3) -> SurfacePoint {
        SurfacePoint { point: p, normal: DVec3::Z, err: 0.0 }
    }
}
