//! `include = ["materials.toml", …]`: material libraries shared by several scenes. An
//! included file holds only `[material.NAME]` tables (the same keys as a scene's); it
//! is confined, counted and located like every file a scene refers to (errors point
//! into the included file), and a material may be defined once only, in the scene or
//! in one included file.

use super::{at, location, Builder, KeyLocations, MaterialT};
use crate::error::quote;
use crate::Error;
use rta1::scene::material::Material;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Library {
    #[serde(default)]
    material: BTreeMap<String, Spanned<MaterialT>>,
}

/// Included materials by name: the material, where its keys are written, and the file
/// that defines it.
pub(super) type Included = BTreeMap<String, ((Material, KeyLocations), String)>;

impl Builder<'_> {
    /// The materials of the included files (with where their model parameters are
    /// written, in the included file), each with the file that defines it.
    pub(super) fn included(&self, list: &[Spanned<String>]) -> Result<Included, Error> {
        let mut out = Included::new();
        for reference in list {
            let (l, c) = location(self.text, reference.span().start);
            let at_ref = format!("{}:{l}:{c}", self.name);
            let dir = self.dir.unwrap_or(Path::new(""));
            let path = self.files.resolve(&at_ref, "included file", dir, reference.get_ref())?;
            let name = path.display().to_string();
            let bytes = self.files.read_checked(&name, &path, None)?;
            let text =
                super::super::Input { name: &name, bytes: &bytes, dir: None, files: self.files }
                    .text()?
                    .to_owned();
            let lib: Library = toml::from_str(&text).map_err(|e| {
                let msg = super::rephrase(e.message());
                match e.span() {
                    Some(s) => at(&name, &text, s, &msg),
                    None => Error::Input(format!("{name}: {}", crate::error::clean(&msg))),
                }
            })?;
            let inner = Builder {
                name: &name,
                text: &text,
                dir: path.parent(),
                files: self.files,
                references: Default::default(),
            };
            for (m, def) in &lib.material {
                if let Some((_, first)) = out.get(m) {
                    return Err(inner.err(
                        def.span(),
                        &format!("the material {} is already defined in {first}", quote(m)),
                    ));
                }
                out.insert(m.clone(), (inner.material(def)?, name.clone()));
            }
        }
        Ok(out)
    }
}
