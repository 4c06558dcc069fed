//! Bad input, clear errors: every malformed file under `tests/data/bad/` makes
//! `rta check` and `rta render` exit with 2 and one line `rta: path:line:col: …`, with no
//! panic, and the same stderr whatever `RUST_BACKTRACE` says. Resource limits are
//! checked before the work and name the flag that raises them.

use crate::support::{root, rta_command, scratch};
use std::process::Output;

fn run(args: &[&str], backtrace: &str) -> Output {
    let mut cmd = rta_command(args.iter().copied());
    cmd.env("RUST_BACKTRACE", backtrace);
    cmd.output().unwrap_or_else(|e| panic!("cannot start the child: {e}"))
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `path:line:col: ` at the start of the message, with line and col whole numbers ≥ 1.
fn has_location(msg: &str, path: &str) -> bool {
    let Some(rest) = msg.strip_prefix(&format!("rta: {path}:")) else { return false };
    let mut parts = rest.splitn(3, ':');
    let num = |s: Option<&str>| s.and_then(|s| s.parse::<u32>().ok()).is_some_and(|n| n >= 1);
    num(parts.next())
        && num(parts.next())
        && parts.next().is_some_and(|s| s.starts_with(" expected "))
}

#[test]
fn every_malformed_file_gives_path_line_col_and_exit_code_2() {
    let mut names: Vec<String> = std::fs::read_dir(root().join("tests/data/bad"))
        .map(|d| {
            d.filter_map(|e| e.ok()).map(|e| e.file_name().to_string_lossy().into_owned()).collect()
        })
        .unwrap_or_default();
    names.sort();
    assert!(names.len() >= 15, "expected the bad-input files, found {names:?}");
    let out = scratch("bad-input");
    let png = out.join("x.png").display().to_string();
    for name in &names {
        let path = format!("tests/data/bad/{name}");
        for args in [
            vec!["check", path.as_str()],
            vec!["render", path.as_str(), "-o", png.as_str(), "--width", "8", "--height", "6"],
        ] {
            let a = run(&args, "1");
            let b = run(&args, "0");
            let msg = stderr(&a);
            println!("{name:<22} {:?} {}", a.status.code(), msg.trim_end());
            assert_eq!(a.status.code(), Some(2), "{args:?}: {msg}");
            assert!(has_location(&msg, &path), "{args:?}: no path:line:col: {msg}");
            assert_eq!(msg.lines().count(), 1, "{args:?}: one line expected: {msg}");
            assert!(!msg.contains("panicked"), "{args:?}: {msg}");
            assert_eq!(msg, stderr(&b), "{args:?}: stderr depends on RUST_BACKTRACE");
        }
    }
    assert!(!out.join("x.png").exists(), "no image is written for bad input");
}

#[test]
fn some_messages_read_exactly_so() {
    let cases = [
        ("binary.rta", "rta: tests/data/bad/binary.rta:1:7: expected UTF-8 text, found the byte 0xFF\n"),
        ("crlf_colour.rta", "rta: tests/data/bad/crlf_colour.rta:7:10: expected sphere colour x (a number from 0 to 1), found \"1.5\"\n"),
        ("empty.rta", "rta: tests/data/bad/empty.rta:1:1: expected eye position x (a number), found end of file\n"),
        ("long_token.rta", "rta: tests/data/bad/long_token.rta:1:7: expected eye position z (a number), found \"9999999999999999999999999999999999999999\"…\n"),
    ];
    for (name, want) in cases {
        let o = run(&["check", &format!("tests/data/bad/{name}")], "1");
        assert_eq!(stderr(&o), want);
    }
}

#[test]
fn resource_limits_are_checked_up_front_and_name_their_flag() {
    let dir = scratch("limits");
    let scene = dir.join("three.rta");
    let text = "0 -10 2\n0 1 0\n1\n0\n0\n3\n 0 0 1 1 1 1 1 0\n 2 0 1 1 1 1 1 0\n 4 0 1 1 1 1 1 0\n1\n 0 0 9 9 9 9 0\n1 1 1\n0 0 0\n0.2 0.2 0.2\n1 1 1\n0 0 1\n";
    let _ = std::fs::write(&scene, text);
    let scene = scene.display().to_string();
    let png = dir.join("x.png").display().to_string();
    let cases: [(&[&str], &str); 6] = [
        (&["check", &scene, "--max-objects", "2"], "--max-objects"),
        (&["check", &scene, "--max-scene-bytes", "10"], "--max-scene-bytes"),
        (
            &[
                "render",
                &scene,
                "-o",
                &png,
                "--width",
                "5000",
                "--height",
                "5000",
                "--max-pixels",
                "1000000",
            ],
            "--max-pixels",
        ),
        (&["render", &scene, "-o", &png, "--width", "40000"], "--width"),
        (&["render", &scene, "-o", &png, "--max-depth", "257"], "--max-depth"),
        (
            &["render", &scene, "-o", &png, "--checkpoint", &png, "--checkpoint-every", "1e300"],
            "--checkpoint-every",
        ),
    ];
    for (args, flag) in cases {
        let o = run(args, "1");
        let msg = stderr(&o);
        println!("{flag:<18} {}", msg.lines().next().unwrap_or_default());
        assert_eq!(o.status.code(), Some(2), "{args:?}: {msg}");
        assert!(msg.contains(flag), "{args:?}: the message should name {flag}: {msg}");
    }
    let o = run(&["check", &scene, "--max-objects", "2"], "1");
    assert_eq!(
        stderr(&o),
        format!("rta: {scene}:6:1: number of spheres 3 brings the scene to 3 primitives and lamps, over the limit of 2 (raise it with --max-objects)\n")
    );
    let o = run(&["check", &scene, "--max-objects", "4"], "1");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

/// The new shapes', CSG's and textures' refusals, word for word (the files are among
/// `tests/data/bad/`, so they also pass the test above; those in `tests/data/bad_keys/`
/// are an unknown or missing key, whose message is not an "expected …").
#[test]
fn shapes_and_csg_are_refused_word_for_word() {
    let cases = [
        ("csg_open_operand.toml", "13:8: expected a closed solid as an operand (sphere, ellipsoid, cylinder (infinite, or finite with caps), box, torus, cone with caps, union, merge, intersection, difference), found \"disc\""),
        ("csg_operand_material.toml", "15:12: expected no \"material\" in an operand (an operand takes the material, model and velocity of its CSG object)"),
        ("torus_minor.toml", "10:9: expected a minor radius below the major radius (1), found 1.5"),
        ("box_inverted.toml", "9:7: expected max above min ([0, 0, 0]) on every axis, found [1, -1, 1]"),
        ("placement_twice.toml", "11:13: expected either matrix or translate, rotate and scale, not both"),
        ("texture_pattern.toml", "16:11: expected a pattern (checker, marble, wood, granite), found \"bozo\""),
        ("texture_colour.toml", "17:10: expected three numbers from 0 to 1 [r, g, b], found 2 in it"),
        ("texture_size.toml", "18:8: expected a number greater than 0, found 0"),
        ("texture_turbulence.toml", "18:14: expected no turbulence for a granite texture (marble and wood take it)"),
        ("texture_turbulence_negative.toml", "18:14: expected a number of at least 0, found -1"),
        ("../bad_keys/texture_key.toml", "18:1: unknown key \"rings\"; allowed keys here: pattern, colour, size, turbulence"),
        ("../bad_keys/texture_no_pattern.toml", "15:1: missing key \"pattern\""),
        ("texture_not_table.toml", "15:11: expected a table, found string \"marble\""),
    ];
    for (name, want) in cases {
        let path = format!("tests/data/bad/{name}");
        let o = run(&["check", &path], "0");
        assert_eq!(o.status.code(), Some(2), "{name}");
        assert_eq!(stderr(&o), format!("rta: {path}:{want}\n"));
    }
}
