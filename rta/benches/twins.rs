//! The scenes of the Mitsuba 3 cross-check (`vs_mitsuba.py`), built in code so that
//! they can carry what the `.rta` format cannot (roughness), and rta's side of it:
//!
//! ```text
//! cargo bench -p rta --bench twins -- export DIR W H         twin XML + side files per scene
//! cargo bench -p rta --bench twins -- render DIR NAME SPP SEED W H   one pathtrace render →
//!                                                       DIR/NAME/rta_SPP_SEED.exr; prints seconds
//!                                                       (and the rays by kind on stderr)
//! ```
//!
//! Scenes: `glass` (a glass sphere, index 1.5), `rough` (two rough conductors, GGX
//! α = 0.15 and 0.35), `ellipsoid` (ellipsoids, which the twin gives Mitsuba as
//! triangle meshes, and a cylinder), `mesh` (the Stanford bunny of `tests/data/bunny.obj`,
//! 3674 triangles, smooth-shaded diffuse clay, read by rta's OBJ loader and written to
//! Mitsuba as a PLY, beside a rough-conductor sphere), `capped` (finite cylinders with caps,
//! diffuse and rough conductor, before a diffuse back wall: an infinite plane, which the
//! twin gives Mitsuba as a large rectangle). Every scene has a checker floor, one spherical
//! lamp out of view and a uniform sky; the camera looks down so that the horizon (where
//! Mitsuba's finite floor would end) is out of view.

use glam::DVec3;
use rta::export::mitsuba;
use rta::render::{render, Settings};
use rta1::camera::Camera;
use rta1::illum::microfacet::Distribution;
use rta1::primitives::capped::CappedCylinder;
use rta1::primitives::floor::Floor;
use rta1::primitives::plane::Plane;
use rta1::primitives::quadric::{Cylinder, Ellipsoid, Sphere};
use rta1::primitives::Primitive;
use rta1::scene::material::{Material, Params, Surface};
use rta1::scene::{Lamp, Object, Scene, Sky};
use rta2::image::{Encoding, ImageSink};
use std::path::Path;

fn object(shape: Primitive, colour: DVec3, surface: Surface, roughness: f64) -> Object {
    Object {
        shape,
        material: Material {
            colour,
            surface,
            params: Params {
                roughness: (roughness > 0.0).then_some(roughness),
                ..Params::default()
            },
            texture: None,
        },
        ..Object::default()
    }
}

/// An object with explicit material parameters.
fn with(shape: Primitive, colour: DVec3, surface: Surface, params: Params) -> Object {
    Object {
        shape,
        material: Material { colour, surface, params, texture: None },
        ..Object::default()
    }
}

/// Roughness `alpha` of `distribution` (GGX when `None`).
fn rough(alpha: f64, distribution: Option<Distribution>) -> Params {
    Params { roughness: Some(alpha), distribution, ..Params::default() }
}

/// A sphere of radius 1 before the camera in a uniform furnace of radiance 1, nothing
/// else: the whole sphere in view (silhouette included) when `whole`, else filling the
/// image (so that the image mean is the sphere's).
fn furnace(material: Object, whole: bool) -> Scene {
    let (eye, focal) = if whole { (-4.0, 1.0) } else { (-2.2, 1.6) };
    Scene {
        camera: Camera::thesis(DVec3::new(0.0, eye, 0.0), DVec3::Y, focal),
        objects: vec![Object { shape: sphere([0.0, 0.0, 0.0], 1.0), ..material }],
        sky: Sky { horizon: DVec3::ONE, zenith: DVec3::ONE },
        ..Scene::default()
    }
}

fn lamp(position: [f64; 3], colour: [f64; 3], radius: f64) -> Lamp {
    Lamp { position: DVec3::from_array(position), colour: DVec3::from_array(colour), radius }
}

/// The scenes of the second round of the cross-check: rough glass (furnace and on the
/// floor), white furnaces of rough glass and a rough conductor of F = 1, Beckmann and
/// complex-index conductors, absorbing glass, two lamps (one shadowing the other's
/// light), a lamp in view.
fn more_scenes() -> Vec<(&'static str, Scene)> {
    let glass = |alpha: f64| {
        with(
            sphere([0.0; 3], 1.0),
            DVec3::ONE,
            Surface::Transparent { ior: 1.5 },
            rough(alpha, None),
        )
    };
    let (au_eta, au_k) = rta1::illum::pathtrace::conductor::metal("Au").unwrap_or_default();
    let mut two_lamps = base(vec![
        object(sphere([-0.8, 0.3, 0.7], 0.7), DVec3::new(0.8, 0.8, 0.75), Surface::Diffuse, 0.0),
        object(sphere([1.2, 0.8, 0.6], 0.6), DVec3::new(0.9, 0.9, 0.9), Surface::Mirror, 0.25),
    ]);
    // The second lamp sits between the first and the floor: its ball casts a shadow of
    // the first lamp's light, and lights the scene itself.
    two_lamps.lamps.push(lamp([2.2, -1.4, 4.2], [3.0, 2.0, 1.0], 0.5));
    let mut visible = base(vec![
        object(sphere([0.9, 0.6, 0.8], 0.8), DVec3::new(0.9, 0.9, 0.9), Surface::Mirror, 0.0),
        object(sphere([-1.2, 0.2, 0.6], 0.6), DVec3::new(0.3, 0.6, 0.8), Surface::Diffuse, 0.0),
    ]);
    visible.lamps.push(lamp([-0.6, 2.4, 1.0], [0.3, 0.2, 0.1], 0.35));
    vec![
        ("furnace-glass-0.1", furnace(glass(0.1), true)),
        ("furnace-glass-0.3", furnace(glass(0.3), true)),
        ("furnace-glass-0.6", furnace(glass(0.6), true)),
        ("fill-glass-0.3", furnace(glass(0.3), false)),
        (
            "furnace-conductor",
            furnace(
                with(sphere([0.0; 3], 1.0), DVec3::ONE, Surface::Mirror, rough(0.3, None)),
                true,
            ),
        ),
        (
            "plane-glass",
            base(vec![
                Object { shape: sphere([0.0, 0.0, 1.0], 1.0), ..glass(0.3) },
                object(
                    sphere([1.6, 2.0, 0.7], 0.7),
                    DVec3::new(0.8, 0.25, 0.2),
                    Surface::Diffuse,
                    0.0,
                ),
            ]),
        ),
        (
            "beckmann",
            base(vec![
                with(
                    sphere([-1.1, 0.0, 1.0], 1.0),
                    DVec3::ONE,
                    Surface::Mirror,
                    Params {
                        eta: Some(au_eta),
                        k: Some(au_k),
                        ..rough(0.2, Some(Distribution::Beckmann))
                    },
                ),
                with(
                    sphere([1.3, 0.6, 0.8], 0.8),
                    DVec3::new(0.9, 0.9, 0.95),
                    Surface::Mirror,
                    rough(0.45, Some(Distribution::Beckmann)),
                ),
                with(
                    sphere([0.2, 2.5, 0.6], 0.6),
                    DVec3::ONE,
                    Surface::Transparent { ior: 1.5 },
                    rough(0.25, Some(Distribution::Beckmann)),
                ),
            ]),
        ),
        (
            "absorbing",
            base(vec![
                with(
                    sphere([0.0, 0.0, 1.0], 1.0),
                    DVec3::ONE,
                    Surface::Transparent { ior: 1.5 },
                    Params { absorption: Some(DVec3::new(0.1, 0.6, 1.5)), ..Params::default() },
                ),
                object(
                    sphere([1.6, 2.0, 0.7], 0.7),
                    DVec3::new(0.8, 0.25, 0.2),
                    Surface::Diffuse,
                    0.0,
                ),
            ]),
        ),
        ("two-lamps", two_lamps),
        ("visible-lamp", visible),
    ]
}

fn sphere(c: [f64; 3], r: f64) -> Primitive {
    Primitive::Sphere(Sphere { centre: DVec3::from_array(c), radius: r })
}

/// The bunny, turned z-up, scaled to 2.2 units across and set on the floor at `at`;
/// diffuse clay. `None` when the file cannot be read.
fn bunny(scene: &mut Scene, at: DVec3) -> Option<()> {
    use rta::scene::{import, obj};
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/bunny.obj");
    let mut imported = obj::load(&path).ok()?;
    imported.transform(&import::y_up_to_z_up());
    let (lo, hi) = imported.bounds()?;
    let s = 2.2 / (hi - lo).max_element();
    let centre = 0.5 * (lo + hi);
    imported.transform(
        &(glam::DMat4::from_translation(at)
            * glam::DMat4::from_scale(DVec3::splat(s))
            * glam::DMat4::from_translation(DVec3::new(-centre.x, -centre.y, -lo.z))),
    );
    for p in &mut imported.parts {
        p.material = Material {
            colour: DVec3::new(0.8, 0.55, 0.4),
            surface: Surface::Diffuse,
            params: Params::default(),
            texture: None,
        };
    }
    (imported.add_to(scene) > 0).then_some(())
}

fn base(objects: Vec<Object>) -> Scene {
    Scene {
        camera: Camera::thesis(DVec3::new(0.0, -5.0, 3.5), DVec3::new(0.0, 1.0, -0.6), 1.2),
        objects,
        lamps: vec![Lamp {
            position: DVec3::new(4.0, -3.0, 8.0),
            colour: DVec3::new(60.0, 58.0, 54.0),
            radius: 0.8,
        }],
        floor: Some(Floor { colour1: DVec3::splat(0.8), colour2: DVec3::new(0.3, 0.3, 0.35) }),
        sky: Sky { horizon: DVec3::new(0.5, 0.6, 0.8), zenith: DVec3::new(0.5, 0.6, 0.8) },
        ..Scene::default()
    }
}

/// The cross-check scenes by name.
fn scenes() -> Vec<(&'static str, Scene)> {
    let mut mesh = base(vec![object(
        sphere([1.7, 1.4, 0.6], 0.6),
        DVec3::new(0.9, 0.9, 0.9),
        Surface::Mirror,
        0.2,
    )]);
    if bunny(&mut mesh, DVec3::new(-0.4, 0.3, 0.0)).is_none() {
        eprintln!("twins: cannot read tests/data/bunny.obj; the mesh scene has no bunny");
    }
    vec![
        (
            "glass",
            base(vec![
                object(
                    sphere([0.0, 0.0, 1.0], 1.0),
                    DVec3::ONE,
                    Surface::Transparent { ior: 1.5 },
                    0.0,
                ),
                object(
                    sphere([1.6, 2.0, 0.7], 0.7),
                    DVec3::new(0.8, 0.25, 0.2),
                    Surface::Diffuse,
                    0.0,
                ),
            ]),
        ),
        (
            "rough",
            base(vec![
                object(
                    sphere([-1.1, 0.0, 1.0], 1.0),
                    DVec3::new(0.95, 0.75, 0.45),
                    Surface::Mirror,
                    0.15,
                ),
                object(
                    sphere([1.3, 0.6, 0.8], 0.8),
                    DVec3::new(0.8, 0.8, 0.85),
                    Surface::Mirror,
                    0.35,
                ),
                object(
                    sphere([0.2, 2.5, 0.6], 0.6),
                    DVec3::new(0.2, 0.4, 0.8),
                    Surface::Diffuse,
                    0.0,
                ),
            ]),
        ),
        (
            "ellipsoid",
            base(vec![
                object(
                    Primitive::Ellipsoid(Ellipsoid {
                        centre: DVec3::new(-0.9, 0.3, 0.8),
                        radii: DVec3::new(1.2, 0.7, 0.8),
                    }),
                    DVec3::new(0.3, 0.75, 0.35),
                    Surface::Diffuse,
                    0.0,
                ),
                object(
                    Primitive::Ellipsoid(Ellipsoid {
                        centre: DVec3::new(1.4, 0.0, 0.6),
                        radii: DVec3::new(0.5, 0.9, 0.6),
                    }),
                    DVec3::new(0.9, 0.9, 0.9),
                    Surface::Mirror,
                    0.25,
                ),
                object(
                    Primitive::Cylinder(Cylinder {
                        centre: DVec3::new(0.3, 2.8, 0.0),
                        radius: 0.4,
                    }),
                    DVec3::new(0.85, 0.6, 0.3),
                    Surface::Diffuse,
                    0.0,
                ),
            ]),
        ),
        ("mesh", mesh),
        (
            "capped",
            base(vec![
                object(
                    Primitive::CappedCylinder(CappedCylinder {
                        centre: DVec3::new(-0.8, 0.5, 0.0),
                        radius: 0.7,
                        z0: 0.0,
                        z1: 1.4,
                        caps: true,
                    }),
                    DVec3::new(0.3, 0.6, 0.8),
                    Surface::Diffuse,
                    0.0,
                ),
                object(
                    Primitive::CappedCylinder(CappedCylinder {
                        centre: DVec3::new(1.2, 0.0, 0.0),
                        radius: 0.5,
                        z0: 0.3,
                        z1: 1.1,
                        caps: true,
                    }),
                    DVec3::new(0.9, 0.85, 0.8),
                    Surface::Mirror,
                    0.3,
                ),
                object(
                    Primitive::Plane(Plane {
                        point: DVec3::new(0.0, 4.0, 0.0),
                        normal: DVec3::new(0.0, -1.0, 0.0),
                    }),
                    DVec3::new(0.7, 0.6, 0.5),
                    Surface::Diffuse,
                    0.0,
                ),
            ]),
        ),
    ]
    .into_iter()
    .chain(more_scenes())
    .collect()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    let num = |k: usize| args.get(k).and_then(|s| s.parse::<u64>().ok());
    match args.first().map(String::as_str) {
        Some("export") => {
            let (Some(dir), Some(w), Some(h)) = (args.get(1), num(2), num(3)) else {
                return usage();
            };
            for (name, scene) in scenes() {
                let d = Path::new(dir).join(name);
                let twin = mitsuba::write(
                    &scene,
                    &mitsuba::Options {
                        width: w as u32,
                        height: h as u32,
                        spp: 64,
                        stem: "twin".into(),
                        max_depth: None,
                        shading: Default::default(),
                    },
                );
                let ok = std::fs::create_dir_all(&d).is_ok()
                    && std::fs::write(d.join("twin.xml"), &twin.xml).is_ok()
                    && twin.files.iter().all(|(f, b)| std::fs::write(d.join(f), b).is_ok());
                println!("{name}: {}", if ok { "exported" } else { "cannot write" });
            }
        }
        Some("render") => {
            let (Some(dir), Some(name), Some(spp), Some(seed), Some(w), Some(h)) =
                (args.get(1), args.get(2), num(3), num(4), num(5), num(6))
            else {
                return usage();
            };
            let Some((_, scene)) = scenes().into_iter().find(|(n, _)| n == name) else {
                return usage();
            };
            let model = rta1::illum::pathtrace::PathTrace::default();
            let settings = Settings {
                width: w as u32,
                height: h as u32,
                spp: spp as u32,
                max_depth: rta1::illum::pathtrace::DEFAULT_MAX_DEPTH,
                threads: None,
                seed,
                progress: false,
                ..Settings::default()
            };
            let mut sink = ImageSink::new();
            match render(&scene, &model, &settings, &mut sink) {
                Ok(rep) => {
                    let out = Path::new(dir).join(name).join(format!("rta_{spp}_{seed}.exr"));
                    if rta2::store::save(&sink, &out, rta2::store::Format::Exr, Encoding::Direct)
                        .is_err()
                    {
                        eprintln!("cannot write {}", out.display());
                    }
                    println!("{}", rep.render.as_secs_f64());
                    let c = rep.counts;
                    eprintln!("rays: camera {} shadow {} reflection {} refraction {} scattered {} ({} threads)", c.camera, c.shadow, c.reflection, c.refraction, c.scattered, rep.threads);
                }
                Err(e) => eprintln!("{e}"),
            }
        }
        _ => println!(
            "twins: nothing to do without arguments (see vs_mitsuba.py); scenes: {}",
            scenes().iter().map(|s| s.0).collect::<Vec<_>>().join(", ")
        ),
    }
}

fn usage() {
    eprintln!("usage: twins export DIR W H | twins render DIR NAME SPP SEED W H");
}
