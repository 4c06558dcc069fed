//! `rta inspect`: why a pixel is the colour it is — the ray tree of its samples and,
//! at every hit, the illumination model's terms with their names and values
//! ([`rta1::trace::record`]).
//!
//! The pixel is traced by the render's own code with a record attached, from the same
//! flags and scene file as `rta render` resolves them (its `plan_frame`), so the
//! inspected value is the rendered pixel to the bit, and the terms of each camera ray sum
//! to its sample. Text for people; `--json` for tools, following the schema
//! [`SCHEMA`] (`rta/schema/inspect-v1.json`).

use crate::cli::{InspectArgs, RenderArgs};
use crate::report::{num, string};
use crate::{render, scene, Error};
use rta1::trace::record::{Layer, Record};
use rta1::trace::{Frame, RayCounts, ShadowCache, Tracer};
use rta1::Rgb;
use std::fmt::Write as _;

/// The version of the JSON form; the schema's `$id` ends with it.
pub const SCHEMA: &str = "rta-inspect/1";

/// The JSON schema of `rta inspect --json`.
pub const SCHEMA_JSON: &str = include_str!("../schema/inspect-v1.json");

/// One inspected pixel.
pub struct Inspected {
    /// Column.
    pub x: u32,
    /// Row.
    pub y: u32,
    /// The pixel's colour, as the render computes it.
    pub value: Rgb,
    /// Its samples' trees and terms.
    pub record: Record,
    /// The rays it traced.
    pub counts: RayCounts,
}

/// Runs `rta inspect`.
pub fn run(args: &InspectArgs, out: &mut dyn std::io::Write) -> Result<(), Error> {
    let r = &args.render;
    refuse_image_flags(r)?;
    let pixels = args.pixel.iter().map(|p| parse_pixel(p)).collect::<Result<Vec<_>, _>>()?;
    let mut loaded = scene::load_arg(r.scene.as_deref(), &r.limits.options())?;
    crate::warn(&loaded.inputs);
    crate::material_warnings(r, &loaded)?;
    let scene = match &loaded.animation {
        Some(anim) => anim.apply(&loaded.scene, r.frame.unwrap_or(0)),
        None => std::mem::take(&mut loaded.scene),
    };
    let plan = crate::plan_frame(r, &loaded, &scene)?;
    if plan.settings.adaptive.is_some() {
        return Err(Error::Input(
            "rta inspect: --aa adaptive is not inspected: adaptive supersampling shares each corner sample between four pixels, and a pixel has no samples of its own to show".to_owned(),
        ));
    }
    if plan.settings.cone.is_some() {
        return Err(Error::Input(
            "rta inspect: --aa cone is not inspected: a cone's pixel is a blend of the fragments it covers, not a tree of rays".to_owned(),
        ));
    }
    let tracer = crate::frame_tracer(&plan, &scene)?;
    let s = &plan.settings;
    let frame = Frame { width: s.width, height: s.height, spp: s.spp, seed: s.seed };
    if let Some(k) = args.sample.filter(|k| *k >= s.spp.max(1)) {
        return Err(Error::Input(format!(
            "--sample {k}: the pixel has samples 0..{} (--spp {})",
            s.spp.max(1),
            s.spp.max(1)
        )));
    }
    let mut shown = Vec::new();
    for (x, y) in pixels {
        if x >= s.width || y >= s.height {
            return Err(Error::Input(format!(
                "--pixel {x},{y}: outside the {}×{} image",
                s.width, s.height
            )));
        }
        shown.push(inspect(&tracer, frame, x, y));
    }
    let about = About { scene: s.scene.clone(), model: plan.model_name.clone(), settings: s };
    let text = if r.json {
        json(&about, &shown, args.sample)
    } else {
        shown.iter().map(|p| text(&about, p, args.sample)).collect::<Vec<_>>().join("\n")
    };
    out.write_all(text.as_bytes()).map_err(|e| Error::Runtime(format!("stdout: {e}")))
}

/// Pixel `(x, y)` of `frame`, traced with a record.
pub fn inspect(tracer: &Tracer<'_>, frame: Frame, x: u32, y: u32) -> Inspected {
    let mut counts = RayCounts::default();
    let mut record = Record::tree();
    let value =
        tracer.pixel_recorded(x, y, frame, &mut counts, &mut ShadowCache::default(), &mut record);
    Inspected { x, y, value, record, counts }
}

/// What `--display window:inspect` does with a click on pixel `(x, y)`: prints its tree
/// (the text form) to standard error.
pub fn click_printer<'a>(
    tracer: &'a Tracer<'_>,
    s: &'a render::Settings,
) -> Box<dyn FnMut(u32, u32) + 'a> {
    Box::new(move |x, y| {
        if x >= s.width || y >= s.height {
            return;
        }
        if s.adaptive.is_some() || s.cone.is_some() {
            eprintln!("rta: pixel ({x}, {y}): --aa adaptive and --aa cone are not inspected (rta inspect says why)");
            return;
        }
        let frame = Frame { width: s.width, height: s.height, spp: s.spp, seed: s.seed };
        let p = inspect(tracer, frame, x, y);
        let about = About { scene: s.scene.clone(), model: s.model.clone(), settings: s };
        eprint!("{}", text(&about, &p, None));
    })
}

/// What the header of the output says about the render.
struct About<'a> {
    scene: String,
    model: String,
    settings: &'a render::Settings,
}

/// `X,Y` as a pixel.
fn parse_pixel(text: &str) -> Result<(u32, u32), Error> {
    let bad = || {
        Error::Input(format!(
            "--pixel \"{text}\": expected X,Y (column, row from the top left, from 0)"
        ))
    };
    let (x, y) = text.split_once(',').ok_or_else(bad)?;
    Ok((x.trim().parse().map_err(|_| bad())?, y.trim().parse().map_err(|_| bad())?))
}

/// The flags of `rta render` that only store or show the image: refused by name, since
/// `rta inspect` neither stores nor shows one.
fn refuse_image_flags(r: &RenderArgs) -> Result<(), Error> {
    use clap::Parser as _;
    let Ok(crate::cli::Cli { command: crate::cli::Command::Render(d), .. }) =
        crate::cli::Cli::try_parse_from(["rta", "render"])
    else {
        return Ok(());
    };
    let given: [(&str, bool); 22] = [
        ("--aov", r.aov.is_some()),
        ("--denoise", r.denoise),
        ("--output", r.output != d.output),
        ("--format", r.format.is_some()),
        ("--bit-depth", r.bit_depth != d.bit_depth),
        ("--alpha", r.alpha),
        ("--exposure", r.exposure != d.exposure),
        ("--encoding", format!("{:?}", r.encoding) != format!("{:?}", d.encoding)),
        ("--stats", r.stats),
        ("--threads", r.threads.is_some()),
        ("--checkpoint", r.checkpoint.is_some()),
        ("--resume", r.resume),
        ("--checkpoint-every", r.checkpoint_every != d.checkpoint_every),
        ("--write-partial", r.write_partial),
        ("--crop", r.crop.is_some()),
        ("--tile", r.tile.is_some()),
        ("--frames", r.frames.is_some()),
        ("--display", format!("{:?}", r.display) != format!("{:?}", d.display)),
        ("--wait", r.wait),
        ("--progressive", r.progressive),
        ("--screen", r.screen != d.screen || r.palette != d.palette),
        ("--dither", r.dither != d.dither),
    ];
    match given.iter().find(|(_, g)| *g) {
        Some((flag, _)) => Err(Error::Input(format!(
            "rta inspect: {flag} does not apply: inspect prints the ray tree of pixels and stores no image (it takes the flags that decide a pixel: size, samples, seed, depth, models, atmosphere, shading, frame)"
        ))),
        None => Ok(()),
    }
}

fn v3(v: glam::DVec3) -> String {
    format!("({}, {}, {})", short(v.x), short(v.y), short(v.z))
}

fn rgb(c: Rgb) -> String {
    format!("[{}, {}, {}]", short(c.x), short(c.y), short(c.z))
}

/// A number with 6 significant digits, for people.
fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let e = v.abs().log10().floor();
    if (-4.0..6.0).contains(&e) {
        let decimals = (5.0 - e).max(0.0) as usize;
        let s = format!("{v:.decimals$}");
        let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.') } else { &s };
        s.to_owned()
    } else {
        format!("{v:.5e}")
    }
}

/// The text form of one pixel.
fn text(about: &About<'_>, p: &Inspected, only: Option<u32>) -> String {
    let s = about.settings;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "pixel ({}, {}) of {} ({}×{}, {} spp, seed {}, depth {}), model {}: {}",
        p.x,
        p.y,
        about.scene,
        s.width,
        s.height,
        s.spp.max(1),
        s.seed,
        s.max_depth,
        about.model,
        rgb(p.value)
    );
    let layers = p.record.layers();
    let named: Vec<String> = Layer::ALL
        .iter()
        .zip(layers)
        .filter(|(_, v)| *v != Rgb::ZERO)
        .map(|(l, v)| format!("{} {}", l.name(), rgb(v)))
        .collect();
    let _ = writeln!(out, "layers: {}", named.join(", "));
    let _ = writeln!(out, "rays: {}", p.counts.total());
    for (k, sample) in p.record.samples.iter().enumerate() {
        if only.is_some_and(|o| o as usize != k) {
            continue;
        }
        let finite = if sample.finite { "" } else { " (not finite: counted as black)" };
        let _ = writeln!(out, "sample {k}: {}{finite}", rgb(sample.value));
        match sample.ray {
            Some(ray) => ray_text(&p.record, ray, 1, &mut out),
            None => {
                let _ = writeln!(out, "  outside the fisheye's circle: no ray, black");
            }
        }
    }
    out
}

/// Ray `n` of `record` and its subtree, indented `depth` steps.
fn ray_text(record: &Record, n: usize, depth: usize, out: &mut String) {
    let r = &record.rays[n];
    let pad = "  ".repeat(depth);
    let lamp = |l: Option<usize>| l.map(|l| format!(" lamp {l}")).unwrap_or_default();
    let weight =
        if r.weight != 1.0 { format!(", weight {}", short(r.weight)) } else { String::new() };
    let _ = writeln!(
        out,
        "{pad}{} ray, depth {}, from {} along {}{weight}",
        r.role.name(),
        r.depth,
        v3(r.origin),
        v3(r.dir)
    );
    if let Some(s) = r.shadow {
        let _ = writeln!(
            out,
            "{pad}  towards{} at t {}: S = {}",
            lamp(r.lamp),
            short(r.t_max.unwrap_or(0.0)),
            rgb(s)
        );
    }
    if let Some(h) = &r.hit {
        let object = match h.id {
            rta1::scene::HitId::Object(o) => format!("object {o} ({})", h.kind),
            rta1::scene::HitId::Triangle { object, triangle } => {
                format!("object {object} ({}), triangle {triangle}", h.kind)
            }
            _ => h.kind.to_owned(),
        };
        let eta = h.ior.map(|e| format!(", η {}", short(e))).unwrap_or_default();
        let _ = writeln!(
            out,
            "{pad}  hit {object} at t {}: point {}, normal {}, C {}{eta}",
            short(h.t),
            v3(h.point),
            v3(h.normal),
            rgb(h.colour)
        );
    }
    if let Some(stop) = r.stop {
        let _ = writeln!(out, "{pad}  stop: {}{}", stop.describe(), lamp(r.lamp));
    }
    let terms: Vec<_> = record.terms_of(n).collect();
    for t in &terms {
        let mut name = t.name.to_owned();
        if let Some(l) = t.lamp {
            let _ = write!(name, ", lamp {l}");
        }
        if let Some(v) = t.vertex {
            let _ = write!(name, ", vertex {v}");
        }
        let _ = writeln!(out, "{pad}  + {:<36} {:<13} {}", name, t.layer.name(), rgb(t.value));
    }
    if let Some(v) = r.value {
        let _ = writeln!(out, "{pad}  = {}", rgb(v));
    }
    for (c, _) in record.children_of(n) {
        ray_text(record, c, depth + 1, out);
    }
}

fn jrgb(c: Rgb) -> String {
    format!("[{},{},{}]", num(c.x), num(c.y), num(c.z))
}

fn jv3(v: glam::DVec3) -> String {
    format!("[{},{},{}]", num(v.x), num(v.y), num(v.z))
}

fn jopt<T>(v: Option<T>, f: impl Fn(T) -> String) -> String {
    v.map_or("null".to_owned(), f)
}

/// The JSON form of the inspected pixels (schema [`SCHEMA_JSON`]).
fn json(about: &About<'_>, pixels: &[Inspected], only: Option<u32>) -> String {
    let s = about.settings;
    let mut out = format!(
        "{{\"schema\":{},\"scene\":{},\"model\":{},\"width\":{},\"height\":{},\"spp\":{},\"seed\":{},\"max_depth\":{},\"pixels\":[",
        string(SCHEMA),
        string(&about.scene),
        string(&about.model),
        s.width,
        s.height,
        s.spp.max(1),
        s.seed,
        s.max_depth
    );
    for (k, p) in pixels.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        pixel_json(p, only, &mut out);
    }
    out.push_str("]}\n");
    out
}

fn pixel_json(p: &Inspected, only: Option<u32>, out: &mut String) {
    let f32s = p.value.to_array().map(render::to_f32);
    let layers: Vec<String> = Layer::ALL
        .iter()
        .zip(p.record.layers())
        .map(|(l, v)| format!("{}:{}", string(l.name()), jrgb(v)))
        .collect();
    let _ = write!(
        out,
        "{{\"x\":{},\"y\":{},\"value\":{},\"stored\":[{},{},{}],\"rays_traced\":{},\"layers\":{{{}}},\"samples\":[",
        p.x,
        p.y,
        jrgb(p.value),
        num(f64::from(f32s[0])),
        num(f64::from(f32s[1])),
        num(f64::from(f32s[2])),
        p.counts.total(),
        layers.join(",")
    );
    let record = &p.record;
    let samples: Vec<String> = record
        .samples
        .iter()
        .enumerate()
        .filter(|(k, _)| only.is_none_or(|o| o as usize == *k))
        .map(|(k, s)| {
            format!(
                "{{\"index\":{k},\"value\":{},\"finite\":{},\"ray\":{}}}",
                jrgb(s.value),
                s.finite,
                jopt(s.ray, |r| r.to_string())
            )
        })
        .collect();
    out.push_str(&samples.join(","));
    out.push_str("],\"rays\":[");
    // With --sample, the rays of that sample's tree only (ids stay the record's).
    let shown = only.map(|k| record.samples.get(k as usize).and_then(|s| s.ray));
    let root = |mut n: usize| {
        while let Some(p) = record.rays[n].parent {
            n = p;
        }
        n
    };
    let rays: Vec<String> = record
        .rays
        .iter()
        .enumerate()
        .filter(|(n, _)| shown.is_none_or(|s| s == Some(root(*n))))
        .map(|(n, r)| ray_json(record, n, r))
        .collect();
    out.push_str(&rays.join(","));
    out.push_str("]}");
}

fn ray_json(record: &Record, n: usize, r: &rta1::trace::record::RayRecord) -> String {
    let hit = jopt(r.hit.as_ref(), |h| {
        let (object, triangle) = match h.id {
            rta1::scene::HitId::Object(o) => (Some(o), None),
            rta1::scene::HitId::Triangle { object, triangle } => (Some(object), Some(triangle)),
            _ => (None, None),
        };
        format!(
            "{{\"object\":{},\"triangle\":{},\"kind\":{},\"t\":{},\"point\":{},\"normal\":{},\"colour\":{},\"ior\":{}}}",
            jopt(object, |o| o.to_string()),
            jopt(triangle, |t| t.to_string()),
            string(h.kind),
            num(h.t),
            jv3(h.point),
            jv3(h.normal),
            jrgb(h.colour),
            jopt(h.ior, num)
        )
    });
    let terms: Vec<String> = record
        .terms_of(n)
        .map(|t| {
            format!(
                "{{\"name\":{},\"layer\":{},\"lamp\":{},\"vertex\":{},\"value\":{}}}",
                string(t.name),
                string(t.layer.name()),
                jopt(t.lamp, |l| l.to_string()),
                jopt(t.vertex, |v| v.to_string()),
                jrgb(t.value)
            )
        })
        .collect();
    format!(
        "{{\"id\":{n},\"parent\":{},\"role\":{},\"depth\":{},\"origin\":{},\"dir\":{},\"weight\":{},\"hit\":{hit},\"lamp\":{},\"t_max\":{},\"shadow\":{},\"stop\":{},\"stop_text\":{},\"value\":{},\"terms\":[{}]}}",
        jopt(r.parent, |p| p.to_string()),
        string(r.role.name()),
        r.depth,
        jv3(r.origin),
        jv3(r.dir),
        num(r.weight),
        jopt(r.lamp, |l| l.to_string()),
        jopt(r.t_max, num),
        jopt(r.shadow, jrgb),
        jopt(r.stop, |s| string(s.key())),
        jopt(r.stop, |s| string(&s.describe())),
        jopt(r.value, jrgb),
        terms.join(",")
    )
}
