//! # RTA2 — display, palette and image storage
//!
//! The thesis's module RTA2 "holds the routines that display the image from the data
//! RTA1 produces. Here the characteristics of the screen are defined, and from them the
//! colour palette is made, the image is displayed and stored on disk." It is *the module
//! to replace to port the system to other graphics hardware*.
//!
//! The boundary is one trait, [`PixelSink`]: the render loop tells it what the frame is
//! ([`FrameInfo`]), hands it blocks of pixels in plain linear RGB as they finish, calls
//! it now and then while none arrives ([`PixelSink::tick`]), and gives it the assembled
//! frame at the end ([`Frame`]) — or the reason the render stopped ([`Abort`]). Each
//! call can ask the render to stop ([`Flow`]). This crate does not know what a ray or a
//! scene is (it does not depend on `rta1`).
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
//! - [`registry`] — the displays `--display NAME[:OPTIONS]` can name, one entry beside
//!   each display's code: [`window`] (minifb), [`terminal`] (ANSI colour), [`sixel`]
//!   (Sixel graphics in a terminal) and [`web`] (a self-reloading page for a headless
//!   server).
//! - [`porting`] — the chapter *Porting rta2 to a new display*.
//!
//! The walkthrough (`rta::book` in `cargo doc --open -p rta`, English and Spanish) tours this
//! crate in its chapter 3, and its exercise ports it to a new display.

pub mod display;
pub mod dither;
pub mod exposure;
pub mod hdr;
pub mod image;
pub mod palette;
pub mod palette_png;
pub mod porting;
pub mod registry;
pub mod screen;
pub mod store;

// The displays `--display` can name: one file each, and its name here (see `registry`).
registry::displays!(window, terminal, sixel, web);

use std::fmt;
use std::time::Duration;

/// A linear RGB pixel, as the tracer computes it (no encoding, no clamping).
pub type Linear = [f32; 3];

/// What a frame is, given to [`PixelSink::begin_frame`]: its size, how it is rendered
/// and, when the user chose a palette screen, the screen and — if it is known before the
/// first pixel (a colour cube, a grey ramp) — the palette itself, so that a display can
/// show the screen's look from the first block.
///
/// Built with [`FrameInfo::new`] and then its fields set; new fields may come, with
/// defaults, without breaking a display (`#[non_exhaustive]`).
#[derive(Clone, Debug, Default, PartialEq)]
#[non_exhaustive]
pub struct FrameInfo {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The screen the image is shown on (its palette size and levels per channel);
    /// [`Screen::truecolor`](screen::Screen::truecolor) when none was chosen.
    pub screen: screen::Screen,
    /// How the palette is made, when the screen has one.
    pub palette_kind: palette::PaletteKind,
    /// The palette, when it is known before rendering (cube, grey ramp, a grey
    /// screen); an adaptive palette is made from the finished image and is `None` here.
    /// When it is known, every block carries its pixels' indices into it
    /// ([`Block::indices`]).
    pub palette: Option<palette::Palette>,
    /// How pixels are mapped to the palette.
    pub dither: dither::Dither,
    /// How linear values become 8-bit codes.
    pub encoding: image::Encoding,
    /// Samples per pixel of the finished image.
    pub spp: u32,
    /// Passes over the whole image: 1 for a render tile by tile; more when the image is
    /// refined progressively, each pass adding samples to every pixel
    /// ([`Block::samples`] says how many a block holds so far).
    pub passes: u32,
    /// Side of a square tile, in pixels (blocks are at most this size).
    pub tile: u32,
    /// Tiles in the image (blocks per pass).
    pub tiles: u32,
    /// The scene's name, for a title.
    pub scene: String,
    /// The illumination model's name.
    pub model: String,
    /// Channels stored beside the colour (image layers, `--aov`), by their EXR names
    /// (`ambient.R`, `depth.Y`); every block carries their values ([`Block::extra`]).
    /// Empty for a plain image.
    pub extra_channels: Vec<String>,
}

impl FrameInfo {
    /// A `width × height` frame of one sample per pixel, one pass of one tile, on a
    /// true-colour screen.
    pub fn new(width: u32, height: u32) -> FrameInfo {
        FrameInfo {
            width,
            height,
            screen: screen::Screen::truecolor(),
            spp: 1,
            passes: 1,
            tile: width.max(height).max(1),
            tiles: 1,
            ..FrameInfo::default()
        }
    }
}

/// A rectangle of finished pixels, rows top to bottom.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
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
    /// Samples per pixel these values are the mean of: [`FrameInfo::spp`] for a final
    /// block, fewer for a pass of a progressive render (a later block at the same place
    /// replaces it).
    pub samples: u32,
    /// When the frame's palette is known ([`FrameInfo::palette`]): each pixel's index
    /// into it, as the palette screen shows the block.
    pub indices: Option<&'a [u8]>,
    /// The values of [`FrameInfo::extra_channels`], pixel after pixel (each pixel's
    /// channels together, in their order); empty when the frame has none.
    pub extra: &'a [f32],
}

impl<'a> Block<'a> {
    /// A final block of `width × height` `pixels` at `(x, y)`, without indices.
    pub fn new(x: u32, y: u32, width: u32, height: u32, pixels: &'a [Linear]) -> Block<'a> {
        Block { x, y, width, height, pixels, samples: 0, indices: None, extra: &[] }
    }

    /// The pixel at `(dx, dy)` inside the block.
    pub fn get(&self, dx: u32, dy: u32) -> Linear {
        self.pixels[(dy * self.width + dx) as usize]
    }
}

/// What a sink answers the render loop: go on, or stop the render (and why).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
#[must_use]
pub enum Flow {
    /// Go on rendering.
    #[default]
    Continue,
    /// Stop the render: the workers stop within one tile each, and every sink gets
    /// [`PixelSink::abort_frame`] with this reason.
    Stop(String),
}

/// Why a frame was not finished, given to [`PixelSink::abort_frame`].
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Abort {
    /// A sink asked to stop ([`Flow::Stop`]): its reason.
    Stopped(String),
    /// A sink failed: its error.
    Failed(String),
    /// The user interrupted the render (Ctrl-C, SIGTERM).
    Interrupted,
}

impl fmt::Display for Abort {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Abort::Stopped(why) => write!(f, "stopped: {why}"),
            Abort::Failed(why) => write!(f, "failed: {why}"),
            Abort::Interrupted => f.write_str("interrupted"),
        }
    }
}

/// How far the render has got: given to [`PixelSink::tick`], to
/// [`PixelSink::abort_frame`] and, in the [`Frame`], to [`PixelSink::finish_frame`].
#[derive(Clone, Debug, Default, PartialEq)]
#[non_exhaustive]
pub struct RenderReport {
    /// Blocks handed to the sinks so far.
    pub blocks: u64,
    /// Blocks the whole render hands over (tiles × passes).
    pub blocks_total: u64,
    /// Tiles the workers traced, counting those finished after a stop and not shown.
    pub tiles_traced: u64,
    /// Rays traced so far (all kinds).
    pub rays: u64,
    /// Time since the first tile was started.
    pub elapsed: Duration,
    /// Worker threads.
    pub threads: usize,
}

impl RenderReport {
    /// The fraction of the blocks handed over, 0 to 1.
    pub fn fraction(&self) -> f64 {
        if self.blocks_total == 0 {
            0.0
        } else {
            self.blocks as f64 / self.blocks_total as f64
        }
    }
}

/// The finished frame, given to [`PixelSink::finish_frame`]: the image assembled by the
/// render loop (no sink needs its own copy), the palette image when the screen has a
/// palette, and the render's report.
#[derive(Clone, Copy, Debug)]
#[non_exhaustive]
pub struct Frame<'a> {
    /// The whole image in linear RGB.
    pub image: &'a image::ImageSink,
    /// The frame as the palette screen shows it (palette and indices), when the screen
    /// has a palette: a display shows these colours, a file stores the palette.
    pub palette_image: Option<&'a palette::IndexedImage>,
    /// Rays, times and blocks.
    pub report: &'a RenderReport,
}

impl<'a> Frame<'a> {
    /// The frame `image` with its `report`, without a palette image.
    pub fn new(image: &'a image::ImageSink, report: &'a RenderReport) -> Frame<'a> {
        Frame { image, palette_image: None, report }
    }

    /// The same frame with its palette image.
    pub fn with_palette_image(self, palette_image: &'a palette::IndexedImage) -> Frame<'a> {
        Frame { palette_image: Some(palette_image), ..self }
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
/// for every finished block (in any order, each pixel exactly once per pass),
/// [`tick`](PixelSink::tick) about every 50 ms, then either
/// [`finish_frame`](PixelSink::finish_frame) with the whole frame or, when the render
/// stopped, [`abort_frame`](PixelSink::abort_frame) with the reason. All calls come from
/// the thread that called the render: no locking needed.
///
/// `put_block` and `tick` answer [`Flow`]: [`Flow::Stop`] stops the render within one
/// tile per worker; an error stops it too, and is the render's error.
///
/// To port rta to a new display, implement `put_block`; the hooks default to doing
/// nothing.
pub trait PixelSink {
    /// Lights the pixels of one finished block.
    fn put_block(&mut self, block: &Block<'_>) -> Result<Flow, SinkError>;

    /// Called before the first block: set up the screen for this frame.
    fn begin_frame(&mut self, _info: &FrameInfo) -> Result<(), SinkError> {
        Ok(())
    }

    /// Called about every 50 ms while the render runs, blocks or not: handle window
    /// events, flush, show progress.
    fn tick(&mut self, _progress: &RenderReport) -> Result<Flow, SinkError> {
        Ok(Flow::Continue)
    }

    /// Called after the last block with the assembled frame: present, store or wait.
    fn finish_frame(&mut self, _frame: &Frame<'_>) -> Result<(), SinkError> {
        Ok(())
    }

    /// Called instead of [`finish_frame`](PixelSink::finish_frame) when the render
    /// stopped before its end, once, with the reason and how far it got: say so, close.
    fn abort_frame(&mut self, _reason: &Abort, _progress: &RenderReport) {}
}

impl<S: PixelSink + ?Sized> PixelSink for &mut S {
    fn put_block(&mut self, block: &Block<'_>) -> Result<Flow, SinkError> {
        (**self).put_block(block)
    }
    fn begin_frame(&mut self, info: &FrameInfo) -> Result<(), SinkError> {
        (**self).begin_frame(info)
    }
    fn tick(&mut self, progress: &RenderReport) -> Result<Flow, SinkError> {
        (**self).tick(progress)
    }
    fn finish_frame(&mut self, frame: &Frame<'_>) -> Result<(), SinkError> {
        (**self).finish_frame(frame)
    }
    fn abort_frame(&mut self, reason: &Abort, progress: &RenderReport) {
        (**self).abort_frame(reason, progress)
    }
}

impl<S: PixelSink + ?Sized> PixelSink for Box<S> {
    fn put_block(&mut self, block: &Block<'_>) -> Result<Flow, SinkError> {
        (**self).put_block(block)
    }
    fn begin_frame(&mut self, info: &FrameInfo) -> Result<(), SinkError> {
        (**self).begin_frame(info)
    }
    fn tick(&mut self, progress: &RenderReport) -> Result<Flow, SinkError> {
        (**self).tick(progress)
    }
    fn finish_frame(&mut self, frame: &Frame<'_>) -> Result<(), SinkError> {
        (**self).finish_frame(frame)
    }
    fn abort_frame(&mut self, reason: &Abort, progress: &RenderReport) {
        (**self).abort_frame(reason, progress)
    }
}

/// A display that is one closure, called with every block: a port in a few lines.
///
/// ```
/// use rta2::{Block, Flow, FnSink, PixelSink};
///
/// let mut lit = 0;
/// let mut sink = FnSink(|b: &Block<'_>| {
///     lit += b.pixels.len();
///     Ok(Flow::Continue)
/// });
/// let px = [[1.0, 0.5, 0.0]; 6];
/// let _ = sink.put_block(&Block::new(0, 0, 3, 2, &px))?;
/// drop(sink);
/// assert_eq!(lit, 6);
/// # Ok::<(), rta2::SinkError>(())
/// ```
pub struct FnSink<F>(pub F);

impl<F> PixelSink for FnSink<F>
where
    F: FnMut(&Block<'_>) -> Result<Flow, SinkError>,
{
    fn put_block(&mut self, block: &Block<'_>) -> Result<Flow, SinkError> {
        (self.0)(block)
    }
}

/// Several sinks fed the same calls, in order (a window and a file, say). The first
/// [`Flow::Stop`] or error of any of them is the answer.
pub struct Tee<'a>(pub Vec<&'a mut dyn PixelSink>);

impl PixelSink for Tee<'_> {
    fn put_block(&mut self, block: &Block<'_>) -> Result<Flow, SinkError> {
        first_stop(self.0.iter_mut().map(|s| s.put_block(block)))
    }
    fn begin_frame(&mut self, info: &FrameInfo) -> Result<(), SinkError> {
        self.0.iter_mut().try_for_each(|s| s.begin_frame(info))
    }
    fn tick(&mut self, progress: &RenderReport) -> Result<Flow, SinkError> {
        first_stop(self.0.iter_mut().map(|s| s.tick(progress)))
    }
    fn finish_frame(&mut self, frame: &Frame<'_>) -> Result<(), SinkError> {
        self.0.iter_mut().try_for_each(|s| s.finish_frame(frame))
    }
    fn abort_frame(&mut self, reason: &Abort, progress: &RenderReport) {
        self.0.iter_mut().for_each(|s| s.abort_frame(reason, progress))
    }
}

/// Every answer taken (each sink gets the call), the first error or stop kept.
fn first_stop(answers: impl Iterator<Item = Result<Flow, SinkError>>) -> Result<Flow, SinkError> {
    let mut out = Ok(Flow::Continue);
    for a in answers {
        if matches!(out, Ok(Flow::Continue)) {
            out = a;
        }
    }
    out
}
