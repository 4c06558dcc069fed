//! Chapter 3, exercise ①: Floyd–Steinberg by hand. Dither a 2 × 2 image of grey 160
//! onto the palette {black, white}, pixel by pixel, with the weights 7/16 (right), 3/16
//! (down-left), 5/16 (down) and 1/16 (down-right), then check with [`quantise`].
//!
//! | pixel | value | shown | error | spread to |
//! |---|---|---|---|---|
//! | (0, 0) | 160 | 255 | −95 | (1, 0) −41.56 → 118.44; (0, 1) −29.69 → 130.31; (1, 1) −5.94 → 154.06 |
//! | (1, 0) | 118.44 | 0 | 118.44 | (0, 1) +22.21 → 152.52; (1, 1) +37.01 → 191.07 |
//! | (0, 1) | 152.52 | 255 | −102.48 | (1, 1) −44.83 → 146.24 |
//! | (1, 1) | 146.24 | 255 | −108.76 | nowhere: the error leaves the image |
//!
//! Three pixels of four are white: a mean of 191, not 160, because the last pixel's
//! error has no neighbour to go to. On a large image that loss happens only along the
//! right and bottom edges.
//!
//! [`quantise`]: rta2::dither::quantise

use rta2::palette::{Palette, Rgb8};

/// The black-and-white palette.
pub fn black_and_white() -> Palette {
    Palette { colours: vec![[0; 3], [255; 3]], grey: false }
}

/// Floyd–Steinberg on a `w × h` grey image (values 0–255) onto black and white, as
/// the table does it: returns the values shown, row by row.
pub fn by_hand(values: &[f32], w: usize, h: usize) -> Vec<u8> {
    let mut work = values.to_vec();
    let mut shown = Vec::with_capacity(work.len());
    for y in 0..h {
        for x in 0..w {
            let v = work[y * w + x].clamp(0.0, 255.0);
            let s = if v < 127.5 { 0.0 } else { 255.0 };
            shown.push(s as u8);
            let e = v - s;
            let mut spread = |xx: usize, yy: usize, f: f32| work[yy * w + xx] += e * f;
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
    shown
}

/// What [`rta2::dither::quantise`] shows for the same grey image.
pub fn by_library(values: &[u8], w: u32, h: u32) -> Vec<u8> {
    let pixels: Vec<Rgb8> = values.iter().map(|&v| [v; 3]).collect();
    let image = rta2::dither::quantise(
        &pixels,
        w,
        h,
        &black_and_white(),
        rta2::dither::Dither::FloydSteinberg,
    );
    image.to_rgb8().iter().map(|c| c[0]).collect()
}
