//! `rta render --aa`: how a pixel is antialiased, resolved once from the flags into
//! [`crate::render::Settings::adaptive`].
//!
//! `--aa none` (the default) takes `--spp` stratified samples per pixel;
//! `--aa adaptive` is Whitted's (1980) adaptive supersampling as POV-Ray 3.7's method 2
//! (`+AM2 +A0.3 +R3`), implemented in [`rta1::trace::adaptive`]: `--aa-threshold`,
//! `--aa-depth` and `--aa-jitter` are POV-Ray's `+A`, `+R` and `+J`, and
//! `--aa-contrast` replaces the threshold with Mitchell's (1987) per-channel contrast.
//! `--aa cone` is Amanatides' (1984) cone tracing, [`rta1::trace::cone`], resolved into
//! [`crate::render::Settings::cone`]: `--aa-fragments` is the length of its fraction
//! list, `--aa-hard-shadows` turns its shadow cones off.

use crate::Error;
use rta1::trace::adaptive::{Adaptive, MAX_DEPTH};
use rta1::trace::cone::{Cone, MAX_FRAGMENTS};

/// `--aa` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// `--spp` stratified samples per pixel.
    None,
    /// Adaptive supersampling from the pixel corners.
    Adaptive,
    /// One cone per pixel (Amanatides 1984).
    Cone,
}

/// The antialiasing flags of `rta render`.
#[derive(clap::Args, Debug, Clone)]
pub struct AaArgs {
    /// Antialiasing: `none` takes `--spp` samples per pixel; `adaptive` traces the
    /// pixel corners (shared with the neighbours, on a lattice of the whole frame, so a
    /// split frame is the same bits) and cuts a pixel in four, recursively, while its
    /// corners differ by `--aa-threshold` or more (POV-Ray's `+AM2`, Whitted 1980).
    /// `--stats` prints the samples per pixel. `cone` traces one cone per pixel
    /// (Amanatides 1984): the exact fractions of it that spheres, the floor and
    /// cylinders cover, blended nearest first, each shaded by one ray, and shadow cones
    /// towards lamps with a radius (penumbrae); pixels whose cone meets another
    /// primitive take `--spp` rays instead (`--stats` counts them).
    #[arg(long, value_enum, default_value_t = Method::None)]
    pub aa: Method,

    /// With `--aa adaptive`: cut a square when two of its corners differ by T or more,
    /// POV-Ray's difference |Δr| + |Δg| + |Δb| of colours raised to 1/2.5 (0 to 3;
    /// 0 cuts every square) [default: 0.3, POV-Ray's +A0.3].
    #[arg(long, value_name = "T", value_parser = parse_threshold)]
    pub aa_threshold: Option<f64>,

    /// With `--aa adaptive`: at most D − 1 cuts of a pixel, as POV-Ray's `+RD` (D = 3:
    /// up to a 5 × 5 grid of samples; 1: the corners alone) [default: 3].
    #[arg(long, value_name = "D", value_parser = clap::value_parser!(u32).range(1..=MAX_DEPTH as i64))]
    pub aa_depth: Option<u32>,

    /// With `--aa adaptive`: move every sample by a random amount up to a quarter of
    /// the sample spacing each way (deterministic: seeded by `--seed` and the sample's
    /// place), as POV-Ray's `+J`.
    #[arg(long)]
    pub aa_jitter: bool,

    /// With `--aa adaptive`: cut a square when, for some channel, the contrast
    /// (max − min) / (max + min) of its corners exceeds that channel's threshold
    /// (Mitchell 1987, who used 0.4,0.3,0.6), instead of `--aa-threshold`.
    #[arg(long, value_name = "R,G,B", value_parser = parse_contrast, conflicts_with = "aa_threshold")]
    pub aa_contrast: Option<[f64; 3]>,

    /// With `--aa cone`: keep at most N partial occluders per cone, nearest first
    /// (Amanatides' fraction list; what lies behind the N-th is the ray along the
    /// cone's axis) [default: 8].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=MAX_FRAGMENTS as i64))]
    pub aa_fragments: Option<u32>,

    /// With `--aa cone`: one shadow ray to each lamp's centre instead of a shadow cone
    /// over its sphere (no penumbrae).
    #[arg(long)]
    pub aa_hard_shadows: bool,
}

impl AaArgs {
    /// The adaptive settings, or `None` for `--aa none`; refuses the adaptive flags
    /// without `--aa adaptive`, and more than one sample per pixel with it (`spp`: the
    /// samples per pixel the flags or the scene file ask for).
    pub fn resolve(&self, spp: u32) -> Result<Option<Adaptive>, Error> {
        let tuned = self.aa_threshold.is_some()
            || self.aa_depth.is_some()
            || self.aa_jitter
            || self.aa_contrast.is_some();
        match self.aa {
            Method::None | Method::Cone if tuned => Err(Error::Input(
                "--aa-threshold, --aa-depth, --aa-jitter and --aa-contrast need --aa adaptive"
                    .to_owned(),
            )),
            Method::None | Method::Cone => Ok(None),
            Method::Adaptive if spp > 1 => Err(Error::Input(format!(
                "--aa adaptive chooses its own samples: drop --spp {spp} (or the scene's spp)"
            ))),
            Method::Adaptive => {
                let d = Adaptive::default();
                Ok(Some(Adaptive {
                    threshold: self.aa_threshold.unwrap_or(d.threshold),
                    depth: self.aa_depth.unwrap_or(d.depth),
                    jitter: self.aa_jitter,
                    contrast: self.aa_contrast,
                }))
            }
        }
    }
}

impl AaArgs {
    /// The cone tracing settings, or `None` without `--aa cone`; refuses the cone
    /// flags without it.
    pub fn cone(&self) -> Result<Option<Cone>, Error> {
        match self.aa {
            Method::Cone => {
                let d = Cone::default();
                Ok(Some(Cone {
                    fragments: self.aa_fragments.map_or(d.fragments, |n| n as usize),
                    shadows: !self.aa_hard_shadows,
                }))
            }
            _ if self.aa_fragments.is_some() || self.aa_hard_shadows => {
                Err(Error::Input("--aa-fragments and --aa-hard-shadows need --aa cone".to_owned()))
            }
            _ => Ok(None),
        }
    }
}

fn parse_threshold(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if (0.0..=3.0).contains(&v) => Ok(v),
        _ => Err(format!("expected a colour difference from 0 to 3, found {s:?}")),
    }
}

fn parse_contrast(s: &str) -> Result<[f64; 3], String> {
    let bad = || format!("expected three contrasts from 0 to 1, as 0.4,0.3,0.6, found {s:?}");
    let v: Vec<f64> = s
        .split(',')
        .map(|p| p.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad())?;
    match v[..] {
        [r, g, b] if v.iter().all(|c| (0.0..=1.0).contains(c)) => Ok([r, g, b]),
        _ => Err(bad()),
    }
}
