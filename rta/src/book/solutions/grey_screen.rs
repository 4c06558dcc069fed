//! Chapter 3, exercise ②: port rta2 to a grey screen. The Sun SPARCstation 1 of
//! appendix A showed 256 greys; [`GreyScreen`] keeps, for each pixel, the level
//! `round(255 · clamp(0.299 R + 0.587 G + 0.114 B))` (the broadcast luminance weights)
//! and writes a binary PGM file (`P5`) when the frame finishes — atomically, like every
//! file rta writes.

use rta2::{Block, Flow, Frame, FrameInfo, PixelSink, SinkError};
use std::path::PathBuf;

/// A display of 256 greys that stores its frame as a PGM file.
#[derive(Clone, Debug, Default)]
pub struct GreyScreen {
    /// Where the frame goes.
    pub path: PathBuf,
    width: u32,
    /// The grey levels, row by row.
    pub grey: Vec<u8>,
}

impl GreyScreen {
    /// A screen that will store its frame at `path`.
    pub fn new(path: impl Into<PathBuf>) -> GreyScreen {
        GreyScreen { path: path.into(), ..GreyScreen::default() }
    }
}

/// The grey level of a linear pixel.
pub fn level(p: [f32; 3]) -> u8 {
    let y = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
    (y.clamp(0.0, 1.0) * 255.0).round() as u8
}

impl PixelSink for GreyScreen {
    fn begin_frame(&mut self, info: &FrameInfo) -> Result<(), SinkError> {
        self.width = info.width;
        self.grey = vec![0; (info.width * info.height) as usize];
        Ok(())
    }

    fn put_block(&mut self, b: &Block<'_>) -> Result<Flow, SinkError> {
        for dy in 0..b.height {
            for dx in 0..b.width {
                self.grey[((b.y + dy) * self.width + b.x + dx) as usize] = level(b.get(dx, dy));
            }
        }
        Ok(Flow::Continue)
    }

    fn finish_frame(&mut self, _frame: &Frame<'_>) -> Result<(), SinkError> {
        let height = self.grey.len() as u32 / self.width.max(1);
        let header = format!("P5\n{} {height}\n255\n", self.width);
        rta2::store::write_atomic(&self.path, |w| {
            w.write_all(header.as_bytes())?;
            w.write_all(&self.grey)
        })?;
        Ok(())
    }
}
