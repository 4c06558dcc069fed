//! `rta export`: the same scene written for another renderer, so that rta can be
//! measured side by side with it on the same work and cross-checked against a
//! physically based renderer.
//!
//! - [`povray`] — a POV-Ray 3.7 scene (`rta export --to povray SCENE -o twin.pov`).
//! - [`mitsuba`] — Mitsuba 3 XML (`rta export --to mitsuba SCENE -o twin.xml`), with its
//!   side files (meshes, environment map) beside it.
//!
//! The registry is [`run`]: one `match` over [`crate::cli::ExportFormat`].

pub mod lights;
pub mod mitsuba;
pub mod povray;

use crate::cli::{ExportArgs, ExportFormat};
use crate::scene::Source;
use crate::Error;
use glam::DVec3;
use rta1::primitives::mesh::{Mesh, Shading};
use rta1::scene::Scene;
use std::path::Path;

/// What an exported scene must reproduce beyond the scene itself: the render settings
/// that fix the amount of work.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Work {
    /// Image width the twin is meant to be rendered at.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Samples per pixel (a square n² becomes an n × n grid).
    pub spp: u32,
    /// Maximum recursion depth of mirror and refracted rays.
    pub max_depth: u32,
    /// The twin's file name, for the render command its header gives.
    pub file: String,
    /// How the render shades meshes: flat ones are written without vertex normals.
    pub shading: Shading,
}

/// The vertex normals a twin gives `mesh` under the render's `shading`: `None` for flat
/// shading, and for a mesh with a vertex that has no unit normal (a vertex of no
/// triangle, or of degenerate ones only), which is then written flat rather than with
/// a zero normal the other renderer would normalize to NaN.
pub fn smooth_normals(shading: Shading, mesh: &Mesh) -> Option<Vec<DVec3>> {
    let normals = mesh.normals();
    let usable = normals.len() == mesh.vertex_count()
        && normals.iter().all(|n| n.is_finite() && *n != DVec3::ZERO);
    (shading != Shading::Flat && usable).then_some(normals)
}

/// The POV-Ray text of `scene`.
pub fn export(scene: &Scene, format: ExportFormat, work: &Work) -> String {
    match format {
        ExportFormat::Povray => povray::write(scene, work),
        ExportFormat::Mitsuba => {
            let twin = mitsuba::write(
                scene,
                &mitsuba::Options {
                    width: work.width,
                    height: work.height,
                    spp: work.spp,
                    stem: "twin".into(),
                    max_depth: None,
                    shading: work.shading,
                },
            );
            twin.xml
        }
    }
}

/// Runs `rta export`: writes the twin (atomically) and, for Mitsuba, its side files.
pub fn run(a: &ExportArgs) -> Result<(), Error> {
    let source = a.scene.as_deref().map_or(Source::Default, Source::Path);
    let loaded = crate::scene::load_source(source, &crate::scene::Options::default())?;
    let scene = loaded.scene;
    // The mesh shading is a render setting: a TOML scene's `[render] shading`.
    let shading = loaded.settings.shading.unwrap_or_default();
    let file = a.output.file_name().map_or("twin.pov".into(), |f| f.to_string_lossy().into_owned());
    let max_depth = a.max_depth.unwrap_or(5);
    let work = Work { width: a.width, height: a.height, spp: a.spp, max_depth, file, shading };
    match a.to {
        ExportFormat::Povray => write(&a.output, povray::write(&scene, &work).as_bytes()),
        ExportFormat::Mitsuba => {
            if let Some(why) = mitsuba::refusal(&scene) {
                return Err(Error::Input(format!("rta export --to mitsuba: {why}")));
            }
            let stem = a.output.file_stem().and_then(|s| s.to_str()).unwrap_or("twin").to_owned();
            let twin = mitsuba::write(
                &scene,
                &mitsuba::Options {
                    width: a.width,
                    height: a.height,
                    spp: a.spp,
                    stem,
                    max_depth: a.max_depth,
                    shading,
                },
            );
            write(&a.output, twin.xml.as_bytes())?;
            let dir = a.output.parent().unwrap_or(Path::new("."));
            for (name, bytes) in &twin.files {
                write(&dir.join(name), bytes)?;
            }
            for w in &twin.warnings {
                eprintln!("rta: warning: {w}");
            }
            Ok(())
        }
    }
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    rta2::store::write_atomic(path, |w| w.write_all(bytes))
        .map_err(|e| Error::Runtime(format!("{}: cannot write: {e}", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rta1::primitives::Primitive;
    use rta1::scene::Object;

    /// A tetrahedron, with a fifth vertex of no triangle when `stray`.
    fn tetrahedron(stray: bool) -> Scene {
        let mut p = vec![
            DVec3::new(0.0, 0.0, 0.5),
            DVec3::new(1.0, 0.0, 0.5),
            DVec3::new(0.0, 1.0, 0.5),
            DVec3::new(0.0, 0.0, 1.5),
        ];
        if stray {
            p.push(DVec3::new(5.0, 5.0, 5.0));
        }
        let mesh = Mesh::new(p, vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], None);
        Scene {
            objects: vec![Object { shape: Primitive::Mesh(0), ..Default::default() }],
            meshes: vec![std::sync::Arc::new(mesh)],
            ..Scene::default()
        }
    }

    #[test]
    fn both_twins_carry_the_normals_only_when_every_vertex_has_one() {
        for (shading, stray, smooth) in [
            (Shading::Phong, false, true),
            (Shading::Gouraud, false, true),
            (Shading::Flat, false, false),
            (Shading::Phong, true, false),
        ] {
            let scene = tetrahedron(stray);
            let work =
                Work { width: 8, height: 8, spp: 1, max_depth: 1, file: "tw.pov".into(), shading };
            let options = mitsuba::Options {
                width: 8,
                height: 8,
                spp: 1,
                stem: "tw".into(),
                max_depth: None,
                shading,
            };
            assert_eq!(
                smooth_normals(shading, &scene.meshes[0]).is_some(),
                smooth,
                "{shading:?}, stray vertex {stray}"
            );
            assert_eq!(
                povray::write(&scene, &work).contains("normal_vectors"),
                smooth,
                "POV-Ray, {shading:?}, stray vertex {stray}"
            );
            let twin = mitsuba::write(&scene, &options);
            assert_eq!(
                !twin.xml.contains("face_normals"),
                smooth,
                "Mitsuba, {shading:?}, stray vertex {stray}"
            );
        }
    }
}
