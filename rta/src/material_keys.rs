//! Material keys against illumination models: which model reads which key of a
//! material ([`rta1::material::KEYS`]), and the report of keys a scene gives to an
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
use rta1::material::KEYS;
use rta1::scene::Scene;
use std::fmt::Write as _;

/// The keys the model called `name` reads (none for a name that is not a model).
pub fn used_by(name: &str) -> &'static [&'static str] {
    rta1::illum::create(name).map_or(&[], |m| m.material_keys())
}

/// The table "model × key: used / ignored" of every model, in Markdown.
pub fn table() -> String {
    let mut out = String::new();
    let _ = writeln!(out, "| model | {} |", KEYS.join(" | "));
    let _ = writeln!(out, "|---|{}", "---|".repeat(KEYS.len()));
    for name in rta1::illum::NAMES {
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
    // (material, key, model) → (location, kind of the first object, the objects)
    let mut found: Vec<((&str, &str, &str), (&str, &str, Vec<usize>))> = Vec::new();
    for (n, given) in keys.iter().enumerate() {
        let Some(given) = given else { continue };
        let model = models.get(n).copied().flatten().unwrap_or(main);
        let used = used_by(model);
        for (key, at) in &given.keys {
            if used.contains(key) {
                continue;
            }
            let id = (given.material.as_str(), *key, model);
            match found.iter_mut().find(|(k, _)| *k == id) {
                Some((_, (_, _, objects))) => {
                    if !objects.contains(&given.object) {
                        objects.push(given.object);
                    }
                }
                None => found.push((id, (at.as_str(), given.kind.as_str(), vec![given.object]))),
            }
        }
    }
    found
        .into_iter()
        .map(|((material, key, model), (at, kind, objects))| {
            let same = match objects.len() {
                1 => String::new(),
                2 => " (same for 1 more object)".to_owned(),
                k => format!(" (same for {} more objects)", k - 1),
            };
            format!(
                "{at}: object {} ({kind}): key \"{key}\" of material \"{material}\" is not used by model \"{model}\"{same}",
                objects[0]
            )
        })
        .collect()
}
