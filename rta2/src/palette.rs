//! Making the palette for an image and a screen (thesis appendix A: "from the
//! characteristics of the screen the colour palette is made").
//!
//! Three kinds, every entry snapped to the screen's levels per channel:
//!
//! - `adaptive` — median cut (Heckbert 1982): the image's colours, counted, are cut
//!   in two at the weighted median of the channel that varies most, always cutting the
//!   box with the largest squared error, until there are as many boxes as the screen
//!   has colours; each box gives its weighted mean.
//! - `cube` — the fixed uniform colour cube a 1990 program loaded: `n × n × n` entries,
//!   `n` the largest with `n³ ≤ colours` (6³ = 216 on a VGA, 5³ = 125 on the PC RT).
//! - `grey` — a grey ramp of `min(colours, levels)` evenly spaced tones (64 on a VGA,
//!   256 on a SPARCstation); pixels are shown by their luma `0.299 R + 0.587 G + 0.114 B`.
//!
//! Colours here are 8-bit code values (already encoded, sRGB or direct), what a
//! palette register holds.

use crate::screen::Screen;
use std::collections::HashMap;

/// An 8-bit RGB colour, a palette entry or a true-colour pixel.
pub type Rgb8 = [u8; 3];

/// How the palette is made.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PaletteKind {
    /// Median cut over the image's colours.
    #[default]
    Adaptive,
    /// The uniform colour cube.
    Cube,
    /// The grey ramp.
    Grey,
}

/// The palette kinds' names, for `--palette`.
pub const NAMES: &[&str] = &["adaptive", "cube", "grey"];

impl PaletteKind {
    /// The kind called `name` (one of [`NAMES`]).
    pub fn by_name(name: &str) -> Option<PaletteKind> {
        match name {
            "adaptive" => Some(PaletteKind::Adaptive),
            "cube" => Some(PaletteKind::Cube),
            "grey" => Some(PaletteKind::Grey),
            _ => None,
        }
    }

    /// The kind's name.
    pub fn name(self) -> &'static str {
        match self {
            PaletteKind::Adaptive => "adaptive",
            PaletteKind::Cube => "cube",
            PaletteKind::Grey => "grey",
        }
    }
}

/// A palette: at most 256 entries, so an index fits a byte.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Palette {
    /// The entries, 8-bit codes.
    pub colours: Vec<Rgb8>,
    /// Pixels are shown by their grey value (a grey screen or ramp).
    pub grey: bool,
}

/// An image as a palette screen holds it: one index per pixel into its palette.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct IndexedImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The palette the indices refer to.
    pub palette: Palette,
    /// `width × height` indices, row by row from the top.
    pub indices: Vec<u8>,
}

impl IndexedImage {
    /// The colour of pixel `i` (row-major).
    pub fn colour(&self, i: usize) -> Rgb8 {
        self.palette.colours[usize::from(self.indices[i])]
    }

    /// The image as 8-bit RGB, what the screen shows.
    pub fn to_rgb8(&self) -> Vec<Rgb8> {
        (0..self.indices.len()).map(|i| self.colour(i)).collect()
    }
}

/// The luma of an 8-bit colour (Rec. 601 weights, as television and 1990 screens used).
pub fn luma(c: [f32; 3]) -> f32 {
    0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2]
}

/// Builds a palette of `kind` for `screen` from the true-colour `pixels`. A screen
/// without a palette, or a grey screen, gets the grey ramp when it is grey. Never more
/// than `screen.colours` (at most 256) entries.
pub fn build(kind: PaletteKind, screen: &Screen, pixels: &[Rgb8]) -> Palette {
    let n = screen.colours.unwrap_or(256).clamp(1, 256) as usize;
    let kind = if screen.grey { PaletteKind::Grey } else { kind };
    match kind {
        PaletteKind::Adaptive => Palette { colours: median_cut(screen, pixels, n), grey: false },
        PaletteKind::Cube => Palette { colours: cube(screen, n), grey: false },
        PaletteKind::Grey => Palette { colours: grey_ramp(screen, n), grey: true },
    }
}

/// The typical distance between neighbouring entries: the median over the entries of
/// the distance to the nearest other entry (8-bit units). Ordered dithering spreads
/// its threshold over this step.
pub fn spacing(p: &Palette) -> f32 {
    let c = &p.colours;
    if c.len() < 2 {
        return 0.0;
    }
    let mut nearest: Vec<f32> = c
        .iter()
        .enumerate()
        .map(|(i, a)| {
            c.iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, b)| distance2(to_f32(*a), *b))
                .fold(f32::INFINITY, f32::min)
                .sqrt()
        })
        .collect();
    nearest.sort_by(f32::total_cmp);
    nearest[nearest.len() / 2]
}

/// Squared distance between a colour and an entry.
pub fn distance2(a: [f32; 3], b: Rgb8) -> f32 {
    (0..3).map(|k| (a[k] - f32::from(b[k])).powi(2)).sum()
}

/// An 8-bit colour as floats.
pub fn to_f32(c: Rgb8) -> [f32; 3] {
    c.map(f32::from)
}

fn cube(screen: &Screen, n: usize) -> Vec<Rgb8> {
    let side = (1..=16usize)
        .take_while(|s| s * s * s <= n)
        .last()
        .unwrap_or(1)
        .max(2)
        .min(screen.levels as usize);
    let top = (side - 1) as f32;
    let value = |i: usize| screen.snap(i as f32 * 255.0 / top);
    let mut out = Vec::with_capacity(side * side * side);
    for r in 0..side {
        for g in 0..side {
            for b in 0..side {
                out.push([value(r), value(g), value(b)]);
            }
        }
    }
    out.truncate(n);
    out
}

fn grey_ramp(screen: &Screen, n: usize) -> Vec<Rgb8> {
    let tones = n.min(screen.levels as usize).max(2);
    let top = (tones - 1) as f32;
    let mut out: Vec<Rgb8> =
        (0..tones).map(|i| screen.snap(i as f32 * 255.0 / top)).map(|v| [v; 3]).collect();
    out.dedup();
    out.truncate(n);
    out
}

/// A box of median cut: colours with their counts, and its weighted squared error.
struct Cut {
    colours: Vec<(Rgb8, u32)>,
    error: f64,
}

impl Cut {
    fn new(colours: Vec<(Rgb8, u32)>) -> Cut {
        let (mean, _) = weighted_mean(&colours);
        let error = colours
            .iter()
            .map(|(c, w)| {
                f64::from(*w) * (0..3).map(|k| (f64::from(c[k]) - mean[k]).powi(2)).sum::<f64>()
            })
            .sum();
        Cut { colours, error }
    }

    /// The channel with the largest weighted variance.
    fn widest_channel(&self) -> usize {
        let (mean, total) = weighted_mean(&self.colours);
        let var = |k: usize| -> f64 {
            self.colours
                .iter()
                .map(|(c, w)| f64::from(*w) * (f64::from(c[k]) - mean[k]).powi(2))
                .sum::<f64>()
                / total
        };
        let v = [var(0), var(1), var(2)];
        (0..3).fold(0, |best, k| if v[k] > v[best] { k } else { best })
    }
}

fn weighted_mean(colours: &[(Rgb8, u32)]) -> ([f64; 3], f64) {
    let total: f64 = colours.iter().map(|(_, w)| f64::from(*w)).sum::<f64>().max(1.0);
    let mut m = [0.0; 3];
    for (c, w) in colours {
        for k in 0..3 {
            m[k] += f64::from(c[k]) * f64::from(*w);
        }
    }
    (m.map(|v| v / total), total)
}

fn median_cut(screen: &Screen, pixels: &[Rgb8], n: usize) -> Vec<Rgb8> {
    // Count the colours after snapping them to the screen's levels: only those can be
    // shown, and when there are few enough of them the palette is exact.
    let mut counts: HashMap<Rgb8, u32> = HashMap::new();
    for p in pixels {
        *counts.entry(p.map(|v| screen.snap(f32::from(v)))).or_insert(0) += 1;
    }
    let mut colours: Vec<(Rgb8, u32)> = counts.into_iter().collect();
    colours.sort_unstable();
    if colours.len() <= n {
        return colours.into_iter().map(|(c, _)| c).collect();
    }
    let mut cuts = vec![Cut::new(colours)];
    while cuts.len() < n {
        let Some((i, _)) = cuts
            .iter()
            .enumerate()
            .filter(|(_, c)| c.colours.len() > 1)
            .max_by(|a, b| a.1.error.total_cmp(&b.1.error))
        else {
            break;
        };
        let mut cut = cuts.swap_remove(i);
        let k = cut.widest_channel();
        cut.colours.sort_unstable_by_key(|(c, _)| c[k]);
        let total: u64 = cut.colours.iter().map(|(_, w)| u64::from(*w)).sum();
        let mut acc = 0u64;
        let mut at = cut.colours.len() - 1;
        for (j, (_, w)) in cut.colours.iter().enumerate() {
            acc += u64::from(*w);
            if 2 * acc >= total {
                at = j + 1;
                break;
            }
        }
        let at = at.clamp(1, cut.colours.len() - 1);
        let upper = cut.colours.split_off(at);
        cuts.push(Cut::new(cut.colours));
        cuts.push(Cut::new(upper));
    }
    let mut out: Vec<Rgb8> =
        cuts.iter().map(|c| weighted_mean(&c.colours).0.map(|v| screen.snap(v as f32))).collect();
    out.sort_unstable();
    out.dedup();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn screen(name: &str) -> Screen {
        Screen::by_name(name).unwrap_or_else(Screen::truecolor)
    }

    #[test]
    fn few_colours_give_an_exact_palette() {
        let px = [[255, 0, 0], [0, 255, 0], [255, 0, 0], [0, 0, 255]];
        let p = build(PaletteKind::Adaptive, &screen("sparc"), &px);
        assert_eq!(p.colours, vec![[0, 0, 255], [0, 255, 0], [255, 0, 0]]);
    }

    #[test]
    fn median_cut_keeps_to_the_size_and_the_levels() {
        let px: Vec<Rgb8> =
            (0..4096u32).map(|i| [(i % 256) as u8, (i / 16) as u8, (i * 7 % 256) as u8]).collect();
        let pcrt = screen("pcrt");
        let p = build(PaletteKind::Adaptive, &pcrt, &px);
        assert!(p.colours.len() <= 128 && p.colours.len() > 100, "{} entries", p.colours.len());
        let codes: Vec<u8> = (0..16).map(|l| pcrt.level_code(l)).collect();
        assert!(p.colours.iter().flatten().all(|v| codes.contains(v)));
    }

    #[test]
    fn cube_and_ramp_have_the_textbook_sizes() {
        assert_eq!(build(PaletteKind::Cube, &screen("vga"), &[]).colours.len(), 216);
        assert_eq!(build(PaletteKind::Cube, &screen("pcrt"), &[]).colours.len(), 125);
        assert_eq!(build(PaletteKind::Grey, &screen("vga"), &[]).colours.len(), 64);
        assert_eq!(build(PaletteKind::Adaptive, &screen("sparc-grey"), &[]).colours.len(), 256);
        let cube = build(PaletteKind::Cube, &screen("sparc"), &[]);
        assert_eq!(cube.colours[0], [0, 0, 0]);
        assert_eq!(cube.colours[1], [0, 0, 51]);
        assert_eq!(cube.colours[215], [255, 255, 255]);
        assert_eq!(spacing(&cube), 51.0);
    }
}
