//! What a mesh file (OBJ or glTF) brings into a scene, before it is placed: triangle
//! parts with materials, and any cameras and lights the file has. [`frame`] places it
//! for `rta render model.obj|.gltf|.glb`; the TOML format places it with an object's
//! transform.
//!
//! **Automatic framing** (`rta render model.obj`, `.gltf`, `.glb`):
//!
//! 1. The file's up axis is turned to the thesis's z-up world: y-up files (glTF by
//!    definition, OBJ by convention) are rotated +90° about x (`y → z`, `z → −y`).
//! 2. The model is scaled uniformly so that its largest side is [`FRAME_SIZE`] units
//!    (the floor's squares are 1 unit), centred over the origin and set on the floor
//!    (its lowest point at z = 0).
//! 3. If the file has a camera, the first one is used (moved with the model):
//!    perspective, or orthographic (its view height scaled with the model); otherwise a thesis camera (focal distance 1.2) looks at the model's centre
//!    from the front (−y), 20° above, far enough that its bounding sphere fits the
//!    image height with a 15 % margin.
//! 4. If the file has lights (glTF `KHR_lights_punctual`), they are used; otherwise two
//!    lamps light it: a key lamp above front-right and a weaker fill lamp at the left,
//!    with intensities that scale with the square of their distance.
//! 5. The thesis floor (light grey / dark blue-grey squares), ambient light 0.3 and the
//!    thesis sky (horizon 0.85 0.88 0.95, zenith 0.25 0.45 0.85) complete the scene.

use glam::{DMat3, DMat4, DVec3};
use rta1::camera::Camera;
use rta1::primitives::floor::Floor;
use rta1::primitives::mesh::Mesh;
use rta1::primitives::Primitive;
use rta1::scene::material::Material;
use rta1::scene::{Lamp, Object, Scene, Sky};
use std::sync::Arc;

/// The largest side of an automatically framed model, in floor squares.
pub const FRAME_SIZE: f64 = 4.0;

/// One triangle part of a file with one material.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Part {
    /// Name in the file (object, node or mesh name), for messages.
    pub name: String,
    /// Vertex positions.
    pub positions: Vec<DVec3>,
    /// Triangles (counter-clockwise outside).
    pub triangles: Vec<[u32; 3]>,
    /// Vertex normals, when the file has them.
    pub normals: Option<Vec<DVec3>>,
    /// Its material.
    pub material: Material,
}

/// A camera from the file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FileCamera {
    /// Position (an orthographic camera's: on its near plane).
    pub eye: DVec3,
    /// Viewing direction.
    pub dir: DVec3,
    /// How it projects.
    pub lens: FileLens,
}

/// A file camera's projection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FileLens {
    /// Perspective, with this vertical field of view in radians.
    Perspective {
        /// Vertical field of view, radians.
        yfov: f64,
    },
    /// Orthographic, with a view this many units tall (glTF's `2·ymag`).
    Orthographic {
        /// The view's height.
        height: f64,
    },
}

/// Everything a mesh file holds.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Imported {
    /// The triangle parts.
    pub parts: Vec<Part>,
    /// Perspective cameras.
    pub cameras: Vec<FileCamera>,
    /// Lights, as thesis lamps.
    pub lamps: Vec<Lamp>,
    /// Lights that are not lamps (glTF spot lights).
    pub lights: Vec<rta1::scene::lights::Light>,
}

/// The rotation that turns a y-up file into the z-up world (+90° about x).
pub fn y_up_to_z_up() -> DMat4 {
    DMat4::from_rotation_x(std::f64::consts::FRAC_PI_2)
}

/// Where a mesh file's points go in the scene: `translate · rotate · scale · up`, the
/// rotation in degrees about z, then y, then x (Euler Z·Y·X), `up` the y-up → z-up turn
/// for a y-up file. The TOML format's object transform and [`frame`]'s are this one
/// matrix, so a framed file written as a TOML reference reads back to the same bits.
pub fn placement(translate: DVec3, rotate: DVec3, scale: DVec3, y_up: bool) -> DMat4 {
    let r = rotate;
    let rot = DMat4::from_euler(
        glam::EulerRot::ZYX,
        r.z.to_radians(),
        r.y.to_radians(),
        r.x.to_radians(),
    );
    let up = if y_up { y_up_to_z_up() } else { DMat4::IDENTITY };
    DMat4::from_translation(translate) * rot * DMat4::from_scale(scale) * up
}

impl Imported {
    /// Applies the affine transform `m` to every part, camera and lamp (normals by the
    /// inverse transpose; a mirroring transform keeps faces counter-clockwise outside).
    pub fn transform(&mut self, m: &DMat4) {
        let normal_m = DMat3::from_mat4(*m).inverse().transpose();
        let flip = DMat3::from_mat4(*m).determinant() < 0.0;
        for p in &mut self.parts {
            for v in &mut p.positions {
                *v = m.transform_point3(*v);
            }
            if let Some(ns) = &mut p.normals {
                for n in ns.iter_mut() {
                    *n = (normal_m * *n).normalize_or_zero();
                }
            }
            if flip {
                for t in &mut p.triangles {
                    t.swap(1, 2);
                }
            }
        }
        let scale = DMat3::from_mat4(*m).determinant().abs().cbrt();
        for c in &mut self.cameras {
            c.eye = m.transform_point3(c.eye);
            c.dir = m.transform_vector3(c.dir);
            if let FileLens::Orthographic { height } = &mut c.lens {
                *height *= scale;
            }
        }
        for l in &mut self.lamps {
            l.position = m.transform_point3(l.position);
            l.radius *= scale;
        }
        for l in &mut self.lights {
            if let rta1::scene::lights::Light::Spot(s) = l {
                s.position = m.transform_point3(s.position);
                s.axis = m.transform_vector3(s.axis).normalize_or(s.axis);
            }
        }
    }

    /// The box of all vertices, or `None` when there are none.
    pub fn bounds(&self) -> Option<(DVec3, DVec3)> {
        let mut it = self.parts.iter().flat_map(|p| {
            p.triangles.iter().flat_map(|t| t.iter().map(|&i| p.positions[i as usize]))
        });
        let first = it.next()?;
        Some(it.fold((first, first), |(lo, hi), p| (lo.min(p), hi.max(p))))
    }

    /// Adds the parts to `scene` as mesh objects; returns how many objects were added.
    pub fn add_to(self, scene: &mut Scene) -> usize {
        let mut added = 0;
        for p in self.parts {
            let mesh = Mesh::new(p.positions, p.triangles, p.normals);
            if mesh.triangles().is_empty() {
                continue;
            }
            scene.meshes.push(Arc::new(mesh));
            let id = (scene.meshes.len() - 1) as u32;
            scene.objects.push(Object {
                shape: Primitive::Mesh(id),
                material: p.material,
                ..Object::default()
            });
            added += 1;
        }
        added
    }
}

/// The translation and uniform scale [`frame`] gives a mesh file (after turning it
/// z-up when `y_up`): [`placement`]`(translate, 0, scale, y_up)` places it.
pub fn frame_placement(imported: &Imported, y_up: bool) -> (DVec3, f64) {
    let up = if y_up { y_up_to_z_up() } else { DMat4::IDENTITY };
    let mut it = imported.parts.iter().flat_map(|p| {
        p.triangles
            .iter()
            .flat_map(|t| t.iter().map(|&i| up.transform_point3(p.positions[i as usize])))
    });
    let (lo, hi) = match it.next() {
        Some(first) => it.fold((first, first), |(lo, hi), p| (lo.min(p), hi.max(p))),
        None => (DVec3::ZERO, DVec3::ONE),
    };
    let size = (hi - lo).max_element();
    let s = if size > 0.0 && size.is_finite() { FRAME_SIZE / size } else { 1.0 };
    let centre = 0.5 * (lo + hi);
    (-s * DVec3::new(centre.x, centre.y, lo.z), s)
}

/// The scene that shows a mesh file on its own (see the module docs for the rules).
pub fn frame(mut imported: Imported, y_up: bool) -> Scene {
    let (t, s) = frame_placement(&imported, y_up);
    // One transform, the one a TOML reference to the file applies.
    imported.transform(&placement(t, DVec3::ZERO, DVec3::splat(s), y_up));
    let (lo, hi) = imported.bounds().unwrap_or((DVec3::ZERO, DVec3::ONE));
    let target = 0.5 * (lo + hi);
    let radius = (0.5 * (hi - lo).length()).max(1e-9);
    let focal: f64 = 1.2;
    let usable = |c: &&FileCamera| {
        c.dir != DVec3::ZERO
            && match c.lens {
                FileLens::Perspective { yfov } => yfov > 0.0 && yfov < std::f64::consts::PI,
                FileLens::Orthographic { height } => height > 0.0 && height.is_finite(),
            }
    };
    let camera = match imported.cameras.first().filter(usable) {
        Some(&FileCamera { eye, dir, lens: FileLens::Perspective { yfov } }) => {
            Camera::thesis(eye, dir, 0.5 / (0.5 * yfov).tan())
        }
        Some(&FileCamera { eye, dir, lens: FileLens::Orthographic { height } }) => Camera {
            projection: rta1::camera::Projection::Orthographic { height },
            ..Camera::thesis(eye, dir, 1.0)
        },
        _ => {
            let half = (0.5 / focal).atan();
            let dist = 1.15 * radius / half.sin();
            let e = 20f64.to_radians();
            let eye = target + dist * DVec3::new(0.0, -e.cos(), e.sin());
            Camera::thesis(eye, target - eye, focal)
        }
    };
    let mut lamps = std::mem::take(&mut imported.lamps);
    let lights = std::mem::take(&mut imported.lights);
    if lamps.is_empty() && lights.is_empty() {
        let key = target + 3.0 * radius * DVec3::new(1.2, -1.5, 2.0);
        let fill = target + 3.0 * radius * DVec3::new(-2.0, -1.0, 1.0);
        let i = |p: DVec3, k: f64| DVec3::splat(k * (p - target).length_squared());
        lamps.push(Lamp { position: key, colour: i(key, 1.0), ..Lamp::default() });
        lamps.push(Lamp {
            position: fill,
            colour: i(fill, 0.35) * DVec3::new(0.9, 0.9, 1.0),
            ..Lamp::default()
        });
    }
    let mut scene = Scene {
        camera,
        lamps,
        lights,
        floor: Some(Floor {
            colour1: DVec3::new(0.9, 0.9, 0.88),
            colour2: DVec3::new(0.15, 0.15, 0.2),
        }),
        ambient: DVec3::splat(0.3),
        sky: Sky { horizon: DVec3::new(0.85, 0.88, 0.95), zenith: DVec3::new(0.25, 0.45, 0.85) },
        ..Scene::default()
    };
    imported.add_to(&mut scene);
    scene
}
