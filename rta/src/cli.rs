//! The command line (clap derive). `rta --help` and `rta render --help` are generated
//! from the comments here.

use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// rta — a ray tracer after RTA, the 1990 UNAM thesis system on illumination models.
#[derive(Parser, Debug)]
#[command(name = "rta", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Render a scene to an image file.
    Render(RenderArgs),
    /// Parse and validate a scene, and print a summary of it.
    Check {
        /// The scene file (.rta).
        scene: PathBuf,
        /// Resource limits.
        #[command(flatten)]
        limits: LimitArgs,
    },
    /// List the illumination models.
    Models,
}

/// Flags of `rta render`.
#[derive(clap::Args, Debug, Clone)]
pub struct RenderArgs {
    /// The scene file (.rta). Without one, the embedded default scene is rendered.
    pub scene: Option<PathBuf>,

    /// Output image; the format follows the extension: .png (8-bit), .exr (linear
    /// float, unclamped), .ppm (8-bit).
    #[arg(short, long, default_value = "rta.png")]
    pub output: PathBuf,

    /// Image width in pixels.
    #[arg(long, default_value_t = 640, value_parser = clap::value_parser!(u32).range(1..=32768))]
    pub width: u32,

    /// Image height in pixels. The image plane is one unit tall, so a wider image
    /// sees more at the sides.
    #[arg(long, default_value_t = 480, value_parser = clap::value_parser!(u32).range(1..=32768))]
    pub height: u32,

    /// Samples per pixel: 1 traces the thesis's single ray through the pixel centre;
    /// more are stratified and jittered (deterministic for a seed).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=65536))]
    pub spp: u32,

    /// Maximum recursion depth of mirror and refracted rays.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(0..=256))]
    pub max_depth: u32,

    /// Worker threads (default: one per core). The image does not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub threads: Option<u32>,

    /// Seed for the sample positions.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,

    /// Illumination model (see `rta models`).
    #[arg(long, default_value = "thesis")]
    pub model: String,

    /// How linear values become 8-bit values in .png and .ppm: `srgb` applies the sRGB
    /// curve (what screens expect); `direct` writes round(255·v), the thesis's direct
    /// values. Both clamp to [0, 1]. EXR always stores the linear values.
    #[arg(long, value_enum, default_value_t = EncodingArg::Srgb)]
    pub encoding: EncodingArg,

    /// Print rays by kind, time per phase and rays per second to stderr.
    #[arg(long)]
    pub stats: bool,

    /// Save finished tiles to FILE every `--checkpoint-every` seconds and when
    /// interrupted (Ctrl-C, SIGTERM: exit code 130); removed once the image is stored.
    #[arg(long, value_name = "FILE")]
    pub checkpoint: Option<PathBuf>,

    /// Continue from the tiles in the `--checkpoint` file (the image is bit-identical
    /// to an uninterrupted render).
    #[arg(long, requires = "checkpoint")]
    pub resume: bool,

    /// Seconds between checkpoint saves.
    #[arg(long, default_value_t = 30.0, value_parser = parse_seconds)]
    pub checkpoint_every: f64,

    /// Resource limits.
    #[command(flatten)]
    pub limits: LimitArgs,
}

/// Limits checked before any work, each with the flag that raises it.
#[derive(clap::Args, Debug, Clone)]
pub struct LimitArgs {
    /// Largest scene file read, in bytes.
    #[arg(long, default_value_t = crate::scene::MAX_SCENE_BYTES)]
    pub max_scene_bytes: u64,

    /// Most primitives and lamps a scene may declare.
    #[arg(long, default_value_t = crate::scene::MAX_OBJECTS)]
    pub max_objects: u64,

    /// Largest image, in pixels (width × height).
    #[arg(long, default_value_t = MAX_PIXELS)]
    pub max_pixels: u64,
}

/// Default of `--max-pixels`: 8192 × 8192.
pub const MAX_PIXELS: u64 = 8192 * 8192;

impl LimitArgs {
    /// The scene-loading limits.
    pub fn scene(&self) -> crate::scene::Limits {
        crate::scene::Limits { max_bytes: self.max_scene_bytes, max_objects: self.max_objects }
    }
}

fn parse_seconds(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        // The upper bound keeps `Duration::from_secs_f64` from overflowing.
        Ok(x) if (0.0..=1e9).contains(&x) => Ok(x),
        _ => Err(format!("expected a number of seconds from 0 to 1e9, found \"{s}\"")),
    }
}

/// `--encoding` values.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum EncodingArg {
    /// The sRGB transfer curve.
    Srgb,
    /// round(255 · v), the thesis's direct values.
    Direct,
}
