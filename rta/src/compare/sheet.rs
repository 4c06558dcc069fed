//! The contact sheet: every model side by side, its error map below it, each column
//! labelled with what it shows.
//!
//! Columns: the reference, then each model at the largest sample count (first run).
//! Top strip: the column's label (cut to the column's width). Then the images (sRGB,
//! clamped), then the per-pixel relative error `√(mean_c (v − ref)²/(ref + 0.01)²)` on
//! a black–red–yellow–white scale from 0 to 1 (saturating above); the reference's own
//! cell is left black.

use super::raster::{Anchor, Raster};
use rta2::image::Encoding;
use rta2::Linear;

/// Gap between cells, in pixels.
pub const GAP: u32 = 4;

/// Height of the label strip above the images, in pixels.
pub const LABEL: u32 = 12;

/// One column: a label, an image and, for a model, its error map.
pub struct Column<'a> {
    /// What the column shows ("reference", "phong 16 spp").
    pub label: String,
    /// The image.
    pub image: &'a [Linear],
    /// Per-pixel relative error, or `None` for the reference.
    pub error: Option<Vec<f64>>,
}

/// The sheet as RGB8, with its size.
pub fn contact_sheet(columns: &[Column<'_>], w: u32, h: u32) -> (Vec<u8>, u32, u32) {
    let n = columns.len() as u32;
    let sw = n * w + (n + 1) * GAP;
    let sh = LABEL + 2 * h + 3 * GAP;
    let mut r = Raster::new(sw, sh, [40; 3]);
    for (c, col) in columns.iter().enumerate() {
        let x0 = GAP + c as u32 * (w + GAP);
        let fits: String = col.label.chars().take((w / 8) as usize).collect();
        r.text((f64::from(x0), f64::from(LABEL - 2)), &fits, Anchor::Start, 1, [255; 3]);
        for j in 0..h {
            for i in 0..w {
                let p = (j * w + i) as usize;
                let v = col.image.get(p).copied().unwrap_or([0.0; 3]);
                let (x, y) = (i64::from(x0 + i), i64::from(LABEL + GAP + j));
                r.put(x, y, v.map(|x| Encoding::Srgb.encode(x)));
                let e = col.error.as_ref().and_then(|e| e.get(p).copied()).unwrap_or(0.0);
                r.put(x, y + i64::from(h + GAP), heat(e));
            }
        }
    }
    (r.rgb, sw, sh)
}

/// Black → red → yellow → white for 0 → 1/3 → 2/3 → 1.
pub fn heat(e: f64) -> [u8; 3] {
    let t = if e.is_finite() { e.clamp(0.0, 1.0) * 3.0 } else { 3.0 };
    let ch = |x: f64| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
    [ch(t), ch(t - 1.0), ch(t - 2.0)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_column_is_labelled_above_its_image() {
        let img = vec![[0.0; 3]; 64 * 8];
        let columns: Vec<Column<'_>> = ["reference", "phong 4 spp"]
            .iter()
            .map(|l| Column { label: (*l).to_owned(), image: &img, error: None })
            .collect();
        let (buf, sw, sh) = contact_sheet(&columns, 64, 8);
        assert_eq!((sw, sh), (2 * 64 + 3 * GAP, LABEL + 2 * 8 + 3 * GAP));
        // White label pixels in the strip over each column, none in the gaps between.
        let white = |x0: u32, x1: u32| {
            (0..LABEL)
                .flat_map(|y| (x0..x1).map(move |x| (y * sw + x) as usize * 3))
                .filter(|&k| buf[k] == 255)
                .count()
        };
        assert!(white(GAP, GAP + 64) > 20, "the reference column's label");
        assert!(white(2 * GAP + 64, 2 * GAP + 128) > 20, "the model column's label");
        assert_eq!(white(GAP + 64, 2 * GAP + 64), 0, "nothing in the gap");
    }
}
