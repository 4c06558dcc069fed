//! Triangle meshes: shared vertices, indexed triangles, optional vertex normals, and the
//! BVH over the triangles.
//!
//! The acceleration structure (an 8-wide BVH over blocks of four `f32` triangles, and the
//! watertight test over a block) is [`crate::trace::accel::mesh_bvh`].
//!
//! A mesh is stored once in [`Scene::meshes`](crate::scene::Scene::meshes) and placed in
//! the scene by an object whose primitive is [`Primitive::Mesh`](crate::primitives::Primitive::Mesh).
//! Vertices are in world space (loaders apply node and object transforms), so the
//! tracer needs no instancing.
//!
//! **Shading** (thesis §3.5.5–3.5.6): a mesh approximates a smooth surface, and the
//! thesis compares the three classic ways of shading it, chosen by [`Shading`]:
//! flat (one normal per face), Gouraud (the model evaluated at the vertices, the
//! colours interpolated) and Phong (the normals interpolated, the model evaluated at
//! every point).

use crate::primitives::triangle::{self, RayShear, TriangleHit};
use crate::ray::Ray;
use crate::trace::accel::bvh::Aabb;
use crate::trace::accel::mesh_bvh::{self, MeshBvh, WideRay};
use glam::{DVec3, Vec3};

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

/// A triangle mesh with its acceleration structure.
///
/// Positions are kept in `f32` relative to the mesh's centre (itself an `f32`-rounded
/// point), the precision of the `f32` files meshes come from, and exactly the numbers the
/// triangle blocks of [`crate::trace::accel::mesh_bvh`] test: [`Mesh::positions`] returns them in `f64`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    centre: DVec3,
    local: Vec<[f32; 3]>,
    triangles: Vec<[u32; 3]>,
    normals: Vec<[f32; 3]>,
    bounds: Aabb,
    bvh: MeshBvh,
}

impl Mesh {
    /// A mesh of `triangles` (indices into `positions`, counter-clockwise seen from the
    /// outside). Positions are rounded to `f32` relative to the centre of the mesh's box.
    /// Triangles with an index out of range or a non-finite vertex are dropped.
    /// `normals` are unit vertex normals, one per position; when they are missing (or
    /// their count is wrong) they are computed as area-weighted averages of the face
    /// normals. The BVH is built here, in parallel.
    pub fn new(
        positions: Vec<DVec3>,
        triangles: Vec<[u32; 3]>,
        normals: Option<Vec<DVec3>>,
    ) -> Mesh {
        let n = positions.len();
        let usable =
            |t: &[u32; 3]| t.iter().all(|&i| (i as usize) < n && positions[i as usize].is_finite());
        let raw = triangles
            .iter()
            .filter(|t| usable(t))
            .flatten()
            .fold(Aabb::EMPTY, |b, &i| b.grow(positions[i as usize]));
        let centre =
            if raw.min.is_finite() { raw.centre().as_vec3().as_dvec3() } else { DVec3::ZERO };
        let local: Vec<[f32; 3]> =
            positions.iter().map(|&p| (p - centre).as_vec3().to_array()).collect();
        let triangles: Vec<[u32; 3]> = triangles
            .into_iter()
            .filter(|t| {
                usable(t) && t.iter().all(|&i| local[i as usize].iter().all(|x| x.is_finite()))
            })
            .collect();
        let canonical: Vec<DVec3> =
            local.iter().map(|&l| centre + Vec3::from_array(l).as_dvec3()).collect();
        let normals = match normals {
            Some(v) if v.len() == n => v.into_iter().map(|v| v.normalize_or_zero()).collect(),
            _ => smooth_normals(&canonical, &triangles),
        };
        let normals = normals.into_iter().map(|v| v.as_vec3().to_array()).collect();
        let bvh = MeshBvh::build(&local, &triangles);
        let bounds =
            triangles.iter().flatten().fold(Aabb::EMPTY, |b, &i| b.grow(canonical[i as usize]));
        Mesh { centre, local, triangles, normals, bounds, bvh }
    }

    /// Vertex positions (a copy in `f64`; [`Mesh::position`] reads one).
    pub fn positions(&self) -> Vec<DVec3> {
        (0..self.local.len() as u32).map(|i| self.position(i)).collect()
    }

    /// The number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.local.len()
    }

    /// Vertex `i`'s position.
    pub fn position(&self, i: u32) -> DVec3 {
        self.centre + Vec3::from_array(self.local[i as usize]).as_dvec3()
    }

    /// Triangles as vertex indices.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// Unit vertex normals, one per position (zero for a vertex of no triangle), as a
    /// copy in `f64`; [`Mesh::normal`] reads one.
    pub fn normals(&self) -> Vec<DVec3> {
        (0..self.normals.len() as u32).map(|i| self.normal(i)).collect()
    }

    /// Vertex `i`'s unit normal (stored in `f32`).
    pub fn normal(&self, i: u32) -> DVec3 {
        Vec3::from_array(self.normals[i as usize]).as_dvec3()
    }

    /// The three corners of triangle `i`.
    pub fn corners(&self, i: u32) -> [DVec3; 3] {
        self.triangles[i as usize].map(|v| self.position(v))
    }

    /// The exact box of the mesh's triangles.
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// Bytes held by the mesh: positions, indices, normals, BVH nodes and triangle blocks.
    pub fn bytes(&self) -> usize {
        (self.local.capacity() + self.normals.capacity()) * 12
            + self.triangles.capacity() * 12
            + self.bvh.bytes()
    }

    /// The nearest triangle hit with `0 < t ≤ t_max`: `(t, triangle)`; ties go to the
    /// lower triangle index. `t` is the `f32` distance of the block test (relative error
    /// about 10⁻⁷; [`Mesh::hit_triangle`] gives the `f64` weights). A ray starting beyond
    /// `f32` range from the mesh's centre (about 10³⁷ away) misses.
    pub fn closest(&self, ray: &Ray, t_max: f64) -> Option<(f64, u32)> {
        let r = WideRay::new(ray, self.centre)?;
        self.bvh.closest(&r, t_max).map(|(t, i)| (f64::from(t), i))
    }

    /// [`Mesh::closest`] for a packet of `N` coherent rays (a camera's rays through a
    /// tile of neighbouring pixels), with the same results: the packet is culled against
    /// the mesh's tree as a whole before each ray's own traversal (see
    /// `MeshBvh::closest_packet`).
    pub fn closest_packet<const N: usize>(
        &self,
        rays: &[Ray; N],
        t_max: f64,
    ) -> [Option<(f64, u32)>; N] {
        let mut out = [None; N];
        self.bvh.closest_packet(rays, self.centre, t_max, &mut out);
        out.map(|h| h.map(|(t, i)| (f64::from(t), i)))
    }

    /// True when some triangle is hit with `0 < t < t_max`.
    pub(crate) fn occludes(&self, ray: &Ray, t_max: f64) -> bool {
        WideRay::new(ray, self.centre).is_some_and(|r| self.bvh.occludes(&r, t_max))
    }

    /// The nearest hit by testing every triangle in index order with the same test (the
    /// reference the BVH is checked against).
    pub fn closest_brute_force(&self, ray: &Ray, t_max: f64) -> Option<(f64, u32)> {
        let r = WideRay::new(ray, self.centre)?;
        mesh_bvh::brute_force(&r, t_max, &self.local, &self.triangles)
            .map(|(t, i)| (f64::from(t), i))
    }

    /// The watertight `f64` test of `ray` against triangle `i` alone (for the barycentric
    /// weights of a hit the BVH found).
    pub fn hit_triangle(&self, ray: &Ray, i: u32) -> Option<TriangleHit> {
        let [a, b, c] = self.corners(i);
        triangle::intersect(&RayShear::new(ray), a, b, c, f64::INFINITY)
    }
}

/// The triangles of a grid of `(n + 1) × (n + 1)` vertices numbered row by row
/// (vertex `(i, j)` is `j · (n + 1) + i`): two per cell, split along the diagonal from
/// `(i, j)` to `(i + 1, j + 1)`, wound counter-clockwise seen from +z when `i` runs
/// along x and `j` along y. Height fields and the tests' triangle floors are built on it.
pub fn grid_triangles(n: u32) -> Vec<[u32; 3]> {
    let id = |i: u32, j: u32| j * (n + 1) + i;
    let mut f = Vec::with_capacity(2 * n as usize * n as usize);
    for j in 0..n {
        for i in 0..n {
            f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    f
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
