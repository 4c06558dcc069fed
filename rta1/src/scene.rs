//! The scene database the tracer walks (thesis §4.3: "primitives, scene, observer and a
//! flat surface"), and the [`Plan`] that says which machinery a scene needs.

use crate::accel::{self, Accel, MeshShape, Prepared};
use crate::camera::Camera;
use crate::capped::CappedCylinder;
use crate::floor::Floor;
use crate::material::{Material, Surface};
use crate::mesh::{Mesh, Shading};
use crate::plane::Plane;
use crate::quadric::{Cylinder, Ellipsoid, Shape, Sphere, SurfacePoint};
use crate::ray::Ray;
use crate::{Rgb, ZENITH};
use glam::DVec3;
use std::sync::Arc;

/// A scene: observer, primitives, lamps, floor, ambient light and sky.
///
/// Build one with `Scene { camera, objects, ..Scene::default() }`: fields added later
/// (by new features) always have a neutral default.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    /// The observer.
    pub camera: Camera,
    /// The primitives, in file order (cylinders, then ellipsoids, then spheres for `.rta`).
    pub objects: Vec<Object>,
    /// Point lamps.
    pub lamps: Vec<Lamp>,
    /// Area and spot lights ([`crate::lights`]).
    pub lights: Vec<crate::lights::Light>,
    /// The checkerboard floor z = 0, if the scene has one.
    pub floor: Option<Floor>,
    /// Ambient light `IA`.
    pub ambient: Rgb,
    /// The sky seen by rays that miss everything.
    pub sky: Sky,
    /// Triangle meshes, referred to by objects of kind [`Primitive::Mesh`].
    pub meshes: Vec<Arc<Mesh>>,
    /// How meshes are shaded (quadrics are always shaded with their exact normal).
    pub shading: Shading,
    /// An environment image that replaces the sky's colours when present.
    pub environment: Option<Arc<crate::environment::Environment>>,
    /// The BVH over the objects, built on first use (see [`crate::accel`]).
    pub accel: Accel,
}

/// One primitive with its material.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Object {
    /// Its geometry.
    pub shape: Primitive,
    /// Its colour and surface type.
    pub material: Material,
    /// Velocity for motion blur: at time `t` of the shutter interval the object is
    /// moved by `velocity · t` (zero: it stands still).
    pub velocity: DVec3,
}

impl Object {
    /// `ray` in the frame of the object as it stands at `time`: the object moved by
    /// `velocity · time` is the object at rest seen from an origin moved back by it.
    pub fn ray_at(&self, ray: &Ray, time: f64) -> Ray {
        if self.velocity == DVec3::ZERO || time == 0.0 {
            *ray
        } else {
            Ray { origin: ray.origin - self.velocity * time, dir: ray.dir }
        }
    }
}

/// The thesis's three quadrics, and triangle meshes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Primitive {
    /// A sphere.
    Sphere(Sphere),
    /// An axis-aligned ellipsoid.
    Ellipsoid(Ellipsoid),
    /// An infinite cylinder along z.
    Cylinder(Cylinder),
    /// The triangle mesh number `n` of [`Scene::meshes`].
    Mesh(u32),
    /// An infinite plane.
    Plane(Plane),
    /// A cylinder along z cut to a height range, open or with caps.
    CappedCylinder(CappedCylinder),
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
        }
    }
}

/// A lamp: a point light of intensity `I_n` (its colour, which may exceed 1 because its
/// light falls off as 1/d²).
///
/// **Radius.** A lamp with radius > 0 is also *seen*: camera, mirror and refracted rays
/// that reach its sphere before any object show the lamp's colour scaled so that its
/// largest component is 1 (a small glowing ball). It does not block light, and it
/// lights the scene as a point at its centre; soft shadows from the radius belong to
/// distributed ray tracing.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Lamp {
    /// Position.
    pub position: DVec3,
    /// Intensity `I_n` per channel, ≥ 0.
    pub colour: Rgb,
    /// Radius of its visible sphere, ≥ 0 (0: invisible point).
    pub radius: f64,
}

impl Lamp {
    /// The colour the lamp's sphere shows: its intensity normalized to a largest
    /// component of 1.
    pub fn glow(&self) -> Rgb {
        let m = self.colour.max_element();
        if m > 0.0 {
            self.colour / m
        } else {
            Rgb::ZERO
        }
    }
}

/// The thesis sky: "the pixel's intensity is a function of the ray's inclination,
/// interpolating between the colour at the zenith and the colour at the horizon."
///
/// The weight is the sine of the ray's elevation, `max(d·ZENITH, 0)`: rays going down
/// that miss the floor see the horizon colour.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sky {
    /// Colour at the horizon.
    pub horizon: Rgb,
    /// Colour at the zenith.
    pub zenith: Rgb,
}

impl Sky {
    /// The sky colour seen along the unit direction `dir`.
    pub fn colour(&self, dir: DVec3) -> Rgb {
        let s = dir.dot(ZENITH).clamp(0.0, 1.0);
        self.horizon.lerp(self.zenith, s)
    }
}

/// What a ray hit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HitId {
    /// Object number `n` of [`Scene::objects`].
    Object(u32),
    /// The floor.
    Floor,
    /// The visible sphere of lamp number `n`.
    Lamp(u32),
    /// The surface of light number `n` of [`Scene::lights`] (a quad or a disc).
    Light(u32),
    /// Triangle `triangle` of the mesh of object `object`.
    Triangle {
        /// Index in [`Scene::objects`].
        object: u32,
        /// Index in the mesh's triangle list.
        triangle: u32,
    },
}

/// A hit, fully described for an illumination model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceHit {
    /// What was hit.
    pub id: HitId,
    /// Distance along the ray.
    pub t: f64,
    /// The point on the surface.
    pub point: DVec3,
    /// Unit geometric normal, pointing out of the solid (for the floor: to the side the
    /// ray came from).
    pub normal: DVec3,
    /// Bound on the point's distance from the true surface.
    pub err: f64,
    /// Unit direction of the incoming ray (`I`).
    pub incident: DVec3,
    /// Surface colour `C` at the point.
    pub colour: Rgb,
    /// Surface type.
    pub surface: Surface,
}

impl SurfaceHit {
    /// The normal turned to face the incoming ray: the side that is lit and seen.
    pub fn facing_normal(&self) -> DVec3 {
        if self.normal.dot(self.incident) > 0.0 {
            -self.normal
        } else {
            self.normal
        }
    }

    /// A ray leaving the surface along the unit direction `dir`, offset so it cannot
    /// hit this surface again at its own origin.
    pub fn spawn(&self, dir: DVec3) -> Ray {
        Ray::spawn(self.point, self.normal, self.err, dir)
    }

    /// The mirror direction `R = I − 2(N·I)N`.
    pub fn reflected(&self) -> DVec3 {
        crate::optics::reflect(self.incident, self.normal)
    }
}

/// Which machinery a scene needs, decided once before rendering ("model only what a
/// scene needs"): a scene without glass never pays for refraction or for filtered
/// shadow rays, a scene without mirrors never spawns a reflection ray.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Plan {
    /// Some surface reflects (types 1, 3 and 4).
    pub reflection: bool,
    /// Some surface is transparent (type 4): refraction and light through glass.
    pub refraction: bool,
    /// Some surface shows lamp highlights (types 2 and 4).
    pub highlights: bool,
    /// Some lamp has a visible sphere (radius > 0), or some light a surface.
    pub visible_lamps: bool,
}

impl Scene {
    /// The plan for this scene.
    pub fn plan(&self) -> Plan {
        let any = |f: fn(&Surface) -> bool| self.objects.iter().any(|o| f(&o.material.surface));
        Plan {
            reflection: any(Surface::reflects),
            refraction: any(Surface::is_transparent),
            highlights: any(|s| matches!(s, Surface::Highlight | Surface::Transparent { .. })),
            visible_lamps: self.lamps.iter().any(|l| l.radius > 0.0)
                || self.lights.iter().any(|l| !matches!(l, crate::lights::Light::Spot(_))),
        }
    }

    /// The nearest thing along `ray` closer than `t_max`: the thesis's loop over every
    /// primitive list, keeping the smallest positive `t`. Ties keep the lower index, so
    /// the winner is deterministic. Lamp spheres count only when `see_lamps` is true.
    pub fn closest(&self, ray: &Ray, t_max: f64, see_lamps: bool) -> Option<(f64, HitId)> {
        self.closest_at(ray, t_max, see_lamps, 0.0)
    }

    /// [`Scene::closest`] with every object where its velocity puts it at `time`.
    pub fn closest_at(
        &self,
        ray: &Ray,
        t_max: f64,
        see_lamps: bool,
        time: f64,
    ) -> Option<(f64, HitId)> {
        if !ray.is_valid() {
            return None;
        }
        if time != 0.0 && self.has_motion() {
            // The BVH holds the objects at rest; moving ones are tested one by one.
            return self.closest_brute_force_at(ray, t_max, see_lamps, time);
        }
        let tlas = self.accel.get(&self.objects, &self.meshes);
        let r = Prepared::new(ray);
        let (objects, meshes) = (&self.objects, &self.meshes);
        let mut best = tlas.bvh.closest(&r.slab, t_max, |p, lim| {
            accel::object_hit(tlas.bounded[p as usize], &tlas.prims[p as usize], meshes, &r, lim)
        });
        for &n in &tlas.unbounded {
            let lim = best.map_or(t_max, |b| b.0);
            if let Some((t, k)) = accel::object_hit(n, &objects[n as usize].shape, meshes, &r, lim)
            {
                if best.is_none_or(|(bt, bk)| t < bt || (t == bt && k < bk)) {
                    best = Some((t, k));
                }
            }
        }
        let best: Option<(f64, HitId)> =
            best.filter(|b| b.0 < t_max).map(|(t, k)| (t, self.hit_id(k)));
        let t_best = best.map_or(t_max, |b| b.0);
        self.floor_and_lamps(ray, best, t_best, see_lamps)
    }

    /// The thesis's loop over every primitive, without the BVH: what
    /// [`Scene::closest`] must return, kept as the reference for tests.
    pub fn closest_brute_force(
        &self,
        ray: &Ray,
        t_max: f64,
        see_lamps: bool,
    ) -> Option<(f64, HitId)> {
        self.closest_brute_force_at(ray, t_max, see_lamps, 0.0)
    }

    /// True when some object moves during the shutter interval (motion blur).
    pub fn has_motion(&self) -> bool {
        self.objects.iter().any(|o| o.velocity != DVec3::ZERO)
    }

    /// [`Scene::closest_brute_force`] with every object where it stands at `time`.
    pub fn closest_brute_force_at(
        &self,
        ray: &Ray,
        t_max: f64,
        see_lamps: bool,
        time: f64,
    ) -> Option<(f64, HitId)> {
        if !ray.is_valid() {
            return None;
        }
        let mut best: Option<(f64, HitId)> = None;
        let mut t_best = t_max;
        for (n, o) in self.objects.iter().enumerate() {
            let moved = o.ray_at(ray, time);
            match o.shape {
                Primitive::Mesh(m) => {
                    if let Some((t, tri)) = self
                        .meshes
                        .get(m as usize)
                        .and_then(|m| m.closest_brute_force(&moved, t_best))
                    {
                        if t < t_best {
                            t_best = t;
                            best = Some((t, HitId::Triangle { object: n as u32, triangle: tri }));
                        }
                    }
                }
                _ => {
                    if let Some(t) = o.shape.shape().intersect(&moved, t_best) {
                        t_best = t;
                        best = Some((t, HitId::Object(n as u32)));
                    }
                }
            }
        }
        self.floor_and_lamps(ray, best, t_best, see_lamps)
    }

    /// The rest of every closest-hit search: the floor, the lamp spheres and the
    /// surfaces of [`Scene::lights`] (when `see_lamps`), tested after the objects against the nearest hit so far (`best` at
    /// distance `t_best`, or `t_max` when none).
    pub fn floor_and_lamps(
        &self,
        ray: &Ray,
        mut best: Option<(f64, HitId)>,
        mut t_best: f64,
        see_lamps: bool,
    ) -> Option<(f64, HitId)> {
        if let Some(t) = self.floor.as_ref().and_then(|f| f.intersect(ray, t_best)) {
            t_best = t;
            best = Some((t, HitId::Floor));
        }
        if see_lamps {
            for (n, l) in self.lamps.iter().enumerate() {
                if l.radius > 0.0 {
                    let s = Sphere { centre: l.position, radius: l.radius };
                    if let Some(t) = s.intersect(ray, t_best) {
                        t_best = t;
                        best = Some((t, HitId::Lamp(n as u32)));
                    }
                }
            }
            for (n, l) in self.lights.iter().enumerate() {
                if let Some(t) = l.emitter().intersect(ray, t_best) {
                    t_best = t;
                    best = Some((t, HitId::Light(n as u32)));
                }
            }
        }
        best
    }

    /// Builds the acceleration structure now (in parallel) rather than on the first ray.
    pub fn prepare(&self) {
        let _ = self.accel.get(&self.objects, &self.meshes);
    }

    fn hit_id(&self, key: u64) -> HitId {
        let n = (key >> 32) as u32;
        match self.objects.get(n as usize).map(|o| o.shape) {
            Some(Primitive::Mesh(_)) => HitId::Triangle { object: n, triangle: key as u32 },
            _ => HitId::Object(n),
        }
    }

    /// For Gouraud shading of a mesh hit: the three vertices as surface points (vertex
    /// position and normal) with their barycentric weights; `None` for other hits or
    /// other shadings.
    pub fn gouraud_corners(&self, ray: &Ray, hit: &SurfaceHit) -> Option<[(SurfaceHit, f64); 3]> {
        let HitId::Triangle { object, triangle } = hit.id else { return None };
        if self.shading != Shading::Gouraud {
            return None;
        }
        let Primitive::Mesh(m) = self.objects.get(object as usize)?.shape else { return None };
        let mesh = self.meshes.get(m as usize)?;
        let b = mesh.hit_triangle(ray, triangle).map_or([1.0 / 3.0; 3], |h| h.b);
        let t = mesh.triangles()[triangle as usize];
        let corner = |k: usize| {
            let p = mesh.position(t[k]);
            let n = mesh.normal(t[k]);
            let normal = if n == DVec3::ZERO { hit.normal } else { n };
            (SurfaceHit { point: p, normal, err: crate::ray::point_error(p, 0.0), ..*hit }, b[k])
        };
        Some([corner(0), corner(1), corner(2)])
    }

    /// Everything an illumination model needs about the hit `(t, id)` of `ray`.
    pub fn surface_hit(&self, ray: &Ray, t: f64, id: HitId) -> SurfaceHit {
        self.surface_hit_at(ray, t, id, 0.0)
    }

    /// [`Scene::surface_hit`] for a hit found by [`Scene::closest_at`] at `time`.
    pub fn surface_hit_at(&self, ray: &Ray, t: f64, id: HitId, time: f64) -> SurfaceHit {
        let p = ray.at(t);
        let (sp, colour, surface) = match id {
            HitId::Object(n) => {
                let o = &self.objects[n as usize];
                let shift = if time == 0.0 { DVec3::ZERO } else { o.velocity * time };
                let mut sp = o.shape.shape().surface_at(p - shift);
                sp.point += shift;
                (sp, o.material.colour, o.material.surface)
            }
            HitId::Floor => match &self.floor {
                Some(f) => (f.surface_at(p, ray.origin), f.colour_at(p), Surface::Diffuse),
                None => (
                    SurfacePoint { point: p, normal: -ray.dir, err: 0.0 },
                    Rgb::ZERO,
                    Surface::Diffuse,
                ),
            },
            HitId::Lamp(n) => {
                let l = &self.lamps[n as usize];
                let s = Sphere { centre: l.position, radius: l.radius };
                (s.surface_at(p), l.glow(), Surface::Diffuse)
            }
            HitId::Light(n) => {
                let normal = self.lights[n as usize].emitter().normal(p);
                let err = crate::ray::point_error(p, 0.0);
                (SurfacePoint { point: p, normal, err }, Rgb::ZERO, Surface::Diffuse)
            }
            HitId::Triangle { object, triangle } => {
                let o = &self.objects[object as usize];
                (
                    self.triangle_point(ray, &o.shape, triangle, p),
                    o.material.colour,
                    o.material.surface,
                )
            }
        };
        SurfaceHit {
            id,
            t,
            point: sp.point,
            normal: sp.normal,
            err: sp.err,
            incident: ray.dir,
            colour,
            surface,
        }
    }

    /// How much of a lamp's light passes along the shadow ray `ray` up to `t_max`:
    /// zero when an opaque surface (or the floor) blocks it; otherwise the product of
    /// the colours of the transparent objects it crosses, each counted once (the
    /// thesis's light through transparent objects). With `refraction` false the scene
    /// has no glass, and the first blocker ends the search.
    pub fn transmittance(&self, ray: &Ray, t_max: f64, refraction: bool) -> Rgb {
        self.transmittance_at(ray, t_max, refraction, 0.0)
    }

    /// [`Scene::transmittance`] with every object where it stands at `time`.
    pub fn transmittance_at(&self, ray: &Ray, t_max: f64, refraction: bool, time: f64) -> Rgb {
        if !ray.is_valid() {
            return Rgb::ZERO;
        }
        if self.floor.as_ref().and_then(|f| f.intersect(ray, t_max)).is_some() {
            return Rgb::ZERO;
        }
        if time != 0.0 && self.has_motion() {
            // The BVH holds the objects at rest; with motion, test every object.
            let mut through = Rgb::ONE;
            for o in &self.objects {
                let moved = o.ray_at(ray, time);
                if accel::object_blocks(o, &self.meshes, &Prepared::new(&moved), t_max) {
                    if refraction && o.material.surface.is_transparent() {
                        through *= o.material.colour;
                    } else {
                        return Rgb::ZERO;
                    }
                }
            }
            return through;
        }
        let tlas = self.accel.get(&self.objects, &self.meshes);
        let r = Prepared::new(ray);
        let mut glass: Vec<u32> = Vec::new();
        let mut blocks = |n: u32| {
            let o = &self.objects[n as usize];
            if !accel::object_blocks(o, &self.meshes, &r, t_max) {
                return false;
            }
            if refraction && o.material.surface.is_transparent() {
                glass.push(n);
                false
            } else {
                true
            }
        };
        if tlas.bvh.any(&r.slab, t_max, |p| blocks(tlas.bounded[p as usize])) {
            return Rgb::ZERO;
        }
        if tlas.unbounded.iter().any(|&n| blocks(n)) {
            return Rgb::ZERO;
        }
        // Multiply in object order, as the loop over all objects does (same bits).
        glass.sort_unstable();
        let mut through = Rgb::ONE;
        for n in glass {
            through *= self.objects[n as usize].material.colour;
        }
        through
    }

    /// The surface point of triangle `triangle` of mesh object `shape` hit by `ray`
    /// near `p`: barycentric point with its error bound, and the normal chosen by
    /// [`Scene::shading`].
    fn triangle_point(
        &self,
        ray: &Ray,
        shape: &Primitive,
        triangle: u32,
        p: DVec3,
    ) -> SurfacePoint {
        let fallback =
            SurfacePoint { point: p, normal: -ray.dir, err: crate::ray::point_error(p, 0.0) };
        let Primitive::Mesh(m) = *shape else { return fallback };
        let Some(mesh) = self.meshes.get(m as usize) else { return fallback };
        let [a, b, c] = mesh.corners(triangle);
        let w = mesh.hit_triangle(ray, triangle).map_or([1.0 / 3.0; 3], |h| h.b);
        let (point, err) = crate::triangle::point_at(w, a, b, c);
        let Some(ng) = crate::triangle::geometric_normal(a, b, c) else { return fallback };
        if self.shading == Shading::Flat {
            return SurfacePoint { point, normal: ng, err };
        }
        let t = mesh.triangles()[triangle as usize];
        let n = (w[0] * mesh.normal(t[0]) + w[1] * mesh.normal(t[1]) + w[2] * mesh.normal(t[2]))
            .normalize_or(ng);
        // Vertex normals wound against the face are turned to its side; the offset of
        // a spawned ray along a tilted normal is stretched so that its distance from
        // the plane is still at least the error bound.
        let n = if n.dot(ng) < 0.0 { -n } else { n };
        SurfacePoint { point, normal: n, err: err / n.dot(ng).max(0.05) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadric::{Cylinder, Ellipsoid};

    /// `Primitive::shape()` is the primitive itself: every `Shape` method must answer
    /// as the variant's own shape does (a method left to the trait's default would
    /// silently change, say, which glass a point is inside).
    #[test]
    fn a_primitive_answers_every_shape_method_as_its_variant() {
        let c = DVec3::new(0.5, -0.25, 1.0);
        let shapes: [(Primitive, &dyn Shape); 3] = [
            (
                Primitive::Sphere(Sphere { centre: c, radius: 0.75 }),
                &Sphere { centre: c, radius: 0.75 },
            ),
            (
                Primitive::Ellipsoid(Ellipsoid { centre: c, radii: DVec3::new(1.0, 0.5, 0.25) }),
                &Ellipsoid { centre: c, radii: DVec3::new(1.0, 0.5, 0.25) },
            ),
            (
                Primitive::Cylinder(Cylinder { centre: c, radius: 0.5 }),
                &Cylinder { centre: c, radius: 0.5 },
            ),
        ];
        let ray = Ray::new(DVec3::new(-3.0, -0.2, 1.1), DVec3::new(1.0, 0.05, 0.02));
        for (p, inner) in shapes {
            let s = p.shape();
            assert_eq!(s.roots(&ray), inner.roots(&ray));
            assert_eq!(s.intersect(&ray, f64::INFINITY), inner.intersect(&ray, f64::INFINITY));
            assert_eq!(s.surface_at(c + DVec3::X), inner.surface_at(c + DVec3::X));
            assert_eq!(s.volume().to_bits(), inner.volume().to_bits());
            for q in [
                c,
                c + DVec3::new(0.4, 0.0, 0.0),
                c + DVec3::new(0.0, 0.0, 5.0),
                c + DVec3::new(3.0, 0.0, 0.0),
            ] {
                assert_eq!(s.contains(q), inner.contains(q), "{p:?} at {q:?}");
            }
        }
    }
}
