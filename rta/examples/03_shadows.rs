//! Walkthrough, program 3: shadows — the floor of the thesis, and the shadow function
//! `S_n`: a ray from the hit point to each lamp, blocked or not (thesis §4.3.9, §4.4).
//!
//! `cargo run --release --example 03_shadows -- [OUT.png] [WIDTH HEIGHT]`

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

/// The scene database: a diffuse sphere and a sphere with highlights (type 2) standing
/// on the checkerboard floor, lit from the right by one lamp low in the sky, so the shadows are long and fall
/// to the left, in view.
pub fn scene() -> Scene {
    Scene {
        camera: Camera::thesis(DVec3::new(0.0, -9.0, 3.0), DVec3::new(0.0, 1.0, -0.25), 1.3),
        objects: vec![
            Object {
                shape: Primitive::Sphere(Sphere {
                    centre: DVec3::new(-1.3, 0.0, 1.0),
                    radius: 1.0,
                }),
                material: Material {
                    colour: DVec3::new(0.9, 0.2, 0.15),
                    surface: Surface::Diffuse,
                    ..Material::default()
                },
                ..Object::default()
            },
            Object {
                shape: Primitive::Sphere(Sphere { centre: DVec3::new(1.4, 1.0, 0.8), radius: 0.8 }),
                material: Material {
                    colour: DVec3::new(0.2, 0.35, 0.9),
                    surface: Surface::Highlight,
                    ..Material::default()
                },
                ..Object::default()
            },
        ],
        lamps: vec![Lamp {
            position: DVec3::new(6.0, -2.0, 5.0),
            colour: DVec3::splat(90.0),
            radius: 0.0,
            ..Lamp::default()
        }],
        ambient: DVec3::splat(0.15),
        sky: Sky { horizon: DVec3::new(0.85, 0.88, 0.95), zenith: DVec3::new(0.25, 0.45, 0.85) },
        // A pale checkerboard, so the shadows are not lost among dark squares.
        floor: Some(Floor {
            colour1: DVec3::new(0.9, 0.9, 0.88),
            colour2: DVec3::new(0.6, 0.65, 0.75),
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
    example_main("03_shadows", run, |r| {
        format!("{} camera rays, {} shadow rays", r.counts.camera, r.counts.shadow)
    })
}
