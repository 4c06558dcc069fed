//! A scene as patches, its radiosity solution, and the radiance the camera sees on it.
//!
//! ```text
//! mesh triangle ABC  →  k² patches  P(a, b) = A + (a/k)(B − A) + (b/k)(C − A),  k = ⌈longest edge / patch size⌉
//! quad light         →  m² emitting patches, E = π L (a Lambertian emitter of radiance L)
//! emissive material  →  its patches emit E = π L too
//! point lamp I       →  a first shot: Bⱼ += ρⱼ π I cos θⱼ / d² where the lamp sees patch j
//! ```
//!
//! Visibility is the scene's own: the hemicube's rays go through the tracer's index
//! ([`SceneIndex`]), and the hit is mapped back to its patch. The solution is shown as
//! the thesis describes (§3.7.5, "a Gouraud shading algorithm, with the colour of the
//! vertices found by averaging the colours of the adjacent patches on a surface"): each
//! patch corner takes the area-weighted mean of the patches that share it and face the
//! same way (within 20°), and a hit interpolates its patch's corners; radiance is B/π.
//!
//! What cannot become patches is refused by name before any work: quadrics, planes,
//! finite cylinders, the floor, disc and spot lights, emissive spheres, a sky that is
//! not black, an environment image.

use super::form_factor::hemicube;
use super::patch::Patch;
use super::solve::Progressive;
use crate::ray::Ray;
use crate::scene::lights::Light;
use crate::scene::{HitId, Query, Scene};
use crate::trace::accel::SceneIndex;
use crate::{DVec3, Rgb};
use std::collections::HashMap;
use std::f64::consts::PI;

/// How to cut and solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// The longest patch edge; `None`: a 24th of the scene's bounding-box diagonal.
    pub patch_size: Option<f64>,
    /// Hemicube cells across the top face.
    pub resolution: usize,
    /// Stop when the unshot power is at most this fraction of the power put in.
    pub threshold: f64,
    /// Stop after this many shots anyway.
    pub max_shots: usize,
    /// Show what is still unshot as Cohen et al.'s ambient term (it assumes a closed
    /// scene: in an open one the light that leaves is not lost to it).
    pub ambient: bool,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            patch_size: None,
            resolution: 64,
            threshold: 1e-3,
            max_shots: 100_000,
            ambient: true,
        }
    }
}

/// Where a surface's patches start, and how finely it is cut.
#[derive(Clone, Copy, Debug)]
struct Cut {
    first: usize,
    k: u32,
}

/// A solved scene.
pub struct Solution {
    /// The patches, meshes' first (object order, triangle order), then the lights'.
    pub patches: Vec<Patch>,
    /// Each patch's radiosity.
    pub b: Vec<Rgb>,
    /// Each patch's corners' reflected radiosity (B − E) after averaging with its
    /// neighbours.
    corners: Vec<[Rgb; 4]>,
    /// Per object, per triangle of its mesh: its patches (empty for other objects).
    triangles: Vec<Vec<Cut>>,
    /// Per light: its patches (`None` for the lights that are not quads).
    lights: Vec<Option<Cut>>,
    /// The patch size used.
    pub patch_size: f64,
    /// Shots taken, and the unshot power after each (falls at every shot).
    pub unshot: Vec<f64>,
}

/// Why a scene cannot be solved.
pub fn unsupported(scene: &Scene) -> Option<String> {
    for (n, o) in scene.objects.iter().enumerate() {
        if !matches!(o.shape, crate::primitives::Primitive::Mesh(_)) {
            return Some(format!(
                "radiosity: object {} ({}) cannot be cut into patches yet: only triangle meshes and quad lights are",
                n + 1,
                o.shape.kind()
            ));
        }
    }
    if scene.floor.is_some() {
        return Some(
            "radiosity: the floor is infinite and cannot be cut into patches (remove [floor])"
                .to_owned(),
        );
    }
    if let Some(l) = scene.lights.iter().find(|l| !matches!(l, Light::Quad(_))) {
        return Some(format!(
            "radiosity: a {} light is not cut into patches yet (quad lights and point lamps are)",
            l.kind()
        ));
    }
    if scene.sky.horizon != Rgb::ZERO
        || scene.sky.zenith != Rgb::ZERO
        || scene.environment.is_some()
    {
        return Some("radiosity: the sky must be black (a diffuse environment gets its light from patches and lamps only)".to_owned());
    }
    None
}

impl Solution {
    /// Cuts `scene` into patches and solves it by progressive refinement with hemicubes.
    pub fn solve(scene: &Scene, options: &Options) -> Result<Solution, String> {
        let mut sol = Solution::cut(scene, options)?;
        let (b, unshot) = sol.refine(scene, options);
        sol.unshot = unshot;
        sol.set_radiosity(b);
        Ok(sol)
    }

    /// The solution of `scene` cut as [`Solution::solve`] cuts it, with the radiosity
    /// `b` of an earlier solve (a cache): an error when `b` has another patch count.
    pub fn with_radiosity(
        scene: &Scene,
        options: &Options,
        b: Vec<Rgb>,
    ) -> Result<Solution, String> {
        let mut sol = Solution::cut(scene, options)?;
        if b.len() != sol.patches.len() {
            return Err(format!(
                "{} patch radiosities for the {} patches of this scene",
                b.len(),
                sol.patches.len()
            ));
        }
        sol.set_radiosity(b);
        Ok(sol)
    }

    /// Sets the radiosity and the Gouraud corners from it. The corners carry the
    /// reflected part B − E: the tracer adds a surface's own emission to every model's
    /// shading.
    fn set_radiosity(&mut self, b: Vec<Rgb>) {
        let reflected: Vec<Rgb> =
            b.iter().zip(&self.patches).map(|(b, p)| *b - p.emission).collect();
        self.corners = corner_values(&self.patches, &reflected);
        self.b = b;
    }

    /// The patches of `scene`, unsolved.
    fn cut(scene: &Scene, options: &Options) -> Result<Solution, String> {
        if let Some(why) = unsupported(scene) {
            return Err(why);
        }
        let size = options.patch_size.unwrap_or_else(|| scene_diagonal(scene) / 24.0);
        if !(size > 0.0 && size.is_finite()) {
            return Err(format!("radiosity: the patch size must be positive, found {size}"));
        }
        let mut patches = Vec::new();
        let mut triangles = vec![Vec::new(); scene.objects.len()];
        for (n, o) in scene.objects.iter().enumerate() {
            let crate::primitives::Primitive::Mesh(m) = o.shape else { continue };
            let Some(mesh) = scene.meshes.get(m as usize) else { continue };
            for t in 0..mesh.triangles().len() as u32 {
                let [a, b, c] = mesh.corners(t);
                let longest = (b - a).length().max((c - b).length()).max((a - c).length());
                let k = ((longest / size).ceil() as u32).clamp(1, 256);
                triangles[n].push(Cut { first: patches.len(), k });
                // An emissive material emits from its patches too (radiance L: E = π L).
                let emission = o.material.params.emission.unwrap_or(Rgb::ZERO) * PI;
                for p in cut_triangle(a, b, c, k) {
                    patches.push(Patch { reflectance: o.material.colour, emission, ..p });
                }
            }
        }
        let mut lights = vec![None; scene.lights.len()];
        for (n, l) in scene.lights.iter().enumerate() {
            let Light::Quad(q) = l else { continue };
            let k = ((q.edge1.length().max(q.edge2.length()) / size).ceil() as u32).clamp(1, 256);
            lights[n] = Some(Cut { first: patches.len(), k });
            let (d1, d2) = (q.edge1 / f64::from(k), q.edge2 / f64::from(k));
            for a in 0..k {
                for b in 0..k {
                    let c = q.corner + d1 * f64::from(a) + d2 * f64::from(b);
                    let mut p = Patch::new([c, c + d1, c + d1 + d2, c + d2]);
                    p.emission = q.radiance * PI;
                    patches.push(p);
                }
            }
        }
        Ok(Solution {
            b: Vec::new(),
            corners: Vec::new(),
            patches,
            triangles,
            lights,
            patch_size: size,
            unshot: Vec::new(),
        })
    }

    /// Progressive refinement over the cut patches: the radiosity to show and the unshot
    /// power after each shot.
    fn refine(&self, scene: &Scene, options: &Options) -> (Vec<Rgb>, Vec<f64>) {
        let sol = self;
        let size = self.patch_size;
        let index = SceneIndex::new(scene);
        let seen = |x: DVec3, d: DVec3| {
            let ray = Ray::new(x, d);
            let eps = 1e-9 * x.abs().max_element().max(size);
            let (t, id) = index.closest(&Query::new(&ray))?;
            if t <= eps {
                return None;
            }
            sol.patch_at(id, ray.at(t))
        };
        let patches = &sol.patches;
        let res = options.resolution;
        let mut solver = Progressive::with_rows(
            patches,
            Box::new(move |i| hemicube::row(&patches[i], patches.len(), &seen, res, 1)),
        );
        for lamp in &scene.lamps {
            for (j, p) in patches.iter().enumerate() {
                let x = p.centre();
                let d = lamp.position - x;
                let cos = p.normal().dot(d) / d.length();
                if cos <= 0.0 || p.reflectance == Rgb::ZERO {
                    continue;
                }
                let shadow = Ray::spawn(
                    x,
                    p.normal(),
                    1e-9 * x.abs().max_element().max(size),
                    d / d.length(),
                );
                if index.closest(&Query::new(&shadow).within(d.length() * (1.0 - 1e-9))).is_some() {
                    continue;
                }
                solver.receive(j, p.reflectance * lamp.colour * (PI * cos / d.length_squared()));
            }
        }
        let unshot = solver.run(options.threshold, options.max_shots);
        // What is still unshot is shown as Cohen et al.'s ambient term.
        let b = if options.ambient { solver.with_ambient() } else { solver.b.clone() };
        (b, unshot)
    }

    /// The patch that `id` names at `point`.
    pub fn patch_at(&self, id: HitId, point: DVec3) -> Option<usize> {
        Some(self.locate(id, point)?.0)
    }

    /// The patch and the point's bilinear coordinates in it.
    fn locate(&self, id: HitId, point: DVec3) -> Option<(usize, f64, f64)> {
        match id {
            HitId::Triangle { object, triangle } => {
                let cut = self.triangles.get(object as usize)?.get(triangle as usize)?;
                let first = &self.patches[cut.first];
                // The triangle's own corners: A, then B and C as the first and last
                // patches of the cut reach them.
                let a = first.corners[0];
                let k = f64::from(cut.k);
                let b = a + (first.corners[1] - a) * k;
                let c = a + (first.corners[2] - a) * k;
                let (u, v) = barycentric(a, b, c, point);
                let (fu, fv) = ((u * k).clamp(0.0, k - 1e-9), (v * k).clamp(0.0, k - 1e-9));
                let (ia, ib) = (fu.floor() as u32, fv.floor() as u32);
                let (ia, ib) = if ia + ib > cut.k - 1 {
                    (ia.min(cut.k - 1), (cut.k - 1 - ia.min(cut.k - 1)))
                } else {
                    (ia, ib)
                };
                let (ru, rv) = (fu - f64::from(ia), fv - f64::from(ib));
                let down = ru + rv > 1.0 && ia + ib + 2 <= cut.k;
                let local = row_offset(ia, cut.k) + 2 * ib as usize + usize::from(down);
                // Local coordinates: upward (a,b),(a+1,b),(a,b+1); downward
                // (a+1,b),(a+1,b+1),(a,b+1).
                let (s, t) = if down { (ru + rv - 1.0, 1.0 - ru) } else { (ru, rv) };
                Some((cut.first + local, s.clamp(0.0, 1.0), t.clamp(0.0, 1.0)))
            }
            HitId::Light(n) => {
                let cut = self.lights.get(n as usize)?.as_ref()?;
                let p = &self.patches[cut.first];
                let k = f64::from(cut.k);
                let (d1, d2) = (p.corners[1] - p.corners[0], p.corners[3] - p.corners[0]);
                let rel = point - p.corners[0];
                let u = (rel.dot(d1) / d1.length_squared()).clamp(0.0, k - 1e-9);
                let v = (rel.dot(d2) / d2.length_squared()).clamp(0.0, k - 1e-9);
                let (a, b) = (u.floor(), v.floor());
                Some((cut.first + (a as usize) * cut.k as usize + b as usize, u - a, v - b))
            }
            _ => None,
        }
    }

    /// The reflected radiance `(B − E)/π` that leaves the surface `id` at `point`,
    /// interpolated between the corners of its patch (Gouraud); the surface's own
    /// emission is the tracer's to add, as for every model.
    pub fn radiance(&self, id: HitId, point: DVec3) -> Option<Rgb> {
        let (i, s, t) = self.locate(id, point)?;
        let c = &self.corners[i];
        let b = if matches!(id, HitId::Light(_)) {
            c[0] * ((1.0 - s) * (1.0 - t))
                + c[1] * (s * (1.0 - t))
                + c[2] * (s * t)
                + c[3] * ((1.0 - s) * t)
        } else {
            c[0] * (1.0 - s - t) + c[1] * s + c[2] * t
        };
        Some(b / PI)
    }
}

/// Offset of row `a` in a triangle cut `k` ways: rows r < a hold 2(k − r) − 1 patches.
fn row_offset(a: u32, k: u32) -> usize {
    (2 * a * k - a * a) as usize
}

/// The `k²` sub-triangles of ABC, row by row: in row a, upward (a, b) then downward
/// (a, b) for each b (see [`row_offset`]).
fn cut_triangle(a: DVec3, b: DVec3, c: DVec3, k: u32) -> Vec<Patch> {
    let kf = f64::from(k);
    let p = |i: u32, j: u32| a + (b - a) * (f64::from(i) / kf) + (c - a) * (f64::from(j) / kf);
    let mut out = Vec::with_capacity((k * k) as usize);
    for i in 0..k {
        for j in 0..k - i {
            out.push(Patch::triangle(p(i, j), p(i + 1, j), p(i, j + 1)));
            if i + j + 1 < k {
                out.push(Patch::triangle(p(i + 1, j), p(i + 1, j + 1), p(i, j + 1)));
            }
        }
    }
    out
}

/// Coordinates (u, v) of `x` in the triangle ABC: x ≈ A + u (B − A) + v (C − A).
fn barycentric(a: DVec3, b: DVec3, c: DVec3, x: DVec3) -> (f64, f64) {
    let (e1, e2, r) = (b - a, c - a, x - a);
    let (d11, d12, d22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
    let (r1, r2) = (r.dot(e1), r.dot(e2));
    let det = d11 * d22 - d12 * d12;
    if det == 0.0 {
        return (0.0, 0.0);
    }
    ((d22 * r1 - d12 * r2) / det, (d11 * r2 - d12 * r1) / det)
}

/// Each patch corner's radiosity: the area-weighted mean of the patches sharing that
/// corner (positions equal to a relative 1e-9) whose normals are within 20° of its own.
fn corner_values(patches: &[Patch], b: &[Rgb]) -> Vec<[Rgb; 4]> {
    let scale = patches
        .iter()
        .flat_map(|p| p.corners)
        .map(|c| c.abs().max_element())
        .fold(1e-300, f64::max);
    let key = |x: DVec3| {
        let q = |v: f64| (v / (scale * 1e-9)).round() as i64;
        (q(x.x), q(x.y), q(x.z))
    };
    let mut at: HashMap<(i64, i64, i64), Vec<usize>> = HashMap::new();
    for (i, p) in patches.iter().enumerate() {
        for c in p.corners {
            let list = at.entry(key(c)).or_default();
            if list.last() != Some(&i) {
                list.push(i);
            }
        }
    }
    let cos20 = 20f64.to_radians().cos();
    patches
        .iter()
        .map(|p| {
            let n = p.normal();
            p.corners.map(|c| {
                let (mut sum, mut w) = (Rgb::ZERO, 0.0);
                for &j in &at[&key(c)] {
                    if patches[j].normal().dot(n) >= cos20 {
                        sum += b[j] * patches[j].area();
                        w += patches[j].area();
                    }
                }
                if w > 0.0 {
                    sum / w
                } else {
                    Rgb::ZERO
                }
            })
        })
        .collect()
}

fn scene_diagonal(scene: &Scene) -> f64 {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for o in &scene.objects {
        if let crate::primitives::Primitive::Mesh(m) = o.shape {
            if let Some(mesh) = scene.meshes.get(m as usize) {
                let bb = mesh.bounds();
                lo = lo.min(bb.min);
                hi = hi.max(bb.max);
            }
        }
    }
    if lo.x.is_finite() {
        (hi - lo).length()
    } else {
        1.0
    }
}
