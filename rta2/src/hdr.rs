//! Radiance RGBE (`.hdr`, Ward 1991): linear values in four bytes, a shared exponent.
//!
//! ```text
//! m = max(r, g, b);  m = f · 2^e with f in [0.5, 1)        (frexp)
//! bytes = (⌊r · 256 f / m⌋, ⌊g · 256 f / m⌋, ⌊b · 256 f / m⌋, e + 128)
//! m < 1e-32 → (0, 0, 0, 0)
//! ```
//!
//! The file is the header `#?RADIANCE`, `FORMAT=32-bit_rle_rgbe`, a blank line and the
//! resolution `-Y height +X width` (rows top to bottom), then the pixels flat, without
//! run-length encoding (which readers must accept). Negative values and NaN store as 0,
//! values beyond the format's range (2^127) saturate.

/// The RGBE bytes of one linear colour.
pub fn rgbe(c: [f32; 3]) -> [u8; 4] {
    let c = c.map(|v| if v.is_nan() || v < 0.0 { 0.0 } else { v.min(1.7e38) });
    let m = c[0].max(c[1]).max(c[2]);
    if m < 1e-32 {
        return [0; 4];
    }
    let (f, e) = frexp(m);
    let scale = f * 256.0 / m;
    let byte = |v: f32| (v * scale).floor().clamp(0.0, 255.0) as u8;
    [byte(c[0]), byte(c[1]), byte(c[2]), (e + 128).clamp(0, 255) as u8]
}

/// `x = f · 2^e` with `f` in [0.5, 1), for a finite `x` > 0.
fn frexp(x: f32) -> (f32, i32) {
    let mut e = x.log2().floor() as i32 + 1;
    let mut f = x / 2f32.powi(e);
    // log2 may be off by one near powers of two.
    if f >= 1.0 {
        f /= 2.0;
        e += 1;
    } else if f < 0.5 {
        f *= 2.0;
        e -= 1;
    }
    (f, e)
}

/// A whole `.hdr` file of `width × height` linear pixels, row by row from the top.
pub fn encode(width: u32, height: u32, pixels: &[[f32; 3]]) -> Vec<u8> {
    let mut out =
        format!("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y {height} +X {width}\n").into_bytes();
    out.reserve(pixels.len() * 4);
    for p in pixels {
        out.extend_from_slice(&rgbe(*p));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rgbe_keeps_eight_bits_of_the_largest_channel() {
        assert_eq!(rgbe([1.0, 0.5, 0.0]), [128, 64, 0, 129]);
        assert_eq!(rgbe([0.0, 0.0, 0.0]), [0; 4]);
        assert_eq!(rgbe([f32::NAN, -1.0, 0.0]), [0; 4]);
        // 1000 = 0.9765625 · 2^10.
        assert_eq!(rgbe([1000.0, 0.0, 0.0]), [250, 0, 0, 138]);
    }
}
