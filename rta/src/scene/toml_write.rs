//! Writing a scene as TOML (`rta convert … -o scene.toml`): everything the TOML format
//! holds, read back by [`super::toml_file::parse`] to the same scene. Mesh objects and
//! an image sky are written as references to their files ([`super::references`]), rebased
//! on the directory the new file goes to. [`losses`] lists what a scene has that the
//! format cannot hold (a mesh known only by its triangles, a sky image known only by
//! its pixels); the writer leaves those out.

use super::references::relative_to;
use super::toml_file::SURFACES;
use super::Loaded;
use glam::DVec3;
use rta1::camera::{Camera, Projection};
use rta1::primitives::mesh::Shading;
use rta1::primitives::Primitive;
use rta1::scene::material::{Material, Params, Surface};
use std::fmt::Write as _;
use std::path::Path;

/// What [`write()`] cannot put in a TOML file, one phrase per thing.
pub fn losses(l: &Loaded) -> Vec<String> {
    let mut out = Vec::new();
    for (n, o) in l.scene.objects.iter().enumerate() {
        if matches!(o.shape, Primitive::Mesh(_)) && l.references.mesh_of(n).is_none() {
            out.push(format!("object {n}: a mesh known only by its triangles (no file)"));
        }
    }
    if l.scene.environment.is_some() && l.references.sky_file.is_none() {
        out.push("the sky image, known only by its pixels (no file)".to_owned());
    }
    out
}

/// A TOML string literal.
pub fn quoted(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", u32::from(c));
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// Writes `l` as TOML for a file in the directory `base` (file references are made
/// relative to it); what [`losses`] lists is left out.
pub fn write(l: &Loaded, base: &Path) -> String {
    let scene = &l.scene;
    let v = |d: DVec3| format!("[{:?}, {:?}, {:?}]", d.x, d.y, d.z);
    let path = |p: &Path| quoted(&relative_to(p, base).to_string_lossy());
    let mut out = String::new();
    let c = &scene.camera;
    let _ = writeln!(out, "ambient = {}\n", v(scene.ambient));
    let r = &l.settings;
    if *r != super::RenderSettings::default() || c.shutter != (0.0, 0.0) {
        out.push_str("[render]\n");
        for (k, x) in [("width", r.width), ("height", r.height), ("spp", r.spp)] {
            if let Some(x) = x {
                let _ = writeln!(out, "{k} = {x}");
            }
        }
        if let Some(x) = r.max_depth {
            let _ = writeln!(out, "max_depth = {x}");
        }
        if let Some(m) = &r.model {
            let _ = writeln!(out, "model = {}", quoted(m));
        }
        if let Some(s) = r.shading {
            let _ = writeln!(out, "shading = \"{}\"", Shading::NAMES[s as usize]);
        }
        if c.shutter != (0.0, 0.0) {
            let _ = writeln!(out, "shutter = [{:?}, {:?}]", c.shutter.0, c.shutter.1);
        }
        out.push('\n');
    }
    out.push_str("[camera]\n");
    match c.projection {
        Projection::Perspective => {}
        Projection::Orthographic { height } => {
            let _ = writeln!(out, "kind = \"orthographic\"\nview_height = {height:?}");
        }
        Projection::Panorama => out.push_str("kind = \"panorama\"\n"),
        Projection::Fisheye { fov } => {
            let _ = writeln!(out, "kind = \"fisheye\"\nfov = {fov:?}");
        }
    }
    let _ = writeln!(out, "eye = {}", v(c.eye));
    // Only the perspective camera has a focal distance; the others are read with 1.
    let perspective = c.projection == Projection::Perspective;
    let focal = if perspective { format!("\nfocal = {:?}", c.focal) } else { String::new() };
    match l.references.camera_up {
        Some(up) => {
            let _ = writeln!(out, "direction = {}{focal}\nup = {}", v(c.look), v(up));
        }
        None => {
            let _ = writeln!(out, "direction = {}{focal}", v(direction_for(c)));
        }
    }
    if let Some(lens) = &l.lens {
        let _ = writeln!(
            out,
            "aperture = {:?}\nfocus_distance = {:?}",
            lens.aperture, lens.focus_distance
        );
    }
    out.push('\n');
    match (&scene.environment, &l.references.sky_file) {
        (Some(_), Some(file)) => {
            let _ = writeln!(out, "[sky]\nkind = \"image\"\nfile = {}\n", path(file));
        }
        _ => {
            let _ = writeln!(
                out,
                "[sky]\nkind = \"gradient\"\nhorizon = {}\nzenith = {}\n",
                v(scene.sky.horizon),
                v(scene.sky.zenith)
            );
        }
    }
    if let Some(f) = &scene.floor {
        let _ = writeln!(out, "[floor]\ncolour1 = {}\ncolour2 = {}\n", v(f.colour1), v(f.colour2));
    }
    // The objects as written: one per primitive, one per mesh file (its first part).
    let written: Vec<usize> = (0..scene.objects.len())
        .filter(|&n| match l.references.mesh_of(n) {
            Some(m) => m.objects.start == n,
            None => !matches!(scene.objects[n].shape, Primitive::Mesh(_)),
        })
        .collect();
    let named = |n: usize| l.references.mesh_of(n).is_none_or(|m| m.material);
    // One named material per distinct material, in order of first use.
    let mut mats: Vec<Material> = Vec::new();
    for &n in &written {
        let m = scene.objects[n].material;
        if named(n) && !mats.contains(&m) {
            mats.push(m);
        }
    }
    for (i, m) in mats.iter().enumerate() {
        write_material(&mut out, i + 1, m);
    }
    for &n in &written {
        let o = &scene.objects[n];
        let _ = writeln!(out, "[[object]]");
        let mut operands = String::new();
        match &o.shape {
            Primitive::Cuboid(_)
            | Primitive::Disc(_)
            | Primitive::Torus(_)
            | Primitive::Cone(_)
            | Primitive::Csg(_)
            | Primitive::Framed(_) => solid(&o.shape, "object", &mut out, &mut operands),
            Primitive::Sphere(s) => {
                let _ = writeln!(
                    out,
                    "kind = \"sphere\"\ncentre = {}\nradius = {:?}",
                    v(s.centre),
                    s.radius
                );
            }
            Primitive::Ellipsoid(e) => {
                let _ = writeln!(
                    out,
                    "kind = \"ellipsoid\"\ncentre = {}\nradii = {}",
                    v(e.centre),
                    v(e.radii)
                );
            }
            Primitive::Cylinder(c) => {
                let _ = writeln!(
                    out,
                    "kind = \"cylinder\"\ncentre = {}\nradius = {:?}",
                    v(c.centre),
                    c.radius
                );
            }
            Primitive::CappedCylinder(c) => {
                let _ = writeln!(
                    out,
                    "kind = \"cylinder\"\ncentre = {}\nradius = {:?}\nz_min = {:?}\nz_max = {:?}\ncaps = {}",
                    v(c.centre),
                    c.radius,
                    c.z0,
                    c.z1,
                    c.caps
                );
            }
            Primitive::Plane(p) => {
                let _ = writeln!(
                    out,
                    "kind = \"plane\"\npoint = {}\nnormal = {}",
                    v(p.point),
                    v(p.normal)
                );
            }
            Primitive::Mesh(_) => {
                // `written` holds only meshes with a file.
                if let Some(m) = l.references.mesh_of(n) {
                    let _ = writeln!(
                        out,
                        "kind = \"mesh\"\nmesh = {}\nup = \"{}\"\ntranslate = {}\nrotate = {}\nscale = {}",
                        path(&m.file),
                        if m.y_up { "y" } else { "z" },
                        v(m.translate),
                        v(m.rotate),
                        v(m.scale)
                    );
                }
            }
        }
        if named(n) {
            let mi = mats.iter().position(|m| *m == o.material).map_or(0, |i| i + 1);
            let _ = writeln!(out, "material = \"m{mi}\"");
        }
        if let Some(Some(model)) = l.object_models.get(n) {
            let _ = writeln!(out, "model = {}", quoted(model));
        }
        if o.velocity != DVec3::ZERO {
            let _ = writeln!(out, "velocity = {}", v(o.velocity));
        }
        // A CSG object's operand tables come last: keys after them would be theirs.
        out.push_str(&operands);
        out.push('\n');
    }
    super::toml_file::lights::write(&mut out, &scene.lights);
    for lamp in &scene.lamps {
        let kind = if lamp.radius > 0.0 { "sphere" } else { "point" };
        let _ = writeln!(
            out,
            "[[light]]\nkind = \"{kind}\"\nposition = {}\nintensity = {}",
            v(lamp.position),
            v(lamp.colour)
        );
        if lamp.radius > 0.0 {
            let _ = writeln!(out, "radius = {:?}", lamp.radius);
        }
        out.push('\n');
    }
    out.trim_end().to_owned() + "\n"
}

/// The keys of a shape other than a mesh into `head`, and a CSG node's operand tables
/// (`[[path.operand]]`, nested) into `tail`. Shapes with a frame are written in their
/// local form with the frame's `matrix`, which reads back to the same bits.
fn solid(p: &Primitive, path: &str, head: &mut String, tail: &mut String) {
    let v = |d: DVec3| format!("[{:?}, {:?}, {:?}]", d.x, d.y, d.z);
    let matrix = |f: &rta1::primitives::frame::Frame| {
        let w = f.to_world();
        let row = |i: usize| {
            format!(
                "[{:?}, {:?}, {:?}, {:?}]",
                w.matrix3.x_axis[i], w.matrix3.y_axis[i], w.matrix3.z_axis[i], w.translation[i]
            )
        };
        format!("matrix = [{}, {}, {}]", row(0), row(1), row(2))
    };
    let _ = match p {
        Primitive::Sphere(s) => {
            writeln!(head, "kind = \"sphere\"\ncentre = {}\nradius = {:?}", v(s.centre), s.radius)
        }
        Primitive::Ellipsoid(e) => {
            writeln!(head, "kind = \"ellipsoid\"\ncentre = {}\nradii = {}", v(e.centre), v(e.radii))
        }
        Primitive::Cylinder(c) => {
            writeln!(head, "kind = \"cylinder\"\ncentre = {}\nradius = {:?}", v(c.centre), c.radius)
        }
        Primitive::CappedCylinder(c) => writeln!(
            head,
            "kind = \"cylinder\"\ncentre = {}\nradius = {:?}\nz_min = {:?}\nz_max = {:?}\ncaps = {}",
            v(c.centre),
            c.radius,
            c.z0,
            c.z1,
            c.caps
        ),
        Primitive::Plane(q) => {
            writeln!(head, "kind = \"plane\"\npoint = {}\nnormal = {}", v(q.point), v(q.normal))
        }
        Primitive::Cuboid(b) => writeln!(
            head,
            "kind = \"box\"\nmin = {}\nmax = {}\n{}",
            v(b.lo),
            v(b.hi),
            matrix(&b.frame)
        ),
        Primitive::Disc(d) => writeln!(
            head,
            "kind = \"disc\"\ncentre = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\nradius = {:?}\n{}",
            d.radius,
            matrix(&d.frame)
        ),
        Primitive::Torus(t) => writeln!(
            head,
            "kind = \"torus\"\ncentre = [0.0, 0.0, 0.0]\nmajor = {:?}\nminor = {:?}\n{}",
            t.major,
            t.minor,
            matrix(&t.frame)
        ),
        Primitive::Cone(c) => writeln!(
            head,
            "kind = \"cone\"\nbase = [0.0, 0.0, 0.0]\nbase_radius = {:?}\ncap = [0.0, 0.0, {:?}]\ncap_radius = {:?}\ncaps = {}\n{}",
            c.r0,
            c.height,
            c.r1,
            c.caps,
            matrix(&c.frame)
        ),
        Primitive::Csg(c) => {
            let inner = format!("{path}.operand");
            for k in &c.children {
                let _ = writeln!(tail, "\n[[{inner}]]");
                let mut sub = String::new();
                solid(k, &inner, tail, &mut sub);
                tail.push_str(&sub);
            }
            writeln!(head, "kind = \"{}\"", c.op.name())
        }
        Primitive::Framed(f) => {
            solid(&f.inner, path, head, tail);
            writeln!(head, "{}", matrix(&f.frame))
        }
        // Never an operand, and written by the caller at the top.
        Primitive::Mesh(_) => Ok(()),
    };
}

/// `[material.mI]`: the surface type and every parameter the material sets.
fn write_material(out: &mut String, i: usize, m: &Material) {
    let v = |d: DVec3| format!("[{:?}, {:?}, {:?}]", d.x, d.y, d.z);
    let _ = writeln!(
        out,
        "[material.m{i}]\ncolour = {}\nsurface = \"{}\"",
        v(m.colour),
        SURFACES[m.surface.type_number() as usize]
    );
    match m.surface {
        Surface::Mixed { ks, kd } => {
            let _ = writeln!(out, "ks = {ks:?}\nkd = {kd:?}");
        }
        Surface::Transparent { ior } => {
            let _ = writeln!(out, "ior = {ior:?}");
        }
        _ => {}
    }
    let p = &m.params;
    if *p != Params::default() {
        if !matches!(m.surface, Surface::Mixed { .. }) {
            if let Some(x) = p.kd {
                let _ = writeln!(out, "kd = {x:?}");
            }
            if let Some(x) = p.ks {
                let _ = writeln!(out, "ks = {x:?}");
            }
        }
        if !matches!(m.surface, Surface::Transparent { .. }) {
            if let Some(x) = p.ior {
                let _ = writeln!(out, "ior = {x:?}");
            }
        }
        for (k, x) in [("shininess", p.shininess), ("roughness", p.roughness)] {
            if let Some(x) = x {
                let _ = writeln!(out, "{k} = {x:?}");
            }
        }
        if let Some(d) = p.distribution {
            let _ = writeln!(out, "distribution = \"{}\"", d.name());
        }
        for (k, x) in [
            ("f0", p.f0),
            ("absorption", p.absorption),
            ("emission", p.emission),
            ("eta", p.eta),
            ("k", p.k),
        ] {
            if let Some(x) = x {
                let _ = writeln!(out, "{k} = {}", v(x));
            }
        }
    }
    if let Some(t) = &m.texture {
        let _ = writeln!(
            out,
            "\n[material.m{i}.texture]\npattern = \"{}\"\ncolour = {}\nsize = {:?}",
            t.pattern.name(),
            v(t.colour),
            t.size
        );
        if t.turbulence != 0.0 {
            let _ = writeln!(out, "turbulence = {:?}", t.turbulence);
        }
    }
    out.push('\n');
}

/// A view direction that gives back exactly `c` through [`Camera::thesis`]: the camera
/// keeps its direction normalized, and normalizing again may move it by an ULP, so
/// nearby scalings are tried (the stored one first).
fn direction_for(c: &Camera) -> DVec3 {
    // The lens and the shutter are written apart; the basis is what is matched here.
    let c = &Camera {
        aperture: 0.0,
        focus_distance: 1.0,
        shutter: (0.0, 0.0),
        projection: Projection::Perspective,
        ..*c
    };
    if Camera::thesis(c.eye, c.look, c.focal) == *c {
        return c.look;
    }
    let mut k = 1.0f64;
    for _ in 0..64 {
        for w in [c.dir * k, c.dir / k] {
            if Camera::thesis(c.eye, w, c.focal) == *c {
                return w;
            }
        }
        k = f64::from_bits(k.to_bits() + 1);
    }
    for m in [2.0, 3.0, 5.0, 7.0, 10.0, 0.3, 0.7] {
        if Camera::thesis(c.eye, c.dir * m, c.focal) == *c {
            return c.dir * m;
        }
    }
    c.dir
}
