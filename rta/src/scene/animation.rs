//! Keyframe animation in a TOML scene (`[animation]`, `scenes/README.md`): the camera's
//! position and look-at point and objects' centres, given at some frames and
//! interpolated between them, linearly or by a Catmull–Rom spline.
//!
//! Between keyframes `(t₀, p₀) … (tₙ, pₙ)` the value at frame `t ∈ [tᵢ, tᵢ₊₁]`, with
//! `s = (t − tᵢ) / (tᵢ₊₁ − tᵢ)` and `Δ = tᵢ₊₁ − tᵢ`, is
//!
//! ```text
//! linear        p = (1 − s) pᵢ + s pᵢ₊₁
//! catmull-rom   p = h₀₀(s) pᵢ + h₁₀(s) Δ mᵢ + h₀₁(s) pᵢ₊₁ + h₁₁(s) Δ mᵢ₊₁   (cubic Hermite)
//!               mᵢ = (pᵢ₊₁ − pᵢ₋₁) / (tᵢ₊₁ − tᵢ₋₁), one-sided at the ends
//! ```
//!
//! and before the first keyframe or after the last the value holds. The velocity
//! `dp/dt` (per frame) comes from the same formula; an object's velocity at the frame
//! is what motion blur moves it by while the shutter is open (`shutter`, a fraction of
//! a frame: rta1's `Object::velocity` and `Camera::shutter`). The animation is
//! evaluated here, on the loader's side, into an ordinary scene for one frame, so the
//! tracer knows nothing of keyframes.

use super::toml_file::{self, Vec3};
use crate::Error;
use glam::DVec3;
use rta1::camera::Camera;
use rta1::primitives::Primitive;
use rta1::scene::Scene;
use serde::Deserialize;
use toml::Spanned;

/// How keyframes are interpolated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolation {
    /// Straight lines between keyframes.
    Linear,
    /// A Catmull–Rom spline through the keyframes.
    CatmullRom,
}

/// Keyframes of one value: `(frame, value)`, frames increasing.
#[derive(Clone, Debug, PartialEq)]
pub struct Track(pub Vec<(f64, DVec3)>);

impl Track {
    /// The value and its velocity (per frame) at frame `t`.
    pub fn at(&self, t: f64, how: Interpolation) -> (DVec3, DVec3) {
        let k = &self.0;
        let n = k.len();
        if n == 1 || t <= k[0].0 {
            return (k[0].1, DVec3::ZERO);
        }
        if t >= k[n - 1].0 {
            return (k[n - 1].1, DVec3::ZERO);
        }
        let i = k.iter().rposition(|(f, _)| *f <= t).unwrap_or(0).min(n - 2);
        let ((t0, p0), (t1, p1)) = (k[i], k[i + 1]);
        let d = t1 - t0;
        let s = (t - t0) / d;
        match how {
            Interpolation::Linear => (p0 + (p1 - p0) * s, (p1 - p0) / d),
            Interpolation::CatmullRom => {
                let tangent = |j: usize| {
                    let (a, b) = (j.saturating_sub(1), (j + 1).min(n - 1));
                    (k[b].1 - k[a].1) / (k[b].0 - k[a].0)
                };
                let (m0, m1) = (tangent(i) * d, tangent(i + 1) * d);
                let (s2, s3) = (s * s, s * s * s);
                let p = p0 * (2.0 * s3 - 3.0 * s2 + 1.0)
                    + m0 * (s3 - 2.0 * s2 + s)
                    + p1 * (-2.0 * s3 + 3.0 * s2)
                    + m1 * (s3 - s2);
                let v = p0 * (6.0 * s2 - 6.0 * s)
                    + m0 * (3.0 * s2 - 4.0 * s + 1.0)
                    + p1 * (-6.0 * s2 + 6.0 * s)
                    + m1 * (3.0 * s2 - 2.0 * s);
                (p, v / d)
            }
        }
    }
}

/// A scene's `[animation]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Animation {
    /// Frames `0..frames`.
    pub frames: u32,
    /// Fraction of a frame the shutter is open (0: no motion blur).
    pub shutter: f64,
    /// How the tracks are interpolated.
    pub interpolation: Interpolation,
    /// The camera's position, if keyframed.
    pub position: Option<Track>,
    /// The camera's look-at point, if keyframed.
    pub look_at: Option<Track>,
    /// Objects' centres: `(object index, track)`.
    pub centres: Vec<(usize, Track)>,
}

impl Animation {
    /// `scene` as it stands at `frame`: the camera placed, the objects moved, and each
    /// moving object given its velocity at the frame for motion blur.
    pub fn apply(&self, scene: &Scene, frame: u32) -> Scene {
        let t = f64::from(frame);
        let mut s = scene.clone();
        let how = self.interpolation;
        if self.position.is_some() || self.look_at.is_some() {
            let c = &scene.camera;
            let eye = self.position.as_ref().map_or(c.eye, |p| p.at(t, how).0);
            let look = self.look_at.as_ref().map_or(c.eye + c.dir, |p| p.at(t, how).0);
            // A keyframed camera keeps the zenith up, as the thesis camera does.
            let mut cam = Camera::thesis(eye, look - eye, c.focal);
            cam.aperture = c.aperture;
            cam.focus_distance = c.focus_distance;
            cam.shutter = c.shutter;
            // It keeps its kind: an orthographic camera stays orthographic as it moves.
            cam.projection = c.projection;
            s.camera = cam;
        }
        if self.shutter > 0.0 {
            s.camera.shutter = (0.0, self.shutter);
        }
        for (n, track) in &self.centres {
            let (centre, velocity) = track.at(t, how);
            if let Some(o) = s.objects.get_mut(*n) {
                match &mut o.shape {
                    Primitive::Sphere(x) => x.centre = centre,
                    Primitive::Ellipsoid(x) => x.centre = centre,
                    Primitive::Cylinder(x) => x.centre = centre,
                    Primitive::CappedCylinder(x) => x.centre = centre,
                    // The loader refuses keyframes for every other kind.
                    _ => {}
                }
                if self.shutter > 0.0 {
                    o.velocity = velocity;
                }
            }
        }
        s
    }
}

#[derive(Deserialize)]
struct FileT {
    animation: Option<Spanned<AnimationT>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AnimationT {
    frames: Option<Spanned<u32>>,
    shutter: Option<Spanned<f64>>,
    interpolation: Option<Spanned<String>>,
    #[serde(default)]
    camera: Vec<Spanned<CameraKeyT>>,
    #[serde(default)]
    object: Vec<Spanned<ObjectKeyT>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraKeyT {
    frame: Spanned<f64>,
    position: Option<Vec3>,
    look_at: Option<Vec3>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectKeyT {
    object: Spanned<u32>,
    frame: Spanned<f64>,
    centre: Vec3,
}

/// A track's keyframes as read: each frame with its place in the file, and the value.
type Keys = Vec<(Spanned<f64>, DVec3)>;

/// The `[animation]` of the TOML scene `text` (named `name`), checked against the
/// built `scene`; `None` when the file has none.
pub fn parse(name: &str, text: &str, scene: &Scene) -> Result<Option<Animation>, Error> {
    let err = |span: std::ops::Range<usize>, msg: &str| toml_file::error_at(name, text, span, msg);
    let file: FileT = toml::from_str(text).map_err(|e| match e.span() {
        Some(s) => err(s, &toml_file::rephrase(e.message())),
        None => Error::Input(format!("{name}: {}", e.message())),
    })?;
    let Some(a) = file.animation else { return Ok(None) };
    let span = a.span();
    let a = a.into_inner();
    let interpolation = match a.interpolation.as_ref().map(|s| (s.get_ref().as_str(), s.span())) {
        None | Some(("linear", _)) => Interpolation::Linear,
        Some(("catmull-rom", _)) => Interpolation::CatmullRom,
        Some((other, span)) => {
            return Err(err(
                span,
                &format!("expected an interpolation (linear, catmull-rom), found \"{other}\""),
            ))
        }
    };
    let shutter = match &a.shutter {
        None => 0.0,
        Some(s) if (0.0..=1.0).contains(s.get_ref()) => *s.get_ref(),
        Some(s) => {
            return Err(err(
                s.span(),
                &format!(
                    "expected a shutter from 0 to 1 (a fraction of a frame), found {}",
                    s.get_ref()
                ),
            ))
        }
    };
    // Keyframes of one track, frames strictly increasing in the file's order.
    let track = |keys: Keys| -> Result<Option<Track>, Error> {
        let mut out: Vec<(f64, DVec3)> = Vec::new();
        for (f, v) in keys {
            let t = *f.get_ref();
            if !t.is_finite() || out.last().is_some_and(|(p, _)| t <= *p) {
                return Err(err(f.span(), &format!("expected keyframes in increasing frame order, found frame {t} after frame {}", out.last().map_or(0.0, |p| p.0))));
            }
            out.push((t, v));
        }
        Ok((!out.is_empty()).then_some(Track(out)))
    };
    let mut last = 0.0f64;
    let mut pos = Vec::new();
    let mut look = Vec::new();
    for k in a.camera {
        let k = k.into_inner();
        last = last.max(*k.frame.get_ref());
        if let Some(p) = k.position {
            pos.push((k.frame.clone(), p.0));
        }
        if let Some(l) = k.look_at {
            look.push((k.frame, l.0));
        }
    }
    let mut by_object: Vec<(usize, Keys)> = Vec::new();
    for k in a.object {
        let k = k.into_inner();
        let n = *k.object.get_ref() as usize;
        let Some(o) = scene.objects.get(n) else {
            return Err(err(
                k.object.span(),
                &format!(
                    "expected the index of an [[object]] (0 to {}), found {n}",
                    scene.objects.len().saturating_sub(1)
                ),
            ));
        };
        if !matches!(
            o.shape,
            Primitive::Sphere(_)
                | Primitive::Ellipsoid(_)
                | Primitive::Cylinder(_)
                | Primitive::CappedCylinder(_)
        ) {
            return Err(err(k.object.span(), &format!("object {n} is a {}; keyframes move spheres, ellipsoids and cylinders (by their centre)", o.shape.kind())));
        }
        last = last.max(*k.frame.get_ref());
        match by_object.iter_mut().find(|(m, _)| *m == n) {
            Some((_, keys)) => keys.push((k.frame, k.centre.0)),
            None => by_object.push((n, vec![(k.frame, k.centre.0)])),
        }
    }
    let mut centres = Vec::new();
    for (n, keys) in by_object {
        if let Some(t) = track(keys)? {
            centres.push((n, t));
        }
    }
    let (position, look_at) = (track(pos)?, track(look)?);
    if position.is_none() && look_at.is_none() && centres.is_empty() {
        return Err(err(
            span,
            "expected keyframes: [[animation.camera]] or [[animation.object]] tables",
        ));
    }
    let frames = match a.frames {
        Some(f) if *f.get_ref() > 0 => *f.get_ref(),
        Some(f) => {
            return Err(err(f.span(), "expected a number of frames greater than 0, found 0"))
        }
        None => (last.max(0.0).floor() as u32).saturating_add(1),
    };
    Ok(Some(Animation { frames, shutter, interpolation, position, look_at, centres }))
}

/// The frames `--frames A..B` names (half-open, as `--crop`'s ranges), checked against
/// an animation of `frames` frames.
pub fn parse_frames(text: &str, frames: u32) -> Result<std::ops::Range<u32>, Error> {
    let bad = |why: String| Error::Input(format!("--frames \"{text}\": {why}"));
    let (a, b) = text
        .split_once("..")
        .and_then(|(a, b)| Some((a.trim().parse::<u32>().ok()?, b.trim().parse::<u32>().ok()?)))
        .ok_or_else(
            || bad("expected A..B, frames A to B − 1 (half-open), e.g. 0..48".to_owned()),
        )?;
    if a >= b {
        return Err(bad(format!("the range {a}..{b} is empty")));
    }
    if b > frames {
        return Err(bad(format!("the animation has frames 0..{frames}")));
    }
    Ok(a..b)
}

/// The file of frame `f` for the output `path`: a `%d` or `%0Nd` in its name becomes the
/// frame number (`out_%04d.png` → `out_0007.png`); without one, `_NNNN` is put before
/// the extension.
pub fn frame_path(path: &std::path::Path, f: u32) -> std::path::PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let new = match name.find('%') {
        Some(at) => {
            let rest = &name[at + 1..];
            let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
            match rest[digits.len()..].strip_prefix('d') {
                Some(after) => {
                    let width: usize = digits.parse().unwrap_or(0);
                    format!("{}{f:0width$}{after}", &name[..at])
                }
                None => name.clone(),
            }
        }
        None => match name.rsplit_once('.') {
            Some((stem, ext)) => format!("{stem}_{f:04}.{ext}"),
            None => format!("{name}_{f:04}"),
        },
    };
    path.with_file_name(new)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tracks_interpolate_hold_and_have_velocities() {
        let t = Track(vec![(0.0, DVec3::ZERO), (10.0, DVec3::new(10.0, 0.0, 0.0))]);
        assert_eq!(t.at(5.0, Interpolation::Linear), (DVec3::new(5.0, 0.0, 0.0), DVec3::X));
        assert_eq!(t.at(-3.0, Interpolation::Linear).0, DVec3::ZERO);
        assert_eq!(t.at(12.0, Interpolation::Linear), (DVec3::new(10.0, 0.0, 0.0), DVec3::ZERO));
        // Catmull–Rom passes through the keyframes; on a straight, evenly timed track it
        // is the straight line itself.
        let c = Track((0..5).map(|i| (f64::from(i) * 2.0, DVec3::splat(f64::from(i)))).collect());
        let (p, v) = c.at(3.0, Interpolation::CatmullRom);
        assert!(
            (p - DVec3::splat(1.5)).length() < 1e-12 && (v - DVec3::splat(0.5)).length() < 1e-12
        );
        assert_eq!(c.at(4.0, Interpolation::CatmullRom).0, DVec3::splat(2.0));
        // Its velocity is the derivative of its position.
        let bent =
            Track(vec![(0.0, DVec3::ZERO), (4.0, DVec3::X), (8.0, DVec3::Y), (12.0, DVec3::Z)]);
        let h = 1e-6;
        let num = (bent.at(5.0 + h, Interpolation::CatmullRom).0
            - bent.at(5.0 - h, Interpolation::CatmullRom).0)
            / (2.0 * h);
        assert!((num - bent.at(5.0, Interpolation::CatmullRom).1).length() < 1e-6);
    }

    #[test]
    fn frame_paths_follow_the_pattern() {
        let p = |s: &str, f| frame_path(std::path::Path::new(s), f).display().to_string();
        assert_eq!(p("out/out_%04d.png", 7), "out/out_0007.png");
        assert_eq!(p("f%d.exr", 12), "f12.exr");
        assert_eq!(p("orbit.png", 3), "orbit_0003.png");
        assert_eq!(parse_frames("0..48", 48), Ok(0..48));
        assert!(parse_frames("3..3", 48).is_err() && parse_frames("0..49", 48).is_err());
    }
}
