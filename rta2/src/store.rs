//! Storing a frame on disk: PNG (8-bit), EXR (linear float, unclamped) and PPM (8-bit).
//!
//! Every file is written to a temporary file beside its destination and renamed over
//! it only when complete, so an existing image is never left half-overwritten.

use crate::image::{Encoding, ImageSink};
use crate::{Block, Flow, Frame, PixelSink, SinkError};
use std::fs;
use std::io::{self, Cursor, Write};
use std::path::{Path, PathBuf};

/// An image file format, chosen by the output's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// `.png`: 8-bit RGB with the chosen [`Encoding`].
    Png,
    /// `.exr`: linear 32-bit float RGB, unclamped.
    Exr,
    /// `.ppm`: binary portable pixmap (P6), 8-bit with the chosen [`Encoding`].
    Ppm,
}

impl Format {
    /// The extensions this crate writes.
    pub const EXTENSIONS: &'static [&'static str] = &["png", "exr", "ppm"];

    /// The format for a path's extension (case-insensitive), if it is one of
    /// [`EXTENSIONS`](Self::EXTENSIONS).
    pub fn from_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "png" => Some(Format::Png),
            "exr" => Some(Format::Exr),
            "ppm" => Some(Format::Ppm),
            _ => None,
        }
    }
}

/// Writes `bytes` produced by `fill` to `path` atomically: a temporary file in the same
/// directory, flushed and synced, then renamed over `path`. On any error the temporary
/// file is removed and `path` is untouched.
pub fn write_atomic(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<()> {
    let tmp = temporary_path(path);
    let result = (|| {
        let mut file = io::BufWriter::new(fs::File::create(&tmp)?);
        fill(&mut file)?;
        let file = file.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

fn temporary_path(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp{}", std::process::id()))
}

/// Encodes `image` as `format` into bytes.
pub fn encode(image: &ImageSink, format: Format, encoding: Encoding) -> io::Result<Vec<u8>> {
    let mut out = Vec::new();
    match format {
        Format::Png => {
            let mut enc = png::Encoder::new(&mut out, image.width, image.height);
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            // fdeflate's PNG-tuned level: several times faster than the default for a
            // slightly larger file; the pixels are the same.
            enc.set_compression(png::Compression::Fast);
            if encoding == Encoding::Srgb {
                enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
            }
            let mut w = enc.write_header().map_err(io::Error::other)?;
            w.write_image_data(&image.to_rgb8(encoding)).map_err(io::Error::other)?;
            w.finish().map_err(io::Error::other)?;
        }
        Format::Ppm => {
            write!(out, "P6\n{} {}\n255\n", image.width, image.height)?;
            out.extend_from_slice(&image.to_rgb8(encoding));
        }
        Format::Exr => {
            let data: Vec<f32> = image.pixels.iter().flatten().copied().collect();
            let buf = ::image::Rgb32FImage::from_raw(image.width, image.height, data)
                .ok_or_else(|| io::Error::other("image buffer has the wrong size"))?;
            let mut cursor = Cursor::new(Vec::new());
            ::image::DynamicImage::ImageRgb32F(buf)
                .write_to(&mut cursor, ::image::ImageFormat::OpenExr)
                .map_err(io::Error::other)?;
            out = cursor.into_inner();
        }
    }
    Ok(out)
}

/// Writes `image` to `path` atomically in `format`.
pub fn save(image: &ImageSink, path: &Path, format: Format, encoding: Encoding) -> io::Result<()> {
    let bytes = encode(image, format, encoding)?;
    write_atomic(path, |w| w.write_all(&bytes))
}

/// A sink that stores the frame in a file when it is finished: the frame the render
/// loop assembled ([`Frame::image`]). With a palette image ([`Frame::palette_image`]), a
/// `.png` is stored indexed with that palette; `.ppm` and `.exr` keep the true colours.
pub struct FileSink {
    path: PathBuf,
    format: Format,
    encoding: Encoding,
}

impl FileSink {
    /// A sink writing `path` in `format`.
    pub fn new(path: impl Into<PathBuf>, format: Format, encoding: Encoding) -> FileSink {
        FileSink { path: path.into(), format, encoding }
    }

    /// The file it writes.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl PixelSink for FileSink {
    fn put_block(&mut self, _block: &Block<'_>) -> Result<Flow, SinkError> {
        Ok(Flow::Continue)
    }

    fn finish_frame(&mut self, frame: &Frame<'_>) -> Result<(), SinkError> {
        let result = match (frame.palette_image, self.format) {
            (Some(indexed), Format::Png) => crate::palette_png::encode(indexed, self.encoding)
                .and_then(|bytes| write_atomic(&self.path, |w| w.write_all(&bytes))),
            _ => save(frame.image, &self.path, self.format, self.encoding),
        };
        result.map_err(|e| SinkError(format!("{}: cannot write image: {e}", self.path.display())))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_leaves_the_old_file_whole() {
        let dir = std::env::temp_dir().join(format!("rta2-atomic-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap_or_default();
        let path = dir.join("keep.txt");
        fs::write(&path, b"old contents").unwrap_or_default();
        let r = write_atomic(&path, |w| {
            w.write_all(b"new but")?;
            Err(io::Error::other("interrupted"))
        });
        assert!(r.is_err());
        assert_eq!(fs::read(&path).unwrap_or_default(), b"old contents");
        let left: Vec<_> = fs::read_dir(&dir).map(|d| d.count()).into_iter().collect();
        assert_eq!(left, vec![1], "the temporary file is removed");
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn formats_follow_the_extension() {
        assert_eq!(Format::from_path(Path::new("a/b.PNG")), Some(Format::Png));
        assert_eq!(Format::from_path(Path::new("x.exr")), Some(Format::Exr));
        assert_eq!(Format::from_path(Path::new("x.ppm")), Some(Format::Ppm));
        assert_eq!(Format::from_path(Path::new("x.jpg")), None);
        assert_eq!(Format::from_path(Path::new("x")), None);
    }
}
