//! Deterministic random numbers and pixel sample positions.
//!
//! Every pixel draws from its own generator, seeded from the render seed and the pixel's
//! index, so an image does not depend on which thread rendered which pixel, nor on
//! the order tiles finish in.

pub mod sobol;
pub mod warps;

/// A small, fast generator (PCG-XSH-RR 64/32, O'Neill 2014).
#[derive(Clone, Debug)]
pub struct Rng {
    state: u64,
}

impl Rng {
    /// The generator for pixel `index` of a render with `seed`.
    pub fn for_pixel(seed: u64, index: u64) -> Rng {
        let mut rng = Rng { state: splitmix(seed ^ splitmix(index)) };
        rng.next_u32();
        rng
    }

    /// The next 32 random bits.
    pub fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = old.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        let rot = (old >> 59) as u32;
        xorshifted.rotate_right(rot)
    }

    /// A uniform number in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        f64::from(self.next_u32()) * (1.0 / 4_294_967_296.0)
    }
}

fn splitmix(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Where in a pixel its samples fall.
///
/// One sample is the pixel centre (the thesis's single ray). When `spp` is a square
/// n², the pixel is split into an n × n grid with one jittered sample per cell; any
/// other count uses a Latin-hypercube (n-rooks) pattern, stratified along both axes.
#[derive(Clone, Copy, Debug)]
pub struct PixelSampler {
    spp: u32,
    grid: u32,
    pattern: u32,
}

impl PixelSampler {
    /// The sampler for one pixel; draws the pixel's pattern seed from `rng`.
    pub fn new(spp: u32, rng: &mut Rng) -> PixelSampler {
        let n = f64::from(spp.max(1)).sqrt().round() as u32;
        let grid = if n * n == spp { n } else { 0 };
        let pattern = if spp > 1 && grid == 0 { rng.next_u32() } else { 0 };
        PixelSampler { spp: spp.max(1), grid, pattern }
    }

    /// Offset of sample `k` within the pixel, in [0, 1)².
    pub fn offset(&self, k: u32, rng: &mut Rng) -> (f64, f64) {
        if self.spp == 1 {
            return (0.5, 0.5);
        }
        if self.grid > 0 {
            let n = self.grid;
            let s = 1.0 / f64::from(n);
            ((f64::from(k % n) + rng.next_f64()) * s, (f64::from(k / n) + rng.next_f64()) * s)
        } else {
            let s = 1.0 / f64::from(self.spp);
            let ky = permute(k, self.spp, self.pattern);
            ((f64::from(k) + rng.next_f64()) * s, (f64::from(ky) + rng.next_f64()) * s)
        }
    }
}

/// Kensler's hashed permutation of `i` in `[0, n)` (Correlated Multi-Jittered
/// Sampling, 2013): a bijection for every pattern seed `p`.
pub(crate) fn permute(mut i: u32, n: u32, p: u32) -> u32 {
    let mut w = n - 1;
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    loop {
        i ^= p;
        i = i.wrapping_mul(0xe170_893d);
        i ^= p >> 16;
        i ^= (i & w) >> 4;
        i ^= p >> 8;
        i = i.wrapping_mul(0x0929_eb3f);
        i ^= p >> 23;
        i ^= (i & w) >> 1;
        i = i.wrapping_mul(1 | p >> 27);
        i = i.wrapping_mul(0x6935_fa69);
        i ^= (i & w) >> 11;
        i = i.wrapping_mul(0x74dc_b303);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0x9e50_1cc3);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0xc860_a3df);
        i &= w;
        i ^= i >> 5;
        if i < n {
            return (i.wrapping_add(p)) % n;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pixel_generator_depends_only_on_seed_and_index() {
        let a: Vec<u32> = (0..4).map(|_| Rng::for_pixel(7, 99).next_u32()).collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]));
        assert_ne!(Rng::for_pixel(7, 99).next_u32(), Rng::for_pixel(7, 100).next_u32());
    }

    #[test]
    fn jittered_samples_fall_one_per_stratum() {
        for spp in [4u32, 9, 5, 7] {
            let mut rng = Rng::for_pixel(1, 2);
            let sampler = PixelSampler::new(spp, &mut rng);
            let pts: Vec<_> = (0..spp).map(|k| sampler.offset(k, &mut rng)).collect();
            let n = f64::from(spp).sqrt().round() as u32;
            let strata = if n * n == spp { n } else { spp };
            let mut cells: Vec<(u32, u32)> = pts
                .iter()
                .map(|p| ((p.0 * f64::from(strata)) as u32, (p.1 * f64::from(strata)) as u32))
                .collect();
            cells.sort_unstable();
            cells.dedup();
            assert_eq!(cells.len(), spp as usize, "spp {spp}: one sample per cell");
            let mut ys: Vec<u32> = cells.iter().map(|c| c.1).collect();
            ys.sort_unstable();
            ys.dedup();
            assert_eq!(ys.len(), strata as usize, "spp {spp}: every row stratum used");
            assert!(pts.iter().all(|p| (0.0..1.0).contains(&p.0) && (0.0..1.0).contains(&p.1)));
        }
    }

    #[test]
    fn one_sample_is_the_pixel_centre() {
        let mut rng = Rng::for_pixel(0, 0);
        assert_eq!(PixelSampler::new(1, &mut rng).offset(0, &mut rng), (0.5, 0.5));
    }
}
