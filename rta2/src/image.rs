//! A frame in memory, and how linear values become 8-bit values.

use crate::{Block, FrameInfo, Linear, PixelSink, SinkError};

/// How linear intensities become 8-bit code values.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Encoding {
    /// The sRGB transfer curve (IEC 61966-2-1), what today's screens expect; linear
    /// values are clamped to [0, 1] first. The default.
    #[default]
    Srgb,
    /// The thesis's direct values: `round(255 · clamp(v, 0, 1))`, as a 1990 frame
    /// buffer was loaded.
    Direct,
}

impl Encoding {
    /// The 8-bit code for a linear value. NaN encodes as 0.
    pub fn encode(self, v: f32) -> u8 {
        let v = if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
        let e = match self {
            Encoding::Direct => v,
            Encoding::Srgb => {
                if v <= 0.003_130_8 {
                    12.92 * v
                } else {
                    1.055 * v.powf(1.0 / 2.4) - 0.055
                }
            }
        };
        (e * 255.0 + 0.5) as u8
    }

    /// The linear value an 8-bit code stands for (the inverse of [`encode`](Self::encode)
    /// up to rounding).
    pub fn decode(self, code: u8) -> f32 {
        let e = f32::from(code) / 255.0;
        match self {
            Encoding::Direct => e,
            Encoding::Srgb => {
                if e <= 0.040_45 {
                    e / 12.92
                } else {
                    ((e + 0.055) / 1.055).powf(2.4)
                }
            }
        }
    }
}

/// A sink that keeps the frame in memory as linear `f32` RGB.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImageSink {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width × height` pixels, row by row from the top.
    pub pixels: Vec<Linear>,
}

impl ImageSink {
    /// An empty (0 × 0) image; [`PixelSink::begin_frame`] sizes it.
    pub fn new() -> ImageSink {
        ImageSink::default()
    }

    /// The pixel at column `x`, row `y`.
    pub fn get(&self, x: u32, y: u32) -> Linear {
        self.pixels[(y * self.width + x) as usize]
    }

    /// The image as 8-bit RGB bytes with `encoding`.
    pub fn to_rgb8(&self, encoding: Encoding) -> Vec<u8> {
        self.pixels.iter().flat_map(|p| p.map(|v| encoding.encode(v))).collect()
    }
}

impl PixelSink for ImageSink {
    fn begin_frame(&mut self, info: &FrameInfo) -> Result<(), SinkError> {
        self.width = info.width;
        self.height = info.height;
        self.pixels = vec![[0.0; 3]; info.width as usize * info.height as usize];
        Ok(())
    }

    fn put_block(&mut self, block: &Block<'_>) -> Result<(), SinkError> {
        for dy in 0..block.height {
            let row = ((block.y + dy) * self.width + block.x) as usize;
            let src = &block.pixels[(dy * block.width) as usize..][..block.width as usize];
            self.pixels[row..row + block.width as usize].copy_from_slice(src);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_encoding_matches_the_standard_at_known_points() {
        assert_eq!(Encoding::Srgb.encode(0.0), 0);
        assert_eq!(Encoding::Srgb.encode(1.0), 255);
        assert_eq!(Encoding::Srgb.encode(0.5), 188); // 0.7354 · 255 = 187.5
        assert_eq!(Encoding::Srgb.encode(0.2159), 128); // 128/255 decodes to 0.21586
        assert_eq!(Encoding::Direct.encode(0.5), 128);
        assert_eq!(Encoding::Direct.encode(7.0), 255);
        assert_eq!(Encoding::Direct.encode(f32::NAN), 0);
    }

    #[test]
    fn decode_inverts_encode() {
        for e in [Encoding::Srgb, Encoding::Direct] {
            for code in 0..=255u8 {
                assert_eq!(e.encode(e.decode(code)), code);
            }
        }
    }

    #[test]
    fn blocks_land_where_they_belong() {
        let mut s = ImageSink::new();
        s.begin_frame(&FrameInfo { width: 3, height: 2 }).unwrap_or_default();
        let px = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        s.put_block(&Block { x: 1, y: 1, width: 2, height: 1, pixels: &px }).unwrap_or_default();
        assert_eq!(s.get(1, 1), [1.0, 0.0, 0.0]);
        assert_eq!(s.get(2, 1), [0.0, 1.0, 0.0]);
        assert_eq!(s.get(0, 0), [0.0; 3]);
    }
}
