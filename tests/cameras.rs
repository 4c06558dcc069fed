//! The camera kinds (`[camera] kind`, `scenes/README.md` "Camera kinds") as a user meets
//! them: each projection puts a sphere at the pixel its closed form predicts; the keys of
//! another kind are refused word for word; the image does not depend on the threads or
//! the split; `.rta` conversion refuses the kind, TOML keeps it, keyframes keep it; the
//! Mitsuba twin refuses the panorama and the fisheye and scales the orthographic view;
//! a glTF orthographic camera is used.

use crate::support::{read_exr, read_png, rta, scratch, stderr, stdout, write};
use std::path::Path;

/// A scene seen by `camera` (the `[camera]` table's lines): white spheres on a black
/// sky with ambient light only, so that a pixel is lit exactly where a sphere is.
fn scene(camera: &str, spheres: &[([f64; 3], f64)]) -> String {
    let mut s = format!(
        "ambient = [0.6, 0.6, 0.6]\n\n[camera]\n{camera}\n\n[sky]\nkind = \"constant\"\ncolour = [0, 0, 0]\n\n[material.white]\ncolour = [1, 1, 1]\n"
    );
    for (c, r) in spheres {
        s += &format!(
            "\n[[object]]\nkind = \"sphere\"\ncentre = [{:?}, {:?}, {:?}]\nradius = {r:?}\nmaterial = \"white\"\n",
            c[0], c[1], c[2]
        );
    }
    s
}

/// Renders `path` at `w × h` and returns which pixels are lit.
fn lit(path: &str, w: u32, h: u32, extra: &[&str]) -> Vec<bool> {
    let png = format!("{path}.png");
    let (ws, hs) = (w.to_string(), h.to_string());
    let o = rta(&[&["render", path, "-o", &png, "--width", &ws, "--height", &hs], extra].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let (pw, ph, px) = read_png(Path::new(&png));
    assert_eq!((pw, ph), (w, h));
    px.iter().map(|c| c.iter().any(|&v| v > 8)).collect()
}

/// The centroid (pixel coordinates, centres at +0.5) and size of the lit pixels nearest
/// to `near` (within `reach` pixels).
fn blob(mask: &[bool], w: u32, near: (f64, f64), reach: f64) -> ((f64, f64), usize) {
    let (mut sx, mut sy, mut n) = (0.0, 0.0, 0usize);
    for (k, _) in mask.iter().enumerate().filter(|(_, &on)| on) {
        let (x, y) = ((k as u32 % w) as f64 + 0.5, (k as u32 / w) as f64 + 0.5);
        if (x - near.0).hypot(y - near.1) < reach {
            sx += x;
            sy += y;
            n += 1;
        }
    }
    let n1 = n.max(1) as f64;
    ((sx / n1, sy / n1), n)
}

#[test]
fn an_orthographic_camera_shows_a_sphere_at_its_pixel_and_at_one_size_at_every_distance() {
    let dir = scratch("camera-ortho");
    // A view 4 units tall at 120 × 80: 20 pixels a unit, the eye (0, 0, 1) at pixel
    // (60, 40). Sphere A (x = 1, z = 1.5) at pixel (80, 30), 5 units away; sphere B
    // (x = −2, z = 0.5) at pixel (20, 50), 25 units away — as large.
    let camera =
        "kind = \"orthographic\"\nposition = [0, 0, 1]\nlook_at = [0, 1, 1]\nview_height = 4";
    let path = write(
        &dir,
        "ortho.toml",
        &scene(camera, &[([1.0, 5.0, 1.5], 0.6), ([-2.0, 25.0, 0.5], 0.6)]),
    );
    let mask = lit(&path, 120, 80, &[]);
    let (a, na) = blob(&mask, 120, (80.0, 30.0), 20.0);
    let (b, nb) = blob(&mask, 120, (20.0, 50.0), 20.0);
    println!(
        "orthographic: A at ({:.3}, {:.3}), {na} px; B at ({:.3}, {:.3}), {nb} px; π·12² = {:.1}",
        a.0,
        a.1,
        b.0,
        b.1,
        std::f64::consts::PI * 144.0
    );
    for ((x, y), want) in [(a, (80.0, 30.0)), (b, (20.0, 50.0))] {
        assert!((x - want.0).abs() < 1e-9 && (y - want.1).abs() < 1e-9, "({x}, {y}) ≠ {want:?}");
    }
    // Parallel rays: the same disc of radius 12 pixels on the same pixel lattice, five
    // times farther away.
    assert_eq!(na, nb);
    assert!((na as f64 - std::f64::consts::PI * 144.0).abs() < 12.0, "{na}");
}

#[test]
fn a_panorama_shows_each_sphere_at_its_azimuth_and_elevation() {
    let dir = scratch("camera-panorama");
    // Spheres at distance 6 in directions (azimuth to the right of the view, elevation);
    // pixel x = w·(½ + az/360°), y = h·(½ − el/180°).
    let places = [(90.0f64, 30.0f64), (-135.0, -20.0), (20.0, 55.0), (170.0, 0.0), (-60.0, -70.0)];
    let spheres: Vec<([f64; 3], f64)> = places
        .iter()
        .map(|&(az, el)| {
            let (a, e) = (az.to_radians(), el.to_radians());
            ([6.0 * e.cos() * a.sin(), 6.0 * e.cos() * a.cos(), 1.0 + 6.0 * e.sin()], 0.25)
        })
        .collect();
    let camera = "kind = \"panorama\"\nposition = [0, 0, 1]\nlook_at = [0, 1, 1]";
    let path = write(&dir, "pano.toml", &scene(camera, &spheres));
    let (w, h) = (256u32, 128u32);
    let mask = lit(&path, w, h, &["--spp", "4"]);
    let mut worst = 0.0f64;
    for (az, el) in places {
        let want = (f64::from(w) * (0.5 + az / 360.0), f64::from(h) * (0.5 - el / 180.0));
        let (got, n) = blob(&mask, w, want, 12.0);
        let off = (got.0 - want.0).hypot(got.1 - want.1);
        println!("panorama: az {az}°, el {el}°: predicted ({:.2}, {:.2}), seen ({:.2}, {:.2}) over {n} px, {off:.3} px off", want.0, want.1, got.0, got.1);
        assert!(n > 3, "az {az}, el {el}: the sphere is not seen");
        worst = worst.max(off);
    }
    assert!(worst < 1.0, "a sphere is {worst} pixels from its predicted place");
}

#[test]
fn a_fisheye_puts_the_angle_from_the_axis_at_a_proportional_radius() {
    let dir = scratch("camera-fisheye");
    // A 180° fisheye on a 96 × 64 image: the circle's radius is 32 pixels, and a
    // direction θ from the axis lands θ/90° · 32 pixels from the centre (48, 32), on
    // the side it leans to.
    let places = [(30.0f64, 0.0f64), (60.0, 90.0), (85.0, 200.0), (45.0, 315.0)];
    let spheres: Vec<([f64; 3], f64)> = places
        .iter()
        .map(|&(theta, side)| {
            let (t, s) = (theta.to_radians(), side.to_radians());
            // The view is +y; `side` turns from the right (+x) towards up (+z).
            ([6.0 * t.sin() * s.cos(), 6.0 * t.cos(), 1.0 + 6.0 * t.sin() * s.sin()], 0.4)
        })
        .collect();
    let camera = "kind = \"fisheye\"\nposition = [0, 0, 1]\nlook_at = [0, 1, 1]";
    let path = write(&dir, "fish.toml", &scene(camera, &spheres));
    let (w, h) = (96u32, 64u32);
    let mask = lit(&path, w, h, &["--spp", "4"]);
    let mut worst = 0.0f64;
    for (theta, side) in places {
        let (rho, s) = (theta / 90.0 * 32.0, side.to_radians());
        let want = (48.0 + rho * s.cos(), 32.0 - rho * s.sin());
        let (got, n) = blob(&mask, w, want, 8.0);
        let radius = (got.0 - 48.0).hypot(got.1 - 32.0);
        println!("fisheye: θ {theta}°: predicted radius {rho:.2} px at ({:.2}, {:.2}), seen {radius:.2} px at ({:.2}, {:.2}) over {n} px", want.0, want.1, got.0, got.1);
        assert!(n > 3, "θ {theta}: the sphere is not seen");
        worst = worst.max((got.0 - want.0).hypot(got.1 - want.1));
    }
    assert!(worst < 1.0, "a sphere is {worst} pixels from its predicted place");
    // Outside the image circle no ray is traced: under a white sky the corners are
    // black, the circle's inside white, and with --alpha the corners are transparent.
    let white = scene(camera, &[]).replace("colour = [0, 0, 0]", "colour = [1, 1, 1]");
    let path = write(&dir, "sky.toml", &white);
    let png = format!("{path}.png");
    let o = rta(&["render", &path, "-o", &png, "--width", "96", "--height", "64", "--alpha"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(&png).unwrap_or_else(|e| panic!("{png}: {e}")).into_rgba8();
    let at = |x: u32, y: u32| img.get_pixel(x, y).0;
    for (x, y) in [(0, 0), (95, 0), (0, 63), (95, 63), (15, 32), (80, 32)] {
        assert_eq!(at(x, y), [0, 0, 0, 0], "({x}, {y}) is outside the circle");
    }
    for (x, y) in [(48, 32), (17, 32), (78, 32), (48, 0), (48, 63)] {
        assert_eq!(at(x, y)[..3], [255, 255, 255], "({x}, {y}) is inside the circle");
    }
}

/// Writes a scene whose `[camera]` table is `camera` and returns what `rta check` says
/// on standard error and its exit code.
fn refusal(dir: &Path, camera: &str) -> (String, Option<i32>, String) {
    let path = write(dir, "bad.toml", &format!("[camera]\n{camera}\n"));
    let o = rta(&["check", &path]);
    (path, o.status.code(), stderr(&o))
}

#[test]
fn keys_of_another_kind_are_refused_by_name_at_their_place() {
    let dir = scratch("camera-bad");
    let at = "position = [0, 0, 1]\nlook_at = [0, 1, 1]";
    let cases = [
        (format!("kind = \"cylindrical\"\n{at}"), "2:8: expected a camera kind (perspective, orthographic, panorama, fisheye), found \"cylindrical\""),
        (format!("kind = \"panorama\"\n{at}\naperture = 0.1"), "5:12: expected the panorama camera's keys (kind, eye, direction or position, look_at; up), found \"aperture\" (a lens belongs to the perspective camera)"),
        (format!("kind = \"fisheye\"\n{at}\nfocus_distance = 3"), "5:18: expected the fisheye camera's keys (kind, eye, direction or position, look_at; up, fov), found \"focus_distance\" (a lens belongs to the perspective camera)"),
        (format!("kind = \"orthographic\"\n{at}"), "1:1: the orthographic camera needs the key \"view_height\" (kind, eye, direction or position, look_at; up, view_height)"),
        (format!("kind = \"orthographic\"\n{at}\nview_height = 2\nfov = 30"), "6:7: expected the orthographic camera's keys (kind, eye, direction or position, look_at; up, view_height), found \"fov\" (a field of view belongs to the perspective and fisheye cameras)"),
        ("kind = \"orthographic\"\neye = [0, 0, 1]\ndirection = [0, 1, 0]\nfocal = 1\nview_height = 2".into(), "5:9: expected the orthographic camera's keys (kind, eye, direction or position, look_at; up, view_height), found \"focal\" (the focal distance belongs to the perspective camera)"),
        (format!("kind = \"panorama\"\n{at}\nview_height = 2"), "5:15: expected the panorama camera's keys (kind, eye, direction or position, look_at; up), found \"view_height\" (the view's size belongs to the orthographic camera)"),
        (format!("{at}\nfov = 40\nview_height = 2"), "5:15: expected the perspective camera's keys (kind, eye, direction, focal or position, look_at, fov; up, aperture, focus_distance), found \"view_height\" (the view's size belongs to the orthographic camera)"),
        (format!("kind = \"fisheye\"\n{at}\nfov = 400"), "5:7: expected a fisheye's field of view in degrees, greater than 0 and at most 360, found 400"),
        ("kind = \"orthographic\"\nposition = [0, 0, 1]\nlook_at = [0, 1, 1]\nview_height = 0".into(), "5:15: expected a number greater than 0, found 0"),
        ("kind = \"panorama\"\neye = [0, 0, 1]\nlook_at = [0, 1, 1]".into(), "4:11: expected either eye, direction or position, look_at, found keys of both"),
        ("kind = \"panorama\"\neye = [0, 0, 1]\ndirection = [0, 0, 0]".into(), "4:13: expected a view direction that is not zero (a look_at point other than the position)"),
    ];
    for (camera, want) in cases {
        let (path, code, err) = refusal(&dir, &camera);
        assert_eq!((code, err), (Some(2), format!("rta: {path}:{want}\n")), "[camera]\n{camera}");
    }
}

#[test]
fn every_kind_renders_the_same_bits_for_any_threads_and_split() {
    let dir = scratch("camera-bits");
    let spheres = [([1.0, 5.0, 1.5], 0.6), ([-2.0, 3.0, 0.5], 0.8), ([0.5, -4.0, 2.0], 0.7)];
    let with_floor = |camera: &str| {
        scene(camera, &spheres) + "\n[floor]\ncolour1 = [0.9, 0.9, 0.9]\ncolour2 = [0.2, 0.2, 0.3]\n\n[[light]]\nposition = [3, -2, 6]\nintensity = [40, 40, 40]\n"
    };
    let at = "position = [0, 0, 1.2]\nlook_at = [0, 1, 1]";
    for (kind, camera) in [
        ("orthographic", format!("kind = \"orthographic\"\n{at}\nview_height = 5")),
        ("panorama", format!("kind = \"panorama\"\n{at}")),
        ("fisheye", format!("kind = \"fisheye\"\n{at}\nfov = 220")),
    ] {
        let path = write(&dir, &format!("{kind}.toml"), &with_floor(&camera));
        let out = |name: &str| dir.join(format!("{kind}-{name}")).display().to_string();
        let render = |name: &str, more: &[&str]| {
            let base = [
                "render",
                &path,
                "-o",
                &out(name),
                "--width",
                "40",
                "--height",
                "26",
                "--spp",
                "4",
                "--stats",
                "--json",
            ];
            let o = rta(&[&base[..], more].concat());
            assert!(o.status.success(), "{kind}: {}", stderr(&o));
            // No sample went non-finite (the panorama's poles, the fisheye's rim).
            assert!(stderr(&o).contains("\"non_finite\": 0,"), "{kind}: {}", stderr(&o));
        };
        render("1.png", &["--threads", "1"]);
        render("2.png", &["--threads", "2"]);
        let bytes = |name: &str| std::fs::read(out(name)).unwrap_or_default();
        assert!(
            !bytes("1.png").is_empty() && bytes("1.png") == bytes("2.png"),
            "{kind}: 1 and 2 threads differ"
        );
        render("whole.exr", &[]);
        render("t0.exr", &["--tile", "0/2"]);
        render("t1.exr", &["--tile", "1/2"]);
        let o = rta(&["stitch", &out("t0.exr"), &out("t1.exr"), "-o", &out("st.exr")]);
        assert!(o.status.success(), "{kind}: {}", stderr(&o));
        let values = |name: &str| {
            read_exr(Path::new(&out(name)))
                .2
                .iter()
                .flatten()
                .map(|v| v.to_bits())
                .collect::<Vec<_>>()
        };
        assert_eq!(values("whole.exr"), values("st.exr"), "{kind}: the stitched tiles differ");
        println!("{kind}: 1 and 2 threads: the same PNG bytes; --tile 0/2 + 1/2 stitched: the same EXR values");
    }
}

#[test]
fn conversion_keeps_the_kind_in_toml_and_refuses_it_in_rta() {
    let dir = scratch("camera-convert");
    for camera in [
        "kind = \"orthographic\"\nposition = [0, -5, 1]\nlook_at = [0, 1, 1]\nup = [0.1, 0, 1]\nview_height = 3.5",
        "kind = \"panorama\"\neye = [0, -5, 1]\ndirection = [0, 1, 0.2]",
        "kind = \"fisheye\"\nposition = [0, -5, 1]\nlook_at = [0, 1, 1]\nfov = 270",
    ] {
        let path = write(&dir, "a.toml", &scene(camera, &[([0.0, 0.0, 1.0], 1.0)]));
        let copy = dir.join("b.toml").display().to_string();
        let o = rta(&["convert", &path, "-o", &copy]);
        assert!(o.status.success(), "{camera}: {}", stderr(&o));
        let check = |p: &str| stdout(&rta(&["check", "--json", p]));
        let camera_of = |json: String| json.split("\"objects\"").next().unwrap_or_default().split("\"camera\"").nth(1).unwrap_or_default().to_owned();
        let (a, b) = (camera_of(check(&path)), camera_of(check(&copy)));
        assert!(!a.is_empty() && a == b, "{camera}: {a} ≠ {b}");
        let kind = camera.split('"').nth(1).unwrap_or_default();
        assert!(a.contains(&format!("\"kind\": \"{kind}\"")), "{a}");
        let rta_file = dir.join("c.rta").display().to_string();
        let o = rta(&["convert", &path, "-o", &rta_file]);
        assert_eq!(o.status.code(), Some(2));
        let want = format!("  the {kind} camera (the format has the thesis's perspective one)\n");
        assert!(stderr(&o).contains(&want), "{}", stderr(&o));
        assert!(!Path::new(&rta_file).exists());
    }
}

#[test]
fn a_keyframed_camera_keeps_its_kind() {
    let text = scene(
        "kind = \"orthographic\"\nposition = [0, -5, 1]\nlook_at = [0, 0, 1]\nview_height = 3",
        &[([0.0, 0.0, 1.0], 1.0)],
    ) + "\n[animation]\nframes = 3\n\n[[animation.camera]]\nframe = 0\nposition = [0, -5, 1]\n\n[[animation.camera]]\nframe = 2\nposition = [4, -5, 1]\n";
    let loaded =
        rta::scene::toml_file::parse("anim.toml", &text, None).unwrap_or_else(|e| panic!("{e}"));
    let animation = loaded.animation.as_ref().unwrap_or_else(|| panic!("no animation"));
    let frame = animation.apply(&loaded.scene, 1);
    assert_eq!(frame.camera.projection, rta1::camera::Projection::Orthographic { height: 3.0 });
    assert_eq!(frame.camera.eye, glam::DVec3::new(2.0, -5.0, 1.0));
}

#[test]
fn the_mitsuba_twin_scales_the_orthographic_view_and_refuses_the_others_by_name() {
    let dir = scratch("camera-mitsuba");
    let at = "position = [0, 0, 1]\nlook_at = [0, 1, 1]";
    let path = write(
        &dir,
        "o.toml",
        &scene(&format!("kind = \"orthographic\"\n{at}\nview_height = 4"), &[]),
    );
    let xml = dir.join("o.xml").display().to_string();
    let o =
        rta(&["export", "--to", "mitsuba", &path, "-o", &xml, "--width", "120", "--height", "80"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Mitsuba's orthographic view is [−1, 1] × [−1/aspect, 1/aspect]: scaled by
    // 4 · 1.5 / 2 = 3 it is 6 wide and 4 tall.
    let text = std::fs::read_to_string(&xml).unwrap_or_default();
    assert!(text.contains("<sensor type=\"orthographic\">"), "{text}");
    assert!(text.contains("<transform name=\"to_world\"><scale x=\"3\" y=\"3\"/><lookat origin=\"0, 0, 1\" target=\"0, 1, 1\" up=\"0, 0, 1\"/></transform>"), "{text}");
    for kind in ["panorama", "fisheye"] {
        let path = write(&dir, "p.toml", &scene(&format!("kind = \"{kind}\"\n{at}"), &[]));
        let out = dir.join("p.xml");
        let o = rta(&["export", "--to", "mitsuba", &path, "-o", &out.display().to_string()]);
        assert_eq!((o.status.code(), stderr(&o)), (Some(2), format!("rta: rta export --to mitsuba: Mitsuba 3 has no {kind} camera (its sensors: perspective, thinlens, orthographic); export this scene --to povray, which has one\n")));
        assert!(!out.exists());
    }
}

#[test]
fn a_gltf_orthographic_camera_is_used() {
    let dir = scratch("camera-gltf");
    // One triangle 1 unit across (framed to 4 units: scale 4) and one orthographic
    // camera, ymag 0.5: a view 2 · 0.5 · 4 = 4 units tall.
    let positions: Vec<u8> = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    std::fs::write(dir.join("tri.bin"), &positions).unwrap_or_else(|e| panic!("{e}"));
    let gltf = r#"{"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1]}],
"nodes": [{"mesh": 0}, {"camera": 0, "translation": [0.5, 0.5, 3]}],
"cameras": [{"type": "orthographic", "orthographic": {"xmag": 0.75, "ymag": 0.5, "znear": 0.25, "zfar": 100}}],
"meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
"accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}],
"bufferViews": [{"buffer": 0, "byteLength": 36}],
"buffers": [{"byteLength": 36, "uri": "tri.bin"}]}"#;
    let path = write(&dir, "ortho.gltf", gltf);
    let o = rta(&["check", "--json", &path]);
    assert!(o.status.success(), "{}", stderr(&o));
    let json = stdout(&o);
    assert!(json.contains("\"camera\": {\"kind\": \"orthographic\", "), "{json}");
    assert!(json.contains("\"view_height\": 4}"), "{json}");
}
