//! The scene's acceleration structure: a BVH over its bounded objects (spheres,
//! ellipsoids, meshes — each mesh with its own BVH over its triangles), and the list
//! of unbounded ones (the thesis's infinite cylinders), which every ray still tests.
//!
//! **Speed only — every answer equals the plain loop's; skip this module on a first
//! reading.** [`SceneIndex::closest`] and [`SceneIndex::transmittance`] answer exactly
//! what the thesis's loop over every primitive answers ([`Scene::closest`],
//! [`Scene::transmittance`]) — the same `t`, the same object, ties to the lowest index —
//! only faster; the loops stay as the references the tests compare against.
//!
//! The index is built once, before the first ray, by the tracer ([`SceneIndex::new`]);
//! it borrows the scene, so the scene cannot change while it is in use.

pub mod bvh;
pub mod light_buffer;
pub mod mesh_bvh;

use crate::primitives::mesh::Mesh;
use crate::primitives::Primitive;
use crate::ray::Ray;
use crate::scene::Object;
use crate::scene::{HitId, Query, Scene};
use crate::trace::accel::bvh::{Bvh, SlabRay};
use crate::trace::accel::light_buffer::LightBuffers;
use crate::Rgb;
use std::fmt;
use std::sync::Arc;

/// The prepared index of a scene: its BVH and its light buffers, built once by the tracer
/// (or by a test) before the first ray. The scene stays plain data; everything derived
/// from it for speed lives here, and answers exactly what the scene's own loops answer
/// ([`Scene::closest`], [`Scene::transmittance`]).
pub struct SceneIndex<'s> {
    /// The scene indexed.
    pub scene: &'s Scene,
    /// The BVH over the bounded objects, and the unbounded ones kept beside it.
    object_bvh: ObjectBvh,
    /// Per lamp and for the eye, the primitives each direction can meet.
    pub(crate) light_buffers: LightBuffers,
}

impl fmt::Debug for SceneIndex<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (b, u) = (self.object_bvh.bounded.len(), self.object_bvh.unbounded.len());
        write!(f, "SceneIndex({b} bounded, {u} unbounded)")
    }
}

impl<'s> SceneIndex<'s> {
    /// Builds the index of `scene` (the BVH's subtrees in parallel).
    pub fn new(scene: &'s Scene) -> SceneIndex<'s> {
        let object_bvh = build(&scene.objects, &scene.meshes);
        SceneIndex { scene, object_bvh, light_buffers: LightBuffers::new(scene) }
    }

    /// What [`Scene::closest`] answers for `q`, through the BVH. An instant of a moving
    /// scene (`q.time ≠ 0` with objects that move) asks the scene's loop: the BVH holds
    /// the objects at rest.
    pub fn closest(&self, q: &Query<'_>) -> Option<(f64, HitId)> {
        let scene = self.scene;
        let Query { ray, t_max, see_lamps, time } = *q;
        if !ray.is_valid() {
            return None;
        }
        if time != 0.0 && scene.has_motion() {
            return scene.closest(q);
        }
        let object_bvh = &self.object_bvh;
        let r = Prepared::new(ray);
        let (objects, meshes) = (&scene.objects, &scene.meshes);
        let mut best = object_bvh.bvh.closest(&r.slab, t_max, |p, lim| {
            object_hit(
                object_bvh.bounded[p as usize],
                &object_bvh.prims[p as usize],
                meshes,
                &r,
                lim,
            )
        });
        for &n in &object_bvh.unbounded {
            let lim = best.map_or(t_max, |b| b.0);
            if let Some((t, k)) = object_hit(n, &objects[n as usize].shape, meshes, &r, lim) {
                if best.is_none_or(|(bt, bk)| t < bt || (t == bt && k < bk)) {
                    best = Some((t, k));
                }
            }
        }
        let best: Option<(f64, HitId)> =
            best.filter(|b| b.0 < t_max).map(|(t, k)| (t, scene.hit_id(k)));
        let t_best = best.map_or(t_max, |b| b.0);
        scene.floor_and_lamps(ray, best, t_best, see_lamps)
    }

    /// What [`Scene::transmittance`] answers for `q`, through the BVH.
    pub fn transmittance(&self, q: &Query<'_>, refraction: bool) -> Rgb {
        let scene = self.scene;
        let Query { ray, t_max, time, .. } = *q;
        if !ray.is_valid() {
            return Rgb::ZERO;
        }
        if time != 0.0 && scene.has_motion() {
            return scene.transmittance(q, refraction);
        }
        if scene.floor.as_ref().and_then(|f| f.intersect(ray, t_max)).is_some() {
            return Rgb::ZERO;
        }
        let object_bvh = &self.object_bvh;
        let r = Prepared::new(ray);
        let mut glass: Vec<u32> = Vec::new();
        let mut blocks = |n: u32| {
            let o = &scene.objects[n as usize];
            if !object_blocks(o, &scene.meshes, &r, t_max) {
                return false;
            }
            if refraction && o.material.surface.is_transparent() {
                glass.push(n);
                false
            } else {
                true
            }
        };
        if object_bvh.bvh.any(&r.slab, t_max, |p| blocks(object_bvh.bounded[p as usize])) {
            return Rgb::ZERO;
        }
        if object_bvh.unbounded.iter().any(|&n| blocks(n)) {
            return Rgb::ZERO;
        }
        // Multiply in object order, as the scene's loop does (same bits).
        glass.sort_unstable();
        let mut through = Rgb::ONE;
        for n in glass {
            through *= scene.objects[n as usize].material.colour;
        }
        through
    }
}

/// The top level: the BVH over bounded objects and the list of the others.
struct ObjectBvh {
    bvh: Bvh,
    /// Object index of each BVH primitive (in leaf order).
    bounded: Vec<u32>,
    /// Their primitives, in the same order (contiguous for the traversal).
    prims: Vec<Primitive>,
    /// Indices of objects without a box, in order.
    unbounded: Vec<u32>,
}

fn build(objects: &[Object], meshes: &[Arc<Mesh>]) -> ObjectBvh {
    let mut bounded = Vec::new();
    let mut unbounded = Vec::new();
    let mut boxes = Vec::new();
    for (n, o) in objects.iter().enumerate() {
        match o.shape.bounds_in(meshes) {
            Some(b) => {
                bounded.push(n as u32);
                boxes.push(b);
            }
            None => unbounded.push(n as u32),
        }
    }
    let mut bvh = Bvh::build(&boxes);
    let bounded: Vec<u32> = bvh.renumber().into_iter().map(|i| bounded[i as usize]).collect();
    let prims = bounded.iter().map(|&n| objects[n as usize].shape.clone()).collect();
    ObjectBvh { bvh, bounded, prims, unbounded }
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
pub(crate) fn next_up(t: f64) -> f64 {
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
