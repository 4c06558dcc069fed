//! Storing a frame on disk: PNG (8 or 16 bits), EXR (linear float, unclamped), PPM
//! (8-bit) and Radiance HDR (linear RGBE, [`crate::hdr`]); PNG and EXR can carry an
//! alpha channel and text attributes ([`Options`]).
//!
//! Every file is written to a temporary file beside its destination and renamed over
//! it only when complete, so an existing image is never left half-overwritten. The path
//! `-` is the standard output.

use crate::image::{Encoding, ImageSink};
use crate::{Block, FrameInfo, PixelSink, SinkError};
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
    /// `.hdr`: Radiance RGBE, linear, unclamped (8 bits of mantissa per channel).
    Hdr,
}

impl Format {
    /// The extensions this crate writes.
    pub const EXTENSIONS: &'static [&'static str] = &["png", "exr", "ppm", "hdr"];

    /// The format for a path's extension (case-insensitive), if it is one of
    /// [`EXTENSIONS`](Self::EXTENSIONS).
    pub fn from_path(path: &Path) -> Option<Format> {
        Format::from_name(path.extension()?.to_str()?)
    }

    /// The format called `name`, an extension without the dot (case-insensitive).
    pub fn from_name(name: &str) -> Option<Format> {
        match name.to_ascii_lowercase().as_str() {
            "png" => Some(Format::Png),
            "exr" => Some(Format::Exr),
            "ppm" => Some(Format::Ppm),
            "hdr" => Some(Format::Hdr),
            _ => None,
        }
    }

    /// Whether the format has an alpha channel ([`Options::alpha`]).
    pub fn has_alpha(self) -> bool {
        matches!(self, Format::Png | Format::Exr)
    }
}

/// How a file is stored, beyond its format and encoding.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Options {
    /// 16 bits per channel (PNG only; the others ignore it).
    pub sixteen_bit: bool,
    /// The alpha of every pixel, row by row (PNG and EXR): straight, not premultiplied.
    pub alpha: Option<Vec<f32>>,
    /// Text attributes: in an EXR, `key=value` lines of one header attribute
    /// `rta:settings`; in a PNG, `tEXt` chunks.
    pub metadata: Vec<(String, String)>,
}

/// Writes `bytes` produced by `fill` to `path` atomically: a temporary file in the same
/// directory, flushed and synced, then renamed over `path`. On any error the temporary
/// file is removed and `path` is untouched. The path `-` writes to the standard output.
pub fn write_atomic(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<()> {
    if path.as_os_str() == "-" {
        let mut out = io::stdout().lock();
        fill(&mut out)?;
        return out.flush();
    }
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
    encode_with(image, format, encoding, &Options::default())
}

/// [`encode`] with `options`: the bit depth, an alpha channel, text attributes.
pub fn encode_with(
    image: &ImageSink,
    format: Format,
    encoding: Encoding,
    options: &Options,
) -> io::Result<Vec<u8>> {
    let mut out = Vec::new();
    let alpha = options.alpha.as_deref().filter(|a| a.len() == image.pixels.len());
    match format {
        Format::Png => {
            let mut enc = png::Encoder::new(&mut out, image.width, image.height);
            enc.set_color(if alpha.is_some() { png::ColorType::Rgba } else { png::ColorType::Rgb });
            enc.set_depth(if options.sixteen_bit {
                png::BitDepth::Sixteen
            } else {
                png::BitDepth::Eight
            });
            // fdeflate's PNG-tuned level: several times faster than the default for a
            // slightly larger file; the pixels are the same.
            enc.set_compression(png::Compression::Fast);
            if encoding == Encoding::Srgb {
                enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
            }
            for (k, v) in &options.metadata {
                enc.add_text_chunk(k.clone(), v.clone()).map_err(io::Error::other)?;
            }
            let mut w = enc.write_header().map_err(io::Error::other)?;
            let data = png_samples(image, encoding, options.sixteen_bit, alpha);
            w.write_image_data(&data).map_err(io::Error::other)?;
            w.finish().map_err(io::Error::other)?;
        }
        Format::Ppm => {
            write!(out, "P6\n{} {}\n255\n", image.width, image.height)?;
            out.extend_from_slice(&image.to_rgb8(encoding));
        }
        Format::Hdr => out = crate::hdr::encode(image.width, image.height, &image.pixels),
        Format::Exr => out = exr_bytes(image, alpha, &options.metadata)?,
    }
    Ok(out)
}

/// PNG samples, channel after channel, pixel after pixel: 8 bits, or 16 bits big-endian
/// (`round(65535 · e)` of the encoded value), with alpha when given (linear, not encoded).
fn png_samples(
    image: &ImageSink,
    encoding: Encoding,
    sixteen: bool,
    alpha: Option<&[f32]>,
) -> Vec<u8> {
    let mut out = Vec::new();
    let unit = |v: f32| if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
    for (n, p) in image.pixels.iter().enumerate() {
        let a = alpha.map(|a| unit(a[n]));
        if sixteen {
            for v in p {
                out.extend_from_slice(&encoding.encode16(*v).to_be_bytes());
            }
            if let Some(a) = a {
                out.extend_from_slice(&((a * 65535.0).round() as u16).to_be_bytes());
            }
        } else {
            out.extend(p.iter().map(|v| encoding.encode(*v)));
            if let Some(a) = a {
                out.push((a * 255.0).round() as u8);
            }
        }
    }
    out
}

/// An OpenEXR file: linear RGB (and A) in 32-bit floats, zip-compressed, with `metadata`
/// as text attributes of the header.
fn exr_bytes(
    image: &ImageSink,
    alpha: Option<&[f32]>,
    metadata: &[(String, String)],
) -> io::Result<Vec<u8>> {
    use exr::prelude::*;
    let (w, h) = (image.width as usize, image.height as usize);
    // One text attribute, `rta:settings`, holding `key=value` lines: the header's
    // attributes are a hash map written in hash order, and several would make the file's
    // bytes differ from run to run. The text is UTF-8 (EXR's text is bytes).
    let mut attributes = LayerAttributes::default();
    if !metadata.is_empty() {
        let text: String = metadata.iter().map(|(k, v)| format!("{k}={v}\n")).collect();
        attributes.other.insert(
            Text::from("rta:settings"),
            AttributeValue::Text(Text::from_slice_unchecked(text.as_bytes())),
        );
    }
    let at = |p: Vec2<usize>| p.y() * w + p.x();
    let mut cursor = Cursor::new(Vec::new());
    let written = match alpha {
        Some(a) => Image::from_layer(Layer::new(
            (w, h),
            attributes,
            exr::prelude::Encoding::SMALL_LOSSLESS,
            SpecificChannels::rgba(|p: Vec2<usize>| {
                let c = image.pixels[at(p)];
                (c[0], c[1], c[2], a[at(p)])
            }),
        ))
        .write()
        .to_buffered(&mut cursor),
        None => Image::from_layer(Layer::new(
            (w, h),
            attributes,
            exr::prelude::Encoding::SMALL_LOSSLESS,
            SpecificChannels::rgb(|p: Vec2<usize>| {
                let c = image.pixels[at(p)];
                (c[0], c[1], c[2])
            }),
        ))
        .write()
        .to_buffered(&mut cursor),
    };
    written.map_err(io::Error::other)?;
    Ok(cursor.into_inner())
}

/// Writes `image` to `path` atomically in `format`.
pub fn save(image: &ImageSink, path: &Path, format: Format, encoding: Encoding) -> io::Result<()> {
    let bytes = encode(image, format, encoding)?;
    write_atomic(path, |w| w.write_all(&bytes))
}

/// A sink that stores the frame in a file when it is finished. Given a palette image
/// ([`PixelSink::put_palette_image`]), a `.png` is stored indexed with that palette;
/// `.ppm` and `.exr` keep the true colours.
pub struct FileSink {
    path: PathBuf,
    format: Format,
    encoding: Encoding,
    image: ImageSink,
    indexed: Option<crate::palette::IndexedImage>,
    options: Options,
}

impl FileSink {
    /// A sink writing `path` in `format`.
    pub fn new(path: impl Into<PathBuf>, format: Format, encoding: Encoding) -> FileSink {
        FileSink::with_options(path, format, encoding, Options::default())
    }

    /// A sink writing `path` in `format` with `options` (a palette image ignores them).
    pub fn with_options(
        path: impl Into<PathBuf>,
        format: Format,
        encoding: Encoding,
        options: Options,
    ) -> FileSink {
        FileSink {
            path: path.into(),
            format,
            encoding,
            image: ImageSink::new(),
            indexed: None,
            options,
        }
    }

    /// The frame received so far.
    pub fn image(&self) -> &ImageSink {
        &self.image
    }
}

impl PixelSink for FileSink {
    fn begin_frame(&mut self, info: &FrameInfo) -> Result<(), SinkError> {
        self.indexed = None;
        self.image.begin_frame(info)
    }

    fn put_block(&mut self, block: &Block<'_>) -> Result<(), SinkError> {
        self.image.put_block(block)
    }

    fn finish_frame(&mut self) -> Result<(), SinkError> {
        let result = match (&self.indexed, self.format) {
            (Some(indexed), Format::Png) => crate::palette_png::encode(indexed, self.encoding)
                .and_then(|bytes| write_atomic(&self.path, |w| w.write_all(&bytes))),
            _ => encode_with(&self.image, self.format, self.encoding, &self.options)
                .and_then(|bytes| write_atomic(&self.path, |w| w.write_all(&bytes))),
        };
        result.map_err(|e| SinkError(format!("{}: cannot write image: {e}", self.path.display())))
    }

    fn put_palette_image(&mut self, image: &crate::palette::IndexedImage) -> Result<(), SinkError> {
        self.indexed = Some(image.clone());
        Ok(())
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
