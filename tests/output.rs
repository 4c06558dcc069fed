//! `rta render`'s output: the path is checked before the scene is read (exact
//! messages, exit 2, nothing left behind); `-o -` writes to standard output, `-` as the
//! scene reads standard input, a file without an extension is recognised by its
//! content; 16-bit PNG, an alpha channel where the sky does not show, the render
//! settings in an EXR's header, Radiance `.hdr`.

#![allow(clippy::unwrap_used)]

use crate::support::{read_exr, rta, rta_command, scratch, stderr};
use std::io::Write;
use std::process::Stdio;

const SMALL: [&str; 4] = ["--width", "32", "--height", "24"];

#[test]
fn a_bad_output_path_is_reported_before_the_scene_is_read() {
    let dir = scratch("output-probe");
    let d = dir.display();
    // The scene does not exist: an error about the output proves it came first.
    for (out, message) in [
        (format!("{d}/missing/x.png"), format!("rta: {d}/missing/x.png: cannot write the output: the directory {d}/missing does not exist\n")),
        (format!("{d}"), format!("rta: {d}: cannot write the output: it is a directory\n")),
        (format!("{d}/x.jpg"), format!("rta: {d}/x.jpg: unknown image format; known extensions: .png, .exr, .ppm, .hdr\n")),
        ("-".to_owned(), "rta: -o -: standard output has no extension; give the format with --format (png, exr, ppm, hdr)\n".to_owned()),
        (format!("{d}/x.ppm"), "rta: --alpha: .ppm has no alpha channel (use .png or .exr)\n".to_owned()),
    ] {
        let alpha = if out.ends_with(".ppm") { "--alpha" } else { "--stats" };
        let o = rta(&["render", "no-such-scene.rta", "-o", &out, alpha]);
        assert_eq!(o.status.code(), Some(2), "{out}");
        assert_eq!(stderr(&o), message);
    }
    let o = rta(&["render", "no-such-scene.rta", "-o", "/proc/x.png"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).starts_with("rta: /proc/x.png: cannot write the output in /proc: "),
        "{}",
        stderr(&o)
    );
    let o = rta(&["render", "no-such-scene.rta", "-o", &format!("{d}/x.exr"), "--bit-depth", "16"]);
    assert_eq!(
        stderr(&o),
        format!("rta: --bit-depth 16: only .png has 16-bit channels ({d}/x.exr is .exr)\n")
    );
    // The probe leaves nothing behind.
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
}

#[test]
fn dash_is_standard_output_and_standard_input() {
    let dir = scratch("output-dash");
    let file = dir.join("a.ppm");
    let o = rta(
        &[&["render", "scenes/default.rta", "-o", file.to_str().unwrap()][..], &SMALL].concat()
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = rta(
        &[&["render", "scenes/default.rta", "-o", "-", "--format", "ppm"][..], &SMALL].concat()
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(o.stdout, std::fs::read(&file).unwrap(), "-o - writes the same bytes as a file");

    let scene = std::fs::read(crate::support::root().join("scenes/default.toml")).unwrap();
    let mut child =
        rta_command([&["render", "-", "-o", "-", "--format", "ppm"][..], &SMALL].concat())
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
    child.stdin.take().unwrap().write_all(&scene).unwrap();
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(o.stdout, std::fs::read(&file).unwrap(), "the TOML twin read from stdin");
}

#[test]
fn a_scene_file_without_an_extension_is_recognised_by_its_content() {
    let dir = scratch("output-sniff");
    let root = crate::support::root();
    std::fs::copy(root.join("tests/data/bunny.mtl"), dir.join("bunny.mtl")).unwrap();
    for (file, kind) in [
        ("scenes/default.rta", "rta"),
        ("scenes/default.toml", "toml"),
        ("tests/data/bunny.obj", "obj"),
        ("tests/data/Box.gltf", "gltf"),
    ] {
        let bytes = std::fs::read(root.join(file)).unwrap();
        assert_eq!(rta::scene::sniff(&bytes), kind, "{file}");
        let plain = dir.join(kind);
        std::fs::write(&plain, &bytes).unwrap();
        let a = rta::scene::load(Some(&plain)).unwrap();
        assert_eq!(a, rta::scene::load(Some(&root.join(file))).unwrap(), "{file}");
    }
}

#[test]
fn sixteen_bit_png_alpha_exr_attributes_and_hdr() {
    let dir = scratch("output-formats");
    let out = |name: &str| dir.join(name).to_str().unwrap().to_owned();
    let run = |extra: &[&str]| {
        let o = rta(&[&["render", "scenes/default.rta"][..], &SMALL, extra].concat());
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    };
    run(&["-o", &out("a.exr"), "--spp", "4", "--seed", "7"]);
    run(&["-o", &out("a8.png")]);
    run(&["-o", &out("a16.png"), "--bit-depth", "16"]);
    run(&["-o", &out("alpha.png"), "--alpha"]);
    run(&["-o", &out("a.hdr")]);
    run(&["-o", &out("b.exr")]);

    let p8 = image::open(out("a8.png")).unwrap().into_rgb8();
    let p16 = match image::open(out("a16.png")).unwrap() {
        image::DynamicImage::ImageRgb16(p) => p,
        other => panic!("expected 16-bit RGB, found {:?}", other.color()),
    };
    for (a, b) in p8.pixels().zip(p16.pixels()) {
        for c in 0..3 {
            assert!((f64::from(b[c]) / 257.0 - f64::from(a[c])).abs() <= 0.5 + 1e-9);
        }
    }

    // The default scene's top row is sky, its bottom row floor.
    let alpha = image::open(out("alpha.png")).unwrap().into_rgba8();
    assert_eq!(alpha.get_pixel(16, 0)[3], 0);
    assert_eq!(alpha.get_pixel(16, 23)[3], 255);
    assert_eq!(
        alpha.pixels().map(|p| [p[0], p[1], p[2]]).collect::<Vec<_>>(),
        p8.pixels().map(|p| p.0).collect::<Vec<_>>()
    );

    let exr = std::fs::read(out("a.exr")).unwrap();
    let has = |b: &[u8]| exr.windows(b.len()).any(|w| w == b);
    assert!(has(b"rta:settings\0string\0"), "the settings attribute");
    for line in ["version=", "scene=scenes/default.rta\n", "model=thesis\n", "spp=4\n", "seed=7\n"]
    {
        assert!(has(line.as_bytes()), "{line} missing");
    }

    let (_, _, linear) = read_exr(&dir.join("b.exr"));
    let hdr = image::open(out("a.hdr")).unwrap().into_rgb32f();
    for (h, e) in hdr.pixels().zip(&linear) {
        for c in 0..3 {
            // RGBE keeps 8 bits of mantissa of the largest channel.
            let m = e.iter().copied().fold(0.0, f32::max);
            assert!((h[c] - e[c]).abs() <= m / 128.0 + 1e-6, "{h:?} vs {e:?}");
        }
    }
}
