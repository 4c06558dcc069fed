//! Walkthrough, program 4: the mirror — the specular component is a new ray in the
//! direction `R = I − 2(N·I)N`, traced recursively (thesis §4.3.7), so the tracer needs
//! a depth limit.
//!
//! `cargo run --release --example 04_mirror -- [OUT.png] [WIDTH HEIGHT]`

use glam::DVec3;
use rta::render::{Report, Settings};
use rta::walkthrough::{example_main, render_to_png};
use rta1::camera::Camera;
use rta1::illum::thesis::Thesis;
use rta1::primitives::floor::Floor;
use rta1::primitives::quadric::Sphere;
use rta1::primitives::Primitive;
use rta1::scene::material::{Material, Surface};
use rta1::scene::{Lamp, Object, Scene, Sky};
use rta2::image::ImageSink;
use std::path::Path;

/// The scene database: a mirror sphere (type 1) between a red diffuse sphere and a
/// mixed one (type 3: 30 % mirror, 70 % diffuse), on the checkerboard.
pub fn scene() -> Scene {
    Scene {
        camera: Camera::thesis(DVec3::new(0.0, -9.0, 3.0), DVec3::new(0.0, 1.0, -0.25), 1.3),
        objects: vec![
            Object {
                shape: Primitive::Sphere(Sphere { centre: DVec3::new(0.0, 1.0, 1.3), radius: 1.3 }),
                material: Material {
                    colour: DVec3::new(0.9, 0.9, 0.9),
                    surface: Surface::Mirror,
                    ..Material::default()
                },
                ..Object::default()
            },
            Object {
                shape: Primitive::Sphere(Sphere {
                    centre: DVec3::new(-2.6, -0.8, 0.8),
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
                    centre: DVec3::new(2.5, -0.6, 0.7),
                    radius: 0.7,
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
            position: DVec3::new(5.0, -6.0, 9.0),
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
        ..Scene::default()
    }
}

/// Renders [`scene`] at `width × height` into memory, and to `out` when given.
pub fn run(out: Option<&Path>, width: u32, height: u32) -> Result<(ImageSink, Report), rta::Error> {
    let settings =
        Settings { width, height, threads: Some(2), max_depth: 5, ..Settings::default() };
    render_to_png(&scene(), &Thesis::default(), &settings, out)
}

fn main() -> std::process::ExitCode {
    example_main("04_mirror", run, |r| {
        format!(
            "{} camera rays, {} reflection rays, {} stopped at the depth limit",
            r.counts.camera, r.counts.reflection, r.counts.depth_limited
        )
    })
}
