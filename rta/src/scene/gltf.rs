//! glTF 2.0 scenes (`.gltf` text with embedded or external buffers, `.glb` binary),
//! read with the `gltf` crate.
//!
//! - **Nodes**: the default scene (or the first) is walked from its roots, each node's
//!   matrix or TRS composed with its parent's; meshes are placed in world space
//!   (normals by the inverse transpose, winding kept outward under mirroring).
//! - **Meshes**: indexed and non-indexed primitives; modes TRIANGLES, TRIANGLE_STRIP
//!   and TRIANGLE_FAN (points and lines have no area and are left out). Sparse
//!   accessors are applied. Skins and animations are ignored: the mesh is shown in its
//!   bind pose.
//! - **Materials** (metallic-roughness): colour = `baseColorFactor`; `F0 = mix(0.04,
//!   base, metallic)`; roughness `m = roughness²`; `η` from `KHR_materials_ior` (1.5);
//!   emission = `emissiveFactor × emissive_strength`; absorption from
//!   `KHR_materials_volume` (`−ln(attenuationColor)/attenuationDistance`). The thesis
//!   surface type: transparent when `alphaMode` is BLEND with alpha < 1 or
//!   `KHR_materials_transmission` > 0; mixed (`ks = metallic·(1 − roughness)`) for a
//!   metal; highlights for a smooth dielectric (roughness < 0.5); else diffuse.
//!   Textures are not read (colour factors only).
//! - **Cameras**: perspective cameras become [`FileCamera`]s (looking along the node's
//!   −z, `yfov`); orthographic ones are left out.
//! - **Lights** (`KHR_lights_punctual`): point and spot lights become lamps of
//!   intensity `colour × intensity` (candela; lamps fall off as 1/d², as glTF's do);
//!   a spot's cone is ignored. A directional light becomes a lamp 10⁴ scene-sizes
//!   away along its reverse direction, with intensity scaled by the squared distance
//!   so that the scene receives `colour × intensity` (lux).
//!
//! Errors name the file and the element: `model.gltf: meshes[0].primitives[1]: …`;
//! JSON syntax errors give `path:line:col`.

use super::import::{FileCamera, Imported, Part};
use crate::Error;
use glam::{DMat4, DVec3};
use gltf::mesh::Mode;
use rta1::scene::material::{Material, Params, Surface};
use rta1::scene::Lamp;
use std::path::Path;

/// Most node instances a scene may expand to (a node shared by several parents is
/// counted once per path; this bounds a file whose sharing would multiply them).
pub const MAX_NODE_VISITS: usize = 1_000_000;

/// Reads the glTF or GLB file at `path`; external buffers are read relative to it.
pub fn load(path: &Path) -> Result<Imported, Error> {
    load_limited(path, super::MAX_OBJECTS)
}

/// [`load`], refusing more than `max_objects` triangles and lamps (`--max-objects`).
pub fn load_limited(path: &Path, max_objects: u64) -> Result<Imported, Error> {
    let name = path.display().to_string();
    let bytes =
        std::fs::read(path).map_err(|e| Error::Input(format!("{name}: cannot read glTF: {e}")))?;
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    parse_limited(&name, &bytes, Some(&dir), max_objects)
}

/// Parses glTF or GLB bytes. `dir` is where external buffer files are looked up
/// (`None`: only embedded buffers). Never panics, whatever the bytes (the fuzzing entry
/// point, with `dir = None`).
pub fn parse(name: &str, bytes: &[u8], dir: Option<&Path>) -> Result<Imported, Error> {
    parse_limited(name, bytes, dir, super::MAX_OBJECTS)
}

/// [`parse`], refusing scenes of more than `max_objects` triangles and lamps
/// (`--max-objects`), counted over every node instance. Each primitive's count is
/// checked from its accessor before the primitive is read, so a small file whose nodes
/// share a mesh many times over fails before it fills the memory.
pub fn parse_limited(
    name: &str,
    bytes: &[u8],
    dir: Option<&Path>,
    max_objects: u64,
) -> Result<Imported, Error> {
    // gltf-json's validation indexes the POSITION accessor unchecked (it panics on a
    // bad index, found by fuzzing), so that index is checked first, unvalidated.
    let raw = gltf::Gltf::from_slice_without_validation(bytes)
        .map_err(|e| Error::Input(describe(name, e)))?;
    check_position_indices(name, raw.document.as_json())?;
    let gltf = gltf::Gltf::from_slice(bytes).map_err(|e| Error::Input(describe(name, e)))?;
    let buffers = load_buffers(name, &gltf, dir)?;
    let mut out = Imported::default();
    let scene = gltf.default_scene().or_else(|| gltf.scenes().next());
    let Some(scene) = scene else { return Ok(out) };
    let mut stack: Vec<(gltf::Node<'_>, DMat4, usize)> =
        scene.nodes().map(|n| (n, DMat4::IDENTITY, 0)).collect();
    let mut visited = 0usize;
    let mut objects = 0u64;
    let over = |at: &str, n: u64| {
        Error::Input(format!("{name}: {at}: the scene would have {n} triangles and lamps or more, over the limit of {max_objects} objects (raise it with --max-objects)"))
    };
    while let Some((node, parent, depth)) = stack.pop() {
        visited += 1;
        if visited > MAX_NODE_VISITS {
            return Err(Error::Input(format!("{name}: nodes[{}]: expected at most {MAX_NODE_VISITS} node instances (do nodes share children many times over?)", node.index())));
        }
        if depth > 256 {
            return Err(Error::Input(format!(
                "{name}: nodes[{}]: expected a node hierarchy at most 256 deep (is it cyclic?)",
                node.index()
            )));
        }
        let local = DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(f64::from)));
        let world = parent * local;
        if !world.is_finite() {
            return Err(Error::Input(format!(
                "{name}: nodes[{}]: expected a finite transform",
                node.index()
            )));
        }
        if let Some(mesh) = node.mesh() {
            for (k, prim) in mesh.primitives().enumerate() {
                let at = format!("meshes[{}].primitives[{k}]", mesh.index());
                objects = objects.saturating_add(triangle_bound(&prim));
                if objects > max_objects {
                    return Err(over(&at, objects));
                }
                if let Some(part) = primitive(name, &at, &prim, &buffers)? {
                    let mut one = Imported { parts: vec![part], ..Imported::default() };
                    one.transform(&world);
                    out.parts.extend(one.parts);
                }
            }
        }
        if let Some(cam) = node.camera() {
            if let gltf::camera::Projection::Perspective(p) = cam.projection() {
                let eye = world.transform_point3(DVec3::ZERO);
                let dir = world.transform_vector3(-DVec3::Z);
                out.cameras.push(FileCamera { eye, dir, yfov: f64::from(p.yfov()) });
            }
        }
        if let Some(light) = node.light() {
            let c = light.color();
            let colour =
                DVec3::new(c[0].into(), c[1].into(), c[2].into()) * f64::from(light.intensity());
            let pos = world.transform_point3(DVec3::ZERO);
            let lamp = match light.kind() {
                gltf::khr_lights_punctual::Kind::Directional => {
                    let d = world.transform_vector3(-DVec3::Z).normalize_or(-DVec3::Z);
                    let far = 1e4 * scene_size(&gltf, &buffers).max(1.0);
                    Lamp { position: pos - far * d, colour: colour * far * far, ..Lamp::default() }
                }
                _ => Lamp { position: pos, colour, ..Lamp::default() },
            };
            if lamp.colour.is_finite() && lamp.colour.min_element() >= 0.0 {
                objects += 1;
                if objects > max_objects {
                    return Err(over(
                        &format!("nodes[{}].extensions.KHR_lights_punctual", node.index()),
                        objects,
                    ));
                }
                out.lamps.push(lamp);
            }
        }
        for child in node.children() {
            stack.push((child, world, depth + 1));
        }
    }
    Ok(out)
}

/// Every primitive's POSITION accessor exists (before gltf-json's validation, which
/// would index it unchecked).
fn check_position_indices(name: &str, root: &gltf::json::Root) -> Result<(), Error> {
    let positions = gltf::json::validation::Checked::Valid(gltf::json::mesh::Semantic::Positions);
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (k, prim) in mesh.primitives.iter().enumerate() {
            if let Some(i) = prim.attributes.get(&positions) {
                if i.value() >= root.accessors.len() {
                    return Err(Error::Input(format!(
                        "{name}: meshes[{m}].primitives[{k}].attributes.POSITION: expected an accessor index below {}, found {}",
                        root.accessors.len(),
                        i.value()
                    )));
                }
            }
        }
    }
    Ok(())
}

/// How many triangles `prim` gives at most, from its accessors' counts (nothing read).
fn triangle_bound(prim: &gltf::Primitive<'_>) -> u64 {
    let n = match prim.indices() {
        Some(a) => a.count(),
        None => prim.get(&gltf::Semantic::Positions).map_or(0, |a| a.count()),
    } as u64;
    match prim.mode() {
        Mode::Triangles => n / 3,
        Mode::TriangleStrip | Mode::TriangleFan => n.saturating_sub(2),
        _ => 0,
    }
}

/// A rough size of the model (largest accessor extent of POSITION min/max), for placing
/// directional lights far away.
fn scene_size(gltf: &gltf::Gltf, _buffers: &[Vec<u8>]) -> f64 {
    let mut size: f64 = 0.0;
    for m in gltf.meshes() {
        for p in m.primitives() {
            let b = p.bounding_box();
            for k in 0..3 {
                size = size.max(f64::from(b.max[k] - b.min[k]).abs());
            }
        }
    }
    size
}

fn describe(name: &str, e: gltf::Error) -> String {
    match e {
        gltf::Error::Deserialize(j) => {
            format!("{name}:{}:{}: expected valid glTF JSON: {j}", j.line(), j.column())
        }
        gltf::Error::Validation(list) => {
            let (path, err) = match list.first() {
                Some((p, e)) => (p.to_string(), e.to_string()),
                None => (String::new(), String::from("invalid")),
            };
            format!(
                "{name}: {path}: {err}{}",
                if list.len() > 1 {
                    format!(" (and {} more)", list.len() - 1)
                } else {
                    String::new()
                }
            )
        }
        other => format!("{name}: cannot read glTF: {other}"),
    }
}

fn load_buffers(name: &str, gltf: &gltf::Gltf, dir: Option<&Path>) -> Result<Vec<Vec<u8>>, Error> {
    let mut out = Vec::new();
    for b in gltf.buffers() {
        let at = format!("{name}: buffers[{}]", b.index());
        let data = match b.source() {
            gltf::buffer::Source::Bin => gltf.blob.clone().ok_or_else(|| {
                Error::Input(format!("{at}: expected the GLB binary chunk, found none"))
            })?,
            gltf::buffer::Source::Uri(uri) => {
                if let Some(rest) = uri.strip_prefix("data:") {
                    let Some((_, b64)) = rest.split_once(";base64,") else {
                        return Err(Error::Input(format!("{at}.uri: expected a base64 data URI")));
                    };
                    base64(b64).ok_or_else(|| {
                        Error::Input(format!("{at}.uri: expected valid base64 data"))
                    })?
                } else {
                    let Some(dir) = dir else {
                        return Err(Error::Input(format!(
                            "{at}.uri: external file \"{uri}\" cannot be read here"
                        )));
                    };
                    if uri.contains("://") || uri.starts_with('/') {
                        return Err(Error::Input(format!(
                            "{at}.uri: expected a relative file name, found \"{uri}\""
                        )));
                    }
                    let p = dir.join(percent_decode(uri));
                    std::fs::read(&p).map_err(|e| {
                        Error::Input(format!("{at}.uri: cannot read \"{}\": {e}", p.display()))
                    })?
                }
            }
        };
        if data.len() < b.length() {
            return Err(Error::Input(format!(
                "{at}: expected {} bytes, found {}",
                b.length(),
                data.len()
            )));
        }
        out.push(data);
    }
    Ok(out)
}

fn primitive(
    name: &str,
    at: &str,
    prim: &gltf::Primitive<'_>,
    buffers: &[Vec<u8>],
) -> Result<Option<Part>, Error> {
    let err = |what: &str| Error::Input(format!("{name}: {at}: {what}"));
    let reader = prim.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
    // gltf's readers take POSITION and NORMAL as three f32s and assert on a smaller
    // element, e.g. from a byteStride below the element's size (found by fuzzing), so
    // types and strides are checked first.
    let accessors =
        [prim.get(&gltf::Semantic::Positions), prim.get(&gltf::Semantic::Normals), prim.indices()];
    for a in accessors.iter().flatten() {
        if let Some(stride) = a.view().and_then(|v| v.stride()) {
            if stride < a.size() {
                return Err(err(&format!("accessors[{}]: expected a byteStride of at least {} bytes (its element), found {stride}", a.index(), a.size())));
            }
        }
    }
    for (semantic, what) in
        [(gltf::Semantic::Positions, "POSITION"), (gltf::Semantic::Normals, "NORMAL")]
    {
        if let Some(a) = prim.get(&semantic) {
            if a.data_type() != gltf::accessor::DataType::F32
                || a.dimensions() != gltf::accessor::Dimensions::Vec3
            {
                return Err(err(&format!(
                    "attributes.{what}: expected VEC3 of floats, found {:?} of {:?}",
                    a.dimensions(),
                    a.data_type()
                )));
            }
        }
    }
    let positions: Vec<DVec3> = match reader.read_positions() {
        Some(it) => it.map(|p| DVec3::new(p[0].into(), p[1].into(), p[2].into())).collect(),
        None => return Err(err("expected a POSITION attribute")),
    };
    if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
        return Err(err(&format!("attributes.POSITION[{i}]: expected finite numbers")));
    }
    let normals: Option<Vec<DVec3>> = reader
        .read_normals()
        .map(|it| it.map(|n| DVec3::new(n[0].into(), n[1].into(), n[2].into())).collect());
    // gltf's reader reaches `unreachable!()` on indices of another component type
    // (found by fuzzing), so the type is checked first.
    if let Some(a) = prim.indices() {
        use gltf::accessor::DataType;
        if !matches!(a.data_type(), DataType::U8 | DataType::U16 | DataType::U32)
            || a.dimensions() != gltf::accessor::Dimensions::Scalar
        {
            return Err(err(&format!(
                "indices: expected unsigned bytes, shorts or ints, found {:?}",
                a.data_type()
            )));
        }
    }
    let indices: Vec<u32> = match reader.read_indices() {
        Some(i) => i.into_u32().collect(),
        None => (0..positions.len() as u32).collect(),
    };
    if let Some(&i) = indices.iter().find(|&&i| i as usize >= positions.len()) {
        return Err(err(&format!(
            "indices: expected vertex indices below {}, found {i}",
            positions.len()
        )));
    }
    let triangles: Vec<[u32; 3]> = match prim.mode() {
        Mode::Triangles => indices.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
        Mode::TriangleStrip => (2..indices.len())
            .map(|k| {
                if k % 2 == 0 {
                    [indices[k - 2], indices[k - 1], indices[k]]
                } else {
                    [indices[k - 1], indices[k - 2], indices[k]]
                }
            })
            .collect(),
        Mode::TriangleFan => {
            (2..indices.len()).map(|k| [indices[0], indices[k - 1], indices[k]]).collect()
        }
        _ => return Ok(None),
    };
    let normals = normals.filter(|n| n.len() == positions.len());
    Ok(Some(Part {
        name: at.to_string(),
        positions,
        triangles,
        normals,
        material: material(&prim.material()),
    }))
}

/// The thesis material for a glTF material (see the module docs).
pub fn material(m: &gltf::Material<'_>) -> Material {
    let pbr = m.pbr_metallic_roughness();
    let [r, g, b, a] = pbr.base_color_factor().map(f64::from);
    let base = DVec3::new(r, g, b).clamp(DVec3::ZERO, DVec3::ONE);
    let metallic = f64::from(pbr.metallic_factor()).clamp(0.0, 1.0);
    let rough = f64::from(pbr.roughness_factor()).clamp(0.0, 1.0);
    let ior = m.ior().map(f64::from).filter(|n| *n >= 1.0 && n.is_finite()).unwrap_or(1.5);
    let transmission = m.transmission().map_or(0.0, |t| f64::from(t.transmission_factor()));
    let blend = m.alpha_mode() == gltf::material::AlphaMode::Blend && a < 1.0;
    let surface = if blend || transmission > 0.0 {
        Surface::Transparent { ior }
    } else if metallic > 0.0 {
        let ks = metallic * (1.0 - rough);
        Surface::Mixed { ks, kd: 1.0 - ks }
    } else if rough < 0.5 {
        Surface::Highlight
    } else {
        Surface::Diffuse
    };
    let f0 = DVec3::splat(0.04).lerp(base, metallic);
    let e = m.emissive_factor().map(f64::from);
    let strength = m.emissive_strength().map_or(1.0, f64::from);
    let emission = DVec3::new(e[0], e[1], e[2]) * strength;
    let absorption = m.volume().and_then(|v| {
        let d = f64::from(v.attenuation_distance());
        let c = v.attenuation_color().map(f64::from);
        (d > 0.0 && d.is_finite())
            .then(|| {
                DVec3::new(c[0], c[1], c[2])
                    .max(DVec3::splat(1e-9))
                    .min(DVec3::ONE)
                    .to_array()
                    .map(|x| -x.ln() / d)
            })
            .map(DVec3::from_array)
    });
    let params = Params {
        kd: Some(1.0 - metallic),
        ks: Some(metallic * (1.0 - rough)),
        roughness: Some(rough * rough),
        ior: Some(ior),
        f0: Some(f0),
        absorption,
        emission: (emission != DVec3::ZERO).then_some(emission),
        ..Params::default()
    };
    Material {
        colour: if m.index().is_none() { DVec3::splat(0.8) } else { base },
        surface,
        params,
        ..Material::default()
    }
}

/// Decodes standard base64 (with or without padding); `None` on a bad character.
fn base64(s: &str) -> Option<Vec<u8>> {
    let mut out = Vec::with_capacity(s.len() * 3 / 4);
    let mut acc = 0u32;
    let mut bits = 0;
    for c in s.bytes() {
        let v = match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            b'=' => break,
            b' ' | b'\n' | b'\r' | b'\t' => continue,
            _ => return None,
        };
        acc = (acc << 6) | u32::from(v);
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    Some(out)
}

fn percent_decode(s: &str) -> String {
    let hex = |c: u8| (c as char).to_digit(16);
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' && i + 2 < b.len() {
            if let (Some(h), Some(l)) = (hex(b[i + 1]), hex(b[i + 2])) {
                out.push((h * 16 + l) as u8);
                i += 3;
                continue;
            }
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_decodes_the_rfc_examples() {
        assert_eq!(base64("Zm9vYmFy").unwrap_or_default(), b"foobar");
        assert_eq!(base64("Zm9vYg==").unwrap_or_default(), b"foob");
        assert_eq!(base64("Zm8"), Some(b"fo".to_vec()));
        assert_eq!(base64("Zm9v!"), None);
    }
}
