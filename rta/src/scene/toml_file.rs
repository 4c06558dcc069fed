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

mod include;
pub(super) mod lights;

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
    pub source: super::source::Source,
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
    Builder { name, text, dir, files, source: Default::default() }.build(file)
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
    eye: Option<Spanned<Vec3>>,
    direction: Option<Spanned<Vec3>>,
    focal: Option<Positive>,
    position: Option<Spanned<Vec3>>,
    look_at: Option<Spanned<Vec3>>,
    up: Option<Spanned<Vec3>>,
    fov: Option<Spanned<f64>>,
    aperture: Option<NonNeg>,
    focus_distance: Option<Positive>,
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

/// The object kinds, and the keys each takes besides `kind`, `material` and `model`.
pub const KINDS: &[(&str, &[&str])] = &[
    ("sphere", &["centre", "radius"]),
    ("ellipsoid", &["centre", "radii"]),
    ("cylinder", &["centre", "radius", "z_min", "z_max", "caps"]),
    ("plane", &["point", "normal"]),
    ("mesh", &["mesh", "up", "translate", "rotate", "scale"]),
];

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
    source: std::cell::RefCell<super::source::Source>,
}

impl Builder<'_> {
    fn err(&self, span: Range<usize>, msg: &str) -> Error {
        at(self.name, self.text, span, msg)
    }

    fn build(&self, f: File) -> Result<Loaded, Error> {
        let (mut camera, lens) = self.camera(&f.camera)?;
        if let Some(l) = &lens {
            // The file gives the lens diameter; the camera keeps its radius.
            camera.aperture = l.aperture / 2.0;
            camera.focus_distance = l.focus_distance;
        }
        let included = self.included(&f.include)?;
        let mut materials = BTreeMap::new();
        for (name, m) in &f.material {
            if let Some((_, file)) = included.get(name) {
                return Err(self.err(
                    m.span(),
                    &format!("the material \"{name}\" is already defined in {file}"),
                ));
            }
            materials.insert(name.clone(), self.material(m)?);
        }
        materials.extend(included.into_iter().map(|(k, (m, _))| (k, m)));
        let mut scene = Scene {
            camera,
            ambient: f.ambient.map_or(DVec3::ZERO, |a| a.0),
            floor: f.floor.map(|fl| Floor { colour1: fl.colour1.0, colour2: fl.colour2.0 }),
            ..Scene::default()
        };
        if let Some(sky) = &f.sky {
            if sky.get_ref().kind.as_ref().is_some_and(|k| k.get_ref() == "image") {
                let env = self.environment(sky)?;
                scene.sky = Sky { horizon: env.colour(DVec3::X), zenith: env.colour(DVec3::Z) };
                scene.environment = Some(std::sync::Arc::new(env));
            } else {
                scene.sky = self.sky(sky)?;
            }
        }
        let mut object_models = Vec::new();
        let mut material_keys = Vec::new();
        for (number, o) in f.object.iter().enumerate() {
            let (material, keys) = match &o.get_ref().material {
                None => (super::obj::default_material(), None),
                Some(m) => materials
                    .get(m.get_ref())
                    .map(|(mat, keys): &(Material, KeyLocations)| {
                        let given = MaterialKeys {
                            object: number + 1,
                            kind: String::new(),
                            material: m.get_ref().clone(),
                            keys: keys.clone(),
                        };
                        (*mat, Some(given).filter(|g| !g.keys.is_empty()))
                    })
                    .ok_or_else(|| {
                        let known: Vec<&str> = materials.keys().map(String::as_str).collect();
                        self.err(
                            m.span(),
                            &format!(
                                "unknown material \"{}\"; materials defined: {}",
                                m.get_ref(),
                                if known.is_empty() { "none".to_owned() } else { known.join(", ") }
                            ),
                        )
                    })?,
            };
            let model = match &o.get_ref().model {
                None => None,
                Some(m) => Some(self.model_name(m)?),
            };
            let before = scene.objects.len();
            self.object(o, material, &mut scene)?;
            let velocity = o.get_ref().velocity.as_ref().map_or(DVec3::ZERO, |v| v.get_ref().0);
            for n in before..scene.objects.len() {
                scene.objects[n].velocity = velocity;
                object_models.push(model.clone());
                let kind = scene.objects[n].shape.kind().to_owned();
                material_keys.push(keys.clone().map(|k| MaterialKeys { kind, ..k }));
            }
        }
        for l in &f.light {
            match self.other_light(l)? {
                Some(light) => scene.lights.push(light),
                None => scene.lamps.push(self.light(l)?),
            }
        }
        let mut settings = RenderSettings::default();
        if let Some(r) = &f.render {
            let positive =
                |v: &Option<Spanned<u32>>, max: u32, what: &str| -> Result<Option<u32>, Error> {
                    match v {
                        Some(s) if *s.get_ref() < 1 || *s.get_ref() > max => Err(self.err(
                            s.span(),
                            &format!("expected {what} from 1 to {max}, found {}", s.get_ref()),
                        )),
                        Some(s) => Ok(Some(*s.get_ref())),
                        None => Ok(None),
                    }
                };
            settings.width = positive(&r.width, 32768, "a width")?;
            settings.height = positive(&r.height, 32768, "a height")?;
            settings.spp = positive(&r.spp, 65536, "a number of samples")?;
            settings.max_depth = match &r.max_depth {
                Some(s) if *s.get_ref() > 256 => {
                    return Err(self.err(
                        s.span(),
                        &format!("expected a depth from 0 to 256, found {}", s.get_ref()),
                    ))
                }
                other => other.as_ref().map(|s| *s.get_ref()),
            };
            if let Some(m) = &r.model {
                settings.model = Some(self.model_name(m)?);
            }
            if let Some(s) = &r.shutter {
                let [open, close] = *s.get_ref();
                if !(open.is_finite() && close.is_finite() && open <= close) {
                    return Err(self.err(s.span(), &format!("expected a shutter interval [open, close] with open ≤ close, found [{open}, {close}]")));
                }
                scene.camera.shutter = (open, close);
            }
            if let Some(s) = &r.shading {
                settings.shading = Some(Shading::from_name(s.get_ref()).ok_or_else(|| {
                    self.err(
                        s.span(),
                        &format!(
                            "expected a shading ({}), found \"{}\"",
                            Shading::NAMES.join(", "),
                            s.get_ref()
                        ),
                    )
                })?);
            }
        }
        if let Some(s) = settings.shading {
            scene.shading = s;
        }
        let animation = super::animation::parse(self.name, self.text, &scene)?;
        Ok(Loaded {
            scene,
            object_models,
            settings,
            lens,
            material_keys,
            animation,
            source: self.source.take(),
            ..Loaded::default()
        })
    }

    fn model_name(&self, m: &Spanned<String>) -> Result<String, Error> {
        if rta1::illum::names().contains(&m.get_ref().as_str()) {
            Ok(m.get_ref().clone())
        } else {
            Err(self.err(
                m.span(),
                &format!(
                    "unknown illumination model \"{}\"; known models: {}",
                    m.get_ref(),
                    rta1::illum::names().join(", ")
                ),
            ))
        }
    }

    fn camera(&self, c: &Spanned<CameraT>) -> Result<(Camera, Option<Lens>), Error> {
        let span = c.span();
        let c = c.get_ref();
        let thesis = c.eye.is_some() || c.direction.is_some() || c.focal.is_some();
        // `up` belongs to both forms.
        let modern = c.position.is_some() || c.look_at.is_some() || c.fov.is_some();
        let camera = match (thesis, modern) {
            (true, true) => {
                let s = c.position.as_ref().map_or(span.clone(), Spanned::span);
                return Err(self.err(s, "expected either the thesis camera (eye, direction, focal) or position, look_at, fov, found keys of both"));
            }
            (true, false) => {
                let need = |what: &str| {
                    self.err(span.clone(), &format!("the camera needs the key \"{what}\" (thesis form: eye, direction, focal)"))
                };
                let eye = c.eye.as_ref().ok_or_else(|| need("eye"))?.get_ref().0;
                let dir = c.direction.as_ref().ok_or_else(|| need("direction"))?;
                let focal = c.focal.ok_or_else(|| need("focal"))?.0;
                if dir.get_ref().0 == DVec3::ZERO {
                    return Err(
                        self.err(dir.span(), "expected a non-zero view direction, found [0, 0, 0]")
                    );
                }
                self.oriented(eye, dir.get_ref().0, focal, c.up.as_ref())?
            }
            (false, _) => {
                let need = |what: &str| {
                    self.err(span.clone(), &format!("the camera needs the key \"{what}\" (position, look_at, fov; up is optional)"))
                };
                let eye = c.position.as_ref().ok_or_else(|| need("position"))?.get_ref().0;
                let look = c.look_at.as_ref().ok_or_else(|| need("look_at"))?;
                let fov = c.fov.as_ref().ok_or_else(|| need("fov"))?;
                let f = *fov.get_ref();
                if !(f > 0.0 && f < 180.0) {
                    return Err(self.err(fov.span(), &format!("expected a vertical field of view in degrees, between 0 and 180, found {f}")));
                }
                let dir = look.get_ref().0 - eye;
                if dir == DVec3::ZERO || !dir.is_finite() {
                    return Err(self
                        .err(look.span(), "expected a look_at point different from the position"));
                }
                let focal = 0.5 / (0.5 * f.to_radians()).tan();
                self.oriented(eye, dir, focal, c.up.as_ref())?
            }
        };
        let lens = match (c.aperture, c.focus_distance) {
            (None, None) => None,
            (a, fd) => Some(Lens {
                aperture: a.map_or(0.0, |a| a.0),
                focus_distance: fd.map_or(camera.focal, |f| f.0),
            }),
        };
        Ok((camera, lens))
    }

    /// The camera at `eye` looking along `dir`: the thesis's (up is the zenith) or, with
    /// an `up` key, one whose image-plane `v` is `up` made perpendicular to `dir`.
    fn oriented(
        &self,
        eye: DVec3,
        dir: DVec3,
        focal: f64,
        up: Option<&Spanned<Vec3>>,
    ) -> Result<Camera, Error> {
        let Some(up) = up else { return Ok(Camera::thesis(eye, dir, focal)) };
        let d = dir.normalize();
        let u = d.cross(up.get_ref().0);
        if !(u.length() > 1e-9) {
            return Err(
                self.err(up.span(), "expected an up vector not parallel to the view direction")
            );
        }
        self.source.borrow_mut().camera_up = Some(up.get_ref().0);
        let u = u.normalize();
        Ok(Camera {
            eye,
            dir: d,
            look: dir,
            u,
            v: u.cross(d).normalize(),
            focal,
            ..Camera::default()
        })
    }

    /// `[sky] kind = "image"`: a lat-long EXR or HDR file (see [`rta1::scene::environment`]).
    fn environment(
        &self,
        s: &Spanned<SkyT>,
    ) -> Result<rta1::scene::environment::Environment, Error> {
        let span = s.span();
        let s = s.get_ref();
        if s.horizon.is_some() || s.zenith.is_some() || s.colour.is_some() {
            return Err(self.err(span, "an image sky takes file, not horizon, zenith or colour"));
        }
        let file = s.file.as_ref().ok_or_else(|| {
            self.err(
                span.clone(),
                "an image sky needs the key \"file\" (an .exr or .hdr lat-long map)",
            )
        })?;
        let (l, c) = location(self.text, file.span().start);
        let at = format!("{}:{l}:{c}", self.name);
        let dir = self.dir.unwrap_or(Path::new(""));
        let (w, h, pixels) =
            super::image_file::read_rgb(self.files, &at, "sky image", dir, file.get_ref())?;
        self.source.borrow_mut().sky_file = Some(dir.join(file.get_ref()));
        rta1::scene::environment::Environment::new(w, h, pixels).ok_or_else(|| {
            self.err(
                file.span(),
                &format!(
                    "the sky image \"{}\" is empty or has negative or non-finite values",
                    file.get_ref()
                ),
            )
        })
    }

    fn sky(&self, s: &Spanned<SkyT>) -> Result<Sky, Error> {
        let span = s.span();
        let s = s.get_ref();
        if let Some(f) = &s.file {
            return Err(self.err(f.span(), "only an image sky (kind = \"image\") takes a file"));
        }
        let kind = s.kind.as_ref().map_or("gradient", |k| k.get_ref().as_str());
        match kind {
            "gradient" => {
                if let Some(c) = &s.colour {
                    return Err(
                        self.err(c.span(), "a gradient sky takes horizon and zenith, not colour")
                    );
                }
                let need = |w: &str| {
                    self.err(span.clone(), &format!("a gradient sky needs the key \"{w}\""))
                };
                Ok(Sky {
                    horizon: s.horizon.ok_or_else(|| need("horizon"))?.0,
                    zenith: s.zenith.ok_or_else(|| need("zenith"))?.0,
                })
            }
            "constant" => {
                if s.horizon.is_some() || s.zenith.is_some() {
                    return Err(
                        self.err(span, "a constant sky takes colour, not horizon or zenith")
                    );
                }
                let c = s
                    .colour
                    .as_ref()
                    .ok_or_else(|| {
                        self.err(span.clone(), "a constant sky needs the key \"colour\"")
                    })?
                    .get_ref()
                    .0;
                Ok(Sky { horizon: c, zenith: c })
            }
            other => {
                let k = s.kind.as_ref().map_or(span, Spanned::span);
                Err(self.err(
                    k,
                    &format!("expected a sky kind (gradient, constant, image), found \"{other}\""),
                ))
            }
        }
    }

    fn material(&self, m: &Spanned<MaterialT>) -> Result<(Material, KeyLocations), Error> {
        let span = m.span();
        let m = m.get_ref();
        let colour = m.colour.map_or(DVec3::splat(0.8), |c| c.0);
        let kind = m.surface.as_ref().map_or("diffuse", |s| s.get_ref().as_str());
        let surface = match kind {
            "diffuse" => Surface::Diffuse,
            "mirror" => Surface::Mirror,
            "highlight" => Surface::Highlight,
            "mixed" => {
                let need = |w: &str| {
                    self.err(span.clone(), &format!("a mixed surface needs the key \"{w}\""))
                };
                let ks = m.ks.as_ref().ok_or_else(|| need("ks"))?;
                let kd = m.kd.as_ref().ok_or_else(|| need("kd"))?;
                let (a, b) = (ks.get_ref().0, kd.get_ref().0);
                if (a + b - 1.0).abs() > 1e-6 {
                    return Err(self.err(kd.span(), &format!("expected kd with ks + kd = 1 for a mixed surface (ks is {a}), found {b}")));
                }
                Surface::Mixed { ks: a, kd: b }
            }
            "transparent" => Surface::Transparent {
                ior: m
                    .ior
                    .as_ref()
                    .ok_or_else(|| {
                        self.err(span.clone(), "a transparent surface needs the key \"ior\"")
                    })?
                    .get_ref()
                    .0,
            },
            other => {
                let s = m.surface.as_ref().map_or(span, Spanned::span);
                return Err(self.err(
                    s,
                    &format!(
                        "expected a surface type ({}), found \"{other}\"",
                        SURFACES.join(", ")
                    ),
                ));
            }
        };
        let distribution = match &m.distribution {
            None => None,
            Some(d) => Some(Distribution::from_name(d.get_ref()).ok_or_else(|| {
                self.err(
                    d.span(),
                    &format!(
                        "expected a distribution ({}), found \"{}\"",
                        Distribution::NAMES.join(", "),
                        d.get_ref()
                    ),
                )
            })?),
        };
        // A named metal is its complex index, which `eta` and `k` would give again.
        let (eta, k) = match &m.metal {
            None => (m.eta.as_ref().map(|s| s.get_ref().0), m.k.as_ref().map(|s| s.get_ref().0)),
            Some(name) => {
                let metals = rta1::illum::pathtrace::conductor::METALS;
                let names: Vec<&str> = metals.iter().map(|m| m.0).collect();
                let Some((eta, k)) = rta1::illum::pathtrace::conductor::metal(name.get_ref())
                else {
                    return Err(self.err(
                        name.span(),
                        &format!(
                            "expected a metal ({}), found \"{}\"",
                            names.join(", "),
                            name.get_ref()
                        ),
                    ));
                };
                if m.eta.is_some() || m.k.is_some() {
                    return Err(
                        self.err(name.span(), "expected either metal or eta and k, found both")
                    );
                }
                (Some(eta), Some(k))
            }
        };
        // What the surface type holds (ks, kd of a mixed surface; η of a transparent one)
        // is not repeated in the parameters.
        let mixed = matches!(surface, Surface::Mixed { .. });
        let params = Params {
            kd: m.kd.as_ref().filter(|_| !mixed).map(|k| k.get_ref().0),
            ks: m.ks.as_ref().filter(|_| !mixed).map(|k| k.get_ref().0),
            shininess: m.shininess.as_ref().map(|s| s.get_ref().0),
            roughness: m.roughness.as_ref().map(|s| s.get_ref().0),
            distribution,
            ior: m.ior.as_ref().filter(|_| !surface.is_transparent()).map(|s| s.get_ref().0),
            f0: m.f0.as_ref().map(|s| s.get_ref().0),
            absorption: m.absorption.as_ref().map(|s| s.get_ref().0),
            emission: m.emission.as_ref().map(|s| s.get_ref().0),
            eta,
            k,
        };
        // Where each key the parameters hold is written, for the report of unused keys.
        let spans = [
            ("kd", m.kd.as_ref().map(Spanned::span)),
            ("ks", m.ks.as_ref().map(Spanned::span)),
            ("shininess", m.shininess.as_ref().map(Spanned::span)),
            ("roughness", m.roughness.as_ref().map(Spanned::span)),
            ("distribution", m.distribution.as_ref().map(Spanned::span)),
            ("ior", m.ior.as_ref().map(Spanned::span)),
            ("f0", m.f0.as_ref().map(Spanned::span)),
            ("absorption", m.absorption.as_ref().map(Spanned::span)),
            ("emission", m.emission.as_ref().map(Spanned::span)),
            ("eta", m.eta.as_ref().map(Spanned::span)),
            ("k", m.k.as_ref().map(Spanned::span)),
            // A named metal gives `eta` and `k`; the report names it as written.
            ("metal", m.metal.as_ref().map(Spanned::span)),
        ];
        let given = params.given();
        let keys = spans
            .into_iter()
            .filter(|(k, _)| given.contains(k) || *k == "metal")
            .filter_map(|(k, s)| s.map(|s| (k, self.key_location(k, s.start))))
            .collect();
        Ok((Material { colour, surface, params, ..Material::default() }, keys))
    }

    /// `path:line:col` of the key `key` whose value starts at byte `value`: the last
    /// place the key's name is written before its value.
    fn key_location(&self, key: &str, value: usize) -> String {
        let before = self.text.get(..value).unwrap_or(self.text);
        let (l, c) = location(self.text, before.rfind(key).unwrap_or(value));
        format!("{}:{l}:{c}", self.name)
    }

    fn object(
        &self,
        o: &Spanned<ObjectT>,
        material: Material,
        scene: &mut Scene,
    ) -> Result<(), Error> {
        let span = o.span();
        let o = o.get_ref();
        let (kind, kind_span) = match (&o.kind, &o.mesh) {
            (Some(k), _) => (k.get_ref().as_str(), k.span()),
            (None, Some(m)) => ("mesh", m.span()),
            (None, None) => {
                let kinds: Vec<&str> = KINDS.iter().map(|k| k.0).collect();
                return Err(self.err(
                    span,
                    &format!("an object needs the key \"kind\" ({}) or \"mesh\"", kinds.join(", ")),
                ));
            }
        };
        let Some(allowed) = kind_keys(kind) else {
            let kinds: Vec<&str> = KINDS.iter().map(|k| k.0).collect();
            return Err(self.err(
                kind_span,
                &format!("expected an object kind ({}), found \"{kind}\"", kinds.join(", ")),
            ));
        };
        // Keys of other kinds are errors, with the keys this kind allows.
        let present: [(&str, Option<Range<usize>>); 13] = [
            ("centre", o.centre.as_ref().map(Spanned::span)),
            ("radius", o.radius.as_ref().map(Spanned::span)),
            ("radii", o.radii.as_ref().map(Spanned::span)),
            ("point", o.point.as_ref().map(Spanned::span)),
            ("normal", o.normal.as_ref().map(Spanned::span)),
            ("z_min", o.z_min.as_ref().map(Spanned::span)),
            ("z_max", o.z_max.as_ref().map(Spanned::span)),
            ("caps", o.caps.as_ref().map(Spanned::span)),
            ("mesh", o.mesh.as_ref().map(Spanned::span)),
            ("up", o.up.as_ref().map(Spanned::span)),
            ("translate", o.translate.as_ref().map(Spanned::span)),
            ("rotate", o.rotate.as_ref().map(Spanned::span)),
            ("scale", o.scale.as_ref().map(Spanned::span)),
        ];
        for (key, s) in &present {
            if let Some(s) = s {
                if !allowed.contains(key) {
                    return Err(self.err(
                        s.clone(),
                        &format!("the key \"{key}\" does not belong to a {kind}; allowed keys for a {kind}: kind, material, model, velocity, {}", allowed.join(", ")),
                    ));
                }
            }
        }
        let need = |key: &str| self.err(span.clone(), &format!("a {kind} needs the key \"{key}\""));
        let shape = match kind {
            "sphere" => Primitive::Sphere(Sphere {
                centre: o.centre.as_ref().ok_or_else(|| need("centre"))?.get_ref().0,
                radius: o.radius.as_ref().ok_or_else(|| need("radius"))?.get_ref().0,
            }),
            "ellipsoid" => Primitive::Ellipsoid(Ellipsoid {
                centre: o.centre.as_ref().ok_or_else(|| need("centre"))?.get_ref().0,
                radii: o.radii.as_ref().ok_or_else(|| need("radii"))?.get_ref().0,
            }),
            "cylinder" => {
                let centre = o.centre.as_ref().ok_or_else(|| need("centre"))?.get_ref().0;
                let radius = o.radius.as_ref().ok_or_else(|| need("radius"))?.get_ref().0;
                match (&o.z_min, &o.z_max) {
                    (None, None) => {
                        if let Some(c) = &o.caps {
                            return Err(self.err(c.span(), "an infinite cylinder has no caps; give z_min and z_max for a finite one"));
                        }
                        Primitive::Cylinder(Cylinder { centre, radius })
                    }
                    (Some(a), Some(b)) => {
                        let (z0, z1) = (*a.get_ref(), *b.get_ref());
                        if !(z0.is_finite() && z1.is_finite() && z0 < z1) {
                            return Err(self.err(b.span(), &format!("expected z_max greater than z_min ({z0}), found {z1}")));
                        }
                        let caps = o.caps.as_ref().is_none_or(|c| *c.get_ref());
                        Primitive::CappedCylinder(CappedCylinder { centre, radius, z0, z1, caps })
                    }
                    _ => return Err(self.err(span, "a finite cylinder needs both z_min and z_max (or neither, for the thesis's infinite one)")),
                }
            }
            "plane" => {
                let point = o.point.as_ref().ok_or_else(|| need("point"))?.get_ref().0;
                let n = o.normal.as_ref().ok_or_else(|| need("normal"))?;
                let normal = n
                    .get_ref()
                    .0
                    .try_normalize()
                    .ok_or_else(|| self.err(n.span(), "expected a non-zero normal"))?;
                Primitive::Plane(Plane { point, normal })
            }
            _ => return self.mesh(o, span, material, scene),
        };
        scene.objects.push(Object { shape, material, ..Object::default() });
        Ok(())
    }

    fn mesh(
        &self,
        o: &ObjectT,
        span: Range<usize>,
        material: Material,
        scene: &mut Scene,
    ) -> Result<(), Error> {
        let file = o.mesh.as_ref().ok_or_else(|| {
            self.err(span.clone(), "a mesh needs the key \"mesh\" (a .obj, .gltf or .glb file)")
        })?;
        let (l, c) = location(self.text, file.span().start);
        let at = format!("{}:{l}:{c}", self.name);
        let dir = self.dir.unwrap_or(Path::new(""));
        let mut imported = super::read_mesh(self.files, &at, dir, file.get_ref())?;
        let y_up = match &o.up {
            None => true,
            Some(u) => match u.get_ref().as_str() {
                "y" => true,
                "z" => false,
                other => {
                    return Err(self.err(
                        u.span(),
                        &format!("expected the file's up axis (\"y\" or \"z\"), found \"{other}\""),
                    ))
                }
            },
        };
        let t = o.translate.as_ref().map_or(DVec3::ZERO, |t| t.get_ref().0);
        let r = o.rotate.as_ref().map_or(DVec3::ZERO, |r| r.get_ref().0);
        let s = o.scale.as_ref().map_or(DVec3::ONE, |s| s.get_ref().0);
        imported.transform(&super::import::placement(t, r, s, y_up));
        // An object's material replaces the file's own; without one the file's are kept.
        if o.material.is_some() {
            for p in &mut imported.parts {
                p.material = material;
            }
        }
        imported.cameras.clear();
        imported.lamps.clear();
        imported.lights.clear();
        let first = scene.objects.len();
        if imported.add_to(scene) == 0 {
            return Err(
                self.err(file.span(), &format!("mesh \"{}\" has no triangles", file.get_ref()))
            );
        }
        self.source.borrow_mut().meshes.push(super::source::MeshRef {
            file: dir.join(file.get_ref()),
            y_up,
            translate: t,
            rotate: r,
            scale: s,
            material: o.material.is_some(),
            objects: first..scene.objects.len(),
        });
        Ok(())
    }

    fn light(&self, l: &Spanned<LightT>) -> Result<Lamp, Error> {
        let span = l.span();
        let l = l.get_ref();
        let kind = l.kind.as_ref().map_or("point", |k| k.get_ref().as_str());
        let need =
            |w: &str| self.err(span.clone(), &format!("a {kind} light needs the key \"{w}\""));
        let colour = l.intensity.as_ref().ok_or_else(|| need("intensity"))?.get_ref().0;
        let refuse = |s: Option<Range<usize>>, w: &str| match s {
            Some(s) => Err(self.err(s, &format!("a {kind} light does not take the key \"{w}\""))),
            None => Ok(()),
        };
        match kind {
            "point" | "sphere" => {
                refuse(l.direction.as_ref().map(Spanned::span), "direction")?;
                let radius = l.radius.as_ref().map_or(0.0, |r| r.get_ref().0);
                if kind == "point" {
                    if let Some(r) = &l.radius {
                        if r.get_ref().0 > 0.0 {
                            return Err(self.err(
                                r.span(),
                                "a point light has no radius; use kind = \"sphere\"",
                            ));
                        }
                    }
                } else if !(radius > 0.0) {
                    return Err(need("radius"));
                }
                Ok(Lamp {
                    position: l.position.as_ref().ok_or_else(|| need("position"))?.get_ref().0,
                    colour,
                    radius,
                    ..Lamp::default()
                })
            }
            "directional" => {
                refuse(l.position.as_ref().map(Spanned::span), "position")?;
                refuse(l.radius.as_ref().map(Spanned::span), "radius")?;
                let d = l.direction.as_ref().ok_or_else(|| need("direction"))?;
                let dir = d
                    .get_ref()
                    .0
                    .try_normalize()
                    .ok_or_else(|| self.err(d.span(), "expected a non-zero direction"))?;
                Ok(Lamp {
                    position: -DIRECTIONAL_DISTANCE * dir,
                    colour: colour * DIRECTIONAL_DISTANCE * DIRECTIONAL_DISTANCE,
                    ..Lamp::default()
                })
            }
            other => {
                let k = l.kind.as_ref().map_or(span, Spanned::span);
                Err(self.err(
                    k,
                    &format!(
                        "expected a light kind ({}), found \"{other}\"",
                        lights::KINDS.iter().map(|(k, _)| *k).collect::<Vec<_>>().join(", ")
                    ),
                ))
            }
        }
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
