//! # Porting rta2 to a new display
//!
//! The thesis says of RTA2 that it is the module to replace to port the system to
//! other graphics hardware. Here the line between the ray tracer and the hardware is
//! one trait, [`PixelSink`](crate::PixelSink): `rta` renders, and hands every finished
//! block of pixels to a sink, in plain linear RGB. Nothing else crosses the line; this
//! crate does not even know what a ray is (it does not depend on `rta1`).
//!
//! To show rta's images somewhere new — an e-ink panel, an LED matrix, a plotter, a
//! line printer — write one type and one method:
//!
//! 1. **`put_block`** (required) receives a [`Block`](crate::Block): its place
//!    (`x`, `y`), its size, and `width × height` linear RGB pixels, row by row. Blocks
//!    come in any order (the render is parallel), each pixel exactly once, all on the
//!    thread that called the render: no locking needed.
//! 2. **`begin_frame`** (optional) gets the frame's size before the first block:
//!    allocate, clear the screen, set the graphics mode.
//! 3. **`finish_frame`** (optional) runs after the last block: present, store, wait for
//!    a key, restore the text mode.
//! 4. **`put_palette_image`** (optional) comes before `finish_frame` when the user chose
//!    a palette screen (`--screen vga`, …): the frame as that screen shows it, palette
//!    and indices. Ignore it to show true colour.
//!
//! Values are linear and unclamped (1.0 is the white a lamp of intensity 1 gives a
//! white diffuse surface); [`Encoding`](crate::image::Encoding) turns them into the 8-bit
//! codes a screen wants. Return a [`SinkError`](crate::SinkError) when the device fails:
//! the render stops and `rta` reports it with exit code 1.
//!
//! A whole display, a line printer that prints a character per pixel, darker ink for
//! brighter light:
//!
//! ```
//! use rta2::{Block, FrameInfo, PixelSink, SinkError};
//!
//! /// Characters from dark to bright.
//! const RAMP: &[u8] = b" .:-=+*#%@";
//!
//! #[derive(Default)]
//! struct LinePrinter { width: usize, page: Vec<u8> }
//!
//! impl PixelSink for LinePrinter {
//!     fn begin_frame(&mut self, info: &FrameInfo) -> Result<(), SinkError> {
//!         self.width = info.width as usize;
//!         self.page = vec![b' '; self.width * info.height as usize];
//!         Ok(())
//!     }
//!     fn put_block(&mut self, b: &Block<'_>) -> Result<(), SinkError> {
//!         for dy in 0..b.height {
//!             for dx in 0..b.width {
//!                 let [r, g, bl] = b.get(dx, dy);
//!                 let y = (0.299 * r + 0.587 * g + 0.114 * bl).clamp(0.0, 1.0);
//!                 let i = (y * (RAMP.len() - 1) as f32).round() as usize;
//!                 self.page[(b.y + dy) as usize * self.width + (b.x + dx) as usize] = RAMP[i];
//!             }
//!         }
//!         Ok(())
//!     }
//! }
//!
//! // The render loop would do this; here two blocks by hand, the second one first.
//! let mut lp = LinePrinter::default();
//! lp.begin_frame(&FrameInfo { width: 2, height: 1 })?;
//! lp.put_block(&Block { x: 1, y: 0, width: 1, height: 1, pixels: &[[1.0, 1.0, 1.0]] })?;
//! lp.put_block(&Block { x: 0, y: 0, width: 1, height: 1, pixels: &[[0.0, 0.0, 0.0]] })?;
//! lp.finish_frame()?;
//! assert_eq!(lp.page, b" @");
//! # Ok::<(), SinkError>(())
//! ```
//!
//! The same display, rendering the default scene through `rta`'s render loop, is the
//! example `rta/examples/08_new_display.rs` (`cargo run --example 08_new_display`), 50
//! lines, outside this crate; the test suite builds and runs it. The displays in this
//! crate are written the same way: [`window`](crate::window) (minifb) in about 150
//! lines, [`terminal`](crate::terminal) (ANSI half blocks), and
//! [`store::FileSink`](crate::store::FileSink) for files.
//!
//! To plug a new display into the `rta` program itself, add it to the `--display`
//! choices in `rta/src/cli.rs` and `rta/src/display.rs`; to give it a palette, give
//! it a [`Screen`](crate::screen::Screen) profile and let
//! [`Display`](crate::display::Display) call `put_palette_image`.
