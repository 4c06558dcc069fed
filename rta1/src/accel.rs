//! The scene's acceleration structure: a BVH over its bounded objects (spheres,
//! ellipsoids, meshes — each mesh with its own BVH over its triangles), and the list
//! of unbounded ones (the thesis's infinite cylinders), which every ray still tests.
//!
//! [`Scene::closest`](crate::scene::Scene::closest) and
//! [`Scene::transmittance`](crate::scene::Scene::transmittance) answer exactly what the
//! thesis's loop over every primitive answers — the same `t`, the same object, ties to
//! the lowest index — only faster; `Scene::closest_brute_force` keeps the loop as the
//! reference the tests compare against.
//!
//! The structure is built on the first query (or by [`Scene::prepare`](crate::scene::Scene::prepare))
//! and kept in a [`Accel`] cell inside the scene. It describes the objects as they were
//! then: a scene whose objects are changed afterwards must be cloned (a clone starts
//! with an empty cell) or built anew.

use crate::bvh::{Aabb, Bvh, SlabRay};
use crate::mesh::Mesh;
use crate::quadric::{Shape, SurfacePoint};
use crate::ray::Ray;
use crate::scene::{Object, Primitive};
use glam::DVec3;
use std::fmt;
use std::sync::{Arc, OnceLock};

/// A lazily built acceleration structure; neutral for comparison, cloning and `Default`.
#[derive(Default)]
pub struct Accel {
    cell: OnceLock<Tlas>,
}

impl Clone for Accel {
    /// A clone starts empty: it is rebuilt for the clone's objects on first use.
    fn clone(&self) -> Accel {
        Accel::default()
    }
}

impl PartialEq for Accel {
    /// Derived data: two scenes with equal objects are equal whatever their caches hold.
    fn eq(&self, _: &Accel) -> bool {
        true
    }
}

impl fmt::Debug for Accel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.cell.get() {
            Some(t) => {
                write!(f, "Accel({} bounded, {} unbounded)", t.bounded.len(), t.unbounded.len())
            }
            None => write!(f, "Accel(not built)"),
        }
    }
}

/// The top level: the BVH over bounded objects and the list of the others.
pub(crate) struct Tlas {
    pub(crate) bvh: Bvh,
    /// Object index of each BVH primitive (in leaf order).
    pub(crate) bounded: Vec<u32>,
    /// Their primitives, in the same order (contiguous for the traversal).
    pub(crate) prims: Vec<Primitive>,
    /// Indices of objects without a box, in order.
    pub(crate) unbounded: Vec<u32>,
}

impl Accel {
    pub(crate) fn get(&self, objects: &[Object], meshes: &[Arc<Mesh>]) -> &Tlas {
        self.cell.get_or_init(|| build(objects, meshes))
    }
}

fn build(objects: &[Object], meshes: &[Arc<Mesh>]) -> Tlas {
    let mut bounded = Vec::new();
    let mut unbounded = Vec::new();
    let mut boxes = Vec::new();
    for (n, o) in objects.iter().enumerate() {
        match bounds(&o.shape, meshes) {
            Some(b) => {
                bounded.push(n as u32);
                boxes.push(b);
            }
            None => unbounded.push(n as u32),
        }
    }
    let mut bvh = Bvh::build(&boxes);
    let bounded: Vec<u32> = bvh.renumber().into_iter().map(|i| bounded[i as usize]).collect();
    let prims = bounded.iter().map(|&n| objects[n as usize].shape).collect();
    Tlas { bvh, bounded, prims, unbounded }
}

/// The box of a primitive, or `None` when it is infinite.
pub fn bounds(p: &Primitive, meshes: &[Arc<Mesh>]) -> Option<Aabb> {
    match p {
        Primitive::Sphere(s) => {
            Some(Aabb { min: s.centre - s.radius, max: s.centre + s.radius }.padded())
        }
        Primitive::Ellipsoid(e) => {
            Some(Aabb { min: e.centre - e.radii, max: e.centre + e.radii }.padded())
        }
        Primitive::Cylinder(_) | Primitive::Plane(_) => None,
        Primitive::CappedCylinder(c) => {
            let r = DVec3::new(c.radius, c.radius, 0.0);
            let (lo, hi) = (
                c.centre * DVec3::new(1.0, 1.0, 0.0) - r,
                c.centre * DVec3::new(1.0, 1.0, 0.0) + r,
            );
            Some(
                Aabb { min: DVec3::new(lo.x, lo.y, c.z0), max: DVec3::new(hi.x, hi.y, c.z1) }
                    .padded(),
            )
        }
        Primitive::Mesh(m) => {
            Some(meshes.get(*m as usize).map_or(Aabb::EMPTY, |m| m.bounds().padded()))
        }
    }
}

/// A ray with everything the tests need precomputed.
pub(crate) struct Prepared<'r> {
    pub(crate) ray: &'r Ray,
    pub(crate) slab: SlabRay,
}

impl<'r> Prepared<'r> {
    pub(crate) fn new(ray: &'r Ray) -> Prepared<'r> {
        Prepared { ray, slab: SlabRay::new(ray) }
    }
}

/// The key of a hit: object index in the high half, triangle in the low half.
pub(crate) fn key(object: u32, triangle: u32) -> u64 {
    (u64::from(object) << 32) | u64::from(triangle)
}

/// The nearest hit of one object with `0 < t ≤ lim`, keyed.
pub(crate) fn object_hit(
    n: u32,
    shape: &Primitive,
    meshes: &[Arc<Mesh>],
    r: &Prepared<'_>,
    lim: f64,
) -> Option<(f64, u64)> {
    match *shape {
        Primitive::Mesh(m) => {
            meshes.get(m as usize)?.closest(r.ray, lim).map(|(t, tri)| (t, key(n, tri)))
        }
        _ => shape.shape().intersect(r.ray, next_up(lim)).map(|t| (t, key(n, 0))),
    }
}

/// True when the object is hit with `0 < t < t_max`.
pub(crate) fn object_blocks(
    o: &Object,
    meshes: &[Arc<Mesh>],
    r: &Prepared<'_>,
    t_max: f64,
) -> bool {
    match o.shape {
        Primitive::Mesh(m) => meshes.get(m as usize).is_some_and(|m| m.occludes(r.ray, t_max)),
        _ => o.shape.shape().intersect(r.ray, t_max).is_some(),
    }
}

/// The smallest `f64` above `t` (for turning a strict `t < lim` test inclusive).
pub fn next_up(t: f64) -> f64 {
    if t.is_nan() || t == f64::INFINITY {
        t
    } else if t == 0.0 {
        f64::from_bits(1)
    } else if t > 0.0 {
        f64::from_bits(t.to_bits() + 1)
    } else {
        f64::from_bits(t.to_bits() - 1)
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
