//! An RGB8 picture with the few things the plot and the contact sheet draw on it:
//! lines, filled dots and text.
//!
//! Text uses the public-domain 8 × 8 bitmap font of the `font8x8` crate, scaled by whole
//! pixels, so the pictures need no system fonts on any machine (the SVG plot leaves its
//! text to the viewer instead).

use font8x8::UnicodeFonts as _;

/// Where a text's anchor point sits along the text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// The anchor is the text's left end.
    Start,
    /// The anchor is the text's middle.
    Middle,
    /// The anchor is the text's right end.
    End,
}

/// An RGB8 picture, row by row from the top.
pub struct Raster {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Three bytes per pixel.
    pub rgb: Vec<u8>,
}

impl Raster {
    /// A picture of one colour.
    pub fn new(width: u32, height: u32, fill: [u8; 3]) -> Raster {
        let rgb = fill.repeat((width * height) as usize);
        Raster { width, height, rgb }
    }

    /// Sets one pixel; pixels outside the picture are ignored.
    pub fn put(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x < 0 || y < 0 || x >= i64::from(self.width) || y >= i64::from(self.height) {
            return;
        }
        let k = ((y as usize) * self.width as usize + x as usize) * 3;
        self.rgb[k..k + 3].copy_from_slice(&c);
    }

    /// A line `w` pixels wide from `a` to `b` (a square brush stepped along the line).
    pub fn line(&mut self, a: (f64, f64), b: (f64, f64), c: [u8; 3], w: u32) {
        let steps = (b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil().max(1.0) as u32;
        let half = i64::from(w.max(1) - 1) / 2;
        for s in 0..=steps {
            let t = f64::from(s) / f64::from(steps);
            let (x, y) = ((a.0 + (b.0 - a.0) * t).round(), (a.1 + (b.1 - a.1) * t).round());
            for dy in 0..i64::from(w.max(1)) {
                for dx in 0..i64::from(w.max(1)) {
                    self.put(x as i64 + dx - half, y as i64 + dy - half, c);
                }
            }
        }
    }

    /// A filled disc of radius `r` centred at `at`.
    pub fn dot(&mut self, at: (f64, f64), r: f64, c: [u8; 3]) {
        let n = r.ceil() as i64;
        let (cx, cy) = (at.0.round() as i64, at.1.round() as i64);
        for dy in -n..=n {
            for dx in -n..=n {
                if ((dx * dx + dy * dy) as f64) <= r * r {
                    self.put(cx + dx, cy + dy, c);
                }
            }
        }
    }

    /// `text` with its baseline's anchor point at `at`, each font pixel `scale` pixels
    /// wide; characters the font lacks are drawn as blanks.
    pub fn text(&mut self, at: (f64, f64), text: &str, anchor: Anchor, scale: u32, c: [u8; 3]) {
        let s = i64::from(scale.max(1));
        let width = text.chars().count() as i64 * 8 * s;
        let x0 = at.0.round() as i64
            - match anchor {
                Anchor::Start => 0,
                Anchor::Middle => width / 2,
                Anchor::End => width,
            };
        let y0 = at.1.round() as i64 - 7 * s;
        for (k, ch) in text.chars().enumerate() {
            let rows = font8x8::BASIC_FONTS
                .get(ch)
                .or_else(|| font8x8::LATIN_FONTS.get(ch))
                .unwrap_or([0; 8]);
            for (r, bits) in rows.iter().enumerate() {
                for col in 0..8i64 {
                    if bits & (1 << col) == 0 {
                        continue;
                    }
                    for dy in 0..s {
                        for dx in 0..s {
                            let x = x0 + k as i64 * 8 * s + col * s + dx;
                            self.put(x, y0 + r as i64 * s + dy, c);
                        }
                    }
                }
            }
        }
    }
}

/// The width in pixels of `text` drawn at `scale`.
pub fn text_width(text: &str, scale: u32) -> f64 {
    f64::from(8 * scale.max(1)) * text.chars().count() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_drawn_at_its_anchor_and_lines_reach_their_ends() {
        let mut r = Raster::new(64, 16, [255; 3]);
        r.text((32.0, 10.0), "ab", Anchor::Middle, 1, [0; 3]);
        let black: Vec<(u32, u32)> = (0..16)
            .flat_map(|y| (0..64).map(move |x| (x, y)))
            .filter(|&(x, y)| r.rgb[((y * 64 + x) * 3) as usize] == 0)
            .collect();
        assert!(!black.is_empty());
        assert!(black.iter().all(|&(x, y)| (16..32 + 16).contains(&x) && (3..11).contains(&y)));
        let mut r = Raster::new(8, 8, [255; 3]);
        r.line((0.0, 0.0), (7.0, 7.0), [0; 3], 1);
        assert_eq!(r.rgb[0], 0);
        assert_eq!(r.rgb[(7 * 8 + 7) * 3], 0);
    }
}
