//! Walkthrough, program 6: a palette for the VGA — RTA2 as the thesis describes it
//! (§4.2, appendix A): "the characteristics of the screen are defined, from them the
//! colour palette is made, the image is displayed and stored on disk with it".
//!
//! `cargo run --release --example 06_palette_vga -- [OUTDIR]` (default `target/book/`)
//!
//! Renders the default scene at the IBM PS/2's 320 × 200, then makes three palettes for
//! that screen (256 entries of 64 levels per channel): the image's own colours by median
//! cut, the fixed 6 × 6 × 6 colour cube, and 64 greys; maps the image to each, without
//! and with Floyd–Steinberg dithering, stores each as an indexed PNG (the image with its
//! palette), and prints the error each choice costs: pixel by pixel, and after a 5 × 5
//! blur (what the eye sees from a distance, where dithering pays).

use rta::render::{render, Settings};
use rta2::dither::{quality, quantise, Dither, Quality};
use rta2::image::{Encoding, ImageSink};
use rta2::palette::{build, IndexedImage, PaletteKind, Rgb8};
use rta2::screen::Screen;
use std::path::Path;

/// One palette and dithering choice, and what it cost.
#[derive(Clone, Debug)]
pub struct Shown {
    /// The palette kind.
    pub kind: PaletteKind,
    /// The dithering.
    pub dither: Dither,
    /// The image as the screen shows it: palette and indices.
    pub image: IndexedImage,
    /// Its error against the true-colour image, in 8-bit units.
    pub quality: Quality,
}

/// Renders the default scene at `width × height` for the VGA and shows it with every
/// palette kind, plain and dithered; stores each in `outdir` when given.
pub fn run(
    outdir: Option<&Path>,
    width: u32,
    height: u32,
) -> Result<(ImageSink, Vec<Shown>), rta::Error> {
    let vga = Screen::by_name("vga").ok_or_else(|| rta::Error::Input("no vga screen".into()))?;
    let scene = rta::scene::load(None)?;
    let model = rta1::illum::thesis::Thesis::default();
    let mut frame = ImageSink::new();
    render(
        &scene,
        &model,
        &Settings { width, height, threads: Some(2), ..Settings::default() },
        &mut frame,
    )?;
    // What a palette register holds: 8-bit codes, here through the sRGB curve.
    let truth: Vec<Rgb8> =
        frame.pixels.iter().map(|p| p.map(|v| Encoding::Srgb.encode(v))).collect();
    if let Some(dir) = outdir {
        std::fs::create_dir_all(dir)
            .map_err(|e| rta::Error::Runtime(format!("{}: {e}", dir.display())))?;
    }
    let mut shown = Vec::new();
    for kind in [PaletteKind::Adaptive, PaletteKind::Cube, PaletteKind::Grey] {
        let palette = build(kind, &vga, &truth);
        for dither in [Dither::None, Dither::FloydSteinberg] {
            let image = quantise(&truth, width, height, &palette, dither);
            let quality = quality(&truth, &image.to_rgb8(), width, height);
            if let Some(dir) = outdir {
                let path = dir.join(format!("06_vga_{}_{}.png", kind.name(), dither.name()));
                let bytes = rta2::palette_png::encode(&image, Encoding::Srgb)
                    .map_err(|e| rta::Error::Runtime(e.to_string()))?;
                rta2::store::write_atomic(&path, |w| w.write_all(&bytes))
                    .map_err(|e| rta::Error::Runtime(format!("{}: {e}", path.display())))?;
            }
            shown.push(Shown { kind, dither, image, quality });
        }
    }
    Ok((frame, shown))
}

fn main() -> std::process::ExitCode {
    let outdir =
        std::env::args().nth(1).map_or_else(rta::walkthrough::book_dir, std::path::PathBuf::from);
    match run(Some(&outdir), 320, 200) {
        Ok((_, shown)) => {
            println!(
                "{:<9} {:<16} {:>7} {:>8} {:>10} {:>14}",
                "palette", "dither", "entries", "RMSE", "PSNR (dB)", "blurred RMSE"
            );
            for s in shown {
                let q = s.quality;
                println!(
                    "{:<9} {:<16} {:>7} {:>8.3} {:>10.2} {:>14.3}",
                    s.kind.name(),
                    s.dither.name(),
                    s.image.palette.colours.len(),
                    q.rmse,
                    q.psnr,
                    q.blurred_rmse
                );
            }
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("06_palette_vga: {e}");
            std::process::ExitCode::from(e.exit_code())
        }
    }
}
