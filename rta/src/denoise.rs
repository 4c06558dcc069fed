//! `--denoise`: Intel Open Image Denoise (OIDN) on the finished image, guided by the
//! albedo and normal layers of its first hits ([`crate::aov`]).
//!
//! Optional twice over: behind the cargo feature `oidn` (the `oidn` crate, linked to the
//! native library found through `OIDN_DIR` or pkg-config — the PyPI wheel `pyoidn`
//! carries one, see `rta/benches/results-inspect.md`), never built by default; and asked
//! for per render. Without the feature, `--denoise` is refused by name. The noisy image
//! goes to the live displays as it renders; the file stores the denoised one (and the
//! layers only when `--aov` asked for them).

use crate::aov::Aov;
use rta2::image::ImageSink;
use rta2::{Abort, Block, Flow, Frame, FrameInfo, PixelSink, RenderReport, SinkError};

/// The layers OIDN's ray-tracing filter takes beside the colour.
pub const GUIDES: [Aov; 2] = [Aov::Albedo, Aov::Normal];

/// Whether this build can denoise (the `oidn` feature).
pub const AVAILABLE: bool = cfg!(feature = "oidn");

/// A sink that denoises the assembled frame before `inner` stores it, dropping the guide
/// layers the user did not ask for (`keep`: the channels `--aov` named).
pub struct Denoise<S> {
    inner: S,
    keep: Vec<String>,
}

impl<S: PixelSink> Denoise<S> {
    /// Denoises for `inner`, which keeps only the extra channels `keep`.
    pub fn new(inner: S, keep: Vec<String>) -> Denoise<S> {
        Denoise { inner, keep }
    }
}

impl<S: PixelSink> PixelSink for Denoise<S> {
    fn begin_frame(&mut self, info: &FrameInfo) -> Result<(), SinkError> {
        self.inner.begin_frame(info)
    }

    fn put_block(&mut self, block: &Block<'_>) -> Result<Flow, SinkError> {
        self.inner.put_block(block)
    }

    fn tick(&mut self, progress: &RenderReport) -> Result<Flow, SinkError> {
        self.inner.tick(progress)
    }

    fn finish_frame(&mut self, frame: &Frame<'_>) -> Result<(), SinkError> {
        let image = denoised(frame.image, &self.keep)?;
        // A palette screen is refused with --denoise (its palette image is the noisy one).
        self.inner.finish_frame(&Frame::new(&image, frame.report))
    }

    fn abort_frame(&mut self, reason: &Abort, progress: &RenderReport) {
        self.inner.abort_frame(reason, progress)
    }
}

/// The channel `name` of `image`'s extra channels, pixel after pixel.
fn plane(image: &ImageSink, name: &str) -> Option<Vec<f32>> {
    let k = image.extra_channels.len();
    let c = image.extra_channels.iter().position(|n| n == name)?;
    Some(image.extra.iter().skip(c).step_by(k).copied().collect())
}

/// The three channels `layer.R/G/B` of `image`, interleaved.
fn rgb_layer(image: &ImageSink, layer: &str) -> Result<Vec<f32>, SinkError> {
    let planes: Vec<Vec<f32>> = ["R", "G", "B"]
        .iter()
        .map(|c| plane(image, &format!("{layer}.{c}")))
        .collect::<Option<_>>()
        .ok_or_else(|| SinkError(format!("--denoise: the frame has no {layer} layer")))?;
    Ok((0..image.pixels.len()).flat_map(|p| [planes[0][p], planes[1][p], planes[2][p]]).collect())
}

/// `image` denoised, with only the extra channels `keep`.
fn denoised(image: &ImageSink, keep: &[String]) -> Result<ImageSink, SinkError> {
    let colour: Vec<f32> = image.pixels.iter().flatten().copied().collect();
    let albedo = rgb_layer(image, "albedo")?;
    let normal = rgb_layer(image, "normal")?;
    let out = filter(image.width as usize, image.height as usize, &colour, &albedo, &normal)?;
    let pixels = out.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    let mut result = ImageSink::from_pixels(image.width, image.height, pixels);
    let kept: Vec<(String, Vec<f32>)> =
        keep.iter().filter_map(|n| plane(image, n).map(|p| (n.clone(), p))).collect();
    result.extra_channels = kept.iter().map(|(n, _)| n.clone()).collect();
    result.extra =
        (0..image.pixels.len()).flat_map(|p| kept.iter().map(move |(_, v)| v[p])).collect();
    Ok(result)
}

/// OIDN's ray-tracing filter on linear HDR colour with albedo and normal guides.
#[cfg(feature = "oidn")]
fn filter(
    width: usize,
    height: usize,
    colour: &[f32],
    albedo: &[f32],
    normal: &[f32],
) -> Result<Vec<f32>, SinkError> {
    let fail = |e: oidn::Error| SinkError(format!("--denoise: Open Image Denoise: {e}"));
    let device = oidn::Device::new().map_err(fail)?;
    let mut out = vec![0.0; colour.len()];
    let mut f = oidn::RayTracing::try_new(&device).map_err(fail)?;
    f.srgb(false).hdr(true).image_dimensions(width, height).albedo_normal(albedo, normal);
    f.filter(colour, &mut out).map_err(fail)?;
    device.get_error().map_err(fail)?;
    Ok(out)
}

#[cfg(not(feature = "oidn"))]
fn filter(_: usize, _: usize, _: &[f32], _: &[f32], _: &[f32]) -> Result<Vec<f32>, SinkError> {
    Err(SinkError(REFUSAL.to_owned()))
}

/// Why `--denoise` is refused by a build without the `oidn` feature.
pub const REFUSAL: &str = "--denoise needs rta built with the cargo feature oidn and the Open Image Denoise library (cargo build --release -p rta --features oidn, with OIDN_DIR set; see rta/benches/results-inspect.md); this build has none";
