//! # Porting rta2 to a new display
//!
//! The thesis says of RTA2 that it is the module to replace to port the system to
//! other graphics hardware. Here the line between the ray tracer and the hardware is
//! one trait, [`PixelSink`](crate::PixelSink): `rta` renders, and hands every finished
//! block of pixels to a sink, in plain linear RGB. Nothing else crosses the line; this
//! crate does not even know what a ray is (it does not depend on `rta1`).
//!
//! ## What a display gets
//!
//! To show rta's images somewhere new — an e-ink panel, an LED matrix, a plotter, a
//! line printer — write one type and one method; the others default to doing nothing.
//! All calls come from the thread that called the render: no locking needed.
//!
//! 1. **`begin_frame`** gets a [`FrameInfo`](crate::FrameInfo) before the first block:
//!    the size; the screen (palette size, levels per channel), the palette kind, the
//!    dither and the encoding; when the palette is known before rendering (`--palette
//!    cube` or `grey`, a grey screen) the palette itself; samples per pixel, passes,
//!    tile size and count; the scene's and the model's names. `FrameInfo` is
//!    `#[non_exhaustive]`: fields will be added, with defaults, without breaking you.
//! 2. **`put_block`** (required) receives a [`Block`](crate::Block): its place (`x`,
//!    `y`), its size, `width × height` linear RGB pixels row by row, the samples per
//!    pixel they hold, and — when the palette is known — each pixel's index into it,
//!    so you can show the palette screen's look from the first block. Blocks come in
//!    any order (the render is parallel), each pixel once per pass; with
//!    `--progressive` a later block at the same place refines an earlier one.
//! 3. **`tick`** is called about every 50 ms while the render runs, blocks or not:
//!    handle window events, flush, show progress (a [`RenderReport`](crate::RenderReport)).
//! 4. **`finish_frame`** runs after the last block with the [`Frame`](crate::Frame): the
//!    whole image the render loop assembled (no need to keep your own copy), the palette
//!    image when the user chose a palette screen (`--screen vga`, …: show those colours
//!    instead of the true ones), and the report (rays, time). Present, store, wait for a
//!    key, restore the text mode.
//! 5. **`abort_frame`** runs instead of `finish_frame` when the render stops early, once,
//!    with the reason ([`Abort`](crate::Abort)) and how far it got: say so, close.
//!
//! Values are linear and unclamped (1.0 is the white a lamp of intensity 1 gives a
//! white diffuse surface); [`Encoding`](crate::image::Encoding) turns them into the 8-bit
//! codes a screen wants.
//!
//! ## How it stops the render
//!
//! `put_block` and `tick` answer [`Flow`](crate::Flow): `Flow::Continue`, or
//! `Flow::Stop(reason)` — the user closed the window, say. An error
//! ([`SinkError`](crate::SinkError)) stops the render too. Either way the render loop
//! stops its workers within the tile each is tracing and calls `abort_frame` on the
//! sink once; so do Ctrl-C and SIGTERM. Stopping exits `rta` with code 130 (143 for
//! SIGTERM), a failure with 1.
//!
//! ## A whole display
//!
//! A line printer that prints a character per pixel, darker ink for brighter light:
//!
//! ```
//! use rta2::{Block, Flow, Frame, FrameInfo, PixelSink, RenderReport, SinkError};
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
//!     fn put_block(&mut self, b: &Block<'_>) -> Result<Flow, SinkError> {
//!         for dy in 0..b.height {
//!             for dx in 0..b.width {
//!                 let [r, g, bl] = b.get(dx, dy);
//!                 let y = (0.299 * r + 0.587 * g + 0.114 * bl).clamp(0.0, 1.0);
//!                 let i = (y * (RAMP.len() - 1) as f32).round() as usize;
//!                 self.page[(b.y + dy) as usize * self.width + (b.x + dx) as usize] = RAMP[i];
//!             }
//!         }
//!         Ok(Flow::Continue)
//!     }
//! }
//!
//! // The render loop would do this; here two blocks by hand, the second one first.
//! let mut lp = LinePrinter::default();
//! lp.begin_frame(&FrameInfo::new(2, 1))?;
//! let _ = lp.put_block(&Block::new(1, 0, 1, 1, &[[1.0, 1.0, 1.0]]))?;
//! let _ = lp.put_block(&Block::new(0, 0, 1, 1, &[[0.0, 0.0, 0.0]]))?;
//! let image = rta2::image::ImageSink::new();
//! lp.finish_frame(&Frame::new(&image, &RenderReport::default()))?;
//! assert_eq!(lp.page, b" @");
//! # Ok::<(), SinkError>(())
//! ```
//!
//! A display that needs only blocks can be a closure: `rta2::FnSink(|b: &Block<'_>| {
//! …; Ok(Flow::Continue) })` (see [`FnSink`](crate::FnSink)).
//!
//! The same display, rendering the default scene through `rta`'s render loop, is the
//! example `rta/examples/08_new_display.rs` (`cargo run --example 08_new_display`), 50
//! lines, outside this crate; the test suite builds and runs it. The displays in this
//! crate are written the same way: [`window`](crate::window) (minifb),
//! [`terminal`](crate::terminal) (ANSI half blocks), [`sixel`](crate::sixel) (Sixel
//! graphics, block by block), [`web`](crate::web) (a self-reloading page), and
//! [`store::FileSink`](crate::store::FileSink) for files.
//!
//! ## The `Display` wrapping
//!
//! In `rta`, a display is not called by the render loop directly: it is a live output
//! of [`Display`](crate::display::Display), RTA2 as a whole, which knows the screen. It
//! fills the screen, palette, dither and encoding into the `FrameInfo`, adds the
//! palette indices to each block when the palette is known, builds the palette image
//! when the frame is done, and stores the image file first. When a live display fails
//! (a closed pipe: `rta render --display sixel | head -c 100`), `Display` drops it with
//! a one-line warning naming it and the render goes on; the image file is still
//! stored. Only the file's failure fails the render. A `Flow::Stop` from a live display
//! stops the render.
//!
//! ## Plugging it into the `rta` program
//!
//! 1. Put the display in a file of this crate, `rta2/src/NAME.rs`, with its registry
//!    entry beside its code (see [`registry`](crate::registry)):
//!    ```text
//!    pub const DISPLAY: DisplayEntry = DisplayEntry {
//!        name: "NAME", about: "one line", usage: "NAME[:key=VALUE]",
//!        open: |options, setup| { options.only(&["key"], 0)?; Ok(Box::new(MySink::new(setup))) },
//!    };
//!    ```
//!    `open` parses the options of `--display NAME:OPTIONS` ([`Options`](crate::registry::Options):
//!    a bad one is [`OpenError::Options`](crate::registry::OpenError), exit 2) and gets a
//!    [`Setup`](crate::registry::Setup): size, encoding, title, `--wait`, whether the
//!    user interrupted, and the program's stdout.
//! 2. Add `NAME` to the one line `registry::displays!(…)` in `rta2/src/lib.rs`.
//!
//! That is all: `rta render --display NAME` and `rta displays` read the table;
//! `rta/src/cli.rs` needs no edit.
//!
//! ## The tests (and CI)
//!
//! Every display ships with a test that renders through it and checks what it showed
//! against the stored image, pixel by pixel (the Sixel stream is decoded back, the web
//! page's frame read back; `tests/display_flow.rs`), and every example is built and run
//! by the test suite (`tests/display.rs` runs example 08). A test that needs a system
//! program (Xvfb for the window) asks for it with `tests/support.rs`'s `peer`: it
//! prints `skipped: …` and passes where the program is missing, and fails under
//! `RTA_REQUIRE_PEERS=1`, which `.ci/run` sets after installing the program, so CI runs
//! it. Run them with `cargo test --release -p rta-tests -- display`.
