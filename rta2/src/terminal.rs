//! A display in the terminal: ANSI colour, two pixels per character cell.
//!
//! Each cell is the upper half block `▀` (U+2580) with the foreground colour set to
//! the upper pixel and the background to the lower one, so an 80-column terminal shows
//! 80 × 2·rows pixels. Rows end with a reset, `ESC[0m`. Two colour modes:
//!
//! - truecolour — `ESC[38;2;R;G;B;48;2;R;G;Bm`, the exact 8-bit colours;
//! - 256 colours — `ESC[38;5;N;48;5;Mm`, `N` the nearest entry of xterm's 256-colour
//!   palette: the 6 × 6 × 6 cube 16–231 (levels 0, 95, 135, 175, 215, 255) or the grey
//!   ramp 232–255 (8, 18, …, 238). Entries 0–15 follow the terminal's theme and are
//!   not used.
//!
//! An image wider than the terminal is shrunk by a whole factor (box average of the
//! 8-bit colours) to fit. The image is drawn when the frame is finished, in the
//! palette's colours when the screen has one.
//!
//! `--display terminal[:colors=truecolor|256][,columns=N]`: the colour mode defaults to
//! what [`Colours::detect`] finds, the width to `COLUMNS` (else 80).

use crate::image::Encoding;
use crate::palette::Rgb8;
use crate::registry::DisplayEntry;
use crate::{Block, Flow, Frame, PixelSink, SinkError};
use std::io::Write;

/// The registry's entry: `--display terminal`.
pub const DISPLAY: DisplayEntry = DisplayEntry {
    name: "terminal",
    about: "ANSI colour half blocks on stdout, drawn when the image is done",
    usage: "terminal[:colors=truecolor|256][,columns=N]",
    open: |options, setup| {
        options.only(&["colors", "columns"], 0)?;
        let colours = match options.get("colors") {
            None => Colours::detect(),
            Some("truecolor") => Colours::Truecolor,
            Some("256") => Colours::Xterm256,
            Some(other) => {
                return Err(options.error(&format!("colors={other}: expected truecolor or 256")))
            }
        };
        let columns = options.number("columns", 1, 100_000, columns_from_env())?;
        Ok(Box::new(TerminalSink::new(setup.stdout, colours, setup.encoding, columns)))
    },
};

/// How colours are written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Colours {
    /// 24-bit `38;2;R;G;B` sequences.
    Truecolor,
    /// xterm's 256-colour `38;5;N` sequences.
    Xterm256,
}

impl Colours {
    /// What the environment says the terminal can do: truecolour when `COLORTERM` is
    /// `truecolor` or `24bit` (the convention terminals follow), 256 colours otherwise.
    pub fn detect() -> Colours {
        match std::env::var("COLORTERM").as_deref() {
            Ok("truecolor") | Ok("24bit") => Colours::Truecolor,
            _ => Colours::Xterm256,
        }
    }
}

/// A sink drawing the finished frame as ANSI half blocks on a writer.
pub struct TerminalSink<W: Write> {
    out: W,
    colours: Colours,
    encoding: Encoding,
    columns: u32,
}

impl<W: Write> TerminalSink<W> {
    /// A terminal sink writing to `out`, at most `columns` cells wide.
    pub fn new(out: W, colours: Colours, encoding: Encoding, columns: u32) -> TerminalSink<W> {
        TerminalSink { out, colours, encoding, columns: columns.max(1) }
    }

    /// The writer, given back.
    pub fn into_inner(self) -> W {
        self.out
    }
}

/// The terminal's width: `COLUMNS` when set, else 80.
pub fn columns_from_env() -> u32 {
    std::env::var("COLUMNS")
        .ok()
        .and_then(|c| c.trim().parse().ok())
        .filter(|&c| c > 0)
        .unwrap_or(80)
}

/// The xterm 256-colour index nearest to `c` (cube 16–231 or grey 232–255; on a tie
/// the lower index).
pub fn xterm256(c: Rgb8) -> u8 {
    const LEVELS: [i32; 6] = [0, 95, 135, 175, 215, 255];
    let d2 = |a: [i32; 3]| -> i32 { (0..3).map(|k| (a[k] - i32::from(c[k])).pow(2)).sum() };
    // The cube's distance is a sum over channels, so each channel takes its nearest level.
    let idx = c.map(|v| (0..6).min_by_key(|&i| (LEVELS[i] - i32::from(v)).abs()).unwrap_or(0));
    let cube = [LEVELS[idx[0]], LEVELS[idx[1]], LEVELS[idx[2]]];
    let g = (0..24).min_by_key(|&g| d2([8 + 10 * g; 3])).unwrap_or(0);
    if d2([8 + 10 * g; 3]) < d2(cube) {
        232 + g as u8
    } else {
        16 + (36 * idx[0] + 6 * idx[1] + idx[2]) as u8
    }
}

/// The ANSI text for an image of `width × height` 8-bit pixels, at most `columns` wide.
pub fn render_text(
    pixels: &[Rgb8],
    width: u32,
    height: u32,
    colours: Colours,
    columns: u32,
) -> String {
    let f = width.div_ceil(columns.max(1)).max(1) as usize;
    let (w, h) = (width as usize, height as usize);
    let (cw, ch) = (w.div_ceil(f), h.div_ceil(f));
    let cell = |cx: usize, cy: usize| -> Rgb8 {
        let mut s = [0u32; 3];
        let mut n = 0u32;
        for y in cy * f..((cy + 1) * f).min(h) {
            for x in cx * f..((cx + 1) * f).min(w) {
                let p = pixels[y * w + x];
                for k in 0..3 {
                    s[k] += u32::from(p[k]);
                }
                n += 1;
            }
        }
        s.map(|v| ((v + n / 2) / n.max(1)) as u8)
    };
    let code = |c: Rgb8, layer: u8| -> String {
        match colours {
            Colours::Truecolor => format!("{layer}8;2;{};{};{}", c[0], c[1], c[2]),
            Colours::Xterm256 => format!("{layer}8;5;{}", xterm256(c)),
        }
    };
    let mut out = String::new();
    for row in (0..ch).step_by(2) {
        for cx in 0..cw {
            let top = code(cell(cx, row), 3);
            let bottom = if row + 1 < ch { code(cell(cx, row + 1), 4) } else { "49".to_string() };
            out.push_str(&format!("\x1b[{top};{bottom}m\u{2580}"));
        }
        out.push_str("\x1b[0m\n");
    }
    out
}

impl<W: Write> PixelSink for TerminalSink<W> {
    fn put_block(&mut self, _block: &Block<'_>) -> Result<Flow, SinkError> {
        Ok(Flow::Continue)
    }

    fn finish_frame(&mut self, frame: &Frame<'_>) -> Result<(), SinkError> {
        let image = frame.image;
        let pixels = match frame.palette_image {
            Some(p) => p.to_rgb8(),
            None => image.pixels.iter().map(|p| p.map(|v| self.encoding.encode(v))).collect(),
        };
        let text = render_text(&pixels, image.width, image.height, self.colours, self.columns);
        self.out.write_all(text.as_bytes())?;
        self.out.flush()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xterm_indices_of_known_colours() {
        assert_eq!(xterm256([0, 0, 0]), 16);
        assert_eq!(xterm256([255, 255, 255]), 231);
        assert_eq!(xterm256([255, 0, 0]), 196);
        assert_eq!(xterm256([0, 95, 255]), 16 + 6 + 5);
        assert_eq!(xterm256([128, 128, 128]), 244); // 8 + 10·12 = 128 exactly
        assert_eq!(xterm256([238, 238, 238]), 255);
    }

    #[test]
    fn half_blocks_pair_rows_and_an_odd_row_keeps_the_default_background() {
        let px = [[255, 0, 0], [0, 0, 255], [1, 2, 3]];
        let t = render_text(&px, 1, 3, Colours::Truecolor, 80);
        assert_eq!(
            t,
            "\x1b[38;2;255;0;0;48;2;0;0;255m\u{2580}\x1b[0m\n\x1b[38;2;1;2;3;49m\u{2580}\x1b[0m\n"
        );
    }

    #[test]
    fn a_wide_image_is_shrunk_to_the_columns() {
        let px = [[0, 0, 0], [200, 100, 50], [10, 10, 10], [10, 10, 10]];
        let t = render_text(&px, 4, 1, Colours::Truecolor, 2);
        assert_eq!(t, "\x1b[38;2;100;50;25;49m\u{2580}\x1b[38;2;10;10;10;49m\u{2580}\x1b[0m\n");
    }
}
