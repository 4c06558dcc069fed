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
        /// The scene file (.rta, .toml, or a mesh .obj/.gltf/.glb).
        scene: PathBuf,
    },
    /// List the illumination models.
    Models,
    /// Convert a scene file to another format (`.rta` → `.toml`), losslessly.
    Convert {
        /// The scene to read (.rta or .toml).
        scene: PathBuf,
        /// The file to write; its extension chooses the format (.toml or .rta).
        #[arg(short, long)]
        output: PathBuf,
    },
}

/// Flags of `rta render`.
#[derive(clap::Args, Debug, Clone)]
pub struct RenderArgs {
    /// The scene file (.rta or .toml), or a mesh file (.obj, .gltf, .glb) shown with an
    /// automatic camera, lamps, floor and sky. Without one, the embedded default scene
    /// is rendered. Flags override a TOML scene's [render] settings.
    pub scene: Option<PathBuf>,

    /// Output image; the format follows the extension: .png (8-bit), .exr (linear
    /// float, unclamped), .ppm (8-bit).
    #[arg(short, long, default_value = "rta.png")]
    pub output: PathBuf,

    /// Image width in pixels [default: 640].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=32768))]
    pub width: Option<u32>,

    /// Image height in pixels. The image plane is one unit tall, so a wider image
    /// sees more at the sides [default: 480].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=32768))]
    pub height: Option<u32>,

    /// Samples per pixel: 1 traces the thesis's single ray through the pixel centre;
    /// more are stratified and jittered (deterministic for a seed) [default: 1].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=65536))]
    pub spp: Option<u32>,

    /// Maximum recursion depth of mirror and refracted rays [default: 5].
    #[arg(long, value_parser = clap::value_parser!(u32).range(0..=256))]
    pub max_depth: Option<u32>,

    /// Worker threads (default: one per core). The image does not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub threads: Option<u32>,

    /// Seed for the sample positions.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,

    /// Illumination model (see `rta models`) [default: thesis].
    #[arg(long)]
    pub model: Option<String>,

    /// How triangle meshes are shaded (thesis §3.5.5–3.5.6): `flat` (one normal per
    /// face), `gouraud` (the model at the vertices, colours interpolated) or `phong`
    /// (normals interpolated) [default: phong].
    #[arg(long, value_enum)]
    pub shading: Option<ShadingArg>,

    /// How linear values become 8-bit values in .png and .ppm: `srgb` applies the sRGB
    /// curve (what screens expect); `direct` writes round(255·v), the thesis's direct
    /// values. Both clamp to [0, 1]. EXR always stores the linear values.
    #[arg(long, value_enum, default_value_t = EncodingArg::Srgb)]
    pub encoding: EncodingArg,

    /// Print rays by kind, time per phase and rays per second to stderr.
    #[arg(long)]
    pub stats: bool,
}

/// `--shading` values.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShadingArg {
    /// One normal per triangle.
    Flat,
    /// The model at the vertices, colours interpolated.
    Gouraud,
    /// Vertex normals interpolated.
    Phong,
}

/// `--encoding` values.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum EncodingArg {
    /// The sRGB transfer curve.
    Srgb,
    /// round(255 · v), the thesis's direct values.
    Direct,
}
