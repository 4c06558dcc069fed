//! The POV-Ray 3.7 twin of a scene: same camera, primitives, floor, lamps, sky,
//! recursion depth and sampling, so that both renderers do the same work.
//!
//! **Axes.** rta's world is right-handed with z up; POV-Ray's is left-handed with y up.
//! Swapping y and z, `(x, y, z) ↦ ⟨x, z, y⟩`, is a reflection: it turns one handedness
//! into the other, keeps every distance and angle, and sends rta's up (z) to POV-Ray's
//! up (y). The image is therefore the same, not mirrored.
//!
//! **Camera.** The thesis camera's image plane is one unit tall at distance `df` along
//! the view direction (vertical fov `2·atan(1/(2·df))`), with right vector `u` and up
//! vector `v` (rta1::camera). POV-Ray's perspective camera takes exactly these vectors:
//! `direction` = `df·DIRVISION`, `up` = `v` (length 1: the plane is one unit tall),
//! `right` = `u · image_width/image_height` (square pixels; a wider image sees more).
//! The other projections have POV-Ray cameras of the same construction: `orthographic`
//! with `up` = `h·v` and `right` = `h·u · image_width/image_height` (a view `h` tall),
//! `spherical angle 360 180` for the panorama (longitude along `right`, latitude along
//! `up`, the centre along `direction`), and `fisheye angle fov` with `up` = `v` and
//! `right` = `u · image_width/image_height`: POV-Ray scales the image's half-sides by
//! these lengths, so its image circle is as tall as the image, as rta's, and outside
//! it traces no ray (black).
//!
//! **Primitives.** Spheres are spheres; an axis-aligned ellipsoid is a unit sphere
//! scaled by its radii; the infinite z cylinder is a POV-Ray `quadric`
//! `(x−cx)² + (z−cz)² − r² = 0` (infinite, like rta's, so the intersection work matches).
//! The floor is the plane y = 0 with a unit `checker` whose first colour is on squares
//! with `⌊x⌋ + ⌊y⌋` even, as in rta1::primitives::floor. A triangle mesh is a `mesh2` with its
//! vertices and triangles, and its vertex normals unless the scene's shading is flat or a
//! vertex has none ([`super::smooth_normals`])
//! (POV-Ray then interpolates them across each triangle, as rta's Phong shading does).
//!
//! **Textures.** A material's solid texture is POV-Ray's pattern of the same name
//! (`checker`, `marble`, `wood`, `granite`, with `turbulence` for marble and wood) and the
//! colour map `[0 C₁] [1 C₂]`, scaled by its size and mapped by the axis swap so that
//! POV-Ray evaluates it at rta's coordinates; a placed shape's `matrix` follows its pigment,
//! so the pattern moves with the object, as rta's does. The checker is the same image
//! (`tests/povray_twins.rs`); the noise patterns differ in their noise (rta1::texture).
//!
//! **Work.** `max_trace_level` = `--max-depth` (POV-Ray's level 1 already traces one
//! mirror bounce, as rta's depth 1 does; POV-Ray's minimum is 1), `adc_bailout 0` (rta
//! never stops a ray because its weight is small), and fixed n × n supersampling
//! `+AM1 +A0.0 +R<n>` for `spp = n²` (POV-Ray's method 1 also traces one ray per pixel
//! corner first, ~1 + n² camera rays per pixel). Shadow rays pass through transparent
//! objects, filtered by their colour, in both.
//!
//! **Light.** The illumination models differ, and no attempt is made to match pixels:
//! lamps are point lights with `fade_power 2` (POV-Ray's `2/(1 + d²)` ≈ rta's `1/d²`,
//! hence the halved colour), the ambient light is `ambient_light`, mirrors reflect with
//! their colour, glass filters 1 − 0.1 of the light (the thesis model's
//! `glass_ks = 0.1`), and highlight surfaces get a Phong highlight. The sky is the
//! thesis's gradient `mix(horizon, zenith, clamp(d·ZENITH, 0, 1))`.

use super::Work;
use glam::DVec3;
use rta1::camera::{Camera, Projection};
use rta1::primitives::Primitive;
use rta1::scene::material::{Material, Surface};
use rta1::scene::Scene;
use rta1::texture::Pattern;
use rta1::Rgb;
use std::fmt::Write as _;

/// The POV-Ray scene text for `scene` rendered as `work` says.
pub fn write(scene: &Scene, work: &Work) -> String {
    let mut out = String::new();
    let n = grid(work.spp);
    let aa = if work.spp > 1 { format!(" +AM1 +A0.0 +R{n} -J") } else { " -A".to_owned() };
    let _ =
        writeln!(out, "// POV-Ray 3.7 twin of an rta scene, written by `rta export --to povray`.");
    let image = std::path::Path::new(&work.file).with_extension("png");
    let _ = writeln!(
        out,
        "// Render: povray +I{} +O{} +W{} +H{}{aa} -D   (the size `rta export` was given with --width/--height)",
        work.file,
        image.display(),
        work.width,
        work.height
    );
    if work.spp > 1 && n * n != work.spp {
        let _ = writeln!(
            out,
            "// (rta's {} samples per pixel are not a square; POV-Ray uses the nearest n × n = {})",
            work.spp,
            n * n
        );
    }
    let _ = writeln!(
        out,
        "// Axes: rta (x, y, z), z up, right-handed = POV-Ray <x, z, y>, y up, left-handed."
    );
    let _ = writeln!(out, "#version 3.7;");
    let _ = writeln!(
        out,
        "global_settings {{ assumed_gamma 1.0 max_trace_level {} adc_bailout 0 ambient_light {} }}",
        work.max_depth.max(1),
        rgb(scene.ambient)
    );
    let _ = writeln!(out, "{}", camera(&scene.camera));
    let sky = &scene.sky;
    let _ = writeln!(
        out,
        "sky_sphere {{ pigment {{ function {{ max(0, min(1, y)) }} color_map {{ [0 {}] [1 {}] }} }} }}",
        rgb(sky.horizon),
        rgb(sky.zenith)
    );
    for l in &scene.lamps {
        let _ = write!(
            out,
            "light_source {{ {} {} fade_distance 1 fade_power 2",
            vec(l.position),
            rgb(l.colour / 2.0)
        );
        if l.radius > 0.0 {
            let _ = write!(
                out,
                " looks_like {{ sphere {{ 0, {} pigment {{ {} }} finish {{ ambient 0 emission 1 diffuse 0 }} no_shadow }} }}",
                num(l.radius),
                rgb(l.glow())
            );
        }
        let _ = writeln!(out, " }}");
    }
    super::lights::povray(&mut out, &scene.lights);
    if let Some(f) = &scene.floor {
        let _ = writeln!(
            out,
            "plane {{ y, 0 pigment {{ checker {}, {} }} finish {{ ambient 1 diffuse 1 }} }}",
            rgb(f.colour1),
            rgb(f.colour2)
        );
    }
    for o in &scene.objects {
        let m = &o.material;
        let look = super::lights::povray_emission(material(m), m.params.emission);
        let _ = match &o.shape {
            Primitive::Cuboid(_)
            | Primitive::Disc(_)
            | Primitive::Torus(_)
            | Primitive::Cone(_)
            | Primitive::Csg(_)
            | Primitive::Framed(_) => writeln!(out, "{}", solid(&o.shape, &look)),
            Primitive::Sphere(s) => {
                writeln!(out, "sphere {{ {}, {} {look} }}", vec(s.centre), num(s.radius))
            }
            Primitive::Ellipsoid(e) => writeln!(
                out,
                "sphere {{ 0, 1 scale {} translate {} {look} }}",
                vec(e.radii),
                vec(e.centre)
            ),
            Primitive::Cylinder(cy) => {
                // (x − cx)² + (z − cz)² − r² in POV-Ray's axes, where rta's (x, y) is <x, z>.
                let (cx, cz, r) = (cy.centre.x, cy.centre.y, cy.radius);
                writeln!(
                    out,
                    "quadric {{ <1, 0, 1>, <0, 0, 0>, <{}, 0, {}>, {} {look} }}",
                    num(-2.0 * cx),
                    num(-2.0 * cz),
                    num(cx * cx + cz * cz - r * r)
                )
            }
            Primitive::Plane(p) => writeln!(
                out,
                "plane {{ {}, {} {look} }}",
                vec(p.normal),
                num(p.normal.dot(p.point))
            ),
            Primitive::CappedCylinder(c) => {
                let (a, b) = (
                    DVec3::new(c.centre.x, c.centre.y, c.z0),
                    DVec3::new(c.centre.x, c.centre.y, c.z1),
                );
                let open = if c.caps { "" } else { " open" };
                writeln!(
                    out,
                    "cylinder {{ {}, {}, {}{open} {look} }}",
                    vec(a),
                    vec(b),
                    num(c.radius)
                )
            }
            Primitive::Mesh(m) => match scene.meshes.get(*m as usize) {
                Some(mesh) => {
                    let positions = mesh.positions();
                    let _ = writeln!(out, "mesh2 {{ vertex_vectors {{ {}", positions.len());
                    for &p in &positions {
                        let _ = writeln!(out, "  {}", vec(p));
                    }
                    // Smooth shading (rta's Phong and Gouraud) needs the vertex normals.
                    if let Some(normals) = super::smooth_normals(work.shading, mesh) {
                        let _ = writeln!(out, "}} normal_vectors {{ {}", normals.len());
                        for n in normals {
                            let _ = writeln!(out, "  {}", vec(n));
                        }
                    }
                    let _ = writeln!(out, "}} face_indices {{ {}", mesh.triangles().len());
                    for t in mesh.triangles() {
                        let _ = writeln!(out, "  <{}, {}, {}>", t[0], t[1], t[2]);
                    }
                    writeln!(out, "}} {look} }}")
                }
                None => Ok(()),
            },
        };
    }
    out
}

/// The side n of the n × n grid POV-Ray uses for `spp` samples.
pub fn grid(spp: u32) -> u32 {
    (f64::from(spp.max(1)).sqrt().round() as u32).max(1)
}

/// Pigment, finish and interior of a material (the thesis model's weights).
fn material(m: &Material) -> String {
    let c = m.colour;
    let p = |paint: &dyn Fn(Rgb) -> String| pigment(m, paint);
    match m.surface {
        Surface::Diffuse => format!("pigment {{ {} }} finish {{ ambient 1 diffuse 1 }}", p(&rgb)),
        Surface::Mirror => format!("pigment {{ {} }} finish {{ ambient 0 diffuse 0 reflection {{ {} }} }}", p(&rgb), rgb(c)),
        Surface::Highlight => {
            format!("pigment {{ {} }} finish {{ ambient 1 diffuse 1 phong 1 phong_size 60 }}", p(&rgb))
        }
        Surface::Mixed { ks, kd } => format!(
            "pigment {{ {} }} finish {{ ambient {} diffuse {} reflection {{ {} }} }}",
            p(&rgb),
            num(kd),
            num(kd),
            rgb(c * ks)
        ),
        Surface::Transparent { ior } => format!(
            "pigment {{ {} }} finish {{ ambient 0 diffuse 0 reflection {{ {} }} phong 1 phong_size 60 }} interior {{ ior {} }}",
            p(&|c: Rgb| format!("rgbf <{}, {}, {}, 0.9>", num(c.x), num(c.y), num(c.z))),
            rgb(c * 0.1),
            num(ior)
        ),
    }
}

/// The inside of a material's `pigment { … }`: its colour painted by `paint`, or its
/// texture as POV-Ray's pattern of the same name with the colour map `[0 C₁] [1 C₂]`, the
/// pattern scaled by the size and then mapped by the axis swap, so that POV-Ray evaluates
/// it at the rta coordinates `P / size` (rta1::texture), in the object's own space (the
/// object's `matrix` follows the pigment, so it moves the pattern too).
fn pigment(m: &Material, paint: &dyn Fn(Rgb) -> String) -> String {
    let Some(t) = &m.texture else { return paint(m.colour) };
    let (a, b) = (paint(m.colour), paint(t.colour));
    let pattern = match t.pattern {
        Pattern::Checker => format!("checker {a}, {b}"),
        other => {
            let turb = if t.turbulence == 0.0 {
                String::new()
            } else {
                format!(" turbulence {}", num(t.turbulence))
            };
            format!("{}{turb} color_map {{ [0 {a}] [1 {b}] }}", other.name())
        }
    };
    format!("{pattern} scale {} matrix <1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 0>", num(t.size))
}

/// An rta point or direction in POV-Ray's axes.
/// The POV-Ray object of a shape other than a mesh, with `look` (its material, or
/// nothing for a CSG operand) inside its braces: the shapes with a frame are written in
/// their local form and placed by a `matrix` after the look (so it moves a texture too) (its rows the images of POV-Ray's x, y, z
/// and the translation, all through the axis swap); CSG nodes by their POV-Ray names.
pub(super) fn solid(p: &Primitive, look: &str) -> String {
    let m = |f: &rta1::primitives::frame::Frame| {
        let w = f.to_world();
        let rows = [w.matrix3.x_axis, w.matrix3.z_axis, w.matrix3.y_axis, w.translation];
        let cells: Vec<String> =
            rows.iter().map(|r| vec(*r)[1..].trim_end_matches('>').to_owned()).collect();
        format!("matrix <{}>", cells.join(", "))
    };
    match p {
        Primitive::Sphere(s) => format!("sphere {{ {}, {} {look} }}", vec(s.centre), num(s.radius)),
        Primitive::Ellipsoid(e) => {
            format!("sphere {{ 0, 1 scale {} translate {} {look} }}", vec(e.radii), vec(e.centre))
        }
        Primitive::Cylinder(cy) => {
            let (cx, cz, r) = (cy.centre.x, cy.centre.y, cy.radius);
            format!(
                "quadric {{ <1, 0, 1>, <0, 0, 0>, <{}, 0, {}>, {} {look} }}",
                num(-2.0 * cx),
                num(-2.0 * cz),
                num(cx * cx + cz * cz - r * r)
            )
        }
        Primitive::Plane(q) => {
            format!("plane {{ {}, {} {look} }}", vec(q.normal), num(q.normal.dot(q.point)))
        }
        Primitive::CappedCylinder(c) => {
            let a = DVec3::new(c.centre.x, c.centre.y, c.z0);
            let b = DVec3::new(c.centre.x, c.centre.y, c.z1);
            let open = if c.caps { "" } else { " open" };
            format!("cylinder {{ {}, {}, {}{open} {look} }}", vec(a), vec(b), num(c.radius))
        }
        Primitive::Cuboid(b) => {
            format!("box {{ {}, {} {look} {} }}", vec(b.lo), vec(b.hi), m(&b.frame))
        }
        Primitive::Disc(d) => {
            format!("disc {{ <0, 0, 0>, <0, 1, 0>, {} {look} {} }}", num(d.radius), m(&d.frame))
        }
        Primitive::Torus(t) => {
            format!("torus {{ {}, {} {look} {} }}", num(t.major), num(t.minor), m(&t.frame))
        }
        Primitive::Cone(c) => format!(
            "cone {{ <0, 0, 0>, {}, <0, {}, 0>, {}{} {look} {} }}",
            num(c.r0),
            num(c.height),
            num(c.r1),
            if c.caps { "" } else { " open" },
            m(&c.frame)
        ),
        Primitive::Csg(c) => {
            let inner: Vec<String> = c.children.iter().map(|k| solid(k, "")).collect();
            format!("{} {{ {} {look} }}", c.op.name(), inner.join(" "))
        }
        Primitive::Framed(f) => {
            format!("object {{ {} {look} {} }}", solid(&f.inner, ""), m(&f.frame))
        }
        // Meshes are written by the caller (they need the scene's mesh list) and are
        // never CSG operands.
        Primitive::Mesh(_) => String::new(),
    }
}

pub(super) fn vec(p: DVec3) -> String {
    format!("<{}, {}, {}>", num(p.x), num(p.z), num(p.y))
}

pub(super) fn rgb(c: Rgb) -> String {
    format!("rgb <{}, {}, {}>", num(c.x), num(c.y), num(c.z))
}

/// A number POV-Ray parses back to the same f64 (Rust's shortest round-trip form; POV-Ray
/// reads exponents but not `inf`/`NaN`, which a loaded scene never holds).
pub(super) fn num(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains('e') {
        s
    } else {
        s.trim_end_matches(".0").to_owned()
    }
}

/// The POV-Ray camera of `c` (see the module docs).
fn camera(c: &Camera) -> String {
    let (eye, aspect) = (vec(c.eye), "*image_width/image_height");
    match c.projection {
        Projection::Perspective => format!(
            "camera {{ perspective location {eye} direction {} up {} right {}{aspect} }}",
            vec(c.dir * c.focal),
            vec(c.v),
            vec(c.u)
        ),
        Projection::Orthographic { height } => format!(
            "camera {{ orthographic location {eye} direction {} up {} right {}{aspect} }}",
            vec(c.dir),
            vec(c.v * height),
            vec(c.u * height)
        ),
        Projection::Panorama => format!(
            "camera {{ spherical location {eye} direction {} up {} right {} angle 360 180 }}",
            vec(c.dir),
            vec(c.v),
            vec(c.u)
        ),
        Projection::Fisheye { fov } => format!(
            "camera {{ fisheye location {eye} direction {} up {} right {}{aspect} angle {} }}",
            vec(c.dir),
            vec(c.v),
            vec(c.u),
            num(fov)
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rta_axes_map_to_povray_axes_by_swapping_y_and_z() {
        assert_eq!(vec(DVec3::new(1.0, 2.0, 3.0)), "<1, 3, 2>");
    }

    #[test]
    fn numbers_round_trip() {
        for x in [0.1, -2.5e-16, 1e300, 3.0, 1.0 / 3.0] {
            assert_eq!(num(x).parse::<f64>().ok(), Some(x));
        }
    }

    #[test]
    fn the_sampling_grid_is_the_square_root_of_spp() {
        assert_eq!((grid(1), grid(4), grid(9), grid(5)), (1, 2, 3, 2));
    }
}
