//! A display in a window (minifb, X11): the image appears tile by tile as the render
//! finishes it, then in the palette's colours when the screen has a palette, and the
//! window stays open until it is closed (Escape or Q close it too), unless it was
//! asked to close when done.
//!
//! The window is opened with [`WindowSink::open`], which fails with a readable message
//! when there is no display server, so the caller can go on without it.

use crate::image::Encoding;
use crate::palette::IndexedImage;
use crate::{Block, FrameInfo, PixelSink, SinkError};
use minifb::{Key, Window, WindowOptions};
use std::time::{Duration, Instant};

/// Least time between two redraws while rendering: redrawing after every tile would
/// cost more than the tiles.
const REDRAW_EVERY: Duration = Duration::from_millis(40);

/// A window showing the frame.
pub struct WindowSink {
    window: Window,
    width: usize,
    height: usize,
    buffer: Vec<u32>,
    encoding: Encoding,
    hold: bool,
    last_redraw: Instant,
}

impl WindowSink {
    /// Opens a `width × height` window titled `title`. With `hold`, finishing the frame
    /// waits until the window is closed; without, it returns at once.
    pub fn open(
        title: &str,
        width: u32,
        height: u32,
        encoding: Encoding,
        hold: bool,
    ) -> Result<WindowSink, SinkError> {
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
            width: w,
            height: h,
            buffer: vec![0; w * h],
            encoding,
            hold,
            last_redraw: Instant::now(),
        };
        sink.redraw()?;
        Ok(sink)
    }

    fn redraw(&mut self) -> Result<(), SinkError> {
        self.last_redraw = Instant::now();
        if !self.window.is_open() {
            return Ok(()); // closed during the render: the render (and its file) goes on
        }
        self.window
            .update_with_buffer(&self.buffer, self.width, self.height)
            .map_err(|e| SinkError(format!("cannot draw in the window: {e}")))
    }
}

/// A pixel as minifb wants it: `0x00RRGGBB`.
fn pack(c: [u8; 3]) -> u32 {
    (u32::from(c[0]) << 16) | (u32::from(c[1]) << 8) | u32::from(c[2])
}

impl PixelSink for WindowSink {
    fn begin_frame(&mut self, info: &FrameInfo) -> Result<(), SinkError> {
        if (info.width as usize, info.height as usize) != (self.width, self.height) {
            return Err(SinkError(format!(
                "the window is {}×{} but the frame is {}×{}",
                self.width, self.height, info.width, info.height
            )));
        }
        self.buffer.fill(0);
        self.redraw()
    }

    fn put_block(&mut self, block: &Block<'_>) -> Result<(), SinkError> {
        for dy in 0..block.height {
            let row = (block.y + dy) as usize * self.width + block.x as usize;
            for dx in 0..block.width {
                self.buffer[row + dx as usize] =
                    pack(block.get(dx, dy).map(|v| self.encoding.encode(v)));
            }
        }
        if self.last_redraw.elapsed() >= REDRAW_EVERY {
            self.redraw()?;
        }
        Ok(())
    }

    fn put_palette_image(&mut self, image: &IndexedImage) -> Result<(), SinkError> {
        for (i, px) in self.buffer.iter_mut().enumerate().take(image.indices.len()) {
            *px = pack(image.colour(i));
        }
        Ok(())
    }

    fn finish_frame(&mut self) -> Result<(), SinkError> {
        self.redraw()?;
        if self.hold {
            self.window.set_target_fps(20);
            while self.window.is_open()
                && !self.window.is_key_down(Key::Escape)
                && !self.window.is_key_down(Key::Q)
            {
                self.redraw()?;
            }
        }
        Ok(())
    }
}
