//! Adaptive supersampling: Whitted (1980, "An Improved Illumination Model for Shaded
//! Display", §4) as POV-Ray 3.7 does it (`+AM2`, `TraceTask::AdaptiveSupersamplingM2`).
//!
//! ```text
//! square(corners c₀₀ c₁₀ c₀₁ c₁₁, cuts left):
//!     cuts left > 0 and some pair (a, b) of the four has  d(a, b) ≥ threshold
//!         → trace the four edge midpoints and the centre; the mean of square(quarter)
//!     else → (c₀₀ + c₁₀ + c₀₁ + c₁₁) / 4
//! d(a, b) = |a'r − b'r| + |a'g − b'g| + |a'b − b'b|,   a' = max(a, 0)^(1/2.5)
//! ```
//!
//! The colour difference is POV-Ray's (`ColourDistanceRGBT` of colours encoded with
//! `Antialias_Gamma` 2.5, its default): the sum of the channels' absolute differences,
//! taken where the eye sees differences, after a display-like power curve. A pixel is
//! cut at most `depth − 1` times, as POV-Ray's `+Rdepth` is: depth 3 gives at most a
//! 5 × 5 grid of samples per pixel, depth 1 the corners alone.
//!
//! Instead of the distance, Mitchell's (1987, "Generating Antialiased Images at Low
//! Sampling Densities", §3) contrast can decide: per channel `C = (max − min) / (max +
//! min)` over the four corners, the square cut when any channel's `C` exceeds its own
//! threshold (Mitchell's are 0.4, 0.3, 0.6 for red, green, blue, after the eye's
//! response to each).
//!
//! Samples sit on a lattice of the whole frame, `2^(depth−1)` points per pixel side
//! (point `(X, Y)` at `(X, Y) / 2^(depth−1)` in pixel units). A point's colour depends
//! only on its place: its jitter (`--aa-jitter`: up to a quarter of the spacing each
//! way, so neighbours never swap) and its path sampler (lens, shutter, a model's
//! samples) are seeded by the render seed and the point's index. Within a block every
//! point is traced once — a pixel shares its corners and its edges' samples with its
//! neighbours (POV-Ray shares only the corners) — and a point on a block's border, traced
//! by both blocks, has the same colour in each. So the image is the same bits for any split of the frame into
//! blocks, tiles, crops or threads, and only the ray count depends on the blocks.

use super::{finite_or_counted, Context, Frame, RayCounts, Sample, ShadowCache, Tracer};
use crate::sampling::sobol::PathSampler;
use crate::sampling::warps::concentric_disc;
use crate::sampling::Rng;
use crate::Rgb;
use std::collections::HashMap;

/// The settings of adaptive supersampling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Adaptive {
    /// Cut a square when two of its corners differ by this much or more (POV-Ray's
    /// colour difference, see the module doc); 0 cuts every square.
    pub threshold: f64,
    /// The most cuts of a pixel plus one (POV-Ray's `+R`), from 1 to [`MAX_DEPTH`].
    pub depth: u32,
    /// Move every sample by a random amount (the same for a lattice point wherever it
    /// is used) up to a quarter of the lattice spacing each way.
    pub jitter: bool,
    /// Mitchell's per-channel contrast thresholds, used instead of `threshold`.
    pub contrast: Option<[f64; 3]>,
}

/// The deepest `depth`: 2^8 lattice points per pixel side, as POV-Ray's `+R9`.
pub const MAX_DEPTH: u32 = 9;

/// POV-Ray's `Antialias_Gamma` default: colours are compared after the power 1/2.5.
const COMPARE_GAMMA: f64 = 2.5;

impl Default for Adaptive {
    /// POV-Ray's `+AM2 +A0.3 +R3`, without jitter.
    fn default() -> Adaptive {
        Adaptive { threshold: 0.3, depth: 3, jitter: false, contrast: None }
    }
}

impl Adaptive {
    /// Lattice points per pixel side: `2^(depth − 1)`.
    pub(crate) fn points_per_pixel_side(&self) -> u32 {
        1 << (self.depth.clamp(1, MAX_DEPTH) - 1)
    }

    /// The most samples one pixel can take alone: `(2^(depth−1) + 1)²`.
    pub fn max_samples_per_pixel(&self) -> u64 {
        let n = u64::from(self.points_per_pixel_side()) + 1;
        n * n
    }

    /// Whether the square with these corners is to be cut.
    fn differ(&self, c: &[Rgb; 4]) -> bool {
        match self.contrast {
            Some(t) => (0..3).any(|k| {
                let v = c.map(|x| x[k]);
                let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
                    (lo.min(x), hi.max(x))
                });
                // Black corners (or negative values) have no contrast.
                hi + lo > 0.0 && (hi - lo) / (hi + lo) > t[k]
            }),
            None => {
                let e = c.map(encode);
                (0..4).any(|a| (a + 1..4).any(|b| distance(e[a], e[b]) >= self.threshold))
            }
        }
    }
}

/// A colour as POV-Ray compares it: each channel clamped at 0 and raised to 1/2.5.
fn encode(c: Rgb) -> Rgb {
    c.max(Rgb::ZERO).powf(1.0 / COMPARE_GAMMA)
}

/// The sum of the absolute channel differences.
fn distance(a: Rgb, b: Rgb) -> f64 {
    (a - b).abs().element_sum()
}

/// The lattice points of one block: the colours traced so far, and what tracing needs.
struct Lattice<'t, 'c> {
    tracer: &'t Tracer<'t>,
    aa: Adaptive,
    frame: Frame,
    /// Points per pixel side.
    s: u32,
    /// The points on pixel borders (shared with the neighbours), for the whole block.
    borders: HashMap<u64, Rgb>,
    /// The points inside the current pixel, which no other pixel uses: emptied after
    /// each pixel, so a block at depth 9 holds one pixel's 255² inner points, not the
    /// block's 4097².
    inner: HashMap<u64, Rgb>,
    counts: &'c mut RayCounts,
    shadow_cache: &'c mut ShadowCache,
}

impl Lattice<'_, '_> {
    /// The index of point `(x, y)` in the frame's lattice.
    fn index(&self, x: u32, y: u32) -> u64 {
        u64::from(y) * (u64::from(self.frame.width) * u64::from(self.s) + 1) + u64::from(x)
    }

    /// The colour at lattice point `(x, y)`, traced the first time it is asked for.
    fn at(&mut self, x: u32, y: u32) -> Rgb {
        let index = self.index(x, y);
        let border = x.is_multiple_of(self.s) || y.is_multiple_of(self.s);
        let known = if border { &self.borders } else { &self.inner };
        if let Some(&c) = known.get(&index) {
            return c;
        }
        let c = self.trace(x, y, index);
        if border { &mut self.borders } else { &mut self.inner }.insert(index, c);
        c
    }

    /// Traces the camera ray of lattice point `(x, y)`: a function of the point alone.
    fn trace(&mut self, x: u32, y: u32, index: u64) -> Rgb {
        let tracer = self.tracer;
        let Frame { width, height, seed, .. } = self.frame;
        let spacing = 1.0 / f64::from(self.s);
        let (mut px, mut py) = (f64::from(x) * spacing, f64::from(y) * spacing);
        if self.aa.jitter {
            let mut rng = Rng::for_pixel(seed ^ 0xA5A5_5A5A_C3C3_3C3C, index);
            px += (rng.next_f64() - 0.5) * 0.5 * spacing;
            py += (rng.next_f64() - 0.5) * 0.5 * spacing;
        }
        // Lattice indices are not pixel indices: a stream of their own.
        let mut path = PathSampler::new(tracer.sampling, seed ^ 0x3C6E_F372_FE94_F82B, index);
        path.start(0);
        let camera = &tracer.scene.camera;
        if !camera.covers(px, py, width, height) {
            // Outside a fisheye's circle no ray is traced: the corner is black.
            return Rgb::ZERO;
        }
        let ray = if camera.aperture > 0.0 {
            let lens = concentric_disc(path.next_2d());
            camera.ray_through_lens(px, py, width, height, lens)
        } else {
            camera.ray(px, py, width, height)
        };
        let (open, close) = camera.shutter;
        let time = if close > open { open + (close - open) * path.next_1d() } else { open };
        let mut dropped = 0.0;
        let sample = Sample {
            dropped: &mut dropped,
            counts: &mut *self.counts,
            sampler: &mut path,
            shadow_cache: &mut *self.shadow_cache,
            record: None,
        };
        let c = Context::camera(tracer, sample, time, None).radiance(&ray);
        finite_or_counted(c, self.counts)
    }

    /// The colour of the square with corner `(x, y)` and side `step` lattice spacings,
    /// which may be cut `cuts` more times.
    fn square(&mut self, x: u32, y: u32, step: u32, cuts: u32) -> Rgb {
        let c = [
            self.at(x, y),
            self.at(x + step, y),
            self.at(x, y + step),
            self.at(x + step, y + step),
        ];
        if cuts == 0 || step < 2 || !self.aa.differ(&c) {
            return (c[0] + c[1] + c[2] + c[3]) / 4.0;
        }
        let h = step / 2;
        // The five new points in POV-Ray's order (left, top, right, bottom, centre), so a
        // ray count compares with its own.
        for (dx, dy) in [(0, h), (h, 0), (step, h), (h, step), (h, h)] {
            self.at(x + dx, y + dy);
        }
        let q = [
            self.square(x, y, h, cuts - 1),
            self.square(x, y + h, h, cuts - 1),
            self.square(x + h, y, h, cuts - 1),
            self.square(x + h, y + h, h, cuts - 1),
        ];
        (q[0] + q[1] + q[2] + q[3]) / 4.0
    }
}

impl Tracer<'_> {
    /// The pixels of the block `(x, y, width, height)` of `frame` (row by row), by
    /// adaptive supersampling (see the module doc). Every lattice point of the block is
    /// traced once; `counts` gets the rays.
    pub fn adaptive_block(
        &self,
        aa: &Adaptive,
        frame: Frame,
        block: (u32, u32, u32, u32),
        counts: &mut RayCounts,
        shadow_cache: &mut ShadowCache,
    ) -> Vec<Rgb> {
        let (x0, y0, w, h) = block;
        let s = aa.points_per_pixel_side();
        let cuts = aa.depth.clamp(1, MAX_DEPTH) - 1;
        let mut lattice = Lattice {
            tracer: self,
            aa: *aa,
            frame,
            s,
            borders: HashMap::new(),
            inner: HashMap::new(),
            counts,
            shadow_cache,
        };
        let mut out = Vec::with_capacity((w * h) as usize);
        for j in y0..y0 + h {
            for i in x0..x0 + w {
                out.push(lattice.square(i * s, j * s, s, cuts));
                lattice.inner.clear();
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn povray_distance_is_the_sum_of_encoded_differences() {
        let (a, b) = (Rgb::new(1.0, 0.0, 0.0), Rgb::new(0.0, 0.0, 0.0));
        assert_eq!(distance(encode(a), encode(b)), 1.0);
        let g = 0.5f64.powf(0.4);
        let d = distance(encode(Rgb::splat(0.5)), encode(Rgb::ZERO));
        assert!((d - 3.0 * g).abs() < 1e-15, "{d}");
    }

    #[test]
    fn threshold_zero_cuts_equal_corners_and_contrast_does_not() {
        let c = [Rgb::splat(0.2); 4];
        assert!(Adaptive { threshold: 0.0, ..Adaptive::default() }.differ(&c));
        assert!(!Adaptive { threshold: 1e-9, ..Adaptive::default() }.differ(&c));
        let mitchell = Adaptive { contrast: Some([0.4, 0.3, 0.6]), ..Adaptive::default() };
        assert!(!mitchell.differ(&c));
        // Green 0.2 against 0.5: contrast 0.3 / 0.7 = 0.43 > 0.3.
        let g = [Rgb::splat(0.2), Rgb::new(0.2, 0.5, 0.2), Rgb::splat(0.2), Rgb::splat(0.2)];
        assert!(mitchell.differ(&g));
        assert!(!mitchell.differ(&[Rgb::ZERO; 4]), "black has no contrast");
    }

    #[test]
    fn depth_sets_the_lattice() {
        let aa = |depth| Adaptive { depth, ..Adaptive::default() };
        assert_eq!(aa(1).max_samples_per_pixel(), 4);
        assert_eq!(aa(3).max_samples_per_pixel(), 25);
        assert_eq!(aa(9).points_per_pixel_side(), 256);
    }
}
