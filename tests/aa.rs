//! Adaptive supersampling (`rta render --aa adaptive`, POV-Ray's method 2): the same bits
//! for any split of the frame and any number of threads; a pixel on a disc's edge
//! converging to the disc's coverage of it as the depth rises; the exact sample counts
//! of full subdivision (threshold 0) and of a uniform image (the corners alone); and the
//! refusals of bad flag values, word for word.

use crate::support::{root, rta, scratch, stderr, write};
use clap::Parser;
use rta::render::{render, Settings};
use rta::split::Region;
use rta1::trace::adaptive::Adaptive;
use rta2::image::ImageSink;
use std::path::Path;

/// A sphere glowing with radiance 1 on the view axis, nothing else: black sky, no
/// lamps, no floor, no ambient light. Its silhouette is the disc of radius
/// `H · R / √(D² − R²)` pixels (focal length 1, the image plane one unit tall) about the
/// image centre; every pixel's value is the disc's coverage of it.
const DISC: &str = "ambient = [0.0, 0.0, 0.0]\n\n[camera]\neye = [0.0, 0.0, 0.0]\n\
direction = [0.0, 1.0, 0.0]\nfocal = 1.0\n\n[sky]\nkind = \"constant\"\ncolour = [0.0, 0.0, 0.0]\n\n\
[material.glow]\ncolour = [0.0, 0.0, 0.0]\nsurface = \"diffuse\"\nemission = [1.0, 1.0, 1.0]\n\n\
[[object]]\nkind = \"sphere\"\ncentre = [0.0, 10.0, 0.0]\nradius = 3.0\nmaterial = \"glow\"\n";

/// Nothing at all: the black sky everywhere.
const EMPTY: &str = "ambient = [0.0, 0.0, 0.0]\n\n[camera]\neye = [0.0, 0.0, 0.0]\n\
direction = [0.0, 1.0, 0.0]\nfocal = 1.0\n\n[sky]\nkind = \"constant\"\ncolour = [0.0, 0.0, 0.0]\n";

fn scene(path: &Path) -> rta1::scene::Scene {
    rta::scene::load(Some(path)).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Renders `scene` with `model` and `s` in this process: the image and the report.
fn image(
    scene: &rta1::scene::Scene,
    model: &str,
    s: &Settings,
) -> (ImageSink, rta::render::Report) {
    let model = rta1::illum::create(model).unwrap_or_else(|e| panic!("{e}"));
    let mut sink = ImageSink::new();
    let report = render(scene, model.as_ref(), s, &mut sink).unwrap_or_else(|e| panic!("{e}"));
    (sink, report)
}

fn adaptive(threshold: f64, depth: u32) -> Option<Adaptive> {
    Some(Adaptive { threshold, depth, ..Adaptive::default() })
}

/// The area of the disc of centre `(cx, cy)` and radius `r` inside the pixel
/// `[x0, x0 + 1] × [y0, y0 + 1]`: the integral over the pixel's rows of the chord's
/// length inside it, by the midpoint rule on 200 000 rows (the chord is smooth across
/// the pixel when the disc's top and bottom lie outside it).
fn coverage(cx: f64, cy: f64, r: f64, x0: f64, y0: f64) -> f64 {
    let n = 200_000;
    let mut sum = 0.0;
    for k in 0..n {
        let y = y0 + (f64::from(k) + 0.5) / f64::from(n);
        let h = r * r - (y - cy) * (y - cy);
        if h > 0.0 {
            let w = h.sqrt();
            sum += ((cx + w).min(x0 + 1.0) - (cx - w).max(x0)).max(0.0);
        }
    }
    sum / f64::from(n)
}

#[test]
fn a_pixel_on_a_disc_edge_converges_to_its_coverage_as_the_depth_rises() {
    let dir = scratch("aa-disc");
    let scene = scene(Path::new(&write(&dir, "disc.toml", DISC)));
    let (w, h) = (48u32, 48u32);
    let r = f64::from(h) * 3.0 / 91f64.sqrt();
    let (cx, cy) = (f64::from(w) / 2.0, f64::from(h) / 2.0);
    // Pixels the edge crosses: on the centre row (a near-vertical edge) and on the
    // diagonal (an edge at 45°), found from the disc, not from the image.
    let on_row = (cx + r).floor() as u32;
    let diagonal = (cx + r / 2f64.sqrt()).floor() as u32;
    let pixels = [(on_row, h / 2), (diagonal, diagonal), (w - 1 - on_row, h / 2 - 1)];
    let mut table = String::from("| depth | pixel | coverage | adaptive | error | bound |\n");
    let mut deepest = [f64::INFINITY; 3];
    for depth in 1..=8 {
        let s = Settings {
            width: w,
            height: h,
            threads: Some(2),
            adaptive: adaptive(0.3, depth),
            ..Settings::default()
        };
        let (img, _) = image(&scene, "thesis", &s);
        for (n, &(i, j)) in pixels.iter().enumerate() {
            let want = coverage(cx, cy, r, f64::from(i), f64::from(j));
            assert!(want > 0.05 && want < 0.95, "pixel ({i}, {j}) is on the edge: {want}");
            let got = img.get(i, j);
            assert_eq!(got[0], got[1]);
            let err = (f64::from(got[0]) - want).abs();
            // A straight edge crosses at most 2n of the n × n finest squares (n =
            // 2^(depth−1)), and a corner mean is off by at most half a square's area.
            let bound = 1.0 / f64::from(1u32 << (depth - 1)) + 1e-3;
            table.push_str(&format!(
                "| {depth} | ({i}, {j}) | {want:.5} | {:.5} | {err:.5} | {bound:.5} |\n",
                got[0]
            ));
            assert!(err <= bound, "{table}");
            if depth == 8 {
                deepest[n] = err;
            }
        }
    }
    println!("{table}");
    // At depth 8 (128 × 128 points per pixel) the corner means are within 0.001.
    assert!(deepest.iter().all(|&e| e < 1e-3), "{table}");
    // Inside and outside the disc: exactly 1 and 0.
    let s = Settings {
        width: w,
        height: h,
        threads: Some(1),
        adaptive: adaptive(0.3, 3),
        ..Settings::default()
    };
    let (img, _) = image(&scene, "thesis", &s);
    assert_eq!(img.get(w / 2, h / 2), [1.0; 3]);
    assert_eq!(img.get(0, 0), [0.0; 3]);
}

#[test]
fn threshold_zero_traces_every_lattice_point_once_per_tile() {
    let dir = scratch("aa-full");
    let scene = scene(Path::new(&write(&dir, "disc.toml", DISC)));
    // 20 × 12: two tiles, 16 × 12 and 4 × 12; each traces its (w·s + 1)(h·s + 1) points.
    for (depth, s) in [(1u64, 1u64), (2, 2), (3, 4), (5, 16)] {
        let set = Settings {
            width: 20,
            height: 12,
            threads: Some(2),
            adaptive: adaptive(0.0, depth as u32),
            ..Settings::default()
        };
        let (_, report) = image(&scene, "thesis", &set);
        let want = (16 * s + 1) * (12 * s + 1) + (4 * s + 1) * (12 * s + 1);
        assert_eq!(report.counts.camera, want, "depth {depth}");
    }
    // The deepest lattice, 256 points per pixel side, on a 2 × 1 image: 513 × 257 points.
    let set = Settings {
        width: 2,
        height: 1,
        threads: Some(1),
        adaptive: adaptive(0.0, 9),
        ..Settings::default()
    };
    let (_, report) = image(&scene, "thesis", &set);
    assert_eq!(report.counts.camera, 513 * 257);
}

#[test]
fn a_uniform_image_takes_only_the_corner_samples() {
    let dir = scratch("aa-uniform");
    let scene = scene(Path::new(&write(&dir, "empty.toml", EMPTY)));
    // 40 × 20: tiles 16, 16, 8 wide by 16 and 4 tall; each traces its (w + 1)(h + 1)
    // corners, and nothing is cut even at depth 9 and the smallest threshold.
    let set = Settings {
        width: 40,
        height: 20,
        threads: Some(2),
        adaptive: adaptive(1e-9, 9),
        ..Settings::default()
    };
    let (img, report) = image(&scene, "thesis", &set);
    let corners: u64 =
        [16u64, 16, 8].iter().flat_map(|w| [16u64, 4].map(|h| (w + 1) * (h + 1))).sum();
    assert_eq!(report.counts.camera, corners);
    assert_eq!(report.counts.total(), corners);
    assert_eq!(img.get(39, 19), [0.0; 3]);
    let text = rta::render::stats_text(&report, std::time::Duration::ZERO);
    assert!(text.contains(&format!("antialias adaptive threshold 0.000000001  depth 9: {:.2} samples per pixel (at most 66049)\n", corners as f64 / 800.0)), "{text}");
}

/// Runs `rta ARGS…` in this process.
fn run(args: &[&str]) {
    let cli = rta::cli::Cli::try_parse_from(std::iter::once("rta").chain(args.iter().copied()))
        .unwrap_or_else(|e| panic!("rta {}: {e}", args.join(" ")));
    if let Err(e) = rta::run(&cli) {
        panic!("rta {}: {e}", args.join(" "));
    }
}

fn exr_bits(path: &Path) -> Vec<u32> {
    let (_, _, px) = crate::support::read_exr(path);
    px.iter().flatten().map(|v| v.to_bits()).collect()
}

#[test]
fn crops_threads_and_tiles_give_the_bits_of_one_render() {
    let default = root().join("scenes/default.toml");
    let scene = scene(&default);
    let (w, h) = (37u32, 29u32);
    for model in ["thesis", "pathtrace"] {
        for jitter in [false, true] {
            let aa = Some(Adaptive { jitter, ..Adaptive::default() });
            let base = Settings { width: w, height: h, adaptive: aa, ..Settings::default() };
            let (whole, report) =
                image(&scene, model, &Settings { threads: Some(2), ..base.clone() });
            let per_pixel = report.counts.camera as f64 / f64::from(w * h);
            assert!(per_pixel > 1.3 && per_pixel < 25.0, "{model}: {per_pixel} samples per pixel");
            let (one, _) = image(&scene, model, &Settings { threads: Some(1), ..base.clone() });
            assert_eq!(
                one.to_rgb8(rta2::image::Encoding::Direct),
                whole.to_rgb8(rta2::image::Encoding::Direct)
            );
            for (x0, x1, y0, y1) in [(0, w, 0, h), (3, 22, 5, 18), (17, 37, 1, 2), (0, 1, 0, 29)] {
                let region = Some(Region { x0, x1, y0, y1 });
                let (part, _) =
                    image(&scene, model, &Settings { threads: Some(2), region, ..base.clone() });
                for y in y0..y1 {
                    for x in x0..x1 {
                        let (a, b) = (part.get(x, y), whole.get(x, y));
                        assert_eq!(
                            a.map(f32::to_bits),
                            b.map(f32::to_bits),
                            "{model} jitter {jitter} crop ({x0},{x1},{y0},{y1}) pixel ({x}, {y})"
                        );
                    }
                }
            }
        }
    }
    // Through the command line: three --tile parts stitched give the bits of one render.
    let dir = scratch("aa-tiles");
    let p = |name: &str| dir.join(name).display().to_string();
    let d = default.display().to_string();
    let common =
        [d.as_str(), "-W", "40", "-H", "30", "--aa", "adaptive", "--aa-jitter", "--aa-depth", "4"];
    run(&[&["render"], &common[..], &["-o", &p("one.exr")]].concat());
    let parts: Vec<String> = (0..3).map(|k| p(&format!("part{k}.exr"))).collect();
    for (k, part) in parts.iter().enumerate() {
        let tile = format!("{k}/3");
        run(&[&["render"], &common[..], &["--tile", &tile, "--threads", "1", "-o", part]].concat());
    }
    let parts: Vec<&str> = parts.iter().map(String::as_str).collect();
    run(&[&["stitch"], &parts[..], &["-o", &p("st.exr")]].concat());
    assert_eq!(exr_bits(&dir.join("st.exr")), exr_bits(&dir.join("one.exr")));
}

#[test]
fn bad_antialiasing_flags_exit_2_with_the_reason() {
    let cases: [(&[&str], &str); 6] = [
        (
            &["--aa-threshold", "0.1"],
            "rta: --aa-threshold, --aa-depth, --aa-jitter and --aa-contrast need --aa adaptive\n",
        ),
        (
            &["--aa", "adaptive", "--spp", "4"],
            "rta: --aa adaptive chooses its own samples: drop --spp 4 (or the scene's spp)\n",
        ),
        (
            &["--aa", "adaptive", "--progressive"],
            "rta: --progressive and --aa adaptive do not go together: adaptive supersampling decides a pixel's samples from its corners, not in passes\n",
        ),
        (
            &["--aa", "adaptive", "--aa-threshold", "4"],
            "error: invalid value '4' for '--aa-threshold <T>': expected a colour difference from 0 to 3, found \"4\"\n\nFor more information, try '--help'.\n",
        ),
        (
            &["--aa", "adaptive", "--aa-depth", "10"],
            "error: invalid value '10' for '--aa-depth <D>': 10 is not in 1..=9\n\nFor more information, try '--help'.\n",
        ),
        (
            &["--aa", "adaptive", "--aa-contrast", "0.4,0.3"],
            "error: invalid value '0.4,0.3' for '--aa-contrast <R,G,B>': expected three contrasts from 0 to 1, as 0.4,0.3,0.6, found \"0.4,0.3\"\n\nFor more information, try '--help'.\n",
        ),
    ];
    let dir = scratch("aa-bad");
    let out = dir.join("x.png").display().to_string();
    for (flags, want) in cases {
        let o = rta(&[&["render", "-W", "8", "-H", "8", "-o", &out], flags].concat());
        assert_eq!(o.status.code(), Some(2), "{flags:?}");
        assert_eq!(stderr(&o), want, "{flags:?}");
        assert!(!dir.join("x.png").exists(), "{flags:?}: no image");
    }
}

/// A glowing vertical cylinder 0.29 pixels wide, slanted by a camera pitched down, on a
/// black sky (the scene of `rta/benches/results-aa.md` §3).
const THIN: &str = "ambient = [0.0, 0.0, 0.0]\n\n[camera]\neye = [0.0, 0.0, 0.0]\n\
direction = [0.0, 1.0, -0.4]\nfocal = 1.0\n\n[sky]\nkind = \"constant\"\ncolour = [0.0, 0.0, 0.0]\n\n\
[material.glow]\ncolour = [0.0, 0.0, 0.0]\nsurface = \"diffuse\"\nemission = [1.0, 1.0, 1.0]\n\n\
[[object]]\nkind = \"cylinder\"\ncentre = [2.5, 10.0, 0.0]\nradius = 0.0075\nmaterial = \"glow\"\n";

#[test]
fn a_cylinder_thinner_than_a_pixel_is_missed_where_it_slips_between_the_corners() {
    let dir = scratch("aa-thin");
    let scene = scene(Path::new(&write(&dir, "thin.toml", THIN)));
    let (w, h) = (200u32, 200u32);
    // The fraction of rows the cylinder crosses (every row here) left black.
    let missed = |s: &Settings| {
        let (img, _) = image(&scene, "thesis", s);
        let black = (0..h).filter(|&j| (0..w).all(|i| img.get(i, j) == [0.0; 3])).count() as f64;
        black / f64::from(h)
    };
    let base = Settings { width: w, height: h, threads: Some(2), ..Settings::default() };
    let adaptive = missed(&Settings { adaptive: adaptive(0.3, 3), ..base.clone() });
    let jitter = missed(&Settings { spp: 16, ..base.clone() });
    println!("rows missed: adaptive {adaptive:.3}, --spp 16 {jitter:.3}");
    // Measured 0.635, as POV-Ray's +AM2 on the twin: a row is lost when the cylinder
    // passes between the corners of both its corner rows (about 1 − 0.29 for a line of
    // small slope, (1 − 0.29)² = 0.50 for independent rows).
    assert!((0.5..=0.72).contains(&adaptive), "adaptive misses {adaptive}");
    assert_eq!(jitter, 0.0, "16 jittered samples find it in every row");
}

// ------------------------------------------------------------------ cone tracing

fn cone() -> Option<rta1::trace::cone::Cone> {
    Some(rta1::trace::cone::Cone::default())
}

/// The fraction of a 64 × 64 supersample of pixel `(i, j)`'s cone (its disc filter)
/// whose rays meet `shape`.
fn cone_supersample(
    scene: &rta1::scene::Scene,
    shape: &dyn rta1::primitives::Shape,
    (i, j): (u32, u32),
    (w, h): (u32, u32),
) -> f64 {
    use rta1::trace::cone::PixelCone;
    let c = PixelCone::of_pixel(&scene.camera, f64::from(i) + 0.5, f64::from(j) + 0.5, w, h);
    let n = 64u32;
    let mut k = 0u32;
    for a in 0..n {
        for b in 0..n {
            let d =
                c.sample((f64::from(a) + 0.5) / f64::from(n), (f64::from(b) + 0.5) / f64::from(n));
            let ray = rta1::ray::Ray::new(c.apex, d);
            if shape.roots(&ray).is_some_and(|(t0, t1)| t0 > 0.0 || t1 > 0.0) {
                k += 1;
            }
        }
    }
    f64::from(k) / f64::from(n * n)
}

#[test]
fn a_cone_per_pixel_gives_every_pixel_its_disc_coverage() {
    let dir = scratch("aa-cone-disc");
    let scene = scene(Path::new(&write(&dir, "disc.toml", DISC)));
    let (w, h) = (40u32, 30u32);
    let set =
        Settings { width: w, height: h, threads: Some(2), cone: cone(), ..Settings::default() };
    let (img, report) = image(&scene, "thesis", &set);
    let rta1::primitives::Primitive::Sphere(s) = scene.objects[0].shape else { panic!("a sphere") };
    let (mut worst, mut edges, mut covered) = (0.0f64, 0, 0u64);
    for j in 0..h {
        for i in 0..w {
            let want = cone_supersample(&scene, &s, (i, j), (w, h));
            let got = f64::from(img.get(i, j)[0]);
            worst = worst.max((got - want).abs());
            if want > 0.0 && want < 1.0 {
                edges += 1;
            }
            if got > 0.0 {
                covered += 1;
            }
        }
    }
    println!("cone disc: {edges} edge pixels, largest |cone − 64×64 supersample| = {worst:.5}");
    assert!(edges > 40, "{edges}");
    assert!(worst <= 0.01, "{worst}");
    // One cone per pixel, and one shading ray per pixel the sphere covers part of.
    assert_eq!((report.counts.cone_pixels, report.counts.cone_fallback), (u64::from(w * h), 0));
    assert_eq!(report.counts.camera, covered);
    let text = rta::render::stats_text(&report, std::time::Duration::ZERO);
    assert!(
        text.contains("antialias cone  8 fragments  shadow cones: 1200 pixels by cone, 0 by rays"),
        "{text}"
    );
    let json = rta::report::stats_json(&report, std::time::Duration::ZERO);
    let want = "\"pixels\": 1200, \"cone\": {\"pixels\": 1200, \"fallback\": 0}, \"threads\"";
    assert!(json.contains(want), "{json}");
}

#[test]
fn a_cone_never_misses_a_cylinder_thinner_than_a_pixel() {
    let dir = scratch("aa-cone-thin");
    let scene = scene(Path::new(&write(&dir, "thin.toml", THIN)));
    let (w, h) = (200u32, 200u32);
    let set =
        Settings { width: w, height: h, threads: Some(2), cone: cone(), ..Settings::default() };
    let (img, _) = image(&scene, "thesis", &set);
    let black = (0..h).filter(|&j| (0..w).all(|i| img.get(i, j) == [0.0; 3])).count();
    // Each row's sum is the cylinder's width in pixels there (0.29 at the centre).
    let rta1::primitives::Primitive::Cylinder(c) = scene.objects[0].shape else {
        panic!("a cylinder")
    };
    let mut worst = 0.0f64;
    for j in (0..h).step_by(25) {
        for i in 0..w {
            let got = f64::from(img.get(i, j)[0]);
            if got > 0.0 || i % 50 == 0 {
                worst = worst.max((got - cone_supersample(&scene, &c, (i, j), (w, h))).abs());
            }
        }
    }
    println!(
        "thin cylinder: rows missed by cones {black} of {h}; largest |cone − 64×64| = {worst:.5}"
    );
    assert_eq!(black, 0);
    assert!(worst <= 0.01, "{worst}");
}

#[test]
fn cones_are_the_same_bits_for_any_threads_crops_and_tiles() {
    let default = root().join("scenes/default.toml");
    let scene = scene(&default);
    let (w, h) = (37u32, 29u32);
    for model in ["thesis", "pathtrace"] {
        let base = Settings { width: w, height: h, cone: cone(), ..Settings::default() };
        let (whole, report) = image(&scene, model, &Settings { threads: Some(2), ..base.clone() });
        assert!(report.counts.cone_pixels > u64::from(w * h) / 2, "{model}: {:?}", report.counts);
        assert!(report.counts.cone_fallback > 0, "the ellipsoid falls back to rays");
        let (one, _) = image(&scene, model, &Settings { threads: Some(1), ..base.clone() });
        assert_eq!(one.pixels, whole.pixels, "{model}: 1 thread against 2");
        for (x0, x1, y0, y1) in [(3, 22, 5, 18), (17, 37, 1, 2), (0, 1, 0, 29)] {
            let region = Some(Region { x0, x1, y0, y1 });
            let (part, _) =
                image(&scene, model, &Settings { threads: Some(2), region, ..base.clone() });
            for y in y0..y1 {
                for x in x0..x1 {
                    assert_eq!(
                        part.get(x, y).map(f32::to_bits),
                        whole.get(x, y).map(f32::to_bits),
                        "{model} crop ({x0},{x1},{y0},{y1}) pixel ({x}, {y})"
                    );
                }
            }
        }
    }
    // Through the command line: three --tile parts stitched give the bits of one render.
    let dir = scratch("aa-cone-tiles");
    let p = |name: &str| dir.join(name).display().to_string();
    let d = default.display().to_string();
    let common = [d.as_str(), "-W", "40", "-H", "30", "--aa", "cone"];
    run(&[&["render"], &common[..], &["-o", &p("one.exr")]].concat());
    let parts: Vec<String> = (0..3).map(|k| p(&format!("part{k}.exr"))).collect();
    for (k, part) in parts.iter().enumerate() {
        let tile = format!("{k}/3");
        run(&[&["render"], &common[..], &["--tile", &tile, "--threads", "1", "-o", part]].concat());
    }
    let parts: Vec<&str> = parts.iter().map(String::as_str).collect();
    run(&[&["stitch"], &parts[..], &["-o", &p("st.exr")]].concat());
    assert_eq!(exr_bits(&dir.join("st.exr")), exr_bits(&dir.join("one.exr")));
}

#[test]
fn bad_cone_flags_exit_2_with_the_reason() {
    let cases: [(&[&str], &str); 4] = [
        (&["--aa-fragments", "4"], "rta: --aa-fragments and --aa-hard-shadows need --aa cone\n"),
        (&["--aa", "adaptive", "--aa-hard-shadows"], "rta: --aa-fragments and --aa-hard-shadows need --aa cone\n"),
        (
            &["--aa", "cone", "--progressive"],
            "rta: --progressive and --aa cone do not go together: a cone is one sample per pixel, not passes\n",
        ),
        (
            &["--aa", "cone", "--aa-fragments", "0"],
            "error: invalid value '0' for '--aa-fragments <N>': 0 is not in 1..=64\n\nFor more information, try '--help'.\n",
        ),
    ];
    let dir = scratch("aa-cone-bad");
    let out = dir.join("x.png").display().to_string();
    for (flags, want) in cases {
        let o = rta(&[&["render", "-W", "8", "-H", "8", "-o", &out], flags].concat());
        assert_eq!(o.status.code(), Some(2), "{flags:?}");
        assert_eq!(stderr(&o), want, "{flags:?}");
        assert!(!dir.join("x.png").exists(), "{flags:?}: no image");
    }
}
