//! The images shown after each step of chapters 2 and 3: the outputs of the numbered
//! programs (`02`–`08`), written beside the thesis's figures so the chapters can show
//! them ("This gives:"). Each function returns the measurements its caption quotes.

use super::{render_with, Canvas, Figure};
use rta2::image::Encoding;
use std::path::Path;

/// The output of a program (an image in memory) copied onto a canvas of its size.
fn single(img: &rta2::image::ImageSink) -> Canvas {
    let mut fig = Canvas::new(img.width, img.height, [1.0; 3]);
    for y in 0..img.height {
        for x in 0..img.width {
            fig.set(x, y, img.get(x, y));
        }
    }
    fig
}

/// Side by side, with a 6-pixel white gap.
fn row(images: &[&rta2::image::ImageSink]) -> Canvas {
    let (w, h) = (images[0].width, images[0].height);
    let n = images.len() as u32;
    let mut fig = Canvas::new(n * w + 6 * (n - 1), h, [1.0; 3]);
    for (k, img) in images.iter().enumerate() {
        for y in 0..h {
            for x in 0..w {
                fig.set(k as u32 * (w + 6) + x, y, img.get(x, y));
            }
        }
    }
    fig
}

fn size(quick: bool) -> (u32, u32) {
    if quick {
        (96, 72)
    } else {
        (320, 240)
    }
}

/// Program 02, the first sphere. Notes: the brightest channel in the image (above 1:
/// the lamp's 1/d² is not tone mapped).
pub fn first_sphere(outdir: &Path, quick: bool) -> Result<Figure, rta::Error> {
    let (w, h) = size(quick);
    let (img, _) = super::ex02::run(None, w, h)?;
    let peak = img.pixels.iter().flatten().fold(0.0f32, |a, &b| a.max(b));
    single(&img).save(
        outdir,
        "ch2_02_first_sphere.png",
        Encoding::Srgb,
        vec![("brightest channel", f64::from(peak))],
    )
}

/// Program 03, shadows. Notes: the share of floor pixels burnt to white (every channel
/// ≥ 1 before the display clamps it), and the floor intensity straight below the lamp.
pub fn shadows(outdir: &Path, quick: bool) -> Result<Figure, rta::Error> {
    let (w, h) = size(quick);
    let (img, _) = super::ex03::run(None, w, h)?;
    let burnt = img.pixels.iter().filter(|p| p.iter().all(|&c| c >= 1.0)).count();
    let scene = super::ex03::scene();
    let lamp = scene.lamps[0];
    // The thesis model at the floor point below the lamp: ambient + In·C/h² (facing it).
    let below = lamp.colour.x / (lamp.position.z * lamp.position.z);
    single(&img).save(
        outdir,
        "ch2_03_shadows.png",
        Encoding::Srgb,
        vec![
            ("share of pixels burnt to white", burnt as f64 / img.pixels.len() as f64),
            ("lamp light In/h² on the floor below the lamp", below),
        ],
    )
}

/// Program 04, two facing mirrors, at depth limits 2 and 6. Notes: the rays stopped by
/// the limit at each depth.
pub fn mirror(outdir: &Path, quick: bool) -> Result<Figure, rta::Error> {
    let (w, h) = if quick { (96, 72) } else { (320, 240) };
    let (shallow, r2) = super::ex04::run_to_depth(None, w, h, 2)?;
    let (deep, r6) = super::ex04::run_to_depth(None, w, h, 6)?;
    row(&[&shallow, &deep]).save(
        outdir,
        "ch2_04_mirror.png",
        Encoding::Srgb,
        vec![
            ("rays stopped at depth limit 2", r2.counts.depth_limited as f64),
            ("rays stopped at depth limit 6", r6.counts.depth_limited as f64),
        ],
    )
}

/// Program 05, glass. Notes: refracted rays.
pub fn glass(outdir: &Path, quick: bool) -> Result<Figure, rta::Error> {
    let (w, h) = size(quick);
    let (img, report) = super::ex05::run(None, w, h)?;
    single(&img).save(
        outdir,
        "ch2_05_glass.png",
        Encoding::Srgb,
        vec![("refracted rays", report.counts.refraction as f64)],
    )
}

/// The default scene under four models of the catalogue, left to right: `bouknight`,
/// `phong`, `whitted`, `cook-torrance`. Notes: shadow and reflection rays of each.
pub fn models(outdir: &Path, quick: bool) -> Result<Figure, rta::Error> {
    let (w, h) = if quick { (64, 48) } else { (200, 150) };
    let scene = rta::scene::load(None)?;
    let mut images = Vec::new();
    let mut notes = Vec::new();
    for name in MODELS {
        let model = rta1::illum::create(name).map_err(|e| rta::Error::Input(e.to_string()))?;
        let settings = rta::render::Settings {
            width: w,
            height: h,
            spp: if quick { 1 } else { 4 },
            threads: Some(2),
            ..Default::default()
        };
        let (img, report) =
            rta::walkthrough::render_to_png(&scene, model.as_ref(), &settings, None)?;
        notes.push(report.counts);
        images.push(img);
    }
    let refs: Vec<&rta2::image::ImageSink> = images.iter().collect();
    row(&refs).save(
        outdir,
        "ch2_models.png",
        Encoding::Srgb,
        vec![
            ("bouknight: shadow rays", notes[0].shadow as f64),
            ("phong: reflection rays", notes[1].reflection as f64),
            ("whitted: reflection rays", notes[2].reflection as f64),
            ("cook-torrance: reflection rays", notes[3].reflection as f64),
        ],
    )
}

/// The models of [`models`], in order.
pub const MODELS: [&str; 4] = ["bouknight", "phong", "whitted", "cook-torrance"];

/// Program 07, cel shading. Notes: the share of pixels on the black outlines.
pub fn cel(outdir: &Path, quick: bool) -> Result<Figure, rta::Error> {
    let (w, h) = size(quick);
    let (img, _) = super::ex07::render_cel(w, h)?;
    let black = img.pixels.iter().filter(|p| p.iter().all(|&c| c == 0.0)).count();
    single(&img).save(
        outdir,
        "ch2_07_new_model.png",
        Encoding::Srgb,
        vec![("share of black outline pixels", black as f64 / img.pixels.len() as f64)],
    )
}

/// Chapter 3: one render stored with the direct encoding (left, what a 1990 frame
/// buffer was loaded with) and with the sRGB curve (right). Notes: the 8-bit code of
/// linear 0.5 in each.
pub fn encodings(outdir: &Path, quick: bool) -> Result<Figure, rta::Error> {
    let (w, h) = if quick { (64, 48) } else { (240, 180) };
    let scene = rta::scene::load(None)?;
    let img = render_with(&scene, &rta1::illum::thesis::Thesis::default(), w, h, 1)?;
    // The canvas is stored with the direct encoding; the right half is pre-encoded.
    let srgb = rta2::image::ImageSink {
        pixels: img
            .pixels
            .iter()
            .map(|p| p.map(|v| f32::from(Encoding::Srgb.encode(v)) / 255.0))
            .collect(),
        ..img.clone()
    };
    row(&[&img, &srgb]).save(
        outdir,
        "ch3_encodings.png",
        Encoding::Direct,
        vec![
            ("direct code of 0.5", f64::from(Encoding::Direct.encode(0.5))),
            ("sRGB code of 0.5", f64::from(Encoding::Srgb.encode(0.5))),
        ],
    )
}

/// Program 06 on the VGA: columns adaptive, cube, grey; top row plain, bottom row
/// Floyd–Steinberg; each tile enlarged twice so the dither grain shows. Notes: RMSE
/// of each choice, in 8-bit units.
pub fn palettes(outdir: &Path, quick: bool) -> Result<Figure, rta::Error> {
    let (w, h) = if quick { (48, 30) } else { (120, 75) };
    let zoom = 2;
    let (_, shown) = super::ex06::run(None, w, h)?;
    let (tw, th) = (w * zoom, h * zoom);
    let mut fig = Canvas::new(3 * tw + 12, 2 * th + 6, [1.0; 3]);
    let mut notes = Vec::new();
    for (k, s) in shown.iter().enumerate() {
        // shown is ordered kind by kind, plain then dithered.
        let (col, rowk) = ((k / 2) as u32, (k % 2) as u32);
        let codes = s.image.to_rgb8();
        for y in 0..th {
            for x in 0..tw {
                let c = codes[((y / zoom) * w + x / zoom) as usize];
                fig.set(col * (tw + 6) + x, rowk * (th + 6) + y, c.map(|v| f32::from(v) / 255.0));
            }
        }
        notes.push(s.quality.rmse);
    }
    fig.save(
        outdir,
        "ch3_06_palette_vga.png",
        Encoding::Direct,
        vec![
            ("RMSE adaptive", notes[0]),
            ("RMSE adaptive, Floyd-Steinberg", notes[1]),
            ("RMSE cube", notes[2]),
            ("RMSE cube, Floyd-Steinberg", notes[3]),
            ("RMSE grey", notes[4]),
            ("RMSE grey, Floyd-Steinberg", notes[5]),
        ],
    )
}

/// Program 08's page at 64 × 24, stored as text (chapter 3 quotes it). Notes: lines.
pub fn line_printer(outdir: &Path) -> Result<Figure, rta::Error> {
    let page = super::ex08::print_default_scene(64, 24)?;
    let path = outdir.join("ch3_08_new_display.txt");
    rta2::store::write_atomic(&path, |w| w.write_all(page.as_bytes()))
        .map_err(|e| rta::Error::Runtime(format!("{}: {e}", path.display())))?;
    Ok(Figure { path, size: (64, 24), notes: vec![("lines", page.lines().count() as f64)] })
}
