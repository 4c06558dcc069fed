//! Walkthrough, program 2: the first sphere — a scene database built in code, one ray
//! per pixel, the thesis's diffuse illumination (thesis §4.3.4–4.3.6, §4.3.9).
//!
//! `cargo run --release --example 02_first_sphere -- [OUT.png] [WIDTH HEIGHT]`

use glam::DVec3;
use rta::render::{Report, Settings};
use rta::walkthrough::{example_main, render_to_png};
use rta1::camera::Camera;
use rta1::illum::thesis::Thesis;
use rta1::primitives::quadric::Sphere;
use rta1::primitives::Primitive;
use rta1::scene::material::{Material, Surface};
use rta1::scene::{Lamp, Object, Scene, Sky};
use rta2::image::ImageSink;
use std::path::Path;

/// The scene database: one red diffuse sphere, one lamp, the sky, no floor.
pub fn scene() -> Scene {
    Scene {
        camera: Camera::thesis(DVec3::new(0.0, -6.0, 1.0), DVec3::Y, 1.5),
        objects: vec![Object {
            shape: Primitive::Sphere(Sphere { centre: DVec3::new(0.0, 0.0, 1.0), radius: 1.0 }),
            material: Material {
                colour: DVec3::new(0.9, 0.2, 0.15),
                surface: Surface::Diffuse,
                ..Material::default()
            },
            ..Object::default()
        }],
        lamps: vec![Lamp {
            position: DVec3::new(4.0, -5.0, 6.0),
            colour: DVec3::splat(80.0),
            radius: 0.0,
            ..Lamp::default()
        }],
        ambient: DVec3::splat(0.2),
        sky: Sky { horizon: DVec3::new(0.85, 0.88, 0.95), zenith: DVec3::new(0.25, 0.45, 0.85) },
        ..Scene::default()
    }
}

/// Renders [`scene`] at `width × height` into memory, and to `out` when given.
pub fn run(out: Option<&Path>, width: u32, height: u32) -> Result<(ImageSink, Report), rta::Error> {
    let settings = Settings { width, height, threads: Some(2), ..Settings::default() };
    render_to_png(&scene(), &Thesis::default(), &settings, out)
}

fn main() -> std::process::ExitCode {
    example_main("02_first_sphere", run, |r| {
        format!("{} camera rays, {} shadow rays", r.counts.camera, r.counts.shadow)
    })
}
