//! Walkthrough: the thesis's figures, reproduced from the code.
//!
//! `cargo run --release --example figures -- OUTDIR [--quick]`
//!
//! Writes one PNG or SVG per figure into OUTDIR (the walkthrough shows the copies
//! committed in `rta/src/book/figures/`, made with `OUTDIR = rta/src/book/figures`).
//! `--quick` uses fewer samples and smaller images; `cargo test` runs it that way.
//!
//! | file | thesis figure |
//! |---|---|
//! | `ch2_*.png`, `ch3_*.png`, `ch3_08_new_display.txt` | the outputs of programs `02`–`08`, shown after each step of chapters 2 and 3 |
//! | `ch2_camera.svg` | §4.3.1–4.3.3: the observer, labelled |
//! | `fig1_2_aliasing.png` | fig. 1.2: stair steps at 320×200, and what jittered samples do |
//! | `fig1_2_methods.png` | fig. 1.2 with each cure of chapter 3: one ray, adaptive supersampling, cones, jittered samples (`figures/antialias.rs`) |
//! | `fig2_3_2_4_optics.svg` | figs. 2.3 and 2.4: reflection and refraction geometry, and total internal reflection, labelled |
//! | `fig_pcrt_banding.png` | appendix A: the IBM PC RT's 16 levels per channel, and its banding |
//! | `fig2_8_microfacets.svg`, `fig2_8_spheres.png` | fig. 2.8: microfacet distributions D side by side, and a sphere with each |
//! | `fig3_5_penumbra.png` | fig. 3.5: a penumbra from a lamp with a radius (area light) |
//! | `fig3_6_depth_of_field.png` | fig. 3.6: depth of field through a thin lens |

use rta::render::Settings;
use rta1::scene::Scene;
use rta2::image::{Encoding, ImageSink};
use rta2::store::{save, Format};
use rta2::Linear;
use std::collections::HashSet;
use std::path::{Path, PathBuf};

#[path = "figures/antialias.rs"]
pub mod antialias;
#[path = "02_first_sphere.rs"]
#[allow(dead_code, clippy::duplicate_mod)]
mod ex02;
#[path = "03_shadows.rs"]
#[allow(dead_code, clippy::duplicate_mod)]
mod ex03;
#[path = "04_mirror.rs"]
#[allow(dead_code, clippy::duplicate_mod)]
mod ex04;
#[path = "05_glass.rs"]
#[allow(dead_code, clippy::duplicate_mod)]
mod ex05;
#[path = "06_palette_vga.rs"]
#[allow(dead_code, clippy::duplicate_mod)]
mod ex06;
#[path = "07_new_model.rs"]
#[allow(dead_code, clippy::duplicate_mod)]
mod ex07;
#[path = "08_new_display.rs"]
#[allow(dead_code, clippy::duplicate_mod)]
pub mod ex08;
#[path = "figures/steps.rs"]
pub mod steps;
#[path = "figures/svg.rs"]
pub mod svg;

/// A figure the program wrote, with the measurements its caption quotes.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Where the PNG went.
    pub path: PathBuf,
    /// Width and height in pixels.
    pub size: (u32, u32),
    /// Measurements, as `(name, value)`, printed by the program and checked by the test.
    pub notes: Vec<(&'static str, f64)>,
}

/// Makes every figure in `outdir`.
pub fn run(outdir: &Path, quick: bool) -> Result<Vec<Figure>, rta::Error> {
    std::fs::create_dir_all(outdir)
        .map_err(|e| rta::Error::Runtime(format!("{}: {e}", outdir.display())))?;
    let scene = rta::scene::load(None)?;
    Ok(vec![
        svg::camera(outdir)?,
        steps::first_sphere(outdir, quick)?,
        steps::shadows(outdir, quick)?,
        steps::mirror(outdir, quick)?,
        steps::models(outdir, quick)?,
        steps::cel(outdir, quick)?,
        steps::glass(outdir, quick)?,
        steps::encodings(outdir, quick)?,
        steps::palettes(outdir, quick)?,
        steps::line_printer(outdir)?,
        aliasing(&scene, outdir, quick)?,
        antialias::methods(&scene, outdir, quick)?,
        svg::optics(outdir)?,
        pcrt_banding(outdir, quick)?,
        svg::microfacet_curves(outdir)?,
        microfacets(outdir, quick)?,
        penumbra(outdir, quick)?,
        depth_of_field(outdir, quick)?,
    ])
}

/// Fig. 1.2 — aliasing. The default scene at the VGA's 320×200, one ray through each
/// pixel centre (the thesis) beside 16 jittered samples per pixel; a crop is enlarged ×3
/// so the stair steps show. Notes: the RMS difference of each crop from a reference
/// made with 16 times as many samples as the jittered one.
fn aliasing(scene: &Scene, outdir: &Path, quick: bool) -> Result<Figure, rta::Error> {
    let (w, h) = (320, 200);
    let spp = if quick { 4 } else { 16 };
    let one = render_image(scene, w, h, 1)?;
    let many = render_image(scene, w, h, spp)?;
    let reference = render_image(scene, w, h, 16 * spp)?;
    let (cx, cy, cw, ch) = (40, 60, 110, 80);
    let zoom = 3;
    let mut fig = Canvas::new(2 * cw * zoom + 6, ch * zoom, [1.0; 3]);
    for (k, img) in [&one, &many].into_iter().enumerate() {
        let x0 = k as u32 * (cw * zoom + 6);
        for y in 0..ch * zoom {
            for x in 0..cw * zoom {
                fig.set(x0 + x, y, img.get(cx + x / zoom, cy + y / zoom));
            }
        }
    }
    let rms = |img: &ImageSink| window_rms(img, &reference, (cx, cy, cw, ch));
    let notes = vec![
        ("RMS error, 1 ray per pixel", rms(&one)),
        ("RMS error, jittered samples", rms(&many)),
        ("samples per pixel", f64::from(spp)),
        ("samples per pixel of the reference", f64::from(16 * spp)),
    ];
    fig.save(outdir, "fig1_2_aliasing.png", Encoding::Srgb, notes)
}

/// Appendix A — the IBM PC RT model 25 showed 128 colours of 16 levels per channel, and
/// its images banded. The thesis's PC RT scene (`scenes/pcrt.rta`) as `rta2` shows it on
/// each screen: left in true colour (8 bits per channel), middle on the `pcrt` screen
/// with the image's own 128-colour palette (median cut, each entry snapped to 16
/// levels) and no dithering — bands — and right the same palette with Floyd–Steinberg
/// dithering. Notes: palette entries, distinct levels of the red channel, and the error
/// in 8-bit units, pixel by pixel and after a 5 × 5 blur.
fn pcrt_banding(outdir: &Path, quick: bool) -> Result<Figure, rta::Error> {
    use rta2::dither::{quality, quantise, Dither};
    use rta2::palette::{build, PaletteKind, Rgb8};
    let path = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/pcrt.rta"));
    let scene = rta::scene::load(Some(path))?;
    let (w, h) = if quick { (96, 96) } else { (200, 200) };
    let img = render_image(&scene, w, h, if quick { 1 } else { 4 })?;
    let pcrt = rta2::screen::Screen::by_name("pcrt")
        .ok_or_else(|| rta::Error::Input("no pcrt screen".into()))?;
    let truth: Vec<Rgb8> = img.pixels.iter().map(|p| p.map(|v| Encoding::Srgb.encode(v))).collect();
    let palette = build(PaletteKind::Adaptive, &pcrt, &truth);
    let banded = quantise(&truth, w, h, &palette, Dither::None).to_rgb8();
    let dithered = quantise(&truth, w, h, &palette, Dither::FloydSteinberg).to_rgb8();
    // The canvas holds the 8-bit codes as code/255 and is stored with the direct
    // encoding, so every code reaches the file unchanged. Below each panel, its lower
    // middle (the yellow sphere and the floor around it) enlarged three times, where
    // the bands show.
    let zoom = 3;
    let (cx, cy, cw) = (w * 2 / 5, h * 3 / 5, w / 3);
    let mut fig = Canvas::new(3 * w + 12, h + 6 + cw * zoom, [1.0; 3]);
    for (k, codes) in [&truth, &banded, &dithered].into_iter().enumerate() {
        let code = |x: u32, y: u32| codes[(y * w + x) as usize].map(|c| f32::from(c) / 255.0);
        for y in 0..h {
            for x in 0..w {
                fig.set(k as u32 * (w + 6) + x, y, code(x, y));
            }
        }
        for y in 0..cw * zoom {
            for x in 0..cw * zoom {
                let (sx, sy) = ((cx + x / zoom).min(w - 1), (cy + y / zoom).min(h - 1));
                fig.set(k as u32 * (w + 6) + x, h + 6 + y, code(sx, sy));
            }
        }
    }
    let reds = |codes: &[Rgb8]| codes.iter().map(|c| c[0]).collect::<HashSet<_>>().len() as f64;
    let (q_banded, q_dithered) = (quality(&truth, &banded, w, h), quality(&truth, &dithered, w, h));
    let notes = vec![
        ("palette entries", palette.colours.len() as f64),
        ("red levels, true colour", reds(&truth)),
        ("red levels, PC RT", reds(&banded)),
        ("RMSE, PC RT without dithering", q_banded.rmse),
        ("RMSE, PC RT with Floyd-Steinberg", q_dithered.rmse),
        ("blurred RMSE, PC RT without dithering", q_banded.blurred_rmse),
        ("blurred RMSE, PC RT with Floyd-Steinberg", q_dithered.blurred_rmse),
    ];
    fig.save(outdir, "fig_pcrt_banding.png", Encoding::Direct, notes)
}

/// Fig. 2.8, the spheres — a rough metal sphere (type 3, mostly specular, dark) shaded
/// by `torrance-sparrow` with Beckmann, Gaussian, Trowbridge–Reitz and the two-scale
/// sum, under one lamp; each image is cropped to the highlight and enlarged twice, so
/// the shapes of the distributions show. Notes: the share of the image within 80 % of
/// each highlight's peak (Trowbridge–Reitz's core is smaller than Beckmann's).
fn microfacets(outdir: &Path, quick: bool) -> Result<Figure, rta::Error> {
    let ball = if quick { 64 } else { 200 };
    let crop = ball / 2;
    let zoom = 2;
    let mut fig = Canvas::new(4 * (crop * zoom) + 18, crop * zoom, [1.0; 3]);
    let mut glow = Vec::new();
    // The spheres: one highlight sphere (type 2) under one lamp, one model per D.
    let scene = Scene {
        camera: rta1::camera::Camera::thesis(glam::DVec3::new(0.0, -4.0, 0.0), glam::DVec3::Y, 1.2),
        objects: vec![rta1::scene::Object {
            shape: rta1::primitives::Primitive::Sphere(rta1::primitives::quadric::Sphere {
                centre: glam::DVec3::ZERO,
                radius: 1.0,
            }),
            material: rta1::scene::material::Material {
                colour: glam::DVec3::new(0.9, 0.6, 0.25),
                surface: rta1::scene::material::Surface::Mixed { ks: 0.95, kd: 0.05 },
                ..Default::default()
            },
            ..Default::default()
        }],
        lamps: vec![rta1::scene::Lamp {
            position: glam::DVec3::new(-3.0, -4.0, 3.0),
            colour: glam::DVec3::splat(25.0),
            ..Default::default()
        }],
        ambient: glam::DVec3::splat(0.1),
        sky: rta1::scene::Sky {
            horizon: glam::DVec3::splat(0.08),
            zenith: glam::DVec3::splat(0.08),
        },
        ..Scene::default()
    };
    for (k, name) in [
        "torrance-sparrow",
        "torrance-sparrow-gaussian",
        "torrance-sparrow-trowbridge-reitz",
        "torrance-sparrow-multiscale",
    ]
    .iter()
    .enumerate()
    {
        let model = rta1::illum::create(name).map_err(|e| rta::Error::Input(e.to_string()))?;
        let img = render_with(&scene, model.as_ref(), ball, ball, if quick { 1 } else { 4 })?;
        // The highlight is where the sphere is brightest; crop around it.
        let (mut bx, mut by, mut best) = (0, 0, -1.0);
        for y in 0..ball {
            for x in 0..ball {
                let l = luma(img.get(x, y));
                if l > best {
                    (bx, by, best) = (x, y, l);
                }
            }
        }
        let (x0, y0) = (
            bx.saturating_sub(crop / 2).min(ball - crop),
            by.saturating_sub(crop / 2).min(ball - crop),
        );
        let left = k as u32 * (crop * zoom + 6);
        for y in 0..crop * zoom {
            for x in 0..crop * zoom {
                fig.set(left + x, y, img.get(x0 + x / zoom, y0 + y / zoom));
            }
        }
        // The core: the share of the image within 80 % of the peak's luma.
        let core = img.pixels.iter().filter(|&&p| luma(p) >= 0.8 * best).count();
        glow.push(core as f64 / f64::from(ball * ball));
    }
    let notes = vec![
        ("Beckmann: share of the image in the highlight's core", glow[0]),
        ("Gaussian: share of the image in the highlight's core", glow[1]),
        ("Trowbridge-Reitz: share of the image in the highlight's core", glow[2]),
        ("two-scale: share of the image in the highlight's core", glow[3]),
    ];
    fig.save(outdir, "fig2_8_spheres.png", Encoding::Srgb, notes)
}

/// Fig. 3.5 — penumbra. A sphere over the floor under a lamp straight above it, shaded
/// by `pathtrace`, whose lamps of radius > 0 are spherical area lights (distributed ray
/// tracing over the light's area, §3.6.6): left a point lamp (radius 0), sharp shadow;
/// right the same lamp with radius 1, a penumbra. Notes: the light reaching floor points
/// at 0.85 and 1.15 times the point lamp's shadow radius, relative to the same points
/// with the sphere removed (mean of 8 points around the shadow).
fn penumbra(outdir: &Path, quick: bool) -> Result<Figure, rta::Error> {
    use glam::DVec3;
    use rta1::primitives::Primitive;
    use rta1::scene::{Lamp, Object, Sky};
    let (w, h) = if quick { (128, 96) } else { (240, 180) };
    let spp = if quick { 16 } else { 256 };
    let (lamp_h, centre_h, r) = (5.0, 1.2, 0.8);
    let ball = Object {
        shape: Primitive::Sphere(rta1::primitives::quadric::Sphere {
            centre: DVec3::new(0.0, 0.0, centre_h),
            radius: r,
        }),
        material: rta1::scene::material::Material {
            colour: DVec3::new(0.8, 0.3, 0.2),
            ..Default::default()
        },
        ..Default::default()
    };
    let scene_with = |radius: f64, objects: Vec<Object>| Scene {
        camera: rta1::camera::Camera::thesis(
            DVec3::new(0.0, -6.0, 4.5),
            DVec3::new(0.0, 1.0, -0.75),
            1.0,
        ),
        objects,
        lamps: vec![Lamp {
            position: DVec3::new(0.0, 0.0, lamp_h),
            colour: DVec3::splat(40.0),
            radius,
            ..Default::default()
        }],
        floor: Some(rta1::primitives::floor::Floor {
            colour1: DVec3::splat(0.75),
            colour2: DVec3::splat(0.6),
        }),
        sky: Sky { horizon: DVec3::ZERO, zenith: DVec3::ZERO },
        ..Scene::default()
    };
    let model = rta1::illum::create("pathtrace").map_err(|e| rta::Error::Input(e.to_string()))?;
    // The point lamp's shadow is the disc the tangent cone from the lamp cuts on the floor.
    let shadow_r = lamp_h * r / ((lamp_h - centre_h).powi(2) - r * r).sqrt();
    let mut fig = Canvas::new(2 * w + 6, h, [1.0; 3]);
    let mut notes = Vec::new();
    for (k, radius) in [0.0, 1.0].into_iter().enumerate() {
        let with = scene_with(radius, vec![ball.clone()]);
        let img = render_with(&with, model.as_ref(), w, h, spp)?;
        let bare = render_with(&scene_with(radius, Vec::new()), model.as_ref(), w, h, spp)?;
        for y in 0..h {
            for x in 0..w {
                fig.set(k as u32 * (w + 6) + x, y, img.get(x, y));
            }
        }
        for f in [0.85, 1.15] {
            let mut ratio = 0.0;
            for a in 0..8 {
                let phi = f64::from(a) * std::f64::consts::FRAC_PI_4;
                let p = DVec3::new(phi.cos(), phi.sin(), 0.0) * (f * shadow_r);
                let (px, py) = project(&with.camera, p, w, h);
                ratio += luma_around(&img, px, py) / luma_around(&bare, px, py).max(1e-6);
            }
            notes.push(ratio / 8.0);
        }
    }
    let notes = vec![
        ("point lamp: light at 0.85 of the shadow radius", notes[0]),
        ("point lamp: light at 1.15 of the shadow radius", notes[1]),
        ("lamp of radius 1: light at 0.85 of the shadow radius", notes[2]),
        ("lamp of radius 1: light at 1.15 of the shadow radius", notes[3]),
    ];
    fig.save(outdir, "fig3_5_penumbra.png", Encoding::Srgb, notes)
}

/// Fig. 3.6 — depth of field. Five spheres at increasing distances, the camera focused
/// on the middle one; left a pinhole (the thesis's camera), right a thin lens of radius
/// 0.35 (distributed ray tracing over the lens, §3.6.6). Notes: the RMS difference
/// of luma between lens and pinhole around the nearest, the focused and the farthest
/// sphere, measured on the spheres alone against a plain sky.
fn depth_of_field(outdir: &Path, quick: bool) -> Result<Figure, rta::Error> {
    use glam::DVec3;
    use rta1::primitives::Primitive;
    use rta1::scene::{Lamp, Object, Sky};
    let (w, h) = if quick { (96, 64) } else { (300, 200) };
    let spp = if quick { 16 } else { 64 };
    // At distances 4.5, 9, 13.5, 18 and 22.5 from the eye, spread across the view so that
    // none hides another.
    let centres: Vec<DVec3> = [(-2.25, -4.5), (-1.98, 0.0), (0.0, 4.5), (2.88, 9.0), (6.75, 13.5)]
        .iter()
        .map(|&(x, y)| DVec3::new(x, y, 0.7))
        .collect();
    let colours =
        [[0.9, 0.2, 0.15], [0.95, 0.6, 0.1], [0.2, 0.7, 0.3], [0.2, 0.4, 0.9], [0.6, 0.3, 0.8]];
    let mut scene = Scene {
        camera: rta1::camera::Camera::thesis(
            DVec3::new(0.0, -9.0, 1.6),
            DVec3::new(0.0, 1.0, -0.1),
            1.0,
        ),
        objects: centres
            .iter()
            .zip(colours)
            .map(|(c, col)| Object {
                shape: Primitive::Sphere(rta1::primitives::quadric::Sphere {
                    centre: *c,
                    radius: 0.7,
                }),
                material: rta1::scene::material::Material {
                    colour: DVec3::from(col),
                    ..Default::default()
                },
                ..Default::default()
            })
            .collect(),
        lamps: vec![Lamp {
            position: DVec3::new(4.0, -6.0, 8.0),
            colour: DVec3::splat(60.0),
            ..Default::default()
        }],
        // A soft checkerboard: its blur shows, without swamping the spheres' edges.
        floor: Some(rta1::primitives::floor::Floor {
            colour1: DVec3::new(0.85, 0.85, 0.82),
            colour2: DVec3::new(0.6, 0.62, 0.7),
        }),
        ambient: DVec3::splat(0.3),
        sky: Sky { horizon: DVec3::new(0.85, 0.88, 0.95), zenith: DVec3::new(0.25, 0.45, 0.85) },
        ..Scene::default()
    };
    let model = rta1::illum::thesis::Thesis::default();
    let pinhole = render_with(&scene, &model, w, h, spp)?;
    scene.camera.aperture = 0.35;
    scene.camera.focus_distance = (centres[2] - scene.camera.eye).dot(scene.camera.dir);
    let lens = render_with(&scene, &model, w, h, spp)?;
    let mut fig = Canvas::new(2 * w + 6, h, [1.0; 3]);
    for y in 0..h {
        for x in 0..w {
            fig.set(x, y, pinhole.get(x, y));
            fig.set(w + 6 + x, y, lens.get(x, y));
        }
    }
    // How far the lens image is from the pinhole one in a box around each sphere: small
    // where the lens focuses, large in front and behind. Measured on the spheres alone
    // against a plain sky, so that the blurred floor and horizon do not count.
    let mut matte = scene.clone();
    matte.floor = None;
    matte.sky = Sky { horizon: DVec3::splat(0.5), zenith: DVec3::splat(0.5) };
    let matte_lens = render_with(&matte, &model, w, h, spp)?;
    matte.camera.aperture = 0.0;
    let matte_pinhole = render_with(&matte, &model, w, h, spp)?;
    let difference = |c: DVec3| {
        let (cx, cy) = project(&scene.camera, c, w, h);
        let (right, _) = project(&scene.camera, c + scene.camera.u * 0.7, w, h);
        let half = right.saturating_sub(cx) + 2;
        let (mut sum, mut n) = (0.0, 0.0f64);
        for y in cy.saturating_sub(half)..(cy + half).min(h) {
            for x in cx.saturating_sub(half)..(cx + half).min(w) {
                // The disc of the sphere's image and a 2-pixel ring around it.
                if (x.abs_diff(cx).pow(2) + y.abs_diff(cy).pow(2)) <= half * half {
                    sum += (luma(matte_lens.get(x, y)) - luma(matte_pinhole.get(x, y))).powi(2);
                    n += 1.0;
                }
            }
        }
        (sum / n.max(1.0)).sqrt()
    };
    let notes = vec![
        ("RMS lens − pinhole around the nearest sphere", difference(centres[0])),
        ("RMS lens − pinhole around the sphere in focus", difference(centres[2])),
        ("RMS lens − pinhole around the farthest sphere", difference(centres[4])),
    ];
    fig.save(outdir, "fig3_6_depth_of_field.png", Encoding::Srgb, notes)
}

/// The pixel a world point projects to (the thesis's camera, inverted).
fn project(c: &rta1::camera::Camera, p: glam::DVec3, nx: u32, ny: u32) -> (u32, u32) {
    let q = p - c.eye;
    let s = c.focal / q.dot(c.dir);
    let x = q.dot(c.u) * s * f64::from(ny) + f64::from(nx) / 2.0;
    let y = f64::from(ny) / 2.0 - q.dot(c.v) * s * f64::from(ny);
    (x.clamp(0.0, f64::from(nx - 1)) as u32, y.clamp(0.0, f64::from(ny - 1)) as u32)
}

/// The RMS difference of `img` and `reference` inside the window `(x, y, width,
/// height)`, of what a screen shows: values clamped to [0, 1].
fn window_rms(img: &ImageSink, reference: &ImageSink, window: (u32, u32, u32, u32)) -> f64 {
    let (cx, cy, cw, ch) = window;
    let mut sum = 0.0;
    for y in cy..cy + ch {
        for x in cx..cx + cw {
            let (a, b) = (img.get(x, y), reference.get(x, y));
            sum += (0..3)
                .map(|k| f64::from(a[k].clamp(0.0, 1.0) - b[k].clamp(0.0, 1.0)).powi(2))
                .sum::<f64>();
        }
    }
    (sum / f64::from(3 * cw * ch)).sqrt()
}

fn luma(p: Linear) -> f64 {
    f64::from(0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2])
}

/// Mean luma of the 3 × 3 pixels around `(x, y)`.
fn luma_around(img: &ImageSink, x: u32, y: u32) -> f64 {
    let mut s = 0.0;
    for dy in 0..3 {
        for dx in 0..3 {
            s += luma(img.get(
                (x + dx).saturating_sub(1).min(img.width - 1),
                (y + dy).saturating_sub(1).min(img.height - 1),
            ));
        }
    }
    s / 9.0
}

/// Renders `scene` into memory with the thesis model.
fn render_image(scene: &Scene, width: u32, height: u32, spp: u32) -> Result<ImageSink, rta::Error> {
    render_with(scene, &rta1::illum::thesis::Thesis::default(), width, height, spp)
}

/// Renders `scene` into memory with `model`.
pub fn render_with(
    scene: &Scene,
    model: &dyn rta1::illum::IlluminationModel,
    width: u32,
    height: u32,
    spp: u32,
) -> Result<ImageSink, rta::Error> {
    let settings = Settings { width, height, spp, threads: Some(2), ..Settings::default() };
    rta::walkthrough::render_to_png(scene, model, &settings, None).map(|(image, _)| image)
}

/// A figure being drawn: linear RGB pixels.
pub struct Canvas {
    image: ImageSink,
}

impl Canvas {
    /// A canvas of `width × height` pixels, all `fill`.
    pub fn new(width: u32, height: u32, fill: Linear) -> Canvas {
        Canvas {
            image: ImageSink::from_pixels(width, height, vec![fill; (width * height) as usize]),
        }
    }

    /// Sets one pixel; outside the canvas, nothing.
    pub fn set(&mut self, x: u32, y: u32, c: Linear) {
        if x < self.image.width && y < self.image.height {
            self.image.pixels[(y * self.image.width + x) as usize] = c;
        }
    }

    /// Stores the canvas as the PNG `outdir/name` with `encoding`.
    pub fn save(
        self,
        outdir: &Path,
        name: &str,
        encoding: Encoding,
        notes: Vec<(&'static str, f64)>,
    ) -> Result<Figure, rta::Error> {
        let path = outdir.join(name);
        save(&self.image, &path, Format::Png, encoding)
            .map_err(|e| rta::Error::Runtime(format!("{}: {e}", path.display())))?;
        Ok(Figure { path, size: (self.image.width, self.image.height), notes })
    }
}

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let quick = args.iter().any(|a| a == "--quick");
    let Some(outdir) = args.iter().find(|a| !a.starts_with("--")) else {
        eprintln!("usage: figures OUTDIR [--quick]");
        return std::process::ExitCode::from(2);
    };
    match run(Path::new(outdir), quick) {
        Ok(figures) => {
            for f in figures {
                println!("{} ({}×{})", f.path.display(), f.size.0, f.size.1);
                for (name, value) in f.notes {
                    println!("    {name}: {value}");
                }
            }
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("figures: {e}");
            std::process::ExitCode::from(e.exit_code())
        }
    }
}
