//! The walkthrough (`rta/src/book`): every program it uses runs here, every exercise's
//! reference solution is checked here, and the Spanish edition is checked against the
//! English one. (Its ` ```rust ` blocks are doctests of the `rta` crate.)

#![allow(clippy::unwrap_used)]

use rta1::scene::Query;
use std::fs;
use std::path::{Path, PathBuf};

#[allow(dead_code, clippy::needless_update)] // main is not called here; struct updates keep examples future-proof
#[path = "../rta/examples/01_ray_through_a_pixel.rs"]
mod ex01;
#[allow(dead_code, clippy::needless_update)] // main is not called here; struct updates keep examples future-proof
#[path = "../rta/examples/02_first_sphere.rs"]
mod ex02;
#[allow(dead_code, clippy::needless_update)] // main is not called here; struct updates keep examples future-proof
#[path = "../rta/examples/03_shadows.rs"]
mod ex03;
#[allow(dead_code, clippy::needless_update)] // main is not called here; struct updates keep examples future-proof
#[path = "../rta/examples/04_mirror.rs"]
mod ex04;
#[allow(dead_code, clippy::needless_update)] // main is not called here; struct updates keep examples future-proof
#[path = "../rta/examples/05_glass.rs"]
mod ex05;
#[allow(dead_code, clippy::needless_update)] // main is not called here; struct updates keep examples future-proof
#[path = "../rta/examples/06_palette_vga.rs"]
mod ex06;
#[allow(dead_code, clippy::needless_update)] // main is not called here; struct updates keep examples future-proof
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
    let s = ex04::scene();
    // The mirror's centre reflects the scene behind the camera: not the mirror's own
    // (white) colour times the ambient alone — it must differ from a diffuse render.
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
    let (x, y) = project(&s.camera, glam::DVec3::new(0.0, 1.0 - 1.3, 1.3), 64, 48);
    assert_ne!(img.get(x, y), diffuse.get(x, y));
}

#[test]
fn program_05_refracts_through_glass_and_lets_light_through_its_shadow() {
    let (_, report) = ex05::run(None, 64, 48).unwrap();
    assert!(report.counts.refraction > 0);
    // The shadow function of §4.4: a point under the glass still receives light.
    let s = ex05::scene();
    let lamp = s.lamps[0].position;
    let centre = s.objects[0].shape;
    let rta1::primitives::Primitive::Sphere(glass) = centre else {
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
        let file = fs::File::open(&f.path).unwrap();
        let decoder = png::Decoder::new(std::io::BufReader::new(file));
        let reader = decoder.read_info().unwrap();
        assert_eq!((reader.info().width, reader.info().height), f.size, "{}", f.path.display());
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
    // TIR: asin(1/1.5) = 41.81°; the rays at 50° and 65° are totally reflected.
    assert!(
        (note("fig2_3_2_4_optics.png", "critical angle of glass (1.5) to air, degrees")
            - 41.810_314_895_778_6)
            .abs()
            < 1e-9
    );
    assert_eq!(note("fig2_3_2_4_optics.png", "rays totally reflected in the right panel"), 2.0);
    // Fig. 2.8, m = 0.5 at α = 45°: Beckmann e^(−tan²α/m²)/cos³α = e^(−4)/cos³45°;
    // Trowbridge–Reitz m⁴ cos α/(cos²α (m² − 1) + 1)² = 0.16 cos 45°: the longer tail.
    let c45 = std::f64::consts::FRAC_1_SQRT_2;
    assert!(
        (note("fig2_8_microfacets.png", "Beckmann D(45°) cos 45° / D(0)")
            - (-4.0f64).exp() / c45.powi(3))
        .abs()
            < 1e-12
    );
    assert!(
        (note("fig2_8_microfacets.png", "Trowbridge-Reitz D(45°) cos 45° / D(0)") - 0.16 * c45)
            .abs()
            < 1e-12
    );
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
        assert!(eb.iter().any(|b| b.starts_with("```rust")), "{file}: no tested code");
        assert!(e.contains("## Exercise"), "{file}: no exercise");
        assert!(s.contains("## Ejercicio"), "{file}: sin ejercicio");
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

/// A code block without `//` comments and trailing blanks.
fn strip_comments(block: &str) -> String {
    block
        .lines()
        .map(|l| l.split("//").next().unwrap_or("").trim_end())
        .collect::<Vec<_>>()
        .join("\n")
}

// ---------------------------------------------------------------------------------
// Exercise solutions too long for the chapters.

/// Chapter 2's exercise: Romney's atmospheric attenuation `1/d^x` (thesis §3.5.2) on
/// diffuse surfaces, the thesis model everywhere else.
mod romney {
    use rta1::illum::terms::{ambient, lambert};
    use rta1::illum::thesis::Thesis;
    use rta1::illum::IlluminationModel;
    use rta1::scene::material::Surface;
    use rta1::scene::SurfaceHit;
    use rta1::trace::{Context, LampLight};
    use rta1::Rgb;

    /// The thesis model with `1/|LP|^x` in place of `1/|LP|²` on type-0 surfaces.
    pub struct Romney {
        pub x: f64,
        pub base: Thesis,
    }

    impl IlluminationModel for Romney {
        fn shade(&self, hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
            if hit.surface != Surface::Diffuse {
                return self.base.shade(hit, ctx);
            }
            let n = hit.facing_normal();
            let mut i = ambient(n, self.base.k1, self.base.k2, ctx.scene().ambient, hit.colour);
            ctx.for_each_lamp(hit, |light| {
                // lambert divides by |LP|²; scale by |LP|² / |LP|^x to leave 1/|LP|^x.
                let scale =
                    if self.x == 2.0 { 1.0 } else { light.dist2 / light.dist2.sqrt().powf(self.x) };
                i += lambert(
                    &LampLight { intensity: light.intensity * scale, ..light },
                    n,
                    hit.colour,
                );
            });
            i
        }
    }
}

#[test]
fn exercise_2_romney_attenuation() {
    use glam::DVec3;
    use romney::Romney;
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
    let romney = Romney { x: 1.0, base: Thesis::default() };
    let tracer = rta1::trace::Tracer::new(&floor_only, &romney, 5);
    let got = tracer.pixel(0, 0, 1, 1, 1, 0, &mut Default::default());
    let want = ia * c + lamp * c / h;
    assert!((got - DVec3::splat(want)).abs().max_element() < 1e-12, "{got} vs {want}");
    // And the thesis model there gives In·C/h², so the exercise changed what it claims to.
    let thesis = rta1::trace::Tracer::new(&floor_only, &Thesis::default(), 5).pixel(
        0,
        0,
        1,
        1,
        1,
        0,
        &mut Default::default(),
    );
    assert!((thesis - DVec3::splat(ia * c + lamp * c / (h * h))).abs().max_element() < 1e-12);
}
