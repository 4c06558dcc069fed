//! A Mitsuba 3 twin of a scene, following the physical interpretation of the
//! `pathtrace` model ([`rta1::illum::pathtrace`]) so that the two renderers compute the
//! same integral.
//!
//! | rta | Mitsuba 3 |
//! |---|---|
//! | camera (eye, direction, focal distance) | `perspective` (`thinlens` with an aperture), `lookat` with up = the camera's `v`, vertical `fov = 2 atan(1/(2 df))`, box pixel filter |
//! | orthographic camera, view height h | `orthographic`, `to_world` = `lookat` after `scale` by `h · width/height / 2` in x and y (Mitsuba's view is [−1, 1] × [−1/aspect, 1/aspect]) |
//! | panorama, fisheye camera | refused by name ([`refusal`]): Mitsuba 3 has neither |
//! | sphere | `sphere` |
//! | ellipsoid | a triangle mesh (`ply` side file, 96 × 192 vertices with the exact normals): Mitsuba's sphere allows no non-uniform scale |
//! | triangle mesh | `ply` side file (binary, `f32`) with the world-space positions and triangles, and the vertex normals unless the scene's shading is flat or a vertex has none ([`super::smooth_normals`]; then `face_normals`); Gouraud shading has no Mitsuba form and is written as Phong's interpolated normals, with a warning |
//! | cylinder (infinite along z) | `cylinder` from z = −1 to z = 10⁵ (open, like rta's) |
//! | capped cylinder | `cylinder` from z0 to z1, and two `disk`s (outward) when it has caps |
//! | box | `cube`, its `to_world` the box's frame after moving [−1, 1]³ onto the box |
//! | disc | `disk` (`twosided`), its `to_world` the disc's frame scaled by the radius |
//! | torus, cone, CSG, a placed quadric (turned or scaled out of its kind) | refused by name ([`refusal`]): Mitsuba 3 has none of them |
//! | a material's solid texture (checker, marble, wood, granite) | refused by name ([`refusal`]): Mitsuba 3's procedural texture is the 2-D checkerboard |
//! | plane | `rectangle` of half-size 10⁴ on the plane, facing its normal; `twosided` unless glass (rta shades a plane from both sides) |
//! | floor z = 0, checker | `rectangle` of half-size 10⁴ with a `checkerboard` texture of unit squares |
//! | type 0 | `diffuse` |
//! | type 1 | `conductor` (`specular_reflectance = C`; `material = none` without optical constants, else `eta`, `k` — from `eta`/`k`/`metal`, or `f0`'s real index); `roughconductor` (`distribution` ggx or beckmann, `alpha`) when rough |
//! | type 2 | `roughplastic` (α or 0.2, `int_ior` = `ior` or 1.5) — close to, not the same as, rta's coat (Mitsuba adds internal reflections) |
//! | type 3 | `blendbsdf` of `diffuse` and the type 1 conductor with weight ks/(ks+kd) — equal when ks + kd = 1 |
//! | type 4 | `dielectric` (`int_ior`, `specular_transmittance = C`); `roughdielectric` when rough; with `absorption` σ an interior `homogeneous` medium (`sigma_t = σ`, `albedo = 0`) and the `volpath` integrator |
//! | lamp, radius r > 0 | `sphere` with an `area` emitter of radiance `I/r²` and a black `diffuse` BSDF (rta's lamp ball reflects nothing) |
//! | lamp, radius 0 | `point` emitter of intensity `π I` |
//! | quad, disc and spot lights, emission | see [`super::lights`] |
//! | sky | `constant` emitter when uniform, else `envmap` (lat-long EXR side file, rotated to z-up) |
//! | depth limit D | `max_depth = D + 2`; `-1` (unlimited) when none is given, as `pathtrace`'s default |
//!
//! Not exported: velocities and the shutter (Mitsuba 3 has no motion blur), ambient
//! light (no physical counterpart). A camera ray that meets a lamp sphere shows its
//! radiance in both renderers under `pathtrace`.

use glam::DVec3;
use rta1::camera::Projection;
use rta1::illum::microfacet::Distribution;
use rta1::illum::pathtrace::conductor::eta_from_f0;
use rta1::illum::pathtrace::vndf::Microfacet;
use rta1::primitives::mesh::Shading;
use rta1::primitives::Primitive;
use rta1::scene::material::{Material, Surface};
use rta1::scene::Scene;
use rta2::image::{Encoding, ImageSink};
use std::f64::consts::PI;
use std::fmt::Write as _;

/// What to put in the twin's sensor.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Options {
    /// Film width.
    pub width: u32,
    /// Film height.
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// Name stem of the side files.
    pub stem: String,
    /// The depth limit D of `pathtrace` (`--max-depth`), written as Mitsuba's
    /// `max_depth = D + 2`; none: unlimited (`-1`), as `pathtrace`'s own 256.
    pub max_depth: Option<u32>,
    /// How the render shades meshes: flat ones are written without vertex normals.
    pub shading: Shading,
}

/// The twin: the XML text, its side files (name, bytes) and what could not be carried.
#[derive(Clone, Debug, Default)]
pub struct Twin {
    /// The scene XML.
    pub xml: String,
    /// Side files referenced by the XML, relative to it.
    pub files: Vec<(String, Vec<u8>)>,
    /// Features of the scene the twin leaves out.
    pub warnings: Vec<String>,
}

/// Half-size of the floor rectangle.
const FLOOR_HALF: f64 = 1e4;
/// Width of the environment map (height is half of it).
const ENV_WIDTH: u32 = 512;

/// Writes the Mitsuba 3 twin of `scene`.
pub fn write(scene: &Scene, o: &Options) -> Twin {
    let mut t = Twin::default();
    let mut xml = String::new();
    let x = &mut xml;
    let _ = writeln!(x, "<?xml version=\"1.0\" encoding=\"utf-8\"?>");
    let _ = writeln!(x, "<!-- Written by rta export --to mitsuba: the physical interpretation of the pathtrace model. -->");
    let _ = writeln!(x, "<scene version=\"3.0.0\">");
    // Beer–Lambert absorption needs Mitsuba's volumetric path tracer (its media); a
    // depth limit D of rta is Mitsuba's D + 2 (see the pathtrace module documentation).
    let media = scene.objects.iter().any(|o| {
        o.material.params.absorption.is_some()
            && matches!(o.material.surface, Surface::Transparent { .. })
    });
    let depth = o.max_depth.map_or(-1, |d| i64::from(d) + 2);
    let _ = writeln!(
        x,
        "  <integrator type=\"{}\"><integer name=\"max_depth\" value=\"{depth}\"/></integrator>",
        if media { "volpath" } else { "path" }
    );
    sensor(x, scene, o);
    for (n, obj) in scene.objects.iter().enumerate() {
        let emitter = super::lights::mitsuba_emission(obj.material.params.emission);
        let pure = bsdf(&obj.material);
        let bsdf = format!("{pure}{emitter}");
        match &obj.shape {
            Primitive::Cuboid(b) => {
                // Mitsuba's cube is [−1, 1]³: moved to the box's centre and scaled to its
                // half-sizes, then placed by the box's frame.
                let m = b.frame.to_world()
                    * glam::DAffine3::from_scale_rotation_translation(
                        0.5 * (b.hi - b.lo),
                        glam::DQuat::IDENTITY,
                        0.5 * (b.hi + b.lo),
                    );
                shape_at(
                    x,
                    "cube",
                    [m.matrix3.x_axis, m.matrix3.y_axis, m.matrix3.z_axis],
                    m.translation,
                    &bsdf,
                );
            }
            Primitive::Disc(d) => {
                let m = d.frame.to_world()
                    * glam::DAffine3::from_scale(DVec3::new(d.radius, d.radius, 1.0));
                let two_sided = format!("<bsdf type=\"twosided\">{pure}</bsdf>{emitter}");
                shape_at(
                    x,
                    "disk",
                    [m.matrix3.x_axis, m.matrix3.y_axis, m.matrix3.z_axis],
                    m.translation,
                    &two_sided,
                );
            }
            // Refused before writing ([`refusal`]).
            Primitive::Torus(_) | Primitive::Cone(_) | Primitive::Csg(_) | Primitive::Framed(_) => {
            }
            Primitive::Sphere(s) => {
                let _ = writeln!(x, "  <shape type=\"sphere\"><point name=\"center\" value=\"{}\"/><float name=\"radius\" value=\"{}\"/>{bsdf}</shape>", v3(s.centre), s.radius);
            }
            Primitive::Ellipsoid(e) => {
                let (p, tris, normals) = ellipsoid_mesh(e.centre, e.radii);
                ply_shape(
                    &mut t,
                    x,
                    &format!("{}_ellipsoid{n}.ply", o.stem),
                    &p,
                    &tris,
                    Some(&normals),
                    &bsdf,
                );
            }
            Primitive::Mesh(m) => {
                let m = *m;
                let Some(mesh) = scene.meshes.get(m as usize) else {
                    t.warnings.push(format!("object {n}: mesh {m} does not exist; left out"));
                    continue;
                };
                let normals = super::smooth_normals(o.shading, mesh);
                ply_shape(
                    &mut t,
                    x,
                    &format!("{}_mesh{n}.ply", o.stem),
                    &mesh.positions(),
                    mesh.triangles(),
                    normals.as_deref(),
                    &bsdf,
                );
            }
            Primitive::Cylinder(c) => cylinder(x, c.centre, c.radius, -1.0, 1e5, &bsdf),
            Primitive::CappedCylinder(c) => {
                cylinder(x, c.centre, c.radius, c.z0, c.z1, &bsdf);
                if c.caps {
                    let (centre, r) = (DVec3::new(c.centre.x, c.centre.y, 0.0), c.radius);
                    // Mitsuba's disk is the unit disc of z = 0 facing +z; the bottom one
                    // is turned over (its frame stays right-handed).
                    shape_at(
                        x,
                        "disk",
                        [r * DVec3::X, r * DVec3::Y, DVec3::Z],
                        centre + c.z1 * DVec3::Z,
                        &bsdf,
                    );
                    shape_at(
                        x,
                        "disk",
                        [r * DVec3::X, -r * DVec3::Y, -DVec3::Z],
                        centre + c.z0 * DVec3::Z,
                        &bsdf,
                    );
                }
            }
            Primitive::Plane(p) => {
                // rta shades a plane from both sides (the facing normal); glass keeps its
                // one outward side, the boundary of a half-space.
                let two_sided = if matches!(obj.material.surface, Surface::Transparent { .. }) {
                    bsdf.clone()
                } else {
                    format!("<bsdf type=\"twosided\">{pure}</bsdf>{emitter}")
                };
                let n = p.normal.normalize_or(DVec3::Z);
                let (u, v) = rta1::sampling::warps::basis(n);
                shape_at(x, "rectangle", [FLOOR_HALF * u, FLOOR_HALF * v, n], p.point, &two_sided);
            }
        }
        if obj.velocity != DVec3::ZERO {
            t.warnings.push(format!(
                "object {n}: its velocity is not exported (Mitsuba 3 has no motion blur)"
            ));
        }
    }
    if let Some(f) = &scene.floor {
        let _ = writeln!(
            x,
            "  <shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"{FLOOR_HALF}\"/></transform><bsdf type=\"twosided\"><bsdf type=\"diffuse\"><texture type=\"checkerboard\" name=\"reflectance\"><rgb name=\"color0\" value=\"{}\"/><rgb name=\"color1\" value=\"{}\"/><transform name=\"to_uv\"><scale value=\"{FLOOR_HALF}\"/></transform></texture></bsdf></bsdf></shape>",
            v3(f.colour1),
            v3(f.colour2)
        );
    }
    for l in &scene.lamps {
        if l.radius > 0.0 {
            let _ = writeln!(x, "  <shape type=\"sphere\"><point name=\"center\" value=\"{}\"/><float name=\"radius\" value=\"{}\"/><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0\"/></bsdf><emitter type=\"area\"><rgb name=\"radiance\" value=\"{}\"/></emitter></shape>", v3(l.position), l.radius, v3(l.colour / (l.radius * l.radius)));
        } else {
            let _ = writeln!(x, "  <emitter type=\"point\"><point name=\"position\" value=\"{}\"/><rgb name=\"intensity\" value=\"{}\"/></emitter>", v3(l.position), v3(PI * l.colour));
        }
    }
    super::lights::mitsuba(x, &scene.lights);
    let sky = scene.sky;
    if sky.horizon == sky.zenith {
        if sky.zenith != DVec3::ZERO {
            let _ = writeln!(
                x,
                "  <emitter type=\"constant\"><rgb name=\"radiance\" value=\"{}\"/></emitter>",
                v3(sky.zenith)
            );
        }
    } else {
        let name = format!("{}_sky.exr", o.stem);
        t.files.push((name.clone(), sky_exr(scene)));
        // Mitsuba's environment maps are y-up; rotating by 90° about x takes +y to +z.
        let _ = writeln!(x, "  <emitter type=\"envmap\"><string name=\"filename\" value=\"{name}\"/><transform name=\"to_world\"><rotate x=\"1\" angle=\"90\"/></transform></emitter>");
    }
    if scene.ambient != DVec3::ZERO {
        t.warnings.push(
            "the ambient light is not exported (no physical counterpart; pathtrace ignores it too)"
                .to_owned(),
        );
    }
    let _ = writeln!(x, "</scene>");
    if o.shading == Shading::Gouraud
        && scene.objects.iter().any(|o| matches!(o.shape, Primitive::Mesh(_)))
    {
        t.warnings.push("Gouraud shading has no Mitsuba form: meshes are written with interpolated normals (Phong)".to_owned());
    }
    t.xml = xml;
    t
}

/// A `cylinder` shape along z from `z0` to `z1` (open, like rta's).
fn cylinder(x: &mut String, centre: DVec3, radius: f64, z0: f64, z1: f64, bsdf: &str) {
    let (p0, p1) = (DVec3::new(centre.x, centre.y, z0), DVec3::new(centre.x, centre.y, z1));
    let _ = writeln!(x, "  <shape type=\"cylinder\"><point name=\"p0\" value=\"{}\"/><point name=\"p1\" value=\"{}\"/><float name=\"radius\" value=\"{radius}\"/>{bsdf}</shape>", v3(p0), v3(p1));
}

/// A shape of Mitsuba's unit frame placed by the matrix whose columns are `axes` (the
/// images of x, y, z) and `origin`.
pub(super) fn shape_at(x: &mut String, kind: &str, axes: [DVec3; 3], origin: DVec3, bsdf: &str) {
    let [a, b, c] = axes;
    let rows = [
        [a.x, b.x, c.x, origin.x],
        [a.y, b.y, c.y, origin.y],
        [a.z, b.z, c.z, origin.z],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let m: Vec<String> = rows.iter().flatten().map(f64::to_string).collect();
    let _ = writeln!(x, "  <shape type=\"{kind}\"><transform name=\"to_world\"><matrix value=\"{}\"/></transform>{bsdf}</shape>", m.join(" "));
}

/// Why Mitsuba 3 cannot hold `scene`'s camera, if it cannot: it has perspective,
/// thin-lens and orthographic sensors, and no panorama or fisheye.
pub fn refusal(scene: &Scene) -> Option<String> {
    // Mitsuba 3 has cubes and disks, and no torus, cone or CSG.
    for (n, o) in scene.objects.iter().enumerate() {
        if matches!(
            o.shape,
            Primitive::Torus(_) | Primitive::Cone(_) | Primitive::Csg(_) | Primitive::Framed(_)
        ) {
            return Some(format!("object {n} is a {}, which Mitsuba 3 does not have (its shapes: sphere, cube, disk, rectangle, cylinder, meshes); export this scene --to povray, which has it", o.shape.kind()));
        }
        // Mitsuba 3's procedural textures are 2-D (checkerboard over uv): no solid ones.
        if let Some(t) = &o.material.texture {
            return Some(format!("object {n}'s material has a {} texture, a solid texture, which Mitsuba 3 does not have (its procedural texture is the 2-D checkerboard); export this scene --to povray, which has it", t.pattern.name()));
        }
    }
    let kind = scene.camera.projection.name();
    matches!(scene.camera.projection, Projection::Panorama | Projection::Fisheye { .. }).then(|| {
        format!("Mitsuba 3 has no {kind} camera (its sensors: perspective, thinlens, orthographic); export this scene --to povray, which has one")
    })
}

fn sensor(x: &mut String, scene: &Scene, o: &Options) {
    let c = &scene.camera;
    let (kind, lens) = if c.aperture > 0.0 {
        ("thinlens", format!("<float name=\"aperture_radius\" value=\"{}\"/><float name=\"focus_distance\" value=\"{}\"/>", c.aperture, c.focus_distance))
    } else {
        ("perspective", String::new())
    };
    // Mitsuba's orthographic sensor sees x in [−1, 1] and y in [−1/a, 1/a] of its own
    // frame (a the film's aspect): scaled by h·a/2 it is the view h tall, and as wide
    // as the image.
    let (kind, scale) = match c.projection {
        Projection::Orthographic { height } => {
            let s = height * f64::from(o.width) / f64::from(o.height.max(1)) / 2.0;
            ("orthographic", format!("<scale x=\"{s}\" y=\"{s}\"/>"))
        }
        _ => (kind, String::new()),
    };
    let _ = writeln!(x, "  <sensor type=\"{kind}\">");
    if kind != "orthographic" {
        let _ = writeln!(
            x,
            "    <float name=\"fov\" value=\"{}\"/><string name=\"fov_axis\" value=\"y\"/>{lens}",
            c.vertical_fov_degrees()
        );
    }
    let _ = writeln!(
        x,
        "    <float name=\"near_clip\" value=\"0.001\"/><float name=\"far_clip\" value=\"1e7\"/>"
    );
    let _ = writeln!(x, "    <transform name=\"to_world\">{scale}<lookat origin=\"{}\" target=\"{}\" up=\"{}\"/></transform>", v3(c.eye), v3(c.eye + c.dir), v3(c.v));
    let _ = writeln!(
        x,
        "    <sampler type=\"independent\"><integer name=\"sample_count\" value=\"{}\"/></sampler>",
        o.spp
    );
    let _ = writeln!(x, "    <film type=\"hdrfilm\"><integer name=\"width\" value=\"{}\"/><integer name=\"height\" value=\"{}\"/><string name=\"pixel_format\" value=\"rgb\"/><rfilter type=\"box\"/></film>", o.width, o.height);
    let _ = writeln!(x, "  </sensor>");
}

/// The Mitsuba BSDF of a material, as `pathtrace` reads it (see the module table).
fn bsdf(m: &Material) -> String {
    let (c, p) = (m.colour, &m.params);
    let alpha = p.roughness.unwrap_or(0.0);
    let rough = alpha >= Microfacet::SMOOTH_BELOW;
    let distribution = match p.distribution {
        None | Some(Distribution::TrowbridgeReitz) => "ggx",
        Some(Distribution::Beckmann | Distribution::Gaussian) => "beckmann",
    };
    let facets = |alpha: f64| {
        format!("<string name=\"distribution\" value=\"{distribution}\"/><float name=\"alpha\" value=\"{alpha}\"/>")
    };
    let optics = match (p.eta, p.k, p.f0) {
        (None, None, None) => "<string name=\"material\" value=\"none\"/>".to_owned(),
        (eta, k, f0) => {
            let eta = eta.or(f0.filter(|_| k.is_none()).map(eta_from_f0)).unwrap_or(DVec3::ONE);
            format!(
                "<rgb name=\"eta\" value=\"{}\"/><rgb name=\"k\" value=\"{}\"/>",
                v3(eta),
                v3(k.unwrap_or(DVec3::ZERO))
            )
        }
    };
    let conductor = |c: DVec3| {
        if rough {
            format!("<bsdf type=\"roughconductor\">{optics}{}<rgb name=\"specular_reflectance\" value=\"{}\"/></bsdf>", facets(alpha), v3(c))
        } else {
            format!("<bsdf type=\"conductor\">{optics}<rgb name=\"specular_reflectance\" value=\"{}\"/></bsdf>", v3(c))
        }
    };
    let diffuse = |c: DVec3| {
        format!("<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"{}\"/></bsdf>", v3(c))
    };
    match m.surface {
        Surface::Diffuse => diffuse(c),
        Surface::Mirror => conductor(c),
        Surface::Highlight => format!(
            "<bsdf type=\"roughplastic\">{}<float name=\"int_ior\" value=\"{}\"/><rgb name=\"diffuse_reflectance\" value=\"{}\"/></bsdf>",
            facets(if rough { alpha } else { 0.2 }),
            p.ior.unwrap_or(1.5),
            v3(c)
        ),
        Surface::Mixed { ks, kd } => {
            let w = if ks + kd > 0.0 { ks / (ks + kd) } else { 0.0 };
            format!("<bsdf type=\"blendbsdf\"><float name=\"weight\" value=\"{w}\"/>{}{}</bsdf>", diffuse(c * (ks + kd)), conductor(c * (ks + kd)))
        }
        Surface::Transparent { ior } => {
            let kind = if rough { "roughdielectric" } else { "dielectric" };
            let facets = if rough { facets(alpha) } else { String::new() };
            let inside = match p.absorption {
                // Mitsuba reads an RGB `sigma_t` as a reflectance (each channel ≤ 1): the
                // largest channel goes into `scale`.
                Some(sigma) => {
                    let top = sigma.max_element().max(f64::MIN_POSITIVE);
                    format!("<medium type=\"homogeneous\" name=\"interior\"><rgb name=\"sigma_t\" value=\"{}\"/><float name=\"scale\" value=\"{top}\"/><rgb name=\"albedo\" value=\"0, 0, 0\"/></medium>", v3(sigma / top))
                }
                None => String::new(),
            };
            format!("<bsdf type=\"{kind}\">{facets}<float name=\"int_ior\" value=\"{ior}\"/><float name=\"ext_ior\" value=\"1\"/><rgb name=\"specular_transmittance\" value=\"{}\"/></bsdf>{inside}", v3(c))
        }
    }
}

pub(super) fn v3(v: DVec3) -> String {
    format!("{}, {}, {}", v.x, v.y, v.z)
}

/// Adds a `ply` shape of the triangles to the twin: the side file `name` and its
/// element in the XML (flat-shaded when there are no normals, as rta's `flat`).
fn ply_shape(
    t: &mut Twin,
    x: &mut String,
    name: &str,
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    normals: Option<&[DVec3]>,
    bsdf: &str,
) {
    t.files.push((name.to_owned(), ply(positions, triangles, normals)));
    let flat =
        if normals.is_none() { "<boolean name=\"face_normals\" value=\"true\"/>" } else { "" };
    let _ = writeln!(
        x,
        "  <shape type=\"ply\"><string name=\"filename\" value=\"{name}\"/>{flat}{bsdf}</shape>"
    );
}

/// A binary little-endian PLY file of a triangle mesh: `f32` positions (and normals,
/// when given), `u8`-counted `i32` index lists, as Mitsuba's PLY reader takes them.
pub fn ply(positions: &[DVec3], triangles: &[[u32; 3]], normals: Option<&[DVec3]>) -> Vec<u8> {
    let mut header = format!("ply\nformat binary_little_endian 1.0\ncomment written by rta export\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\n", positions.len());
    if normals.is_some() {
        header.push_str("property float nx\nproperty float ny\nproperty float nz\n");
    }
    let _ = write!(
        header,
        "element face {}\nproperty list uchar int vertex_indices\nend_header\n",
        triangles.len()
    );
    let per_vertex = if normals.is_some() { 24 } else { 12 };
    let mut b =
        Vec::with_capacity(header.len() + positions.len() * per_vertex + triangles.len() * 13);
    b.extend_from_slice(header.as_bytes());
    let put = |b: &mut Vec<u8>, v: DVec3| {
        for c in v.to_array() {
            b.extend_from_slice(&(c as f32).to_le_bytes());
        }
    };
    for (i, &p) in positions.iter().enumerate() {
        put(&mut b, p);
        if let Some(ns) = normals {
            put(&mut b, ns.get(i).copied().unwrap_or(DVec3::ZERO));
        }
    }
    for tri in triangles {
        b.push(3);
        for &i in tri {
            b.extend_from_slice(&(i as i32).to_le_bytes());
        }
    }
    b
}

/// A UV-sphere tessellation of the ellipsoid (96 × 192 vertices, counter-clockwise
/// outside): positions, triangles and the exact normals.
fn ellipsoid_mesh(centre: DVec3, r: DVec3) -> (Vec<DVec3>, Vec<[u32; 3]>, Vec<DVec3>) {
    let (nt, np) = (96u32, 192u32);
    let (mut positions, mut normals, mut triangles) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..=nt {
        // The south pole exactly (sin π is not 0 in floating point): the fan around it
        // closes without a sliver of a hole.
        let (st, ct) =
            if i == nt { (0.0, -1.0) } else { (PI * f64::from(i) / f64::from(nt)).sin_cos() };
        for j in 0..np {
            let ph = 2.0 * PI * f64::from(j) / f64::from(np);
            let u = DVec3::new(st * ph.cos(), st * ph.sin(), ct);
            positions.push(centre + u * r);
            normals.push((u / r).normalize_or(DVec3::Z));
        }
    }
    let id = |i: u32, j: u32| i * np + (j % np);
    for i in 0..nt {
        for j in 0..np {
            let (a, b, c, d) = (id(i, j), id(i, j + 1), id(i + 1, j + 1), id(i + 1, j));
            if i > 0 {
                triangles.push([a, d, b]);
            }
            if i + 1 < nt {
                triangles.push([b, d, c]);
            }
        }
    }
    (positions, triangles, normals)
}

/// The thesis sky as a lat-long EXR (rows from the zenith down; y-up as Mitsuba reads it).
fn sky_exr(scene: &Scene) -> Vec<u8> {
    let (w, h) = (ENV_WIDTH, ENV_WIDTH / 2);
    let mut pixels = Vec::with_capacity((w * h) as usize);
    for j in 0..h {
        let theta = PI * (f64::from(j) + 0.5) / f64::from(h);
        let c = scene.sky.colour(DVec3::new(theta.sin(), 0.0, theta.cos()));
        for _ in 0..w {
            pixels.push([c.x as f32, c.y as f32, c.z as f32]);
        }
    }
    let img = ImageSink::from_pixels(w, h, pixels);
    rta2::store::encode(&img, rta2::store::Format::Exr, Encoding::Direct).unwrap_or_default()
}

#[cfg(test)]
mod tests;
