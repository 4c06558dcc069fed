//! Example 8: porting rta2 to a new display — a line printer, one character per pixel.
//!
//! Everything a display needs is the `rta2::PixelSink` trait; this file, outside rta2,
//! is a whole display. Run: `cargo run --example 08_new_display`.

use rta2::{Block, Flow, FrameInfo, PixelSink, SinkError};

/// Characters from dark to bright. On paper light is the absence of ink, so a dark
/// pixel takes the most ink (`@`) and a white one none (a space).
pub const RAMP: &[u8] = b"@%#*+=-:. ";

/// A line printer's page: one character per pixel.
#[derive(Default)]
pub struct LinePrinter {
    width: usize,
    page: Vec<u8>,
}

/// The character for a linear pixel: its luma (Rec. 601), clamped, on the ramp.
pub fn character(p: [f32; 3]) -> u8 {
    let y = (0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]).clamp(0.0, 1.0);
    RAMP[(y * (RAMP.len() - 1) as f32).round() as usize]
}

impl PixelSink for LinePrinter {
    fn begin_frame(&mut self, info: &FrameInfo) -> Result<(), SinkError> {
        self.width = info.width as usize;
        self.page = vec![b' '; self.width * info.height as usize];
        Ok(())
    }

    fn put_block(&mut self, b: &Block<'_>) -> Result<Flow, SinkError> {
        for dy in 0..b.height {
            for dx in 0..b.width {
                self.page[(b.y + dy) as usize * self.width + (b.x + dx) as usize] =
                    character(b.get(dx, dy));
            }
        }
        Ok(Flow::Continue)
    }
}

/// Renders the default scene on the line printer and returns the page, one line a row.
pub fn print_default_scene(width: u32, height: u32) -> Result<String, rta::Error> {
    let scene = rta::scene::load(None)?;
    let model = rta1::illum::create("thesis").map_err(|e| rta::Error::Input(e.to_string()))?;
    let settings = rta::render::Settings { width, height, ..Default::default() };
    let mut printer = LinePrinter::default();
    rta::render::render(&scene, model.as_ref(), &settings, &mut printer)?;
    let lines: Vec<String> = printer
        .page
        .chunks(width as usize)
        .map(|l| String::from_utf8_lossy(l).into_owned())
        .collect();
    Ok(lines.join("\n") + "\n")
}

fn main() -> Result<(), rta::Error> {
    print!("{}", print_default_scene(78, 36)?);
    Ok(())
}
