//! A display in a window (minifb, X11): the image appears tile by tile as the render
//! finishes it — in the palette's colours from the first tile when the palette is known
//! before rendering, else in true colour and then in the palette's colours once the
//! frame is done. When the image is done the window closes, unless it was asked to wait
//! (`--wait`, POV-Ray's `+P`): then it stays until Escape or Q is pressed, it is closed,
//! or the program is interrupted (Ctrl-C, SIGTERM). Closing the window (or Escape, Q)
//! while the render runs stops the render.
//!
//! `--display window:inspect` keeps the window open when the image is done, like
//! `--wait`, and hands each left click on a pixel to the program's
//! [`Setup::on_click`](crate::registry::Setup::on_click) (rta prints that pixel's ray tree,
//! `rta inspect`'s text, to standard error); minifb reports the button's state and the
//! pointer's position at each redraw, so a click is a press seen at one redraw and not at
//! the one before (a click shorter than a redraw, 40 ms while rendering and 50 ms after,
//! can be missed).
//!
//! The window is opened with [`WindowSink::open`], which fails with a readable message
//! when there is no display server, so the caller can go on without it.

use crate::image::Encoding;
use crate::palette::Palette;
use crate::registry::{DisplayEntry, OpenError};
use crate::{Block, Flow, Frame, FrameInfo, PixelSink, RenderReport, SinkError};
use minifb::{Key, MouseButton, MouseMode, Window, WindowOptions};
use std::time::{Duration, Instant};

/// The registry's entry: `--display window`.
pub const DISPLAY: DisplayEntry = DisplayEntry {
    name: "window",
    about: "a window (X11) showing the image as it renders; closes when done unless --wait",
    usage: "window[:inspect]",
    open: |options, setup| {
        options.only(&[], 1)?;
        let inspect = match options.values.first().map(String::as_str) {
            None => false,
            Some("inspect") => true,
            Some(other) => {
                return Err(OpenError::Options(format!(
                    "--display window:{other}: unknown mode; known: inspect (a click prints the pixel's ray tree)"
                )))
            }
        };
        let hold = setup.wait || inspect;
        let mut w =
            WindowSink::open(&setup.title, setup.width, setup.height, setup.encoding, hold)
                .map_err(|e| OpenError::Unavailable(e.0))?;
        w.interrupted = setup.interrupted;
        if inspect {
            w.on_click = setup.on_click;
        }
        Ok(Box::new(w))
    },
};

/// Least time between two redraws while rendering: redrawing after every tile would
/// cost more than the tiles.
const REDRAW_EVERY: Duration = Duration::from_millis(40);

/// A window showing the frame.
pub struct WindowSink<'a> {
    window: Window,
    title: String,
    width: usize,
    height: usize,
    buffer: Vec<u32>,
    encoding: Encoding,
    palette: Option<Palette>,
    hold: bool,
    /// Whether the program was interrupted: ends the wait for the window to be closed.
    pub interrupted: fn() -> bool,
    last_redraw: Instant,
    /// What a left click on pixel `(x, y)` does (`window:inspect`).
    pub on_click: Option<Box<dyn FnMut(u32, u32) + 'a>>,
    /// Whether the left button was down at the last redraw.
    was_down: bool,
}

impl<'a> WindowSink<'a> {
    /// Opens a `width × height` window titled `title`. With `hold`, finishing the frame
    /// waits until the window is closed; without, it returns at once.
    pub fn open(
        title: &str,
        width: u32,
        height: u32,
        encoding: Encoding,
        hold: bool,
    ) -> Result<WindowSink<'a>, SinkError> {
        let (w, h) = (width as usize, height as usize);
        let mut window = Window::new(title, w, h, WindowOptions::default()).map_err(|e| {
            let display = std::env::var("DISPLAY").unwrap_or_default();
            let why = if display.is_empty() {
                "DISPLAY is not set".to_string()
            } else {
                format!("DISPLAY is {display:?}")
            };
            SinkError(format!("cannot open a window ({why}): {e}"))
        })?;
        // The sink paces itself (REDRAW_EVERY); minifb's own limit would sleep in the
        // render loop.
        window.set_target_fps(0);
        let mut sink = WindowSink {
            window,
            title: title.to_owned(),
            width: w,
            height: h,
            buffer: vec![0; w * h],
            encoding,
            palette: None,
            hold,
            interrupted: || false,
            last_redraw: Instant::now(),
            on_click: None,
            was_down: false,
        };
        sink.redraw()?;
        Ok(sink)
    }

    fn redraw(&mut self) -> Result<(), SinkError> {
        self.last_redraw = Instant::now();
        if !self.window.is_open() {
            return Ok(());
        }
        self.window
            .update_with_buffer(&self.buffer, self.width, self.height)
            .map_err(|e| SinkError(format!("cannot draw in the window: {e}")))?;
        self.clicks();
        Ok(())
    }

    /// A left click seen since the last redraw goes to [`on_click`](Self::on_click).
    fn clicks(&mut self) {
        let Some(on_click) = self.on_click.as_mut() else { return };
        let down = self.window.get_mouse_down(MouseButton::Left);
        if down && !self.was_down {
            if let Some((x, y)) = self.window.get_mouse_pos(MouseMode::Discard) {
                on_click(x as u32, y as u32);
            }
        }
        self.was_down = down;
    }

    /// Whether the user closed the window or pressed Escape or Q.
    fn closed(&self) -> bool {
        !self.window.is_open()
            || self.window.is_key_down(Key::Escape)
            || self.window.is_key_down(Key::Q)
    }

    fn flow(&self) -> Flow {
        if self.closed() {
            Flow::Stop("the window was closed".to_owned())
        } else {
            Flow::Continue
        }
    }
}

/// A pixel as minifb wants it: `0x00RRGGBB`.
fn pack(c: [u8; 3]) -> u32 {
    (u32::from(c[0]) << 16) | (u32::from(c[1]) << 8) | u32::from(c[2])
}

impl PixelSink for WindowSink<'_> {
    fn begin_frame(&mut self, info: &FrameInfo) -> Result<(), SinkError> {
        if (info.width as usize, info.height as usize) != (self.width, self.height) {
            return Err(SinkError(format!(
                "the window is {}×{} but the frame is {}×{}",
                self.width, self.height, info.width, info.height
            )));
        }
        self.palette = info.palette.clone();
        self.buffer.fill(0);
        self.redraw()
    }

    fn put_block(&mut self, block: &Block<'_>) -> Result<Flow, SinkError> {
        let palette = self.palette.as_ref().zip(block.indices);
        for dy in 0..block.height {
            let row = (block.y + dy) as usize * self.width + block.x as usize;
            for dx in 0..block.width {
                let k = (dy * block.width + dx) as usize;
                let c = match palette {
                    Some((p, idx)) => p.colours[usize::from(idx[k])],
                    None => block.get(dx, dy).map(|v| self.encoding.encode(v)),
                };
                self.buffer[row + dx as usize] = pack(c);
            }
        }
        if self.last_redraw.elapsed() >= REDRAW_EVERY {
            self.redraw()?;
        }
        Ok(self.flow())
    }

    fn tick(&mut self, _progress: &RenderReport) -> Result<Flow, SinkError> {
        // Redrawing is what lets the window see its events (a close, a key).
        if self.last_redraw.elapsed() >= REDRAW_EVERY {
            self.redraw()?;
        }
        Ok(self.flow())
    }

    fn finish_frame(&mut self, frame: &Frame<'_>) -> Result<(), SinkError> {
        if let Some(image) = frame.palette_image {
            for (i, px) in self.buffer.iter_mut().enumerate().take(image.indices.len()) {
                *px = pack(image.colour(i));
            }
        }
        self.redraw()?;
        if self.hold {
            let click = if self.on_click.is_some() { "; click a pixel to inspect it" } else { "" };
            eprintln!("{}: done; Esc or Q closes the window{click}", self.title);
            self.window.set_target_fps(20);
            while !self.closed() && !(self.interrupted)() {
                self.redraw()?;
            }
        }
        Ok(())
    }
}
