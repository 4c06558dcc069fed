//! Lights beyond lamps against closed forms: an emissive sphere alone lights a plane
//! with the irradiance `π L (r/d)² cos θ`; a spot light's cone edge lands at
//! `h tan θouter`; a quad light's irradiance is its form factor's (`rta1::scene::lights`).

use glam::DVec3;
use rta1::camera::Camera;
use rta1::illum::create;
use rta1::primitives::plane::Plane;
use rta1::primitives::quadric::Sphere;
use rta1::primitives::Primitive;
use rta1::scene::lights::{Light, Quad, Spot};
use rta1::scene::material::{Material, Params, Surface};
use rta1::scene::{Object, Scene};
use rta1::trace::{Frame, RayCounts, Tracer};

const L: f64 = 4.0;
const ALBEDO: f64 = 0.8;

/// A white plane z = 0 and, above it, a black sphere that emits `L`: nothing else
/// (black sky, no lamps).
fn emissive_sphere_scene() -> (Scene, Sphere) {
    // Large and near, so that BSDF sampling finds it often and the two strategies'
    // weights are both far from 0 (r/d up to 0.75); its bottom is above the plane, so
    // every point of the plane sees the whole sphere above its horizon.
    let sphere = Sphere { centre: DVec3::new(0.0, 0.0, 2.0), radius: 1.5 };
    let plane = Object {
        shape: Primitive::Plane(Plane { point: DVec3::ZERO, normal: DVec3::Z }),
        material: Material { colour: DVec3::splat(ALBEDO), ..Material::default() },
        ..Object::default()
    };
    let glowing = Object {
        shape: Primitive::Sphere(sphere),
        material: Material {
            colour: DVec3::ZERO,
            surface: Surface::Diffuse,
            params: Params { emission: Some(DVec3::splat(L)), ..Params::default() },
            texture: None,
        },
        ..Object::default()
    };
    let camera = Camera::thesis(DVec3::new(0.0, -7.0, 3.0), DVec3::new(0.0, 1.0, -0.45), 1.0);
    (Scene { camera, objects: vec![plane, glowing], ..Scene::default() }, sphere)
}

/// The radiance of the plane seen through the point (px, py) of the image, from the
/// closed form `ρ/π · π L (r/d)² cos θ`, or `None` where the ray misses the plane or
/// meets the sphere first.
fn plane_radiance(scene: &Scene, s: &Sphere, px: f64, py: f64, nx: u32, ny: u32) -> Option<f64> {
    let ray = scene.camera.ray(px, py, nx, ny);
    if ray.dir.z >= 0.0 {
        return None;
    }
    let f = ray.origin - s.centre;
    let (b, c) = (f.dot(ray.dir), f.dot(f) - s.radius * s.radius);
    if b * b - c >= 0.0 {
        return None;
    }
    let p = ray.at(-ray.origin.z / ray.dir.z);
    let to = s.centre - p;
    let d2 = to.length_squared();
    Some(ALBEDO * L * s.radius * s.radius / d2 * (to.z / d2.sqrt()))
}

/// Under `pathtrace`, the plane's radiance averaged over each of a set of pixels matches
/// the closed form (averaged over the same pixel) within Monte Carlo tolerance; under the
/// thesis model, which sees the sphere as a lamp of intensity `L r²` at its centre, it
/// matches to rounding; under both, a pixel on the sphere shows `L`.
#[test]
fn an_emissive_sphere_alone_lights_a_plane_with_the_closed_form_irradiance() {
    let (scene, sphere) = emissive_sphere_scene();
    let (nx, ny) = (48u32, 36u32);
    let pixels: Vec<(u32, u32)> =
        (0..6).flat_map(|a| (0..4).map(move |b| (4 + 8 * a, 23 + 4 * b))).collect();
    for (name, spp, tolerance) in [("pathtrace", 1024, 2e-3), ("thesis", 1, 1e-9)] {
        let model = create(name).unwrap_or_else(|e| panic!("{e}"));
        let tracer = Tracer::new(&scene, model.as_ref(), 5);
        let mut counts = RayCounts::default();
        let mut checked = 0;
        for &(i, j) in &pixels {
            // The closed form averaged over the pixel on an 8 × 8 grid (the thesis model
            // traces the pixel's centre only).
            let want = if spp == 1 {
                plane_radiance(&scene, &sphere, f64::from(i) + 0.5, f64::from(j) + 0.5, nx, ny)
            } else {
                let pts: Option<Vec<f64>> = (0..64)
                    .map(|k| {
                        let (dx, dy) =
                            ((f64::from(k % 8) + 0.5) / 8.0, (f64::from(k / 8) + 0.5) / 8.0);
                        plane_radiance(
                            &scene,
                            &sphere,
                            f64::from(i) + dx,
                            f64::from(j) + dy,
                            nx,
                            ny,
                        )
                    })
                    .collect();
                pts.map(|v| v.iter().sum::<f64>() / 64.0)
            };
            let Some(want) = want else { continue };
            checked += 1;
            let got =
                tracer.pixel(i, j, Frame { width: nx, height: ny, spp, seed: 7 }, &mut counts);
            for c in got.to_array() {
                assert!(
                    (c - want).abs() <= tolerance * want,
                    "{name}: pixel ({i}, {j}) is {c}, the closed form {want}"
                );
            }
        }
        assert!(checked >= 12, "{name}: only {checked} probe pixels see the plane");
        // A pixel through the sphere's centre shows its emission (its own colour is black).
        let on = scene.camera.ray(24.5, 8.5, nx, ny);
        assert!(sphere_hit(&on, &sphere), "the probe pixel must see the sphere");
        let glow =
            tracer.pixel(24, 8, Frame { width: nx, height: ny, spp: 4, seed: 7 }, &mut counts);
        assert_eq!(glow, DVec3::splat(L), "{name}: the sphere seen directly");
    }
}

fn sphere_hit(ray: &rta1::ray::Ray, s: &Sphere) -> bool {
    let f = ray.origin - s.centre;
    let b = f.dot(ray.dir);
    b * b - (f.dot(f) - s.radius * s.radius) >= 0.0
}

/// A spot light 3 units above a white plane, pointing down, with a hard edge at 25°: the
/// lit disc's edge in the image is where the camera ray meets the plane at
/// `3 tan 25°` from the axis, within one pixel, under both a lamp model and `pathtrace`.
#[test]
fn a_spot_lights_the_disc_of_its_cone_and_its_edge_lands_within_one_pixel() {
    let h = 3.0;
    let outer: f64 = 25.0;
    let spot = Spot {
        position: DVec3::new(0.0, 0.0, h),
        axis: -DVec3::Z,
        intensity: DVec3::splat(9.0),
        inner: 15.0,
        outer,
    };
    let plane = Object {
        shape: Primitive::Plane(Plane { point: DVec3::ZERO, normal: DVec3::Z }),
        material: Material { colour: DVec3::splat(ALBEDO), ..Material::default() },
        ..Object::default()
    };
    let camera = Camera::thesis(DVec3::new(0.0, -6.0, 6.0), DVec3::new(0.0, 1.0, -1.0), 1.2);
    let scene =
        Scene { camera, objects: vec![plane], lights: vec![Light::Spot(spot)], ..Scene::default() };
    let (nx, ny) = (160u32, 120u32);
    let j = ny / 2;
    let radius = h * outer.to_radians().tan();
    // The closed form: the first column right of the centre whose ray meets the plane
    // outside the lit disc.
    let distance_from_axis = |i: u32| {
        let ray = scene.camera.ray(f64::from(i) + 0.5, f64::from(j) + 0.5, nx, ny);
        let p = ray.at(-ray.origin.z / ray.dir.z);
        (p.x * p.x + p.y * p.y).sqrt()
    };
    let want = (nx / 2..nx)
        .find(|&i| distance_from_axis(i) >= radius)
        .unwrap_or_else(|| panic!("edge in view"));
    for name in ["phong", "pathtrace"] {
        let model = create(name).unwrap_or_else(|e| panic!("{e}"));
        let tracer = Tracer::new(&scene, model.as_ref(), 5);
        let mut counts = RayCounts::default();
        let lit = |i: u32, counts: &mut RayCounts| {
            tracer.pixel(i, j, Frame { width: nx, height: ny, spp: 1, seed: 3 }, counts).x > 0.0
        };
        assert!(lit(nx / 2, &mut counts), "{name}: the centre is lit");
        let got = (nx / 2..nx)
            .find(|&i| !lit(i, &mut counts))
            .unwrap_or_else(|| panic!("an unlit column"));
        assert!(got.abs_diff(want) <= 1, "{name}: edge at column {got}, closed form {want}");
        // Inside the inner cone the falloff is 1: the thesis term I cos θ / d² · C.
        let centre = tracer
            .pixel(nx / 2, j, Frame { width: nx, height: ny, spp: 1, seed: 3 }, &mut counts)
            .x;
        let ray = scene.camera.ray(f64::from(nx / 2) + 0.5, f64::from(j) + 0.5, nx, ny);
        let p = ray.at(-ray.origin.z / ray.dir.z);
        let to = spot.position - p;
        let expect = ALBEDO * 9.0 * (to.z / to.length()) / to.length_squared();
        assert!((centre - expect).abs() < 1e-9 * expect, "{name}: centre {centre} vs {expect}");
    }
}

/// A unit quad light facing down at height 1 over a white plane: the radiance of the
/// plane point under its centre is `ρ L F` with F the form factor of cornell-box.md §8.5
/// (four 0.5 × 0.5 corner rectangles), under `pathtrace`; the lamp models see it as a
/// lamp of intensity `L A/π` at its centre.
#[test]
fn a_quad_light_gives_the_form_factor_irradiance() {
    let quad = Quad {
        corner: DVec3::new(-0.5, -0.5, 1.0),
        edge1: DVec3::new(0.0, 1.0, 0.0),
        edge2: DVec3::new(1.0, 0.0, 0.0),
        radiance: DVec3::splat(L),
    };
    let plane = Object {
        shape: Primitive::Plane(Plane { point: DVec3::ZERO, normal: DVec3::Z }),
        material: Material { colour: DVec3::splat(ALBEDO), ..Material::default() },
        ..Object::default()
    };
    // Looking straight down through the quad's centre from below it? No: from above the
    // quad the camera would see its black back; it looks at the origin from the side.
    let camera = Camera::thesis(DVec3::new(0.0, -3.0, 0.6), DVec3::new(0.0, 3.0, -0.6), 8.0);
    let scene =
        Scene { camera, objects: vec![plane], lights: vec![Light::Quad(quad)], ..Scene::default() };
    let (nx, ny) = (9u32, 9u32);
    let (a, b) = (0.5f64, 0.5f64);
    let corner = (a / (1.0 + a * a).sqrt() * (b / (1.0 + a * a).sqrt()).atan()
        + b / (1.0 + b * b).sqrt() * (a / (1.0 + b * b).sqrt()).atan())
        / (2.0 * std::f64::consts::PI);
    let want = ALBEDO * L * 4.0 * corner;
    let model = create("pathtrace").unwrap_or_else(|e| panic!("{e}"));
    let tracer = Tracer::new(&scene, model.as_ref(), 5);
    let mut counts = RayCounts::default();
    let got =
        tracer.pixel(4, 4, Frame { width: nx, height: ny, spp: 2048, seed: 11 }, &mut counts).x;
    assert!((got - want).abs() < 0.01 * want, "pathtrace: {got} vs the form factor's {want}");
    let thesis = create("thesis").unwrap_or_else(|e| panic!("{e}"));
    let tracer = Tracer::new(&scene, thesis.as_ref(), 5);
    let ray = scene.camera.ray(4.5, 4.5, nx, ny);
    let p = ray.at(-ray.origin.z / ray.dir.z);
    let to = quad.centre() - p;
    let (d2, cos) = (to.length_squared(), to.z / to.length());
    let lamp = ALBEDO * (L / std::f64::consts::PI) * cos * cos / d2;
    let got = tracer.pixel(4, 4, Frame { width: nx, height: ny, spp: 1, seed: 11 }, &mut counts).x;
    assert!((got - lamp).abs() < 1e-9 * lamp, "thesis: {got} vs the centre lamp's {lamp}");
}

const LIGHTS_TOML: &str = r#"
[camera]
position = [0, -6, 3]
look_at = [0, 0, 0]
fov = 40

[[object]]
kind = "plane"
point = [0, 0, 0]
normal = [0, 0, 1]

[[light]]
kind = "spot"
position = [0, 0, 4]
direction = [0, 0, -1]
intensity = [9, 9, 9]
inner_angle = 10
outer_angle = 30.5

[[light]]
kind = "quad"
corner = [-1, -1, 3]
edge1 = [0, 2, 0]
edge2 = [2, 0, 0]
radiance = [2, 2, 2]

[[light]]
kind = "disc"
centre = [2, 0, 3]
normal = [0, 0, -1]
radius = 0.5
radiance = [3, 3, 3]
"#;

/// The TOML `[[light]]` kinds read into `Scene::lights`, write back to the same lights,
/// and a key of another kind is refused by name with the keys the kind takes.
#[test]
fn toml_quad_disc_and_spot_lights_read_write_back_and_refuse_foreign_keys() {
    let loaded = rta::scene::toml_file::parse("lights.toml", LIGHTS_TOML, None)
        .unwrap_or_else(|e| panic!("{e}"));
    let lights = &loaded.scene.lights;
    assert_eq!(lights.iter().map(Light::kind).collect::<Vec<_>>(), ["spot", "quad", "disc"]);
    let Light::Spot(s) = lights[0] else { panic!("a spot first") };
    assert_eq!((s.inner, s.outer, s.axis), (10.0, 30.5, -DVec3::Z));
    let text = rta::scene::toml_write::write(&loaded, std::path::Path::new("."));
    let again =
        rta::scene::toml_file::parse("again.toml", &text, None).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(&again.scene.lights, lights);

    let bad = LIGHTS_TOML.replace("radiance = [2, 2, 2]", "intensity = [2, 2, 2]");
    let e = rta::scene::toml_file::parse("bad.toml", &bad, None).map(|_| ()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "bad.toml:25:13: a quad light does not take the key \"intensity\"; it takes: corner, edge1, edge2, radiance"
    );
    let bad = LIGHTS_TOML.replace("outer_angle = 30.5", "outer_angle = 5");
    let e = rta::scene::toml_file::parse("bad.toml", &bad, None).map(|_| ()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "bad.toml:17:15: expected an inner angle of at most the outer angle (5), found 10"
    );
}

/// `--exposure 1` doubles every linear value of the EXR, `--exposure -2` quarters it.
#[test]
fn exposure_scales_the_linear_image_by_two_to_the_ev() {
    let dir = crate::support::scratch("exposure");
    let scene = crate::support::write(&dir, "lights.toml", LIGHTS_TOML);
    let render = |ev: &str, name: &str| {
        let out = dir.join(name);
        let o = crate::support::rta(&[
            "render",
            &scene,
            "--width",
            "24",
            "--height",
            "16",
            "--display",
            "none",
            "--exposure",
            ev,
            "-o",
            out.to_str().unwrap_or_default(),
        ]);
        assert!(o.status.success(), "{}", crate::support::stderr(&o));
        crate::support::read_exr(&out).2
    };
    let (base, up, down) = (render("0", "a.exr"), render("1", "b.exr"), render("-2", "c.exr"));
    assert!(base.iter().any(|p| p[0] > 0.0), "the lights light the plane");
    for ((b, u), d) in base.iter().zip(&up).zip(&down) {
        assert_eq!(b.map(|v| 2.0 * v), *u);
        assert_eq!(b.map(|v| 0.25 * v), *d);
    }
}
