//! A display for a headless server: a web page that shows the render as it goes.
//!
//! `--display web:DIR` writes `DIR/frame.png`, the frame so far (tiles not yet rendered
//! are black), and `DIR/index.html`, a page showing it with the render's progress that
//! reloads itself every second while the render runs. Both are rewritten at most every
//! half second, each atomically (a temporary file and a rename), the frame before the
//! page, so a browser or a web server pointed at `DIR` never reads half a file. When the
//! render ends the page stops reloading and says "done" (the frame is then the stored
//! image: the palette image on a palette screen), or says why the render stopped.
//!
//! Colours follow [`Block::indices`] when the palette is known before rendering, so the
//! page shows the palette screen's look from the first tile.

use crate::image::Encoding;
use crate::palette::{Palette, Rgb8};
use crate::registry::{DisplayEntry, OpenError};
use crate::store::write_atomic;
use crate::{Abort, Block, Flow, Frame, FrameInfo, PixelSink, RenderReport, SinkError};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The registry's entry: `--display web:DIR`.
pub const DISPLAY: DisplayEntry = DisplayEntry {
    name: "web",
    about: "DIR/index.html showing DIR/frame.png, reloading itself while the render runs",
    usage: "web:DIR",
    open: |options, setup| {
        options.only(&[], 1)?;
        let Some(dir) = options.values.first() else {
            return Err(options.error("expected web:DIR, the directory for the page"));
        };
        let sink = WebSink::new(dir, &setup.title, setup.encoding).map_err(|e| {
            OpenError::Unavailable(format!("cannot write the web page in {dir}: {e}"))
        })?;
        Ok(Box::new(sink))
    },
};

/// Least time between two writes of the page.
const WRITE_EVERY: Duration = Duration::from_millis(500);

/// A sink writing a self-reloading page and the current frame to a directory.
pub struct WebSink {
    dir: PathBuf,
    title: String,
    encoding: Encoding,
    width: u32,
    height: u32,
    shown: Vec<Rgb8>,
    palette: Option<Palette>,
    about: String,
    /// Writes so far: the frame's address changes each time, so browsers do not show a
    /// cached one.
    writes: u64,
    last_write: Option<Instant>,
    dirty: bool,
}

impl WebSink {
    /// A sink writing to `dir` (created if missing).
    pub fn new(dir: impl AsRef<Path>, title: &str, encoding: Encoding) -> std::io::Result<WebSink> {
        let dir = dir.as_ref().to_path_buf();
        std::fs::create_dir_all(&dir)?;
        Ok(WebSink {
            dir,
            title: title.to_owned(),
            encoding,
            width: 0,
            height: 0,
            shown: Vec::new(),
            palette: None,
            about: String::new(),
            writes: 0,
            last_write: None,
            dirty: false,
        })
    }

    /// The page's file.
    pub fn page(&self) -> PathBuf {
        self.dir.join("index.html")
    }

    /// The frame's file.
    pub fn frame(&self) -> PathBuf {
        self.dir.join("frame.png")
    }

    /// Writes the frame, then the page with `status`; `reload` while rendering.
    fn write(&mut self, status: &str, reload: bool) -> Result<(), SinkError> {
        self.writes += 1;
        self.last_write = Some(Instant::now());
        self.dirty = false;
        let mut png = Vec::new();
        let mut enc = png::Encoder::new(&mut png, self.width, self.height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Fast);
        let bytes: Vec<u8> = self.shown.iter().flatten().copied().collect();
        let failed = |e: &dyn std::fmt::Display| SinkError(format!("{}: {e}", self.frame().display()));
        let mut w = enc.write_header().map_err(|e| failed(&e))?;
        w.write_image_data(&bytes).map_err(|e| failed(&e))?;
        w.finish().map_err(|e| failed(&e))?;
        write_atomic(&self.frame(), |f| f.write_all(&png)).map_err(|e| failed(&e))?;
        let refresh = if reload { "\n<meta http-equiv=\"refresh\" content=\"1\">" } else { "" };
        let html = format!(
            "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>{title}</title>{refresh}</head>\n\
             <body style=\"background:#202020;color:#e0e0e0;font-family:sans-serif\">\n\
             <p id=\"status\">{status}</p>\n<p>{about}</p>\n\
             <img src=\"frame.png?{n}\" width=\"{w}\" height=\"{h}\" alt=\"the frame\" style=\"image-rendering:pixelated\">\n\
             </body></html>\n",
            title = escape(&self.title),
            status = escape(status),
            about = escape(&self.about),
            n = self.writes,
            w = self.width,
            h = self.height,
        );
        write_atomic(&self.page(), |f| f.write_all(html.as_bytes()))
            .map_err(|e| SinkError(format!("{}: {e}", self.page().display())))
    }

    fn status(progress: &RenderReport) -> String {
        format!("rendering: {:.0} %", 100.0 * progress.fraction())
    }
}

/// `s` with the characters HTML gives a meaning escaped.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

impl PixelSink for WebSink {
    fn begin_frame(&mut self, info: &FrameInfo) -> Result<(), SinkError> {
        self.width = info.width;
        self.height = info.height;
        self.shown = vec![[0; 3]; info.width as usize * info.height as usize];
        self.palette = info.palette.clone();
        self.about = format!(
            "{} × {}, {} samples per pixel, model {}, screen {}{}",
            info.width,
            info.height,
            info.spp,
            if info.model.is_empty() { "?" } else { &info.model },
            info.screen.name,
            if info.scene.is_empty() { String::new() } else { format!(", scene {}", info.scene) }
        );
        self.write("rendering: 0 %", true)
    }

    fn put_block(&mut self, block: &Block<'_>) -> Result<Flow, SinkError> {
        let palette = self.palette.as_ref().zip(block.indices);
        for dy in 0..block.height {
            let row = ((block.y + dy) * self.width + block.x) as usize;
            for dx in 0..block.width {
                let k = (dy * block.width + dx) as usize;
                self.shown[row + dx as usize] = match palette {
                    Some((p, idx)) => p.colours[usize::from(idx[k])],
                    None => block.pixels[k].map(|v| self.encoding.encode(v)),
                };
            }
        }
        self.dirty = true;
        Ok(Flow::Continue)
    }

    fn tick(&mut self, progress: &RenderReport) -> Result<Flow, SinkError> {
        if self.dirty && self.last_write.is_none_or(|t| t.elapsed() >= WRITE_EVERY) {
            self.write(&WebSink::status(progress), true)?;
        }
        Ok(Flow::Continue)
    }

    fn finish_frame(&mut self, frame: &Frame<'_>) -> Result<(), SinkError> {
        self.shown = match frame.palette_image {
            Some(p) => p.to_rgb8(),
            None => frame.image.pixels.iter().map(|p| p.map(|v| self.encoding.encode(v))).collect(),
        };
        let r = frame.report;
        self.write(&format!("done in {:.1} s, {} rays", r.elapsed.as_secs_f64(), r.rays), false)
    }

    fn abort_frame(&mut self, reason: &Abort, progress: &RenderReport) {
        let status = format!("{reason} at {:.0} %", 100.0 * progress.fraction());
        // Nothing more can be done about a page that cannot be written.
        let _ = self.write(&status, false);
    }
}
