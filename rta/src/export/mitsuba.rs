//! A Mitsuba 3 twin of a scene, following the physical interpretation of the
//! `pathtrace` model ([`rta1::illum::pathtrace`]) so that the two renderers compute the
//! same integral.
//!
//! | rta | Mitsuba 3 |
//! |---|---|
//! | camera (eye, direction, focal distance) | `perspective` (`thinlens` with an aperture), `lookat` with up = the camera's `v`, vertical `fov = 2 atan(1/(2 df))`, box pixel filter |
//! | sphere | `sphere` |
//! | ellipsoid | a triangle mesh (`obj` side file, 96 × 192 vertices with the exact normals): Mitsuba's sphere allows no non-uniform scale |
//! | cylinder (infinite along z) | `cylinder` from z = −1 to z = 10⁵ (open, like rta's) |
//! | floor z = 0, checker | `rectangle` of half-size 10⁴ with a `checkerboard` texture of unit squares |
//! | type 0 | `diffuse` |
//! | type 1 | `conductor` (`material = none`, `specular_reflectance = C`); `roughconductor` (GGX, `alpha`) when rough |
//! | type 2 | `roughplastic` (GGX, α, index 1.5) — close to, not the same as, rta's coat (Mitsuba adds internal reflections) |
//! | type 3 | `blendbsdf` of `diffuse` and `conductor` with weight ks/(ks+kd) — equal when ks + kd = 1 |
//! | type 4 | `dielectric` (`int_ior`, `specular_transmittance = C`); `roughdielectric` when rough |
//! | lamp, radius r > 0 | `sphere` with an `area` emitter of radiance `I/r²` |
//! | lamp, radius 0 | `point` emitter of intensity `π I` |
//! | sky | `constant` emitter when uniform, else `envmap` (lat-long EXR side file, rotated to z-up) |
//!
//! Not exported: velocities and the shutter (Mitsuba 3 has no motion blur), ambient
//! light (no physical counterpart). A camera ray that sees a lamp sphere shows its
//! radiance in Mitsuba but the lamp's glow in rta; twin scenes for the cross-check keep
//! lamps out of view.

use glam::DVec3;
use rta1::material::Surface;
use rta1::scene::{Primitive, Scene};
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
    let x = &mut t.xml;
    let _ = writeln!(x, "<?xml version=\"1.0\" encoding=\"utf-8\"?>");
    let _ = writeln!(x, "<!-- Written by rta export --to mitsuba: the physical interpretation of the pathtrace model. -->");
    let _ = writeln!(x, "<scene version=\"3.0.0\">");
    let _ = writeln!(x, "  <integrator type=\"path\"><integer name=\"max_depth\" value=\"-1\"/></integrator>");
    sensor(x, scene, o);
    for (n, obj) in scene.objects.iter().enumerate() {
        let bsdf = bsdf(&obj.material.surface, obj.material.colour, obj.material.params.roughness.unwrap_or(0.0));
        match obj.shape {
            Primitive::Sphere(s) => {
                let _ = writeln!(x, "  <shape type=\"sphere\"><point name=\"center\" value=\"{}\"/><float name=\"radius\" value=\"{}\"/>{bsdf}</shape>", v3(s.centre), s.radius);
            }
            Primitive::Ellipsoid(e) => {
                let name = format!("{}_ellipsoid{n}.obj", o.stem);
                t.files.push((name.clone(), ellipsoid_obj(e.centre, e.radii).into_bytes()));
                let _ = writeln!(x, "  <shape type=\"obj\"><string name=\"filename\" value=\"{name}\"/>{bsdf}</shape>");
            }
            Primitive::Cylinder(c) => {
                let (p0, p1) = (DVec3::new(c.centre.x, c.centre.y, -1.0), DVec3::new(c.centre.x, c.centre.y, 1e5));
                let _ = writeln!(x, "  <shape type=\"cylinder\"><point name=\"p0\" value=\"{}\"/><point name=\"p1\" value=\"{}\"/><float name=\"radius\" value=\"{}\"/>{bsdf}</shape>", v3(p0), v3(p1), c.radius);
            }
            #[allow(unreachable_patterns)]
            _ => t.warnings.push(format!("object {n}: this primitive has no Mitsuba form yet; left out")),
        }
        if obj.velocity != DVec3::ZERO {
            t.warnings.push(format!("object {n}: its velocity is not exported (Mitsuba 3 has no motion blur)"));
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
            let _ = writeln!(x, "  <shape type=\"sphere\"><point name=\"center\" value=\"{}\"/><float name=\"radius\" value=\"{}\"/><emitter type=\"area\"><rgb name=\"radiance\" value=\"{}\"/></emitter></shape>", v3(l.position), l.radius, v3(l.colour / (l.radius * l.radius)));
        } else {
            let _ = writeln!(x, "  <emitter type=\"point\"><point name=\"position\" value=\"{}\"/><rgb name=\"intensity\" value=\"{}\"/></emitter>", v3(l.position), v3(PI * l.colour));
        }
    }
    let sky = scene.sky;
    if sky.horizon == sky.zenith {
        if sky.zenith != DVec3::ZERO {
            let _ = writeln!(x, "  <emitter type=\"constant\"><rgb name=\"radiance\" value=\"{}\"/></emitter>", v3(sky.zenith));
        }
    } else {
        let name = format!("{}_sky.exr", o.stem);
        t.files.push((name.clone(), sky_exr(scene)));
        // Mitsuba's environment maps are y-up; rotating by 90° about x takes +y to +z.
        let _ = writeln!(x, "  <emitter type=\"envmap\"><string name=\"filename\" value=\"{name}\"/><transform name=\"to_world\"><rotate x=\"1\" angle=\"90\"/></transform></emitter>");
    }
    if scene.ambient != DVec3::ZERO {
        t.warnings.push("the ambient light is not exported (no physical counterpart; pathtrace ignores it too)".to_owned());
    }
    let _ = writeln!(x, "</scene>");
    t
}

fn sensor(x: &mut String, scene: &Scene, o: &Options) {
    let c = &scene.camera;
    let (kind, lens) = if c.aperture > 0.0 {
        ("thinlens", format!("<float name=\"aperture_radius\" value=\"{}\"/><float name=\"focus_distance\" value=\"{}\"/>", c.aperture, c.focus_distance))
    } else {
        ("perspective", String::new())
    };
    let _ = writeln!(x, "  <sensor type=\"{kind}\">");
    let _ = writeln!(x, "    <float name=\"fov\" value=\"{}\"/><string name=\"fov_axis\" value=\"y\"/>{lens}", c.vertical_fov_degrees());
    let _ = writeln!(x, "    <float name=\"near_clip\" value=\"0.001\"/><float name=\"far_clip\" value=\"1e7\"/>");
    let _ = writeln!(x, "    <transform name=\"to_world\"><lookat origin=\"{}\" target=\"{}\" up=\"{}\"/></transform>", v3(c.eye), v3(c.eye + c.dir), v3(c.v));
    let _ = writeln!(x, "    <sampler type=\"independent\"><integer name=\"sample_count\" value=\"{}\"/></sampler>", o.spp);
    let _ = writeln!(x, "    <film type=\"hdrfilm\"><integer name=\"width\" value=\"{}\"/><integer name=\"height\" value=\"{}\"/><string name=\"pixel_format\" value=\"rgb\"/><rfilter type=\"box\"/></film>", o.width, o.height);
    let _ = writeln!(x, "  </sensor>");
}

fn bsdf(s: &Surface, c: DVec3, alpha: f64) -> String {
    let rough = alpha >= 1e-3;
    let conductor = |c: DVec3| {
        if rough {
            format!("<bsdf type=\"roughconductor\"><string name=\"material\" value=\"none\"/><string name=\"distribution\" value=\"ggx\"/><float name=\"alpha\" value=\"{alpha}\"/><rgb name=\"specular_reflectance\" value=\"{}\"/></bsdf>", v3(c))
        } else {
            format!("<bsdf type=\"conductor\"><string name=\"material\" value=\"none\"/><rgb name=\"specular_reflectance\" value=\"{}\"/></bsdf>", v3(c))
        }
    };
    let diffuse = |c: DVec3| format!("<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"{}\"/></bsdf>", v3(c));
    match *s {
        Surface::Diffuse => diffuse(c),
        Surface::Mirror => conductor(c),
        Surface::Highlight => format!(
            "<bsdf type=\"roughplastic\"><string name=\"distribution\" value=\"ggx\"/><float name=\"alpha\" value=\"{}\"/><float name=\"int_ior\" value=\"1.5\"/><rgb name=\"diffuse_reflectance\" value=\"{}\"/></bsdf>",
            if rough { alpha } else { 0.2 },
            v3(c)
        ),
        Surface::Mixed { ks, kd } => {
            let w = if ks + kd > 0.0 { ks / (ks + kd) } else { 0.0 };
            format!("<bsdf type=\"blendbsdf\"><float name=\"weight\" value=\"{w}\"/>{}{}</bsdf>", diffuse(c * (ks + kd)), conductor(c * (ks + kd)))
        }
        Surface::Transparent { ior } => {
            if rough {
                format!("<bsdf type=\"roughdielectric\"><string name=\"distribution\" value=\"ggx\"/><float name=\"alpha\" value=\"{alpha}\"/><float name=\"int_ior\" value=\"{ior}\"/><float name=\"ext_ior\" value=\"1\"/><rgb name=\"specular_transmittance\" value=\"{}\"/></bsdf>", v3(c))
            } else {
                format!("<bsdf type=\"dielectric\"><float name=\"int_ior\" value=\"{ior}\"/><float name=\"ext_ior\" value=\"1\"/><rgb name=\"specular_transmittance\" value=\"{}\"/></bsdf>", v3(c))
            }
        }
    }
}

fn v3(v: DVec3) -> String {
    format!("{}, {}, {}", v.x, v.y, v.z)
}

/// A UV-sphere tessellation of the ellipsoid with its exact normals, as OBJ text.
fn ellipsoid_obj(centre: DVec3, r: DVec3) -> String {
    let (nt, np) = (96u32, 192u32);
    let mut s = String::from("# ellipsoid written by rta export\n");
    for i in 0..=nt {
        let th = PI * f64::from(i) / f64::from(nt);
        for j in 0..np {
            let ph = 2.0 * PI * f64::from(j) / f64::from(np);
            let u = DVec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
            let p = centre + u * r;
            let n = (u / r).normalize_or(DVec3::Z);
            let _ = writeln!(s, "v {} {} {}\nvn {} {} {}", p.x, p.y, p.z, n.x, n.y, n.z);
        }
    }
    let id = |i: u32, j: u32| i * np + (j % np) + 1;
    for i in 0..nt {
        for j in 0..np {
            let (a, b, c, d) = (id(i, j), id(i, j + 1), id(i + 1, j + 1), id(i + 1, j));
            if i > 0 {
                let _ = writeln!(s, "f {a}//{a} {d}//{d} {b}//{b}");
            }
            if i + 1 < nt {
                let _ = writeln!(s, "f {b}//{b} {d}//{d} {c}//{c}");
            }
        }
    }
    s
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
    let img = ImageSink { width: w, height: h, pixels };
    rta2::store::encode(&img, rta2::store::Format::Exr, Encoding::Direct).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_scene_exports_every_kind_of_thing() {
        let scene = crate::scene::load(None).unwrap_or_default();
        let t = write(&scene, &Options { width: 64, height: 48, spp: 16, stem: "twin".into() });
        for want in ["type=\"perspective\"", "type=\"sphere\"", "type=\"cylinder\"", "type=\"obj\"", "type=\"dielectric\"", "type=\"conductor\"", "type=\"blendbsdf\"", "type=\"roughplastic\"", "type=\"point\"", "type=\"envmap\"", "checkerboard"] {
            assert!(t.xml.contains(want), "missing {want}");
        }
        assert_eq!(t.files.len(), 2, "an ellipsoid mesh and the sky map");
        assert!(t.files.iter().all(|(_, b)| !b.is_empty()));
    }
}
