//! The scene database the tracer walks (thesis §4.3: "primitives, scene, observer and a
//! flat surface"), and the [`Plan`] that says which machinery a scene needs.

pub mod environment;
pub mod lights;
pub mod material;
pub mod medium;

use crate::camera::Camera;
use crate::primitives::floor::Floor;
use crate::primitives::mesh::{Mesh, Shading};
use crate::primitives::quadric::Sphere;
use crate::primitives::{Primitive, Shape, SurfacePoint};
use crate::ray::Ray;
use crate::scene::material::{Material, Params, Surface};
use crate::trace::accel::Prepared;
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
    /// Area and spot lights ([`crate::scene::lights`]).
    pub lights: Vec<crate::scene::lights::Light>,
    /// The checkerboard floor z = 0, if the scene has one.
    pub floor: Option<Floor>,
    /// Ambient light `IA`.
    pub ambient: Rgb,
    /// The sky seen by rays that miss everything.
    pub sky: Sky,
    /// Triangle meshes, referred to by objects of kind [`Primitive::Mesh`].
    pub meshes: Vec<Arc<Mesh>>,
    /// An environment image that replaces the sky's colours when present.
    pub environment: Option<Arc<crate::scene::environment::Environment>>,
}

/// One primitive with its material.
#[derive(Clone, Debug, Default, PartialEq)]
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
    pub(crate) fn ray_at(&self, ray: &Ray, time: f64) -> Ray {
        if self.velocity == DVec3::ZERO || time == 0.0 {
            *ray
        } else {
            Ray { origin: ray.origin - self.velocity * time, dir: ray.dir }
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

/// A hit, fully described for an illumination model; it borrows its material's
/// parameters from the scene (`'s`), so that a hit stays a few words to copy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceHit<'s> {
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
    /// The material's explicit model parameters (none for the floor and lamps, and
    /// for `.rta` scenes): what a model reads instead of its own defaults.
    pub params: &'s Params,
}

impl SurfaceHit<'_> {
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

/// A closest-hit or shadow query: one struct for what every search shares.
///
/// `Query::new(&ray)` looks as far as infinity, at time 0, without lamp spheres; the
/// builders narrow it: `Query::new(&ray).within(d).seeing_lamps(true).at(time)`.
#[derive(Clone, Copy, Debug)]
pub struct Query<'r> {
    /// The ray.
    pub ray: &'r Ray,
    /// Only hits with `t < t_max` count.
    pub t_max: f64,
    /// Lamp spheres (lamps with a radius) are hit too.
    pub see_lamps: bool,
    /// The instant of the shutter interval: objects stand where their velocity puts them.
    pub time: f64,
}

impl<'r> Query<'r> {
    /// A query along `ray` to infinity, at time 0, not seeing lamps.
    pub fn new(ray: &'r Ray) -> Query<'r> {
        Query { ray, t_max: f64::INFINITY, see_lamps: false, time: 0.0 }
    }

    /// Only hits closer than `t_max`.
    pub fn within(self, t_max: f64) -> Query<'r> {
        Query { t_max, ..self }
    }

    /// Lamp spheres count as hits when `see` is true.
    pub fn seeing_lamps(self, see: bool) -> Query<'r> {
        Query { see_lamps: see, ..self }
    }

    /// Objects where they stand at `time`.
    pub fn at(self, time: f64) -> Query<'r> {
        Query { time, ..self }
    }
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
                || self.lights.iter().any(|l| !matches!(l, crate::scene::lights::Light::Spot(_))),
        }
    }

    /// The nearest thing along the query's ray closer than its `t_max`: the thesis's loop
    /// over every primitive list, keeping the smallest positive `t`, with every object
    /// where its velocity puts it at the query's time. Ties keep the lower index, so the
    /// winner is deterministic; lamp spheres count only when the query sees lamps.
    ///
    /// [`SceneIndex::closest`](crate::trace::accel::SceneIndex::closest) answers the same, faster;
    /// this loop is the reference it is tested against.
    pub fn closest(&self, q: &Query<'_>) -> Option<(f64, HitId)> {
        let Query { ray, t_max, see_lamps, time } = *q;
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

    /// How much of a lamp's light passes along the query's shadow ray up to its `t_max`:
    /// zero when an opaque surface (or the floor) blocks it; otherwise the product of the
    /// colours of the transparent objects it crosses, each counted once, in object order
    /// (the thesis's light through transparent objects). With `refraction` false the
    /// scene has no glass, and the first blocker ends the search. Lamp spheres never
    /// block. The plain loop, as [`Scene::closest`]; the index answers the same faster.
    pub fn transmittance(&self, q: &Query<'_>, refraction: bool) -> Rgb {
        let Query { ray, t_max, time, .. } = *q;
        if !ray.is_valid() {
            return Rgb::ZERO;
        }
        if self.floor.as_ref().and_then(|f| f.intersect(ray, t_max)).is_some() {
            return Rgb::ZERO;
        }
        let mut through = Rgb::ONE;
        for o in &self.objects {
            let moved = o.ray_at(ray, time);
            if crate::trace::accel::object_blocks(o, &self.meshes, &Prepared::new(&moved), t_max) {
                if refraction && o.material.surface.is_transparent() {
                    through *= o.material.colour;
                } else {
                    return Rgb::ZERO;
                }
            }
        }
        through
    }

    /// True when some object moves during the shutter interval (motion blur).
    pub(crate) fn has_motion(&self) -> bool {
        self.objects.iter().any(|o| o.velocity != DVec3::ZERO)
    }

    /// The rest of every closest-hit search: the floor, the lamp spheres and the
    /// surfaces of [`Scene::lights`] (when `see_lamps`), tested after the objects against the nearest hit so far (`best` at
    /// distance `t_best`, or `t_max` when none).
    pub(crate) fn floor_and_lamps(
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

    /// The hit id of a BVH key: object index in the high half, triangle in the low half.
    pub(crate) fn hit_id(&self, key: u64) -> HitId {
        let n = (key >> 32) as u32;
        match self.objects.get(n as usize).map(|o| &o.shape) {
            Some(Primitive::Mesh(_)) => HitId::Triangle { object: n, triangle: key as u32 },
            _ => HitId::Object(n),
        }
    }

    /// For Gouraud shading of a mesh hit: the three vertices as surface points (vertex
    /// position and normal) with their barycentric weights; `None` for hits that are not
    /// on a triangle. The tracer asks only when its shading is [`Shading::Gouraud`].
    pub(crate) fn gouraud_corners<'s>(
        &'s self,
        ray: &Ray,
        hit: &SurfaceHit<'s>,
    ) -> Option<[(SurfaceHit<'s>, f64); 3]> {
        let HitId::Triangle { object, triangle } = hit.id else { return None };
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

    /// Everything an illumination model needs about the hit `(t, id)` of `ray`, with a
    /// mesh's vertex normals interpolated ([`Shading::Phong`], the default).
    pub fn surface_hit(&self, ray: &Ray, t: f64, id: HitId) -> SurfaceHit<'_> {
        self.surface_hit_at(ray, t, id, 0.0, Shading::Phong)
    }

    /// [`Scene::surface_hit`] for a hit found by [`Scene::closest`] with a query at `time`,
    /// a mesh's normal chosen by `shading` (a render setting: the scene is the same
    /// whichever way its meshes are shaded).
    pub fn surface_hit_at(
        &self,
        ray: &Ray,
        t: f64,
        id: HitId,
        time: f64,
        shading: Shading,
    ) -> SurfaceHit<'_> {
        let p = ray.at(t);
        let plain = &Params::NONE;
        let (sp, colour, surface, params) = match id {
            HitId::Object(n) => {
                let o = &self.objects[n as usize];
                let shift = if time == 0.0 { DVec3::ZERO } else { o.velocity * time };
                let mut sp = o.shape.shape().surface_at(p - shift);
                let colour = o.material.colour_at(o.shape.texture_point(sp.point));
                sp.point += shift;
                (sp, colour, o.material.surface, &o.material.params)
            }
            HitId::Floor => match &self.floor {
                Some(f) => (f.surface_at(p, ray.origin), f.colour_at(p), Surface::Diffuse, plain),
                None => (
                    SurfacePoint { point: p, normal: -ray.dir, err: 0.0 },
                    Rgb::ZERO,
                    Surface::Diffuse,
                    plain,
                ),
            },
            HitId::Lamp(n) => {
                let l = &self.lamps[n as usize];
                let s = Sphere { centre: l.position, radius: l.radius };
                (s.surface_at(p), l.glow(), Surface::Diffuse, plain)
            }
            HitId::Light(n) => {
                let normal = self.lights[n as usize].emitter().normal(p);
                let err = crate::ray::point_error(p, 0.0);
                (SurfacePoint { point: p, normal, err }, Rgb::ZERO, Surface::Diffuse, plain)
            }
            HitId::Triangle { object, triangle } => {
                let o = &self.objects[object as usize];
                let sp = self.triangle_point(ray, &o.shape, triangle, p, shading);
                let shift = if time == 0.0 { DVec3::ZERO } else { o.velocity * time };
                (sp, o.material.colour_at(sp.point - shift), o.material.surface, &o.material.params)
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
            params,
        }
    }

    /// The surface point of triangle `triangle` of mesh object `shape` hit by `ray`
    /// near `p`: barycentric point with its error bound, and the normal chosen by
    /// `shading` (the geometric one when flat, else the interpolated vertex normals).
    fn triangle_point(
        &self,
        ray: &Ray,
        shape: &Primitive,
        triangle: u32,
        p: DVec3,
        shading: Shading,
    ) -> SurfacePoint {
        let fallback =
            SurfacePoint { point: p, normal: -ray.dir, err: crate::ray::point_error(p, 0.0) };
        let Primitive::Mesh(m) = *shape else { return fallback };
        let Some(mesh) = self.meshes.get(m as usize) else { return fallback };
        let [a, b, c] = mesh.corners(triangle);
        let w = mesh.hit_triangle(ray, triangle).map_or([1.0 / 3.0; 3], |h| h.b);
        let (point, err) = crate::primitives::triangle::point_at(w, a, b, c);
        let Some(ng) = crate::primitives::triangle::geometric_normal(a, b, c) else {
            return fallback;
        };
        if shading == Shading::Flat {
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
    use crate::primitives::quadric::{Cylinder, Ellipsoid};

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
