//! Distributed ray tracing (Cook, Porter & Carpenter 1984; thesis §3.6.6–3.6.7): every
//! quantity a single ray would fix — the point in the pixel, the point on the lens, the
//! instant in the shutter interval, the point on a lamp, the direction in a reflection
//! or transmission lobe — becomes a dimension to sample, and a pixel is the mean over
//! its samples.
//!
//! ```text
//! pixel(i, j) = 1/N Σk L(x_k, lens_k, t_k, light_k, lobe_k …)
//! ```
//!
//! The samples of one path come from a [`PathSampler`], which hands out 1-D and 2-D
//! numbers in order ("dimensions"). Two kinds:
//!
//! - [`Sampling::Sobol`] (the default): Owen-scrambled Sobol points, shuffled and
//!   scrambled per pair of dimensions with hashes of the pixel's seed (Burley,
//!   "Practical Hash-based Owen Scrambling", JCGT 2020). Each 2-D pair of sample `k`
//!   of `N` is point `k` of a (0, 2)-sequence, so the first `N` points of every pair
//!   are stratified at every power-of-two scale; the pairs are decorrelated from each
//!   other by the per-pair index shuffle.
//! - [`Sampling::Independent`]: independent uniform numbers from the pixel's PCG
//!   generator, pixel position included. Its mean squared error falls exactly as 1/N,
//!   which the convergence test relies on.
//!
//! Both are seeded from the render seed and the pixel's index only, so an image is the
//! same bits for any thread count. The warps below turn uniform numbers in [0, 1)² into
//! the distributions the tracer and the models need.

use crate::sampling::Rng;

/// How the samples of a path are drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Sampling {
    /// Owen-scrambled Sobol points (low discrepancy); pixel positions keep the
    /// tracer's stratified jitter.
    #[default]
    Sobol,
    /// Independent uniform numbers for every dimension, pixel position included.
    Independent,
}

/// The source of sample values for the paths of one pixel.
#[derive(Clone, Debug)]
pub struct PathSampler {
    kind: Sampling,
    seed: u64,
    /// The sample number, bit-reversed (the form in which it is scrambled).
    reversed_index: u32,
    dim: u32,
    rng: Rng,
    /// The scrambling seeds of the first pairs of dimensions (the same for every
    /// sample of the pixel), filled as the paths first reach them.
    seeds: [[u32; 3]; CACHED_PAIRS],
    cached: u32,
}

/// Pairs of dimensions whose scrambling seeds a pixel's sampler keeps.
const CACHED_PAIRS: usize = 24;

impl PathSampler {
    /// The sampler for pixel `pixel` of a render with `seed`.
    pub fn new(kind: Sampling, seed: u64, pixel: u64) -> PathSampler {
        // A different stream from the pixel-position generator of the same pixel.
        let rng = Rng::for_pixel(seed ^ 0xD1B5_4A32_D192_ED03, pixel);
        PathSampler {
            kind,
            seed: mix64(seed, pixel),
            reversed_index: 0,
            dim: 0,
            rng,
            seeds: [[0; 3]; CACHED_PAIRS],
            cached: 0,
        }
    }

    /// The kind of samples drawn.
    pub fn kind(&self) -> Sampling {
        self.kind
    }

    /// Starts sample number `k` of the pixel: dimensions count from 0 again.
    pub fn start(&mut self, k: u32) {
        self.reversed_index = k.reverse_bits();
        self.dim = 0;
    }

    /// The next uniform number in [0, 1) (a pair of dimensions, of which it is the
    /// first coordinate).
    pub fn next_1d(&mut self) -> f64 {
        match self.kind {
            Sampling::Independent => self.next_2d().0,
            Sampling::Sobol => {
                let (idx, [_, sx, _]) = self.shuffled_index();
                to_unit(laine_karras(idx, sx).reverse_bits())
            }
        }
    }

    /// The next uniform point in [0, 1)².
    pub fn next_2d(&mut self) -> (f64, f64) {
        match self.kind {
            Sampling::Independent => {
                self.dim += 1;
                (self.rng.next_f64(), self.rng.next_f64())
            }
            Sampling::Sobol => {
                // Burley's shuffled, scrambled pair, x = owen(sobol0(idx)) and
                // y = owen(sobol1(idx)) with idx = owen(index), computed in the
                // bit-reversed form in which the scramble works: there sobol0 is the
                // identity and sobol1 the Pascal transform, and the reversals between
                // the steps cancel (the same bits as the textbook form, tested).
                let (idx, [_, sx, sy]) = self.shuffled_index();
                let x = laine_karras(idx, sx);
                let y = laine_karras(pascal(idx), sy);
                (to_unit(x.reverse_bits()), to_unit(y.reverse_bits()))
            }
        }
    }

    /// Takes the next pair of dimensions: the sample's index shuffled for it (in
    /// bit-reversed form) and the pair's three scrambling seeds.
    fn shuffled_index(&mut self) -> (u32, [u32; 3]) {
        let d = self.dim;
        self.dim += 1;
        let seeds = match self.seeds.get(d as usize) {
            Some(s) if d < self.cached => *s,
            _ => {
                let s = pair_seeds(self.seed, d);
                // Dimensions are reached in order, so the cache fills from the front.
                if d == self.cached && (d as usize) < CACHED_PAIRS {
                    self.seeds[d as usize] = s;
                    self.cached += 1;
                }
                s
            }
        };
        (laine_karras(self.reversed_index, seeds[0]).reverse_bits(), seeds)
    }
}

/// The scrambling seeds of pair `d` of a pixel whose seed is `seed`: index shuffle, x, y.
fn pair_seeds(seed: u64, d: u32) -> [u32; 3] {
    let h = mix64(seed, u64::from(d)) as u32;
    [hash32(h ^ 0x9E37_79B9), hash32(h ^ 0x85EB_CA6B), hash32(h ^ 0xC2B2_AE35)]
}

/// The second Sobol dimension (primitive polynomial x + 1) in bit-reversed form: its
/// direction numbers are the rows of Pascal's triangle mod 2, so bit `j` of the result
/// is the parity of the bits `k ⊇ j` of `i` (Lucas: C(k, j) is odd iff `j & k == j`), a
/// superset transform done in five shift-and-mask steps instead of a loop over bits.
fn pascal(i: u32) -> u32 {
    let mut a = i;
    a ^= (a >> 1) & 0x5555_5555;
    a ^= (a >> 2) & 0x3333_3333;
    a ^= (a >> 4) & 0x0F0F_0F0F;
    a ^= (a >> 8) & 0x00FF_00FF;
    a ^= (a >> 16) & 0x0000_FFFF;
    a
}

/// The Laine–Karras permutation of a bit-reversed 32-bit fixed-point number: nested
/// uniform (Owen) scrambling of the number it is the reversal of (Burley 2020).
fn laine_karras(mut v: u32, seed: u32) -> u32 {
    v = v.wrapping_add(seed);
    v ^= v.wrapping_mul(0x6c50_b47c);
    v ^= v.wrapping_mul(0xb82f_1e52);
    v ^= v.wrapping_mul(0xc7af_e638);
    v ^= v.wrapping_mul(0x8d22_f6e6);
    v
}

fn to_unit(x: u32) -> f64 {
    f64::from(x) * (1.0 / 4_294_967_296.0)
}

fn hash32(mut x: u32) -> u32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x21f0_aaad);
    x ^= x >> 15;
    x = x.wrapping_mul(0x735a_2d97);
    x ^ (x >> 15)
}

fn mix64(a: u64, b: u64) -> u64 {
    let mut z = a ^ b.wrapping_mul(0x9E37_79B9_7F4A_7C15).rotate_left(17);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_sobol_pair_is_stratified_at_power_of_two_counts() {
        for n in [4u32, 16, 64] {
            let mut s = PathSampler::new(Sampling::Sobol, 3, 17);
            let side = f64::from(n).sqrt() as u32;
            for dim in 0..4 {
                let mut cells = Vec::new();
                for k in 0..n {
                    s.start(k);
                    for _ in 0..dim {
                        s.next_2d();
                    }
                    let (x, y) = s.next_2d();
                    assert!((0.0..1.0).contains(&x) && (0.0..1.0).contains(&y));
                    cells.push(((x * f64::from(side)) as u32, (y * f64::from(side)) as u32));
                }
                cells.sort_unstable();
                cells.dedup();
                assert_eq!(cells.len(), n as usize, "n {n} dim {dim}: one point per square cell");
            }
        }
    }

    /// The second Sobol dimension by its definition: direction numbers `v₀ = 2³¹`,
    /// `v_{k+1} = v_k ⊕ (v_k >> 1)`, one per set bit of the index.
    fn sobol1_by_definition(mut i: u32) -> u32 {
        let mut v = 1u32 << 31;
        let mut x = 0;
        while i != 0 {
            if i & 1 != 0 {
                x ^= v;
            }
            i >>= 1;
            v ^= v >> 1;
        }
        x
    }

    /// Burley's Owen scramble as written in the paper (reverse, permute, reverse).
    fn owen_scramble(x: u32, seed: u32) -> u32 {
        laine_karras(x.reverse_bits(), seed).reverse_bits()
    }

    #[test]
    fn the_sampler_gives_the_bits_of_the_textbook_shuffled_scrambled_sobol_pair() {
        let mut rng = Rng::for_pixel(5, 9);
        let mut words: Vec<u32> =
            (0..4000).map(|_| (rng.next_f64() * 4_294_967_296.0) as u32).collect();
        words.extend([0, 1, 2, 3, 255, 256, u32::MAX, 1 << 31]);
        for &i in &words {
            assert_eq!(pascal(i).reverse_bits(), sobol1_by_definition(i), "index {i:#x}");
        }
        for (pixel, k) in [(0u64, 0u32), (17, 1), (40_000, 255), (3, 1 << 20), (8, u32::MAX)] {
            let mut s = PathSampler::new(Sampling::Sobol, 11, pixel);
            // A sample drawn before, with fewer pairs: the later one reads the seeds
            // it cached and computes the rest.
            s.start(k ^ 5);
            for _ in 0..7 {
                s.next_2d();
            }
            s.start(k);
            // Past the cached pairs too, and 1-D draws (the first coordinate of a pair).
            for d in 0..(CACHED_PAIRS as u64 + 6) {
                let h = mix64(mix64(11, pixel), d) as u32;
                let idx = owen_scramble(k, hash32(h ^ 0x9E37_79B9));
                let x = owen_scramble(idx.reverse_bits(), hash32(h ^ 0x85EB_CA6B));
                let y = owen_scramble(sobol1_by_definition(idx), hash32(h ^ 0xC2B2_AE35));
                if d % 3 == 1 {
                    assert_eq!(s.next_1d(), to_unit(x), "pixel {pixel} sample {k} pair {d}");
                } else {
                    assert_eq!(
                        s.next_2d(),
                        (to_unit(x), to_unit(y)),
                        "pixel {pixel} sample {k} pair {d}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_pixel_sampler_depends_only_on_seed_pixel_and_index() {
        let draw = |seed, pixel, k| {
            let mut s = PathSampler::new(Sampling::Sobol, seed, pixel);
            s.start(k);
            s.next_2d()
        };
        assert_eq!(draw(1, 2, 3), draw(1, 2, 3));
        assert_ne!(draw(1, 2, 3), draw(1, 3, 3));
        assert_ne!(draw(1, 2, 3), draw(2, 2, 3));
    }
}
