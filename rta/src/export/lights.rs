//! The twins of the lights of [`rta1::scene::lights`] and of emissive materials, for both
//! exporters. Units follow [`rta1::scene::lights`]: a lamp-unit intensity `I` is a radiant
//! intensity `π I`.
//!
//! | rta | Mitsuba 3 | POV-Ray 3.7 |
//! |---|---|---|
//! | quad light, radiance L | `rectangle` (black `diffuse`) with an `area` emitter of radiance L | `area_light` over the quad, 5 × 5 point lights of total colour `L A/π ÷ 2` (the lamps' `fade_power 2` halving), `looks_like` a polygon showing L |
//! | disc light, radiance L | `disk` (black `diffuse`) with an `area` emitter of radiance L | `area_light … circular orient` of the disc's diameter, as the quad; `looks_like` a disc |
//! | spot light, intensity I, cones θi, θo | `spot`, intensity `π I`, `beam_width` θi, `cutoff_angle` θo (Mitsuba's falloff is linear in the angle, rta's a smoothstep in the cosine: the twins differ between the cones) | `spotlight`, colour `I/2`, `radius` θi, `falloff` θo, `tightness 0` (POV-Ray's smoothstep, as rta's) |
//! | emission L of a material | an `area` emitter of radiance L in the shape | `finish { emission L }`: it glows but lights nothing (POV-Ray's lights are its light sources) |
//!
//! POV-Ray's area lights are grids of isotropic point lights, not Lambertian emitters:
//! their light is right on the quad's axis and too strong sideways by `1/cos θe`.

use glam::DVec3;
use rta1::sampling::warps::basis;
use rta1::scene::lights::Light;
use rta1::Rgb;
use std::f64::consts::PI;
use std::fmt::Write as _;

/// A unit vector not parallel to `d`, for a `lookat` up.
fn up_for(d: DVec3) -> DVec3 {
    if d.z.abs() < 0.9 {
        DVec3::Z
    } else {
        DVec3::Y
    }
}

/// The Mitsuba elements of the lights.
pub fn mitsuba(x: &mut String, lights: &[Light]) {
    let v3 = super::mitsuba::v3;
    let black = "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0\"/></bsdf>";
    let area = |l: Rgb| {
        format!(
            "{black}<emitter type=\"area\"><rgb name=\"radiance\" value=\"{}\"/></emitter>",
            v3(l)
        )
    };
    for l in lights {
        match l {
            Light::Quad(q) => {
                // Mitsuba's rectangle is [−1, 1]² of z = 0 facing +z.
                let n = q.edge1.cross(q.edge2).normalize_or_zero();
                let axes = [0.5 * q.edge1, 0.5 * q.edge2, n];
                super::mitsuba::shape_at(x, "rectangle", axes, q.centre(), &area(q.radiance));
            }
            Light::Disc(d) => {
                let (t, b) = basis(d.normal);
                let axes = [d.radius * t, d.radius * b, d.normal];
                super::mitsuba::shape_at(x, "disk", axes, d.centre, &area(d.radiance));
            }
            Light::Spot(s) => {
                let _ = writeln!(x, "  <emitter type=\"spot\"><transform name=\"to_world\"><lookat origin=\"{}\" target=\"{}\" up=\"{}\"/></transform><rgb name=\"intensity\" value=\"{}\"/><float name=\"cutoff_angle\" value=\"{}\"/><float name=\"beam_width\" value=\"{}\"/></emitter>",
                    v3(s.position), v3(s.position + s.axis), v3(up_for(s.axis)), v3(PI * s.intensity), s.outer, s.inner);
            }
            Light::Sphere(_) => {}
        }
    }
}

/// The area emitter a shape of emission `e` carries in Mitsuba ("" for none).
pub fn mitsuba_emission(e: Option<Rgb>) -> String {
    match e {
        Some(l) if l.max_element() > 0.0 => format!(
            "<emitter type=\"area\"><rgb name=\"radiance\" value=\"{}\"/></emitter>",
            super::mitsuba::v3(l)
        ),
        _ => String::new(),
    }
}

/// The POV-Ray `light_source`s of the lights.
pub fn povray(out: &mut String, lights: &[Light]) {
    use super::povray::{num, rgb, vec};
    let glow = |l: Rgb| {
        format!("pigment {{ {} }} finish {{ ambient 0 diffuse 0 emission 1 }} no_shadow", rgb(l))
    };
    for l in lights {
        let _ = match l {
            Light::Quad(q) => {
                let c = q.centre();
                let corners = [q.corner, q.corner + q.edge1, q.corner + q.edge1 + q.edge2, q.corner + q.edge2];
                let pts: Vec<String> = corners.iter().chain(&corners[..1]).map(|&p| vec(p - c)).collect();
                writeln!(
                    out,
                    "light_source {{ {} {} area_light {}, {}, 5, 5 adaptive 1 fade_distance 1 fade_power 2 looks_like {{ polygon {{ 5, {} {} }} }} }}",
                    vec(c),
                    rgb(q.radiance * (q.area() / PI / 2.0)),
                    vec(q.edge1),
                    vec(q.edge2),
                    pts.join(", "),
                    glow(q.radiance)
                )
            }
            Light::Disc(d) => {
                let (t, b) = basis(d.normal);
                writeln!(
                    out,
                    "light_source {{ {} {} area_light {}, {}, 5, 5 circular orient adaptive 1 fade_distance 1 fade_power 2 looks_like {{ disc {{ 0, {}, {} {} }} }} }}",
                    vec(d.centre),
                    rgb(d.radiance * (d.area() / PI / 2.0)),
                    vec(2.0 * d.radius * t),
                    vec(2.0 * d.radius * b),
                    vec(d.normal),
                    num(d.radius),
                    glow(d.radiance)
                )
            }
            Light::Spot(s) => writeln!(
                out,
                "light_source {{ {} {} spotlight point_at {} radius {} falloff {} tightness 0 fade_distance 1 fade_power 2 }}",
                vec(s.position),
                rgb(s.intensity / 2.0),
                vec(s.position + s.axis),
                num(s.inner),
                num(s.outer)
            ),
            Light::Sphere(_) => Ok(()),
        };
    }
}

/// A POV-Ray finish with `emission` added for a material of emission `e`.
pub fn povray_emission(look: String, e: Option<Rgb>) -> String {
    match e {
        Some(l) if l.max_element() > 0.0 => {
            look.replacen("finish {", &format!("finish {{ emission {}", super::povray::rgb(l)), 1)
        }
        _ => look,
    }
}
