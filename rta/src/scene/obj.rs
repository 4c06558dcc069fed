//! Wavefront OBJ meshes with MTL materials (read by `tobj`).
//!
//! Faces are triangulated (fans), and positions and normals are indexed together.
//! Each OBJ object (`o`/`g`) and each material within it becomes one [`Part`].
//!
//! MTL → [`Material`]:
//!
//! | MTL | material |
//! |---|---|
//! | `Kd` | colour `C` (default 0.8 grey), and `kd = max(Kd)` |
//! | `Ks`, `Ns` | `ks = max(Ks)`, shininess `Ns`; a surface with `ks > 0` shows highlights (thesis type 2) |
//! | `Ni` | refractive index `η` |
//! | `d` < 1 (or `Tr` > 0) | transparent (thesis type 4) with index `Ni` (1.5 if absent) |
//! | `illum` 3 and `Ks` = 1 1 1 | mirror (thesis type 1) |
//! | `Ke` | emission |
//!
//! MTL libraries are read by [`super::mtl`] (confined like every referenced file; a
//! missing one is a warning and its faces get the default material).
//!
//! tobj reports errors without positions; on an error this loader scans the text
//! itself for the first line that causes it, so that messages read
//! `path:line:col: expected …, found "…"` like the `.rta` parser's.

use super::files::{Files, Lines, Scan};
use super::import::{Imported, Part};
use crate::error::quote;
use crate::Error;
use glam::DVec3;
use rta1::scene::material::{Material, Params, Surface};
use std::cell::RefCell;
use std::path::Path;

/// The `.obj` entry of [`super::FORMATS`].
pub const FORMAT: super::Format =
    super::Format { extensions: &["obj"], reader: super::Reader::Mesh(read), scan: Some(counts) };

/// The check while reading: a face line's vertices are counted as they arrive, so a
/// file whose triangles would pass `--max-objects` (over the whole scene) is refused at
/// the first face that crosses it, before it is all read; lines are capped at
/// [`super::files::MAX_LINE_BYTES`].
fn counts(name: &str, files: &Files) -> Box<dyn Scan> {
    let (spent, max) = (files.objects(), files.limits().max_objects);
    let mut triangles = 0u64;
    let mut face = false;
    Box::new(Lines::new(name, move |_, k, word| {
        if k == 0 {
            face = word == b"f";
        } else if face && k >= 3 {
            triangles += 1;
            if spent + triangles > max {
                return Err(format!(
                    "this face brings the scene over the limit of {max} objects and triangles (raise it with --max-objects)"
                ));
            }
        }
        Ok(())
    }))
}

fn read(input: &super::Input<'_>) -> Result<Imported, Error> {
    let files = input.files;
    let imported = parse_with(input.name, input.bytes, &|lib: &Path| {
        library(input.name, input.bytes, input.dir, files, lib)
    })?;
    let triangles: u64 = imported.parts.iter().map(|p| p.triangles.len() as u64).sum();
    files.charge_objects(input.name, triangles)?;
    Ok(imported)
}

/// The material library `lib` named by the OBJ file `name`: confined to the scene's
/// directories and read by [`super::mtl`]. A missing library is a warning, and its
/// faces get the default material (what Blender and tobj users expect).
fn library(
    name: &str,
    obj: &[u8],
    dir: Option<&Path>,
    files: &Files,
    lib: &Path,
) -> Result<Option<super::mtl::Library>, Error> {
    let reference = lib.to_string_lossy();
    let at = mtllib_location(name, obj, &reference);
    let Some(dir) = dir else {
        files.warn(format!(
            "{at}: the MTL library {} is not read (no directory for the scene); its faces get the default material",
            quote(&reference)
        ));
        return Ok(None);
    };
    if !dir.join(lib).exists() {
        files.warn(format!(
            "{at}: the MTL library {} is missing; its faces get the default material",
            quote(&reference)
        ));
        return Ok(None);
    }
    let path = files.resolve(&at, "MTL library", dir, &reference)?;
    let mtl_name = path.display().to_string();
    let bytes = files.read_checked(&mtl_name, &path, None)?;
    super::mtl::parse(&mtl_name, &bytes).map(Some)
}

/// `name:line:1` of the `mtllib` statement naming `lib`, or just `name`.
fn mtllib_location(name: &str, obj: &[u8], lib: &str) -> String {
    let text = String::from_utf8_lossy(obj);
    text.lines()
        .position(|l| {
            let l = l.trim_start();
            l.starts_with("mtllib") && l.contains(lib)
        })
        .map_or_else(|| name.to_owned(), |n| format!("{name}:{}:1", n + 1))
}

/// Reads the OBJ file at `path`, with its MTL files from the same directory (the
/// default limits; the directory is the only one it may read).
pub fn load(path: &Path) -> Result<Imported, Error> {
    let dir = path.parent().unwrap_or(Path::new(".")).to_path_buf();
    let files = Files::new(&super::Options { base: Some(dir), ..super::Options::default() })?;
    super::read_mesh(&files, &path.display().to_string(), Path::new(""), &path.to_string_lossy())
}

/// Parses OBJ text; `mtl` loads a material library by its name in the file. Never
/// panics, whatever the bytes.
pub fn parse(
    name: &str,
    bytes: &[u8],
    mtl: impl Fn(&Path) -> tobj::MTLLoadResult,
) -> Result<Imported, Error> {
    parse_with(name, bytes, &|lib: &Path| Ok(mtl(lib).ok()))
}

/// Parses OBJ text whose every `mtllib` is the MTL text `mtl` (named `mtl_name`), under
/// `files`' limits: the two-file fuzzing entry point. Never panics.
pub fn parse_with_mtl(
    name: &str,
    bytes: &[u8],
    mtl_name: &str,
    mtl: &[u8],
    files: &Files,
) -> Result<Imported, Error> {
    counts(name, files).feed(bytes)?;
    let imported = parse_with(name, bytes, &|_| super::mtl::parse(mtl_name, mtl).map(Some))?;
    let triangles: u64 = imported.parts.iter().map(|p| p.triangles.len() as u64).sum();
    files.charge_objects(name, triangles)?;
    Ok(imported)
}

/// The OBJ reader: tobj triangulates and indexes; `library` gives each material
/// library (`None`: missing, default material). Non-finite vertices are refused.
fn parse_with(
    name: &str,
    bytes: &[u8],
    library: &dyn Fn(&Path) -> Result<Option<super::mtl::Library>, Error>,
) -> Result<Imported, Error> {
    let options =
        tobj::LoadOptions { triangulate: true, single_index: true, ..tobj::LoadOptions::default() };
    // tobj's loader callback can only say "failed"; the message waits here.
    let failure: RefCell<Option<Error>> = RefCell::new(None);
    let loaded = tobj::load_obj_buf(&mut &bytes[..], &options, |lib| match library(lib) {
        Ok(Some(l)) => Ok(l),
        Ok(None) => Ok((Vec::new(), Default::default())),
        Err(e) => {
            failure.borrow_mut().get_or_insert(e);
            Err(tobj::LoadError::MaterialParseError)
        }
    });
    if let Some(e) = failure.into_inner() {
        return Err(e);
    }
    let (models, materials) = match loaded {
        Ok(r) => r,
        Err(e) => return Err(Error::Input(locate(name, bytes, e))),
    };
    // tobj reports "no materials" as an error; every real failure was caught above.
    let materials = materials.unwrap_or_default();
    let mut parts = Vec::new();
    for m in models {
        let mesh = &m.mesh;
        let positions: Vec<DVec3> =
            mesh.positions.chunks_exact(3).map(|c| DVec3::new(c[0], c[1], c[2])).collect();
        let normals: Vec<DVec3> =
            mesh.normals.chunks_exact(3).map(|c| DVec3::new(c[0], c[1], c[2])).collect();
        if let Some(bad) = positions.iter().position(|p| !p.is_finite()) {
            return Err(Error::Input(format!(
                "{name}: object {}: vertex {} is not finite",
                quote(&m.name),
                bad + 1
            )));
        }
        let triangles: Vec<[u32; 3]> =
            mesh.indices.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        let material =
            mesh.material_id.and_then(|i| materials.get(i)).map_or_else(default_material, convert);
        let normals = (normals.len() == positions.len()).then_some(normals);
        parts.push(Part { name: m.name.clone(), positions, triangles, normals, material });
    }
    Ok(Imported { parts, ..Imported::default() })
}

/// A material-library loader that finds none (for OBJ text read without files).
pub fn no_materials(_: &Path) -> tobj::MTLLoadResult {
    Err(tobj::LoadError::OpenFileFailed)
}

/// The material of faces without one: diffuse grey 0.8.
pub fn default_material() -> Material {
    Material { colour: DVec3::splat(0.8), surface: Surface::Diffuse, ..Material::default() }
}

fn convert(m: &tobj::Material) -> Material {
    let v = |c: [f64; 3]| DVec3::new(c[0], c[1], c[2]).clamp(DVec3::ZERO, DVec3::ONE);
    let kd = m.diffuse.map_or(DVec3::splat(0.8), v);
    let ks = m.specular.map(v).unwrap_or(DVec3::ZERO);
    let ni = m.optical_density.filter(|n| *n > 0.0 && n.is_finite());
    let tr = m.unknown_param.get("Tr").and_then(|s| s.trim().parse::<f64>().ok());
    let transparent = m.dissolve.is_some_and(|d| d < 1.0) || tr.is_some_and(|t| t > 0.0);
    let surface = if transparent {
        Surface::Transparent { ior: ni.unwrap_or(1.5) }
    } else if m.illumination_model == Some(3) && ks.min_element() >= 1.0 {
        Surface::Mirror
    } else if ks.max_element() > 0.0 {
        Surface::Highlight
    } else {
        Surface::Diffuse
    };
    let emission = m
        .unknown_param
        .get("Ke")
        .and_then(|s| parse3(s))
        .or(m.emissive.map(|c| DVec3::new(c[0], c[1], c[2])));
    let params = Params {
        kd: Some(kd.max_element()),
        ks: Some(ks.max_element()),
        shininess: m.shininess.filter(|n| n.is_finite()),
        ior: ni,
        emission,
        ..Params::default()
    };
    Material { colour: kd, surface, params, ..Material::default() }
}

fn parse3(s: &str) -> Option<DVec3> {
    let v: Vec<f64> = s.split_whitespace().filter_map(|t| t.parse().ok()).collect();
    (v.len() == 3).then(|| DVec3::new(v[0], v[1], v[2]))
}

/// The message for a tobj error: the first line of the text that causes it, found by
/// checking each statement the way tobj reads it.
fn locate(name: &str, bytes: &[u8], e: tobj::LoadError) -> String {
    let text = String::from_utf8_lossy(bytes);
    let (mut nv, mut nt, mut nn) = (0i64, 0i64, 0i64);
    for (ln, line) in text.lines().enumerate() {
        let trimmed = line.trim_start();
        let indent = line.len() - trimmed.len();
        let mut words = trimmed.split_whitespace();
        let Some(kw) = words.next() else { continue };
        let col_of = |w: &str| indent + (w.as_ptr() as usize - trimmed.as_ptr() as usize) + 1;
        let at = |w: &str, expected: &str| {
            format!("{name}:{}:{}: expected {expected}, found {}", ln + 1, col_of(w), quote(w))
        };
        let numbers = |min: usize, max: usize, what: &str| -> Option<String> {
            let args: Vec<&str> = trimmed.split_whitespace().skip(1).collect();
            for w in &args {
                if w.parse::<f64>().is_err() {
                    return Some(at(w, what));
                }
            }
            if args.len() < min || args.len() > max {
                return Some(format!(
                    "{name}:{}:{}: expected {min} to {max} numbers after \"{kw}\", found {}",
                    ln + 1,
                    indent + 1,
                    args.len()
                ));
            }
            None
        };
        let found = match kw {
            "v" => {
                nv += 1;
                numbers(3, 7, "a vertex coordinate (a number)")
            }
            "vt" => {
                nt += 1;
                numbers(1, 3, "a texture coordinate (a number)")
            }
            "vn" => {
                nn += 1;
                numbers(3, 3, "a normal component (a number)")
            }
            "f" => {
                let mut msg = None;
                let verts: Vec<&str> = words.collect();
                if verts.len() < 3 {
                    msg = Some(format!(
                        "{name}:{}:{}: expected at least 3 vertices after \"f\", found {}",
                        ln + 1,
                        indent + 1,
                        verts.len()
                    ));
                }
                for w in verts {
                    for (k, (part, count)) in w.split('/').zip([nv, nt, nn]).enumerate() {
                        if part.is_empty() && k > 0 {
                            continue;
                        }
                        let ok = part
                            .parse::<i64>()
                            .ok()
                            .filter(|&i| i != 0 && i.unsigned_abs() <= count.unsigned_abs());
                        if ok.is_none() && msg.is_none() {
                            let what = ["vertex", "texture coordinate", "normal"][k];
                            msg = Some(at(w, &format!("a face vertex whose {what} index is a defined {what} (1 to {count}, or −1 to −{count})")));
                        }
                    }
                }
                msg
            }
            _ => None,
        };
        if let Some(m) = found {
            return m;
        }
    }
    format!("{name}: cannot read OBJ: {e}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn no_mtl(_: &Path) -> tobj::MTLLoadResult {
        Err(tobj::LoadError::OpenFileFailed)
    }

    #[test]
    fn a_bad_coordinate_is_reported_at_its_line_and_column() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 x 0\nf 1 2 3\n";
        let e = parse("m.obj", text.as_bytes(), no_mtl)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert_eq!(e, "m.obj:3:5: expected a vertex coordinate (a number), found \"x\"");
    }

    #[test]
    fn a_face_index_out_of_range_is_reported() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n  f 1 2 4\n";
        let e = parse("m.obj", text.as_bytes(), no_mtl)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert_eq!(e, "m.obj:4:9: expected a face vertex whose vertex index is a defined vertex (1 to 3, or −1 to −3), found \"4\"");
    }

    #[test]
    fn a_quad_becomes_two_triangles() {
        let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
        let m = parse("m.obj", text.as_bytes(), no_mtl).unwrap_or_default();
        assert_eq!(m.parts.len(), 1);
        assert_eq!(m.parts[0].triangles.len(), 2);
    }
}
