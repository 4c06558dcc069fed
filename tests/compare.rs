//! `rta compare`: the files it writes, and its input errors.

#![allow(clippy::unwrap_used)]

use std::process::ExitCode;

fn run(args: &[&str]) -> ExitCode {
    rta::main_with_args(std::iter::once("rta").chain(args.iter().copied()))
}

#[test]
fn compare_writes_the_csv_table_contact_sheet_and_plots() {
    let dir = std::env::temp_dir().join(format!("rta-compare-{}", std::process::id()));
    let out = dir.to_str().unwrap();
    let code = run(&[
        "compare",
        "--models",
        "thesis,pathtrace",
        "--spp",
        "1,4,16",
        "--runs",
        "2",
        "--reference",
        "pathtrace:256",
        "--width",
        "24",
        "--height",
        "16",
        "--threads",
        "2",
        "--out",
        out,
    ]);
    assert_eq!(code, ExitCode::SUCCESS);
    let csv = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "model,spp,run,seed,seconds,rays,rmse,relmse");
    assert_eq!(lines.len(), 1 + 2 * 3 * 2, "a line per model, spp and run");
    // The reference's own model converges towards it: relMSE falls with spp.
    let rel = |spp: &str| -> f64 {
        let v: Vec<f64> = lines
            .iter()
            .filter(|l| l.starts_with(&format!("pathtrace,{spp},")))
            .map(|l| l.rsplit(',').next().unwrap().parse::<f64>().unwrap())
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    assert!(
        rel("16") < rel("4") && rel("4") < rel("1"),
        "relMSE {} {} {}",
        rel("1"),
        rel("4"),
        rel("16")
    );
    let md = std::fs::read_to_string(dir.join("results.md")).unwrap();
    assert!(md.contains("| pathtrace | 16 |") && md.contains("| thesis | 1 |"));
    for f in [
        "contact.png",
        "relmse_vs_time.png",
        "relmse_vs_time.svg",
        "rmse_vs_time.svg",
        "rmse_vs_time.png",
        "reference.exr",
        "reference.png",
        "pathtrace_16spp.png",
        "images/thesis_4_1.exr",
    ] {
        assert!(dir.join(f).metadata().map(|m| m.len() > 100).unwrap_or(false), "{f} written");
    }
    // The plots say what they show: a title, both axes and a legend entry per model.
    let svg = std::fs::read_to_string(dir.join("rmse_vs_time.svg")).unwrap();
    for t in [
        ">RMSE against render time: the default scene, 24×16</text>",
        ">render time (s)</text>",
        ">RMSE (mean over 2 run(s); bars: smallest to largest)</text>",
        ">thesis</text>",
        ">pathtrace</text>",
    ] {
        assert!(svg.contains(t), "{t} in the SVG plot");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_malformed_reference_is_an_input_error() {
    let dir = std::env::temp_dir().join(format!("rta-compare-bad-{}", std::process::id()));
    let code = run(&["compare", "--reference", "pathtrace", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, ExitCode::from(2));
    let code = run(&["compare", "--models", "thesis,nosuch", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, ExitCode::from(2));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn compare_puts_each_antialiasing_method_beside_the_models() {
    let dir = std::env::temp_dir().join(format!("rta-compare-aa-{}", std::process::id()));
    let out = dir.to_str().unwrap();
    let code = run(&[
        "compare",
        "--models",
        "thesis",
        "--aa",
        "none,adaptive,cone,jitter:4,jitter:16",
        "--reference",
        "thesis:256",
        "--width",
        "32",
        "--height",
        "24",
        "--threads",
        "2",
        "--out",
        out,
    ]);
    assert_eq!(code, ExitCode::SUCCESS);
    let csv = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "model,aa,spp,run,seed,seconds,rays,rmse,relmse");
    let methods: Vec<&str> = lines[1..].iter().map(|l| l.split(',').nth(1).unwrap()).collect();
    assert_eq!(methods, ["none", "adaptive", "cone", "jitter:4", "jitter:16"]);
    let field = |m: &str, k: usize| -> f64 {
        let l = lines.iter().find(|l| l.starts_with(&format!("thesis,{m},"))).unwrap();
        l.split(',').nth(k).unwrap().parse().unwrap()
    };
    // Against the 256-sample reference of the same model, 16 jittered samples beat one
    // ray, and so do adaptive supersampling and cones; jitter:N takes N camera rays.
    let rmse = |m: &str| field(m, 7);
    for m in ["adaptive", "cone", "jitter:16"] {
        assert!(rmse(m) < rmse("none"), "{m}: {} against none {}", rmse(m), rmse("none"));
    }
    assert_eq!(field("jitter:4", 2), 4.0);
    assert!(field("jitter:16", 6) > 3.0 * field("jitter:4", 6), "rays grow with N");
    let md = std::fs::read_to_string(dir.join("results.md")).unwrap();
    assert!(md.contains("| model | aa | rays/pixel | time (s) | rays | Mrays/s | RMSE | relMSE |"));
    for m in ["none", "adaptive", "cone", "jitter:4", "jitter:16"] {
        assert!(md.contains(&format!("| thesis | {m} | ")), "{m} in the table");
    }
    let svg = std::fs::read_to_string(dir.join("rmse_vs_time.svg")).unwrap();
    for t in [">thesis none</text>", ">thesis cone</text>", ">thesis jitter:16</text>"] {
        assert!(svg.contains(t), "{t} in the SVG plot");
    }
    for f in ["contact.png", "rmse_vs_time.png", "thesis_cone.png", "images/thesis_jitter16_0.exr"]
    {
        assert!(dir.join(f).metadata().map(|m| m.len() > 100).unwrap_or(false), "{f} written");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn compare_refuses_an_unknown_antialiasing_method_before_rendering() {
    let dir = std::env::temp_dir().join(format!("rta-compare-aa-bad-{}", std::process::id()));
    let out = dir.to_str().unwrap();
    for (flags, want) in [
        (
            &["--aa", "none,jitter:0"][..],
            "error: invalid value 'jitter:0' for '--aa <METHODS>': expected none, adaptive, cone or jitter:N (N from 1 to 65536), found \"jitter:0\"\n\nFor more information, try '--help'.\n",
        ),
        (
            &["--aa", "supersample"][..],
            "error: invalid value 'supersample' for '--aa <METHODS>': expected none, adaptive, cone or jitter:N (N from 1 to 65536), found \"supersample\"\n\nFor more information, try '--help'.\n",
        ),
        (
            &["--aa", "cone", "--spp", "4"][..],
            "error: the argument '--aa <METHODS>' cannot be used with '--spp <SPP>'\n\nUsage: rta-under-test compare --output <OUT> --aa <METHODS> [SCENE]\n\nFor more information, try '--help'.\n",
        ),
    ] {
        let o = crate::support::rta(&[&["compare", "--out", out], flags].concat());
        assert_eq!(o.status.code(), Some(2), "{flags:?}");
        assert_eq!(crate::support::stderr(&o), want, "{flags:?}");
        assert!(!dir.exists(), "{flags:?}: nothing written");
    }
}
