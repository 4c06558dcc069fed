//! Walkthrough, program 4: the mirror — the specular component is a new ray in the
//! direction `R = I − 2(N·I)N`, traced recursively (thesis §4.3.7), so the tracer needs
//! a depth limit: between two mirrors that face each other a ray would bounce for ever.
//!
//! `cargo run --release --example 04_mirror -- [OUT.png] [WIDTH HEIGHT] [DEPTH]`
//!
//! Writes `target/book/04_mirror.png` unless told otherwise; a third number sets the
//! depth limit (default 5). Where a ray is stopped by the limit it returns black, so the
//! corridor of reflections between the two mirror walls ends in black, further away as
//! the limit grows.

use glam::DVec3;
use rta::render::{Report, Settings};
use rta::walkthrough::{example_main, render_to_png};
use rta1::camera::Camera;
use rta1::illum::thesis::Thesis;
use rta1::primitives::floor::Floor;
use rta1::primitives::mesh::Mesh;
use rta1::primitives::quadric::Sphere;
use rta1::primitives::Primitive;
use rta1::scene::material::{Material, Surface};
use rta1::scene::{Lamp, Object, Scene, Sky};
use rta2::image::ImageSink;
use std::path::Path;
use std::sync::Arc;

/// The two flat mirrors face each other: rectangles 7 wide and 3.6 high across the
/// view, one behind the spheres (y = 4.5) and one behind the observer (y = −14), so
/// that the one in view shows the scene between them again and again, like a barber's
/// two mirrors.
pub const WALLS: [f64; 2] = [4.5, -14.0];

/// A flat mirror: the rectangle |x| ≤ 3.5, 0 ≤ z ≤ 3.6 in the plane y = `y`, as a
/// mesh of two triangles.
fn mirror_wall(y: f64) -> Mesh {
    let corners = [(-3.5, 0.0), (3.5, 0.0), (3.5, 3.6), (-3.5, 3.6)];
    let positions = corners.iter().map(|&(x, z)| DVec3::new(x, y, z)).collect();
    Mesh::new(positions, vec![[0, 1, 2], [0, 2, 3]], None)
}

/// The centre of the mirror sphere between them.
pub const MIRROR_CENTRE: DVec3 = DVec3::new(1.9, 0.5, 0.9);
/// The radius of the mirror sphere.
pub const MIRROR_RADIUS: f64 = 0.9;

/// The scene database: two mirror walls (type 1) facing each other
/// across a mirror sphere, a red diffuse sphere and a mixed one (type 3: 30 % mirror,
/// 70 % diffuse), on the checkerboard.
pub fn scene() -> Scene {
    let mirror = Material {
        colour: DVec3::new(0.9, 0.9, 0.9),
        surface: Surface::Mirror,
        ..Material::default()
    };
    let wall = |n: u32| Object { shape: Primitive::Mesh(n), material: mirror, ..Object::default() };
    Scene {
        camera: Camera::thesis(DVec3::new(0.0, -9.0, 1.8), DVec3::new(0.0, 1.0, -0.06), 1.3),
        objects: vec![
            Object {
                shape: Primitive::Sphere(Sphere { centre: MIRROR_CENTRE, radius: MIRROR_RADIUS }),
                material: mirror,
                ..Object::default()
            },
            wall(0),
            wall(1),
            Object {
                shape: Primitive::Sphere(Sphere {
                    centre: DVec3::new(-2.0, -0.5, 0.8),
                    radius: 0.8,
                }),
                material: Material {
                    colour: DVec3::new(0.9, 0.2, 0.15),
                    surface: Surface::Diffuse,
                    ..Material::default()
                },
                ..Object::default()
            },
            Object {
                shape: Primitive::Sphere(Sphere {
                    centre: DVec3::new(-0.6, -2.5, 0.6),
                    radius: 0.6,
                }),
                material: Material {
                    colour: DVec3::new(0.3, 0.8, 0.4),
                    surface: Surface::Mixed { ks: 0.3, kd: 0.7 },
                    ..Material::default()
                },
                ..Object::default()
            },
        ],
        lamps: vec![Lamp {
            position: DVec3::new(2.0, -6.0, 9.0),
            colour: DVec3::splat(130.0),
            radius: 0.0,
            ..Lamp::default()
        }],
        ambient: DVec3::splat(0.3),
        sky: Sky { horizon: DVec3::new(0.85, 0.88, 0.95), zenith: DVec3::new(0.25, 0.45, 0.85) },
        floor: Some(Floor {
            colour1: DVec3::new(0.9, 0.9, 0.88),
            colour2: DVec3::new(0.15, 0.15, 0.2),
        }),
        meshes: WALLS.iter().map(|&y| Arc::new(mirror_wall(y))).collect(),
        ..Scene::default()
    }
}

/// Renders [`scene`] at `width × height` with depth limit 5 into memory, and to `out`
/// when given.
pub fn run(out: Option<&Path>, width: u32, height: u32) -> Result<(ImageSink, Report), rta::Error> {
    run_to_depth(out, width, height, 5)
}

/// Renders [`scene`] with the depth limit `max_depth`.
pub fn run_to_depth(
    out: Option<&Path>,
    width: u32,
    height: u32,
    max_depth: u32,
) -> Result<(ImageSink, Report), rta::Error> {
    let settings = Settings { width, height, threads: Some(2), max_depth, ..Settings::default() };
    render_to_png(&scene(), &Thesis::default(), &settings, out)
}

fn main() -> std::process::ExitCode {
    let depth = std::env::args().skip(1).filter_map(|a| a.parse::<u32>().ok()).nth(2);
    let run = |out: Option<&Path>, w, h| run_to_depth(out, w, h, depth.unwrap_or(5));
    example_main("04_mirror", run, |r| {
        format!(
            "{} camera rays, {} reflection rays, {} stopped at the depth limit",
            r.counts.camera, r.counts.reflection, r.counts.depth_limited
        )
    })
}
