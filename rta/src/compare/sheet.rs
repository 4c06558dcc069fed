//! The contact sheet: every model side by side, its error map below it.
//!
//! Columns: the reference, then each model at the largest sample count (first run).
//! Top row: the images (sRGB, clamped). Bottom row: the per-pixel relative error
//! `√(mean_c (v − ref)²/(ref + 0.01)²)` on a black–red–yellow–white scale from 0 to 1
//! (saturating above); the reference's own cell is left black.

use rta2::image::Encoding;
use rta2::Linear;

/// Gap between cells, in pixels.
pub const GAP: u32 = 4;

/// One column: an image and, for a model, its error map.
pub struct Column<'a> {
    /// The image.
    pub image: &'a [Linear],
    /// Per-pixel relative error, or `None` for the reference.
    pub error: Option<Vec<f64>>,
}

/// The sheet as RGB8, with its size.
pub fn contact_sheet(columns: &[Column<'_>], w: u32, h: u32) -> (Vec<u8>, u32, u32) {
    let n = columns.len() as u32;
    let sw = n * w + (n + 1) * GAP;
    let sh = 2 * h + 3 * GAP;
    let mut buf = vec![40u8; (sw * sh * 3) as usize];
    let mut put = |x: u32, y: u32, rgb: [u8; 3]| {
        let k = ((y * sw + x) * 3) as usize;
        buf[k..k + 3].copy_from_slice(&rgb);
    };
    for (c, col) in columns.iter().enumerate() {
        let x0 = GAP + c as u32 * (w + GAP);
        for j in 0..h {
            for i in 0..w {
                let p = (j * w + i) as usize;
                let v = col.image.get(p).copied().unwrap_or([0.0; 3]);
                put(x0 + i, GAP + j, v.map(|x| Encoding::Srgb.encode(x)));
                let e = col.error.as_ref().and_then(|e| e.get(p).copied()).unwrap_or(0.0);
                put(x0 + i, 2 * GAP + h + j, heat(e));
            }
        }
    }
    (buf, sw, sh)
}

/// Black → red → yellow → white for 0 → 1/3 → 2/3 → 1.
pub fn heat(e: f64) -> [u8; 3] {
    let t = if e.is_finite() { e.clamp(0.0, 1.0) * 3.0 } else { 3.0 };
    let ch = |x: f64| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
    [ch(t), ch(t - 1.0), ch(t - 2.0)]
}
