//! Error metrics of an image against a reference (linear RGB, per channel).
//!
//! ```text
//! RMSE   = √( 1/(3P) Σ_p Σ_c (v − ref)² )
//! relMSE = 1/(3P) Σ_p Σ_c (v − ref)² / (ref + 0.01)²      (pbrt-v4's relative MSE)
//! ```
//!
//! The 0.01 keeps black reference pixels from dividing by zero; relMSE weighs an error
//! by the brightness the eye compares it with, so dark corners count as much as
//! highlights.

use rta2::Linear;

/// The offset `ε` of relMSE's denominator `(ref + ε)²`.
pub const REL_EPSILON: f64 = 0.01;

/// Root mean squared error over all pixels and channels.
pub fn rmse(v: &[Linear], reference: &[Linear]) -> f64 {
    mean(v, reference, |a, r| (a - r) * (a - r)).sqrt()
}

/// Relative mean squared error, `(v − ref)² / (ref + 0.01)²` averaged.
pub fn rel_mse(v: &[Linear], reference: &[Linear]) -> f64 {
    mean(v, reference, |a, r| (a - r) * (a - r) / ((r + REL_EPSILON) * (r + REL_EPSILON)))
}

/// The per-pixel relative error `√(mean_c (v − ref)² / (ref + 0.01)²)`, for error maps.
pub fn rel_error_map(v: &[Linear], reference: &[Linear]) -> Vec<f64> {
    v.iter()
        .zip(reference)
        .map(|(a, r)| {
            let s: f64 = (0..3)
                .map(|c| {
                    let (a, r) = (f64::from(a[c]), f64::from(r[c]));
                    (a - r) * (a - r) / ((r + REL_EPSILON) * (r + REL_EPSILON))
                })
                .sum();
            (s / 3.0).sqrt()
        })
        .collect()
}

fn mean(v: &[Linear], reference: &[Linear], f: impl Fn(f64, f64) -> f64) -> f64 {
    let n = v.len().min(reference.len());
    if n == 0 {
        return 0.0;
    }
    let s: f64 = v
        .iter()
        .zip(reference)
        .map(|(a, r)| (0..3).map(|c| f(f64::from(a[c]), f64::from(r[c]))).sum::<f64>())
        .sum();
    s / (3 * n) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metrics_of_a_known_difference() {
        let r = vec![[1.0f32, 0.0, 0.5]; 4];
        let v = vec![[1.5f32, 0.0, 0.5]; 4];
        assert!((rmse(&v, &r) - (0.25f64 / 3.0).sqrt()).abs() < 1e-12);
        assert!((rel_mse(&v, &r) - 0.25 / (1.01f64 * 1.01) / 3.0).abs() < 1e-12);
        assert_eq!(rmse(&r, &r), 0.0);
    }
}
