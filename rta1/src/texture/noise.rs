//! Perlin's improved noise (Perlin 2002, "Improving Noise", SIGGRAPH) and turbulence.
//!
//! With `X = ⌊x⌋ mod 256` (likewise `Y`, `Z`), the fractional parts `x' = x − ⌊x⌋`, and the
//! fade `f(t) = 6t⁵ − 15t⁴ + 10t³`,
//!
//! `noise(x, y, z) = lerp(f(z'), lerp(f(y'), lerp(f(x'), g₀₀₀, g₁₀₀), …), …)`
//!
//! where `g_ijk = grad(p[p[p[X+i]+Y+j]+Z+k], x'−i, y'−j, z'−k)` is the dot product of the
//! offset with one of the twelve edge directions of a cube (`(±1, ±1, 0)` and its
//! permutations, four repeated to fill 16), chosen by the low four bits of the hash, and
//! `p` is the canonical permutation of 0…255 of Perlin's reference implementation, so that
//! `noise(3.14, 42, 7) = 0.13691995878400012` as his Java code prints. The value is 0 at
//! every lattice point and lies in [−1, 1].
//!
//! Turbulence (Perlin 1985): `turb(P) = Σ_{i<n} |noise(2ⁱ P)| / 2ⁱ`.
//!
//! Far from the origin the lattice index wraps (mod 256) exactly, since `⌊x⌋` is an
//! integer-valued `f64`; only the fraction `x'` loses bits as `|x|` grows (at 1e6,
//! about 1e-10 of a cell), so the value stays finite and in range.

/// Perlin's permutation, as in his reference implementation.
const P: [u8; 256] = [
    151, 160, 137, 91, 90, 15, 131, 13, 201, 95, 96, 53, 194, 233, 7, 225, 140, 36, 103, 30, 69,
    142, 8, 99, 37, 240, 21, 10, 23, 190, 6, 148, 247, 120, 234, 75, 0, 26, 197, 62, 94, 252, 219,
    203, 117, 35, 11, 32, 57, 177, 33, 88, 237, 149, 56, 87, 174, 20, 125, 136, 171, 168, 68, 175,
    74, 165, 71, 134, 139, 48, 27, 166, 77, 146, 158, 231, 83, 111, 229, 122, 60, 211, 133, 230,
    220, 105, 92, 41, 55, 46, 245, 40, 244, 102, 143, 54, 65, 25, 63, 161, 1, 216, 80, 73, 209, 76,
    132, 187, 208, 89, 18, 169, 200, 196, 135, 130, 116, 188, 159, 86, 164, 100, 109, 198, 173,
    186, 3, 64, 52, 217, 226, 250, 124, 123, 5, 202, 38, 147, 118, 126, 255, 82, 85, 212, 207, 206,
    59, 227, 47, 16, 58, 17, 182, 189, 28, 42, 223, 183, 170, 213, 119, 248, 152, 2, 44, 154, 163,
    70, 221, 153, 101, 155, 167, 43, 172, 9, 129, 22, 39, 253, 19, 98, 108, 110, 79, 113, 224, 232,
    178, 185, 112, 104, 218, 246, 97, 228, 251, 34, 242, 193, 238, 210, 144, 12, 191, 179, 162,
    241, 81, 51, 145, 235, 249, 14, 239, 107, 49, 192, 214, 31, 181, 199, 106, 157, 184, 84, 204,
    176, 115, 121, 50, 45, 127, 4, 150, 254, 138, 236, 205, 93, 222, 114, 67, 29, 24, 72, 243, 141,
    128, 195, 78, 66, 215, 61, 156, 180,
];

/// `p[i mod 256]`: the reference code's doubled table, without storing it twice.
#[inline]
fn p(i: usize) -> usize {
    P[i & 255] as usize
}

#[inline]
fn fade(t: f64) -> f64 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

#[inline]
fn lerp(t: f64, a: f64, b: f64) -> f64 {
    a + t * (b - a)
}

/// The dot product of `(x, y, z)` with the gradient the low four bits of `hash` choose.
#[inline]
fn grad(hash: usize, x: f64, y: f64, z: f64) -> f64 {
    let h = hash & 15;
    let u = if h < 8 { x } else { y };
    let v = if h < 4 {
        y
    } else if h == 12 || h == 14 {
        x
    } else {
        z
    };
    (if h & 1 == 0 { u } else { -u }) + (if h & 2 == 0 { v } else { -v })
}

/// The lattice cell of a coordinate (mod 256) and the fraction within it; a non-finite
/// coordinate gives cell 0 and fraction 0 (noise 0), never a NaN.
#[inline]
fn cell(x: f64) -> (usize, f64) {
    if !x.is_finite() {
        return (0, 0.0);
    }
    let f = x.floor();
    // rem_euclid keeps the index exact for any integer-valued f64.
    (f.rem_euclid(256.0) as usize, x - f)
}

/// Perlin's improved noise at `(x, y, z)`, in [−1, 1].
pub fn noise(x: f64, y: f64, z: f64) -> f64 {
    let (xi, x) = cell(x);
    let (yi, y) = cell(y);
    let (zi, z) = cell(z);
    let (u, v, w) = (fade(x), fade(y), fade(z));
    let a = p(xi) + yi;
    let aa = p(a) + zi;
    let ab = p(a + 1) + zi;
    let b = p(xi + 1) + yi;
    let ba = p(b) + zi;
    let bb = p(b + 1) + zi;
    lerp(
        w,
        lerp(
            v,
            lerp(u, grad(p(aa), x, y, z), grad(p(ba), x - 1.0, y, z)),
            lerp(u, grad(p(ab), x, y - 1.0, z), grad(p(bb), x - 1.0, y - 1.0, z)),
        ),
        lerp(
            v,
            lerp(u, grad(p(aa + 1), x, y, z - 1.0), grad(p(ba + 1), x - 1.0, y, z - 1.0)),
            lerp(
                u,
                grad(p(ab + 1), x, y - 1.0, z - 1.0),
                grad(p(bb + 1), x - 1.0, y - 1.0, z - 1.0),
            ),
        ),
    )
    .clamp(-1.0, 1.0)
}

/// Turbulence: `Σ_{i<octaves} |noise(2ⁱ P)| / 2ⁱ`, in [0, 2).
pub fn turbulence(x: f64, y: f64, z: f64, octaves: u32) -> f64 {
    let mut sum = 0.0;
    let mut scale = 1.0;
    for _ in 0..octaves {
        sum += noise(x * scale, y * scale, z * scale).abs() / scale;
        scale *= 2.0;
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    // 3.14 is Perlin's reference point, not π.
    #[allow(clippy::approx_constant)]
    fn reference_value() {
        let v = noise(3.14, 42.0, 7.0);
        let err = (v - 0.13691995878400012).abs();
        assert!(err <= 1e-12, "noise(3.14, 42, 7) = {v}, error {err:e}");
    }

    #[test]
    fn permutation_is_a_permutation() {
        let mut seen = [false; 256];
        for &v in &P {
            assert!(!seen[v as usize], "{v} twice");
            seen[v as usize] = true;
        }
    }

    #[test]
    fn zero_at_lattice_points_and_in_range() {
        assert_eq!(noise(5.0, -3.0, 200.0), 0.0);
        let mut lo: f64 = 0.0;
        let mut hi: f64 = 0.0;
        for i in 0..20_000 {
            let t = i as f64 * 0.0137;
            let v = noise(t * 1.3, t * 0.7 - 5.0, t * 2.1 + 0.3);
            lo = lo.min(v);
            hi = hi.max(v);
        }
        assert!(lo >= -1.0 && hi <= 1.0 && lo < -0.3 && hi > 0.3, "[{lo}, {hi}]");
    }

    #[test]
    fn far_from_the_origin_no_nan() {
        // Hard case: points 1e6 (and 1e15) from the origin.
        let mut worst: f64 = 0.0;
        for k in 0..1000 {
            let d = 1e6 + k as f64 * 0.377;
            for v in
                [noise(d, -d, 0.5 * d), noise(1e15 + k as f64, 3.5, -1e15), turbulence(d, d, d, 6)]
            {
                assert!(v.is_finite(), "noise at {d}: {v}");
                worst = worst.max(v.abs());
            }
        }
        assert!(worst <= 2.0, "largest |value| {worst}");
        assert_eq!(noise(f64::NAN, 1.0, f64::INFINITY), noise(0.0, 1.0, 0.0));
    }

    #[test]
    fn turbulence_sums_octaves() {
        let (x, y, z) = (0.3, 1.7, -2.2);
        let want = noise(x, y, z).abs() + noise(2.0 * x, 2.0 * y, 2.0 * z).abs() / 2.0;
        assert_eq!(turbulence(x, y, z, 2), want);
        assert_eq!(turbulence(x, y, z, 0), 0.0);
    }
}
