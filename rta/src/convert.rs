//! `rta convert IN -o OUT`: a scene in another format, everything or nothing.
//!
//! The target format's writer lists what it cannot hold ([`toml_write::losses`],
//! [`rta_losses`]); a conversion that would drop anything is refused with that list,
//! unless `--lossy` asks to go on (one warning per dropped thing). A faithful
//! conversion is also checked: the text written is read back and compared with the
//! scene it came from, and any difference refuses it, so a feature a writer does not
//! know yet is reported instead of lost.

use crate::scene::{self, rta_file, toml_write, Loaded};
use crate::Error;
use rta1::camera::Camera;
use rta1::primitives::Primitive;
use rta1::scene::lights::Light;
use rta1::scene::material::Params;
use std::path::{Path, PathBuf};

/// The formats `rta convert` writes, by extension.
pub const TARGETS: &[&str] = &["toml", "rta"];

/// Converts the scene `input` (`None`: the default scene) to `output`, whose extension
/// chooses the format; `lossy` writes what the format holds when it cannot hold all.
pub fn run(input: Option<&Path>, output: &Path, lossy: bool) -> Result<(), Error> {
    let out = output.display();
    let ext = output.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let Some(ext) = ext.filter(|e| TARGETS.contains(&e.as_str())) else {
        return Err(Error::Input(format!("{out}: unknown output format; known: .toml, .rta")));
    };
    let base = match output.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    crate::output::probe_dir(output)?;
    let loaded = scene::load_full(input, &scene::Limits::default())?;
    let name = input.map_or(scene::DEFAULT_SCENE_NAME.to_owned(), |p| p.display().to_string());
    let (text, mut lost) = if ext == "toml" {
        let file = input
            .and_then(|p| p.file_name())
            .map_or(name.clone(), |f| f.to_string_lossy().into_owned());
        let body = toml_write::write(&loaded, base);
        (
            format!("# {file}, converted by `rta convert`. Format: scenes/README.md.\n{body}"),
            toml_write::losses(&loaded),
        )
    } else {
        (rta_file::write(&loaded.scene), rta_losses(&loaded))
    };
    if loaded.animation.is_some() {
        // Neither writer knows keyframes: the file would hold one frame of them.
        lost.push("the [animation] keyframes".to_owned());
    }
    if !lost.is_empty() {
        if !lossy {
            return Err(Error::Input(format!(
                "{name} → {out}: a .{ext} file cannot hold:\n  {}\nnothing written (--lossy writes the rest)",
                lost.join("\n  ")
            )));
        }
        for l in &lost {
            eprintln!("rta: warning: {out}: left out {l}");
        }
    }
    // The new file refers to the same files; those outside its directory are read only
    // with `--allow-path` (a scene reads its own directory), which the note names.
    let outside = outside_dirs(&loaded, base);
    if lost.is_empty() {
        let options = scene::Options {
            base: Some(base.to_path_buf()),
            allowed: outside.clone(),
            ..scene::Options::default()
        };
        let name_out = out.to_string();
        let source = scene::Source::Bytes { name: &name_out, bytes: text.as_bytes() };
        let back = scene::load_source(source, &options);
        let expected = if ext == "toml" { loaded.clone() } else { as_rta(&loaded) };
        let diff = match &back {
            Ok(back) => differences(&expected, back),
            Err(e) => vec![format!("the text written does not read back ({e})")],
        };
        if !diff.is_empty() {
            return Err(Error::Input(format!(
                "{name} → {out}: the .{ext} writer would change:\n  {}\nnothing written",
                diff.join("\n  ")
            )));
        }
    }
    rta2::store::write_atomic(output, |w| w.write_all(text.as_bytes()))
        .map_err(|e| Error::Runtime(format!("{out}: cannot write: {e}")))?;
    if !outside.is_empty() {
        let flags: Vec<String> =
            outside.iter().map(|d| format!("--allow-path {}", d.display())).collect();
        eprintln!(
            "rta: note: {out} refers to files outside its directory; render it with {}",
            flags.join(" ")
        );
    }
    Ok(())
}

/// The directories of the files `l` refers to (meshes, the sky image) that lie outside
/// `base`, each once, in order.
fn outside_dirs(l: &Loaded, base: &Path) -> Vec<PathBuf> {
    let canonical = |p: &Path| p.canonicalize().unwrap_or_else(|_| p.to_path_buf());
    let base = canonical(base);
    let files = l
        .references
        .meshes
        .iter()
        .map(|m| m.file.as_path())
        .chain(l.references.sky_file.as_deref());
    let mut out: Vec<PathBuf> = Vec::new();
    for f in files {
        let dir = canonical(f.parent().unwrap_or(Path::new(".")));
        if !dir.starts_with(&base) && !out.contains(&dir) {
            out.push(dir);
        }
    }
    out
}

/// What a `.rta` file cannot hold of `l`, one phrase per thing: the format has a
/// thesis camera, cylinders, ellipsoids and spheres with the five surface types, lamps,
/// the floor, ambient light and a gradient sky, and nothing else.
pub fn rta_losses(l: &Loaded) -> Vec<String> {
    let s = &l.scene;
    let mut out = Vec::new();
    let c = &s.camera;
    let thesis = Camera::thesis(c.eye, c.look, c.focal);
    if (thesis.dir, thesis.u, thesis.v) != (c.dir, c.u, c.v) {
        out.push("the camera's up vector".to_owned());
    }
    if c.projection != rta1::camera::Projection::Perspective {
        let kind = c.projection.name();
        out.push(format!("the {kind} camera (the format has the thesis's perspective one)"));
    }
    if l.lens.is_some() || c.aperture > 0.0 {
        out.push("the camera's lens (aperture, focus_distance)".to_owned());
    }
    if c.shutter != (0.0, 0.0) {
        out.push("the shutter interval".to_owned());
    }
    if l.settings != scene::RenderSettings::default() {
        out.push("the [render] settings".to_owned());
    }
    if s.environment.is_some() {
        out.push("the sky image".to_owned());
    }
    if s.floor.is_none() {
        out.push("the absence of a floor (a .rta scene always has one: it would be black)".into());
    }
    for (n, light) in s.lights.iter().enumerate() {
        let kind = match light {
            Light::Quad(_) => "quad",
            Light::Disc(_) => "disc",
            Light::Spot(_) => "spot",
            Light::Sphere(_) => "emissive sphere",
        };
        out.push(format!("light {n}: a {kind} light"));
    }
    for (n, o) in s.objects.iter().enumerate() {
        match (&o.shape, l.references.mesh_of(n)) {
            (Primitive::Cylinder(_) | Primitive::Ellipsoid(_) | Primitive::Sphere(_), _) => {}
            (Primitive::Mesh(_), Some(m)) => {
                if m.objects.start == n {
                    let which = match m.objects.len() {
                        1 => format!("object {n}"),
                        k => format!("objects {n}–{}", n + k - 1),
                    };
                    out.push(format!("{which}: the mesh {}", m.file.display()));
                }
                continue;
            }
            (shape, _) => {
                let kind = shape.kind();
                let article = if kind.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
                out.push(format!("object {n}: {article} {kind}"));
                continue;
            }
        }
        let params = set_params(&o.material.params);
        if !params.is_empty() {
            out.push(format!("object {n}: its material's {}", params.join(", ")));
        }
        if let Some(t) = &o.material.texture {
            out.push(format!("object {n}: its material's {} texture", t.pattern.name()));
        }
        if let Some(Some(m)) = l.object_models.get(n) {
            out.push(format!("object {n}: its model \"{m}\""));
        }
        if o.velocity != glam::DVec3::ZERO {
            out.push(format!("object {n}: its velocity"));
        }
    }
    out
}

/// The names of the parameters a material sets beyond its surface type.
fn set_params(p: &Params) -> Vec<&'static str> {
    let named = [
        ("kd", p.kd.is_some()),
        ("ks", p.ks.is_some()),
        ("shininess", p.shininess.is_some()),
        ("roughness", p.roughness.is_some()),
        ("distribution", p.distribution.is_some()),
        ("ior", p.ior.is_some()),
        ("f0", p.f0.is_some()),
        ("absorption", p.absorption.is_some()),
        ("emission", p.emission.is_some()),
        ("eta", p.eta.is_some()),
        ("k", p.k.is_some()),
    ];
    let listed: Vec<&str> = named.iter().filter(|(_, set)| *set).map(|(k, _)| *k).collect();
    if listed.is_empty() && *p != Params::default() {
        // A parameter added after this list was written.
        return vec!["parameters"];
    }
    listed
}

/// `l` as a `.rta` file holds it (when [`rta_losses`] is empty): the objects grouped
/// by kind, cylinders first, then ellipsoids, then spheres, as the format stores them.
fn as_rta(l: &Loaded) -> Loaded {
    let mut scene = l.scene.clone();
    let rank = |p: &Primitive| match p {
        Primitive::Cylinder(_) => 0,
        Primitive::Ellipsoid(_) => 1,
        _ => 2,
    };
    scene.objects.sort_by_key(|o| rank(&o.shape));
    let n = scene.objects.len();
    Loaded { scene, object_models: vec![None; n], ..Loaded::default() }
}

/// Where `b` differs from `a`, one phrase per part (the file references aside: they
/// are rebased, so they are compared through what they load).
fn differences(a: &Loaded, b: &Loaded) -> Vec<String> {
    let (sa, sb) = (&a.scene, &b.scene);
    let mut out = Vec::new();
    let mut part = |what: String, same: bool| {
        if !same {
            out.push(what);
        }
    };
    part("the camera".into(), sa.camera == sb.camera);
    part("the ambient light".into(), sa.ambient == sb.ambient);
    part("the sky".into(), sa.sky == sb.sky && sa.environment == sb.environment);
    part("the floor".into(), sa.floor == sb.floor);
    part("the [render] settings".into(), a.settings == b.settings);
    part("the lens".into(), a.lens == b.lens);
    part(
        format!("the number of objects ({} → {})", sa.objects.len(), sb.objects.len()),
        sa.objects.len() == sb.objects.len(),
    );
    part(
        format!("the number of lights ({} → {})", sa.lamps.len(), sb.lamps.len()),
        sa.lamps.len() == sb.lamps.len(),
    );
    part(
        format!("the number of area and spot lights ({} → {})", sa.lights.len(), sb.lights.len()),
        sa.lights.len() == sb.lights.len(),
    );
    for (n, (x, y)) in sa.objects.iter().zip(&sb.objects).enumerate() {
        let same_mesh = match (&x.shape, &y.shape) {
            (Primitive::Mesh(i), Primitive::Mesh(j)) => {
                sa.meshes.get(*i as usize) == sb.meshes.get(*j as usize)
            }
            _ => true,
        };
        part(format!("object {n} ({})", x.shape.kind()), x == y && same_mesh);
        part(format!("object {n}'s model"), a.object_models.get(n) == b.object_models.get(n));
    }
    for (n, (x, y)) in sa.lamps.iter().zip(&sb.lamps).enumerate() {
        part(format!("light {n}"), x == y);
    }
    for (n, (x, y)) in sa.lights.iter().zip(&sb.lights).enumerate() {
        part(format!("area or spot light {n}"), x == y);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scene_differs_from_itself_in_nothing() {
        let l = scene::load_full(None, &scene::Limits::default()).map_err(|e| e.to_string());
        let l = l.unwrap_or_default();
        assert!(differences(&l, &l).is_empty());
        let mut m = l.clone();
        m.scene.lamps.pop();
        assert_eq!(differences(&l, &m), ["the number of lights (2 → 1)"]);
    }
}
