//! RTA2 as the thesis describes it: it knows the screen, lights the pixels as they come,
//! makes the palette for the finished image, and has it stored with that palette.
//!
//! [`Display`] is itself a [`PixelSink`]: the render loop gives it blocks; it passes each
//! block on to its outputs — the image file, and live displays (a window, a terminal, a
//! page) — so that they can show the image progressively. It tells them the screen in
//! [`FrameInfo`]; when the palette is known before rendering (a colour cube, a grey
//! ramp) it maps every block to it and hands the indices on with the block
//! ([`Block::indices`]), so a display shows the palette screen's look from the first
//! block. When the frame is finished and the screen has a palette, it builds the palette
//! once from the whole image, maps the image to it, hands that palette image to every
//! output in the [`Frame`], and measures the error against the true colours.
//!
//! Outputs are of two kinds. A **file** output ([`Display::add`]) is the render's
//! purpose: its error is the render's error. A **live** output
//! ([`Display::add_live`]) only shows the image: when it fails (a closed pipe, a full
//! disk under a web page), it is dropped with a one-line warning naming it and the
//! render goes on to the file; when it asks to stop (its window was closed), the render
//! stops.

use crate::dither::{quality, quantise, quantise_at, Dither, Quality};
use crate::image::Encoding;
use crate::palette::{build, IndexedImage, Palette, PaletteKind, Rgb8};
use crate::screen::Screen;
use crate::{Abort, Block, Flow, Frame, FrameInfo, PixelSink, RenderReport, SinkError};
use std::fmt::Write as _;

/// A live output and its name, for the warning when it fails.
struct Live<'a> {
    name: String,
    sink: Box<dyn PixelSink + 'a>,
}

/// The screen, the palette and the outputs of one render.
pub struct Display<'a> {
    screen: Screen,
    kind: PaletteKind,
    dither: Dither,
    encoding: Encoding,
    files: Vec<Box<dyn PixelSink + 'a>>,
    live: Vec<Live<'a>>,
    warn: Box<dyn FnMut(&str) + 'a>,
    /// The palette when it is known before the first pixel.
    known: Option<Palette>,
    shown: Option<(IndexedImage, Quality)>,
}

impl<'a> Display<'a> {
    /// A display for `screen`, making palettes of `kind` and mapping with `dither`;
    /// `encoding` turns linear values into the 8-bit codes a palette holds. Warnings
    /// about failing live outputs go to stderr until [`Display::on_warning`] says
    /// otherwise.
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
            files: Vec::new(),
            live: Vec::new(),
            warn: Box::new(|w| eprintln!("{w}")),
            known: None,
            shown: None,
        }
    }

    /// Adds an output whose failure fails the render (the image file); outputs get
    /// every call in the order they were added, files before live ones.
    pub fn add(&mut self, output: impl PixelSink + 'a) {
        self.files.push(Box::new(output));
    }

    /// Adds a live output called `name`: when it fails it is dropped with a warning and
    /// the render goes on.
    pub fn add_live(&mut self, name: &str, output: Box<dyn PixelSink + 'a>) {
        self.live.push(Live { name: name.to_owned(), sink: output });
    }

    /// Where the one-line warnings go.
    pub fn on_warning(&mut self, warn: impl FnMut(&str) + 'a) {
        self.warn = Box::new(warn);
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

    /// The palette of this screen if it does not depend on the image.
    fn known_palette(&self) -> Option<Palette> {
        let fixed = self.screen.grey || self.kind != PaletteKind::Adaptive;
        (self.screen.colours.is_some() && fixed).then(|| build(self.kind, &self.screen, &[]))
    }

    /// Hands a live output's answer back, dropping the output (with a warning) when it
    /// failed; `None` once it is dropped.
    fn live_answer(
        warn: &mut dyn FnMut(&str),
        name: &str,
        answer: Result<Flow, SinkError>,
    ) -> Option<Flow> {
        match answer {
            Ok(flow) => Some(flow),
            Err(e) => {
                warn(&format!(
                    "the {name} display failed ({e}); going on without it, the image is still stored"
                ));
                None
            }
        }
    }

    /// Calls every live output, drops the failed ones; the first stop is the answer.
    fn each_live(
        &mut self,
        mut call: impl FnMut(&mut dyn PixelSink) -> Result<Flow, SinkError>,
    ) -> Flow {
        let mut flow = Flow::Continue;
        let warn = &mut self.warn;
        self.live.retain_mut(|l| match Display::live_answer(warn, &l.name, call(&mut l.sink)) {
            Some(f) => {
                if flow == Flow::Continue {
                    flow = f;
                }
                true
            }
            None => false,
        });
        flow
    }
}

impl PixelSink for Display<'_> {
    fn begin_frame(&mut self, info: &FrameInfo) -> Result<(), SinkError> {
        self.shown = None;
        self.known = self.known_palette();
        let mut info = info.clone();
        info.screen = self.screen;
        info.palette_kind = self.kind;
        info.palette = self.known.clone();
        info.dither = self.dither;
        info.encoding = self.encoding;
        self.files.iter_mut().try_for_each(|o| o.begin_frame(&info))?;
        let _ = self.each_live(|o| o.begin_frame(&info).map(|()| Flow::Continue));
        Ok(())
    }

    fn put_block(&mut self, block: &Block<'_>) -> Result<Flow, SinkError> {
        let indices;
        let mut block = *block;
        if let Some(palette) = &self.known {
            let truth: Vec<Rgb8> =
                block.pixels.iter().map(|p| p.map(|v| self.encoding.encode(v))).collect();
            let (w, h) = (block.width, block.height);
            indices = quantise_at(&truth, block.x, block.y, w, h, palette, self.dither);
            block.indices = Some(&indices);
        }
        let mut flow = Flow::Continue;
        for o in &mut self.files {
            let f = o.put_block(&block)?;
            if flow == Flow::Continue {
                flow = f;
            }
        }
        let live = self.each_live(|o| o.put_block(&block));
        Ok(if flow == Flow::Continue { live } else { flow })
    }

    fn tick(&mut self, progress: &RenderReport) -> Result<Flow, SinkError> {
        let mut flow = Flow::Continue;
        for o in &mut self.files {
            let f = o.tick(progress)?;
            if flow == Flow::Continue {
                flow = f;
            }
        }
        let live = self.each_live(|o| o.tick(progress));
        Ok(if flow == Flow::Continue { live } else { flow })
    }

    fn finish_frame(&mut self, frame: &Frame<'_>) -> Result<(), SinkError> {
        let image = frame.image;
        let shown = self.screen.colours.map(|_| {
            let truth: Vec<Rgb8> =
                image.pixels.iter().map(|p| p.map(|v| self.encoding.encode(v))).collect();
            let palette =
                self.known.clone().unwrap_or_else(|| build(self.kind, &self.screen, &truth));
            let img = quantise(&truth, image.width, image.height, &palette, self.dither);
            let q = quality(&truth, &img.to_rgb8(), image.width, image.height);
            (img, q)
        });
        let frame = match &shown {
            Some((img, _)) => frame.with_palette_image(img),
            None => *frame,
        };
        // The file first: it is stored before a window waits to be closed.
        let mut result = Ok(());
        for o in &mut self.files {
            result = o.finish_frame(&frame);
            if result.is_err() {
                break;
            }
        }
        match &result {
            Ok(()) => {
                let _ = self.each_live(|o| o.finish_frame(&frame).map(|()| Flow::Continue));
            }
            Err(e) => {
                let reason = Abort::Failed(e.to_string());
                self.live.iter_mut().for_each(|l| l.sink.abort_frame(&reason, frame.report));
            }
        }
        self.shown = shown;
        result
    }

    fn abort_frame(&mut self, reason: &Abort, progress: &RenderReport) {
        self.files.iter_mut().for_each(|o| o.abort_frame(reason, progress));
        self.live.iter_mut().for_each(|l| l.sink.abort_frame(reason, progress));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::image::ImageSink;
    use std::cell::RefCell;

    fn vga() -> Screen {
        Screen::by_name("vga").unwrap_or_else(Screen::truecolor)
    }

    #[test]
    fn a_palette_screen_hands_its_outputs_the_palette_image() {
        let seen = RefCell::new(None);
        struct Seen<'s>(&'s RefCell<Option<usize>>);
        impl PixelSink for Seen<'_> {
            fn put_block(&mut self, _: &Block<'_>) -> Result<Flow, SinkError> {
                Ok(Flow::Continue)
            }
            fn finish_frame(&mut self, frame: &Frame<'_>) -> Result<(), SinkError> {
                *self.0.borrow_mut() = frame.palette_image.map(|i| i.palette.colours.len());
                Ok(())
            }
        }
        let mut d = Display::new(vga(), PaletteKind::Cube, Dither::None, Encoding::Srgb);
        d.add(Seen(&seen));
        let px = [[0.5, 0.2, 0.1]; 4];
        let mut image = ImageSink::new();
        let report = RenderReport::default();
        let run = |d: &mut Display<'_>, image: &mut ImageSink| -> Result<(), SinkError> {
            let info = FrameInfo::new(2, 2);
            d.begin_frame(&info)?;
            image.begin_frame(&info)?;
            let block = Block::new(0, 0, 2, 2, &px);
            let _ = d.put_block(&block)?;
            let _ = image.put_block(&block)?;
            d.finish_frame(&Frame::new(image, &report))
        };
        assert!(run(&mut d, &mut image).is_ok());
        assert!(d.stats_text().contains("vga: 216 entries"), "{}", d.stats_text());
        drop(d);
        assert_eq!(*seen.borrow(), Some(216));
    }

    #[test]
    fn a_failing_live_output_is_dropped_with_a_warning_and_the_file_still_finishes() {
        let finished = RefCell::new(false);
        struct File<'s>(&'s RefCell<bool>);
        impl PixelSink for File<'_> {
            fn put_block(&mut self, _: &Block<'_>) -> Result<Flow, SinkError> {
                Ok(Flow::Continue)
            }
            fn finish_frame(&mut self, _: &Frame<'_>) -> Result<(), SinkError> {
                *self.0.borrow_mut() = true;
                Ok(())
            }
        }
        let warnings = RefCell::new(Vec::new());
        let calls = RefCell::new(0);
        let mut d =
            Display::new(Screen::truecolor(), PaletteKind::Cube, Dither::None, Encoding::Srgb);
        d.add(File(&finished));
        d.add_live(
            "pipe",
            Box::new(crate::FnSink(|_: &Block<'_>| {
                *calls.borrow_mut() += 1;
                Err(SinkError("Broken pipe".into()))
            })),
        );
        d.on_warning(|w| warnings.borrow_mut().push(w.to_owned()));
        let px = [[0.5; 3]];
        let image = ImageSink::new();
        let report = RenderReport::default();
        assert!(d.begin_frame(&FrameInfo::new(1, 1)).is_ok());
        for _ in 0..3 {
            assert_eq!(d.put_block(&Block::new(0, 0, 1, 1, &px)).ok(), Some(Flow::Continue));
        }
        assert!(d.finish_frame(&Frame::new(&image, &report)).is_ok());
        drop(d);
        assert_eq!(*calls.borrow(), 1, "the failed output is called no more");
        assert!(*finished.borrow());
        assert_eq!(
            *warnings.borrow(),
            vec!["the pipe display failed (Broken pipe); going on without it, the image is still stored"]
        );
    }

    #[test]
    fn with_a_known_palette_every_block_carries_its_indices() {
        let got = RefCell::new(Vec::new());
        let mut d = Display::new(vga(), PaletteKind::Cube, Dither::Ordered, Encoding::Srgb);
        d.add(crate::FnSink(|b: &Block<'_>| {
            got.borrow_mut().push(b.indices.map(<[u8]>::to_vec));
            Ok(Flow::Continue)
        }));
        let px: Vec<[f32; 3]> = (0..64).map(|i| [i as f32 / 64.0, 0.3, 0.9]).collect();
        assert!(d.begin_frame(&FrameInfo::new(16, 8)).is_ok());
        let _ = d.put_block(&Block::new(8, 0, 8, 8, &px));
        drop(d);
        // The same indices as the whole image quantised at once (ordered dither is by
        // position, so a block maps as it does inside the frame).
        let truth: Vec<Rgb8> = px.iter().map(|p| p.map(|v| Encoding::Srgb.encode(v))).collect();
        let mut whole = vec![[0u8; 3]; 128];
        for y in 0..8 {
            for x in 0..8 {
                whole[y * 16 + 8 + x] = truth[y * 8 + x];
            }
        }
        let palette = build(PaletteKind::Cube, &vga(), &[]);
        let all = quantise(&whole, 16, 8, &palette, Dither::Ordered);
        let want: Vec<u8> = (0..64).map(|i| all.indices[(i / 8) * 16 + 8 + i % 8]).collect();
        assert_eq!(*got.borrow(), vec![Some(want)]);
    }
}
