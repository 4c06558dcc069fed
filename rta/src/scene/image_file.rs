//! Images a scene refers to (the lat-long sky): confined and counted like every file,
//! and decoded under limits. The header is read first: an image over
//! `--max-image-pixels`, or whose decoded pixels (12 bytes each: RGB floats) would pass
//! `--max-scene-bytes`, is refused before it is decoded; the decoder gets the same
//! bounds through the `image` crate's `Limits`.

use super::files::Files;
use crate::error::{clean, quote};
use crate::Error;
use glam::DVec3;
use std::io::Cursor;
use std::path::Path;

/// Bytes a decoded pixel takes (three `f32`).
const DECODED_PIXEL_BYTES: u64 = 12;

/// The image `reference` (relative to `dir`) as linear RGB: width, height and pixels
/// row by row. `at` is the reference's location, `what` what it is ("sky image").
pub fn read_rgb(
    files: &Files,
    at: &str,
    what: &str,
    dir: &Path,
    reference: &str,
) -> Result<(usize, usize, Vec<DVec3>), Error> {
    let path = files.resolve(at, what, dir, reference)?;
    let bytes = files.read_checked(&path.display().to_string(), &path, None)?;
    // The image's own bytes are not repeated: the decoder's messages are cut and cleaned.
    let bad = |e: &dyn std::fmt::Display| {
        Error::Input(format!(
            "{at}: the {what} {} is not a valid image: {}",
            quote(reference),
            clean(&e.to_string())
        ))
    };
    let reader = || image::ImageReader::new(Cursor::new(&bytes[..])).with_guessed_format();
    let (w, h) = reader().map_err(|e| bad(&e))?.into_dimensions().map_err(|e| bad(&e))?;
    let pixels = u64::from(w) * u64::from(h);
    let max = files.limits().max_image_pixels;
    if pixels > max {
        return Err(Error::Input(format!(
            "{at}: the {what} {} is {w} × {h} = {pixels} pixels, over the limit of {max} (raise it with --max-image-pixels)",
            quote(reference)
        )));
    }
    let decoded = pixels * DECODED_PIXEL_BYTES;
    files.charge_bytes(&format!("{at}: the decoded {what} {}", quote(reference)), decoded)?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(w);
    limits.max_image_height = Some(h);
    // The decoder's own buffers (one 8-bit or float copy, then the float conversion).
    limits.max_alloc = Some(decoded.saturating_mul(2).max(1 << 20));
    let mut r = reader().map_err(|e| bad(&e))?;
    r.limits(limits);
    let rgb = r.decode().map_err(|e| bad(&e))?.to_rgb32f();
    let (w, h) = (rgb.width() as usize, rgb.height() as usize);
    let pixels = rgb.pixels().map(|p| DVec3::new(p[0].into(), p[1].into(), p[2].into())).collect();
    Ok((w, h, pixels))
}
