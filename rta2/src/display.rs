//! RTA2 as the thesis describes it: it knows the screen, lights the pixels as they come,
//! makes the palette for the finished image, and has it stored with that palette.
//!
//! [`Display`] is itself a [`PixelSink`]: the render loop gives it blocks; it passes each
//! block on to its outputs (a window, a terminal, a file) so that they can show the image
//! progressively in true colour, keeps the frame, and when the frame is finished and
//! the screen has a palette, it builds the palette once, maps the image to it, hands
//! the palette image to every output ([`PixelSink::put_palette_image`]) and measures
//! the error against the true colours.

use crate::dither::{quality, quantise, Dither, Quality};
use crate::image::{Encoding, ImageSink};
use crate::palette::{build, IndexedImage, PaletteKind, Rgb8};
use crate::screen::Screen;
use crate::{Block, FrameInfo, PixelSink, SinkError};
use std::fmt::Write as _;

/// The screen, the palette and the outputs of one render.
pub struct Display<'a> {
    screen: Screen,
    kind: PaletteKind,
    dither: Dither,
    encoding: Encoding,
    frame: ImageSink,
    outputs: Vec<Box<dyn PixelSink + 'a>>,
    shown: Option<(IndexedImage, Quality)>,
}

impl<'a> Display<'a> {
    /// A display for `screen`, making palettes of `kind` and mapping with `dither`;
    /// `encoding` turns linear values into the 8-bit codes a palette holds.
    pub fn new(
        screen: Screen,
        kind: PaletteKind,
        dither: Dither,
        encoding: Encoding,
    ) -> Display<'a> {
        Display {
            screen,
            kind,
            dither,
            encoding,
            frame: ImageSink::new(),
            outputs: Vec::new(),
            shown: None,
        }
    }

    /// Adds an output; outputs get every call in the order they were added.
    pub fn add(&mut self, output: impl PixelSink + 'a) {
        self.outputs.push(Box::new(output));
    }

    /// The frame in true colour (linear).
    pub fn frame(&self) -> &ImageSink {
        &self.frame
    }

    /// The palette image and its error, once a palette frame is finished.
    pub fn palette_image(&self) -> Option<&(IndexedImage, Quality)> {
        self.shown.as_ref()
    }

    /// The `--stats` lines about the palette: its size, and the quantisation error
    /// against the true-colour image. Empty for a true-colour screen.
    pub fn stats_text(&self) -> String {
        let mut out = String::new();
        if let Some((img, q)) = &self.shown {
            let kind = if img.palette.grey { "grey" } else { self.kind.name() };
            let _ = writeln!(
                out,
                "palette   {}: {} entries of {} at most, {} levels per channel ({kind}, dither {})",
                self.screen.name,
                img.palette.colours.len(),
                self.screen.colours.unwrap_or(0),
                self.screen.levels,
                self.dither.name()
            );
            let _ = writeln!(
                out,
                "quantise  RMSE {:.3}  PSNR {:.2} dB  (8-bit units, against true colour; after a 5×5 blur RMSE {:.3})",
                q.rmse, q.psnr, q.blurred_rmse
            );
        }
        out
    }
}

impl PixelSink for Display<'_> {
    fn begin_frame(&mut self, info: &FrameInfo) -> Result<(), SinkError> {
        self.shown = None;
        self.frame.begin_frame(info)?;
        self.outputs.iter_mut().try_for_each(|o| o.begin_frame(info))
    }

    fn put_block(&mut self, block: &Block<'_>) -> Result<(), SinkError> {
        self.frame.put_block(block)?;
        self.outputs.iter_mut().try_for_each(|o| o.put_block(block))
    }

    fn finish_frame(&mut self) -> Result<(), SinkError> {
        if self.screen.colours.is_some() {
            let truth: Vec<Rgb8> =
                self.frame.pixels.iter().map(|p| p.map(|v| self.encoding.encode(v))).collect();
            let palette = build(self.kind, &self.screen, &truth);
            let img = quantise(&truth, self.frame.width, self.frame.height, &palette, self.dither);
            let q = quality(&truth, &img.to_rgb8(), self.frame.width, self.frame.height);
            self.outputs.iter_mut().try_for_each(|o| o.put_palette_image(&img))?;
            self.shown = Some((img, q));
        }
        self.outputs.iter_mut().try_for_each(|o| o.finish_frame())
    }

    fn put_palette_image(&mut self, image: &IndexedImage) -> Result<(), SinkError> {
        self.outputs.iter_mut().try_for_each(|o| o.put_palette_image(image))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_palette_screen_hands_its_outputs_the_palette_image() {
        struct Seen(Option<usize>);
        impl PixelSink for &mut Seen {
            fn put_block(&mut self, _: &Block<'_>) -> Result<(), SinkError> {
                Ok(())
            }
            fn put_palette_image(&mut self, image: &IndexedImage) -> Result<(), SinkError> {
                self.0 = Some(image.palette.colours.len());
                Ok(())
            }
        }
        let mut seen = Seen(None);
        let vga = Screen::by_name("vga").unwrap_or_else(Screen::truecolor);
        let mut d = Display::new(vga, PaletteKind::Cube, Dither::None, Encoding::Srgb);
        d.add(&mut seen);
        let px = [[0.5, 0.2, 0.1]; 4];
        let run = |d: &mut Display<'_>| -> Result<(), SinkError> {
            d.begin_frame(&FrameInfo { width: 2, height: 2 })?;
            d.put_block(&Block { x: 0, y: 0, width: 2, height: 2, pixels: &px })?;
            d.finish_frame()
        };
        assert!(run(&mut d).is_ok());
        assert!(d.stats_text().contains("vga: 216 entries"), "{}", d.stats_text());
        drop(d);
        assert_eq!(seen.0, Some(216));
    }
}
