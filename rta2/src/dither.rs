//! Showing a true-colour image with a palette: each pixel becomes the index of a
//! palette entry, with or without dithering, and the error that costs.
//!
//! - `none` — the nearest entry (Euclidean distance in 8-bit code values). This is the
//!   smallest error pixel by pixel, and gives bands where a smooth gradient crosses
//!   from one entry to the next.
//! - `ordered` — Bayer's 8 × 8 threshold matrix (Bayer 1973) adds
//!   `(B(x mod 8, y mod 8) + ½)/64 − ½` times the palette's [spacing](crate::palette::spacing)
//!   before choosing: a fixed pattern, cheap, what 1990 hardware did.
//! - `floyd-steinberg` — error diffusion (Floyd & Steinberg 1976): the error of each
//!   pixel goes 7/16 to the right, 3/16, 5/16, 1/16 to the row below (left, centre,
//!   right), scanning left to right.
//!
//! Dithering trades error at each pixel for error in the average over a small
//! neighbourhood, which is what the eye sees; so [`Quality`] reports both the plain
//! RMSE and the RMSE after a 5 × 5 box blur of both images.

use crate::palette::{distance2, luma, to_f32, IndexedImage, Palette, Rgb8};
use std::collections::HashMap;

/// How pixels are mapped to palette entries.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Dither {
    /// The nearest entry.
    #[default]
    None,
    /// Bayer 8 × 8 ordered dither.
    Ordered,
    /// Floyd–Steinberg error diffusion.
    FloydSteinberg,
}

/// The dithering names, for `--dither`.
pub const NAMES: &[&str] = &["none", "ordered", "floyd-steinberg"];

impl Dither {
    /// The method called `name` (one of [`NAMES`]).
    pub fn by_name(name: &str) -> Option<Dither> {
        match name {
            "none" => Some(Dither::None),
            "ordered" => Some(Dither::Ordered),
            "floyd-steinberg" => Some(Dither::FloydSteinberg),
            _ => None,
        }
    }

    /// The method's name.
    pub fn name(self) -> &'static str {
        match self {
            Dither::None => "none",
            Dither::Ordered => "ordered",
            Dither::FloydSteinberg => "floyd-steinberg",
        }
    }
}

/// Bayer's 8 × 8 index matrix.
const BAYER8: [[u8; 8]; 8] = [
    [0, 32, 8, 40, 2, 34, 10, 42],
    [48, 16, 56, 24, 50, 18, 58, 26],
    [12, 44, 4, 36, 14, 46, 6, 38],
    [60, 28, 52, 20, 62, 30, 54, 22],
    [3, 35, 11, 43, 1, 33, 9, 41],
    [51, 19, 59, 27, 49, 17, 57, 25],
    [15, 47, 7, 39, 13, 45, 5, 37],
    [63, 31, 55, 23, 61, 29, 53, 21],
];

/// Maps the true-colour `pixels` (`width × height`, 8-bit codes) to `palette`.
/// A grey palette shows each pixel's luma.
pub fn quantise(
    pixels: &[Rgb8],
    width: u32,
    height: u32,
    palette: &Palette,
    dither: Dither,
) -> IndexedImage {
    let indices = quantise_at(pixels, 0, 0, width, height, palette, dither);
    IndexedImage { width, height, palette: palette.clone(), indices }
}

/// The palette indices of a block of `pixels` (`width × height`, 8-bit codes) whose
/// top-left corner is at `(x0, y0)` in the frame. Ordered dither goes by the position in
/// the frame, so a block maps exactly as it does in the whole image; error diffusion
/// stays inside the block (a preview of the whole image's).
pub fn quantise_at(
    pixels: &[Rgb8],
    x0: u32,
    y0: u32,
    width: u32,
    height: u32,
    palette: &Palette,
    dither: Dither,
) -> Vec<u8> {
    let (w, h) = (width as usize, height as usize);
    let (x0, y0) = (x0 as usize, y0 as usize);
    let mut work: Vec<[f32; 3]> = pixels
        .iter()
        .map(|&p| {
            let c = to_f32(p);
            if palette.grey {
                [luma(c); 3]
            } else {
                c
            }
        })
        .collect();
    let mut nearest = Nearest::new(palette);
    let mut indices = vec![0u8; w * h];
    match dither {
        Dither::None => {
            for (i, c) in work.iter().enumerate() {
                indices[i] = nearest.index(*c);
            }
        }
        Dither::Ordered => {
            let step = crate::palette::spacing(palette);
            for y in 0..h {
                for x in 0..w {
                    let t = (f32::from(BAYER8[(y0 + y) % 8][(x0 + x) % 8]) + 0.5) / 64.0 - 0.5;
                    let c = work[y * w + x].map(|v| v + t * step);
                    indices[y * w + x] = nearest.index(c);
                }
            }
        }
        Dither::FloydSteinberg => {
            for y in 0..h {
                for x in 0..w {
                    let i = y * w + x;
                    let c = work[i].map(|v| v.clamp(0.0, 255.0));
                    let k = nearest.index(c);
                    indices[i] = k;
                    let chosen = to_f32(palette.colours[usize::from(k)]);
                    let e = [c[0] - chosen[0], c[1] - chosen[1], c[2] - chosen[2]];
                    let mut spread = |xx: usize, yy: usize, f: f32| {
                        let p = &mut work[yy * w + xx];
                        for ch in 0..3 {
                            p[ch] += e[ch] * f;
                        }
                    };
                    if x + 1 < w {
                        spread(x + 1, y, 7.0 / 16.0);
                    }
                    if y + 1 < h {
                        if x > 0 {
                            spread(x - 1, y + 1, 3.0 / 16.0);
                        }
                        spread(x, y + 1, 5.0 / 16.0);
                        if x + 1 < w {
                            spread(x + 1, y + 1, 1.0 / 16.0);
                        }
                    }
                }
            }
        }
    }
    indices
}

/// The quantisation error of a palette image against the true-colour image, in 8-bit
/// code units over all three channels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quality {
    /// Root-mean-square error per pixel and channel.
    pub rmse: f64,
    /// Peak signal-to-noise ratio, `20 log10(255 / rmse)` dB (infinite when exact).
    pub psnr: f64,
    /// RMSE after blurring both images with a 5 × 5 box: the error the eye sees from
    /// a distance, which dithering lowers.
    pub blurred_rmse: f64,
}

/// Compares `shown` (what the screen shows) with `truth`, both `width × height`.
pub fn quality(truth: &[Rgb8], shown: &[Rgb8], width: u32, height: u32) -> Quality {
    let a: Vec<[f32; 3]> = truth.iter().map(|&c| to_f32(c)).collect();
    let b: Vec<[f32; 3]> = shown.iter().map(|&c| to_f32(c)).collect();
    let rmse = rmse_of(&a, &b);
    let blurred_rmse = rmse_of(&box_blur(&a, width, height, 2), &box_blur(&b, width, height, 2));
    Quality { rmse, psnr: psnr(rmse), blurred_rmse }
}

/// `20 log10(255 / rmse)`, infinite for 0.
pub fn psnr(rmse: f64) -> f64 {
    if rmse > 0.0 {
        20.0 * (255.0 / rmse).log10()
    } else {
        f64::INFINITY
    }
}

fn rmse_of(a: &[[f32; 3]], b: &[[f32; 3]]) -> f64 {
    let n = (a.len().min(b.len()) * 3).max(1) as f64;
    let sum: f64 = a
        .iter()
        .zip(b)
        .map(|(p, q)| (0..3).map(|k| f64::from(p[k] - q[k]).powi(2)).sum::<f64>())
        .sum();
    (sum / n).sqrt()
}

/// A box blur of radius `r` (side `2r + 1`), the window clipped at the edges.
pub fn box_blur(px: &[[f32; 3]], width: u32, height: u32, r: usize) -> Vec<[f32; 3]> {
    let (w, h) = (width as usize, height as usize);
    let mut out = vec![[0.0f32; 3]; w * h];
    for y in 0..h {
        for x in 0..w {
            let (y0, y1) = (y.saturating_sub(r), (y + r).min(h - 1));
            let (x0, x1) = (x.saturating_sub(r), (x + r).min(w - 1));
            let mut s = [0.0f32; 3];
            for yy in y0..=y1 {
                for p in &px[yy * w + x0..=yy * w + x1] {
                    for k in 0..3 {
                        s[k] += p[k];
                    }
                }
            }
            let n = ((y1 - y0 + 1) * (x1 - x0 + 1)) as f32;
            out[y * w + x] = s.map(|v| v / n);
        }
    }
    out
}

/// Nearest-entry search, remembered per rounded colour (images repeat colours a lot).
struct Nearest<'a> {
    palette: &'a Palette,
    memo: HashMap<Rgb8, u8>,
}

impl<'a> Nearest<'a> {
    fn new(palette: &'a Palette) -> Nearest<'a> {
        Nearest { palette, memo: HashMap::new() }
    }

    fn index(&mut self, c: [f32; 3]) -> u8 {
        let key = c.map(|v| v.clamp(0.0, 255.0).round() as u8);
        let palette = self.palette;
        *self.memo.entry(key).or_insert_with(|| {
            let q = to_f32(key);
            let mut best = (f32::INFINITY, 0usize);
            for (i, e) in palette.colours.iter().enumerate() {
                let d = distance2(q, *e);
                if d < best.0 {
                    best = (d, i);
                }
            }
            best.1 as u8
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_greys() -> Palette {
        Palette { colours: vec![[0, 0, 0], [255, 255, 255]], grey: true }
    }

    #[test]
    fn floyd_steinberg_keeps_the_mean_of_a_flat_grey() {
        // A flat 25% grey on black and white: a quarter of the pixels turn white.
        let px = vec![[64u8; 3]; 32 * 32];
        let img = quantise(&px, 32, 32, &two_greys(), Dither::FloydSteinberg);
        let white = img.indices.iter().filter(|&&i| i == 1).count();
        assert!((white as f64 / 1024.0 - 64.0 / 255.0).abs() < 0.01, "{white} white pixels");
        let none = quantise(&px, 32, 32, &two_greys(), Dither::None);
        assert!(none.indices.iter().all(|&i| i == 0));
    }

    #[test]
    fn ordered_dither_of_a_flat_grey_follows_the_bayer_matrix() {
        // 50% grey: exactly the 32 cells of the matrix whose threshold is above ½ turn white.
        let px = vec![[128u8; 3]; 64];
        let img = quantise(&px, 8, 8, &two_greys(), Dither::Ordered);
        for (i, &k) in img.indices.iter().enumerate() {
            let t = (f32::from(BAYER8[i / 8][i % 8]) + 0.5) / 64.0 - 0.5;
            assert_eq!(k, u8::from(128.0 + t * 255.0 > 127.5), "pixel {i}");
        }
    }

    #[test]
    fn psnr_of_known_errors() {
        assert_eq!(psnr(0.0), f64::INFINITY);
        assert!((psnr(255.0)).abs() < 1e-12);
        assert!((psnr(2.55) - 40.0).abs() < 1e-9);
        let q = quality(&[[10, 20, 30]], &[[13, 16, 30]], 1, 1);
        assert!((q.rmse - (25.0f64 / 3.0).sqrt()).abs() < 1e-9);
    }
}
