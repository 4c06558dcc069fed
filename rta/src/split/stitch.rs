//! `rta stitch PARTS… -o full.png`: the parts of a split frame ([`super::part`]) put
//! back together, strictly.
//!
//! ```text
//! read every part; the first is the reference
//! every other part: same rta version, frame size, seed and content hash, or exit 2
//! every pixel of the frame: in exactly one part, or exit 2 naming the pixel
//! the frame → the screen's display (palette, dither, encoding) → the file
//! ```
//!
//! Palettes, dithering and the sRGB curve are applied once, to the stitched frame, by
//! the same [`rta2::display::Display`] a one-process render uses, so Floyd–Steinberg
//! sees the whole frame and the file is the one-process render's byte for byte.
//! `--check` stops before writing and lists what is missing, as flags to render it.

use super::part::{self, Part};
use super::Region;
use crate::cli::EncodingArg;
use crate::Error;
use rta2::image::{Encoding, ImageSink};
use rta2::store::{FileSink, Format};
use rta2::{Block, FrameInfo, PixelSink};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Flags of `rta stitch`.
#[derive(clap::Args, Debug, Clone)]
pub struct StitchArgs {
    /// The parts: EXR files written by `rta render --crop` or `--tile`.
    #[arg(required = true)]
    pub parts: Vec<PathBuf>,

    /// The whole image; the format follows the extension (.png, .exr, .ppm).
    #[arg(short, long, required_unless_present = "check")]
    pub output: Option<PathBuf>,

    /// Only check the parts: print each missing part as the flag that renders it
    /// (`--tile K/N` or `--crop x0,x1,y0,y1`), one per line; exit 1 if any is missing,
    /// 2 if the parts do not fit together, 0 if the frame is complete.
    #[arg(long)]
    pub check: bool,

    /// The screen to store the image for (as `rta render --screen`); its palette is
    /// made from the whole stitched frame.
    #[arg(long, default_value = "truecolor", value_parser = clap::builder::PossibleValuesParser::new(rta2::screen::NAMES))]
    pub screen: String,

    /// How the palette is made (as `rta render --palette`).
    #[arg(long, default_value = "adaptive", value_parser = clap::builder::PossibleValuesParser::new(rta2::palette::NAMES))]
    pub palette: String,

    /// How pixels are mapped to the palette (as `rta render --dither`).
    #[arg(long, default_value = "none", value_parser = clap::builder::PossibleValuesParser::new(rta2::dither::NAMES))]
    pub dither: String,

    /// How linear values become 8-bit values (as `rta render --encoding`).
    #[arg(long, value_enum, default_value_t = EncodingArg::Srgb)]
    pub encoding: EncodingArg,
}

/// Carries out `rta stitch`.
pub fn run(args: &StitchArgs) -> Result<(), Error> {
    let parts = args.parts.iter().map(|p| part::read(p)).collect::<Result<Vec<_>, _>>()?;
    let frame = check_parts(&parts)?;
    if args.check {
        let missing = missing(&parts, &frame);
        if missing.is_empty() {
            println!(
                "complete: {} parts cover the {}×{} frame",
                parts.len(),
                frame.width,
                frame.height
            );
            return Ok(());
        }
        for m in &missing {
            println!("{m}");
        }
        return Err(Error::Runtime(format!(
            "{} of the frame missing (the lines above render it)",
            plural(missing.len(), "part")
        )));
    }
    let Some(output) = &args.output else {
        return Err(Error::Input("rta stitch needs -o FILE (or --check)".to_owned()));
    };
    if let Some((i, j)) = frame.first_gap() {
        let missing = missing(&parts, &frame);
        return Err(Error::Input(format!(
            "{}: pixel ({i}, {j}) is in none of the parts; missing: {}",
            output.display(),
            missing.join(", ")
        )));
    }
    let format = Format::from_path(output).ok_or_else(|| {
        Error::Input(format!(
            "{}: unknown image format; known extensions: {}",
            output.display(),
            Format::EXTENSIONS.iter().map(|e| format!(".{e}")).collect::<Vec<_>>().join(", ")
        ))
    })?;
    let encoding = match args.encoding {
        EncodingArg::Srgb => Encoding::Srgb,
        EncodingArg::Direct => Encoding::Direct,
    };
    let mut display =
        crate::display::screen_display(&args.screen, &args.palette, &args.dither, encoding)?;
    // The frame's render settings, as its parts carry them: an EXR stitched from parts
    // is the one a single process writes.
    let options = rta2::store::Options {
        metadata: if format == Format::Exr { parts[0].meta.settings.clone() } else { Vec::new() },
        ..rta2::store::Options::default()
    };
    display.add(FileSink::with_options(output, format, encoding, options));
    let sink_err = |e: rta2::SinkError| Error::Runtime(e.to_string());
    let info = FrameInfo::new(frame.width, frame.height);
    display.begin_frame(&info).map_err(sink_err)?;
    let mut image = ImageSink::new();
    image.begin_frame(&info).map_err(sink_err)?;
    for p in &parts {
        let r = p.region;
        let block = Block::new(r.x0, r.y0, r.width(), r.height(), &p.pixels);
        // Only the file is fed here, and a file never asks to stop.
        let _ = image.put_block(&block).map_err(sink_err)?;
        let _ = display.put_block(&block).map_err(sink_err)?;
    }
    let report = rta2::RenderReport::default();
    display.finish_frame(&rta2::Frame::new(&image, &report)).map_err(sink_err)
}

/// Which part holds each pixel of the frame.
#[derive(Clone, Debug)]
pub struct Coverage {
    /// Frame width.
    pub width: u32,
    /// Frame height.
    pub height: u32,
    /// Per pixel, row by row, the index of the part that holds it.
    owner: Vec<Option<u32>>,
}

impl Coverage {
    /// The first pixel (row by row) no part holds.
    pub fn first_gap(&self) -> Option<(u32, u32)> {
        let n = self.owner.iter().position(Option::is_none)? as u32;
        Some((n % self.width, n / self.width))
    }
}

/// Checks that the parts belong to one frame and do not overlap; returns which part
/// holds each pixel. A mismatch names the part, its first pixel and the reference part.
pub fn check_parts(parts: &[Part]) -> Result<Coverage, Error> {
    let Some(first) = parts.first() else {
        return Err(Error::Input("rta stitch needs at least one part".to_owned()));
    };
    let (width, height) = first.frame;
    let fname = first.path.display();
    for p in &parts[1..] {
        let at = format!("{}: pixel ({}, {})", p.path.display(), p.region.x0, p.region.y0);
        let (m, f) = (&p.meta, &first.meta);
        let why = if m.version != f.version {
            Some(format!("made by rta {}, {fname} by rta {}", m.version, f.version))
        } else if p.frame != first.frame {
            Some(format!(
                "a part of a {}×{} frame, {fname} of a {width}×{height} frame",
                p.frame.0, p.frame.1
            ))
        } else if m.seed != f.seed {
            Some(format!("rendered with seed {}, {fname} with seed {}", m.seed, f.seed))
        } else if m.hash != f.hash {
            Some(format!(
                "a part of another scene or settings (hash {:016x}, {fname} has {:016x})",
                m.hash, f.hash
            ))
        } else {
            None
        };
        if let Some(why) = why {
            return Err(Error::Input(format!("{at}: {why}")));
        }
    }
    let mut owner = vec![None; width as usize * height as usize];
    for (n, p) in parts.iter().enumerate() {
        let r = p.region;
        for j in r.y0..r.y1 {
            for i in r.x0..r.x1 {
                let o = &mut owner[(j * width + i) as usize];
                if let Some(other) = *o {
                    return Err(Error::Input(format!(
                        "{}: pixel ({i}, {j}) is also in {}",
                        p.path.display(),
                        parts[other as usize].path.display()
                    )));
                }
                *o = Some(n as u32);
            }
        }
    }
    Ok(Coverage { width, height, owner })
}

/// What is missing, as the flags that render it: `--tile K/N` when every part is a
/// tile of the same split, else `--crop x0,x1,y0,y1` rectangles (rows of equal gaps
/// merged), top to bottom.
pub fn missing(parts: &[Part], frame: &Coverage) -> Vec<String> {
    let tiles: Option<Vec<(u32, u32)>> = parts
        .iter()
        .map(|p| {
            let (k, n) = p.meta.part.strip_prefix("tile ")?.split_once('/')?;
            Some((k.parse().ok()?, n.parse().ok()?))
        })
        .collect();
    let same_cuts = parts.iter().all(|p| p.meta.cuts == parts[0].meta.cuts);
    if let (Some(tiles), true) = (tiles, same_cuts) {
        let n = tiles[0].1;
        let cuts = &parts[0].meta.cuts;
        if tiles.iter().all(|t| t.1 == n) && cuts.len() == n as usize + 1 {
            return (0..n)
                .filter(|k| !tiles.iter().any(|t| t.0 == *k))
                .map(|k| format!("--tile {k}/{n}"))
                .collect();
        }
    }
    let (w, h) = (frame.width, frame.height);
    let runs = |j: u32| -> Vec<(u32, u32)> {
        let row = &frame.owner[(j * w) as usize..((j + 1) * w) as usize];
        let mut out = Vec::new();
        let mut i = 0;
        while i < w {
            if row[i as usize].is_none() {
                let start = i;
                while i < w && row[i as usize].is_none() {
                    i += 1;
                }
                out.push((start, i));
            } else {
                i += 1;
            }
        }
        out
    };
    let mut out = Vec::new();
    let mut j = 0;
    while j < h {
        let r = runs(j);
        let mut end = j + 1;
        while end < h && runs(end) == r {
            end += 1;
        }
        for (x0, x1) in r {
            out.push(format!("--crop {}", Region { x0, x1, y0: j, y1: end }.crop_text()));
        }
        j = end;
    }
    out
}

fn plural(n: usize, what: &str) -> String {
    let mut s = format!("{n} {what}");
    if n != 1 {
        let _ = write!(s, "s");
    }
    s
}
