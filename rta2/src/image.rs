//! A frame in memory, and how linear values become 8-bit values.

use crate::{Block, Flow, FrameInfo, Linear, PixelSink, SinkError};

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
    ///
    /// sRGB goes through [`SrgbTable`], which gives the same code as
    /// [`encode_exact`](Self::encode_exact) without a `powf` per channel (the curve is
    /// evaluated 255 times per process instead of three times per pixel).
    pub fn encode(self, v: f32) -> u8 {
        match self {
            Encoding::Srgb => SrgbTable::get().encode(v),
            Encoding::Direct => self.encode_exact(v),
        }
    }

    /// The 16-bit code for a linear value: `round(65535 · e)` with `e` the transfer
    /// curve of the clamped value (NaN encodes as 0), for 16-bit PNG.
    pub fn encode16(self, v: f32) -> u16 {
        let v = if v.is_nan() { 0.0 } else { f64::from(v.clamp(0.0, 1.0)) };
        let e = match self {
            Encoding::Direct => v,
            Encoding::Srgb if v <= 0.003_130_8 => 12.92 * v,
            Encoding::Srgb => 1.055 * v.powf(1.0 / 2.4) - 0.055,
        };
        (65535.0 * e).round() as u16
    }

    /// The 8-bit code for a linear value from the formula: `round(255 · e)` with `e`
    /// the transfer curve of the clamped value (NaN encodes as 0).
    pub fn encode_exact(self, v: f32) -> u8 {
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

/// The sRGB encoding as a table: `threshold[c]` is the smallest linear value whose
/// code is at least `c`, found by bisection over the `f32` values with
/// [`Encoding::encode_exact`]; a value's code is then the number of thresholds it
/// reaches. A coarse index (`BINS` equal steps of [0, 1]) gives the code at the start of
/// the value's step, and at most a few thresholds lie inside one step (the curve is
/// steepest at 0, slope 12.92 · 255 codes per unit, under 1 code per step).
pub struct SrgbTable {
    threshold: [f32; 257],
    start: Vec<u8>,
}

impl SrgbTable {
    const BINS: usize = 4096;

    /// The table, built once per process.
    pub fn get() -> &'static SrgbTable {
        static TABLE: std::sync::OnceLock<SrgbTable> = std::sync::OnceLock::new();
        TABLE.get_or_init(SrgbTable::build)
    }

    fn build() -> SrgbTable {
        let code = |bits: u32| Encoding::Srgb.encode_exact(f32::from_bits(bits));
        let mut threshold = [f32::INFINITY; 257];
        threshold[0] = f32::NEG_INFINITY;
        for (c, t) in threshold.iter_mut().enumerate().take(256).skip(1) {
            // Non-negative f32 values are ordered like their bit patterns.
            let (mut lo, mut hi) = (0u32, 1.0f32.to_bits());
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                if usize::from(code(mid)) >= c {
                    hi = mid;
                } else {
                    lo = mid + 1;
                }
            }
            *t = f32::from_bits(lo);
        }
        let mut table = SrgbTable { threshold, start: Vec::new() };
        table.start = (0..SrgbTable::BINS)
            .map(|b| table.count(b as f32 / SrgbTable::BINS as f32, 0))
            .collect();
        table
    }

    /// The number of thresholds `v` reaches, counting up from code `from`.
    fn count(&self, v: f32, from: u8) -> u8 {
        let mut c = usize::from(from);
        while c < 255 && v >= self.threshold[c + 1] {
            c += 1;
        }
        c as u8
    }

    /// The sRGB code of `v` (NaN and values below 0 encode as 0, above 1 as 255).
    pub fn encode(&self, v: f32) -> u8 {
        if !(v > 0.0) {
            return 0;
        }
        let bin = ((v * SrgbTable::BINS as f32) as usize).min(SrgbTable::BINS - 1);
        self.count(v, self.start[bin])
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
    /// The names of the channels stored beside the colour ([`FrameInfo::extra_channels`]).
    pub extra_channels: Vec<String>,
    /// Their values, pixel after pixel, each pixel's channels together.
    pub extra: Vec<f32>,
}

impl ImageSink {
    /// An empty (0 × 0) image; [`PixelSink::begin_frame`] sizes it.
    pub fn new() -> ImageSink {
        ImageSink::default()
    }

    /// A `width × height` image of `pixels` (row by row from the top), without extra
    /// channels.
    pub fn from_pixels(width: u32, height: u32, pixels: Vec<Linear>) -> ImageSink {
        ImageSink { width, height, pixels, ..ImageSink::default() }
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
        self.extra_channels = info.extra_channels.clone();
        self.extra = vec![0.0; self.pixels.len() * self.extra_channels.len()];
        Ok(())
    }

    fn put_block(&mut self, block: &Block<'_>) -> Result<Flow, SinkError> {
        for dy in 0..block.height {
            let row = ((block.y + dy) * self.width + block.x) as usize;
            let src = &block.pixels[(dy * block.width) as usize..][..block.width as usize];
            self.pixels[row..row + block.width as usize].copy_from_slice(src);
            let k = self.extra_channels.len();
            if k > 0 && block.extra.len() == block.pixels.len() * k {
                let src =
                    &block.extra[(dy * block.width) as usize * k..][..block.width as usize * k];
                self.extra[row * k..(row + block.width as usize) * k].copy_from_slice(src);
            }
        }
        Ok(Flow::Continue)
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
    fn the_srgb_table_gives_the_formulas_code_everywhere() {
        // Every value near each threshold (±4096 ulps), and a dense even sweep of
        // [-0.1, 1.1]: the table and the formula agree to the code.
        let t = SrgbTable::get();
        let mut checked = 0u32;
        for c in 1..256 {
            let bits = t.threshold[c].to_bits();
            for b in bits.saturating_sub(4096)..=bits + 4096 {
                let v = f32::from_bits(b);
                assert_eq!(t.encode(v), Encoding::Srgb.encode_exact(v), "v = {v:e} near code {c}");
                checked += 1;
            }
        }
        for k in 0..=2_000_000 {
            let v = -0.1 + 1.2 * k as f32 / 2_000_000.0;
            assert_eq!(t.encode(v), Encoding::Srgb.encode_exact(v), "v = {v:e}");
        }
        for v in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, -0.0, f32::MIN_POSITIVE, 1e-45] {
            assert_eq!(t.encode(v), Encoding::Srgb.encode_exact(v), "v = {v:e}");
        }
        assert!(checked > 2_000_000);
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
        s.begin_frame(&FrameInfo::new(3, 2)).unwrap_or_default();
        let px = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        let _ = s.put_block(&Block::new(1, 1, 2, 1, &px));
        assert_eq!(s.get(1, 1), [1.0, 0.0, 0.0]);
        assert_eq!(s.get(2, 1), [0.0, 1.0, 0.0]);
        assert_eq!(s.get(0, 0), [0.0; 3]);
    }
}
