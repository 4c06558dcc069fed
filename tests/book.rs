//! The walkthrough (`rta/src/book`): every program it uses runs here, every exercise's
//! reference solution is checked here, and the Spanish edition is checked against the
//! English one. (Its ` ```rust ` blocks are doctests of the `rta` crate.)

#![allow(clippy::unwrap_used)]

use rta1::scene::Query;
use std::fs;
use std::path::{Path, PathBuf};

#[allow(dead_code, clippy::needless_update, clippy::duplicate_mod)] // main is not called here; struct updates keep examples future-proof
#[path = "../rta/examples/01_ray_through_a_pixel.rs"]
mod ex01;
#[allow(dead_code, clippy::needless_update, clippy::duplicate_mod)] // main is not called here; struct updates keep examples future-proof
#[path = "../rta/examples/02_first_sphere.rs"]
mod ex02;
#[allow(dead_code, clippy::needless_update, clippy::duplicate_mod)] // main is not called here; struct updates keep examples future-proof
#[path = "../rta/examples/03_shadows.rs"]
mod ex03;
#[allow(dead_code, clippy::needless_update, clippy::duplicate_mod)] // main is not called here; struct updates keep examples future-proof
#[path = "../rta/examples/04_mirror.rs"]
mod ex04;
#[allow(dead_code, clippy::needless_update, clippy::duplicate_mod)] // main is not called here; struct updates keep examples future-proof
#[path = "../rta/examples/05_glass.rs"]
mod ex05;
#[allow(dead_code, clippy::needless_update, clippy::duplicate_mod)] // main is not called here; struct updates keep examples future-proof
#[path = "../rta/examples/06_palette_vga.rs"]
mod ex06;
#[allow(dead_code, clippy::needless_update, clippy::duplicate_mod)] // main is not called here; struct updates keep examples future-proof
#[path = "../rta/examples/figures.rs"]
mod figures;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rta-book-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

/// Luminance of a linear pixel, for comparisons between regions of an image.
fn luma(p: [f32; 3]) -> f32 {
    0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]
}

// ---------------------------------------------------------------------------------
// The programs.

#[test]
fn program_01_computes_the_thesis_ray_exactly_as_the_camera_does() {
    let text = ex01::run(320, 200).unwrap();
    assert_eq!(text.lines().filter(|l| l.starts_with("pixel")).count(), 5, "{text}");
    let c = rta::scene::load(None).unwrap().camera;
    for (i, j) in [(0, 0), (17, 123), (319, 199)] {
        let h = ex01::ray_by_hand(c.eye, c.dir, c.focal, i, j, 320, 200);
        assert!(h.disagreement < 1e-12, "pixel ({i}, {j}): {}", h.disagreement);
        // P lies on the image plane, df along the view direction from the eye.
        assert!(((h.p - c.eye).dot(c.dir) - c.focal).abs() < 1e-12);
    }
}

#[test]
fn program_02_renders_a_lit_sphere_against_the_sky() {
    let dir = scratch("02");
    let out = dir.join("sphere.png");
    let (img, report) = ex02::run(Some(&out), 48, 36).unwrap();
    assert!(fs::metadata(&out).unwrap().len() > 0);
    assert_eq!(report.counts.camera, 48 * 36);
    // The sphere's centre projects to the image centre: reddish, not sky blue.
    let c = img.get(24, 18);
    assert!(c[0] > 2.0 * c[2], "centre pixel {c:?}");
    // A corner sees the sky: bluer than red.
    let k = img.get(0, 0);
    assert!(k[2] > k[0], "corner pixel {k:?}");
}

#[test]
fn program_03_casts_the_shadow_of_a_sphere_where_the_lamp_ray_through_its_centre_meets_the_floor() {
    let (img, report) = ex03::run(None, 96, 72).unwrap();
    assert!(report.counts.shadow > 0);
    let s = ex03::scene();
    let lamp = s.lamps[0].position;
    let rta1::primitives::Primitive::Sphere(ball) = s.objects[0].shape else {
        panic!("object 0 is a sphere")
    };
    let d = ball.centre - lamp;
    let shadow = ball.centre + d * (ball.centre.z / -d.z);
    let (x, y) = project(&s.camera, shadow, 96, 72);
    // The same floor pixel with the sphere taken away: same checker square, no shadow.
    let mut without = s.clone();
    without.objects.remove(0);
    let mut sink = rta2::image::ImageSink::new();
    let settings =
        rta::render::Settings { width: 96, height: 72, threads: Some(1), ..Default::default() };
    rta::render::render(&without, &rta1::illum::thesis::Thesis::default(), &settings, &mut sink)
        .unwrap();
    let (dark, lit) = (luma(img.get(x, y)), luma(sink.get(x, y)));
    assert!(dark < 0.6 * lit, "pixel ({x}, {y}): {dark} in shadow vs {lit} lit");
}

/// The pixel a world point projects to (the inverse of the thesis's camera).
fn project(c: &rta1::camera::Camera, p: glam::DVec3, nx: u32, ny: u32) -> (u32, u32) {
    let q = p - c.eye;
    let s = c.focal / q.dot(c.dir);
    let x = q.dot(c.u) * s * f64::from(ny) + f64::from(nx) / 2.0;
    let y = f64::from(ny) / 2.0 - q.dot(c.v) * s * f64::from(ny);
    (x as u32, y as u32)
}

#[test]
fn program_04_follows_mirror_rays_until_the_depth_limit() {
    let (img, report) = ex04::run(None, 64, 48).unwrap();
    assert!(report.counts.reflection > 0);
    // Between two facing mirrors some chains of reflections reach the limit: the
    // program's "stopped at the depth limit" is not 0.
    assert!(report.counts.depth_limited > 0, "{:?}", report.counts);
    let s = ex04::scene();
    // The mirror's front reflects the scene: it must differ from a diffuse render.
    let diffuse = {
        let mut d = s.clone();
        d.objects[0].material.surface = rta1::scene::material::Surface::Diffuse;
        let mut sink = rta2::image::ImageSink::new();
        let settings =
            rta::render::Settings { width: 64, height: 48, threads: Some(1), ..Default::default() };
        rta::render::render(&d, &rta1::illum::thesis::Thesis::default(), &settings, &mut sink)
            .unwrap();
        sink
    };
    let front = ex04::MIRROR_CENTRE - glam::DVec3::Y * ex04::MIRROR_RADIUS;
    let (x, y) = project(&s.camera, front, 64, 48);
    assert_ne!(img.get(x, y), diffuse.get(x, y));
    // A deeper limit stops fewer rays, and changes the picture only where rays were stopped.
    let (_, deep) = ex04::run_to_depth(None, 64, 48, 8).unwrap();
    let (_, shallow) = ex04::run_to_depth(None, 64, 48, 2).unwrap();
    assert!(shallow.counts.depth_limited > report.counts.depth_limited);
    assert!(report.counts.depth_limited > deep.counts.depth_limited);
}

#[test]
fn program_05_refracts_through_glass_and_lets_light_through_its_shadow() {
    let (_, report) = ex05::run(None, 64, 48).unwrap();
    assert!(report.counts.refraction > 0);
    // The shadow function of §4.4: a point under the glass still receives light.
    let s = ex05::scene();
    let lamp = s.lamps[0].position;
    let centre = &s.objects[0].shape;
    let rta1::primitives::Primitive::Sphere(glass) = *centre else {
        panic!("object 0 is the glass sphere")
    };
    let d = glass.centre - lamp;
    let below = glass.centre + d * (glass.centre.z / -d.z);
    let ray = rta1::ray::Ray::new(below + glam::DVec3::Z * 1e-9, lamp - below);
    let through = s.transmittance(&Query::new(&ray).within((lamp - below).length()), true);
    assert!(through.min_element() > 0.9, "{through}");
    assert_eq!(
        s.transmittance(&Query::new(&ray).within((lamp - below).length()), false),
        glam::DVec3::ZERO
    );
}

#[test]
fn program_06_makes_vga_palettes_of_64_levels_and_stores_each_with_its_image() {
    let dir = scratch("06");
    let (frame, shown) = ex06::run(Some(&dir), 80, 50).unwrap();
    assert_eq!(shown.len(), 6);
    let vga = rta2::screen::Screen::by_name("vga").unwrap();
    let dac: Vec<u8> = (0..64).map(|l| vga.level_code(l)).collect();
    for s in &shown {
        let entries = &s.image.palette.colours;
        assert!(
            !entries.is_empty() && entries.len() <= 256,
            "{:?}: {} entries",
            s.kind,
            entries.len()
        );
        // Every entry is a value a 6-bit DAC can hold.
        assert!(entries.iter().flatten().all(|c| dac.contains(c)), "{:?}", s.kind);
        assert_eq!(s.image.indices.len(), (frame.width * frame.height) as usize);
        let file = dir.join(format!("06_vga_{}_{}.png", s.kind.name(), s.dither.name()));
        let reader = png::Decoder::new(std::io::BufReader::new(fs::File::open(&file).unwrap()))
            .read_info()
            .unwrap();
        assert_eq!(reader.info().color_type, png::ColorType::Indexed, "{}", file.display());
    }
    let rmse = |k: rta2::palette::PaletteKind, d: rta2::dither::Dither| {
        shown.iter().find(|s| s.kind == k && s.dither == d).unwrap().quality.rmse
    };
    use rta2::dither::Dither::None as Plain;
    use rta2::palette::PaletteKind::{Adaptive, Cube};
    // The image's own colours fit it far better than the fixed cube.
    assert!(
        rmse(Adaptive, Plain) < 0.5 * rmse(Cube, Plain),
        "{} vs {}",
        rmse(Adaptive, Plain),
        rmse(Cube, Plain)
    );
    // Dithering costs error pixel by pixel and wins it back in the blurred average.
    let q = |k: rta2::palette::PaletteKind, d: rta2::dither::Dither| {
        shown.iter().find(|s| s.kind == k && s.dither == d).unwrap().quality
    };
    let (plain, fs) = (q(Cube, Plain), q(Cube, rta2::dither::Dither::FloydSteinberg));
    assert!(
        fs.rmse > plain.rmse && fs.blurred_rmse < plain.blurred_rmse,
        "none {plain:?}, floyd-steinberg {fs:?}"
    );
}

#[test]
fn the_figures_program_draws_every_figure_and_measures_what_its_captions_say() {
    let dir = scratch("figures");
    let figs = figures::run(&dir, true).unwrap();
    for f in &figs {
        let size = match f.path.extension().and_then(|e| e.to_str()) {
            Some("png") => {
                let file = fs::File::open(&f.path).unwrap();
                let reader = png::Decoder::new(std::io::BufReader::new(file)).read_info().unwrap();
                (reader.info().width, reader.info().height)
            }
            Some("svg") => {
                let text = fs::read_to_string(&f.path).unwrap();
                let attr = |name: &str| -> u32 {
                    let at = text.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
                    text[at..].split('"').next().unwrap().parse().unwrap()
                };
                assert!(text.trim_end().ends_with("</svg>"), "{}", f.path.display());
                (attr("width"), attr("height"))
            }
            _ => {
                let text = fs::read_to_string(&f.path).unwrap();
                let lines: Vec<&str> = text.lines().collect();
                (lines.first().map_or(0, |l| l.len() as u32), lines.len() as u32)
            }
        };
        assert_eq!(size, f.size, "{}", f.path.display());
    }
    let note = |file: &str, name: &str| {
        let f = figs.iter().find(|f| f.path.ends_with(file)).unwrap();
        f.notes.iter().find(|n| n.0 == name).unwrap().1
    };
    // Fig. 1.2: jittered samples are much closer to the converged image than one ray.
    let (one, many) = (
        note("fig1_2_aliasing.png", "RMS error, 1 ray per pixel"),
        note("fig1_2_aliasing.png", "RMS error, jittered samples"),
    );
    assert!(many < 0.7 * one, "RMS error {many} with jittered samples vs {one} with one ray");
    // Fig. 1.2 with each method: a cone is about one ray per pixel and beats one ray, as
    // do adaptive supersampling and jittered samples (N camera rays for N samples).
    let m = |name: &str| note("fig1_2_methods.png", name);
    assert!(m("cone: camera rays per pixel") < 1.5, "{}", m("cone: camera rays per pixel"));
    for k in ["cone", "adaptive", "jitter"] {
        let e = m(&format!("{k}: RMS error"));
        assert!(e < m("none: RMS error"), "{k}: RMS error {e} against one ray's");
    }
    assert_eq!(m("jitter: camera rays per pixel"), m("jitter: samples per pixel"));
    // TIR: asin(1/1.5) = 41.81°; the rays at 50° and 65° are totally reflected.
    assert!(
        (note("fig2_3_2_4_optics.svg", "critical angle of glass (1.5) to air, degrees")
            - 41.810_314_895_778_6)
            .abs()
            < 1e-9
    );
    assert_eq!(note("fig2_3_2_4_optics.svg", "rays totally reflected in the right panel"), 2.0);
    // Fig. 2.8, m = 0.5 at α = 45°: Beckmann e^(−tan²α/m²)/cos³α = e^(−4)/cos³45°;
    // Trowbridge–Reitz m⁴ cos α/(cos²α (m² − 1) + 1)² = 0.16 cos 45°: the longer tail.
    let c45 = std::f64::consts::FRAC_1_SQRT_2;
    assert!(
        (note("fig2_8_microfacets.svg", "Beckmann D(45°) cos 45° / D(0)")
            - (-4.0f64).exp() / c45.powi(3))
        .abs()
            < 1e-12
    );
    assert!(
        (note("fig2_8_microfacets.svg", "Trowbridge-Reitz D(45°) cos 45° / D(0)") - 0.16 * c45)
            .abs()
            < 1e-12
    );
    // Fig. 2.3/2.4's caption: θt = asin(sin 45° / 1.5) = 28.13°.
    let theta_t = note("fig2_3_2_4_optics.svg", "refraction angle into glass at 45°, degrees");
    assert!(
        (theta_t - (c45 / 1.5).asin().to_degrees()).abs() < 1e-9 && (theta_t - 28.1).abs() < 0.05
    );
    // Fig. 2.8's log panel: at 80° Beckmann is far below 1e-6 of its peak, Trowbridge–Reitz
    // about 0.07 (the caption's numbers), and its sphere has the brightest ring.
    assert!(note("fig2_8_microfacets.svg", "Beckmann D(80°) / D(0)") < 1e-6);
    let tr80 = note("fig2_8_microfacets.svg", "Trowbridge-Reitz D(80°) / D(0)");
    assert!((tr80 - 0.07).abs() < 0.01, "{tr80}");
    let core = |name: &str| note("fig2_8_spheres.png", name);
    let beckmann = core("Beckmann: share of the image in the highlight's core");
    assert!(core("Trowbridge-Reitz: share of the image in the highlight's core") < beckmann);
    assert!(core("two-scale: share of the image in the highlight's core") < beckmann);
    // The camera diagram is drawn from Camera::ray, and P is the chapter's O + y·v + x·u.
    assert!(note("ch2_camera.svg", "distance of P from the image plane") < 1e-12);
    assert!(note("ch2_camera.svg", "distance of P from O + y·v + x·u") < 1e-12);
    // Chapter 2's images: the burnt floor, the depth limit, the flat bands of cel shading.
    assert!(note("ch2_03_shadows.png", "share of pixels burnt to white") > 0.01);
    assert!(note("ch2_03_shadows.png", "lamp light In/h² on the floor below the lamp") > 1.0);
    let (d2, d6) = (
        note("ch2_04_mirror.png", "rays stopped at depth limit 2"),
        note("ch2_04_mirror.png", "rays stopped at depth limit 6"),
    );
    assert!(d2 > 2.0 * d6 && d6 > 0.0, "depth 2: {d2}, depth 6: {d6}");
    assert!(note("ch2_07_new_model.png", "share of black outline pixels") > 0.002);
    assert!(note("ch2_05_glass.png", "refracted rays") > 0.0);
    assert_eq!(note("ch2_models.png", "bouknight: shadow rays"), 0.0);
    assert_eq!(note("ch2_models.png", "phong: reflection rays"), 0.0);
    assert!(note("ch2_models.png", "whitted: reflection rays") > 0.0);
    assert!(note("ch2_models.png", "cook-torrance: reflection rays") > 0.0);
    // Chapter 3's: the codes of 0.5, and the palettes' errors.
    assert_eq!(note("ch3_encodings.png", "direct code of 0.5"), 128.0);
    assert_eq!(note("ch3_encodings.png", "sRGB code of 0.5"), 188.0);
    assert!(
        note("ch3_06_palette_vga.png", "RMSE adaptive")
            < note("ch3_06_palette_vga.png", "RMSE cube")
    );
    assert_eq!(note("ch3_08_new_display.txt", "lines"), 24.0);
    // Fig. 3.5: inside the point lamp's shadow almost no light, outside almost all; the
    // lamp with a radius lights the inner point partly and shades the outer one partly.
    let pen = |name: &str| note("fig3_5_penumbra.png", name);
    let (point_in, point_out) = (
        pen("point lamp: light at 0.85 of the shadow radius"),
        pen("point lamp: light at 1.15 of the shadow radius"),
    );
    let (area_in, area_out) = (
        pen("lamp of radius 1: light at 0.85 of the shadow radius"),
        pen("lamp of radius 1: light at 1.15 of the shadow radius"),
    );
    assert!(
        point_in < 0.1 && point_out > 0.8,
        "point lamp: {point_in} inside, {point_out} outside"
    );
    assert!(
        area_in > point_in + 0.1 && area_out < point_out - 0.1,
        "lamp of radius 1: {area_in} inside, {area_out} outside"
    );
    // Fig. 3.6: the lens changes nothing in the plane of focus, and blurs in front and behind.
    let dof = |name: &str| note("fig3_6_depth_of_field.png", name);
    let focus = dof("RMS lens − pinhole around the sphere in focus");
    assert!(focus < 0.2 * dof("RMS lens − pinhole around the nearest sphere"));
    assert!(focus < 0.2 * dof("RMS lens − pinhole around the farthest sphere"));
    // PC RT: at most 128 entries, at most 16 levels per channel survive; dithering trades
    // pixel error for a better blurred average.
    let pc = |name: &str| note("fig_pcrt_banding.png", name);
    assert!(pc("palette entries") <= 128.0);
    assert!(pc("red levels, PC RT") <= 16.0 && pc("red levels, true colour") > 16.0);
    assert!(
        pc("blurred RMSE, PC RT with Floyd-Steinberg")
            < pc("blurred RMSE, PC RT without dithering")
    );
}

/// Every program in `rta/examples/` is compiled into the test binary by a
/// `#[path = "../rta/examples/NAME.rs"]` module of some file in `tests/` (this one for the
/// walkthrough's own programs), whose tests call it: an example nobody runs would rot.
#[test]
fn every_example_is_included_and_run_by_a_test() {
    let mut found: Vec<String> = fs::read_dir(repo().join("rta/examples"))
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".rs"))
        .collect();
    found.sort();
    assert!(found.len() >= 6, "{found:?}");
    let tests: String = fs::read_dir(repo().join("tests"))
        .unwrap()
        .filter_map(|e| fs::read_to_string(e.ok()?.path()).ok())
        .collect();
    let missing: Vec<&String> = found
        .iter()
        .filter(|n| !tests.contains(&format!("#[path = \"../rta/examples/{n}\"]")))
        .collect();
    assert!(missing.is_empty(), "examples no test includes: {missing:?}");
}

#[test]
fn the_committed_figures_are_the_ones_the_chapters_show() {
    for lang in ["en", "es"] {
        for (file, text) in chapters(lang) {
            for name in text.split("](figures/").skip(1).filter_map(|s| s.split(')').next()) {
                assert!(
                    repo().join("rta/src/book/figures").join(name).is_file(),
                    "{lang}/{file} shows figures/{name}, which is not committed"
                );
            }
        }
    }
}

// ---------------------------------------------------------------------------------
// The Spanish edition.

fn chapters(lang: &str) -> Vec<(String, String)> {
    let mut v: Vec<(String, String)> = fs::read_dir(repo().join("rta/src/book").join(lang))
        .unwrap()
        .filter_map(|e| {
            let p = e.ok()?.path();
            (p.extension()? == "md").then(|| {
                (
                    p.file_name().unwrap().to_string_lossy().into_owned(),
                    fs::read_to_string(&p).unwrap(),
                )
            })
        })
        .collect();
    v.sort();
    v
}

/// The heading levels outside code blocks, and the code blocks, of a chapter.
fn structure(text: &str) -> (Vec<usize>, Vec<String>) {
    let (mut headings, mut blocks) = (Vec::new(), Vec::new());
    let mut block: Option<String> = None;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            match block.take() {
                Some(b) => blocks.push(b),
                None => block = Some(format!("{}\n", line.trim())),
            }
        } else if let Some(b) = block.as_mut() {
            b.push_str(line);
            b.push('\n');
        } else if line.starts_with('#') {
            headings.push(line.chars().take_while(|&c| c == '#').count());
        }
    }
    assert!(block.is_none(), "unclosed code block");
    (headings, blocks)
}

#[test]
fn every_english_chapter_has_its_spanish_counterpart_with_the_same_headings_and_code() {
    let (en, es) = (chapters("en"), chapters("es"));
    let names = |v: &[(String, String)]| v.iter().map(|c| c.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(&en), names(&es), "the two editions have different chapter files");
    assert!(en.len() >= 5, "chapters: {:?}", names(&en));
    for ((file, e), (_, s)) in en.iter().zip(&es) {
        let (eh, eb) = structure(e);
        let (sh, sb) = structure(s);
        assert_eq!(eh, sh, "{file}: heading levels differ between en and es");
        assert_eq!(eb.len(), sb.len(), "{file}: number of code blocks differs");
        for (k, (a, b)) in eb.iter().zip(&sb).enumerate() {
            // Rust blocks are the same tested code (their comments may be translated);
            // text blocks (pseudo-code, commands) may be translated but not retyped.
            assert_eq!(
                a.lines().next(),
                b.lines().next(),
                "{file}: code block {k} has a different kind"
            );
            if a.starts_with("```rust") {
                assert_eq!(strip_comments(a), strip_comments(b), "{file}: code block {k} differs");
            }
        }
        if file.contains("glossary") {
            continue;
        }
        assert!(eb.iter().any(|b| b.starts_with("```rust")), "{file}: no tested code");
        for (en_heading, es_heading) in [
            ("## Exercise", "## Ejercicio"),
            ("## Further reading", "## Lecturas"),
            ("## Where next", "## Hacia dónde seguir"),
        ] {
            assert!(e.contains(en_heading), "{file}: no \"{en_heading}\"");
            assert!(s.contains(es_heading), "{file}: sin \"{es_heading}\"");
        }
    }
    let book = fs::read_to_string(repo().join("rta/src/book/mod.rs")).unwrap();
    for (file, _) in &en {
        for lang in ["en", "es"] {
            assert!(
                book.contains(&format!("/book/{lang}/{file}\"")),
                "rta/src/book/mod.rs does not include {lang}/{file}"
            );
        }
    }
}

/// A code block without `//` comments, without the `#` comments of the scene-file lines
/// it quotes (lines of numbers), and without trailing blanks.
fn strip_comments(block: &str) -> String {
    block
        .lines()
        .map(|l| {
            let l = l.split("//").next().unwrap_or("");
            match l.split_once(" #") {
                Some((numbers, _))
                    if !numbers.trim().is_empty()
                        && numbers.chars().all(|c| c.is_ascii_digit() || " .-".contains(c)) =>
                {
                    numbers.trim_end()
                }
                _ => l.trim_end(),
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

// ---------------------------------------------------------------------------------
// What the chapters state, checked against the code.

/// Chapter 1 names `rta`'s commands and their number; they are the CLI's subcommands.
#[test]
fn chapter_1_names_every_command_rta_has() {
    use clap::CommandFactory;
    let names: Vec<String> = rta::cli::Cli::command()
        .get_subcommands()
        .map(|c| c.get_name().to_owned())
        .filter(|n| n != "help")
        .collect();
    let words = [
        "none", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
        "eleven", "twelve",
    ];
    for (lang, file, has) in [("en", "01_rta.md", "has"), ("es", "01_rta.md", "tiene")] {
        let text = fs::read_to_string(repo().join("rta/src/book").join(lang).join(file)).unwrap();
        let count = if lang == "en" {
            words[names.len()].to_owned()
        } else {
            [
                "ninguna", "una", "dos", "tres", "cuatro", "cinco", "seis", "siete", "ocho",
                "nueve", "diez", "once", "doce",
            ][names.len()]
            .to_owned()
        };
        let noun = if lang == "en" { "commands" } else { "órdenes" };
        let claim = format!("`rta` {has} {count} {noun}");
        assert!(text.contains(&claim), "{lang}/{file} does not say \"{claim}\"");
        for n in &names {
            assert!(text.contains(&format!("`{n}`")), "{lang}/{file} does not name `{n}`");
        }
    }
}

/// Fig. 3.5's caption: under the thesis model a lamp with a radius casts the same hard
/// shadow as a point lamp; only a model that asks for area sampling sees a penumbra.
#[test]
fn the_thesis_model_casts_a_hard_shadow_from_a_lamp_with_a_radius() {
    let mut scene = ex03::scene();
    let settings = rta::render::Settings {
        width: 48,
        height: 36,
        spp: 4,
        threads: Some(1),
        ..Default::default()
    };
    let render = |s: &rta1::scene::Scene, m: &dyn rta1::illum::IlluminationModel| {
        let mut sink = rta2::image::ImageSink::new();
        rta::render::render(s, m, &settings, &mut sink).unwrap();
        sink
    };
    let thesis = rta1::illum::thesis::Thesis::default();
    let point = render(&scene, &thesis);
    scene.lamps[0].radius = 1.0;
    assert_eq!(render(&scene, &thesis), point, "the thesis model sampled the lamp's area");
    let soft = rta::book::solutions::soft_shadows::SoftThesis::default();
    assert_ne!(render(&scene, &soft), point);
}

/// Program 08 prints on paper: white takes no ink, black the most.
#[test]
fn the_line_printer_puts_most_ink_where_the_picture_is_darkest() {
    assert_eq!(figures::ex08::character([1.0; 3]), b' ');
    assert_eq!(figures::ex08::character([0.0; 3]), b'@');
    assert!(
        figures::ex08::character([0.3; 3]) != b' ' && figures::ex08::character([0.3; 3]) != b'@'
    );
}

/// Chapter 3 quotes program 08's page; it is the committed file and what the program prints.
#[test]
fn chapter_3_quotes_the_line_printer_page_the_program_prints() {
    let committed =
        fs::read_to_string(repo().join("rta/src/book/figures/ch3_08_new_display.txt")).unwrap();
    let dir = scratch("page");
    let fig = figures::steps::line_printer(&dir).unwrap();
    assert_eq!(fs::read_to_string(fig.path).unwrap(), committed);
    for lang in ["en", "es"] {
        let text =
            fs::read_to_string(repo().join("rta/src/book").join(lang).join("03_rta2.md")).unwrap();
        assert!(text.contains(&format!("```text\n{committed}```")), "{lang}/03_rta2.md");
    }
}

/// Chapter 2 quotes `rta inspect`'s trees of two pixels of the default scene: the
/// committed text is what the command prints today.
#[test]
fn chapter_2_quotes_the_trees_rta_inspect_prints() {
    for (file, args) in [
        ("ch2_inspect_shadow.txt", &["inspect", "--pixel", "500,300"][..]),
        ("ch2_inspect_glass.txt", &["inspect", "--pixel", "240,240", "--max-depth", "1"][..]),
    ] {
        let committed = fs::read_to_string(repo().join("rta/src/book/figures").join(file)).unwrap();
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_rta-under-test"))
            .args(args)
            .output()
            .unwrap_or_else(|e| panic!("cannot run rta: {e}"));
        assert_eq!(String::from_utf8_lossy(&o.stdout), committed, "{file}: rta {args:?}");
        for lang in ["en", "es"] {
            let text =
                fs::read_to_string(repo().join("rta/src/book").join(lang).join("02_rta1.md"))
                    .unwrap();
            assert!(
                text.contains(&format!("```text\n{committed}```")),
                "{lang}/02_rta1.md: {file}"
            );
        }
    }
}

/// Chapters 2 and 3 show an image after each step: count them, and the glossary's rows.
#[test]
fn chapters_2_and_3_show_their_images_and_the_glossary_has_forty_terms() {
    for lang in ["en", "es"] {
        let images = |file: &str| {
            let text =
                fs::read_to_string(repo().join("rta/src/book").join(lang).join(file)).unwrap();
            text.matches("](figures/").count()
        };
        assert!(images("02_rta1.md") >= 7, "{lang}: {} images in chapter 2", images("02_rta1.md"));
        assert!(images("03_rta2.md") >= 3, "{lang}: {} images in chapter 3", images("03_rta2.md"));
        let glossary =
            fs::read_to_string(repo().join("rta/src/book").join(lang).join("00_glossary.md"))
                .unwrap();
        let rows = glossary.lines().filter(|l| l.starts_with("| *")).count();
        assert!(rows >= 40, "{lang}: {rows} glossary entries");
        // Every entry names a Rust item, as a link rustdoc checks.
        assert!(glossary.lines().filter(|l| l.starts_with("| *")).all(|l| l.contains("[`")));
    }
}

/// No chapter holds an exercise's solution: they are in `book::solutions`.
#[test]
fn no_chapter_holds_a_solution() {
    for lang in ["en", "es"] {
        for (file, text) in chapters(lang) {
            for marker in ["<details", "Solution</summary>", "Solución</summary>"] {
                assert!(!text.contains(marker), "{lang}/{file} contains {marker}");
            }
        }
    }
}

// ---------------------------------------------------------------------------------
// The exercises' solutions (rta::book::solutions).

#[test]
fn solution_0_counts_the_rays_of_a_render() {
    use rta::book::solutions::ray_counts::{counts, predicted};
    let c = counts(40, 30, 4).unwrap();
    let (camera, shadow_bound) = predicted(40, 30, 4, 2, &c);
    assert_eq!(c.camera, 4800);
    assert_eq!(c.camera, camera);
    assert!(c.shadow > 0 && c.shadow <= shadow_bound, "{c:?}");
}

#[test]
fn solution_1_the_scene_error_points_past_the_sphere() {
    let (message, code) = rta::book::solutions::scene_error::message();
    assert_eq!(code, 2);
    // The lamp count was taken as the surface type; the error is lines after the mistake.
    assert_eq!(message, "nosurface.rta:10:1: expected lamp radius (a number), found end of file");
}

#[test]
fn solution_1_a_split_frame_is_the_full_frame() {
    use rta::book::solutions::split_frame::stitched;
    let scene = rta::scene::load(None).unwrap();
    let model = rta1::illum::thesis::Thesis::default();
    let mut full = rta2::image::ImageSink::new();
    let settings = rta::render::Settings { width: 64, height: 40, spp: 2, ..Default::default() };
    rta::render::render(&scene, &model, &settings, &mut full).unwrap();
    for split in [1, 17, 39] {
        assert_eq!(stitched(&scene, &model, (64, 40), split, 2), full.pixels, "split at {split}");
    }
}

#[test]
fn solution_2_romney_attenuation() {
    use glam::DVec3;
    use rta::book::solutions::romney::Romney;
    use rta1::illum::thesis::Thesis;
    let scene = rta::scene::load(None).unwrap();
    let render_with = |model: &dyn rta1::illum::IlluminationModel, scene: &rta1::scene::Scene| {
        let mut sink = rta2::image::ImageSink::new();
        let settings =
            rta::render::Settings { width: 40, height: 30, threads: Some(1), ..Default::default() };
        rta::render::render(scene, model, &settings, &mut sink).unwrap();
        sink
    };
    // x = 2 is the thesis model, bit for bit, on every surface type of the default scene.
    assert_eq!(
        render_with(&Romney { x: 2.0, base: Thesis::default() }, &scene),
        render_with(&Thesis::default(), &scene)
    );
    // x = 1: a floor point straight below a lamp at height h gets IA·C + In·C/h.
    let (h, c, ia, lamp) = (4.0, 0.5, 0.2, 30.0);
    let floor_only = rta1::scene::Scene {
        camera: rta1::camera::Camera::thesis(DVec3::new(0.5, 0.5, 10.0), -DVec3::Z, 1.0),
        lamps: vec![rta1::scene::Lamp {
            position: DVec3::new(0.5, 0.5, h),
            colour: DVec3::splat(lamp),
            ..Default::default()
        }],
        floor: Some(rta1::primitives::floor::Floor {
            colour1: DVec3::splat(c),
            colour2: DVec3::splat(c),
        }),
        ambient: DVec3::splat(ia),
        ..Default::default()
    };
    let pixel = |model: &dyn rta1::illum::IlluminationModel| {
        rta1::trace::Tracer::new(&floor_only, model, 5).pixel(
            0,
            0,
            rta1::trace::Frame { width: 1, height: 1, spp: 1, seed: 0 },
            &mut Default::default(),
        )
    };
    let got = pixel(&Romney { x: 1.0, base: Thesis::default() });
    let want = ia * c + lamp * c / h;
    assert!((got - DVec3::splat(want)).abs().max_element() < 1e-12, "{got} vs {want}");
    // And the thesis model there gives In·C/h², so the exercise changed what it claims to.
    let thesis = pixel(&Thesis::default());
    assert!((thesis - DVec3::splat(ia * c + lamp * c / (h * h))).abs().max_element() < 1e-12);
    // With a render of program 03's scene: 1/d lights the far floor more than 1/d².
    let s03 = ex03::scene();
    let (romney, plain) = (
        render_with(&Romney { x: 1.0, base: Thesis::default() }, &s03),
        render_with(&Thesis::default(), &s03),
    );
    let mean =
        |img: &rta2::image::ImageSink| img.pixels.iter().map(|&p| f64::from(luma(p))).sum::<f64>();
    assert!(mean(&romney) > mean(&plain));
    let dir = scratch("romney");
    rta::walkthrough::render_to_png(
        &s03,
        &Romney { x: 1.0, base: Thesis::default() },
        &rta::render::Settings { width: 40, height: 30, threads: Some(1), ..Default::default() },
        Some(&dir.join("romney.png")),
    )
    .unwrap();
    assert!(fs::metadata(dir.join("romney.png")).unwrap().len() > 0);
}

#[test]
fn solution_2_soft_shadows_give_the_thesis_model_a_penumbra() {
    use glam::DVec3;
    use rta::book::solutions::soft_shadows::SoftThesis;
    use rta1::primitives::Primitive;
    use rta1::scene::{Lamp, Object};
    // A ball of radius 0.8 at height 1.2 under a lamp at height 5, straight above it.
    let (lamp_h, centre_h, r) = (5.0f64, 1.2f64, 0.8f64);
    let shadow_r = lamp_h * r / ((lamp_h - centre_h).powi(2) - r * r).sqrt();
    let scene = |radius: f64, with_ball: bool| rta1::scene::Scene {
        objects: if with_ball {
            vec![Object {
                shape: Primitive::Sphere(rta1::primitives::quadric::Sphere {
                    centre: DVec3::new(0.0, 0.0, centre_h),
                    radius: r,
                }),
                ..Default::default()
            }]
        } else {
            Vec::new()
        },
        lamps: vec![Lamp {
            position: DVec3::new(0.0, 0.0, lamp_h),
            colour: DVec3::splat(40.0),
            radius,
        }],
        floor: Some(rta1::primitives::floor::Floor {
            colour1: DVec3::splat(0.7),
            colour2: DVec3::splat(0.7),
        }),
        ambient: DVec3::ZERO, // only the lamp's light counts
        ..Default::default()
    };
    // A floor point just inside the point lamp's shadow, seen from straight above.
    let p = DVec3::new(0.9 * shadow_r, 0.0, 0.0);
    let light = |radius: f64, with_ball: bool, model: &dyn rta1::illum::IlluminationModel| {
        let mut s = scene(radius, with_ball);
        // A pixel 5 mm wide on the floor: focal distance 10, 5 cm above it.
        s.camera = rta1::camera::Camera::thesis(p + DVec3::new(0.0, 0.0, 0.05), -DVec3::Z, 10.0);
        let tracer = rta1::trace::Tracer::new(&s, model, 5);
        tracer
            .pixel(
                0,
                0,
                rta1::trace::Frame { width: 1, height: 1, spp: 1024, seed: 7 },
                &mut Default::default(),
            )
            .x
    };
    let soft = SoftThesis::default();
    let thesis = rta1::illum::thesis::Thesis::default();
    let lit = light(1.0, false, &soft);
    let (hard, penumbra) = (light(1.0, true, &thesis) / lit, light(1.0, true, &soft) / lit);
    assert!(hard < 0.05, "the thesis model lights a shadowed point: {hard}");
    assert!(penumbra > 0.1 && penumbra < 0.9, "no penumbra: {penumbra}");
}

#[test]
fn solution_2_the_cone_is_a_quadric_with_stable_roots() {
    use glam::DVec3;
    use rta::book::solutions::cone::Cone;
    use rta1::primitives::Shape;
    use rta1::ray::Ray;
    let cone = Cone { apex: DVec3::new(1.0, 2.0, 3.0), k: 0.5 };
    // A ray across the axis at height z meets the cone at ±k(z − z0) from the axis.
    let z = 7.0;
    let ray = Ray::new(DVec3::new(-10.0, 2.0, z), DVec3::X);
    let (t0, t1) = cone.roots(&ray).unwrap();
    let half = cone.k * (z - cone.apex.z);
    assert!((ray.at(t0).x - (cone.apex.x - half)).abs() < 1e-12, "{t0}");
    assert!((ray.at(t1).x - (cone.apex.x + half)).abs() < 1e-12, "{t1}");
    // The normal is the gradient: perpendicular to the cone's line through the apex.
    let hit = ray.at(t1);
    let n = cone.surface_at(hit).normal;
    assert!((n.length() - 1.0).abs() < 1e-12);
    assert!(n.dot((hit - cone.apex).normalize()).abs() < 1e-12);
    assert!(n.x > 0.0 && n.z < 0.0);
    // A ray along the axis, above the apex, never meets it (a = −k² dz², c < 0: a hit
    // only at the apex region); a ray parallel to the axis outside it meets one nappe.
    let parallel = Ray::new(DVec3::new(3.0, 2.0, -50.0), DVec3::Z);
    let (a, b) = cone.roots(&parallel).unwrap();
    for t in [a, b] {
        let q = parallel.at(t) - cone.apex;
        assert!((q.x * q.x + q.y * q.y - cone.k * cone.k * q.z * q.z).abs() < 1e-9);
    }
}

#[test]
fn solution_3_floyd_steinberg_by_hand_is_the_library() {
    use rta::book::solutions::dither_by_hand::{by_hand, by_library};
    assert_eq!(by_hand(&[160.0; 4], 2, 2), [255, 0, 255, 255]);
    assert_eq!(by_library(&[160; 4], 2, 2), [255, 0, 255, 255]);
    // The chapter's worked example, grey 64: one white pixel of four.
    assert_eq!(by_hand(&[64.0; 4], 2, 2), [0, 0, 0, 255]);
    assert_eq!(by_library(&[64; 4], 2, 2), [0, 0, 0, 255]);
    // On a larger image the two agree pixel by pixel.
    let ramp: Vec<u8> = (0..64u32).map(|i| (i * 4) as u8).collect();
    let as_f32: Vec<f32> = ramp.iter().map(|&v| f32::from(v)).collect();
    assert_eq!(by_hand(&as_f32, 8, 8), by_library(&ramp, 8, 8));
}

#[test]
fn solution_3_a_grey_screen_stores_the_luma_of_every_pixel() {
    use rta::book::solutions::grey_screen::{level, GreyScreen};
    let dir = scratch("grey");
    let path = dir.join("sparc.pgm");
    let scene = rta::scene::load(Some(&repo().join("scenes/sparc.rta"))).unwrap();
    let model = rta1::illum::thesis::Thesis::default();
    let settings = rta::render::Settings { width: 48, height: 36, ..Default::default() };
    let mut screen = GreyScreen::new(&path);
    rta::render::render(&scene, &model, &settings, &mut screen).unwrap();
    let mut colour = rta2::image::ImageSink::new();
    rta::render::render(&scene, &model, &settings, &mut colour).unwrap();
    let pgm = fs::read(&path).unwrap();
    let header = b"P5\n48 36\n255\n";
    assert_eq!(&pgm[..header.len()], header);
    assert_eq!(pgm.len(), header.len() + 48 * 36);
    for (k, g) in pgm[header.len()..].iter().enumerate() {
        assert_eq!(*g, level(colour.pixels[k]), "pixel {k}");
    }
}

#[test]
fn solution_4_snells_window() {
    use rta::book::solutions::snell_window::{critical_angle_of_water, leaves_water};
    let c = critical_angle_of_water();
    assert!((c - 48.753).abs() < 1e-3, "{c}");
    assert!(leaves_water(48.0).is_some());
    assert!(leaves_water(49.0).is_none());
    // At the critical angle the transmitted ray grazes the surface.
    let t = leaves_water(c - 1e-6).unwrap();
    assert!(t.y.abs() < 1e-2 && t.y > 0.0);
}

#[test]
fn solution_4_the_path_of_one_ray_through_a_mirror() {
    use rta::book::solutions::ray_path::Recorder;
    use rta1::scene::material::Surface;
    let scene = ex04::scene();
    // Look for a pixel whose camera ray meets a mirror whose reflected ray meets something.
    let mut checked = 0;
    for j in (0..48).step_by(3) {
        for i in (0..64).step_by(3) {
            let recorder = Recorder::default();
            let tracer = rta1::trace::Tracer::new(&scene, &recorder, 5);
            let value = tracer.pixel(
                i,
                j,
                rta1::trace::Frame { width: 64, height: 48, spp: 1, seed: 0 },
                &mut Default::default(),
            );
            let path = recorder.path();
            let Some(first) = path.first() else { continue };
            // The first record is the camera ray's hit, and its light is the pixel.
            assert_eq!(first.depth, 0, "pixel ({i}, {j})");
            assert_eq!(first.light, value, "pixel ({i}, {j})");
            if first.surface != Surface::Mirror || path.len() < 2 {
                continue;
            }
            // The mirror's light is its colour times the light its reflected ray brought.
            assert_eq!(path[1].depth, 1);
            let want = first.colour * path[1].light;
            assert!(
                (first.light - want).abs().max_element() < 1e-12,
                "{:?} vs {want}",
                first.light
            );
            checked += 1;
        }
    }
    assert!(checked > 5, "only {checked} mirror pixels reflect an object");
}
