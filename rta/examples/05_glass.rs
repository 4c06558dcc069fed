//! Walkthrough, program 5: glass — the thesis's own extension of its model (§4.4):
//! a refractive index per primitive, the transmitted ray
//! `T = η I + (η cos θi − √(1 + η²(cos² θi − 1))) N`, the mirror direction under total
//! internal reflection, and shadow rays that let light through transparent objects.
//!
//! `cargo run --release --example 05_glass -- [OUT.png] [WIDTH HEIGHT]`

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

/// The scene database: a glass sphere (type 4, index 1.5) in front of a red diffuse
/// sphere, on the checkerboard. Through the glass the floor is seen upside down.
pub fn scene() -> Scene {
    Scene {
        camera: Camera::thesis(DVec3::new(0.0, -9.0, 2.5), DVec3::new(0.0, 1.0, -0.15), 1.3),
        objects: vec![
            Object {
                shape: Primitive::Sphere(Sphere {
                    centre: DVec3::new(-0.6, 0.0, 1.2),
                    radius: 1.2,
                }),
                material: Material {
                    colour: DVec3::new(0.95, 0.97, 1.0),
                    surface: Surface::Transparent { ior: 1.5 },
                    ..Material::default()
                },
                ..Object::default()
            },
            Object {
                shape: Primitive::Sphere(Sphere { centre: DVec3::new(1.8, 3.0, 1.5), radius: 1.5 }),
                material: Material {
                    colour: DVec3::new(0.85, 0.25, 0.2),
                    surface: Surface::Diffuse,
                    ..Material::default()
                },
                ..Object::default()
            },
        ],
        lamps: vec![Lamp {
            position: DVec3::new(4.0, -6.0, 9.0),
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
        Settings { width, height, threads: Some(2), max_depth: 8, ..Settings::default() };
    render_to_png(&scene(), &Thesis::default(), &settings, out)
}

fn main() -> std::process::ExitCode {
    example_main("05_glass", run, |r| {
        format!(
            "{} camera rays, {} refracted rays, {} reflection rays",
            r.counts.camera, r.counts.refraction, r.counts.reflection
        )
    })
}
