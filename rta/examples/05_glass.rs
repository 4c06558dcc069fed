//! Walkthrough, program 5: glass — the thesis's own extension of its model (§4.4):
//! a refractive index per primitive, the transmitted ray
//! `T = η I + (η cos θi − √(1 + η²(cos² θi − 1))) N`, the mirror direction under total
//! internal reflection, and shadow rays that let light through transparent objects.
//!
//! `cargo run --release --example 05_glass -- [OUT.png] [WIDTH HEIGHT]`

use glam::DVec3;
use rta::render::{render, Report, Settings};
use rta1::camera::Camera;
use rta1::floor::Floor;
use rta1::illum::thesis::Thesis;
use rta1::material::{Material, Surface};
use rta1::quadric::Sphere;
use rta1::scene::{Lamp, Object, Primitive, Scene, Sky};
use rta2::image::{Encoding, ImageSink};
use rta2::store::{save, Format};
use std::path::Path;

/// The scene database: a glass sphere (type 4, index 1.5) in front of a red diffuse
/// sphere, on the checkerboard. Through the glass the floor is seen upside down.
pub fn scene() -> Scene {
    Scene {
        camera: Camera::thesis(DVec3::new(0.0, -9.0, 2.5), DVec3::new(0.0, 1.0, -0.15), 1.3),
        objects: vec![
            Object {
                shape: Primitive::Sphere(Sphere { centre: DVec3::new(-0.6, 0.0, 1.2), radius: 1.2 }),
                material: Material { colour: DVec3::new(0.95, 0.97, 1.0), surface: Surface::Transparent { ior: 1.5 }, ..Material::default() },
                ..Object::default()
            },
            Object {
                shape: Primitive::Sphere(Sphere { centre: DVec3::new(1.8, 3.0, 1.5), radius: 1.5 }),
                material: Material { colour: DVec3::new(0.85, 0.25, 0.2), surface: Surface::Diffuse, ..Material::default() },
                ..Object::default()
            },
        ],
        lamps: vec![Lamp { position: DVec3::new(4.0, -6.0, 9.0), colour: DVec3::splat(130.0), radius: 0.0, ..Lamp::default() }],
        ambient: DVec3::splat(0.3),
        sky: Sky { horizon: DVec3::new(0.85, 0.88, 0.95), zenith: DVec3::new(0.25, 0.45, 0.85) },
        floor: Some(Floor { colour1: DVec3::new(0.9, 0.9, 0.88), colour2: DVec3::new(0.15, 0.15, 0.2) }),
        ..Scene::default()
    }
}

/// Renders [`scene`] at `width × height` into memory, and to `out` when given.
pub fn run(out: Option<&Path>, width: u32, height: u32) -> Result<(ImageSink, Report), rta::Error> {
    let settings = Settings { width, height, threads: Some(2), max_depth: 8, ..Settings::default() };
    let mut image = ImageSink::new();
    let report = render(&scene(), &Thesis::default(), &settings, &mut image)?;
    if let Some(path) = out {
        save(&image, path, Format::Png, Encoding::Srgb).map_err(|e| rta::Error::Runtime(format!("{}: {e}", path.display())))?;
    }
    Ok((image, report))
}

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let out = args.iter().find(|a| a.parse::<u32>().is_err()).map_or("05_glass.png", |s| s.as_str());
    let n: Vec<u32> = args.iter().filter_map(|a| a.parse().ok()).collect();
    let (w, h) = if let [w, h, ..] = n[..] { (w.max(1), h.max(1)) } else { (480, 360) };
    match run(Some(Path::new(out)), w, h) {
        Ok((_, report)) => {
            println!("wrote {out} ({w}×{h}): {} camera rays, {} refracted rays, {} reflection rays", report.counts.camera, report.counts.refraction, report.counts.reflection);
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("05_glass: {e}");
            std::process::ExitCode::from(e.exit_code())
        }
    }
}
