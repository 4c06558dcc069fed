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
//! - **Cameras**: perspective and orthographic cameras become [`FileCamera`]s looking
//!   along the node's −z: `yfov`, or a view `2·ymag` tall whose rays start on the near
//!   plane (`znear` along the view). rta's pixels are square, so the image's width
//!   follows `--width`/`--height` and `xmag` (like `aspectRatio`) is not read; nor is
//!   `zfar` (rta does not clip far away).
//! - **Lights** (`KHR_lights_punctual`): point lights become lamps of intensity
//!   `colour × intensity` (candela; lamps fall off as 1/d², as glTF's do); spot lights
//!   become spot lights ([`rta1::scene::lights::Spot`]) of that intensity along the node's −z,
//!   with the file's inner and outer cone angles (between them rta's falloff is a
//!   smoothstep in the cosine, glTF's suggested one a squared ramp in it). A directional light becomes a lamp 10⁴ scene-sizes
//!   away along its reverse direction, with intensity scaled by the squared distance
//!   so that the scene receives `colour × intensity` (lux).
//!
//! Errors name the file and the element: `model.gltf: meshes[0].primitives[1]: …`;
//! JSON syntax errors give `path:line:col`.

use super::files::{percent_decode, Files};
use super::import::{FileCamera, FileLens, Imported, Part};
use crate::error::{clean, quote};
use crate::Error;
use glam::{DMat4, DVec3};
use gltf::mesh::Mode;
use rta1::scene::material::{Material, Params, Surface};
use rta1::scene::Lamp;
use std::path::Path;

/// Most node instances a scene may expand to (a node shared by several parents is
/// counted once per path; this bounds a file whose sharing would multiply them).
pub const MAX_NODE_VISITS: usize = 1_000_000;

/// The `.gltf`/`.glb` entry of [`super::FORMATS`].
pub const FORMAT: super::Format =
    super::Format { extensions: &["gltf", "glb"], reader: super::Reader::Mesh(read), scan: None };

fn read(input: &super::Input<'_>) -> Result<Imported, Error> {
    let files = input.files;
    let dir = input.dir.filter(|_| files.base().is_some());
    parse_in(input.name, input.bytes, dir, files)
}

/// Reads the glTF or GLB file at `path`; external buffers are read relative to it,
/// from its directory only, under the default limits.
pub fn load(path: &Path) -> Result<Imported, Error> {
    let dir = path.parent().unwrap_or(Path::new(".")).to_path_buf();
    let files = Files::new(&super::Options { base: Some(dir), ..super::Options::default() })?;
    super::read_mesh(&files, &path.display().to_string(), Path::new(""), &path.to_string_lossy())
}

/// Parses glTF or GLB bytes. `dir` is where external buffer files are looked up (and
/// the only directory they may come from; `None`: only embedded buffers). Never
/// panics, whatever the bytes.
pub fn parse(name: &str, bytes: &[u8], dir: Option<&Path>) -> Result<Imported, Error> {
    let files = Files::new(&super::Options {
        base: dir.map(Path::to_path_buf),
        ..super::Options::default()
    })?;
    parse_in(name, bytes, dir, &files)
}

/// The glTF reader. Triangles and lamps count against `--max-objects` over the whole
/// scene, over every node instance, each primitive's from its accessor before the
/// primitive is read, so a small file whose nodes share a mesh many times over fails
/// before it fills the memory.
fn parse_in(
    name: &str,
    bytes: &[u8],
    dir: Option<&Path>,
    files: &Files,
) -> Result<Imported, Error> {
    // gltf-json's validation indexes the POSITION accessor unchecked (it panics on a
    // bad index, found by fuzzing), so that index is checked first, unvalidated.
    let raw = gltf::Gltf::from_slice_without_validation(bytes)
        .map_err(|e| Error::Input(describe(name, bytes, e)))?;
    check_position_indices(name, raw.document.as_json())?;
    let gltf = gltf::Gltf::from_slice(bytes).map_err(|e| Error::Input(describe(name, bytes, e)))?;
    let buffers = load_buffers(name, &gltf, dir, files)?;
    let mut out = Imported::default();
    let scene = gltf.default_scene().or_else(|| gltf.scenes().next());
    let Some(scene) = scene else { return Ok(out) };
    let mut stack: Vec<(gltf::Node<'_>, DMat4, usize)> =
        scene.nodes().map(|n| (n, DMat4::IDENTITY, 0)).collect();
    let mut visited = 0usize;
    let mut cameras = Vec::new();
    // Counted from what the scene's other files already hold.
    let max_objects = files.limits().max_objects;
    let mut objects = files.objects();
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
            let dir = world.transform_vector3(-DVec3::Z);
            match cam.projection() {
                gltf::camera::Projection::Perspective(p) => {
                    let eye = world.transform_point3(DVec3::ZERO);
                    let lens = FileLens::Perspective { yfov: f64::from(p.yfov()) };
                    cameras.push((node.index(), FileCamera { eye, dir, lens }));
                }
                gltf::camera::Projection::Orthographic(o) => {
                    // Rays start on the near plane, which is what clipping there does to
                    // parallel rays; the view's size scales with the node's transform.
                    let near = f64::from(o.znear()).max(0.0);
                    let eye = world.transform_point3(-near * DVec3::Z);
                    let scale = world.transform_vector3(DVec3::Y).length();
                    let height = 2.0 * f64::from(o.ymag()).abs() * scale;
                    let lens = FileLens::Orthographic { height };
                    cameras.push((node.index(), FileCamera { eye, dir, lens }));
                }
            }
        }
        if let Some(light) = node.light() {
            let c = light.color();
            let colour =
                DVec3::new(c[0].into(), c[1].into(), c[2].into()) * f64::from(light.intensity());
            let pos = world.transform_point3(DVec3::ZERO);
            if let gltf::khr_lights_punctual::Kind::Spot { inner_cone_angle, outer_cone_angle } =
                light.kind()
            {
                let (inner, outer) = (
                    f64::from(inner_cone_angle).to_degrees(),
                    f64::from(outer_cone_angle).to_degrees(),
                );
                let axis = world.transform_vector3(-DVec3::Z).normalize_or(-DVec3::Z);
                let usable = colour.is_finite()
                    && colour.min_element() >= 0.0
                    && (0.0..=outer).contains(&inner)
                    && outer > 0.0
                    && outer < 180.0;
                if usable {
                    objects += 1;
                    if objects > max_objects {
                        return Err(over(
                            &format!("nodes[{}].extensions.KHR_lights_punctual", node.index()),
                            objects,
                        ));
                    }
                    let spot = rta1::scene::lights::Spot {
                        position: pos,
                        axis,
                        intensity: colour,
                        inner,
                        outer,
                    };
                    out.lights.push(rta1::scene::lights::Light::Spot(spot));
                }
                for child in node.children() {
                    stack.push((child, world, depth + 1));
                }
                continue;
            }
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
    // The nodes are walked from a stack, last first; the cameras are kept in the file's
    // node order, so that "the first camera" is the one the file lists first.
    cameras.sort_by_key(|(n, _)| *n);
    out.cameras = cameras.into_iter().map(|(_, c)| c).collect();
    let triangles: usize = out.parts.iter().map(|p| p.triangles.len()).sum();
    files.charge_objects(name, (triangles + out.lamps.len()) as u64)?;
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

/// A glTF error in this program's words. In a GLB file, errors name the chunk (the
/// 12-byte header, the JSON chunk, the BIN chunk) and the element path; the numbers
/// and bytes of a binary file are never repeated.
fn describe(name: &str, bytes: &[u8], e: gltf::Error) -> String {
    use gltf::binary::{ChunkType, Error as Glb};
    let chunk = |ty: &ChunkType| match ty {
        ChunkType::Json => "the JSON chunk",
        ChunkType::Bin => "the BIN chunk",
    };
    let glb = bytes.starts_with(b"glTF");
    let json = if glb { ": JSON chunk" } else { "" };
    match e {
        gltf::Error::Deserialize(j) => {
            let what = clean(&j.to_string());
            format!("{name}{json}:{}:{}: expected valid glTF JSON: {what}", j.line(), j.column())
        }
        gltf::Error::Validation(list) => {
            let (path, err) = match list.first() {
                Some((p, e)) => (p.to_string(), e.to_string()),
                None => (String::new(), String::from("invalid")),
            };
            let more = if list.len() > 1 {
                format!(" (and {} more)", list.len() - 1)
            } else {
                String::new()
            };
            format!("{name}{json}: {}: {}{more}", clean(&path), clean(&err))
        }
        gltf::Error::Binary(b) => match b {
            Glb::Magic(_) => format!("{name}: header: expected the GLB magic \"glTF\""),
            Glb::Version(_) => format!("{name}: header: expected GLB version 2"),
            Glb::Length { .. } => {
                format!("{name}: header: the file is shorter than its length field says")
            }
            Glb::ChunkLength { ty, .. } => {
                format!("{name}: {}: the file is shorter than its length field says", chunk(&ty))
            }
            Glb::ChunkType(ty) => {
                format!("{name}: {}: not expected at this place in the file", chunk(&ty))
            }
            Glb::UnknownChunkType(_) => {
                format!("{name}: a chunk after the header: expected the type JSON or BIN")
            }
            Glb::Io(e) => format!("{name}: cannot read GLB: {e}"),
        },
        other => format!("{name}: cannot read glTF: {}", clean(&other.to_string())),
    }
}

fn load_buffers(
    name: &str,
    gltf: &gltf::Gltf,
    dir: Option<&Path>,
    files: &Files,
) -> Result<Vec<Vec<u8>>, Error> {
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
                    let data = base64(b64).ok_or_else(|| {
                        Error::Input(format!("{at}.uri: expected valid base64 data"))
                    })?;
                    files.charge_bytes(&format!("{at}.uri"), data.len() as u64)?;
                    data
                } else {
                    if uri.contains("://") {
                        return Err(Error::Input(format!(
                            "{at}.uri: expected a relative file name, found {}",
                            quote(uri)
                        )));
                    }
                    // Decoded first: "%2Fetc%2Fpasswd" is "/etc/passwd" and confined as such.
                    let reference = percent_decode(uri);
                    let at = format!("{at}.uri");
                    let path = files.resolve(
                        &at,
                        "buffer file",
                        dir.unwrap_or(Path::new("")),
                        &reference,
                    )?;
                    files.read_checked(&path.display().to_string(), &path, None)?
                }
            }
        };
        if data.len() < b.length() {
            // The size is not repeated: the file may not be the scene's own.
            return Err(Error::Input(format!(
                "{at}: expected {} bytes, found fewer (not a valid buffer for this glTF)",
                b.length()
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
    // The index itself is not shown: a buffer's bytes are not the scene's text.
    if let Some(k) = indices.iter().position(|&i| i as usize >= positions.len()) {
        return Err(err(&format!(
            "indices[{k}]: not a valid vertex index (expected one below {})",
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
