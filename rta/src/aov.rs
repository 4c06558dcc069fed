//! `--aov LIST`: image layers stored beside the colour in one multi-layer EXR — the
//! lighting layers of the model's terms, which sum to the image, and data about each
//! pixel's first hit.
//!
//! | layer | channels | value per pixel (the mean over its samples) |
//! |---|---|---|
//! | `ambient`, `diffuse`, `highlight`, `reflection`, `transmission`, `emission`, `sky`, `atmosphere`, `other` | `.R .G .B` | the camera rays' terms of that layer ([`rta1::trace::record::Layer`]) |
//! | `albedo` | `.R .G .B` | the colour `C` of the surface the camera ray meets (0: sky) |
//! | `normal` | `.R .G .B` | its unit normal turned towards the camera (x, y, z; 0: sky) |
//! | `depth` | `.Y` | the distance along the camera ray (0: sky) |
//! | `object` | `.Y` | of the first sample: object n + 1, −1 the floor, −2 a lamp or light, 0 the sky |
//! | `rays` | `.Y` | every ray the pixel traced (they sum to `--stats`' total) |
//! | `time` | `.Y` | seconds spent tracing the pixel (not reproducible: a measurement) |
//!
//! `lighting` names all the lighting layers, `data` the others, `all` both. Each model
//! declares its lighting layers (`rta models`); a layer a model does not have is black.

use crate::Error;
use rta1::scene::HitId;
use rta1::trace::record::{Layer, Record};
use rta1::Rgb;

/// One layer `--aov` can store.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Aov {
    /// A lighting layer: the model's terms of that layer.
    Lighting(Layer),
    /// The surface colour the camera ray meets.
    Albedo,
    /// Its normal, facing the camera.
    Normal,
    /// The distance to it.
    Depth,
    /// What it is.
    Object,
    /// Rays traced for the pixel.
    Rays,
    /// Time spent on the pixel.
    Time,
}

/// The data layers, in the order `--aov data` stores them.
const DATA: [(&str, Aov); 6] = [
    ("albedo", Aov::Albedo),
    ("normal", Aov::Normal),
    ("depth", Aov::Depth),
    ("object", Aov::Object),
    ("rays", Aov::Rays),
    ("time", Aov::Time),
];

impl Aov {
    /// The layer's name.
    pub fn name(self) -> &'static str {
        match self {
            Aov::Lighting(l) => l.name(),
            _ => DATA.iter().find(|(_, a)| *a == self).map_or("", |(n, _)| n),
        }
    }

    /// Its channels' EXR names.
    pub fn channels(self) -> Vec<String> {
        let suffixes: &[&str] = match self {
            Aov::Lighting(_) | Aov::Albedo | Aov::Normal => &["R", "G", "B"],
            _ => &["Y"],
        };
        suffixes.iter().map(|c| format!("{}.{c}", self.name())).collect()
    }
}

/// Every name `--aov` takes.
pub fn names() -> Vec<&'static str> {
    let mut out: Vec<&str> = Layer::ALL.iter().map(|l| l.name()).collect();
    out.extend(DATA.iter().map(|(n, _)| *n));
    out.extend(["lighting", "data", "all"]);
    out
}

/// Reads `--aov LIST` (comma-separated names); each layer once, in the order given.
pub fn parse(list: &str) -> Result<Vec<Aov>, Error> {
    let mut out: Vec<Aov> = Vec::new();
    for name in list.split(',').map(str::trim) {
        let lighting = || Layer::ALL.iter().map(|l| Aov::Lighting(*l)).collect::<Vec<_>>();
        let data = || DATA.iter().map(|(_, a)| *a).collect::<Vec<_>>();
        let these = match name {
            "lighting" => lighting(),
            "data" => data(),
            "all" => [lighting(), data()].concat(),
            _ => match (Layer::from_name(name), DATA.iter().find(|(n, _)| *n == name)) {
                (Some(l), _) => vec![Aov::Lighting(l)],
                (None, Some((_, a))) => vec![*a],
                (None, None) => {
                    return Err(Error::Input(format!(
                        "--aov: unknown layer \"{name}\"; expected a comma-separated list of: {}",
                        names().join(", ")
                    )))
                }
            },
        };
        for a in these {
            if !out.contains(&a) {
                out.push(a);
            }
        }
    }
    Ok(out)
}

/// The EXR names of the channels of `layers`, in order.
pub fn channels(layers: &[Aov]) -> Vec<String> {
    layers.iter().flat_map(|a| a.channels()).collect()
}

/// What a pixel's layers are made of: its record (camera rays and their terms), the rays
/// it traced and the seconds it took.
pub struct PixelData<'a> {
    /// The pixel's record ([`Record::camera_only`] is enough).
    pub record: &'a Record,
    /// Rays traced for it.
    pub rays: u64,
    /// Seconds spent on it.
    pub seconds: f64,
}

/// Appends the values of `layers` for one pixel to `out`, in [`channels`]' order.
pub fn push(layers: &[Aov], p: &PixelData<'_>, out: &mut Vec<f32>) {
    let lighting = p.record.layers();
    let samples = p.record.samples.len().max(1) as f64;
    // The first hits of the samples' camera rays (sky: none).
    let hits = || {
        p.record.samples.iter().filter_map(|s| s.ray).filter_map(|r| {
            let ray = &p.record.rays[r];
            ray.hit.map(|h| (h, ray.dir))
        })
    };
    let mean = |f: &dyn Fn(&rta1::trace::record::HitRecord, glam::DVec3) -> Rgb| {
        hits().map(|(h, d)| f(&h, d)).sum::<Rgb>() / samples
    };
    let rgb = |c: Rgb, out: &mut Vec<f32>| {
        out.extend(c.to_array().map(crate::render::to_f32));
    };
    for a in layers {
        match a {
            Aov::Lighting(l) => {
                let k = Layer::ALL.iter().position(|x| x == l).unwrap_or(0);
                rgb(lighting[k], out);
            }
            Aov::Albedo => rgb(mean(&|h, _| h.colour), out),
            Aov::Normal => {
                rgb(mean(&|h, d| if h.normal.dot(d) > 0.0 { -h.normal } else { h.normal }), out)
            }
            Aov::Depth => out.push(crate::render::to_f32(mean(&|h, _| Rgb::splat(h.t)).x)),
            Aov::Object => {
                let first = p.record.samples.first().and_then(|s| s.ray);
                let id = first.and_then(|r| p.record.rays[r].hit.map(|h| h.id));
                let lamp = first.is_some_and(|r| p.record.rays[r].lamp.is_some());
                out.push(match id {
                    Some(HitId::Object(n) | HitId::Triangle { object: n, .. }) => n as f32 + 1.0,
                    Some(HitId::Floor) => -1.0,
                    Some(HitId::Lamp(_) | HitId::Light(_)) => -2.0,
                    None if lamp => -2.0,
                    None => 0.0,
                });
            }
            Aov::Rays => out.push(p.rays as f32),
            Aov::Time => out.push(p.seconds as f32),
        }
    }
}
