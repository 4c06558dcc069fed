//! Reflection and refraction directions (thesis §2.3.1, §2.3.3, §4.3.7, §4.4).

use glam::DVec3;

/// Perfect specular reflection `R = I − 2(N·I)N` of the incident direction `i`.
pub fn reflect(i: DVec3, n: DVec3) -> DVec3 {
    i - 2.0 * n.dot(i) * n
}

/// Snell refraction of the unit incident direction `i` at a surface with unit normal
/// `n` facing the incident side (`n · i < 0`), with `eta = n_i / n_t`:
///
/// `T = η I + (η cos θi − √(1 + η² (cos² θi − 1))) N`,  `cos θi = −N·I`.
///
/// Returns `None` for total internal reflection (negative radicand); the thesis then
/// uses the mirror direction, which the caller does.
pub fn refract(i: DVec3, n: DVec3, eta: f64) -> Option<DVec3> {
    let cos_i = (-n.dot(i)).clamp(-1.0, 1.0);
    let k = 1.0 + eta * eta * (cos_i * cos_i - 1.0);
    if k < 0.0 {
        return None;
    }
    Some((eta * i + (eta * cos_i - k.sqrt()) * n).normalize())
}

/// The critical angle, in radians, for light leaving a medium of index `n_i` into one
/// of index `n_t < n_i`.
pub fn critical_angle(n_i: f64, n_t: f64) -> f64 {
    (n_t / n_i).asin()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflection_mirrors_the_normal_component() {
        let i = DVec3::new(1.0, -1.0, 0.0).normalize();
        let r = reflect(i, DVec3::Y);
        assert_eq!(r, DVec3::new(i.x, -i.y, 0.0));
    }

    #[test]
    fn refraction_obeys_snell() {
        let theta_i = 40f64.to_radians();
        let i = DVec3::new(theta_i.sin(), -theta_i.cos(), 0.0);
        let t = refract(i, DVec3::Y, 1.0 / 1.5).unwrap_or_default();
        let sin_t = t.x;
        assert!((sin_t - theta_i.sin() / 1.5).abs() < 1e-15);
        assert!((t.length() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn total_internal_reflection_starts_at_the_critical_angle() {
        let c = critical_angle(1.5, 1.0);
        assert!((c - (1.0f64 / 1.5).asin()).abs() < 1e-15);
        for (delta, tir) in [(-1e-3, false), (-1e-6, false), (1e-6, true), (1e-3, true)] {
            let th = c + delta;
            let i = DVec3::new(th.sin(), -th.cos(), 0.0);
            assert_eq!(refract(i, DVec3::Y, 1.5).is_none(), tir, "delta {delta}");
        }
    }

    #[test]
    fn exactly_at_the_critical_angle_the_answer_is_finite_and_grazing() {
        let c = critical_angle(1.5, 1.0);
        let i = DVec3::new(c.sin(), -c.cos(), 0.0);
        match refract(i, DVec3::Y, 1.5) {
            None => {}
            Some(t) => {
                assert!(t.is_finite());
                assert!(
                    t.y.abs() < 1e-6,
                    "a transmitted ray at the critical angle grazes the surface: {t}"
                );
            }
        }
    }

    #[test]
    fn refraction_is_reversible() {
        let theta = 25f64.to_radians();
        let i = DVec3::new(theta.sin(), -theta.cos(), 0.0);
        let t = refract(i, DVec3::Y, 1.0 / 1.52).unwrap_or_default();
        let back = refract(-t, -DVec3::Y, 1.52).unwrap_or_default();
        assert!((back + i).length() < 1e-15);
    }

    #[test]
    fn normal_incidence_passes_straight_through() {
        let t = refract(-DVec3::Y, DVec3::Y, 1.0 / 1.33);
        assert_eq!(t, Some(-DVec3::Y));
    }
}
