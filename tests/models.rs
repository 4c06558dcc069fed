//! The illumination-model catalogue: every registered model renders the
//! default scene, and differently; `rta models` lists them; an ideal diffuse surface
//! spawns no secondary ray under any model; Hall's adaptive depth saves rays within one
//! colour step; atmospheric attenuation and per-object models compose with any model;
//! the example model outside rta1 builds and runs.

// Scene types are built with `..Default::default()` on purpose (see ARCHITECTURE.md).
#![allow(clippy::needless_update)]

use rta::render::{render, render_with, Settings};
use rta1::illum::hall::Hall;
use rta1::illum::{create, entry, names, IlluminationModel};
use rta1::primitives::quadric::Sphere;
use rta1::primitives::Primitive;
use rta1::scene::material::{Material, Surface};
use rta1::scene::{Object, Scene};
use rta1::trace::atmosphere::Atmosphere;
use rta1::trace::{RayCounts, Tracer};
use rta1::{DVec3, Rgb};
use rta2::image::ImageSink;
use std::sync::atomic::{AtomicU64, Ordering};

#[path = "../rta/examples/07_new_model.rs"]
#[allow(dead_code, clippy::duplicate_mod)]
mod example_07;

fn settings(width: u32, height: u32, max_depth: u32) -> Settings {
    Settings { width, height, max_depth, threads: Some(2), ..Settings::default() }
}

fn render_scene(
    scene: &Scene,
    model: &dyn IlluminationModel,
    s: &Settings,
) -> (ImageSink, RayCounts) {
    let mut image = ImageSink::new();
    match render(scene, model, s, &mut image) {
        Ok(report) => (image, report.counts),
        Err(e) => panic!("render failed: {e}"),
    }
}

fn model(name: &str) -> Box<dyn IlluminationModel> {
    create(name).unwrap_or_else(|e| panic!("{e}"))
}

fn default_scene() -> Scene {
    rta::scene::load(None).unwrap_or_else(|e| panic!("{e}"))
}

/// Largest difference of any channel, after clamping to [0, 1] (what a display shows).
fn max_difference(a: &ImageSink, b: &ImageSink) -> f32 {
    a.pixels
        .iter()
        .zip(&b.pixels)
        .flat_map(|(p, q)| (0..3).map(move |k| (p[k].clamp(0.0, 1.0) - q[k].clamp(0.0, 1.0)).abs()))
        .fold(0.0, f32::max)
}

#[test]
fn at_least_ten_models_are_registered_and_rta_models_lists_each_with_section_and_parameters() {
    assert!(names().len() >= 10, "{:?}", names());
    let text = rta::models_text();
    println!("{text}");
    for name in names() {
        let e = entry(name).unwrap_or_else(|| panic!("{name} has no entry"));
        let (about, section) = (e.description, e.section);
        assert!(!about.is_empty() && section.starts_with('§'), "{name}");
        let line = text.lines().find(|l| l.split_whitespace().next() == Some(name));
        let line = line.unwrap_or_else(|| panic!("rta models does not list {name}"));
        assert!(line.contains(section) && line.contains(about), "{line}");
        let params = model(name).parameters();
        assert!(!params.is_empty(), "{name} documents no parameters");
        assert!(text.contains(&format!("parameters: {params}")), "{name}");
        let layers: Vec<&str> = model(name).layers().iter().map(|l| l.name()).collect();
        assert!(!layers.is_empty(), "{name} declares no lighting layers");
        assert!(text.contains(&format!("layers: {}", layers.join(", "))), "{name}");
    }
    for name in [
        "thesis",
        "bouknight",
        "phong",
        "blinn",
        "torrance-sparrow",
        "cook-torrance",
        "whitted",
        "hall",
    ] {
        assert!(names().contains(&name), "{name}");
    }
}

#[test]
fn an_unknown_model_name_lists_the_known_ones() {
    let e = create("gouraud").err().map(|e| e.to_string()).unwrap_or_default();
    assert_eq!(
        e,
        format!("unknown illumination model \"gouraud\"; known models: {}", names().join(", "))
    );
}

#[test]
fn every_registered_model_renders_the_default_scene_differently() {
    let scene = default_scene();
    let s = settings(96, 72, 5);
    let images: Vec<(&str, ImageSink)> = names()
        .iter()
        .filter_map(|name| {
            let mut m = model(name);
            if let Err(why) = m.prepare(&scene) {
                // Radiosity cuts only meshes into patches: it refuses the default
                // scene's quadrics and floor by name (tested in `radiosity`).
                println!("{name:<34} refused: {why}");
                assert_eq!(*name, "radiosity", "{name}: {why}");
                return None;
            }
            let (image, counts) = render_scene(&scene, m.as_ref(), &s);
            assert_eq!(counts.non_finite, 0, "{name}");
            assert!(
                image.pixels.iter().all(|p| p.iter().all(|v| v.is_finite() && *v >= 0.0)),
                "{name}"
            );
            let mean: f32 =
                image.pixels.iter().flat_map(|p| p.map(|v| v.clamp(0.0, 1.0))).sum::<f32>()
                    / (3 * image.pixels.len()) as f32;
            println!("{name:<34} mean {mean:.3}  rays {}", counts.total());
            // Not black, not blown out: every model renders the scene sensibly.
            assert!(mean > 0.15 && mean < 1.0, "{name}: mean {mean}");
            Some((*name, image))
        })
        .collect();
    let mut closest = (f32::INFINITY, "", "");
    for (i, (a, ia)) in images.iter().enumerate() {
        for (b, ib) in &images[i + 1..] {
            let differing = ia.pixels.iter().zip(&ib.pixels).filter(|(p, q)| p != q).count();
            let d = max_difference(ia, ib);
            assert!(differing > 0 && d > 0.0, "{a} and {b} render the same image");
            if d < closest.0 {
                closest = (d, a, b);
            }
        }
    }
    println!("closest pair: {} and {}, max difference {:.4}", closest.1, closest.2, closest.0);
}

#[test]
fn an_ideal_diffuse_surface_spawns_no_reflection_or_refraction_ray_under_any_model() {
    let ball = |x: f64, surface: Surface| Object {
        shape: Primitive::Sphere(Sphere { centre: DVec3::new(x, 0.0, 1.0), radius: 1.0 }),
        material: Material { colour: Rgb::new(0.8, 0.5, 0.3), surface, ..Material::default() },
        ..Default::default()
    };
    let mut scene = default_scene();
    scene.objects = vec![ball(-1.2, Surface::Diffuse), ball(1.2, Surface::Diffuse)];
    let s = settings(48, 36, 5);
    for name in names() {
        let (_, counts) = render_scene(&scene, model(name).as_ref(), &s);
        println!("{name:<34} diffuse only: {counts:?}");
        assert_eq!(
            (counts.reflection, counts.refraction, counts.adaptive_saved),
            (0, 0, 0),
            "{name}"
        );
    }
    // The counters are live: make one ball a mirror and the ray-tracing models reflect.
    scene.objects[1].material.surface = Surface::Mirror;
    for name in ["thesis", "torrance-sparrow", "cook-torrance", "whitted", "hall"] {
        let (_, counts) = render_scene(&scene, model(name).as_ref(), &s);
        println!("{name:<34} with a mirror: reflection rays {}", counts.reflection);
        assert!(counts.reflection > 0, "{name}");
    }
}

/// A model that records the largest component of the light `inner` returns.
struct Recording<'a> {
    inner: &'a dyn IlluminationModel,
    brightest: AtomicU64,
}

impl IlluminationModel for Recording<'_> {
    fn shade(&self, hit: &rta1::scene::SurfaceHit, ctx: &mut rta1::trace::Context<'_>) -> Rgb {
        let i = self.inner.shade(hit, ctx);
        // Non-negative f64s order like their bit patterns.
        self.brightest.fetch_max(i.max_element().max(0.0).to_bits(), Ordering::Relaxed);
        i
    }
}

#[test]
fn hall_adaptive_depth_traces_fewer_rays_within_one_colour_step_of_a_deep_fixed_depth_render() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/mirrors.rta");
    let scene = rta::scene::load(Some(path.as_ref())).unwrap_or_else(|e| panic!("{e}"));
    let s = settings(120, 90, 64);
    let fixed = Hall { min_weight: 0.0, ..Hall::default() };
    let adaptive = Hall::default();
    // The bound rests on Hall's premise that no light along a branch exceeds 1. It holds
    // only roughly (highlights on glass add to the light passing through it), so the
    // test reports how far: the largest light any hit sends back in the deep render.
    let recording = Recording { inner: &fixed, brightest: AtomicU64::new(0) };
    let (deep, deep_counts) = render_scene(&scene, &recording, &s);
    let brightest = f64::from_bits(recording.brightest.load(Ordering::Relaxed));
    println!("brightest light leaving any hit in the deep render: {brightest:.3}");
    let (cut, cut_counts) = render_scene(&scene, &adaptive, &s);
    let d = max_difference(&deep, &cut);
    println!(
        "fixed depth 64: {} rays ({} reflection, {} refraction); adaptive (1/256): {} rays ({} saved); max pixel difference {d:.6} = {:.3}/256",
        deep_counts.total(),
        deep_counts.reflection,
        deep_counts.refraction,
        cut_counts.total(),
        cut_counts.adaptive_saved,
        d * 256.0
    );
    // The dropped-weight budget is per sample, so the image is the same for any thread count.
    let (one_thread, one_counts) =
        render_scene(&scene, &adaptive, &Settings { threads: Some(1), ..s.clone() });
    assert!(one_thread == cut && one_counts == cut_counts);
    assert!(cut_counts.total() < deep_counts.total());
    assert!(cut_counts.adaptive_saved > 0);
    assert!(d <= 1.0 / 256.0, "max pixel difference {d}");
}

#[test]
fn fog_composes_with_every_model() {
    // Fog that is complete one unit from the eye: every surface takes the fog colour
    // (the horizon), whatever the model; the sky is left as it is.
    let scene = default_scene();
    let mut s = settings(32, 24, 5);
    s.atmosphere = Atmosphere::Fog { near: 0.0, far: 1.0 };
    let horizon = scene.sky.horizon.as_vec3().to_array();
    for name in names() {
        let (image, _) = render_scene(&scene, model(name).as_ref(), &s);
        // The bottom row sees the floor.
        for x in 0..32 {
            assert_eq!(image.get(x, 23), horizon, "{name}");
        }
    }
}

#[test]
fn a_per_object_model_replaces_the_global_one_for_that_object_only() {
    let scene = default_scene();
    let s = settings(64, 48, 5);
    let thesis = model("thesis");
    let (global, _) = render_scene(&scene, thesis.as_ref(), &s);
    // The red diffuse sphere is object 4 (cylinder, ellipsoid, then the spheres).
    let red = 4;
    assert_eq!(scene.objects[red].material.surface, Surface::Diffuse);
    let mut tracer = Tracer::new(&scene, thesis.as_ref(), s.max_depth);
    tracer.object_models = (0..scene.objects.len())
        .map(|i| if i == red { Some(model("bouknight")) } else { None })
        .collect();
    let mut mixed = ImageSink::new();
    if let Err(e) = render_with(&tracer, &s, &mut mixed) {
        panic!("{e}");
    }
    let differing = global.pixels.iter().zip(&mixed.pixels).filter(|(p, q)| p != q).count();
    println!("{differing} of {} pixels changed", global.pixels.len());
    assert!(differing > 0 && differing < global.pixels.len() / 10, "{differing}");
}

#[test]
fn the_example_model_outside_rta1_renders_the_default_scene() {
    let (cel, report) = example_07::render_cel(96, 72).unwrap_or_else(|e| panic!("{e}"));
    let (thesis, _) =
        render_scene(&default_scene(), model("thesis").as_ref(), &settings(96, 72, 5));
    let outlines = cel.pixels.iter().filter(|p| **p == [0.0, 0.0, 0.0]).count();
    println!("cel: {} rays, {outlines} outline pixels", report.counts.total());
    assert!(outlines > 0);
    assert!(max_difference(&cel, &thesis) > 0.1);
    // Cel shading traces no secondary rays.
    assert_eq!(report.counts.reflection + report.counts.refraction, 0);
}

#[test]
fn the_command_line_selects_models_and_atmospheres_and_reports_rays_saved() {
    use crate::support::{rta, scratch, stderr, stdout};
    let dir = scratch("models-cli");
    let out = dir.join("hall.png").display().to_string();
    let o = rta(&[
        "render",
        "scenes/mirrors.rta",
        "--model",
        "hall",
        "--max-depth",
        "40",
        "--width",
        "64",
        "--height",
        "48",
        "--stats",
        "-o",
        &out,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let saved = stderr(&o)
        .lines()
        .find(|l| l.starts_with("adaptive  rays saved by adaptive depth "))
        .map(str::to_owned);
    println!("{}", saved.as_deref().unwrap_or("no adaptive line"));
    assert!(saved.is_some(), "{}", stderr(&o));

    let fog = dir.join("fog.png").display().to_string();
    let o = rta(&[
        "render",
        "--model",
        "phong",
        "--atmosphere",
        "fog:5,30",
        "--width",
        "32",
        "--height",
        "24",
        "-o",
        &fog,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));

    let o = rta(&["render", "--atmosphere", "mist", "-o", &fog]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        stderr(&o),
        format!(
            "rta: bad atmosphere \"mist\": unknown attenuation; expected one of: {}\n",
            rta1::trace::atmosphere::FORMS
        )
    );

    let o = rta(&["models"]);
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(stdout(&o), rta::models_text());
}

#[test]
fn surface_model_gives_the_objects_of_one_surface_type_their_own_model() {
    use crate::support::{read_png, rta, scratch, stderr};
    let dir = scratch("surface-model");
    let (a, b) = (dir.join("a.png").display().to_string(), dir.join("b.png").display().to_string());
    let size = ["--width", "64", "--height", "48"];
    let o = rta(&[&["render", "-o", &a][..], &size].concat());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // The glass ball (type 4) under Bouknight's model: flat and opaque.
    let o = rta(&[&["render", "-o", &b, "--surface-model", "4=bouknight"][..], &size].concat());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (_, _, pa) = read_png(a.as_ref());
    let (_, _, pb) = read_png(b.as_ref());
    let changed = pa.iter().zip(&pb).filter(|(p, q)| p != q).count();
    println!("--surface-model 4=bouknight changed {changed} of {} pixels", pa.len());
    assert!(changed > 0 && changed < pa.len() / 5, "{changed}");

    for bad in ["5=hall", "4=gouraud", "hall"] {
        let o = rta(&["render", "-o", &b, "--surface-model", bad]);
        assert_eq!(o.status.code(), Some(2));
        assert_eq!(
            stderr(&o),
            format!(
                "rta: --surface-model \"{bad}\": expected TYPE=NAME with TYPE a .rta surface type 0–4 and NAME one of: {}\n",
                names().join(", ")
            )
        );
    }
}
