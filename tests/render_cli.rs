//! `rta render` and `rta check` as a user runs them.

use super::support::{read_exr, rta, scratch, stderr, stdout, write};

#[test]
fn render_without_a_scene_writes_the_default_scene() {
    let dir = scratch("default");
    let out = dir.join("out.png");
    let o = rta(&["render", "-o", &out.display().to_string(), "--width", "160", "--height", "120"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (w, h, px) = super::support::read_png(&out);
    assert_eq!((w, h), (160, 120));
    let distinct: std::collections::HashSet<_> = px.iter().collect();
    assert!(distinct.len() > 1000, "a real picture has many colours, got {}", distinct.len());
}

#[test]
fn one_and_two_threads_give_the_same_bytes_in_png_and_exr() {
    let dir = scratch("threads");
    for ext in ["png", "exr", "ppm"] {
        let mut outputs = Vec::new();
        for threads in ["1", "2"] {
            let out = dir.join(format!("t{threads}.{ext}"));
            let o = rta(&[
                "render",
                "-o",
                &out.display().to_string(),
                "--width",
                "96",
                "--height",
                "64",
                "--spp",
                "4",
                "--seed",
                "7",
                "--threads",
                threads,
            ]);
            assert!(o.status.success(), "{}", stderr(&o));
            outputs.push(std::fs::read(&out).unwrap_or_default());
        }
        assert!(!outputs[0].is_empty());
        assert!(outputs[0] == outputs[1], "{ext}: --threads 1 and --threads 2 differ");
    }
}

#[test]
fn the_seed_moves_the_jittered_samples() {
    let dir = scratch("seed");
    let mut outputs = Vec::new();
    for seed in ["1", "2"] {
        let out = dir.join(format!("s{seed}.exr"));
        let o = rta(&[
            "render",
            "-o",
            &out.display().to_string(),
            "--width",
            "48",
            "--height",
            "32",
            "--spp",
            "4",
            "--seed",
            seed,
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        outputs.push(std::fs::read(&out).unwrap_or_default());
    }
    assert!(outputs[0] != outputs[1]);
}

#[test]
fn a_camera_looking_straight_up_or_down_gives_a_finite_image() {
    let dir = scratch("up");
    for (name, eye, dir_v) in [("up", "0 0 1", "0 0 1"), ("down", "0 0 6", "0 0 -1")] {
        let scene = format!("{eye}\n{dir_v}\n1\n0\n0\n1  0.5 0.5 4  1 0 0  1  0\n1  3 3 9  50 50 50  0\n1 1 1  0 0 0  0.2 0.2 0.2  0.9 0.9 0.9  0.1 0.2 0.8\n");
        let path = write(&dir, &format!("{name}.rta"), &scene);
        let out = dir.join(format!("{name}.exr"));
        let o = rta(&[
            "render",
            &path,
            "-o",
            &out.display().to_string(),
            "--width",
            "40",
            "--height",
            "30",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let (_, _, px) = read_exr(&out);
        assert!(px.iter().flatten().all(|v| v.is_finite()), "{name}: non-finite pixel");
        let distinct: std::collections::HashSet<_> =
            px.iter().map(|p| p.map(f32::to_bits)).collect();
        assert!(distinct.len() > 2, "{name}: the image shows something");
    }
}

#[test]
fn stats_of_a_diffuse_only_scene_show_no_reflection_or_refraction_rays() {
    let dir = scratch("stats");
    let scene = "0 -8 2  0 1 -0.1  1.2\n1  -2 3 0  0.8 0.8 0.2  0.5  0\n1  2 2 1  0.2 0.8 0.2  1 0.5 0.8  2\n1  0 0 1  0.8 0.2 0.2  1  0\n2  5 -5 9  100 100 100  0   -5 -5 9  50 50 50  0\n1 1 1  0 0 0  0.2 0.2 0.2  0.9 0.9 0.9  0.1 0.2 0.8\n";
    let path = write(&dir, "diffuse.rta", scene);
    let out = dir.join("d.png").display().to_string();
    let o = rta(&["render", &path, "-o", &out, "--width", "64", "--height", "48", "--stats"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    println!("{e}");
    assert!(e.contains("camera 3072  shadow "), "{e}");
    assert!(e.contains("  reflection 0  refraction 0  total "), "{e}");
    // And the default scene, which has mirrors and glass, does trace them.
    let o = rta(&["render", "-o", &out, "--width", "64", "--height", "48", "--stats"]);
    let e = stderr(&o);
    assert!(!e.contains("reflection 0 ") && !e.contains("refraction 0 "), "{e}");
}

#[test]
fn a_bad_scene_exits_2_with_its_position_and_keeps_the_old_image() {
    let dir = scratch("bad");
    let path =
        write(&dir, "bad.rta", "0 -8 2\n0 1 0\n1\n0 0\n1\n  0 0 1   0.5 0.5 0.5   abc   0\n");
    let out = dir.join("keep.png");
    std::fs::write(&out, b"previous image").unwrap_or_default();
    let o = rta(&["render", &path, "-o", &out.display().to_string()]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        stderr(&o),
        format!("rta: {path}:6:25: expected sphere radius (a number), found \"abc\"\n")
    );
    assert_eq!(std::fs::read(&out).unwrap_or_default(), b"previous image");
}

#[test]
fn an_unknown_output_format_or_model_is_an_input_error() {
    let o = rta(&["render", "-o", "x.jpg"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        stderr(&o),
        "rta: x.jpg: unknown image format; known extensions: .png, .exr, .ppm, .hdr\n"
    );
    let o = rta(&["render", "-o", "x.png", "--model", "nonesuch"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o)
            .starts_with("rta: unknown illumination model \"nonesuch\"; known models: thesis"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_bad_flag_exits_2() {
    for args in [
        &["render", "--width", "0"][..],
        &["render", "--spp", "x"],
        &["render", "--max-depth", "100000"],
        &["frobnicate"],
    ] {
        let o = rta(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn an_unwritable_output_exits_2_before_any_work_without_a_panic() {
    let o = rta(&["render", "-o", "/nonexistent-dir/x.png", "--width", "8", "--height", "8"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        stderr(&o),
        "rta: /nonexistent-dir/x.png: cannot write the output: the directory /nonexistent-dir does not exist\n"
    );
}

#[test]
fn check_prints_a_summary_with_what_the_scene_needs() {
    let o = rta(&["check", "scenes/default.rta"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(s.starts_with("scenes/default.rta: ok\ncamera    eye (0, -12, 4.5)"), "{s}");
    assert!(s.contains("objects   1 cylinders, 1 ellipsoids, 4 spheres\n"), "{s}");
    assert!(
        s.contains("surfaces  1 diffuse, 1 mirror, 2 highlight, 1 mixed, 1 transparent\n"),
        "{s}"
    );
    assert!(s.contains("lamps     2\n"), "{s}");
    assert!(
        s.contains("needs     reflection yes, refraction yes, highlights yes, visible lamps no\n"),
        "{s}"
    );
    let o = rta(&["check", "scenes/sparc.rta"]);
    assert!(stdout(&o).contains("objects   0 cylinders, 0 ellipsoids, 2 spheres\n"));
}
