//! Triangle meshes: shared vertices, indexed triangles, optional vertex normals, and the
//! BVH over the triangles.
//!
//! A mesh is stored once in [`Scene::meshes`](crate::scene::Scene::meshes) and placed in
//! the scene by an object whose primitive is [`Primitive::Mesh`](crate::scene::Primitive::Mesh).
//! Vertices are in world space (loaders apply node and object transforms), so the
//! tracer needs no instancing.
//!
//! **Shading** (thesis §3.5.5–3.5.6): a mesh approximates a smooth surface, and the
//! thesis compares the three classic ways of shading it, chosen by [`Shading`]:
//! flat (one normal per face), Gouraud (the model evaluated at the vertices, the
//! colours interpolated) and Phong (the normals interpolated, the model evaluated at
//! every point).

use crate::bvh::{Aabb, Bvh, SlabRay};
use crate::ray::Ray;
use crate::triangle::{self, RayShear, TriangleHit};
use glam::DVec3;

/// How a mesh's surface is shaded.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Shading {
    /// One normal per triangle, the geometric one.
    Flat,
    /// The model evaluated at the three vertices with their normals; the colours
    /// interpolated with the barycentric weights (Gouraud 1971).
    Gouraud,
    /// The vertex normals interpolated with the barycentric weights and the model
    /// evaluated at the point (Phong 1975).
    #[default]
    Phong,
}

impl Shading {
    /// The names `--shading` accepts, in order.
    pub const NAMES: &'static [&'static str] = &["flat", "gouraud", "phong"];

    /// The shading called `name`.
    pub fn from_name(name: &str) -> Option<Shading> {
        match name {
            "flat" => Some(Shading::Flat),
            "gouraud" => Some(Shading::Gouraud),
            "phong" => Some(Shading::Phong),
            _ => None,
        }
    }
}

/// A triangle mesh with its BVH.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    positions: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
    normals: Vec<DVec3>,
    bounds: Aabb,
    bvh: Bvh,
}

impl Mesh {
    /// A mesh of `triangles` (indices into `positions`, counter-clockwise seen from the
    /// outside). Triangles with an index out of range or a non-finite vertex are
    /// dropped. `normals` are unit vertex normals, one per position; when they are
    /// missing (or their count is wrong) they are computed as area-weighted averages
    /// of the face normals. The BVH is built here, in parallel.
    pub fn new(positions: Vec<DVec3>, triangles: Vec<[u32; 3]>, normals: Option<Vec<DVec3>>) -> Mesh {
        let n = positions.len();
        let triangles: Vec<[u32; 3]> = triangles
            .into_iter()
            .filter(|t| t.iter().all(|&i| (i as usize) < n && positions[i as usize].is_finite()))
            .collect();
        let normals = match normals {
            Some(v) if v.len() == n => v.into_iter().map(|v| v.normalize_or_zero()).collect(),
            _ => smooth_normals(&positions, &triangles),
        };
        let boxes: Vec<Aabb> = triangles
            .iter()
            .map(|t| Aabb::of_points(&[positions[t[0] as usize], positions[t[1] as usize], positions[t[2] as usize]]).padded())
            .collect();
        let bvh = Bvh::build(&boxes);
        let bounds = triangles.iter().flatten().fold(Aabb::EMPTY, |b, &i| b.grow(positions[i as usize]));
        Mesh { positions, triangles, normals, bounds, bvh }
    }

    /// Vertex positions.
    pub fn positions(&self) -> &[DVec3] {
        &self.positions
    }

    /// Triangles as vertex indices.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// Unit vertex normals, one per position (zero for a vertex of no triangle).
    pub fn normals(&self) -> &[DVec3] {
        &self.normals
    }

    /// The three corners of triangle `i`.
    pub fn corners(&self, i: u32) -> [DVec3; 3] {
        let t = self.triangles[i as usize];
        [self.positions[t[0] as usize], self.positions[t[1] as usize], self.positions[t[2] as usize]]
    }

    /// The exact box of the mesh's triangles (the BVH's own boxes are rounded outward).
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// Bytes held by the mesh and its BVH.
    pub fn bytes(&self) -> usize {
        self.positions.capacity() * 24 + self.triangles.capacity() * 12 + self.normals.capacity() * 24 + self.bvh.bytes()
    }

    /// The BVH over the triangles.
    pub fn bvh(&self) -> &Bvh {
        &self.bvh
    }

    /// The nearest triangle hit with `0 < t ≤ t_max`: `(t, triangle)`; ties go to the
    /// lower triangle index.
    pub fn closest(&self, ray: &Ray, slab: &SlabRay, shear: &RayShear, t_max: f64) -> Option<(f64, u32)> {
        let _ = ray;
        self.bvh
            .closest(slab, t_max, |i, lim| {
                let [a, b, c] = self.corners(i);
                triangle::intersect(shear, a, b, c, lim).map(|h| (h.t, u64::from(i)))
            })
            .map(|(t, k)| (t, k as u32))
    }

    /// True when some triangle is hit with `0 < t < t_max`.
    pub fn occludes(&self, slab: &SlabRay, shear: &RayShear, t_max: f64) -> bool {
        self.bvh.any(slab, t_max, |i| {
            let [a, b, c] = self.corners(i);
            triangle::intersect(shear, a, b, c, t_max).is_some_and(|h| h.t < t_max)
        })
    }

    /// The nearest hit by testing every triangle (the reference the BVH is checked
    /// against).
    pub fn closest_brute_force(&self, ray: &Ray, t_max: f64) -> Option<(f64, u32)> {
        if !ray.is_valid() {
            return None;
        }
        let shear = RayShear::new(ray);
        let mut best: Option<(f64, u32)> = None;
        let mut lim = t_max;
        for i in 0..self.triangles.len() as u32 {
            let [a, b, c] = self.corners(i);
            if let Some(h) = triangle::intersect(&shear, a, b, c, lim) {
                if best.is_none_or(|(bt, _)| h.t < bt) {
                    best = Some((h.t, i));
                    lim = h.t;
                }
            }
        }
        best
    }

    /// The watertight test of `ray` against triangle `i` alone.
    pub fn hit_triangle(&self, ray: &Ray, i: u32) -> Option<TriangleHit> {
        let [a, b, c] = self.corners(i);
        triangle::intersect(&RayShear::new(ray), a, b, c, f64::INFINITY)
    }
}

/// Area-weighted vertex normals: the sum of the (unnormalized) face normals of the
/// triangles around each vertex, normalized.
fn smooth_normals(positions: &[DVec3], triangles: &[[u32; 3]]) -> Vec<DVec3> {
    let mut acc = vec![DVec3::ZERO; positions.len()];
    for t in triangles {
        let [a, b, c] = t.map(|i| positions[i as usize]);
        let n = (b - a).cross(c - a);
        if n.is_finite() {
            for &i in t {
                acc[i as usize] += n;
            }
        }
    }
    acc.into_iter().map(|n| n.normalize_or_zero()).collect()
}
