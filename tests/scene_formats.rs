//! The TOML scene format: every `.rta` scene in `scenes/` has a `.toml` twin that loads
//! to the same scene and renders the same pixels; malformed files give exact
//! `path:line:col` messages; `[render]` settings apply and flags override them.

#![allow(clippy::unwrap_used)]

use rta::render::{render, Settings};
use rta::scene::toml_file::{self, Loaded};
use rta2::image::ImageSink;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn pixels(scene: &rta1::scene::Scene) -> Vec<[f32; 3]> {
    let model = rta1::illum::create("thesis").unwrap();
    let mut sink = ImageSink::new();
    let s = Settings { width: 96, height: 72, spp: 2, threads: Some(2), ..Settings::default() };
    render(scene, model.as_ref(), &s, &mut sink).unwrap();
    sink.pixels
}

#[test]
fn every_rta_scene_has_a_toml_twin_that_loads_equal_and_renders_identically() {
    let mut checked = Vec::new();
    for entry in std::fs::read_dir(root().join("scenes")).unwrap() {
        let rta = entry.unwrap().path();
        if rta.extension().and_then(|e| e.to_str()) != Some("rta") {
            continue;
        }
        let twin = rta.with_extension("toml");
        assert!(twin.exists(), "{} has no .toml twin", rta.display());
        let a = rta::scene::load(Some(&rta)).unwrap();
        let b = rta::scene::load(Some(&twin)).unwrap();
        assert_eq!(a, b, "{} and its twin load to different scenes", rta.display());
        let (pa, pb) = (pixels(&a), pixels(&b));
        let same_bits = pa.iter().zip(&pb).all(|(x, y)| x.map(f32::to_bits) == y.map(f32::to_bits));
        assert!(same_bits, "{} and its twin render differently", rta.display());
        checked.push(rta.file_name().unwrap().to_string_lossy().into_owned());
    }
    checked.sort();
    println!("twins identical: {checked:?}");
    assert_eq!(checked, ["default.rta", "mirrors.rta", "pcrt.rta", "sparc.rta", "spheres1000.rta"]);
}

#[test]
fn the_twins_are_what_rta_convert_writes_today() {
    let dir = std::env::temp_dir().join(format!("rta-convert-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for name in ["default", "sparc", "pcrt", "mirrors"] {
        let out = dir.join(format!("{name}.toml"));
        let rta = root().join("scenes").join(format!("{name}.rta"));
        let code = rta::main_with_args([
            "rta",
            "convert",
            rta.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, std::process::ExitCode::SUCCESS);
        let written = std::fs::read_to_string(&out).unwrap();
        let committed =
            std::fs::read_to_string(root().join("scenes").join(format!("{name}.toml"))).unwrap();
        assert_eq!(
            written, committed,
            "scenes/{name}.toml is stale: run rta convert scenes/{name}.rta -o scenes/{name}.toml"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

const CAMERA: &str = "[camera]\neye = [0, -5, 1]\ndirection = [0, 1, 0]\nfocal = 1.0\n";

fn error(text: &str) -> String {
    match toml_file::parse("s.toml", text, None) {
        Ok(_) => String::from("(no error)"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn an_unknown_key_is_reported_at_its_position_with_the_allowed_keys() {
    assert_eq!(
        error("[camera]\neye = [0, -5, 1]\ndirection = [0, 1, 0]\nfocal = 1.0\ncolour = 3\n"),
        "s.toml:5:1: unknown key \"colour\"; allowed keys here: kind, eye, direction, focal, position, look_at, up, fov, view_height, aperture, focus_distance"
    );
    assert_eq!(
        error(&format!("{CAMERA}\n[[object]]\nkind = \"sphere\"\ncentre = [0, 0, 1]\nradus = 1.0\n")),
        "s.toml:9:1: unknown key \"radus\"; allowed keys here: kind, material, model, centre, radius, radii, point, normal, z_min, z_max, caps, mesh, up, translate, rotate, scale, velocity, min, max, major, minor, base, base_radius, cap, cap_radius, operand, matrix"
    );
    assert_eq!(
        error(&format!("{CAMERA}\n[[object]]\nkind = \"sphere\"\ncentre = [0, 0, 1]\nradius = 1\nradii = [1, 2, 3]\n")),
        "s.toml:10:9: the key \"radii\" does not belong to a sphere; allowed keys for a sphere: kind, material, model, velocity, centre, radius, translate, rotate, scale, matrix"
    );
}

#[test]
fn a_wrong_type_is_reported_at_the_value() {
    assert_eq!(
        error("[camera]\neye = [0, -5, 1]\ndirection = [0, 1, 0]\nfocal = \"far\"\n"),
        "s.toml:4:9: expected a number, found string \"far\""
    );
    assert_eq!(
        error(&format!("ambient = [0.1, 0.1]\n{CAMERA}")),
        "s.toml:1:11: expected three numbers of at least 0 [r, g, b], found an array of 2"
    );
    assert_eq!(
        error(&format!("{CAMERA}[[object]]\nkind = \"cylinder\"\ncentre = [0, 0, 1]\nradius = 1\ncaps = \"yes\"\n")),
        "s.toml:9:8: expected true or false, found string \"yes\""
    );
}

#[test]
fn a_missing_field_is_reported_at_its_table() {
    assert_eq!(error("ambient = [0.1, 0.1, 0.1]\n"), "s.toml:1:1: missing key \"camera\"");
    assert_eq!(
        error(&format!("{CAMERA}\n[[object]]\nkind = \"sphere\"\ncentre = [0, 0, 1]\n")),
        "s.toml:6:1: a sphere needs the key \"radius\""
    );
    assert_eq!(
        error("[camera]\neye = [0, -5, 1]\nfocal = 1.0\n"),
        "s.toml:1:1: the camera needs the key \"direction\" (thesis form: eye, direction, focal)"
    );
}

#[test]
fn out_of_range_values_and_unknown_names_are_reported_at_the_value() {
    assert_eq!(
        error(&format!(
            "{CAMERA}\n[[object]]\nkind = \"sphere\"\ncentre = [0, 0, 1]\nradius = -2\n"
        )),
        "s.toml:9:10: expected a number greater than 0, found -2"
    );
    assert_eq!(
        error(&format!("{CAMERA}\n[material.red]\ncolour = [1.5, 0, 0]\n")),
        "s.toml:7:10: expected three numbers from 0 to 1 [r, g, b], found 1.5 in it"
    );
    assert_eq!(
        error(&format!("[render]\nwidth = 0\n{CAMERA}")),
        "s.toml:2:9: expected a width from 1 to 32768, found 0"
    );
    assert_eq!(
        error(&format!("{CAMERA}[[object]]\nkind = \"sphere\"\ncentre = [0, 0, 1]\nradius = 1\nmaterial = \"gold\"\n")),
        "s.toml:9:12: unknown material \"gold\"; materials defined: none"
    );
    let names = rta1::illum::names().join(", ");
    assert_eq!(
        error(&format!("{CAMERA}[[object]]\nkind = \"sphere\"\ncentre = [0, 0, 1]\nradius = 1\nmodel = \"no-such-model\"\n")),
        format!("s.toml:9:9: unknown illumination model \"no-such-model\"; known models: {names}")
    );
    assert_eq!(
        error(&format!("{CAMERA}[[object]]\nkind = \"prism\"\n")),
        "s.toml:6:8: expected an object kind (sphere, ellipsoid, cylinder, plane, mesh, box, disc, torus, cone, union, merge, intersection, difference), found \"prism\""
    );
    assert_eq!(
        error(&format!("{CAMERA}[material.a]\nsurface = \"mixed\"\nks = 0.3\nkd = 0.6\n")),
        "s.toml:8:6: expected kd with ks + kd = 1 for a mixed surface (ks is 0.3), found 0.6"
    );
    assert_eq!(error("[camera\neye = 1"), "s.toml:1:8: unclosed table, expected `]`");
    assert_eq!(
        error(&format!("{CAMERA}[material.a]\nsurface = \"mirror\"\nmetal = \"Pt\"\n")),
        "s.toml:7:9: expected a metal (Al, Au, Ag, Cu), found \"Pt\""
    );
    assert_eq!(
        error(&format!("{CAMERA}[material.a]\nmetal = \"Au\"\nk = [1, 1, 1]\n")),
        "s.toml:6:9: expected either metal or eta and k, found both"
    );
}

/// A named metal is its complex index from the table, and `rta convert` writes it back
/// as `eta` and `k`, which load to the same material.
#[test]
fn a_named_metal_is_its_complex_index_and_converts_losslessly() {
    let text = format!("{CAMERA}[material.gold]\nsurface = \"mirror\"\nmetal = \"Au\"\n[[object]]\nkind = \"sphere\"\ncentre = [0, 0, 1]\nradius = 1\nmaterial = \"gold\"\n");
    let l: Loaded = toml_file::parse("s.toml", &text, None).unwrap();
    let p = l.scene.objects[0].material.params;
    let (eta, k) = rta1::illum::pathtrace::conductor::metal("Au").unwrap();
    assert_eq!((p.eta, p.k), (Some(eta), Some(k)));
    assert_eq!(eta, glam::DVec3::new(0.18299, 0.42108, 1.3734));
    let written = rta::scene::toml_write::write(&l, std::path::Path::new("."));
    assert!(written.contains("eta = [0.18299, 0.42108, 1.3734]"), "{written}");
    let again: Loaded = toml_file::parse("w.toml", &written, None).unwrap();
    assert_eq!(again.scene.objects[0].material, l.scene.objects[0].material);
}

#[test]
fn a_bad_toml_scene_exits_with_code_2_and_a_file_position() {
    let dir = std::env::temp_dir().join(format!("rta-badtoml-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("bad.toml");
    std::fs::write(&p, format!("{CAMERA}foo = 1\n")).unwrap();
    let e = rta::scene::load(Some(&p)).unwrap_err();
    assert_eq!(e.exit_code(), 2);
    assert!(e.to_string().starts_with(&format!("{}:5:1: unknown key \"foo\"", p.display())), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

const FULL: &str = r#"
ambient = [0.3, 0.3, 0.3]

[render]
width = 33
height = 17
spp = 2
max_depth = 3
model = "thesis"
shading = "flat"

[camera]
position = [0, -10, 3]
look_at = [0, 0, 1]
fov = 40
aperture = 0.1
focus_distance = 9.5

[sky]
kind = "constant"
colour = [0.5, 0.6, 0.7]

[floor]
colour1 = [0.9, 0.9, 0.9]
colour2 = [0.1, 0.1, 0.1]

[material.glass]
colour = [0.95, 0.97, 1.0]
surface = "transparent"
ior = 1.5
absorption = [0.1, 0.05, 0.0]

[material.copper]
colour = [0.95, 0.64, 0.54]
surface = "mixed"
ks = 0.7
kd = 0.3
roughness = 0.2
distribution = "trowbridge-reitz"
f0 = [0.95, 0.64, 0.54]

[[object]]
kind = "sphere"
centre = [0, 0, 1]
radius = 1
material = "glass"
model = "thesis"

[[object]]
kind = "cylinder"
centre = [2.5, 1, 0]
radius = 0.5
z_min = 0
z_max = 2

[[object]]
kind = "plane"
point = [0, 6, 0]
normal = [0, -1, 0]
material = "copper"

[[light]]
position = [4, -6, 9]
intensity = [130, 130, 120]

[[light]]
kind = "directional"
direction = [0, 0, -1]
intensity = [0.2, 0.2, 0.2]
"#;

#[test]
fn a_complete_scene_loads_every_feature_and_its_settings() {
    let l: Loaded = toml_file::parse("full.toml", FULL, None).unwrap();
    let s = &l.scene;
    assert_eq!(s.objects.len(), 3);
    assert!(
        matches!(s.objects[1].shape, rta1::primitives::Primitive::CappedCylinder(c) if c.caps && c.z1 == 2.0)
    );
    assert!(matches!(s.objects[2].shape, rta1::primitives::Primitive::Plane(_)));
    assert_eq!(
        s.objects[2].material.params.distribution,
        Some(rta1::illum::microfacet::Distribution::TrowbridgeReitz)
    );
    assert_eq!(s.objects[0].material.params.absorption, Some(glam::DVec3::new(0.1, 0.05, 0.0)));
    assert_eq!(l.object_models, vec![Some("thesis".to_owned()), None, None]);
    assert_eq!(l.settings.width, Some(33));
    assert_eq!(l.settings.max_depth, Some(3));
    assert_eq!(l.settings.shading, Some(rta1::primitives::mesh::Shading::Flat));
    assert_eq!(s.sky.horizon, s.sky.zenith);
    assert_eq!(l.lens.map(|x| x.focus_distance), Some(9.5));
    // fov 40° ⇔ focal distance 0.5 / tan 20°.
    assert!((s.camera.vertical_fov_degrees() - 40.0).abs() < 1e-12);
    // The directional light arrives from straight above with the given irradiance.
    let sun = s.lamps[1];
    assert!(
        sun.position.z > 1e5 && (sun.colour.x / sun.position.length_squared() - 0.2).abs() < 1e-12
    );
}

#[test]
fn flags_override_the_scene_files_render_settings() {
    let dir = std::env::temp_dir().join(format!("rta-settings-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("full.toml");
    std::fs::write(&scene, FULL).unwrap();
    let size = |extra: &[&str]| {
        let out = dir.join("out.png");
        let mut args = vec!["rta", "render", scene.to_str().unwrap(), "-o", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        assert_eq!(rta::main_with_args(args), std::process::ExitCode::SUCCESS);
        let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&out).unwrap()));
        let info = dec.read_info().unwrap();
        (info.info().width, info.info().height)
    };
    assert_eq!(size(&[]), (33, 17));
    assert_eq!(size(&["--width", "20"]), (20, 17));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_complete_example_in_scenes_readme_loads() {
    let readme = std::fs::read_to_string(root().join("scenes/README.md")).unwrap();
    let start = readme.find("```toml\n").unwrap() + "```toml\n".len();
    let example = &readme[start..start + readme[start..].find("```").unwrap()];
    let dir = std::env::temp_dir().join(format!("rta-readme-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for f in ["bunny.obj", "bunny.mtl"] {
        std::fs::copy(root().join("tests/data").join(f), dir.join(f)).unwrap();
    }
    let l = toml_file::parse("README.md example", example, Some(&dir)).unwrap();
    println!(
        "README example: {} objects, {} lamps, {} meshes",
        l.scene.objects.len(),
        l.scene.lamps.len(),
        l.scene.meshes.len()
    );
    assert_eq!((l.scene.objects.len(), l.scene.lamps.len(), l.scene.meshes.len()), (9, 3, 1));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_image_sky_is_looked_up_by_direction() {
    // An 8 × 4 lat-long EXR: the upper half (towards the zenith) red, the lower half blue.
    let dir = std::env::temp_dir().join(format!("rta-envmap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let img = image::Rgb32FImage::from_fn(8, 4, |_, y| {
        if y < 2 {
            image::Rgb([2.0, 0.0, 0.0])
        } else {
            image::Rgb([0.0, 0.0, 0.5])
        }
    });
    image::DynamicImage::ImageRgb32F(img).save(dir.join("sky.exr")).unwrap();
    let text = "[camera]\neye = [0, 0, 1]\ndirection = [0, 0.01, 1]\nfocal = 1.0\n[sky]\nkind = \"image\"\nfile = \"sky.exr\"\n";
    let up = toml_file::parse("env.toml", text, Some(&dir)).unwrap().scene;
    let down =
        toml_file::parse("env.toml", &text.replace("[0, 0.01, 1]", "[0, 0.01, -1]"), Some(&dir))
            .unwrap()
            .scene;
    let (a, b) = (pixels(&up), pixels(&down));
    let centre = 36 * 96 + 48;
    println!("image sky: looking up {:?}, looking down {:?}", a[centre], b[centre]);
    assert_eq!(a[centre], [2.0, 0.0, 0.0]);
    assert_eq!(b[centre], [0.0, 0.0, 0.5]);
    assert_eq!(
        error("[camera]\neye = [0, 0, 1]\ndirection = [0, 1, 0]\nfocal = 1.0\n[sky]\nkind = \"image\"\nfile = \"sky.exr\"\n"),
        "s.toml:7:8: the sky image \"sky.exr\" cannot be read here (no directory for the scene)"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_objects_model_key_shades_that_object_with_that_model() {
    let dir = std::env::temp_dir().join(format!("rta-objmodel-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = |model_line: &str| {
        format!("[camera]\neye = [0, -5, 1]\ndirection = [0, 1, 0]\nfocal = 1.0\n[material.m]\ncolour = [0.8, 0.5, 0.3]\nsurface = \"highlight\"\n[[object]]\nkind = \"sphere\"\ncentre = [0, 0, 1]\nradius = 1\nmaterial = \"m\"\n{model_line}\n[[light]]\nposition = [3, -4, 5]\nintensity = [40, 40, 40]\n")
    };
    let render = |text: &str, extra: &[&str], name: &str| {
        let (s, out) = (dir.join(format!("{name}.toml")), dir.join(format!("{name}.exr")));
        std::fs::write(&s, text).unwrap();
        let mut args = vec![
            "rta",
            "render",
            s.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--width",
            "40",
            "--height",
            "30",
        ];
        args.extend_from_slice(extra);
        assert_eq!(rta::main_with_args(args), std::process::ExitCode::SUCCESS);
        image::open(&out).unwrap().to_rgb32f().into_raw()
    };
    // The sphere is the only shaded surface (no floor): its own model = the global one.
    let own = render(&scene("model = \"bouknight\""), &[], "own");
    let global = render(&scene(""), &["--model", "bouknight"], "global");
    let thesis = render(&scene(""), &[], "thesis");
    assert_eq!(own, global);
    assert_ne!(own, thesis);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn rta_check_counts_the_shapes_and_csg_nodes_of_the_csg_scene() {
    let scene = root().join("scenes/csg.toml");
    let o = crate::support::rta(&["check", &scene.display().to_string()]);
    assert_eq!(o.status.code(), Some(0));
    let text = String::from_utf8_lossy(&o.stdout);
    let want = "          0 boxes, 1 discs, 1 tori, 1 cones, 1 placed quadrics; CSG: 0 unions, 1 merges, 1 intersections, 1 differences\n";
    assert!(text.contains(want), "{text}");
}
