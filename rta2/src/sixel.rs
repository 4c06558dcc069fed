//! A display in a Sixel terminal (DEC VT340 and its heirs: `xterm -ti vt340`, mlterm,
//! foot, WezTerm, …): true-colour pictures in the terminal, drawn block by block as the
//! render finishes them.
//!
//! Sixel (DEC, 1983) sends a picture as text: `ESC P 0;1;0 q` opens it (the `1`: pixels
//! not painted keep what the screen shows), `#N;2;R;G;B` defines colour register `N` in
//! percent, `#N` selects it, and each character from `?` to `~` paints a column of six
//! pixels, bit `k` of `c − 63` the pixel `k` rows down; `!n` repeats the next character
//! `n` times, `$` returns to the start of the six-pixel band, `-` moves to the next
//! band, and `ESC \` ends the picture.
//!
//! **The quantisation.** A terminal holds at most 256 registers, so colours are
//! quantised: each 8-bit channel (after the `--encoding`) goes to the nearest of `L`
//! evenly spaced levels, `L` = `levels` (2 to 6, default 6): the `L³`-colour cube. With
//! the default, the levels are 0, 51, 102, 153, 204 and 255, which are exactly 0, 20, …,
//! 100 percent, so what the terminal shows is `51 · round(v / 51)` for every channel `v`
//! of the stored PNG. When the frame's palette is known before rendering (a palette
//! screen with `--palette cube` or `grey`) its entries are the registers, and the image
//! file's palette image is drawn at the end; Sixel colours are whole percents, so an
//! entry `v` shows as `round(255 · round(100 · v / 255) / 100)`.
//!
//! **Drawing per block.** Every block is its own picture, drawn at the cursor's place
//! saved before it (`ESC 7` … `ESC 8`), offset to the block's place by empty bands and
//! columns; the last picture is the whole frame, after which the cursor stands below
//! it. The terminal must be tall enough for the image, or it scrolls between blocks.
//!
//! `--display sixel[:levels=2..6]`. A write error (the pipe closed) fails the display:
//! `rta` drops it with a warning and still stores the image.

use crate::image::Encoding;
use crate::palette::{Palette, Rgb8};
use crate::registry::DisplayEntry;
use crate::{Block, Flow, Frame, FrameInfo, PixelSink, SinkError};
use std::fmt::Write as _;
use std::io::Write;

/// The registry's entry: `--display sixel`.
pub const DISPLAY: DisplayEntry = DisplayEntry {
    name: "sixel",
    about: "Sixel graphics on stdout (xterm -ti vt340, mlterm, foot…), drawn block by block",
    usage: "sixel[:levels=2..6]",
    open: |options, setup| {
        options.only(&["levels"], 0)?;
        let levels = options.number("levels", 2, 6, 6)?;
        Ok(Box::new(SixelSink::new(setup.stdout, setup.encoding, levels)))
    },
};

/// A sink drawing Sixel pictures on a writer.
pub struct SixelSink<W: Write> {
    out: W,
    encoding: Encoding,
    levels: u32,
    /// The frame's palette, when known before rendering: the registers.
    palette: Option<Palette>,
}

impl<W: Write> SixelSink<W> {
    /// A sink writing to `out`, quantising to `levels` levels per channel (2 to 6).
    pub fn new(out: W, encoding: Encoding, levels: u32) -> SixelSink<W> {
        SixelSink { out, encoding, levels: levels.clamp(2, 6), palette: None }
    }

    /// The writer, given back.
    pub fn into_inner(self) -> W {
        self.out
    }

    /// The register of an 8-bit colour in the cube: `r·L² + g·L + b` of its levels.
    fn cube_register(&self, c: Rgb8) -> u8 {
        let top = self.levels - 1;
        let l = c.map(|v| (u32::from(v) * top + 127) / 255);
        (l[0] * self.levels * self.levels + l[1] * self.levels + l[2]) as u8
    }

    /// Register `n`'s colour in percent.
    fn register_percent(&self, n: u8) -> [u32; 3] {
        match &self.palette {
            Some(p) => p.colours[usize::from(n)].map(|v| (u32::from(v) * 100 + 127) / 255),
            None => {
                let (l, top) = (self.levels, self.levels - 1);
                let n = u32::from(n);
                [n / (l * l), n / l % l, n % l].map(|k| (k * 100 + top / 2) / top)
            }
        }
    }
}

/// The Sixel picture of a `width × height` block of register numbers `regs` at
/// `(x, y)` in the frame, with the colours of `percent`.
fn picture(
    x: u32,
    y: u32,
    width: u32,
    height: u32,
    regs: &[u8],
    percent: impl Fn(u8) -> [u32; 3],
) -> String {
    let mut s = String::from("\x1bP0;1;0q");
    let _ = write!(s, "\"1;1;{};{}", x + width, y + height);
    let mut used = [false; 256];
    regs.iter().for_each(|&r| used[usize::from(r)] = true);
    for n in (0..=255u8).filter(|&n| used[usize::from(n)]) {
        let [r, g, b] = percent(n);
        let _ = write!(s, "#{n};2;{r};{g};{b}");
    }
    for _ in 0..y / 6 {
        s.push('-');
    }
    let mut band = y / 6 * 6;
    while band < y + height {
        let rows = band.max(y)..(band + 6).min(y + height);
        let mut in_band = [false; 256];
        for row in rows.clone() {
            for &r in &regs[((row - y) * width) as usize..][..width as usize] {
                in_band[usize::from(r)] = true;
            }
        }
        for n in (0..=255u8).filter(|&n| in_band[usize::from(n)]) {
            let _ = write!(s, "#{n}");
            if x > 0 {
                let _ = write!(s, "!{x}?");
            }
            let column = |dx: u32| -> u8 {
                rows.clone()
                    .filter(|&row| regs[((row - y) * width + dx) as usize] == n)
                    .fold(0u8, |bits, row| bits | 1 << (row - band))
            };
            let mut dx = 0;
            while dx < width {
                let c = column(dx);
                let mut run = 1;
                while dx + run < width && column(dx + run) == c {
                    run += 1;
                }
                let ch = char::from(63 + c);
                if run > 3 {
                    let _ = write!(s, "!{run}{ch}");
                } else {
                    (0..run).for_each(|_| s.push(ch));
                }
                dx += run;
            }
            s.push('$');
        }
        s.push('-');
        band += 6;
    }
    s.push_str("\x1b\\");
    s
}

impl<W: Write> PixelSink for SixelSink<W> {
    fn begin_frame(&mut self, info: &FrameInfo) -> Result<(), SinkError> {
        self.palette = info.palette.clone().filter(|p| !p.colours.is_empty());
        Ok(())
    }

    fn put_block(&mut self, block: &Block<'_>) -> Result<Flow, SinkError> {
        let regs: Vec<u8> = match (self.palette.is_some(), block.indices) {
            (true, Some(indices)) => indices.to_vec(),
            _ => block
                .pixels
                .iter()
                .map(|p| self.cube_register(p.map(|v| self.encoding.encode(v))))
                .collect(),
        };
        let pic = picture(block.x, block.y, block.width, block.height, &regs, |n| {
            self.register_percent(n)
        });
        self.out.write_all(format!("\x1b7{pic}\x1b8").as_bytes())?;
        self.out.flush()?;
        Ok(Flow::Continue)
    }

    fn finish_frame(&mut self, frame: &Frame<'_>) -> Result<(), SinkError> {
        let image = frame.image;
        let regs: Vec<u8> = match frame.palette_image {
            Some(p) => {
                self.palette = Some(p.palette.clone());
                p.indices.clone()
            }
            None => {
                self.palette = None;
                let e = self.encoding;
                image.pixels.iter().map(|p| self.cube_register(p.map(|v| e.encode(v)))).collect()
            }
        };
        let pic = picture(0, 0, image.width, image.height, &regs, |n| self.register_percent(n));
        self.out.write_all(pic.as_bytes())?;
        self.out.write_all(b"\n")?;
        self.out.flush()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_two_colour_block_is_the_textbook_picture() {
        // A 2 × 2 block at (1, 7): row 7 is the second row of band 1 (bit 1), row 8
        // the third (bit 2). Left column black, right column white.
        let pic = picture(1, 7, 2, 2, &[0, 215, 0, 215], |n| if n == 0 { [0; 3] } else { [100; 3] });
        assert_eq!(pic, "\x1bP0;1;0q\"1;1;3;9#0;2;0;0;0#215;2;100;100;100-#0!1?E?$#215!1??E$-\x1b\\");
    }

    #[test]
    fn the_default_cube_is_whole_percents() {
        let s = SixelSink::new(Vec::new(), Encoding::Direct, 6);
        assert_eq!(s.cube_register([0, 0, 0]), 0);
        assert_eq!(s.cube_register([255, 255, 255]), 215);
        // Levels 0, 1, 3 (25 < 25.5 ≤ 26; 128 / 51 = 2.51): register 0·36 + 1·6 + 3.
        assert_eq!(s.cube_register([25, 26, 128]), 9);
        assert_eq!(s.register_percent(9), [0, 20, 60]);
        assert_eq!(s.register_percent(215), [100, 100, 100]);
    }
}
