//! Mesh files: OBJ with MTL, glTF text and binary (Khronos samples and a file written by
//! trimesh), automatic framing, mesh objects in TOML scenes, loader errors, and the
//! thesis §3.5.5–3.5.6 comparison of flat, Gouraud and Phong shading.

#![allow(clippy::unwrap_used, clippy::needless_update)]

use crate::hard_cases_mesh::icosphere;
use glam::DVec3;
use rta::render::{render, Settings};
use rta::scene::import::{FileLens as Lens, Imported};
use rta1::primitives::mesh::{Mesh, Shading};
use rta1::primitives::Primitive;
use rta1::scene::material::Surface;
use rta1::scene::{Object, Scene};
use rta2::image::ImageSink;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data").join(name)
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rta-meshes-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn triangles(s: &Scene) -> usize {
    s.meshes.iter().map(|m| m.triangles().len()).sum()
}

/// Renders `file` with the command line and returns the decoded 8-bit image.
fn render_cli(file: &Path, extra: &[&str]) -> (u32, u32, Vec<u8>) {
    // A file of its own per call: tests run in parallel.
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let out = tmp(&format!("{}-{k}.png", file.file_name().unwrap().to_string_lossy()));
    let mut args = vec![
        "rta",
        "render",
        file.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--width",
        "80",
        "--height",
        "60",
    ];
    args.extend_from_slice(extra);
    assert_eq!(rta::main_with_args(args), ExitCode::SUCCESS, "rta render {}", file.display());
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&out).unwrap()));
    let mut reader = dec.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    (info.width, info.height, buf)
}

/// Rendering `file` with and without its meshes differs in at least `min` pixels: the
/// model is in view.
fn model_in_view(file: &Path, min: usize) {
    let s = rta::scene::load(Some(file)).unwrap();
    let mut empty = s.clone();
    empty.objects.clear();
    let (a, b) = (pixels(&s, Shading::Phong, 80, 60), pixels(&empty, Shading::Phong, 80, 60));
    let changed = a.iter().zip(&b).filter(|(x, y)| x != y).count();
    println!(
        "{}: {} triangles, model covers {changed} of {} pixels",
        file.display(),
        triangles(&s),
        a.len()
    );
    assert!(changed >= min, "{}: the model covers only {changed} pixels", file.display());
}

fn pixels(scene: &Scene, shading: Shading, w: u32, h: u32) -> Vec<[f32; 3]> {
    let model = rta1::illum::create("thesis").unwrap();
    let mut sink = ImageSink::new();
    let s = Settings { width: w, height: h, threads: Some(2), shading, ..Settings::default() };
    render(scene, model.as_ref(), &s, &mut sink).unwrap();
    sink.pixels
}

#[test]
fn the_bunny_obj_with_its_mtl_renders_out_of_the_box() {
    let file = data("bunny.obj");
    let s = rta::scene::load(Some(&file)).unwrap();
    assert_eq!(triangles(&s), 3674);
    // The MTL's clay: Kd colour, Ks > 0 → highlights, Ns, Ni.
    let m = s.objects[0].material;
    assert_eq!(m.colour, DVec3::new(0.8, 0.55, 0.4));
    assert_eq!(m.surface, Surface::Highlight);
    assert_eq!((m.params.shininess, m.params.ior), (Some(40.0), Some(1.45)));
    // Framed: on the floor, 4 units across.
    let (lo, hi) = s.meshes.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), m| {
        (lo.min(m.bounds().min), hi.max(m.bounds().max))
    });
    assert!(lo.z.abs() < 1e-9 && ((hi - lo).max_element() - 4.0).abs() < 1e-9, "{lo} {hi}");
    let (w, h, _) = render_cli(&file, &[]);
    assert_eq!((w, h), (80, 60));
    model_in_view(&file, 400);
}

#[test]
fn a_glb_written_by_trimesh_renders_out_of_the_box() {
    let file = data("trimesh-capsule.glb");
    let s = rta::scene::load(Some(&file)).unwrap();
    assert_eq!(triangles(&s), 512);
    let c = s.objects[0].material.colour;
    assert!((c - DVec3::new(200.0, 60.0, 40.0) / 255.0).abs().max_element() < 1e-6, "{c}");
    render_cli(&file, &[]);
    model_in_view(&file, 400);
}

#[test]
fn the_khronos_samples_load_with_their_structure() {
    let load = |n: &str| rta::scene::gltf::load(&data(n)).unwrap();
    let count = |i: &Imported| i.parts.iter().map(|p| p.triangles.len()).sum::<usize>();
    // One indexed triangle, and the same triangle without indices.
    let (a, b) = (load("Triangle.gltf"), load("TriangleWithoutIndices.gltf"));
    assert_eq!((count(&a), count(&b)), (1, 1));
    assert_eq!(a.parts[0].positions, b.parts[0].positions);
    // Box: 12 triangles, under a node matrix that turns z-up into y-up.
    let bx = load("Box.gltf");
    assert_eq!(count(&bx), 12);
    let bmin = bx.bounds().unwrap().0;
    assert!((bmin - DVec3::splat(-0.5)).abs().max_element() < 1e-6, "{bmin}");
    // SimpleMeshes: one mesh used by two nodes, one of them moved by x = 1.
    let sm = load("SimpleMeshes.gltf");
    assert_eq!(sm.parts.len(), 2);
    let dx: Vec<f64> = sm.parts.iter().map(|p| p.positions[0].x).collect();
    assert!((dx[0] - dx[1]).abs() == 1.0, "{dx:?}");
    // The sparse accessor moves three of the vertices up.
    let sp = load("SimpleSparseAccessor.gltf");
    let ymax = sp.parts[0].positions.iter().map(|p| p.y).fold(f64::MIN, f64::max);
    assert!(ymax > 1.5, "sparse values not applied: max y = {ymax}");
    // Cameras, in node order: a perspective camera and an orthographic one 2·ymag = 2
    // tall, both at (0.5, 0.5, 3) looking along −z, the orthographic one from its near
    // plane 0.01 on.
    let cams = load("Cameras.gltf");
    assert_eq!(cams.cameras.len(), 2);
    let Lens::Perspective { yfov } = cams.cameras[0].lens else { panic!("{cams:?}") };
    assert!((yfov - 0.7).abs() < 1e-6);
    let ortho = cams.cameras[1];
    assert_eq!(ortho.lens, Lens::Orthographic { height: 2.0 });
    assert!((ortho.eye - DVec3::new(0.5, 0.5, 2.99)).length() < 1e-6, "{ortho:?}");
    assert_eq!(ortho.dir, DVec3::NEG_Z);
    // OrientationTest: 13 meshes' worth of arrows and boxes in a hierarchy.
    assert!(load("OrientationTest.gltf").parts.len() >= 13);
    for n in [
        "BoxTextured.gltf",
        "BoxVertexColors.gltf",
        "SimpleSkin.gltf",
        "TextureCoordinateTest.gltf",
        "Cameras.gltf",
    ] {
        let i = load(n);
        println!("{n}: {} parts, {} triangles", i.parts.len(), count(&i));
        assert!(count(&i) > 0);
    }
    model_in_view(&data("Box.gltf"), 300);
}

#[test]
fn the_orientation_test_arrows_point_at_their_targets() {
    // Six arrows (meshes 6, 8, 3, 2, 1, 11) each with a target of the same colour
    // (meshes 12, 7, 9, 5, 0, 10), placed by quaternions (X1, Y1, Z1) and by node
    // matrices (X2, Y2, Z2). An arrow's tip is its vertex farthest from the base cube's
    // centre (the origin); it must lie on the line from the arrow's base to the
    // target: the angle between (tip − base) and (target − base) is small.
    let i = rta::scene::gltf::load(&data("OrientationTest.gltf")).unwrap();
    let part =
        |m: usize| i.parts.iter().find(|p| p.name == format!("meshes[{m}].primitives[0]")).unwrap();
    let centroid =
        |p: &rta::scene::import::Part| p.positions.iter().sum::<DVec3>() / p.positions.len() as f64;
    let mut worst: f64 = 0.0;
    for (arrow, target) in [(6, 12), (8, 7), (3, 9), (2, 5), (1, 0), (11, 10)] {
        let (a, t) = (part(arrow), part(target));
        assert_eq!(a.material.colour, t.material.colour);
        let far = |p: &rta::scene::import::Part, sign: f64| {
            p.positions
                .iter()
                .copied()
                .max_by(|x, y| (sign * x.length()).total_cmp(&(sign * y.length())))
                .unwrap()
        };
        let (tip, base) = (far(a, 1.0), far(a, -1.0));
        let angle = (tip - base)
            .normalize()
            .dot((centroid(t) - base).normalize())
            .clamp(-1.0, 1.0)
            .acos()
            .to_degrees();
        println!("OrientationTest arrow mesh {arrow} → target mesh {target}: {angle:.2}° off");
        worst = worst.max(angle);
    }
    // The tip/base heuristic leaves a few degrees (the base vertex is not on the
    // shaft's axis); a transposed matrix or a conjugated quaternion would turn the
    // arrows by twice their rotation (20° to 140° here).
    assert!(worst < 12.0, "an arrow misses its target by {worst}°");
}

#[test]
fn a_toml_scene_places_a_mesh_with_its_transform() {
    let scene = tmp("with-mesh.toml");
    std::fs::copy(data("bunny.obj"), tmp("bunny.obj")).unwrap();
    std::fs::copy(data("bunny.mtl"), tmp("bunny.mtl")).unwrap();
    std::fs::write(
        &scene,
        "[camera]\neye = [0, -20, 4]\ndirection = [0, 1, -0.1]\nfocal = 1.2\n\n[[object]]\nmesh = \"bunny.obj\"\nup = \"z\"\nscale = 2\ntranslate = [10, 0, 0]\n",
    )
    .unwrap();
    let s = rta::scene::load(Some(&scene)).unwrap();
    let raw = rta::scene::obj::load(&data("bunny.obj")).unwrap();
    let (lo, hi) = raw.bounds().unwrap();
    let b = s.meshes[0].bounds();
    assert!(
        (b.min - (2.0 * lo + DVec3::new(10.0, 0.0, 0.0))).abs().max_element() < 1e-6,
        "{:?}",
        b
    );
    assert!((b.max - (2.0 * hi + DVec3::new(10.0, 0.0, 0.0))).abs().max_element() < 1e-6);
    // The file's own material is kept when the object names none.
    assert_eq!(s.objects[0].material.colour, DVec3::new(0.8, 0.55, 0.4));
}

#[test]
fn loader_errors_point_at_the_input() {
    let obj = tmp("bad.obj");
    std::fs::write(&obj, "v 0 0 0\nv 1 0 0\nv 0 1 nope\nf 1 2 3\n").unwrap();
    let e = rta::scene::load(Some(&obj)).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!("{}:3:7: expected a vertex coordinate (a number), found \"nope\"", obj.display())
    );
    assert_eq!(e.exit_code(), 2);
    let gltf = tmp("bad.gltf");
    std::fs::write(
        &gltf,
        "{\n  \"asset\": {\"version\": \"2.0\"},\n  \"meshes\": [ {\"primitives\": [ ] ] \n}\n",
    )
    .unwrap();
    let e = rta::scene::load(Some(&gltf)).unwrap_err().to_string();
    assert!(e.starts_with(&format!("{}:3:", gltf.display())), "{e}");
    let gltf = tmp("bad-index.gltf");
    std::fs::write(&gltf, r#"{"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 3}], "meshes": []}"#).unwrap();
    let e = rta::scene::load(Some(&gltf)).unwrap_err().to_string();
    assert_eq!(e, format!("{}: nodes[0].mesh: Index out of bounds", gltf.display()));
    // Random bytes never panic the loaders (what a fuzzer would feed them).
    let mut rng = rta1::sampling::Rng::for_pixel(3, 0);
    for n in 0..2000 {
        let bytes: Vec<u8> = (0..(n % 200)).map(|_| (rng.next_u32() % 96 + 32) as u8).collect();
        let _ = rta::scene::obj::parse("f.obj", &bytes, rta::scene::obj::no_materials);
        let _ = rta::scene::gltf::parse("f.gltf", &bytes, None);
        let _ = rta::scene::toml_file::parse_bytes("f.toml", &bytes, None);
    }
}

/// A sphere approximated by an icosphere (level 1: 80 faces), lit by one lamp.
fn sphere_scene(mesh: bool) -> Scene {
    let (v, f) = icosphere(1);
    let centre = DVec3::new(0.0, 0.0, 1.2);
    let mut s = Scene {
        camera: rta1::camera::Camera::thesis(DVec3::new(0.0, -5.0, 1.2), DVec3::Y, 1.5),
        lamps: vec![rta1::scene::Lamp {
            position: DVec3::new(3.0, -4.0, 5.0),
            colour: DVec3::splat(40.0),
            radius: 0.0,
        }],
        ambient: DVec3::splat(0.2),
        ..Scene::default()
    };
    let material = rta1::scene::material::Material {
        colour: DVec3::new(0.8, 0.4, 0.3),
        surface: Surface::Diffuse,
        ..Default::default()
    };
    let shape = if mesh {
        let normals: Vec<DVec3> = v.clone();
        s.meshes.push(Arc::new(Mesh::new(
            v.iter().map(|p| *p + centre).collect(),
            f,
            Some(normals),
        )));
        Primitive::Mesh(0)
    } else {
        Primitive::Sphere(rta1::primitives::quadric::Sphere { centre, radius: 1.0 })
    };
    s.objects.push(Object { shape, material, ..Object::default() });
    s
}

#[test]
fn phong_and_gouraud_shading_approach_the_true_sphere_better_than_flat() {
    let (w, h) = (96, 96);
    let truth = pixels(&sphere_scene(false), Shading::Phong, w, h);
    let err = |sh: Shading| {
        let img = pixels(&sphere_scene(true), sh, w, h);
        let mut sum = 0.0;
        let mut n = 0;
        for (a, b) in img.iter().zip(&truth) {
            // Only pixels where both images see the sphere's lit side: brightness > sky.
            if a != b || a[0] > 0.0 {
                sum += (0..3).map(|k| f64::from((a[k] - b[k]).abs())).sum::<f64>();
                n += 1;
            }
        }
        sum / f64::from(n.max(1))
    };
    let (flat, gouraud, phong) = (err(Shading::Flat), err(Shading::Gouraud), err(Shading::Phong));
    println!("shading vs the exact sphere (mean |Δ| per pixel, 80-face icosphere): flat {flat:.4}, gouraud {gouraud:.4}, phong {phong:.4}");
    assert!(phong < flat && gouraud < flat, "flat {flat} gouraud {gouraud} phong {phong}");
    // The flag reaches the renderer: the three shadings give three different images.
    let bunny = data("bunny.obj");
    let f = render_cli(&bunny, &["--shading", "flat"]).2;
    let g = render_cli(&bunny, &["--shading", "gouraud"]).2;
    let p = render_cli(&bunny, &["--shading", "phong"]).2;
    assert!(f != g && g != p && f != p);
}
