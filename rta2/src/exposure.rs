//! `--exposure EV`: a sink that scales every linear value by `2^EV` before passing the
//! block on, as a camera's exposure does — before any encoding, palette or file (EXR
//! included), so `+1` is one stop brighter everywhere.

use crate::image::ImageSink;
use crate::{Abort, Block, Flow, Frame, FrameInfo, PixelSink, RenderReport, SinkError};

/// Scales the pixels by `scale` and hands them to `inner`.
pub struct Exposure<S> {
    /// The sink that receives the scaled pixels.
    pub inner: S,
    /// The factor `2^EV`.
    pub scale: f32,
}

impl<S: PixelSink> Exposure<S> {
    /// A sink that shows `inner` the image `ev` stops brighter.
    pub fn new(inner: S, ev: f64) -> Exposure<S> {
        Exposure { inner, scale: 2f64.powf(ev) as f32 }
    }
}

impl<S: PixelSink> Exposure<S> {
    /// `v · 2^EV`, saturating rather than becoming infinite beyond `f32`'s range.
    fn scaled(&self, pixels: &[[f32; 3]]) -> Vec<[f32; 3]> {
        let k = self.scale;
        pixels.iter().map(|p| p.map(|v| (v * k).clamp(-f32::MAX, f32::MAX))).collect()
    }
}

impl<S: PixelSink> PixelSink for Exposure<S> {
    fn put_block(&mut self, block: &Block<'_>) -> Result<Flow, SinkError> {
        if self.scale == 1.0 {
            return self.inner.put_block(block);
        }
        let pixels = self.scaled(block.pixels);
        self.inner.put_block(&Block { pixels: &pixels, ..*block })
    }

    fn begin_frame(&mut self, info: &FrameInfo) -> Result<(), SinkError> {
        self.inner.begin_frame(info)
    }

    fn tick(&mut self, progress: &RenderReport) -> Result<Flow, SinkError> {
        self.inner.tick(progress)
    }

    fn finish_frame(&mut self, frame: &Frame<'_>) -> Result<(), SinkError> {
        if self.scale == 1.0 {
            return self.inner.finish_frame(frame);
        }
        // The assembled frame is the tracer's; the sinks behind this one see it exposed,
        // as they saw every block.
        // Extra channels (image layers) are data about the render, kept as they are.
        let image = ImageSink {
            pixels: self.scaled(&frame.image.pixels),
            extra_channels: frame.image.extra_channels.clone(),
            extra: frame.image.extra.clone(),
            ..ImageSink::from_pixels(frame.image.width, frame.image.height, Vec::new())
        };
        self.inner.finish_frame(&Frame { image: &image, ..*frame })
    }

    fn abort_frame(&mut self, reason: &Abort, progress: &RenderReport) {
        self.inner.abort_frame(reason, progress)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Default)]
    struct Keep(Vec<[f32; 3]>);
    impl PixelSink for Keep {
        fn put_block(&mut self, block: &Block<'_>) -> Result<Flow, SinkError> {
            self.0.extend_from_slice(block.pixels);
            Ok(Flow::Continue)
        }
    }

    #[test]
    fn one_stop_doubles_and_minus_two_quarters() {
        let px = [[0.25f32, 1.0, 3.0]];
        let b = Block::new(0, 0, 1, 1, &px);
        let mut up = Exposure::new(Keep::default(), 1.0);
        let _ = up.put_block(&b).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(up.inner.0, vec![[0.5, 2.0, 6.0]]);
        let mut down = Exposure::new(Keep::default(), -2.0);
        let _ = down.put_block(&b).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(down.inner.0, vec![[0.0625, 0.25, 0.75]]);
        let mut huge = Exposure::new(Keep::default(), 200.0);
        let _ = huge.put_block(&b).unwrap_or_else(|e| panic!("{e}"));
        assert!(huge.inner.0[0].iter().all(|v| v.is_finite()));
    }
}
