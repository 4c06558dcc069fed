//! Material parameters reach the models: for every (key, model) that `rta models
//! --params` marks "used", a sphere rendered with two values of the key differs in the
//! direction the key means (higher `shininess` → fewer highlight pixels, higher `kd` →
//! brighter, …); for every "ignored" pair the warning is asserted word for word, and
//! `--strict` turns it into an input error; the table in `scenes/README.md` is the one
//! the models declare.

use crate::support::{rta, scratch, stderr, stdout, write};
use rta::material_keys::{table, used_by};
use rta::render::{render, Settings};
use rta1::illum::{create, names};
use rta1::scene::material::KEYS;
use rta2::image::ImageSink;

/// A grey sphere in front of the eye, one lamp up and to the left, a little ambient
/// light and a black sky; `material` is the body of the sphere's `[material.m]` table.
fn scene_text(material: &str) -> String {
    scene_text_in(material, 0.0)
}

/// [`scene_text`] under a sky of grey level `sky` (for mirrors and glass to show).
fn scene_text_in(material: &str, sky: f64) -> String {
    format!(
        r#"ambient = [0.1, 0.1, 0.1]

[camera]
eye = [0, -6, 0]
direction = [0, 1, 0]
focal = 1.2

[sky]
kind = "constant"
colour = [{sky}, {sky}, {sky}]

[material.m]
{material}

[[object]]
kind = "sphere"
centre = [0, 0, 0]
radius = 1.5
material = "m"

[[light]]
position = [-4, -6, 5]
intensity = [60, 60, 60]
"#
    )
}

/// The sphere with `material` under the black sky, rendered by `model` at 64 × 48, one
/// sample per pixel: each pixel's r + g + b.
fn render_with(model: &str, material: &str) -> Vec<f64> {
    render_in(model, material, 0.0)
}

/// [`render_with`] under a sky of grey level `sky`.
fn render_in(model: &str, material: &str, sky: f64) -> Vec<f64> {
    let loaded = rta::scene::toml_file::parse("params.toml", &scene_text_in(material, sky), None)
        .unwrap_or_else(|e| panic!("{e}"));
    let m = create(model).unwrap_or_else(|e| panic!("{e}"));
    // The path tracer's estimate needs samples for a parameter's effect to stand above its
    // noise; the other models are exact at one sample.
    let spp = if model == "pathtrace" { 16 } else { 1 };
    let s = Settings { width: 64, height: 48, spp, threads: Some(2), ..Settings::default() };
    let mut image = ImageSink::new();
    render(&loaded.scene, m.as_ref(), &s, &mut image).unwrap_or_else(|e| panic!("{e}"));
    image.pixels.iter().map(|p| p.iter().map(|&c| f64::from(c)).sum()).collect()
}

/// The sum of every pixel. Two renders of one scene differ only where the sphere is (the
/// renders are deterministic), so a difference of 1 is far above any rounding.
fn total(image: &[f64]) -> f64 {
    image.iter().sum()
}

fn peak(image: &[f64]) -> f64 {
    image.iter().copied().fold(0.0, f64::max)
}

/// Pixels where `image` exceeds `base` (the same scene without the lobe) by more than
/// `threshold`: the highlight.
fn above(image: &[f64], base: &[f64], threshold: f64) -> usize {
    image.iter().zip(base).filter(|(a, b)| *a - *b > threshold).count()
}

/// The models that read `key`, checked against the list a test expects: a model that
/// starts (or stops) reading a key must be tested (or its warning asserted).
fn readers(key: &str, expected: &[&str]) -> Vec<&'static str> {
    let got: Vec<&'static str> =
        names().into_iter().filter(|m| used_by(m).contains(&key)).collect();
    assert_eq!(got, expected, "models that read \"{key}\"");
    got
}

/// Renders `model` with the materials `lo` and `hi` under a sky of grey level `sky` and
/// asserts that `hi` makes the brighter image; returns both totals.
fn brighter(model: &str, sky: f64, lo: &str, hi: &str) -> (f64, f64) {
    let (a, b) = (total(&render_in(model, lo, sky)), total(&render_in(model, hi, sky)));
    eprintln!("{model}: {lo:?} → {a:.1}, {hi:?} → {b:.1}");
    assert!(b > a + 1.0, "{model}: {hi:?} gives {b}, {lo:?} gives {a}");
    (a, b)
}

const TS: [&str; 4] = [
    "torrance-sparrow",
    "torrance-sparrow-gaussian",
    "torrance-sparrow-trowbridge-reitz",
    "torrance-sparrow-multiscale",
];

/// A material whose light is all specular under `model`: the thesis-family models'
/// highlight without its diffuse part; for `pathtrace`, which reads neither `kd` nor `ks`,
/// a conductor (type 1), whose reflection is all microfacets and Fresnel.
fn specular(model: &str) -> &'static str {
    if model == "pathtrace" {
        "surface = \"mirror\""
    } else {
        "surface = \"highlight\"\nkd = 0"
    }
}

#[test]
fn higher_kd_brightens_every_model_that_reads_it() {
    let expected = [
        &["thesis", "bouknight", "phong", "blinn"][..],
        &TS[..],
        &["cook-torrance", "whitted", "hall"][..],
    ]
    .concat();
    for model in readers("kd", &expected) {
        brighter(model, 0.0, "kd = 0.2", "kd = 0.9");
    }
}

#[test]
fn higher_ks_brightens_the_specular_part_of_every_model_that_reads_it() {
    // A type 2 surface: highlights (and, for thesis and whitted, a mirror of the grey sky).
    let expected =
        [&["thesis", "phong", "blinn"][..], &TS[..], &["cook-torrance", "whitted", "hall"][..]]
            .concat();
    for model in readers("ks", &expected) {
        let ks = |k: f64| format!("surface = \"highlight\"\nks = {k}");
        brighter(model, 0.5, &ks(0.1), &ks(1.0));
    }
}

#[test]
fn higher_shininess_narrows_the_highlight_of_every_model_that_reads_it() {
    for model in readers("shininess", &["phong", "blinn", "whitted", "hall"]) {
        // The same surface with a highlight too narrow to see: what the lobe adds is
        // the difference (whitted's ks also weights the mirror ray, the same in both).
        let base = render_with(model, "surface = \"highlight\"\nks = 1\nshininess = 100000");
        let count = |n: u32| {
            let img =
                render_with(model, &format!("surface = \"highlight\"\nks = 1\nshininess = {n}"));
            above(&img, &base, 0.05)
        };
        let (broad, narrow) = (count(5), count(60));
        eprintln!("{model}: highlight pixels, shininess 5: {broad}, shininess 60: {narrow}");
        if model == "phong" {
            println!("phong highlight pixels (> 0.05 above the diffuse image, 64 × 48): shininess = 5: {broad}, shininess = 60: {narrow}");
        }
        assert!(narrow > 0 && narrow < broad, "{model}: shininess 5 → {broad}, 60 → {narrow}");
    }
}

#[test]
fn higher_roughness_dims_the_peak_of_every_microfacet_model() {
    let expected = [&TS[..], &["cook-torrance", "pathtrace"][..]].concat();
    for model in readers("roughness", &expected) {
        if model == "pathtrace" {
            // A type 1 surface is a perfect mirror of the black sky unless rough: a rough
            // conductor shows the point lamp, which no perfect mirror can.
            let smooth = peak(&render_with(model, "surface = \"mirror\""));
            let rough = peak(&render_with(model, "surface = \"mirror\"\nroughness = 0.2"));
            eprintln!("{model}: peak, mirror smooth {smooth:.3}, roughness 0.2 {rough:.3}");
            assert!(rough > smooth + 1.0, "{model}: rough {rough}, smooth {smooth}");
            continue;
        }
        let material = |m: f64| format!("surface = \"highlight\"\nkd = 0\nroughness = {m}");
        let (sharp, dull) =
            (peak(&render_with(model, &material(0.1))), peak(&render_with(model, &material(0.5))));
        eprintln!("{model}: peak, roughness 0.1: {sharp:.3}, 0.5: {dull:.3}");
        assert!(dull < sharp * 0.8, "{model}: roughness 0.1 → {sharp}, 0.5 → {dull}");
    }
}

#[test]
fn trowbridge_reitz_spreads_a_highlight_further_than_beckmann_in_every_model_that_reads_distribution(
) {
    let expected = [&TS[..], &["cook-torrance", "pathtrace"][..]].concat();
    for model in readers("distribution", &expected) {
        // No specular light: ks = 0, or a black conductor for pathtrace.
        let dark = render_with(model, &format!("{}\nks = 0\ncolour = [0, 0, 0]", specular(model)));
        let lit = |d: &str| {
            let img = render_with(
                model,
                &format!("{}\nroughness = 0.2\ndistribution = \"{d}\"", specular(model)),
            );
            above(&img, &dark, 0.002)
        };
        let (beckmann, ggx) = (lit("beckmann"), lit("trowbridge-reitz"));
        eprintln!("{model}: lit pixels, beckmann {beckmann}, trowbridge-reitz {ggx}");
        assert!(
            ggx > beckmann && beckmann > 0,
            "{model}: beckmann {beckmann}, trowbridge-reitz {ggx}"
        );
    }
}

#[test]
fn higher_f0_brightens_the_reflection_of_every_model_that_reads_it() {
    let expected = [&TS[..], &["cook-torrance", "hall", "pathtrace"][..]].concat();
    for model in readers("f0", &expected) {
        let f0 = |f: f64| format!("{}\nf0 = [{f}, {f}, {f}]", specular(model));
        // A smooth conductor shows what it mirrors: the sky, for pathtrace.
        let sky = if model == "pathtrace" { 0.5 } else { 0.0 };
        brighter(model, sky, &f0(0.02), &f0(0.5));
    }
}

#[test]
fn a_higher_ior_of_an_opaque_surface_brightens_its_highlights() {
    for model in readers("ior", &["hall", "pathtrace"]) {
        // pathtrace reads the index of the type 2 coat; over a black base the coat's
        // reflection is all the light (over a bright one, a higher index would also keep
        // more light from the base).
        let surface = if model == "pathtrace" {
            "surface = \"highlight\"\ncolour = [0, 0, 0]"
        } else {
            "surface = \"highlight\"\nkd = 0"
        };
        let ior = |n: f64| format!("{surface}\nior = {n}");
        brighter(model, 0.0, &ior(1.2), &ior(2.5));
    }
}

#[test]
fn absorption_darkens_what_is_seen_through_glass() {
    for model in readers("absorption", &["hall", "pathtrace"]) {
        let glass = |a: f64| {
            format!("colour = [1, 1, 1]\nsurface = \"transparent\"\nior = 1.5\nabsorption = [{a}, {a}, {a}]")
        };
        brighter(model, 0.5, &glass(1.0), &glass(0.0));
    }
}

#[test]
fn a_key_equal_to_the_models_default_renders_the_same_image_as_no_key() {
    // Phong's type 2 exponent is 20; Torrance–Sparrow's rough Beckmann slope 0.3.
    assert_eq!(
        render_with("phong", "surface = \"highlight\""),
        render_with("phong", "surface = \"highlight\"\nshininess = 20")
    );
    assert_eq!(
        render_with("torrance-sparrow", "surface = \"highlight\""),
        render_with(
            "torrance-sparrow",
            "surface = \"highlight\"\nroughness = 0.3\ndistribution = \"beckmann\""
        )
    );
    assert_eq!(
        render_with("cook-torrance", "surface = \"mirror\""),
        render_with("cook-torrance", "surface = \"mirror\"\nroughness = 0.05")
    );
}

/// `rta render SCENE` at 8 × 6 into `out`, with `extra` flags.
fn render_cli(scene: &str, out: &str, extra: &[&str]) -> std::process::Output {
    let size = ["--width", "8", "--height", "6", "--display", "none", "-o", out];
    rta(&[&["render", scene][..], &size[..], extra].concat())
}

/// Every key at once, on a type 2 surface (line numbers: the `[material.m]` table
/// starts on line 13 of [`scene_text`]).
const ALL_KEYS: &str = r#"surface = "highlight"
kd = 0.5
ks = 0.5
shininess = 30
roughness = 0.2
distribution = "gaussian"
ior = 1.6
f0 = [0.1, 0.1, 0.1]
absorption = [0.1, 0.1, 0.1]
eta = [0.2, 0.9, 1.1]
k = [3.6, 2.5, 2.3]
emission = [0.2, 0.2, 0.2]"#;

#[test]
fn every_ignored_key_is_reported_once_with_its_place_the_object_and_the_model() {
    let dir = scratch("material-params-warnings");
    let path = write(&dir, "all.toml", &scene_text(ALL_KEYS));
    let out = dir.join("out.exr");
    let out = out.to_str().unwrap_or_default();
    // The keys each model ignores, as a reader of the models' files expects them
    // (`emission` is the tracer's, read under every model).
    let all_but_emission: Vec<&str> = KEYS.iter().copied().filter(|k| *k != "emission").collect();
    let ignored: [(&str, &[&str]); 13] = [
        (
            "thesis",
            &["shininess", "roughness", "distribution", "ior", "f0", "absorption", "eta", "k"],
        ),
        (
            "bouknight",
            &[
                "ks",
                "shininess",
                "roughness",
                "distribution",
                "ior",
                "f0",
                "absorption",
                "eta",
                "k",
            ],
        ),
        ("phong", &["roughness", "distribution", "ior", "f0", "absorption", "eta", "k"]),
        ("blinn", &["roughness", "distribution", "ior", "f0", "absorption", "eta", "k"]),
        ("torrance-sparrow", &["shininess", "ior", "absorption", "eta", "k"]),
        ("torrance-sparrow-gaussian", &["shininess", "ior", "absorption", "eta", "k"]),
        ("torrance-sparrow-trowbridge-reitz", &["shininess", "ior", "absorption", "eta", "k"]),
        ("torrance-sparrow-multiscale", &["shininess", "ior", "absorption", "eta", "k"]),
        ("cook-torrance", &["shininess", "ior", "absorption", "eta", "k"]),
        ("whitted", &["roughness", "distribution", "ior", "f0", "absorption", "eta", "k"]),
        ("hall", &["roughness", "distribution", "eta", "k"]),
        ("pathtrace", &["kd", "ks", "shininess"]),
        // Radiosity reads none of them (every surface is ideal diffuse of its colour).
        ("radiosity", &all_but_emission),
    ];
    assert_eq!(ignored.map(|(m, _)| m).to_vec(), names(), "one row per model");
    let line = |key: &str| {
        13 + ALL_KEYS.lines().position(|l| l.starts_with(&format!("{key} ="))).unwrap_or(99)
    };
    for (model, keys) in ignored {
        let o = render_cli(&path, out, &["--model", model]);
        let mut want: String = keys
            .iter()
            .map(|k| format!("rta: warning: {path}:{}:1: object 1 (sphere): key \"{k}\" of material \"m\" is not used by model \"{model}\"\n", line(k)))
            .collect();
        if model == "radiosity" {
            // The warnings come first; then radiosity refuses the sphere by name.
            assert_eq!(o.status.code(), Some(2), "{model}: {}", stderr(&o));
            want.push_str("rta: radiosity: object 1 (sphere) cannot be cut into patches yet: only triangle meshes and quad lights are\n");
        } else {
            assert!(o.status.success(), "{model}: {}", stderr(&o));
        }
        assert_eq!(stderr(&o), want, "{model}");
        // The keys not warned about are exactly those the model declares.
        let used: Vec<&str> = KEYS.iter().copied().filter(|k| !keys.contains(k)).collect();
        assert_eq!(used, used_by(model), "{model}");
    }
}

#[test]
fn strict_refuses_the_first_ignored_key_and_shared_materials_are_reported_once() {
    let dir = scratch("material-params-strict");
    let text = scene_text("surface = \"highlight\"\nshininess = 60\nabsorption = [0.5, 0.5, 0.5]")
        + "\n[[object]]\nkind = \"sphere\"\ncentre = [3, 0, 0]\nradius = 0.5\nmaterial = \"m\"\n"
        + "\n[[object]]\nkind = \"sphere\"\ncentre = [-3, 0, 0]\nradius = 0.5\nmaterial = \"m\"\n";
    let path = write(&dir, "shared.toml", &text);
    let out = dir.join("out.exr");
    let out = out.to_str().unwrap_or_default();
    let o = render_cli(&path, out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        stderr(&o),
        format!(
            "rta: warning: {path}:14:1: object 1 (sphere): key \"shininess\" of material \"m\" is not used by model \"thesis\" (same for 2 more objects)\n\
             rta: warning: {path}:15:1: object 1 (sphere): key \"absorption\" of material \"m\" is not used by model \"thesis\" (same for 2 more objects)\n"
        )
    );
    // Under phong shininess is read, absorption is not.
    let _ = std::fs::remove_file(dir.join("out.exr"));
    let o = render_cli(&path, out, &["--model", "phong", "--strict"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(
        stderr(&o),
        format!("rta: {path}:15:1: object 1 (sphere): key \"absorption\" of material \"m\" is not used by model \"phong\" (same for 2 more objects)\n")
    );
    assert!(!dir.join("out.exr").exists(), "a refused scene writes no image");
    let o =
        render_cli(&path, out, &["--model", "pathtrace", "--surface-model", "2=phong", "--strict"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("key \"absorption\" of material \"m\" is not used by model \"phong\""),
        "{}",
        stderr(&o)
    );
    // pathtrace reads absorption, not shininess.
    let o = render_cli(&path, out, &["--model", "pathtrace", "--strict"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains(":14:1: object 1 (sphere): key \"shininess\""), "{}", stderr(&o));
    // A material without explicit keys is quiet, strict or not.
    let plain = write(&dir, "plain.toml", &scene_text("surface = \"highlight\""));
    let o = render_cli(&plain, out, &["--strict"]);
    assert!(o.status.success() && stderr(&o).is_empty(), "{}", stderr(&o));
}

#[test]
fn rta_models_params_prints_the_table_of_scenes_readme() {
    let o = rta(&["models", "--params"]);
    assert!(o.status.success());
    assert_eq!(stdout(&o), table());
    let readme = std::fs::read_to_string(crate::support::root().join("scenes/README.md"))
        .unwrap_or_default();
    assert!(
        readme.contains(&table()),
        "scenes/README.md does not hold `rta models --params`:\n{}",
        table()
    );
    assert_eq!(table().lines().count(), 2 + names().len());
    assert!(table().starts_with(&format!("| model | {} |\n", KEYS.join(" | "))));
}

#[test]
fn a_named_metal_is_reported_as_written_and_read_by_pathtrace_only() {
    let dir = scratch("material-params-metal");
    let path = write(&dir, "metal.toml", &scene_text("surface = \"mirror\"\nmetal = \"Au\""));
    let out = dir.join("out.exr");
    let out = out.to_str().unwrap_or_default();
    // The metal line is line 14 of the scene (the material's second key).
    let o = render_cli(&path, out, &["--model", "whitted"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        stderr(&o),
        format!("rta: warning: {path}:14:1: object 1 (sphere): key \"metal\" of material \"m\" is not used by model \"whitted\"\n")
    );
    let o = render_cli(&path, out, &["--model", "pathtrace", "--strict"]);
    assert!(o.status.success() && stderr(&o).is_empty(), "{}", stderr(&o));
}

#[test]
fn a_higher_extinction_k_or_index_eta_brightens_a_conductor_under_every_model_that_reads_them() {
    // Normal-incidence reflectance of η + ik: ((η−1)² + k²)/((η+1)² + k²); from (η, k) =
    // (1.5, 0.5) it rises with k (to 3) and with η (to 4).
    let metal = |eta: f64, k: f64| {
        format!("colour = [1, 1, 1]\nsurface = \"mirror\"\neta = [{eta}, {eta}, {eta}]\nk = [{k}, {k}, {k}]")
    };
    for model in readers("k", &["pathtrace"]) {
        brighter(model, 0.5, &metal(1.5, 0.5), &metal(1.5, 3.0));
    }
    for model in readers("eta", &["pathtrace"]) {
        brighter(model, 0.5, &metal(1.5, 0.5), &metal(4.0, 0.5));
    }
}
