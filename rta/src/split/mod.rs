//! Beyond one machine: a frame split into parts (`rta render --crop`, `--tile K/N`),
//! each part rendered anywhere, and the parts stitched back (`rta stitch`).
//!
//! Why a split frame is the very bits of a one-machine render: the pixel `(i, j)` of a
//! `W × H` frame is `Tracer::pixel_with(i, j, Frame { W, H, spp, seed }, …)`, and that
//! function draws every random number from generators seeded by `seed` and the pixel index
//! `j·W + i` alone ([`rta1::sampling`]); nothing it reads depends on which other pixels
//! are rendered, in what order, or on how many threads (the shadow cache only changes
//! how fast a blocker is found, never the colour). So a part renders its pixels exactly
//! as the whole frame would, and stitching is a copy. The one thing a part must not do
//! is render a different *frame*: the content hash in every part ([`part`]) names the
//! scene and every setting that changes pixels, and [`stitch`] refuses to mix hashes.
//!
//! - [`Region`] — a part's half-open pixel bounds (pbrt's `--pixelbounds`).
//! - [`bands`] — `--tile K/N`: N horizontal bands of near-equal estimated cost.
//! - [`part`] — a part as an EXR: display window the frame, data window the part.
//! - [`stitch`] — `rta stitch`: parts → one image, strictly, palettes applied once.

pub mod part;
pub mod stitch;

use crate::Error;
use rta1::trace::{Frame, RayCounts, ShadowCache, Tracer};

/// A rectangle of pixels, half-open: columns `x0..x1`, rows `y0..y1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Region {
    /// First column.
    pub x0: u32,
    /// One past the last column.
    pub x1: u32,
    /// First row.
    pub y0: u32,
    /// One past the last row.
    pub y1: u32,
}

impl Region {
    /// The whole `width × height` frame.
    pub fn full(width: u32, height: u32) -> Region {
        Region { x0: 0, x1: width, y0: 0, y1: height }
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.x1 - self.x0
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.y1 - self.y0
    }

    /// The frame's grid of `tile × tile` cells clipped to the region, as `(x, y, width,
    /// height)`, row by row: the tiles a render of the region traces (and a checkpoint
    /// of it may hold).
    pub fn tiles(self, tile: u32) -> impl Iterator<Item = (u32, u32, u32, u32)> {
        (self.y0 / tile..self.y1.div_ceil(tile)).flat_map(move |ty| {
            (self.x0 / tile..self.x1.div_ceil(tile)).map(move |tx| {
                let (x, y) = ((tx * tile).max(self.x0), (ty * tile).max(self.y0));
                (x, y, ((tx + 1) * tile).min(self.x1) - x, ((ty + 1) * tile).min(self.y1) - y)
            })
        })
    }

    /// Whether pixel `(i, j)` lies inside.
    pub fn contains(&self, i: u32, j: u32) -> bool {
        (self.x0..self.x1).contains(&i) && (self.y0..self.y1).contains(&j)
    }

    /// The region as `--crop` writes it: `x0,x1,y0,y1`.
    pub fn crop_text(&self) -> String {
        format!("{},{},{},{}", self.x0, self.x1, self.y0, self.y1)
    }
}

/// Parses `--crop x0,x1,y0,y1` for a `width × height` frame. Ranges are half-open, so
/// `0,W,0,H` is the whole frame; a reversed or empty range, or one past the frame, is
/// refused naming it.
pub fn parse_crop(text: &str, width: u32, height: u32) -> Result<Region, Error> {
    let bad = |why: &str| Error::Input(format!("--crop \"{text}\": {why}"));
    let v: Vec<u32> =
        text.split(',').map(|s| s.trim().parse::<u32>()).collect::<Result<_, _>>().map_err(
            |_| bad("expected x0,x1,y0,y1 (four whole numbers, pixel bounds, half-open)"),
        )?;
    let [x0, x1, y0, y1] = v[..] else {
        return Err(bad("expected x0,x1,y0,y1 (four whole numbers, pixel bounds, half-open)"));
    };
    for (axis, a, b, size) in [("x", x0, x1, width), ("y", y0, y1, height)] {
        if a > b {
            return Err(bad(&format!("the {axis} range {a}..{b} is reversed")));
        }
        if a == b {
            return Err(bad(&format!("the {axis} range {a}..{b} is empty")));
        }
        if b > size {
            return Err(bad(&format!(
                "the {axis} range {a}..{b} goes past the frame's {size} pixels"
            )));
        }
    }
    Ok(Region { x0, x1, y0, y1 })
}

/// `--tile K/N`: part `K` (0-based) of `N`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TileSpec {
    /// This part, `0..n`.
    pub k: u32,
    /// Number of parts.
    pub n: u32,
}

/// Parses `--tile K/N` (0 ≤ K < N).
pub fn parse_tile(text: &str) -> Result<TileSpec, Error> {
    let bad = || {
        Error::Input(format!(
            "--tile \"{text}\": expected K/N with 0 ≤ K < N, e.g. 0/4 (part K of N, counted from 0)"
        ))
    };
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let k: u32 = k.trim().parse().map_err(|_| bad())?;
    let n: u32 = n.trim().parse().map_err(|_| bad())?;
    if n == 0 || k >= n {
        return Err(bad());
    }
    Ok(TileSpec { k, n })
}

/// The part `--crop` or `--tile` asks for in `args` (its pixels and its header), for a
/// frame of `s.width × s.height` whose content hash is `hash`; `None` without either
/// flag. A part is stored as `.exr`; a palette or dither flag is the stitch's business,
/// and says so.
pub fn requested(
    args: &crate::cli::RenderArgs,
    tracer: &Tracer<'_>,
    s: &crate::render::Settings,
    hash: u64,
) -> Result<Option<(Region, part::Meta)>, Error> {
    let settings = crate::exr_settings(args, s);
    let meta = |part: String, cuts: Vec<u32>| part::Meta {
        version: env!("CARGO_PKG_VERSION").to_owned(),
        hash,
        seed: s.seed,
        part,
        cuts,
        settings: settings.clone(),
    };
    let (flag, found) = match (&args.crop, &args.tile) {
        (Some(c), _) => {
            let r = parse_crop(c, s.width, s.height)?;
            ("--crop", (r, meta(format!("crop {}", r.crop_text()), Vec::new())))
        }
        (None, Some(t)) => {
            let t = parse_tile(t)?;
            if t.n > s.height {
                return Err(Error::Input(format!(
                    "--tile {}/{}: the frame has only {} rows; at most {} parts",
                    t.k, t.n, s.height, s.height
                )));
            }
            let cuts = bands(tracer, s.width, s.height, s.seed, t.n);
            let r = band_region(&cuts, t, s.width);
            ("--tile", (r, meta(format!("tile {}/{}", t.k, t.n), cuts)))
        }
        (None, None) => return Ok(None),
    };
    if rta2::store::Format::from_path(&args.output) != Some(rta2::store::Format::Exr) {
        return Err(Error::Input(format!(
            "{}: {flag} writes a part of the frame, stored as .exr for `rta stitch`",
            args.output.display()
        )));
    }
    if args.alpha {
        return Err(Error::Input(format!(
            "--alpha: a part ({flag}) stores no alpha channel, so the stitched frame would have none"
        )));
    }
    if args.screen != "truecolor" || args.dither != "none" || args.palette != "adaptive" {
        eprintln!(
            "rta: a part keeps the true colours; --screen, --palette and --dither are applied to the whole frame by `rta stitch`"
        );
    }
    Ok(Some(found))
}

/// Camera samples the cost estimate of [`bands`] traces, about: a grid this many
/// pixels over the frame, so that the estimate costs each part a fixed, small time
/// (≈ 0.1 % of a 1024² render at 4 samples per pixel).
const ESTIMATE_SAMPLES: u64 = 4096;

/// The rows where `--tile` cuts a `width × height` frame into `n` bands of near-equal
/// cost: `n + 1` increasing rows from 0 to `height`, every band at least one row.
///
/// The cost of a row is estimated by tracing one sample per cell of a coarse grid
/// (one pixel-centre ray, with the render's model) and counting the rays it spawned:
/// a band of sky is cheap, a band of mirrors is not. The estimate is deterministic (ray
/// counts, not times), so every part computes the same cuts on its own.
pub fn bands(tracer: &Tracer<'_>, width: u32, height: u32, seed: u64, n: u32) -> Vec<u32> {
    let pixels = u64::from(width) * u64::from(height);
    let step = ((pixels as f64 / ESTIMATE_SAMPLES as f64).sqrt().ceil() as u32).max(1);
    // Cost per row: each sampled row stands for the `step` rows around it.
    let mut row_cost = vec![0.0f64; height as usize];
    for band in (0..height).step_by(step as usize) {
        let j = (band + step / 2).min(height - 1);
        let mut cost = 0.0;
        for i in (step / 2..width).step_by(step as usize) {
            let mut counts = RayCounts::default();
            let mut cache = ShadowCache::default();
            let frame = Frame { width, height, spp: 1, seed };
            tracer.pixel_with(i, j, frame, &mut counts, &mut cache);
            // One for the pixel itself: a pixel that meets nothing still costs a ray.
            cost += 1.0 + counts.total() as f64;
        }
        for r in band..(band + step).min(height) {
            row_cost[r as usize] = cost;
        }
    }
    cuts(&row_cost, n)
}

/// The `n + 1` cuts of rows of `cost` into `n` bands of near-equal total, each band at
/// least one row (`n` must not exceed the number of rows).
pub fn cuts(cost: &[f64], n: u32) -> Vec<u32> {
    let rows = cost.len() as u32;
    let total: f64 = cost.iter().sum();
    let mut out = vec![0u32];
    let mut acc = 0.0;
    let mut row = 0u32;
    for k in 1..n {
        let goal = total * f64::from(k) / f64::from(n);
        while row < rows && acc + 0.5 * cost[row as usize] < goal {
            acc += cost[row as usize];
            row += 1;
        }
        // Every band keeps one row at least, and leaves one for each band after it.
        let prev = out[out.len() - 1];
        let cut = row.clamp(prev + 1, rows - (n - k));
        while row < cut {
            acc += cost[row as usize];
            row += 1;
        }
        while row > cut {
            row -= 1;
            acc -= cost[row as usize];
        }
        out.push(cut);
    }
    out.push(rows);
    out
}

/// The region of part `t` of a `width × height` frame cut at `cuts`.
pub fn band_region(cuts: &[u32], t: TileSpec, width: u32) -> Region {
    Region { x0: 0, x1: width, y0: cuts[t.k as usize], y1: cuts[t.k as usize + 1] }
}

/// The cuts as a part stores them: `0,8,16,…`.
pub fn cuts_text(cuts: &[u32]) -> String {
    cuts.iter().map(u32::to_string).collect::<Vec<_>>().join(",")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crops_are_half_open_and_bad_ones_are_named() {
        assert_eq!(parse_crop("0,4,2,3", 4, 3).ok(), Some(Region { x0: 0, x1: 4, y0: 2, y1: 3 }));
        let msg = |t: &str| parse_crop(t, 4, 3).err().map(|e| e.to_string()).unwrap_or_default();
        assert_eq!(msg("3,1,0,3"), "--crop \"3,1,0,3\": the x range 3..1 is reversed");
        assert_eq!(msg("0,4,2,2"), "--crop \"0,4,2,2\": the y range 2..2 is empty");
        assert_eq!(
            msg("0,5,0,3"),
            "--crop \"0,5,0,3\": the x range 0..5 goes past the frame's 4 pixels"
        );
        assert!(msg("0,1,2").contains("expected x0,x1,y0,y1"));
    }

    #[test]
    fn cuts_balance_cost_and_keep_every_band() {
        assert_eq!(cuts(&[1.0; 8], 4), vec![0, 2, 4, 6, 8]);
        // All the cost in the last two rows: the first bands still get a row each.
        assert_eq!(cuts(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 5.0, 5.0], 4), vec![0, 5, 6, 7, 8]);
        assert_eq!(cuts(&[1.0; 3], 3), vec![0, 1, 2, 3]);
        assert_eq!(cuts(&[9.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0], 2), vec![0, 1, 10]);
        assert_eq!(parse_tile("2/4").ok(), Some(TileSpec { k: 2, n: 4 }));
        assert!(parse_tile("4/4").is_err() && parse_tile("0/0").is_err());
    }
}
