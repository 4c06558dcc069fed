//! Storing an image together with the palette that was generated for it (thesis §4.3:
//! "store the image in a file together with the palette"): an indexed PNG, colour type
//! 3, whose `PLTE` chunk is the palette and whose pixels are the indices.

use crate::image::Encoding;
use crate::palette::IndexedImage;
use std::io;

/// Encodes `image` as an indexed PNG. `encoding` is the code space the palette's
/// entries are in; sRGB entries are marked with an `sRGB` chunk.
pub fn encode(image: &IndexedImage, encoding: Encoding) -> io::Result<Vec<u8>> {
    let entries = image.palette.colours.len();
    if entries == 0 || entries > 256 {
        return Err(io::Error::other(format!(
            "a PNG palette holds 1 to 256 entries, not {entries}"
        )));
    }
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, image.width, image.height);
    enc.set_color(png::ColorType::Indexed);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_palette(image.palette.colours.iter().flatten().copied().collect::<Vec<u8>>());
    if encoding == Encoding::Srgb {
        enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    }
    let mut w = enc.write_header().map_err(io::Error::other)?;
    w.write_image_data(&image.indices).map_err(io::Error::other)?;
    w.finish().map_err(io::Error::other)?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::palette::Palette;

    #[test]
    fn the_palette_and_indices_read_back() {
        let img = IndexedImage {
            width: 3,
            height: 1,
            palette: Palette { colours: vec![[1, 2, 3], [250, 128, 0]], grey: false },
            indices: vec![1, 0, 1],
        };
        let bytes = encode(&img, Encoding::Direct).unwrap_or_default();
        let mut reader =
            png::Decoder::new(io::Cursor::new(bytes)).read_info().map_err(io::Error::other);
        let Ok(reader) = reader.as_mut() else { panic!("not a PNG") };
        let info = reader.info();
        assert_eq!(info.color_type, png::ColorType::Indexed);
        assert_eq!(info.palette.as_deref(), Some(&[1u8, 2, 3, 250, 128, 0][..]));
        let mut buf = vec![0; reader.output_buffer_size().unwrap_or(0)];
        assert!(reader.next_frame(&mut buf).is_ok());
        assert_eq!(&buf[..3], &[1, 0, 1]);
    }
}
