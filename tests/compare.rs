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
