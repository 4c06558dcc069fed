//! The everyday conventions: `rta diff` (its numbers are `rta compare`'s for the same
//! pair; exit 1 above `--threshold`; FLIP said to be missing when it is), `rta check`'s
//! warnings, mesh bounds and `--json`, `--stats --json`, `-q`, short flags, compare's
//! `-o`.

#![allow(clippy::unwrap_used)]

use crate::support::{rta, scratch, stderr, stdout};

#[test]
fn rta_diff_gives_the_numbers_rta_compare_gives_for_the_same_pair() {
    let dir = scratch("diff-compare");
    let path = |n: &str| dir.join(n).to_str().unwrap().to_owned();
    let o = rta(&[
        "render",
        "scenes/default.rta",
        "-W",
        "160",
        "-H",
        "120",
        "-s",
        "16",
        "-o",
        &path("ref.exr"),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = rta(&[
        "compare",
        "scenes/default.rta",
        "--models",
        "thesis",
        "--spp",
        "4",
        "--reference-image",
        &path("ref.exr"),
        "-o",
        &path("cmp"),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.join("cmp/results.csv")).unwrap();
    let row: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    let (rmse, relmse) = (row[6], row[7]);

    let o = rta(&[
        "diff",
        &path("cmp/thesis_4spp.exr"),
        &path("ref.exr"),
        "--heatmap",
        &path("heat.png"),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    let value = |key: &str| -> f64 {
        let line = text.lines().find(|l| l.starts_with(key)).unwrap();
        line[key.len()..].split_whitespace().next().unwrap().parse().unwrap()
    };
    assert_eq!(format!("{:.6e}", value("RMSE")), rmse, "{text}");
    assert_eq!(format!("{:.6e}", value("relMSE")), relmse, "{text}");
    let psnr = 10.0 * (1.0 / (value("RMSE") * value("RMSE"))).log10();
    assert!((value("PSNR") - psnr).abs() < 1e-3, "{text}");
    let flip = text.lines().find(|l| l.starts_with("FLIP")).unwrap();
    let importable = std::process::Command::new("python3")
        .args(["-c", "import numpy, flip_evaluator"])
        .status()
        .is_ok_and(|s| s.success());
    if importable {
        assert!(flip["FLIP".len()..].trim().parse::<f64>().is_ok(), "{flip}");
    } else {
        assert_eq!(flip, "FLIP    not computed: the python module flip_evaluator is not importable (pip install flip-evaluator numpy)");
    }
    let (w, h, _) = crate::support::read_png(&dir.join("heat.png"));
    assert_eq!((w, h), (160, 120));

    // Above the threshold: exit 1, naming the metric.
    let o = rta(&[
        "diff",
        &path("cmp/thesis_4spp.exr"),
        &path("ref.exr"),
        "--threshold",
        "1e-9",
        "--metric",
        "rmse",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(
        stderr(&o),
        format!("rta: RMSE {} is above the threshold 0.000000001\n", value("RMSE"))
    );
    let o = rta(&["diff", &path("ref.exr"), &path("ref.exr"), "--threshold", "0"]);
    assert_eq!(o.status.code(), Some(0), "an image equals itself: {}", stderr(&o));
}

#[test]
fn a_failed_compare_leaves_no_directory_behind() {
    let dir = scratch("compare-fail");
    let out = dir.join("out");
    let o = rta(&["compare", "no-such.rta", "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let o = rta(&[
        "compare",
        "scenes/default.rta",
        "--models",
        "no-such-model",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "--out is still accepted: {}", stderr(&o));
    assert!(!out.exists());
}

#[test]
fn rta_check_warns_about_no_lights_and_prints_mesh_bounds_and_json() {
    let dir = scratch("check-warn");
    let scene = crate::support::write(
        &dir,
        "dark.toml",
        "[camera]\neye = [0, -5, 1]\ndirection = [0, 1, 0]\nfocal = 1\n[[object]]\nkind = \"sphere\"\ncentre = [0, 0, 1]\nradius = 1\n",
    );
    let o = rta(&["check", &scene]);
    assert_eq!(o.status.code(), Some(0));
    assert!(
        stdout(&o).ends_with(
            "warning   no lights: only the ambient light and the sky will show (add a [[light]])\n"
        ),
        "{}",
        stdout(&o)
    );
    // An area light is a light: the Cornell box with its quad light gets no warning.
    let o = rta(&["check", "scenes/cornell-area.toml"]);
    assert!(!stdout(&o).contains("no lights"), "{}", stdout(&o));
    let o = rta(&["check", "scenes/mesh.toml"]);
    let mesh = stdout(&o).lines().find(|l| l.starts_with("mesh ")).unwrap().to_owned();
    // The bunny scaled by 0.3 and rotated: a little under 3 units each way.
    assert!(mesh.starts_with("mesh      object 0: bounds ("), "{mesh}");
    assert!(!stdout(&o).contains("warning"), "{}", stdout(&o));
    let o = rta(&["check", "--json", &scene]);
    let json = stdout(&o);
    assert!(json.starts_with(&format!("{{\"scene\": \"{scene}\", \"ok\": true, ")), "{json}");
    assert!(json.contains("\"warnings\": [\"no lights: "), "{json}");
    assert!(json.contains("\"objects\": {\"sphere\": 1}"), "{json}");
}

#[test]
fn quiet_stats_json_and_short_flags() {
    let dir = scratch("quiet");
    let out = dir.join("q.png");
    let o = rta(&[
        "render",
        "-q",
        "-W",
        "20",
        "-H",
        "10",
        "-s",
        "2",
        "-j",
        "1",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(stderr(&o), "");
    assert_eq!(crate::support::read_png(&out).0, 20);
    let o =
        rta(&["render", "-W", "20", "-H", "10", "--stats", "--json", "-o", out.to_str().unwrap()]);
    let json = stderr(&o);
    assert!(json.starts_with("{\"rays\": {\"camera\": 200, "), "{json}");
    assert!(json.contains("\"pixels\": 200, "), "{json}");
    let o = rta(&["render", "-v", "-W", "20", "-H", "10", "-o", out.to_str().unwrap()]);
    assert!(
        stderr(&o).starts_with("rta: rendering 20×10 at 1 spp, depth 5, model thesis, seed 0, to "),
        "{}",
        stderr(&o)
    );
    assert!(stderr(&o).contains("\nrta: plan: reflection "), "{}", stderr(&o));
}

#[test]
fn the_povray_twin_of_a_sphere_lamp_glows_without_ambient_and_its_header_names_the_file() {
    let dir = scratch("povray-lamp");
    let scene = crate::support::write(
        &dir,
        "lamp.toml",
        "ambient = [0, 0, 0]\n[camera]\neye = [0, -5, 1]\ndirection = [0, 1, 0]\nfocal = 1\n[[light]]\nkind = \"sphere\"\nposition = [0, 0, 1]\nradius = 0.5\nintensity = [4, 4, 4]\n",
    );
    let out = dir.join("my-lamp.pov");
    let o = rta(&[
        "export",
        "--to",
        "povray",
        &scene,
        "-o",
        out.to_str().unwrap(),
        "--width",
        "64",
        "--height",
        "48",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.contains("ambient_light <0, 0, 0>") || text.contains("ambient_light rgb <0, 0, 0>"),
        "{text}"
    );
    // Ambient 1 times ambient_light 0 is black: the lamp's sphere emits instead.
    assert!(text.contains("finish { ambient 0 emission 1 diffuse 0 } no_shadow"), "{text}");
    assert!(
        text.lines()
            .nth(1)
            .unwrap()
            .starts_with("// Render: povray +Imy-lamp.pov +Omy-lamp.png +W64 +H48"),
        "{text}"
    );
}
