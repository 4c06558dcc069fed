//! Pieces shared by the illumination models, as free functions named after their terms.

use crate::optics::{reflect, refract};
use crate::scene::material::Surface;
use crate::scene::SurfaceHit;
use crate::trace::record::Layer;
use crate::trace::{Context, LampLight, RayKind};
use crate::{Rgb, ZENITH};
use glam::DVec3;

/// The thesis's ambient term (§4.3.9): `[(N·ZENITH) + k1] · k2 · IA · C`. The extra
/// `N·ZENITH` imitates a sun at the zenith: surfaces facing up get more ambient light.
pub fn ambient(n: DVec3, k1: f64, k2: f64, ia: Rgb, c: Rgb) -> Rgb {
    ((n.dot(ZENITH) + k1) * k2).max(0.0) * ia * c
}

/// Lambert's diffuse term from one lamp with the thesis's atmospheric attenuation
/// (§4.3.9): `S_n · (LP̂·N) / |LP|² · I_n · C`.
pub fn lambert(light: &LampLight, n: DVec3, c: Rgb) -> Rgb {
    light.shadow * (light.dir.dot(n).max(0.0) / light.dist2) * light.intensity * c
}

/// The thesis's highlight test (§4.3.8): the point is in a highlight zone of a lamp when
/// the lamp direction lies within the angle whose cosine is `cos_limit` of the mirror
/// direction, `LP̂ · R̂ > cos(13°)`.
pub fn in_highlight(light_dir: DVec3, reflected: DVec3, cos_limit: f64) -> bool {
    light_dir.dot(reflected) > cos_limit
}

/// Light arriving from the mirror direction (§4.3.7): traces the reflected ray.
pub fn mirror(hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
    let r = reflect(hit.incident, hit.facing_normal());
    ctx.trace(hit.spawn(r), RayKind::Reflection)
}

/// Light arriving through a transparent surface of refractive index `ior` (§4.4):
/// the ray bends by Snell's law, entering or leaving depending on which side it came
/// from. The thesis's outside is air; here it is whatever medium lies beyond the
/// surface ([`crate::scene::medium::ior_beyond`]), so glass inside glass bends by the ratio of
/// the two indices (hard case R2). Under total internal reflection the mirror direction
/// is traced instead, as the thesis prescribes.
pub fn transmitted(hit: &SurfaceHit, ior: f64, ctx: &mut Context<'_>) -> Rgb {
    let entering = hit.normal.dot(hit.incident) < 0.0;
    let outside = crate::scene::medium::ior_beyond(ctx.scene(), hit);
    let (n, eta) =
        if entering { (hit.normal, outside / ior) } else { (-hit.normal, ior / outside) };
    let dir = refract(hit.incident, n, eta).unwrap_or_else(|| reflect(hit.incident, n));
    ctx.trace(hit.spawn(dir), RayKind::Refraction)
}

/// The refractive index of a surface, if it is transparent.
pub fn ior(surface: &Surface) -> Option<f64> {
    match surface {
        Surface::Transparent { ior } => Some(*ior),
        _ => None,
    }
}

/// The light a lamp delivers to a point with the thesis's attenuation (§4.3.9):
/// `Sn · In / |LPn|²`, before the cosine factor.
pub fn lamp_light(light: &LampLight) -> Rgb {
    light.shadow * light.intensity / light.dist2
}

/// The unit vector from the hit towards the viewer (the incoming ray's origin), `V = −I`.
pub fn view(hit: &SurfaceHit) -> DVec3 {
    -hit.incident
}

/// A hit seen from inside a transparent object: the ray that found it travelled
/// `hit.t` through the material (used for absorption inside glass).
pub fn seen_from_inside(hit: &SurfaceHit) -> bool {
    hit.surface.is_transparent() && hit.normal.dot(hit.incident) > 0.0
}

/// The relative index `η = n_t / n_i` for light arriving at a transparent surface of
/// index `ior` along the hit's incoming ray (the outside is air): the `eta` of
/// [`super::microfacet::fresnel`], the inverse of [`crate::optics::refract`]'s.
pub fn relative_eta(hit: &SurfaceHit, ior: f64) -> f64 {
    if hit.normal.dot(hit.incident) < 0.0 {
        ior
    } else {
        1.0 / ior
    }
}

/// A polished surface's mirror and glass terms weighted by its Fresnel reflectance `fr`:
/// glass transmits `(1 − fr)·C`, any other surface transmits nothing.
pub fn fresnel_branches(hit: &SurfaceHit, fr: Rgb, ctx: &mut Context<'_>) -> Rgb {
    let (wt, ior) = match hit.surface {
        Surface::Transparent { ior } => ((Rgb::ONE - fr) * hit.colour, Some(ior)),
        _ => (Rgb::ZERO, None),
    };
    smooth_branches(hit, fr, wt, ior, 0.0, ctx)
}

/// The light a smooth surface sends back from its mirror and refraction directions,
/// `wr · Ir + wt · It`, tracing only the branches whose weight is not zero (§3.6.4).
///
/// `min_weight` is Hall's adaptive depth (§3.6.5): a branch whose path weight
/// ([`Context::weight`] times the branch's largest component) falls below it is not
/// traced, as [`Context::drop_branch`] decides. 0 traces every branch, down to the
/// depth limit.
pub fn smooth_branches(
    hit: &SurfaceHit,
    wr: Rgb,
    wt: Rgb,
    ior: Option<f64>,
    min_weight: f64,
    ctx: &mut Context<'_>,
) -> Rgb {
    let t = ctx.terms();
    let mut i = Rgb::ZERO;
    let wr_max = wr.max_element();
    if wr_max > 0.0 && !ctx.drop_branch(wr_max, min_weight) {
        let r = reflect(hit.incident, hit.facing_normal());
        let light = wr * ctx.trace_weighted(hit.spawn(r), RayKind::Reflection, wr_max);
        i += t.add(Layer::Reflection, "mirror", light);
    }
    let wt_max = wt.max_element();
    if let (true, Some(ior)) = (wt_max > 0.0, ior) {
        if !ctx.drop_branch(wt_max, min_weight) {
            let entering = hit.normal.dot(hit.incident) < 0.0;
            let (n, eta) = if entering { (hit.normal, 1.0 / ior) } else { (-hit.normal, ior) };
            let dir = refract(hit.incident, n, eta).unwrap_or_else(|| reflect(hit.incident, n));
            let light = wt * ctx.trace_weighted(hit.spawn(dir), RayKind::Refraction, wt_max);
            i += t.add(Layer::Transmission, "transmission", light);
        }
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit vector at `deg` degrees from +Z, in the xz plane.
    fn at_angle(deg: f64) -> DVec3 {
        let a = deg.to_radians();
        DVec3::new(a.sin(), 0.0, a.cos())
    }

    #[test]
    fn the_highlight_zone_is_thirteen_degrees_around_the_mirror_direction() {
        let cos13 = 13f64.to_radians().cos();
        let r = DVec3::Z;
        for (deg, inside) in [
            (0.0, true),
            (12.0, true),
            (12.999, true),
            (13.001, false),
            (14.0, false),
            (90.0, false),
        ] {
            assert_eq!(in_highlight(at_angle(deg), r, cos13), inside, "{deg}°");
        }
    }

    #[test]
    fn the_ambient_term_follows_the_zenith() {
        let (ia, c) = (Rgb::splat(0.5), Rgb::new(1.0, 0.5, 0.25));
        assert_eq!(ambient(DVec3::Z, 1.0, 0.5, ia, c), Rgb::new(0.5, 0.25, 0.125));
        assert_eq!(ambient(DVec3::X, 1.0, 0.5, ia, c), Rgb::new(0.25, 0.125, 0.0625));
        assert_eq!(ambient(-DVec3::Z, 1.0, 0.5, ia, c), Rgb::ZERO);
    }

    #[test]
    fn lambert_is_cosine_over_distance_squared() {
        let light = LampLight {
            index: 0,
            dir: at_angle(60.0),
            dist2: 4.0,
            intensity: Rgb::splat(8.0),
            shadow: Rgb::new(1.0, 1.0, 0.5),
        };
        let got = lambert(&light, DVec3::Z, Rgb::ONE);
        let want = 60f64.to_radians().cos() / 4.0 * 8.0;
        assert!((got - Rgb::new(want, want, want / 2.0)).abs().max_element() < 1e-15);
    }
}
