//! `rta inspect` and `rta render --aov` (issue 20): the inspected pixel is the rendered
//! pixel to the bit and its terms sum to it, for every model on every scene; the lighting
//! layers sum to the image and the `rays` layer to `--stats`; the JSON form follows its
//! committed schema; the flags that do not apply are refused word for word.

use crate::support::{self, rta, scratch, stderr, stdout};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// Every scene of `scenes/` (thesis `.rta` and TOML).
fn scenes() -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(support::root().join("scenes"))
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    out.retain(|p| p.extension().is_some_and(|e| e == "rta" || e == "toml"));
    out.sort();
    assert!(out.len() >= 10, "scenes/ has {} scenes", out.len());
    out
}

/// 20 pixels of a `w × h` image drawn by a fixed xorshift generator.
fn pixels(w: u32, h: u32, seed: u64) -> Vec<(u32, u32)> {
    let mut x = seed | 1;
    (0..20)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            ((x % u64::from(w)) as u32, ((x >> 32) % u64::from(h)) as u32)
        })
        .collect()
}

fn rgb(v: &Value) -> [f64; 3] {
    let a = v.as_array().unwrap_or_else(|| panic!("not an array: {v}"));
    [0, 1, 2].map(|k| a[k].as_f64().unwrap_or(f64::NAN))
}

/// Reads an EXR's channels by name, with its size.
fn exr_channels(path: &Path) -> (usize, usize, Vec<(String, Vec<f32>)>) {
    use exr::prelude::*;
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_file(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let size = image.layer_data.size;
    let channels = image
        .layer_data
        .channel_data
        .list
        .iter()
        .map(|c| (c.name.to_string(), c.sample_data.values_as_f32().collect::<Vec<f32>>()))
        .collect();
    (size.width(), size.height(), channels)
}

fn channel<'a>(channels: &'a [(String, Vec<f32>)], name: &str) -> &'a [f32] {
    channels
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, v)| v.as_slice())
        .unwrap_or_else(|| panic!("no channel {name}"))
}

/// The terms of each sample's camera ray, summed and averaged: the pixel they explain.
fn sum_of_terms(pixel: &Value) -> [f64; 3] {
    let rays = pixel["rays"].as_array().cloned().unwrap_or_default();
    let samples = pixel["samples"].as_array().cloned().unwrap_or_default();
    let mut sum = [0.0; 3];
    for s in &samples {
        let (Some(ray), true) = (s["ray"].as_u64(), s["finite"].as_bool() == Some(true)) else {
            continue;
        };
        for t in rays[ray as usize]["terms"].as_array().cloned().unwrap_or_default() {
            let v = rgb(&t["value"]);
            (0..3).for_each(|k| sum[k] += v[k]);
        }
    }
    sum.map(|v| v / samples.len().max(1) as f64)
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * (a.abs().max(b.abs()) + 1e-12)
}

#[test]
fn every_model_on_every_scene_inspects_to_the_rendered_pixel_and_its_terms_sum_to_it() {
    let dir = scratch("inspect-all");
    let (w, h) = (40u32, 30u32);
    let (mut checked, mut refused, mut worst) = (0usize, 0usize, 0.0f64);
    for (n, scene) in scenes().iter().enumerate() {
        let scene = scene.display().to_string();
        for model in rta1::illum::names() {
            let out = dir.join(format!("{n}-{model}.exr"));
            let size = ["-W", "40", "-H", "30", "--spp", "2", "--model", model];
            let mut args = vec!["render", scene.as_str(), "-q", "-o", out.to_str().unwrap()];
            args.extend(size);
            let render = rta(&args);
            let mut inspect_args = vec!["inspect", scene.as_str(), "--json"];
            inspect_args.extend(size);
            let chosen: Vec<String> = pixels(w, h, n as u64 * 131 + model.len() as u64)
                .iter()
                .map(|(x, y)| format!("{x},{y}"))
                .collect();
            for p in &chosen {
                inspect_args.extend(["--pixel", p.as_str()]);
            }
            let inspect = rta(&inspect_args);
            if !render.status.success() {
                // A scene the model refuses (radiosity: quadrics) is refused alike.
                assert_eq!(render.status.code(), Some(2), "{scene} {model}: {}", stderr(&render));
                assert_eq!(inspect.status.code(), Some(2), "{scene} {model}");
                let last = |o: &std::process::Output| stderr(o).lines().last().map(str::to_owned);
                assert_eq!(last(&inspect), last(&render), "{scene} {model}");
                refused += 1;
                continue;
            }
            assert!(inspect.status.success(), "{scene} {model}: {}", stderr(&inspect));
            let created = rta1::illum::create(model).ok();
            let declared: Vec<&str> = created
                .iter()
                .flat_map(|m| m.layers().iter().chain(&rta1::trace::record::Layer::TRACER))
                .map(|l| l.name())
                .collect();
            let json: Value = serde_json::from_str(&stdout(&inspect))
                .unwrap_or_else(|e| panic!("{scene} {model}: not JSON: {e}"));
            let (_, _, channels) = exr_channels(&out);
            let planes = ["R", "G", "B"].map(|c| channel(&channels, c).to_vec());
            for pixel in json["pixels"].as_array().cloned().unwrap_or_default() {
                let (x, y) = (pixel["x"].as_u64().unwrap_or(0), pixel["y"].as_u64().unwrap_or(0));
                let at = (y * u64::from(w) + x) as usize;
                let stored = rgb(&pixel["stored"]);
                for k in 0..3 {
                    assert_eq!(
                        (stored[k] as f32).to_bits(),
                        planes[k][at].to_bits(),
                        "{scene} {model} ({x}, {y}) channel {k}: inspected {} rendered {}",
                        stored[k],
                        planes[k][at]
                    );
                }
                let value = rgb(&pixel["value"]);
                let sum = sum_of_terms(&pixel);
                let layers: Vec<[f64; 3]> = pixel["layers"]
                    .as_object()
                    .map(|o| o.values().map(rgb).collect())
                    .unwrap_or_default();
                for k in 0..3 {
                    let err = (sum[k] - value[k]).abs() / (value[k].abs() + 1e-12);
                    worst = worst.max(if value[k] == 0.0 && sum[k] == 0.0 { 0.0 } else { err });
                    assert!(
                        close(sum[k], value[k], 1e-6),
                        "{scene} {model} ({x}, {y}): terms sum to {} but the pixel is {}",
                        sum[k],
                        value[k]
                    );
                    let by_layer: f64 = layers.iter().map(|l| l[k]).sum();
                    assert!(close(by_layer, value[k], 1e-6), "{scene} {model} layers");
                }
                // Every model of the catalogue names all its light, in the layers it declares.
                for ray in pixel["rays"].as_array().cloned().unwrap_or_default() {
                    for t in ray["terms"].as_array().cloned().unwrap_or_default() {
                        assert_ne!(t["name"], "unattributed", "{scene} {model} ({x}, {y}): {t}");
                        let layer = t["layer"].as_str().unwrap_or("");
                        assert!(declared.contains(&layer), "{scene} {model}: {layer} undeclared");
                    }
                }
                checked += 1;
            }
        }
    }
    println!(
        "inspect: {checked} pixels of {} scenes × {} models equal the render to the bit; worst relative gap between the sum of terms and the pixel {worst:.2e}; {refused} scene/model pairs refused alike",
        scenes().len(),
        rta1::illum::names().len()
    );
    assert!(checked >= 20 * 12 * scenes().len() / 2, "only {checked} pixels checked");
}

#[test]
fn lighting_layers_sum_to_the_image_and_rays_to_the_stats() {
    let dir = scratch("aov-layers");
    let root = support::root();
    let mut checked = 0;
    for scene in ["scenes/default.toml", "scenes/pcrt.rta", "scenes/cornell-area.toml"] {
        let scene = root.join(scene).display().to_string();
        for model in rta1::illum::names() {
            let out = dir.join(format!("{model}.exr"));
            let o = rta(&[
                "render",
                &scene,
                "-W",
                "32",
                "-H",
                "24",
                "--spp",
                "2",
                "--model",
                model,
                "--aov",
                "all",
                "--stats",
                "--json",
                "-q",
                "-o",
                out.to_str().unwrap(),
            ]);
            if o.status.code() == Some(2) && stderr(&o).contains("radiosity") {
                continue;
            }
            assert!(o.status.success(), "{scene} {model}: {}", stderr(&o));
            let stats: Value = serde_json::from_str(stderr(&o).trim()).unwrap_or(Value::Null);
            let (w, h, channels) = exr_channels(&out);
            assert_eq!((w, h), (32, 24));
            let mut names: Vec<&str> = channels.iter().map(|(n, _)| n.as_str()).collect();
            names.sort();
            let mut want = vec!["R", "G", "B"];
            for l in rta::aov::parse("all").unwrap_or_default() {
                want.extend(l.channels().into_iter().map(|c| &*c.leak()));
            }
            want.sort();
            assert_eq!(names, want, "{scene} {model}: channel names");
            let lighting = ["ambient", "diffuse", "highlight", "reflection", "transmission"]
                .into_iter()
                .chain(["emission", "sky", "atmosphere", "other"]);
            let lighting: Vec<&str> = lighting.collect();
            for (c, name) in ["R", "G", "B"].iter().enumerate() {
                let image = channel(&channels, name);
                for (p, &v) in image.iter().enumerate() {
                    let sum: f32 = lighting
                        .iter()
                        .map(|l| channel(&channels, &format!("{l}.{name}"))[p])
                        .sum();
                    assert!(
                        (sum - v).abs() <= 1e-5 * v.abs().max(1.0),
                        "{scene} {model} pixel {p} channel {c}: layers {sum}, image {v}"
                    );
                }
            }
            let rays: u64 = channel(&channels, "rays.Y").iter().map(|r| *r as u64).sum();
            assert_eq!(Some(rays), stats["rays"]["total"].as_u64(), "{scene} {model}: rays layer");
            checked += 1;
        }
    }
    println!("aov: {checked} renders (3 scenes × every model the scene allows): the lighting layers sum to the image within 1e-5, the rays layer to --stats' total exactly");
    assert!(checked >= 30);
}

#[test]
fn the_layer_machinery_leaves_the_image_as_it_was() {
    let dir = scratch("aov-same");
    let (a, b) = (dir.join("plain.exr"), dir.join("layers.exr"));
    for (out, aov) in [(&a, None), (&b, Some("all"))] {
        let mut args = vec!["render", "scenes/default.toml", "-W", "64", "-H", "48", "--spp", "3"];
        args.extend(["-q", "-o", out.to_str().unwrap()]);
        if let Some(l) = aov {
            args.extend(["--aov", l]);
        }
        let o = rta(&args);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let (_, _, plain) = exr_channels(&a);
    let (_, _, layered) = exr_channels(&b);
    for c in ["R", "G", "B"] {
        assert_eq!(channel(&plain, c), channel(&layered, c), "channel {c}");
    }
}

/// A validator for the part of JSON Schema (2020-12) the committed schema uses: `type`,
/// `const`, `enum`, `properties`, `required`, `additionalProperties: false`, `items`,
/// `minItems`, `maxItems`, `minimum`, `oneOf` and local `$ref`s. An unknown keyword in
/// the schema fails the test, so the validator cannot silently pass what it does not know.
fn validate(schema: &Value, root: &Value, v: &Value, at: &str) -> Result<(), String> {
    let Some(s) = schema.as_object() else { return Err(format!("{at}: schema not an object")) };
    for (key, rule) in s {
        match key.as_str() {
            "$schema" | "$id" | "title" | "description" | "$defs" => {}
            "$ref" => {
                let path = rule.as_str().unwrap_or("").trim_start_matches("#/");
                let target = path.split('/').fold(root, |node, part| &node[part]);
                validate(target, root, v, at)?;
            }
            "type" => {
                let types: Vec<&str> = match rule {
                    Value::String(t) => vec![t.as_str()],
                    Value::Array(ts) => ts.iter().filter_map(Value::as_str).collect(),
                    _ => return Err(format!("{at}: bad type rule")),
                };
                let ok = types.iter().any(|t| match *t {
                    "object" => v.is_object(),
                    "array" => v.is_array(),
                    "string" => v.is_string(),
                    "boolean" => v.is_boolean(),
                    "null" => v.is_null(),
                    "number" => v.is_number(),
                    "integer" => v.is_u64() || v.is_i64(),
                    _ => false,
                });
                if !ok {
                    return Err(format!("{at}: {v} is not of type {types:?}"));
                }
            }
            "const" if v != rule => return Err(format!("{at}: {v} is not {rule}")),
            "const" => {}
            "enum" => {
                if !rule.as_array().is_some_and(|a| a.contains(v)) {
                    return Err(format!("{at}: {v} not in {rule}"));
                }
            }
            "minimum" => {
                if let (Some(x), Some(m)) = (v.as_f64(), rule.as_f64()) {
                    if x < m {
                        return Err(format!("{at}: {x} < {m}"));
                    }
                }
            }
            "required" => {
                for name in rule.as_array().into_iter().flatten().filter_map(Value::as_str) {
                    if v.is_object() && v.get(name).is_none() {
                        return Err(format!("{at}: missing {name}"));
                    }
                }
            }
            "properties" => {
                if let (Some(props), Some(obj)) = (rule.as_object(), v.as_object()) {
                    for (name, sub) in obj {
                        if let Some(p) = props.get(name) {
                            validate(p, root, sub, &format!("{at}.{name}"))?;
                        }
                    }
                }
            }
            "additionalProperties" => {
                let props = s.get("properties").and_then(Value::as_object);
                if let (Some(false), Some(obj)) = (rule.as_bool(), v.as_object()) {
                    if let Some(extra) =
                        obj.keys().find(|k| !props.is_some_and(|p| p.contains_key(*k)))
                    {
                        return Err(format!("{at}: unexpected property {extra}"));
                    }
                }
            }
            "items" => {
                for (k, item) in v.as_array().into_iter().flatten().enumerate() {
                    validate(rule, root, item, &format!("{at}[{k}]"))?;
                }
            }
            "minItems" | "maxItems" => {
                if let (Some(a), Some(n)) = (v.as_array(), rule.as_u64()) {
                    let bad =
                        if key == "minItems" { (a.len() as u64) < n } else { a.len() as u64 > n };
                    if bad {
                        return Err(format!("{at}: {} items, {key} {n}", a.len()));
                    }
                }
            }
            "oneOf" => {
                let passing = rule
                    .as_array()
                    .into_iter()
                    .flatten()
                    .filter(|alt| validate(alt, root, v, at).is_ok())
                    .count();
                if passing != 1 {
                    return Err(format!("{at}: {v} matches {passing} alternatives of oneOf"));
                }
            }
            other => {
                return Err(format!(
                    "the schema uses \"{other}\", which this validator does not know"
                ))
            }
        }
    }
    Ok(())
}

#[test]
fn the_json_form_follows_its_schema() {
    let schema: Value = serde_json::from_str(rta::inspect::SCHEMA_JSON).unwrap_or(Value::Null);
    assert_eq!(schema["properties"]["schema"]["const"], rta::inspect::SCHEMA);
    let runs: [&[&str]; 4] = [
        &["inspect", "--json", "-W", "64", "-H", "48", "--pixel", "30,20", "--pixel", "5,5"],
        &[
            "inspect",
            "scenes/pcrt.rta",
            "--json",
            "--model",
            "hall",
            "-W",
            "64",
            "-H",
            "48",
            "--pixel",
            "32,30",
        ],
        &[
            "inspect",
            "scenes/cornell-area.toml",
            "--json",
            "--model",
            "pathtrace",
            "-W",
            "32",
            "-H",
            "32",
            "--spp",
            "4",
            "--pixel",
            "16,16",
        ],
        &[
            "inspect",
            "scenes/default.toml",
            "--json",
            "--atmosphere",
            "fog:5,40",
            "--spp",
            "2",
            "--pixel",
            "320,100",
        ],
    ];
    for args in runs {
        let o = rta(args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        let v: Value = serde_json::from_str(&stdout(&o)).unwrap_or(Value::Null);
        if let Err(e) = validate(&schema, &schema, &v, "$") {
            panic!("{args:?}: {e}");
        }
        // The validator fails what the schema does not allow.
        let mut broken = v.clone();
        broken["pixels"][0]["rays"][0]["role"] = Value::from("teleport");
        assert!(validate(&schema, &schema, &broken, "$").is_err());
    }
    // --sample: one sample's tree, its rays all descending from its camera ray.
    let o = rta(&["inspect", "--json", "--spp", "4", "--sample", "2", "--pixel", "240,240"]);
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap_or(Value::Null);
    let pixel = &v["pixels"][0];
    let samples = pixel["samples"].as_array().cloned().unwrap_or_default();
    assert_eq!(samples.len(), 1);
    assert_eq!(samples[0]["index"], 2);
    let rays = pixel["rays"].as_array().cloned().unwrap_or_default();
    let roots: Vec<&Value> = rays.iter().filter(|r| r["parent"].is_null()).collect();
    assert_eq!(roots.len(), 1, "one camera ray");
    assert_eq!(roots[0]["id"], samples[0]["ray"]);
    assert!(validate(&schema, &schema, &v, "$").is_ok());
    // With Python's jsonschema (a full implementation) when the machine has it.
    if support::peer("inspect schema", "python3", "apt-get install python3-jsonschema") {
        let dir = scratch("inspect-schema");
        let o = rta(&["inspect", "--json", "--pixel", "320,240", "--pixel", "100,400"]);
        let doc = support::write(&dir, "doc.json", &stdout(&o));
        let schema = support::root().join("rta/schema/inspect-v1.json").display().to_string();
        let check = std::process::Command::new("python3")
            .args(["-c", "import json,sys,jsonschema; jsonschema.validate(json.load(open(sys.argv[2])), json.load(open(sys.argv[1]))); print('valid')", &schema, &doc])
            .output();
        match check {
            Ok(c) if c.status.success() => assert_eq!(stdout(&c).trim(), "valid"),
            Ok(c) if stderr(&c).contains("No module named") => {
                let msg = "skipped: python3 has no jsonschema (install python3-jsonschema)";
                assert!(std::env::var("RTA_REQUIRE_PEERS").is_err(), "{msg}");
                println!("{msg}");
            }
            Ok(c) => panic!("jsonschema: {}", stderr(&c)),
            Err(e) => panic!("python3: {e}"),
        }
    }
}

#[test]
fn the_text_form_shows_the_tree_of_the_glass_sphere_before_the_mirror() {
    let o = rta(&["inspect", "--pixel", "240,240"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    println!("{text}");
    for want in [
        "camera ray, depth 0",
        "hit object",
        "η 1.5",
        "+ transmission",
        "refraction ray, depth 1",
        "reflection ray",
        "shadow ray",
    ] {
        assert!(text.contains(want), "no \"{want}\" in:\n{text}");
    }
}

#[test]
fn what_does_not_apply_is_refused_word_for_word() {
    let cases: [(&[&str], &str); 8] = [
        (&["inspect", "--pixel", "1,1", "-o", "x.png"], "rta: rta inspect: --output does not apply: inspect prints the ray tree of pixels and stores no image (it takes the flags that decide a pixel: size, samples, seed, depth, models, atmosphere, shading, frame)"),
        (&["inspect", "--pixel", "640,2"], "rta: --pixel 640,2: outside the 640×480 image"),
        (&["inspect", "--pixel", "a,2"], "rta: --pixel \"a,2\": expected X,Y (column, row from the top left, from 0)"),
        (&["inspect", "--pixel", "1,1", "--spp", "4", "--sample", "4"], "rta: --sample 4: the pixel has samples 0..4 (--spp 4)"),
        (&["render", "--aov", "diffuse", "-o", "x.png"], "rta: --aov: the layers are stored in a multi-layer .exr; x.png is not one (give -o FILE.exr)"),
        (&["render", "--aov", "shine", "-o", "x.exr"], "rta: --aov: unknown layer \"shine\"; expected a comma-separated list of: ambient, diffuse, highlight, reflection, transmission, emission, sky, atmosphere, other, albedo, normal, depth, object, rays, time, lighting, data, all"),
        (&["render", "--json", "-o", "x.png"], "rta: --json prints the statistics of --stats as JSON: give --stats too"),
        (&["inspect", "--pixel", "1,1", "--aa", "cone"], "rta: rta inspect: --aa cone is not inspected: a cone's pixel is a blend of the fragments it covers, not a tree of rays"),
    ];
    for (args, want) in cases {
        let o = rta(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert_eq!(stderr(&o).trim_end(), want, "{args:?}");
    }
    let dir = scratch("aov-refuse");
    let out = dir.join("p.exr").display().to_string();
    let o = rta(&["render", "-W", "8", "-H", "8", "--aov", "all", "--progressive", "-o", &out]);
    assert_eq!(stderr(&o).trim_end(), "rta: --aov (and --denoise) and --progressive do not go together: image layers are gathered per pixel from its own samples in one render of the whole frame");
}

/// relMSE of `a` against the reference `r`: the mean of (a − r)² / (r² + 0.01).
fn rel_mse(a: &[[f32; 3]], r: &[[f32; 3]]) -> f64 {
    let sum: f64 = a
        .iter()
        .zip(r)
        .flat_map(|(p, q)| (0..3).map(move |k| (f64::from(p[k]), f64::from(q[k]))))
        .map(|(x, y)| (x - y).powi(2) / (y * y + 0.01))
        .sum();
    sum / (3 * a.len()) as f64
}

#[test]
fn denoising_a_16_spp_path_traced_box_cuts_its_error_fivefold() {
    let dir = scratch("denoise");
    let out = |n: &str| dir.join(n).display().to_string();
    let base =
        ["render", "scenes/cornell-area.toml", "--model", "pathtrace", "-W", "96", "-H", "96"];
    let run = |extra: &[&str], file: &str| {
        let mut args = base.to_vec();
        let path = out(file);
        args.extend(extra);
        args.extend(["-q", "-o", path.as_str()]);
        rta(&args)
    };
    let denoised = run(&["--spp", "16", "--denoise"], "denoised.exr");
    if stderr(&denoised).contains("--denoise needs rta built with the cargo feature oidn") {
        // Optional by design (issue 20): never required, whatever RTA_REQUIRE_PEERS says.
        println!("skipped: no OIDN (build with --features rta/oidn and OIDN_DIR; see rta/benches/results-inspect.md)");
        return;
    }
    assert!(denoised.status.success(), "{}", stderr(&denoised));
    assert!(run(&["--spp", "16"], "noisy.exr").status.success());
    assert!(run(&["--spp", "2048"], "reference.exr").status.success());
    let read = |f: &str| support::read_exr(&dir.join(f)).2;
    let reference = read("reference.exr");
    let noisy = rel_mse(&read("noisy.exr"), &reference);
    let clean = rel_mse(&read("denoised.exr"), &reference);
    println!(
        "denoise: relMSE at 16 spp {noisy:.5}, denoised {clean:.5} (ratio {:.2})",
        noisy / clean
    );
    assert!(clean <= noisy / 5.0, "denoised {clean} vs noisy {noisy}");
}
