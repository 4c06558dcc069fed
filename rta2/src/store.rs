//! Storing a frame on disk: PNG (8 or 16 bits), EXR (linear float, unclamped), PPM
//! (8-bit) and Radiance HDR (linear RGBE, [`crate::hdr`]); PNG and EXR can carry an
//! alpha channel and text attributes ([`Options`]).
//!
//! Every file is written to a temporary file beside its destination (random name,
//! created exclusively) and renamed over it only when complete, so an existing image is
//! never left half-overwritten and a planted symlink is never followed. The path `-` is
//! the standard output.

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
/// directory (see [`create_atomic`]), flushed and synced, then renamed over `path`. On
/// any error the temporary file is removed and `path` is untouched. The path `-` writes
/// to the standard output.
pub fn write_atomic(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<()> {
    if path.as_os_str() == "-" {
        let mut out = io::stdout().lock();
        fill(&mut out)?;
        return out.flush();
    }
    create_atomic(path, fill).map(drop)
}

/// Ending of rta's temporary files: `.NAME.XXXXXX.rta-tmp` beside `NAME`.
pub const TEMP_SUFFIX: &str = ".rta-tmp";

/// Age past which a temporary file of rta's naming is taken to be left by a killed
/// process and removed by the next write into its directory.
pub const STALE_AFTER: std::time::Duration = std::time::Duration::from_secs(24 * 60 * 60);

/// [`write_atomic`], returning the written file, open for more writing (a checkpoint
/// appends to it). The temporary file has a random name and is created exclusively
/// (`O_EXCL`, so a symlink planted at any name is never followed: creating it fails
/// and another name is tried); it is removed if anything fails, and the rename moves
/// the file itself, never a link's target. Temporary files of rta's naming older than
/// [`STALE_AFTER`] in the directory are removed first.
pub fn create_atomic(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<fs::File> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    remove_stale(dir);
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = tempfile::Builder::new()
        .prefix(&format!(".{name}."))
        .suffix(TEMP_SUFFIX)
        .tempfile_in(dir)?;
    let mut file = io::BufWriter::new(tmp);
    fill(&mut file)?;
    let tmp = file.into_inner().map_err(|e| e.into_error())?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)
}

/// Whether `dir` takes a new file beside the file `name`: a temporary file of rta's
/// naming is created there (random name, exclusively: concurrent probes never meet,
/// whatever their process ids) and removed at once.
pub fn probe_writable(dir: &Path, name: &str) -> io::Result<()> {
    tempfile::Builder::new()
        .prefix(&format!(".{name}."))
        .suffix(TEMP_SUFFIX)
        .tempfile_in(dir)
        .map(drop)
}

/// Removes temporary files of rta's naming in `dir` older than [`STALE_AFTER`]
/// (regular files only; links and other files are left alone). Failures are ignored:
/// this is tidying, not the write.
pub fn remove_stale(dir: &Path) {
    let Ok(entries) = fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let name = e.file_name();
        let name = name.to_string_lossy();
        if !(name.starts_with('.') && name.ends_with(TEMP_SUFFIX)) {
            continue;
        }
        let Ok(meta) = fs::symlink_metadata(e.path()) else { continue };
        let old =
            meta.modified().ok().and_then(|m| m.elapsed().ok()).is_some_and(|a| a > STALE_AFTER);
        if meta.is_file() && old {
            let _ = fs::remove_file(e.path());
        }
    }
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
    if !image.extra_channels.is_empty() {
        return layered_exr_bytes(image, alpha, attributes);
    }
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

/// An OpenEXR file of the colour (`R`, `G`, `B`, and `A`) and the image's extra channels
/// by their names (`ambient.R`, …: layers, as tev and the OpenEXR tools group them).
fn layered_exr_bytes(
    image: &ImageSink,
    alpha: Option<&[f32]>,
    attributes: exr::prelude::LayerAttributes,
) -> io::Result<Vec<u8>> {
    use exr::prelude::*;
    let (w, h) = (image.width as usize, image.height as usize);
    let k = image.extra_channels.len();
    let colour = |c: usize| image.pixels.iter().map(|p| p[c]).collect::<Vec<f32>>();
    let mut list = vec![
        AnyChannel::new("R", FlatSamples::F32(colour(0))),
        AnyChannel::new("G", FlatSamples::F32(colour(1))),
        AnyChannel::new("B", FlatSamples::F32(colour(2))),
    ];
    if let Some(a) = alpha {
        list.push(AnyChannel::new("A", FlatSamples::F32(a.to_vec())));
    }
    // The pixel-interleaved values, one plane per channel, in one pass.
    let mut planes = vec![Vec::with_capacity(w * h); k];
    for pixel in image.extra.chunks_exact(k) {
        for (plane, v) in planes.iter_mut().zip(pixel) {
            plane.push(*v);
        }
    }
    for (name, values) in image.extra_channels.iter().zip(planes) {
        list.push(AnyChannel::new(name.as_str(), FlatSamples::F32(values)));
    }
    let channels = AnyChannels::sort(list.into());
    // Run-length coding, in increasing line order (the same bytes run after run): the
    // layers are many and zip compression of them all cost twice the render.
    let encoding = exr::prelude::Encoding {
        line_order: LineOrder::Increasing,
        ..exr::prelude::Encoding::FAST_LOSSLESS
    };
    let layer = Layer::new((w, h), attributes, encoding, channels);
    let mut cursor = Cursor::new(Vec::new());
    Image::from_layer(layer).write().to_buffered(&mut cursor).map_err(io::Error::other)?;
    Ok(cursor.into_inner())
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
        FileSink { path: path.into(), format, encoding, options }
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
            _ => encode_with(frame.image, self.format, self.encoding, &self.options)
                .and_then(|bytes| write_atomic(&self.path, |w| w.write_all(&bytes))),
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
    fn stale_temporary_files_are_removed_and_fresh_ones_and_links_kept() {
        let dir = std::env::temp_dir().join(format!("rta2-stale-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap_or_default();
        let day_old =
            std::time::SystemTime::now() - STALE_AFTER - std::time::Duration::from_secs(60);
        for name in [".a.png.OLD123.rta-tmp", ".a.png.NEW456.rta-tmp", "keep.rta-tmp"] {
            fs::write(dir.join(name), b"x").unwrap_or_default();
        }
        for name in [".a.png.OLD123.rta-tmp", "keep.rta-tmp"] {
            let f = fs::File::options().write(true).open(dir.join(name));
            assert!(f.and_then(|f| f.set_modified(day_old)).is_ok());
        }
        #[cfg(unix)]
        let _ = std::os::unix::fs::symlink("elsewhere", dir.join(".b.png.LINK.rta-tmp"));
        assert!(write_atomic(&dir.join("a.png"), |w| w.write_all(b"new")).is_ok());
        let mut left: Vec<String> = fs::read_dir(&dir)
            .map(|d| d.flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect())
            .unwrap_or_default();
        left.sort();
        let mut want = vec![".a.png.NEW456.rta-tmp", "a.png", "keep.rta-tmp"];
        if cfg!(unix) {
            want.insert(1, ".b.png.LINK.rta-tmp");
        }
        assert_eq!(left, want);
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
