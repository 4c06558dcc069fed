//! A part of a frame as an OpenEXR file (the `exr` crate): the display window is the
//! whole frame, the data window the part (both standard EXR), the pixels the linear
//! `f32` values the tracer produced, and the header's attribute `rta` (a list of
//! `key=value` texts, in this order, so that a part's bytes are reproducible) says what
//! the part belongs to:
//!
//! ```text
//! rta.version   the rta that rendered it              "0.1.0"
//! rta.hash      content hash of the scene and every   "9c1f…" (16 hex digits)
//!               setting that changes pixels
//! rta.seed      the sample seed                       "0"
//! rta.part      what was asked                        "tile 1/4" or "crop 0,64,16,32"
//! rta.cuts      the rows --tile cut the frame at      "0,9,17,24,32" (tiles only)
//! ```
//!
//! [`PartSink`] writes one from the render loop's blocks; [`read`] reads one back.

use super::Region;
use crate::Error;
use exr::meta::attribute::{AttributeValue, IntegerBounds, Text};
use exr::prelude::{
    Encoding, Image, Layer, LayerAttributes, LineOrder, ReadChannels, ReadLayers, SpecificChannels,
    Vec2, WritableImage,
};
use rta2::{Block, Flow, Frame, FrameInfo, Linear, PixelSink, SinkError};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The header attribute (a list of texts `key=value`) that holds the `rta.*` keys.
const ATTRIBUTE: &str = "rta";

/// The prefix of the keys that carry the frame's render settings.
const SETTING: &str = "rta.setting.";

/// What a part belongs to (its EXR header's `rta.*` attributes).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Meta {
    /// `rta.version`.
    pub version: String,
    /// `rta.hash`: scene and pixel-changing settings, see `crate::pixel_key`.
    pub hash: u64,
    /// `rta.seed`.
    pub seed: u64,
    /// `rta.part`: `tile K/N` or `crop x0,x1,y0,y1`.
    pub part: String,
    /// `rta.cuts`: the band rows of a `--tile` split (empty for a crop).
    pub cuts: Vec<u32>,
    /// `rta.setting.KEY`: the render settings the frame's own EXR stores (its
    /// `rta:settings`), in order; the stitcher writes them into the whole frame, so a
    /// stitched EXR is the one-process EXR byte for byte.
    pub settings: Vec<(String, String)>,
}

/// A part read back.
#[derive(Clone, Debug, PartialEq)]
pub struct Part {
    /// The file, as named on the command line.
    pub path: PathBuf,
    /// The whole frame's size (the display window).
    pub frame: (u32, u32),
    /// The part's pixels' place in it (the data window).
    pub region: Region,
    /// What it belongs to.
    pub meta: Meta,
    /// `region` pixels, row by row.
    pub pixels: Vec<Linear>,
}

/// A sink that keeps the pixels of `region` and stores them as a part when the frame
/// is finished.
pub struct PartSink {
    path: PathBuf,
    region: Region,
    meta: Meta,
    frame: (u32, u32),
    pixels: Vec<Linear>,
}

impl PartSink {
    /// A sink writing the part `region` to `path` with the header `meta`.
    pub fn new(path: impl Into<PathBuf>, region: Region, meta: Meta) -> PartSink {
        let n = region.width() as usize * region.height() as usize;
        PartSink { path: path.into(), region, meta, frame: (0, 0), pixels: vec![[0.0; 3]; n] }
    }
}

impl PixelSink for PartSink {
    fn begin_frame(&mut self, info: &FrameInfo) -> Result<(), SinkError> {
        self.frame = (info.width, info.height);
        Ok(())
    }

    fn put_block(&mut self, b: &Block<'_>) -> Result<Flow, SinkError> {
        let r = self.region;
        if b.x < r.x0 || b.y < r.y0 || b.x + b.width > r.x1 || b.y + b.height > r.y1 {
            return Err(SinkError(format!(
                "a block at ({}, {}) lies outside the part {}",
                b.x,
                b.y,
                r.crop_text()
            )));
        }
        for dy in 0..b.height {
            let row = ((b.y + dy - r.y0) * r.width() + (b.x - r.x0)) as usize;
            let src = (dy * b.width) as usize;
            self.pixels[row..row + b.width as usize]
                .copy_from_slice(&b.pixels[src..src + b.width as usize]);
        }
        Ok(Flow::Continue)
    }

    fn finish_frame(&mut self, _frame: &Frame<'_>) -> Result<(), SinkError> {
        let bytes = encode(self.frame, self.region, &self.meta, &self.pixels)
            .map_err(|e| SinkError(format!("{}: cannot encode part: {e}", self.path.display())))?;
        rta2::store::write_atomic(&self.path, |w| w.write_all(&bytes))
            .map_err(|e| SinkError(format!("{}: cannot write image: {e}", self.path.display())))
    }
}

/// The EXR bytes of a part.
pub fn encode(
    frame: (u32, u32),
    region: Region,
    meta: &Meta,
    pixels: &[Linear],
) -> Result<Vec<u8>, String> {
    let w = region.width() as usize;
    let mut attributes = LayerAttributes::named("");
    attributes.layer_name = None;
    attributes.layer_position = Vec2(to_i32(region.x0)?, to_i32(region.y0)?);
    attributes.software_name = Some(Text::from("rta"));
    let channels = SpecificChannels::rgb(|Vec2(x, y): Vec2<usize>| {
        let [r, g, b] = pixels[y * w + x];
        (r, g, b)
    });
    // One attribute holding every key, so that the file's bytes do not depend on the
    // order a map of attributes is written in.
    let mut keys = vec![
        format!("rta.version={}", meta.version),
        format!("rta.hash={:016x}", meta.hash),
        format!("rta.seed={}", meta.seed),
        format!("rta.part={}", meta.part),
    ];
    if !meta.cuts.is_empty() {
        keys.push(format!("rta.cuts={}", super::cuts_text(&meta.cuts)));
    }
    keys.extend(meta.settings.iter().map(|(k, v)| format!("{SETTING}{k}={v}")));
    let keys = keys.iter().map(|k| Text::from(k.as_str())).collect();
    attributes.other.insert(Text::from(ATTRIBUTE), AttributeValue::TextVector(keys));
    // Blocks in increasing order: with `FAST_LOSSLESS`'s unspecified order the blocks,
    // compressed in parallel, are written as they finish, so the same part came out as
    // other bytes run to run (a rerun Slurm task's part differed from the first).
    let encoding = Encoding { line_order: LineOrder::Increasing, ..Encoding::FAST_LOSSLESS };
    let layer = Layer::new((w, region.height() as usize), attributes, encoding, channels);
    let mut image = Image::from_layer(layer);
    image.attributes.display_window =
        IntegerBounds::new((0, 0), (frame.0 as usize, frame.1 as usize));
    let mut out = std::io::Cursor::new(Vec::new());
    image.write().to_buffered(&mut out).map_err(|e| e.to_string())?;
    Ok(out.into_inner())
}

fn to_i32(v: u32) -> Result<i32, String> {
    i32::try_from(v).map_err(|_| format!("{v} is beyond an EXR coordinate"))
}

/// Reads the part at `path`; a file that is not a readable part of an rta render is
/// an input error naming it.
pub fn read(path: &Path) -> Result<Part, Error> {
    let name = path.display().to_string();
    let bad = |why: String| Error::Input(format!("{name}: {why}"));
    let image = exr::prelude::read()
        .no_deep_data()
        .largest_resolution_level()
        .rgb_channels(
            |size, _| (size.width(), vec![[0.0f32; 3]; size.area()]),
            |(w, px): &mut (usize, Vec<Linear>), Vec2(x, y), (r, g, b): (f32, f32, f32)| {
                px[y * *w + x] = [r, g, b];
            },
        )
        .first_valid_layer()
        .all_attributes()
        .from_file(path)
        .map_err(|e| bad(format!("cannot read as an EXR part: {e}")))?;
    let pairs: Vec<(String, String)> =
        match image.layer_data.attributes.other.get(&Text::from(ATTRIBUTE)) {
            Some(AttributeValue::TextVector(v)) => v
                .iter()
                .filter_map(|t| {
                    let t = t.to_string();
                    t.split_once('=').map(|(k, v)| (k.to_owned(), v.to_owned()))
                })
                .collect(),
            _ => Vec::new(),
        };
    let settings = pairs
        .iter()
        .filter_map(|(k, v)| k.strip_prefix(SETTING).map(|k| (k.to_owned(), v.clone())))
        .collect();
    let keys: HashMap<String, String> = pairs.into_iter().collect();
    let text = |key: &str| -> Result<String, Error> {
        keys.get(key).cloned().ok_or_else(|| {
            bad(format!(
                "not a part of an rta render (its header has no {key}; parts come from `rta render --crop` or `--tile`)"
            ))
        })
    };
    let hash = text("rta.hash")?;
    let hash = u64::from_str_radix(&hash, 16)
        .map_err(|_| bad(format!("rta.hash \"{hash}\" is not 16 hex digits")))?;
    let seed = text("rta.seed")?;
    let seed = seed.parse().map_err(|_| bad(format!("rta.seed \"{seed}\" is not a number")))?;
    let cuts = match keys.get("rta.cuts") {
        Some(t) => t
            .split(',')
            .map(|s| s.parse::<u32>())
            .collect::<Result<Vec<_>, _>>()
            .map_err(|_| bad(format!("rta.cuts \"{t}\" is not a list of rows")))?,
        None => Vec::new(),
    };
    let meta =
        Meta { version: text("rta.version")?, hash, seed, part: text("rta.part")?, cuts, settings };
    let display = image.attributes.display_window;
    let layer = &image.layer_data;
    let pos = layer.attributes.layer_position;
    let (w, h) = (layer.size.width(), layer.size.height());
    let fits = |v: i64| u32::try_from(v).ok();
    let (Some(fw), Some(fh), Some(x0), Some(y0)) = (
        fits(display.size.width() as i64),
        fits(display.size.height() as i64),
        fits(i64::from(pos.x()) - i64::from(display.position.x())),
        fits(i64::from(pos.y()) - i64::from(display.position.y())),
    ) else {
        return Err(bad("its data window lies outside its display window".to_owned()));
    };
    let region = Region { x0, x1: x0 + w as u32, y0, y1: y0 + h as u32 };
    if region.x1 > fw || region.y1 > fh || w == 0 || h == 0 {
        return Err(bad("its data window lies outside its display window".to_owned()));
    }
    let pixels = layer.channel_data.pixels.1.clone();
    Ok(Part { path: path.to_path_buf(), frame: (fw, fh), region, meta, pixels })
}
