//! Fig. 1.2 again, with the three cures of chapter 3: the same crop of the default
//! scene at 320 × 200 with one ray per pixel (the thesis), adaptive supersampling
//! (Whitted 1980, `--aa adaptive`), one cone per pixel (Amanatides 1984, `--aa cone`) and
//! 16 jittered samples (Cook 1984, `--spp 16`), each enlarged twice.

use super::{Canvas, Figure};
use rta::render::Settings;
use rta1::scene::Scene;
use rta2::image::{Encoding, ImageSink};
use std::path::Path;

/// The four panels, left to right, and what each measured: camera rays and all rays per
/// pixel, render seconds, and the RMS difference of the crop (clamped to [0, 1], as a
/// screen shows it) from a reference with 16 times the jittered panel's samples.
pub fn methods(scene: &Scene, outdir: &Path, quick: bool) -> Result<Figure, rta::Error> {
    let (w, h) = (320, 200);
    let spp = if quick { 4 } else { 16 };
    let model = rta1::illum::thesis::Thesis::default();
    let base = Settings { width: w, height: h, threads: Some(2), ..Settings::default() };
    let render = |s: Settings| -> Result<(ImageSink, rta::render::Report), rta::Error> {
        rta::walkthrough::render_to_png(scene, &model, &s, None)
    };
    let (reference, _) = render(Settings { spp: 16 * spp, ..base.clone() })?;
    let panels = [
        ("none", Settings { ..base.clone() }),
        ("adaptive", Settings { adaptive: Some(Default::default()), ..base.clone() }),
        ("cone", Settings { cone: Some(Default::default()), ..base.clone() }),
        ("jitter", Settings { spp, ..base.clone() }),
    ];
    let (cx, cy, cw, ch) = (40, 60, 110, 80);
    let zoom = 2;
    let mut fig = Canvas::new(4 * cw * zoom + 18, ch * zoom, [1.0; 3]);
    let rms = |img: &ImageSink| super::window_rms(img, &reference, (cx, cy, cw, ch));
    let mut notes = Vec::new();
    let pixels = f64::from(w * h);
    for (k, (name, s)) in panels.into_iter().enumerate() {
        let (img, report) = render(s)?;
        let x0 = k as u32 * (cw * zoom + 6);
        for y in 0..ch * zoom {
            for x in 0..cw * zoom {
                fig.set(x0 + x, y, img.get(cx + x / zoom, cy + y / zoom));
            }
        }
        let (camera, all) =
            (report.counts.camera as f64 / pixels, report.counts.total() as f64 / pixels);
        let secs = report.render.as_secs_f64();
        let e = rms(&img);
        let label: [&'static str; 4] = match name {
            "none" => [
                "none: camera rays per pixel",
                "none: rays per pixel",
                "none: seconds",
                "none: RMS error",
            ],
            "adaptive" => [
                "adaptive: camera rays per pixel",
                "adaptive: rays per pixel",
                "adaptive: seconds",
                "adaptive: RMS error",
            ],
            "cone" => [
                "cone: camera rays per pixel",
                "cone: rays per pixel",
                "cone: seconds",
                "cone: RMS error",
            ],
            _ => [
                "jitter: camera rays per pixel",
                "jitter: rays per pixel",
                "jitter: seconds",
                "jitter: RMS error",
            ],
        };
        notes.extend(label.into_iter().zip([camera, all, secs, e]));
        if name == "cone" {
            notes.push(("cone: pixels left to rays", report.counts.cone_fallback as f64));
        }
    }
    notes.push(("jitter: samples per pixel", f64::from(spp)));
    fig.save(outdir, "fig1_2_methods.png", Encoding::Srgb, notes)
}
