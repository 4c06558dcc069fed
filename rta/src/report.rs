//! What `rta check` and `rta render --stats` tell a script: the same facts as their
//! text, as one JSON object (`--json`), and the warnings `rta check` gives about a
//! scene that loads but will not show what its author meant (no lights; each mesh's
//! bounds, where a model 80 units wide with the camera inside shows at once).

use crate::render::Report;
use glam::DVec3;
use rta1::primitives::Primitive;
use rta1::scene::Scene;
use std::fmt::Write as _;
use std::time::Duration;

/// The warnings about `s`, one sentence each.
pub fn warnings(s: &Scene) -> Vec<String> {
    let mut out = Vec::new();
    let emissive =
        s.objects.iter().any(|o| o.material.params.emission.is_some_and(|e| e != DVec3::ZERO));
    if s.lamps.is_empty() && s.lights.is_empty() && !emissive {
        out.push(
            "no lights: only the ambient light and the sky will show (add a [[light]])".to_owned(),
        );
    }
    for (n, b) in mesh_bounds(s) {
        if b.0.cmple(s.camera.eye).all() && s.camera.eye.cmple(b.1).all() {
            out.push(format!("the camera is inside the bounds of object {n} (a mesh)"));
        }
    }
    out
}

/// Each mesh object's bounds in the scene (after its transforms): `(object, (min, max))`.
pub fn mesh_bounds(s: &Scene) -> Vec<(usize, (DVec3, DVec3))> {
    s.objects
        .iter()
        .enumerate()
        .filter_map(|(n, o)| match o.shape {
            Primitive::Mesh(id) => s.meshes.get(id as usize).map(|m| {
                let b = m.bounds();
                (n, (b.min, b.max))
            }),
            _ => None,
        })
        .collect()
}

fn v(d: DVec3) -> String {
    format!("[{}, {}, {}]", num(d.x), num(d.y), num(d.z))
}

/// A JSON number (JSON has no infinities or NaN: those become null).
pub(crate) fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        "null".to_owned()
    }
}

/// A JSON string.
pub fn string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// What `--json` reports of a camera beyond its kind, eye and direction: the
/// perspective's focal distance and vertical field of view, the orthographic view's
/// height, the fisheye's field of view; the panorama has nothing more.
fn camera_keys(c: &rta1::camera::Camera) -> String {
    use rta1::camera::Projection;
    match c.projection {
        Projection::Perspective => format!(
            ", \"focal\": {}, \"vertical_fov\": {}",
            num(c.focal),
            num(c.vertical_fov_degrees())
        ),
        Projection::Orthographic { height } => format!(", \"view_height\": {}", num(height)),
        Projection::Panorama => String::new(),
        Projection::Fisheye { fov } => format!(", \"fov\": {}", num(fov)),
    }
}

/// `rta check --json`.
pub fn check_json(name: &str, s: &Scene) -> String {
    let c = &s.camera;
    let mut kinds: Vec<(&str, usize)> = Vec::new();
    for o in &s.objects {
        match kinds.iter_mut().find(|(k, _)| *k == o.shape.kind()) {
            Some((_, n)) => *n += 1,
            None => kinds.push((o.shape.kind(), 1)),
        }
    }
    let kinds: Vec<String> = kinds.iter().map(|(k, n)| format!("{}: {n}", string(k))).collect();
    let lamps: Vec<String> = s
        .lamps
        .iter()
        .map(|l| {
            format!(
                "{{\"position\": {}, \"intensity\": {}, \"radius\": {}}}",
                v(l.position),
                v(l.colour),
                num(l.radius)
            )
        })
        .collect();
    let meshes: Vec<String> = mesh_bounds(s)
        .iter()
        .map(|(n, (lo, hi))| {
            format!("{{\"object\": {n}, \"min\": {}, \"max\": {}}}", v(*lo), v(*hi))
        })
        .collect();
    let warnings: Vec<String> = warnings(s).iter().map(|w| string(w)).collect();
    let textured = s.objects.iter().filter(|o| o.material.texture.is_some()).count();
    let p = s.plan();
    format!(
        "{{\"scene\": {}, \"ok\": true, \"camera\": {{\"kind\": {}, \"eye\": {}, \"direction\": {}{}}}, \"objects\": {{{}}}, \"lamps\": [{}], \"meshes\": [{}], \"textured_objects\": {textured}, \"plan\": {{\"reflection\": {}, \"refraction\": {}, \"highlights\": {}, \"visible_lamps\": {}}}, \"warnings\": [{}]}}\n",
        string(name),
        string(c.projection.name()),
        v(c.eye),
        v(c.dir),
        camera_keys(c),
        kinds.join(", "),
        lamps.join(", "),
        meshes.join(", "),
        p.reflection,
        p.refraction,
        p.highlights,
        p.visible_lamps,
        warnings.join(", ")
    )
}

/// `rta render --stats --json`.
pub fn stats_json(r: &Report, parse: Duration) -> String {
    let c = &r.counts;
    let secs = r.render.as_secs_f64();
    format!(
        "{{\"rays\": {{\"camera\": {}, \"shadow\": {}, \"reflection\": {}, \"refraction\": {}, \"scattered\": {}, \"total\": {}, \"depth_limited\": {}, \"non_finite\": {}, \"adaptive_saved\": {}}}, \"pixels\": {}, {}\"threads\": {}, \"seconds\": {{\"parse\": {}, \"prepare\": {}, \"build\": {}, \"render\": {}, \"write\": {}}}, \"mrays_per_second\": {}}}\n",
        c.camera,
        c.shadow,
        c.reflection,
        c.refraction,
        c.scattered,
        c.total(),
        c.depth_limited,
        c.non_finite,
        c.adaptive_saved,
        r.pixels,
        // With --aa cone: its pixels and those left to rays.
        match r.cone {
            Some(_) => format!(
                "\"cone\": {{\"pixels\": {}, \"fallback\": {}}}, ",
                c.cone_pixels, c.cone_fallback
            ),
            None => String::new(),
        },
        r.threads,
        num(parse.as_secs_f64()),
        num(r.prepare.as_secs_f64()),
        num(r.build.as_secs_f64()),
        num(secs),
        num(r.finish.as_secs_f64()),
        num(if secs > 0.0 { c.total() as f64 / secs / 1e6 } else { 0.0 })
    )
}
