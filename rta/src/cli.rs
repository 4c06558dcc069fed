//! The command line (clap derive). `rta --help` and `rta render --help` are generated
//! from the comments here.

use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// rta renders scenes (its own .rta and TOML formats, OBJ and glTF meshes) with the
/// illumination models of RTA, a 1990 UNAM thesis on illumination models, up to a path
/// tracer; converts scenes, compares models and images, and writes twins of a scene for
/// POV-Ray and Mitsuba.
#[derive(Parser, Debug)]
#[command(name = "rta", version)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
#[allow(clippy::large_enum_variant)] // parsed once per run; boxing would buy nothing
pub enum Command {
    /// Render a scene to an image file.
    Render(RenderArgs),
    /// Show why a pixel is its colour: the ray tree of each sample and, at every hit, the
    /// illumination model's terms (they sum to the pixel, which is the rendered one to
    /// the bit). Takes `rta render`'s flags that decide a pixel; those that only store
    /// or show an image are refused.
    Inspect(InspectArgs),
    /// Parse and validate a scene, and print a summary of it.
    Check {
        /// The scene file (.rta, .toml, or a mesh .obj/.gltf/.glb; `-`: standard input).
        scene: PathBuf,
        /// Resource limits.
        #[command(flatten)]
        limits: LimitArgs,
        /// Print the summary as one JSON object (for scripts).
        #[arg(long)]
        json: bool,
    },
    /// List the illumination models.
    Models {
        /// Print instead the table of which material keys each model reads ("used") and
        /// which it ignores (a scene giving one gets a warning).
        #[arg(long)]
        params: bool,
    },
    /// List the displays `rta render --display` can show the image on.
    Displays,
    /// Convert a scene to another format: everything, or a refusal listing what the
    /// target cannot hold. Mesh files and sky images are referred to, not copied.
    Convert {
        /// The scene to read (.rta, .toml, or a mesh .obj/.gltf/.glb, which becomes a
        /// TOML scene referring to the file).
        scene: PathBuf,
        /// The file to write; its extension chooses the format (.toml or .rta).
        #[arg(short, long)]
        output: PathBuf,
        /// Write what the target format holds and warn about each thing left out,
        /// instead of refusing.
        #[arg(long)]
        lossy: bool,
    },
    /// Measure every model's error against a reference, and its time (speed vs error).
    Compare(crate::compare::CompareArgs),
    /// Put the parts of a split frame (`rta render --crop`/`--tile`) back together.
    Stitch(crate::split::stitch::StitchArgs),
    /// Compare two images: RMSE, relMSE, PSNR and FLIP (when the python module
    /// flip_evaluator is importable); exit code 1 above --threshold.
    Diff(crate::diff::DiffArgs),
    /// Write the scene for another renderer: POV-Ray (a twin for side-by-side
    /// benchmarks) or Mitsuba 3 (to cross-check against a physically based renderer).
    Export(ExportArgs),
    /// Print the completion script of a shell for rta (bash, zsh, fish, elvish,
    /// powershell): for example `rta completions bash > ~/.local/share/bash-completion/completions/rta`.
    Completions {
        /// The shell.
        shell: clap_complete::Shell,
    },
    /// Print rta's manual page (roff), or with -o DIR write it and one page per command
    /// (rta.1, rta-render.1, …) into DIR: `rta man | man -l -`.
    Man {
        /// The directory to write the pages into (it must exist).
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
}

/// Flags of `rta inspect`.
#[derive(clap::Args, Debug, Clone)]
pub struct InspectArgs {
    /// The pixel to inspect, `X,Y` (column and row from the top left, from 0); give it
    /// again for more pixels.
    #[arg(long, value_name = "X,Y", required = true)]
    pub pixel: Vec<String>,

    /// Show only sample I of each pixel (the pixel's value stays the mean of them all).
    #[arg(long, value_name = "I")]
    pub sample: Option<u32>,

    /// The render the pixels belong to.
    #[command(flatten)]
    pub render: RenderArgs,
}

/// Flags of `rta render`.
#[derive(clap::Args, Debug, Clone)]
pub struct RenderArgs {
    /// The scene file (.rta or .toml), or a mesh file (.obj, .gltf, .glb) shown with an
    /// automatic camera, lamps, floor and sky; `-` reads it from standard input, and a
    /// file without an extension is recognised by its content. Without one, the
    /// embedded default scene is rendered. Flags override a TOML scene's `[render]`
    /// settings.
    pub scene: Option<PathBuf>,

    /// Output image; the format follows the extension: .png (8-bit, or 16 with
    /// --bit-depth 16), .exr (linear float, unclamped, the render settings as header
    /// attributes), .ppm (8-bit), .hdr (Radiance RGBE, linear). `-` writes to standard
    /// output (give --format). The path is checked before the scene is read.
    #[arg(short, long, default_value = "rta.png")]
    pub output: PathBuf,

    /// The image format, instead of the output's extension (needed with `-o -`).
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(rta2::store::Format::EXTENSIONS))]
    pub format: Option<String>,

    /// Bits per channel of a .png: 8 or 16.
    #[arg(long, default_value_t = 8, value_parser = parse_bit_depth)]
    pub bit_depth: u8,

    /// Store an alpha channel (.png, .exr): 0 where the sky shows, 1 where the floor,
    /// an object or a lamp does, the covered fraction at edges. The colour is kept as
    /// rendered (straight alpha).
    #[arg(long)]
    pub alpha: bool,

    /// Image width in pixels [default: the screen's, 640 for truecolor].
    #[arg(short = 'W', long, value_parser = clap::value_parser!(u32).range(1..=32768))]
    pub width: Option<u32>,

    /// Image height in pixels [default: the screen's, 480 for truecolor]. The image
    /// plane is one unit tall, so a wider image sees more at the sides.
    #[arg(short = 'H', long, value_parser = clap::value_parser!(u32).range(1..=32768))]
    pub height: Option<u32>,

    /// Samples per pixel: 1 traces the thesis's single ray through the pixel centre;
    /// more are stratified and jittered (deterministic for a seed) [default: 1].
    #[arg(short, long, value_parser = clap::value_parser!(u32).range(1..=65536))]
    pub spp: Option<u32>,

    /// Maximum recursion depth of mirror and refracted rays; for pathtrace, the bounces
    /// after the camera's hit [default: the scene's `[render]` max_depth, else 5; pathtrace
    /// 256].
    #[arg(long, value_parser = clap::value_parser!(u32).range(0..=256))]
    pub max_depth: Option<u32>,

    /// Worker threads (default: one per core). The image does not depend on it.
    #[arg(short = 'j', long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub threads: Option<u32>,

    /// Seed for the sample positions.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,

    /// Illumination model (see `rta models`) [default: thesis].
    #[arg(long)]
    pub model: Option<String>,

    /// Set one of the model's options; repeat for several, e.g. `--model-option
    /// patch-size=20 --model-option hemicube=32` under `--model radiosity` (its options:
    /// patch-size, hemicube, threshold, ambient=on|off). A name the model does not have
    /// is an error that lists the ones it has.
    #[arg(long = "model-option", value_name = "NAME=VALUE")]
    pub model_option: Vec<String>,

    /// Radiosity: the longest edge of a patch, in scene units (the same as
    /// `--model-option patch-size=S`) [default: a 24th of the scene's diagonal].
    #[arg(long, value_name = "S")]
    pub patch_size: Option<f64>,

    /// Keep the model's prepared state (radiosity's solution) in FILE: the first render
    /// solves and writes it, later ones of the same scene files, model and options read
    /// it instead of solving (views, animation frames, the parts of a split frame); a
    /// file of another scene or options, or a damaged one, is refused.
    #[arg(long, value_name = "FILE")]
    pub radiosity_cache: Option<std::path::PathBuf>,

    /// How triangle meshes are shaded (thesis §3.5.5–3.5.6): `flat` (one normal per
    /// face), `gouraud` (the model at the vertices, colours interpolated) or `phong`
    /// (normals interpolated) [default: phong].
    #[arg(long, value_enum)]
    pub shading: Option<ShadingArg>,

    /// Atmospheric attenuation, with any model (thesis §3.5.2): `none`, `warnock[:D0]`
    /// (1/d beyond D0, default 10), `romney:X[,D0]` (1/d^X), `fog:NEAR,FAR` (depth cue
    /// into the horizon colour).
    #[arg(long, default_value = "none")]
    pub atmosphere: String,

    /// Shade every object of `.rta` surface type TYPE (0–4) with model NAME instead of
    /// `--model` (the floor keeps `--model`); repeat for several types, e.g.
    /// `--surface-model 4=hall --surface-model 1=whitted`.
    #[arg(long = "surface-model", value_name = "TYPE=NAME")]
    pub surface_model: Vec<String>,

    /// How linear values become 8-bit values in .png and .ppm: `srgb` applies the sRGB
    /// curve (what screens expect); `direct` writes round(255·v), the thesis's direct
    /// values. Both clamp to [0, 1]. EXR always stores the linear values.
    #[arg(long, value_enum, default_value_t = EncodingArg::Srgb)]
    pub encoding: EncodingArg,

    /// Exposure in stops: every linear value is multiplied by 2^EV before it is
    /// encoded or stored (EXR included); +1 doubles the light, -1 halves it.
    #[arg(long, value_name = "EV", default_value_t = 0.0, allow_negative_numbers = true, value_parser = parse_exposure)]
    pub exposure: f64,

    /// Print rays by kind, time per phase and rays per second to stderr (and, with a
    /// palette screen, the palette and its quantisation error).
    #[arg(long)]
    pub stats: bool,

    /// Refuse (exit 2) a scene whose material gives an object a key its model does not
    /// read (see `rta models --params`), instead of warning about it.
    #[arg(long)]
    pub strict: bool,

    /// Store image layers beside the colour, in the same .exr (`ambient.R`, `depth.Y`, …):
    /// the lighting layers of the model's terms, which sum to the image — ambient,
    /// diffuse, highlight, reflection, transmission, emission, sky, atmosphere, other
    /// (`lighting`: all) — and data about each pixel's first hit — albedo, normal,
    /// depth, object, rays, time (`data`: all; `all`: everything). `rta models` lists
    /// each model's lighting layers.
    #[arg(long, value_name = "LIST")]
    pub aov: Option<String>,

    /// Denoise the image with Intel Open Image Denoise, guided by the albedo and normal of
    /// each pixel's first hits, before it is stored (live displays show it noisy). Needs
    /// rta built with the cargo feature `oidn`; refused otherwise.
    #[arg(long)]
    pub denoise: bool,

    /// With --stats: print the statistics as one JSON object instead (for scripts).
    /// `rta inspect --json`: the ray trees as JSON (schema `rta/schema/inspect-v1.json`).
    #[arg(long)]
    pub json: bool,

    /// Print nothing but errors and warnings (a warning is about the scene, and a script
    /// that renders it should see it): no progress bar, no notes.
    #[arg(short, long, conflicts_with = "verbose")]
    pub quiet: bool,

    /// Print what the render will do (size, samples, model, the scene's plan) and the
    /// time of each phase.
    #[arg(short, long)]
    pub verbose: bool,

    /// Save finished tiles to FILE every `--checkpoint-every` seconds and when
    /// interrupted (Ctrl-C, SIGTERM: exit code 130); removed once the image is stored.
    #[arg(long, value_name = "FILE")]
    pub checkpoint: Option<PathBuf>,

    /// Continue from the tiles in the `--checkpoint` file (the image is bit-identical
    /// to an uninterrupted render).
    #[arg(long, requires = "checkpoint")]
    pub resume: bool,

    /// Seconds between checkpoint saves (at least 1; each save appends only the new
    /// tiles).
    #[arg(long, default_value_t = 30.0, value_parser = parse_seconds)]
    pub checkpoint_every: f64,

    /// When interrupted, also store the image of the tiles finished so far (the others
    /// black) at `-o`.
    #[arg(long)]
    pub write_partial: bool,

    /// Render only the pixels x0 ≤ x < x1, y0 ≤ y < y1 of the frame (pbrt's pixel bounds,
    /// half-open) into an .exr part for `rta stitch`; the pixels are the whole frame's.
    #[arg(long, value_name = "x0,x1,y0,y1", conflicts_with = "tile")]
    pub crop: Option<String>,

    /// Render part K of N (counted from 0) into an .exr part for `rta stitch`: the frame
    /// is cut into N bands of rows of near-equal estimated cost.
    #[arg(long, value_name = "K/N")]
    pub tile: Option<String>,

    /// Render frame F of an animated scene (`[animation]`, scenes/README.md) [default: 0].
    /// A `%04d` in `--output` becomes the frame number.
    #[arg(long, value_name = "F", conflicts_with = "frames")]
    pub frame: Option<u32>,

    /// Render frames A to B − 1 of an animated scene, each to `--output` with its number
    /// in place of `%04d` (or `_NNNN` before the extension): `-o out_%04d.png`.
    #[arg(long, value_name = "A..B")]
    pub frames: Option<String>,

    /// Antialiasing.
    #[command(flatten)]
    pub aa: crate::antialias::AaArgs,

    /// Resource limits.
    #[command(flatten)]
    pub limits: LimitArgs,

    /// Where to show the image while it renders, `NAME[:OPTIONS]`: `none` (the file
    /// only), or one of the displays `rta displays` lists with their options — among
    /// them `window` (X11), `terminal`, `sixel` (Sixel graphics on stdout, block by
    /// block) and `web:DIR` (a self-reloading page in DIR). A display that fails is
    /// dropped with a warning; the file is always written.
    #[arg(long, default_value = "none", value_parser = rta2::registry::parse)]
    pub display: rta2::registry::Choice,

    /// With `--display window`: when the image is done, keep the window open until Esc
    /// or Q is pressed, it is closed, or Ctrl-C (POV-Ray's +P); without it the window
    /// closes when the image is stored.
    #[arg(long)]
    pub wait: bool,

    /// Render in passes over the whole image (1, 2, 4, … samples per pixel so far), so
    /// a display shows all of it early and refines it; the final image is bit-identical
    /// to a render tile by tile. Not with `--checkpoint`.
    #[arg(long)]
    pub progressive: bool,

    /// The screen of the thesis to show the image on (appendix A): its resolution is the
    /// default size and its palette limits the colours: vga (320×200, 256 colours of 64
    /// levels per channel), pcrt (1024×1024, 128 colours, 16 levels), sparc (1152×900,
    /// 256 colours), sparc-grey (256 greys), truecolor (no palette). With a palette a
    /// .png is stored indexed, with the palette; .ppm and .exr keep the true colours.
    #[arg(long, default_value = "truecolor", value_parser = clap::builder::PossibleValuesParser::new(rta2::screen::NAMES))]
    pub screen: String,

    /// How the palette of a palette screen is made: adaptive (median cut over the
    /// image, snapped to the screen's levels), cube (the uniform colour cube), grey (a
    /// grey ramp).
    #[arg(long, default_value = "adaptive", value_parser = clap::builder::PossibleValuesParser::new(rta2::palette::NAMES))]
    pub palette: String,

    /// How pixels are mapped to the palette: none (nearest colour), ordered (Bayer
    /// 8×8), floyd-steinberg (error diffusion).
    #[arg(long, default_value = "none", value_parser = clap::builder::PossibleValuesParser::new(rta2::dither::NAMES))]
    pub dither: String,
}

impl RenderArgs {
    /// The image size: `--width`/`--height`, else the screen profile's.
    pub fn size(&self) -> (u32, u32) {
        let screen = rta2::screen::Screen::by_name(&self.screen)
            .unwrap_or_else(rta2::screen::Screen::truecolor);
        (self.width.unwrap_or(screen.width), self.height.unwrap_or(screen.height))
    }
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

/// Flags of `rta export`.
#[derive(clap::Args, Debug, Clone)]
pub struct ExportArgs {
    /// The renderer to write for.
    #[arg(long = "to", value_enum)]
    pub to: ExportFormat,

    /// The scene file (.rta, .toml or a mesh file). Without one, the embedded default
    /// scene is exported.
    pub scene: Option<PathBuf>,

    /// Output scene file.
    #[arg(short, long)]
    pub output: PathBuf,

    /// Image width the twin's render command line uses.
    #[arg(long, default_value_t = 640, value_parser = clap::value_parser!(u32).range(1..=32768))]
    pub width: u32,

    /// Image height the twin's render command line uses.
    #[arg(long, default_value_t = 480, value_parser = clap::value_parser!(u32).range(1..=32768))]
    pub height: u32,

    /// Samples per pixel the twin's command line asks for (n² becomes n × n).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=65536))]
    pub spp: u32,

    /// Maximum recursion depth written into the twin [default: POV-Ray 5; Mitsuba
    /// unlimited, as `pathtrace`'s default; D is Mitsuba's max_depth D + 2].
    #[arg(long, value_parser = clap::value_parser!(u32).range(0..=256))]
    pub max_depth: Option<u32>,
}

/// `--to` values: the renderers `rta export` writes for.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExportFormat {
    /// POV-Ray 3.7 scene language (.pov).
    Povray,
    /// Mitsuba 3 XML (.xml), meshes and environment map beside it.
    Mitsuba,
}

/// Limits checked before any work, each with the flag that raises it.
#[derive(clap::Args, Debug, Clone)]
pub struct LimitArgs {
    /// Most bytes read for a scene: every file (the scene, its meshes, MTL, buffers,
    /// images) and images' decoded pixels.
    #[arg(long, default_value_t = crate::scene::MAX_SCENE_BYTES)]
    pub max_scene_bytes: u64,

    /// Most objects, lamps and triangles a scene may have, over all its files.
    #[arg(long, default_value_t = crate::scene::MAX_OBJECTS)]
    pub max_objects: u64,

    /// Largest image, in pixels (width × height).
    #[arg(long, default_value_t = MAX_PIXELS)]
    pub max_pixels: u64,

    /// Largest image a scene refers to (sky, texture), in pixels.
    #[arg(long, default_value_t = crate::scene::MAX_IMAGE_PIXELS)]
    pub max_image_pixels: u64,

    /// Let the scene read files under DIR too (repeatable). Without it, every file a
    /// scene refers to must lie in the scene file's directory or below.
    #[arg(long, value_name = "DIR")]
    pub allow_path: Vec<PathBuf>,
}

/// Default of `--max-pixels`: 8192 × 8192.
pub const MAX_PIXELS: u64 = 8192 * 8192;

impl LimitArgs {
    /// The scene-loading limits.
    pub fn scene(&self) -> crate::scene::Limits {
        crate::scene::Limits {
            max_bytes: self.max_scene_bytes,
            max_objects: self.max_objects,
            max_image_pixels: self.max_image_pixels,
        }
    }

    /// The scene-loading options: the limits and the allowed directories.
    pub fn options(&self) -> crate::scene::Options {
        crate::scene::Options { limits: self.scene(), base: None, allowed: self.allow_path.clone() }
    }
}

/// An exposure in stops: a finite number within ±64 (beyond, every value saturates).
fn parse_exposure(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v.abs() <= 64.0 => Ok(v),
        _ => Err(format!("expected a number of stops from -64 to 64, found {s:?}")),
    }
}

fn parse_bit_depth(s: &str) -> Result<u8, String> {
    match s {
        "8" => Ok(8),
        "16" => Ok(16),
        _ => Err(format!("expected 8 or 16, found \"{s}\"")),
    }
}

fn parse_seconds(s: &str) -> Result<f64, String> {
    let min = crate::checkpoint::MIN_EVERY.as_secs_f64();
    match s.parse::<f64>() {
        // The upper bound keeps `Duration::from_secs_f64` from overflowing.
        Ok(x) if (min..=1e9).contains(&x) => Ok(x),
        _ => Err(format!(
            "expected a number of seconds from {min} to 1e9, found {}",
            crate::error::quote(s)
        )),
    }
}
