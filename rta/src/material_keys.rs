//! Material keys against illumination models: which model reads which key of a
//! material ([`rta1::scene::material::KEYS`]), and the report of keys a scene gives to an
//! object whose model does not read them (as pbrt's `ReportUnused`).
//!
//! Each model declares the keys it reads beside its code
//! ([`IlluminationModel::material_keys`](rta1::illum::IlluminationModel::material_keys)),
//! so [`table`] (`rta models --params`, and the table in `scenes/README.md`, which a
//! test compares with it) is derived from the models themselves.
//!
//! A key an object's model does not read gets one warning per material, key and model,
//! at the key's place in the file:
//!
//! ```text
//! rta: warning: scene.toml:12:1: object 3 (sphere): key "shininess" of material "copper" is not used by model "thesis"
//! ```
//!
//! followed by ` (same for N more objects)` when other objects share that material and
//! model. Objects are numbered by their `[[object]]` table in the file, from 1. With
//! `--strict` the first such key is an error (exit 2) instead.

use crate::scene::toml_file::MaterialKeys;
use rta1::scene::material::KEYS;
use rta1::scene::Scene;
use std::fmt::Write as _;

/// Keys the tracer itself reads whatever the model: `emission` is light the tracer adds to
/// every model's shading (`rta1::scene::lights::emission`).
pub const TRACER_KEYS: &[&str] = &["emission"];

/// The keys the model called `name` reads, with the tracer's own, in [`KEYS`] order (none
/// for a name that is not a model).
pub fn used_by(name: &str) -> Vec<&'static str> {
    let Ok(model) = rta1::illum::create(name) else { return Vec::new() };
    let own = model.material_keys();
    KEYS.iter().copied().filter(|k| own.contains(k) || TRACER_KEYS.contains(k)).collect()
}

/// The table "model × key: used / ignored" of every model, in Markdown.
pub fn table() -> String {
    let mut out = String::new();
    let _ = writeln!(out, "| model | {} |", KEYS.join(" | "));
    let _ = writeln!(out, "|---|{}", "---|".repeat(KEYS.len()));
    for name in rta1::illum::names() {
        let used = used_by(name);
        let cells: Vec<&str> =
            KEYS.iter().map(|k| if used.contains(k) { "used" } else { "ignored" }).collect();
        let _ = writeln!(out, "| `{name}` | {} |", cells.join(" | "));
    }
    out
}

/// The model each object is shaded with when it is not the render's own (`None`):
/// `--surface-model` by the object's surface type first (`by_type`, index = type),
/// then the scene file's `model` key (`file_models`, by object).
pub fn per_object<'a>(
    scene: &Scene,
    by_type: &[Option<&'a str>; 5],
    file_models: &'a [Option<String>],
) -> Vec<Option<&'a str>> {
    scene
        .objects
        .iter()
        .enumerate()
        .map(|(n, o)| {
            by_type[usize::from(o.material.surface.type_number())]
                .or_else(|| file_models.get(n).and_then(|m| m.as_deref()))
        })
        .collect()
}

/// The warnings for the keys objects' materials give (`keys`, by object) that their
/// models (`models`, by object; `None`: `main`) do not read, in file order: one per
/// material, key and model, naming the first object.
pub fn unused(keys: &[Option<MaterialKeys>], models: &[Option<&str>], main: &str) -> Vec<String> {
    let mut found: Vec<Unused> = Vec::new();
    for (n, given) in keys.iter().enumerate() {
        let Some(given) = given else { continue };
        let model = models.get(n).copied().flatten().unwrap_or(main);
        let used = used_by(model);
        for (key, at) in &given.keys {
            // `metal` is a name for an `eta` and a `k`: a model that reads them reads it.
            if used.contains(key) || (*key == "metal" && used.contains(&"eta")) {
                continue;
            }
            let same =
                |u: &&mut Unused| (u.material, u.key, u.model) == (&given.material, key, model);
            match found.iter_mut().find(same) {
                Some(u) => {
                    if !u.objects.contains(&given.object) {
                        u.objects.push(given.object);
                    }
                }
                None => found.push(Unused {
                    material: &given.material,
                    key,
                    model,
                    at,
                    kind: &given.kind,
                    objects: vec![given.object],
                }),
            }
        }
    }
    found.iter().map(Unused::message).collect()
}

/// One material key that one model ignores, with the objects it concerns.
struct Unused<'a> {
    material: &'a str,
    key: &'a str,
    model: &'a str,
    /// Where the key is written, `path:line:col`.
    at: &'a str,
    /// The first object's kind.
    kind: &'a str,
    /// The objects' numbers, the first first.
    objects: Vec<usize>,
}

impl Unused<'_> {
    fn message(&self) -> String {
        let same = match self.objects.len() {
            0 | 1 => String::new(),
            2 => " (same for 1 more object)".to_owned(),
            k => format!(" (same for {} more objects)", k - 1),
        };
        format!(
            "{}: object {} ({}): key \"{}\" of material \"{}\" is not used by model \"{}\"{same}",
            self.at,
            self.objects.first().copied().unwrap_or(0),
            self.kind,
            self.key,
            self.material,
            self.model
        )
    }
}
