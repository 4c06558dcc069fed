//! The TOML scene format: a readable, modern description of everything a `.rta` file
//! says and more (meshes, planes, finite cylinders, named materials with explicit
//! model parameters, directional lights, render settings). `scenes/README.md` documents
//! it with a complete example; `rta convert scene.rta -o scene.toml` writes any `.rta`
//! scene in it ([`super::toml_write::write()`]), losslessly.
//!
//! The file is read with serde into plain structs that deny unknown keys; values with a
//! range (a radius > 0, a colour in [0, 1]) are newtypes that check themselves while
//! being read, so toml attaches their byte span to the error. Every error therefore
//! reads `path:line:col: …`, and an unknown key lists the keys allowed there, like
//! pbrt's report of unused parameters. Checks that involve several keys (a sphere needs
//! a `radius`; a material named by an object must exist) are made afterwards, with the
//! span of the value they are about.

use crate::Error;
use glam::DVec3;
use rta1::camera::Camera;
use rta1::illum::microfacet::Distribution;
use rta1::primitives::capped::CappedCylinder;
use rta1::primitives::floor::Floor;
use rta1::primitives::mesh::Shading;
use rta1::primitives::plane::Plane;
use rta1::primitives::quadric::{Cylinder, Ellipsoid, Sphere};
use rta1::primitives::Primitive;
use rta1::scene::material::{Material, Params, Surface};
use rta1::scene::{Lamp, Object, Scene, Sky};
use serde::de::{Deserializer, Error as _};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::ops::Range;
use std::path::Path;
use toml::Spanned;

mod build;
mod camera;
mod include;
pub(super) mod lights;
mod objects;
mod shapes;

/// A scene as a TOML file describes it: the scene, and what the scene database does not
/// hold (illumination model per object, render settings, lens).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Loaded {
    /// The scene.
    pub scene: Scene,
    /// The `model` key of each object, by object index (`None`: the render's model).
    /// Names are checked against [`rta1::illum::MODELS`].
    pub object_models: Vec<Option<String>>,
    /// The `[render]` table; command-line flags override it.
    pub settings: RenderSettings,
    /// The camera's `aperture` and `focus_distance`, for depth of field.
    pub lens: Option<Lens>,
    /// The files read and the warnings (filled in by [`super::load_source`]).
    pub inputs: super::Inputs,
    /// Where the model parameters of each object's material are written, by object
    /// index (`None`: its material gives none in this file — the default material, or
    /// a mesh file's own, which carry every key their format has).
    pub material_keys: Vec<Option<MaterialKeys>>,
    /// The `[animation]` keyframes ([`super::animation`]).
    pub animation: Option<super::animation::Animation>,
    /// What the file referred to (mesh files, the sky image, the camera's up), so that
    /// a writer can refer to it again.
    pub references: super::references::References,
}

/// The model parameters an object's material gives in a TOML file, with their
/// locations: what [`crate::material_keys`] checks against the object's model.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct MaterialKeys {
    /// The object's number among the file's `[[object]]` tables, from 1.
    pub object: usize,
    /// The object's kind (sphere, mesh, …).
    pub kind: String,
    /// The material's name.
    pub material: String,
    /// Each key of [`rta1::scene::material::KEYS`] the material gives, with where it is
    /// written (`path:line:col`).
    pub keys: KeyLocations,
}

/// Material keys with the places they are written, `path:line:col`.
pub type KeyLocations = Vec<(&'static str, String)>;

/// Render settings from a scene file; `None` where the file says nothing.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct RenderSettings {
    /// Image width.
    pub width: Option<u32>,
    /// Image height.
    pub height: Option<u32>,
    /// Samples per pixel.
    pub spp: Option<u32>,
    /// Maximum recursion depth.
    pub max_depth: Option<u32>,
    /// Illumination model of the render.
    pub model: Option<String>,
    /// Mesh shading.
    pub shading: Option<Shading>,
}

/// Thin-lens parameters.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Lens {
    /// Lens diameter (0: pinhole).
    pub aperture: f64,
    /// Distance to the plane in focus.
    pub focus_distance: f64,
}

/// The `.toml` entry of [`super::FORMATS`].
pub const FORMAT: super::Format =
    super::Format { extensions: &["toml"], reader: super::Reader::Scene(read), scan: Some(counts) };

/// The check while reading: `[[object]]` and `[[light]]` headers are counted as they
/// arrive, so a file over `--max-objects` is refused at the first table that crosses
/// it, before it is parsed (the count after parsing catches inline tables too).
fn counts(name: &str, files: &super::Files) -> Box<dyn super::files::Scan> {
    let (spent, max) = (files.objects(), files.limits().max_objects);
    let mut tables = 0u64;
    Box::new(super::files::Lines::new(name, move |_, k, word| {
        if k == 0 && (word == b"[[object]]" || word == b"[[light]]") {
            tables += 1;
            if spent + tables > max {
                return Err(format!(
                    "{} objects and lights or more, over the limit of {max} (raise it with --max-objects)",
                    spent + tables
                ));
            }
        }
        Ok(())
    }))
}

fn read(input: &super::Input<'_>) -> Result<Loaded, Error> {
    parse_in(input.name, input.text()?, input.dir, input.files)
}

/// Parses TOML scene bytes; mesh files are read relative to `dir`, and only from
/// there (`None`: a scene with meshes is an error). Never panics.
pub fn parse_bytes(name: &str, bytes: &[u8], dir: Option<&Path>) -> Result<Loaded, Error> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        Error::Input(format!(
            "{name}: expected UTF-8 text, found a byte that is not (at byte {})",
            e.valid_up_to()
        ))
    })?;
    parse(name, text, dir)
}

/// Parses the text of a TOML scene; `name` is the path used in messages; references
/// are read from `dir` only, under the default limits.
pub fn parse(name: &str, text: &str, dir: Option<&Path>) -> Result<Loaded, Error> {
    let files = super::Files::new(&super::Options {
        base: dir.map(Path::to_path_buf),
        ..super::Options::default()
    })?;
    let mut loaded = parse_in(name, text, dir, &files)?;
    loaded.inputs = files.into_inputs();
    Ok(loaded)
}

/// The TOML reader. A scene declaring more objects plus lights than `--max-objects`
/// allows (over the whole scene) is refused before any object is built.
fn parse_in(
    name: &str,
    text: &str,
    dir: Option<&Path>,
    files: &super::Files,
) -> Result<Loaded, Error> {
    let file: File = toml::from_str(text).map_err(|e| {
        let msg = rephrase(e.message());
        match e.span() {
            Some(s) => at(name, text, s, &msg),
            None => Error::Input(format!("{name}: {}", crate::error::clean(&msg))),
        }
    })?;
    let declared = (file.object.len() + file.light.len()) as u64;
    let max_objects = files.limits().max_objects.saturating_sub(files.objects());
    if declared > max_objects {
        let first_over = usize::try_from(max_objects).unwrap_or(usize::MAX);
        let span = match file.object.get(first_over) {
            Some(o) => o.span(),
            None => file
                .light
                .get(first_over.saturating_sub(file.object.len()))
                .map_or(0..0, Spanned::span),
        };
        return Err(at(name, text, span, &format!("{declared} objects and lights, over the limit of {max_objects} (raise it with --max-objects)")));
    }
    files.charge_objects(name, declared)?;
    Builder { name, text, dir, files, references: Default::default() }.build(file)
}

/// The location `path:line:col` of byte `offset` in `text` (1-based; columns in characters).
pub fn location(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// The error `path:line:col: msg` for the bytes `span` of `text`.
pub(super) fn error_at(name: &str, text: &str, span: Range<usize>, msg: &str) -> Error {
    at(name, text, span, msg)
}

fn at(name: &str, text: &str, span: Range<usize>, msg: &str) -> Error {
    let (l, c) = location(text, span.start);
    // Every message passes here: quoted input is cut and control characters escaped.
    Error::Input(format!("{name}:{l}:{c}: {}", crate::error::clean(msg)))
}

/// serde's "unknown field `x`, expected one of `a`, `b`" in this program's words.
pub(super) fn rephrase(msg: &str) -> String {
    let msg = msg.trim_end();
    if let Some(rest) = msg.strip_prefix("unknown field `") {
        if let Some((key, allowed)) = rest.split_once("`, expected one of ") {
            return format!(
                "unknown key \"{key}\"; allowed keys here: {}",
                allowed.replace('`', "")
            );
        }
        if let Some((key, allowed)) = rest.split_once("`, expected ") {
            return format!(
                "unknown key \"{key}\"; allowed keys here: {}",
                allowed.replace('`', "")
            );
        }
        if let Some(key) = rest.strip_suffix("`, there are no fields") {
            return format!("unknown key \"{key}\"; no keys are allowed here");
        }
    }
    if msg.starts_with("invalid type: ") {
        let expected = msg.split_once(", expected ").map_or("", |(_, e)| e);
        let expected = match expected {
            "f64" | "f32" => "a number",
            "u32" | "u64" | "i64" => "a whole number",
            "a boolean" => "true or false",
            "a string" => "a string in quotes",
            // A table's struct (`struct TextureT`) is named as what the file writes.
            e if e.starts_with("struct ") => "a table",
            e => e,
        };
        return format!("expected {expected}, found {}", found_of(msg));
    }
    if let Some(rest) = msg.strip_prefix("missing field `") {
        return format!("missing key \"{}\"", rest.trim_end_matches('`'));
    }
    msg.to_owned()
}

/// What serde says it found, from "invalid type: X, expected Y" or "invalid length N, …".
fn found_of(msg: &str) -> String {
    if let Some(rest) = msg.strip_prefix("invalid type: ") {
        return rest.split_once(", expected").map_or(rest, |(f, _)| f).to_owned();
    }
    if let Some(rest) = msg.strip_prefix("invalid length ") {
        return format!("an array of {}", rest.split_once(',').map_or(rest, |(n, _)| n));
    }
    msg.to_owned()
}

// ---------------------------------------------------------------------------------
// The file's structure.

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    #[serde(default)]
    include: Vec<Spanned<String>>,
    render: Option<RenderT>,
    camera: Spanned<CameraT>,
    ambient: Option<NonNeg3>,
    sky: Option<Spanned<SkyT>>,
    floor: Option<FloorT>,
    #[serde(default)]
    material: BTreeMap<String, Spanned<MaterialT>>,
    #[serde(default)]
    object: Vec<Spanned<ObjectT>>,
    #[serde(default)]
    light: Vec<Spanned<LightT>>,
    /// Read on its own by [`super::animation::parse`].
    #[allow(dead_code)]
    animation: Option<serde::de::IgnoredAny>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RenderT {
    width: Option<Spanned<u32>>,
    height: Option<Spanned<u32>>,
    spp: Option<Spanned<u32>>,
    max_depth: Option<Spanned<u32>>,
    model: Option<Spanned<String>>,
    shading: Option<Spanned<String>>,
    shutter: Option<Spanned<[f64; 2]>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraT {
    kind: Option<Spanned<String>>,
    eye: Option<Spanned<Vec3>>,
    direction: Option<Spanned<Vec3>>,
    focal: Option<Spanned<Positive>>,
    position: Option<Spanned<Vec3>>,
    look_at: Option<Spanned<Vec3>>,
    up: Option<Spanned<Vec3>>,
    fov: Option<Spanned<f64>>,
    view_height: Option<Spanned<Positive>>,
    aperture: Option<Spanned<NonNeg>>,
    focus_distance: Option<Spanned<Positive>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SkyT {
    kind: Option<Spanned<String>>,
    horizon: Option<NonNeg3>,
    zenith: Option<NonNeg3>,
    colour: Option<Spanned<NonNeg3>>,
    file: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FloorT {
    colour1: Unit3,
    colour2: Unit3,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialT {
    colour: Option<Unit3>,
    surface: Option<Spanned<String>>,
    ks: Option<Spanned<Unit>>,
    kd: Option<Spanned<Unit>>,
    ior: Option<Spanned<Positive>>,
    shininess: Option<Spanned<NonNeg>>,
    roughness: Option<Spanned<Positive>>,
    distribution: Option<Spanned<String>>,
    f0: Option<Spanned<Unit3>>,
    absorption: Option<Spanned<NonNeg3>>,
    emission: Option<Spanned<NonNeg3>>,
    eta: Option<Spanned<Pos3>>,
    k: Option<Spanned<NonNeg3>>,
    metal: Option<Spanned<String>>,
    texture: Option<Spanned<TextureT>>,
}

/// A material's `texture` table: a solid pattern on its colour.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TextureT {
    pattern: Spanned<String>,
    colour: Unit3,
    size: Option<Positive>,
    turbulence: Option<Spanned<NonNeg>>,
}

/// Keys of an `[[object]]` table: all kinds' together; which ones a kind takes is
/// [`kind_keys`].
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectT {
    kind: Option<Spanned<String>>,
    material: Option<Spanned<String>>,
    model: Option<Spanned<String>>,
    centre: Option<Spanned<Vec3>>,
    radius: Option<Spanned<Positive>>,
    radii: Option<Spanned<Pos3>>,
    point: Option<Spanned<Vec3>>,
    normal: Option<Spanned<Vec3>>,
    z_min: Option<Spanned<f64>>,
    z_max: Option<Spanned<f64>>,
    caps: Option<Spanned<bool>>,
    mesh: Option<Spanned<String>>,
    up: Option<Spanned<String>>,
    translate: Option<Spanned<Vec3>>,
    rotate: Option<Spanned<Vec3>>,
    scale: Option<Spanned<Scale>>,
    velocity: Option<Spanned<Vec3>>,
    min: Option<Spanned<Vec3>>,
    max: Option<Spanned<Vec3>>,
    major: Option<Spanned<Positive>>,
    minor: Option<Spanned<Positive>>,
    base: Option<Spanned<Vec3>>,
    base_radius: Option<Spanned<NonNeg>>,
    cap: Option<Spanned<Vec3>>,
    cap_radius: Option<Spanned<NonNeg>>,
    operand: Option<Vec<Spanned<ObjectT>>>,
    matrix: Option<Spanned<[[f64; 4]; 3]>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LightT {
    kind: Option<Spanned<String>>,
    position: Option<Spanned<Vec3>>,
    direction: Option<Spanned<Vec3>>,
    intensity: Option<Spanned<NonNeg3>>,
    radius: Option<Spanned<NonNeg>>,
    corner: Option<Spanned<Vec3>>,
    edge1: Option<Spanned<Vec3>>,
    edge2: Option<Spanned<Vec3>>,
    centre: Option<Spanned<Vec3>>,
    normal: Option<Spanned<Vec3>>,
    radiance: Option<Spanned<NonNeg3>>,
    inner_angle: Option<Spanned<NonNeg>>,
    outer_angle: Option<Spanned<NonNeg>>,
}

/// The object kinds, and the keys each takes besides `kind`, `material` and `model`
/// (every kind also takes `translate`, `rotate` and `scale`, [`PLACEMENT`]).
pub const KINDS: &[(&str, &[&str])] = &[
    ("sphere", &["centre", "radius"]),
    ("ellipsoid", &["centre", "radii"]),
    ("cylinder", &["centre", "radius", "z_min", "z_max", "caps"]),
    ("plane", &["point", "normal"]),
    ("mesh", &["mesh", "up"]),
    ("box", &["min", "max"]),
    ("disc", &["centre", "normal", "radius"]),
    ("torus", &["centre", "major", "minor"]),
    ("cone", &["base", "base_radius", "cap", "cap_radius", "caps"]),
    ("union", &["operand"]),
    ("merge", &["operand"]),
    ("intersection", &["operand"]),
    ("difference", &["operand"]),
];

/// The keys that place any object: scale, then rotate (degrees about x, y, z), then
/// translate; or the local → scene `matrix` (three rows `[a, b, c, t]`) instead.
pub const PLACEMENT: &[&str] = &["translate", "rotate", "scale", "matrix"];

fn kind_keys(kind: &str) -> Option<&'static [&'static str]> {
    KINDS.iter().find(|(k, _)| *k == kind).map(|(_, keys)| *keys)
}

/// The surface types, by name, as in the `.rta` format's numbers 0–4.
pub const SURFACES: &[&str] = &["diffuse", "mirror", "highlight", "mixed", "transparent"];

// ---------------------------------------------------------------------------------
// Checked values: each one validates itself while it is read, so errors carry spans.

macro_rules! checked_number {
    ($name:ident, $ok:expr, $phrase:literal) => {
        #[derive(Clone, Copy, Debug, PartialEq)]
        struct $name(f64);
        impl<'de> Deserialize<'de> for $name {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let x = f64::deserialize(d)?;
                let ok: fn(f64) -> bool = $ok;
                if x.is_finite() && ok(x) {
                    Ok($name(x))
                } else {
                    Err(D::Error::custom(format!(concat!("expected ", $phrase, ", found {}"), x)))
                }
            }
        }
    };
}

checked_number!(Positive, |x| x > 0.0, "a number greater than 0");
checked_number!(NonNeg, |x| x >= 0.0, "a number of at least 0");
checked_number!(Unit, |x| (0.0..=1.0).contains(&x), "a number from 0 to 1");

macro_rules! checked_vec3 {
    ($name:ident, $ok:expr, $phrase:literal) => {
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub(super) struct $name(pub(super) DVec3);
        impl<'de> Deserialize<'de> for $name {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let v = <[f64; 3]>::deserialize(d).map_err(|e| {
                    D::Error::custom(format!(
                        concat!("expected ", $phrase, ", found {}"),
                        found_of(&e.to_string())
                    ))
                })?;
                let ok: fn(f64) -> bool = $ok;
                match v.iter().find(|x| !(x.is_finite() && ok(**x))) {
                    None => Ok($name(DVec3::from_array(v))),
                    Some(bad) => Err(D::Error::custom(format!(
                        concat!("expected ", $phrase, ", found {} in it"),
                        bad
                    ))),
                }
            }
        }
    };
}

checked_vec3!(Vec3, |_| true, "three numbers [x, y, z]");
checked_vec3!(Pos3, |x| x > 0.0, "three numbers greater than 0");
checked_vec3!(NonNeg3, |x| x >= 0.0, "three numbers of at least 0 [r, g, b]");
checked_vec3!(Unit3, |x| (0.0..=1.0).contains(&x), "three numbers from 0 to 1 [r, g, b]");

/// A scale: one factor or three; every factor non-zero.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Scale(DVec3);

impl<'de> Deserialize<'de> for Scale {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = toml::Value::deserialize(d)?;
        let num = |v: &toml::Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
        let s = match &v {
            toml::Value::Array(a) if a.len() == 3 => match (num(&a[0]), num(&a[1]), num(&a[2])) {
                (Some(x), Some(y), Some(z)) => Some(DVec3::new(x, y, z)),
                _ => None,
            },
            other => num(other).map(DVec3::splat),
        };
        match s {
            Some(s) if s.is_finite() && s.min_element().abs() > 0.0 && s.x * s.y * s.z != 0.0 => {
                Ok(Scale(s))
            }
            _ => Err(D::Error::custom(
                "expected a scale: a non-zero number or three non-zero numbers [sx, sy, sz]",
            )),
        }
    }
}

// ---------------------------------------------------------------------------------
// From the file's structure to the scene.

struct Builder<'a> {
    name: &'a str,
    text: &'a str,
    dir: Option<&'a Path>,
    files: &'a super::Files,
    references: std::cell::RefCell<super::references::References>,
}

impl Builder<'_> {
    fn err(&self, span: Range<usize>, msg: &str) -> Error {
        at(self.name, self.text, span, msg)
    }
}

/// A directional light is a lamp this far away against its direction, its intensity
/// multiplied by the square of the distance: over a scene of size `s` its direction
/// varies by `s/D` radians and its irradiance by `2s/D`, both below 1e-4 for `s ≤ 100`.
pub const DIRECTIONAL_DISTANCE: f64 = 1e6;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locations_count_lines_and_characters_from_one() {
        assert_eq!(location("ab\ncdé f", 0), (1, 1));
        assert_eq!(location("ab\ncdé f", 3), (2, 1));
        assert_eq!(location("ab\ncdé f", 7), (2, 4));
    }
}
