//! # RTA2 — display, palette and image storage
//!
//! The thesis's module RTA2 "holds the routines that display the image from the data
//! RTA1 produces. Here the characteristics of the screen are defined, and from them the
//! colour palette is made, the image is displayed and stored on disk." It is *the module
//! to replace to port the system to other graphics hardware*.
//!
//! The boundary is one trait, [`PixelSink`]: the render loop hands it blocks of pixels
//! in plain linear RGB as they finish, and nothing else. This crate does not know what a
//! ray or a scene is (it does not depend on `rta1`).
//!
//! - [`image`] — [`ImageSink`](image::ImageSink), a sink that keeps the whole frame in
//!   memory, and the linear → 8-bit [`Encoding`](image::Encoding).
//! - [`store`] — writing PNG, EXR, PPM and HDR files atomically (temporary file + rename).
//! - [`hdr`] — the Radiance RGBE encoding of `.hdr` files.
//! - [`screen`] — the thesis's screens as profiles (`vga`, `pcrt`, `sparc`, …).
//! - [`palette`] — making the palette for an image and a screen (median cut, colour
//!   cube, grey ramp); [`dither`] — mapping pixels to it (none, Bayer, Floyd–Steinberg)
//!   and the error that costs.
//! - [`display`] — [`Display`](display::Display), RTA2 as a whole: a sink that knows
//!   the screen, feeds the outputs, makes the palette when the frame is done.
//! - [`palette_png`] — storing an image with its palette (indexed PNG).
//! - [`window`] and [`terminal`] — two displays: a window (minifb) and ANSI colour in a
//!   terminal.
//! - [`porting`] — the chapter *Porting rta2 to a new display*.
//!
//! The walkthrough (`rta::book` in `cargo doc --open -p rta`, English and Spanish) tours this
//! crate in its chapter 3, and its exercise ports it to a new display.

pub mod display;
pub mod dither;
pub mod hdr;
pub mod image;
pub mod palette;
pub mod palette_png;
pub mod porting;
pub mod screen;
pub mod store;
pub mod terminal;
pub mod window;

use std::fmt;

/// A linear RGB pixel, as the tracer computes it (no encoding, no clamping).
pub type Linear = [f32; 3];

/// What a frame is, given to [`PixelSink::begin_frame`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FrameInfo {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

/// A rectangle of finished pixels, rows top to bottom.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Block<'a> {
    /// Column of the block's left edge.
    pub x: u32,
    /// Row of the block's top edge.
    pub y: u32,
    /// Width of the block.
    pub width: u32,
    /// Height of the block.
    pub height: u32,
    /// `width × height` pixels, row by row.
    pub pixels: &'a [Linear],
}

impl Block<'_> {
    /// The pixel at `(dx, dy)` inside the block.
    pub fn get(&self, dx: u32, dy: u32) -> Linear {
        self.pixels[(dy * self.width + dx) as usize]
    }
}

/// An error from a sink: it could not show or store the frame.
#[derive(Debug)]
pub struct SinkError(pub String);

impl fmt::Display for SinkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SinkError {}

impl From<std::io::Error> for SinkError {
    fn from(e: std::io::Error) -> SinkError {
        SinkError(e.to_string())
    }
}

/// Where pixels go: a screen, a terminal, a file. The render loop calls
/// [`begin_frame`](PixelSink::begin_frame) once, [`put_block`](PixelSink::put_block)
/// for every finished block (in any order, each pixel exactly once), then
/// [`finish_frame`](PixelSink::finish_frame).
///
/// To port rta to a new display, implement `put_block`; the hooks default to doing
/// nothing.
pub trait PixelSink {
    /// Lights the pixels of one finished block.
    fn put_block(&mut self, block: &Block<'_>) -> Result<(), SinkError>;

    /// Called before the first block: set up the screen for a frame of this size.
    fn begin_frame(&mut self, _info: &FrameInfo) -> Result<(), SinkError> {
        Ok(())
    }

    /// Called after the last block: present, store or wait.
    fn finish_frame(&mut self) -> Result<(), SinkError> {
        Ok(())
    }

    /// Called after the last block and before [`finish_frame`](PixelSink::finish_frame)
    /// when the screen has a palette: the whole frame as the palette screen shows it.
    /// A display shows these colours instead of the true ones; a file stores the
    /// palette with the image. Sinks that only show true colour ignore it.
    fn put_palette_image(&mut self, _image: &palette::IndexedImage) -> Result<(), SinkError> {
        Ok(())
    }
}

impl<S: PixelSink + ?Sized> PixelSink for &mut S {
    fn put_block(&mut self, block: &Block<'_>) -> Result<(), SinkError> {
        (**self).put_block(block)
    }
    fn begin_frame(&mut self, info: &FrameInfo) -> Result<(), SinkError> {
        (**self).begin_frame(info)
    }
    fn finish_frame(&mut self) -> Result<(), SinkError> {
        (**self).finish_frame()
    }
    fn put_palette_image(&mut self, image: &palette::IndexedImage) -> Result<(), SinkError> {
        (**self).put_palette_image(image)
    }
}

impl<S: PixelSink + ?Sized> PixelSink for Box<S> {
    fn put_block(&mut self, block: &Block<'_>) -> Result<(), SinkError> {
        (**self).put_block(block)
    }
    fn begin_frame(&mut self, info: &FrameInfo) -> Result<(), SinkError> {
        (**self).begin_frame(info)
    }
    fn finish_frame(&mut self) -> Result<(), SinkError> {
        (**self).finish_frame()
    }
    fn put_palette_image(&mut self, image: &palette::IndexedImage) -> Result<(), SinkError> {
        (**self).put_palette_image(image)
    }
}

/// Several sinks fed the same blocks, in order (a window and a file, say).
pub struct Tee<'a>(pub Vec<&'a mut dyn PixelSink>);

impl PixelSink for Tee<'_> {
    fn put_block(&mut self, block: &Block<'_>) -> Result<(), SinkError> {
        self.0.iter_mut().try_for_each(|s| s.put_block(block))
    }
    fn begin_frame(&mut self, info: &FrameInfo) -> Result<(), SinkError> {
        self.0.iter_mut().try_for_each(|s| s.begin_frame(info))
    }
    fn finish_frame(&mut self) -> Result<(), SinkError> {
        self.0.iter_mut().try_for_each(|s| s.finish_frame())
    }
    fn put_palette_image(&mut self, image: &palette::IndexedImage) -> Result<(), SinkError> {
        self.0.iter_mut().try_for_each(|s| s.put_palette_image(image))
    }
}
