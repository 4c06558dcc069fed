//! The `[[light]]` tables of a TOML scene: the keys each kind takes, and the kinds that
//! are not lamps — `quad` and `disc` area lights and `spot` lights
//! ([`rta1::scene::lights`]) — read and written.

use super::{Builder, LightT};
use crate::Error;
use glam::DVec3;
use rta1::scene::lights::{Disc, Light, Quad, Spot};
use std::fmt::Write as _;
use std::ops::Range;
use toml::Spanned;

/// The light kinds, and the keys each takes besides `kind`.
pub const KINDS: &[(&str, &[&str])] = &[
    ("point", &["position", "intensity", "radius"]),
    ("sphere", &["position", "intensity", "radius"]),
    ("directional", &["direction", "intensity"]),
    ("spot", &["position", "direction", "intensity", "inner_angle", "outer_angle"]),
    ("quad", &["corner", "edge1", "edge2", "radiance"]),
    ("disc", &["centre", "normal", "radius", "radiance"]),
];

/// The keys a light table sets, with their spans.
fn present(l: &LightT) -> Vec<(&'static str, Range<usize>)> {
    fn s<T>(name: &'static str, v: &Option<Spanned<T>>) -> Option<(&'static str, Range<usize>)> {
        v.as_ref().map(|v| (name, v.span()))
    }
    [
        s("position", &l.position),
        s("direction", &l.direction),
        s("intensity", &l.intensity),
        s("radius", &l.radius),
        s("corner", &l.corner),
        s("edge1", &l.edge1),
        s("edge2", &l.edge2),
        s("centre", &l.centre),
        s("normal", &l.normal),
        s("radiance", &l.radiance),
        s("inner_angle", &l.inner_angle),
        s("outer_angle", &l.outer_angle),
    ]
    .into_iter()
    .flatten()
    .collect()
}

impl Builder<'_> {
    /// Checks that the light table `l` sets only keys of its kind, and reads it when it
    /// is a kind that is not a lamp (`None`: a lamp, read by `light`).
    pub(super) fn other_light(&self, l: &Spanned<LightT>) -> Result<Option<Light>, Error> {
        let span = l.span();
        let l = l.get_ref();
        let kind = l.kind.as_ref().map_or("point", |k| k.get_ref().as_str());
        let Some((_, keys)) = KINDS.iter().find(|(k, _)| *k == kind) else {
            return Ok(None); // `light` names the kinds.
        };
        if let Some((w, s)) = present(l).into_iter().find(|(w, _)| !keys.contains(w)) {
            return Err(self.err(
                s,
                &format!(
                    "a {kind} light does not take the key \"{w}\"; it takes: {}",
                    keys.join(", ")
                ),
            ));
        }
        let need =
            |w: &str| self.err(span.clone(), &format!("a {kind} light needs the key \"{w}\""));
        let vec = |v: &Option<Spanned<super::Vec3>>, w: &str| {
            v.as_ref().map(|v| v.get_ref().0).ok_or_else(|| need(w))
        };
        let unit = |v: &Option<Spanned<super::Vec3>>, w: &str| -> Result<DVec3, Error> {
            let s = v.as_ref().ok_or_else(|| need(w))?;
            s.get_ref()
                .0
                .try_normalize()
                .ok_or_else(|| self.err(s.span(), "expected a non-zero direction"))
        };
        let radiance =
            || l.radiance.as_ref().map(|r| r.get_ref().0).ok_or_else(|| need("radiance"));
        Ok(Some(match kind {
            "quad" => {
                let q = Quad {
                    corner: vec(&l.corner, "corner")?,
                    edge1: vec(&l.edge1, "edge1")?,
                    edge2: vec(&l.edge2, "edge2")?,
                    radiance: radiance()?,
                };
                if !(q.area() > 0.0) {
                    let e = l.edge2.as_ref().map_or(span, Spanned::span);
                    return Err(self.err(e, "expected edges that span an area (edge1 × edge2 ≠ 0)"));
                }
                Light::Quad(q)
            }
            "disc" => {
                let r = l.radius.as_ref().ok_or_else(|| need("radius"))?;
                if !(r.get_ref().0 > 0.0) {
                    return Err(self.err(r.span(), "expected a number greater than 0, found 0"));
                }
                Light::Disc(Disc {
                    centre: vec(&l.centre, "centre")?,
                    normal: unit(&l.normal, "normal")?,
                    radius: r.get_ref().0,
                    radiance: radiance()?,
                })
            }
            "spot" => {
                let outer = l.outer_angle.as_ref().ok_or_else(|| need("outer_angle"))?;
                let (o, i) =
                    (outer.get_ref().0, l.inner_angle.as_ref().map_or(0.0, |a| a.get_ref().0));
                if !(o > 0.0 && o < 180.0) {
                    return Err(self.err(
                        outer.span(),
                        &format!(
                            "expected an angle in degrees greater than 0 and below 180, found {o}"
                        ),
                    ));
                }
                if i > o {
                    let s = l.inner_angle.as_ref().map_or(span, Spanned::span);
                    return Err(self.err(
                        s,
                        &format!(
                            "expected an inner angle of at most the outer angle ({o}), found {i}"
                        ),
                    ));
                }
                Light::Spot(Spot {
                    position: vec(&l.position, "position")?,
                    axis: unit(&l.direction, "direction")?,
                    intensity: l.intensity.as_ref().ok_or_else(|| need("intensity"))?.get_ref().0,
                    inner: i,
                    outer: o,
                })
            }
            _ => return Ok(None),
        }))
    }
}

/// Writes the lights as `[[light]]` tables that [`Builder::other_light`] reads back to
/// the same lights (emissive spheres are objects, written with them).
pub(in crate::scene) fn write(out: &mut String, lights: &[Light]) {
    let v = |d: DVec3| format!("[{:?}, {:?}, {:?}]", d.x, d.y, d.z);
    for l in lights {
        let _ = match l {
            Light::Quad(q) => writeln!(
                out,
                "[[light]]\nkind = \"quad\"\ncorner = {}\nedge1 = {}\nedge2 = {}\nradiance = {}\n",
                v(q.corner),
                v(q.edge1),
                v(q.edge2),
                v(q.radiance)
            ),
            Light::Disc(d) => writeln!(
                out,
                "[[light]]\nkind = \"disc\"\ncentre = {}\nnormal = {}\nradius = {:?}\nradiance = {}\n",
                v(d.centre),
                v(d.normal),
                d.radius,
                v(d.radiance)
            ),
            Light::Spot(s) => writeln!(
                out,
                "[[light]]\nkind = \"spot\"\nposition = {}\ndirection = {}\nintensity = {}\ninner_angle = {:?}\nouter_angle = {:?}\n",
                v(s.position),
                v(s.axis),
                v(s.intensity),
                s.inner,
                s.outer
            ),
            Light::Sphere(_) => Ok(()),
        };
    }
}
