//! Solid textures (`rta1::texture`), the figures printed: Perlin's improved noise against
//! his reference value, and hard case X1 of `tests/HARD_CASES.md` (noise, turbulence and
//! the four patterns far from the origin and at non-finite points: finite and in range).

use glam::DVec3;
use rta1::texture::noise::{noise, turbulence};
use rta1::texture::{Pattern, Texture};

#[test]
// 3.14 is Perlin's reference point, not π.
#[allow(clippy::approx_constant)]
fn perlins_reference_value() {
    let v = noise(3.14, 42.0, 7.0);
    let err = (v - 0.13691995878400012).abs();
    println!("noise(3.14, 42, 7) = {v:.17} (reference 0.13691995878400012), error {err:e}");
    assert!(err <= 1e-12, "noise(3.14, 42, 7) = {v}");
}

#[test]
fn x1_textures_far_from_the_origin() {
    let mut worst: f64 = 0.0;
    let mut nan = 0;
    for k in 0..1000 {
        let d = 1e6 + k as f64 * 0.377;
        for v in [
            noise(d, -d, 0.5 * d),
            noise(1e15 + k as f64, 3.5, -1e15),
            turbulence(d, d, d, 6) / 2.0,
            noise(f64::NAN, d, f64::INFINITY),
        ] {
            nan += usize::from(!v.is_finite());
            worst = worst.max(v.abs());
        }
    }
    println!("X1 noise: {nan} NaN, largest |value| {worst} (bound 1) at 1e6 and 1e15");
    assert_eq!(nan, 0);
    assert!(worst <= 1.0);
    for pattern in [Pattern::Checker, Pattern::Marble, Pattern::Wood, Pattern::Granite] {
        let t = Texture { pattern, colour: DVec3::ONE, size: 0.5, turbulence: 0.7 };
        let (mut lo, mut hi, mut bad) = (1.0f64, 0.0f64, 0);
        for k in 0..5000 {
            let s = k as f64 * 0.0173;
            for q in [DVec3::new(s, 0.3 * s, -s), DVec3::splat(1e6 + s), DVec3::new(-1e6, s, 1e6)] {
                let v = t.value(q);
                bad +=
                    usize::from(!(0.0..=1.0).contains(&v) || v.to_bits() != t.value(q).to_bits());
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        println!(
            "X1 {}: values at 15 000 points (10 000 of them 1e6 from the origin) in [{lo:.4}, {hi:.4}], {bad} out of range or not repeatable",
            pattern.name()
        );
        assert_eq!(bad, 0);
        assert!(hi - lo > 0.3, "{pattern:?} is nearly constant");
    }
}
