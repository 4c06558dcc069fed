//! The physically based reference (`pathtrace`) and distributed ray tracing against
//! closed forms: white furnace, a Lambertian plane under the thesis sky, a sphere lit
//! by a small area light, the 1/N convergence of the mean squared error, and one test
//! per distributed effect (penumbra, gloss, translucency, depth of field, motion blur).
//!
//! Images are small (at most a few thousand pixels) so the whole file runs in seconds.

#![allow(clippy::unwrap_used)]

use glam::DVec3;
use rta1::camera::Camera;
use rta1::illum::microfacet::fresnel;
use rta1::illum::pathtrace::vndf::{Kind, Microfacet};
use rta1::illum::pathtrace::{Bsdf, Lobe, PathTrace};
use rta1::illum::IlluminationModel;
use rta1::primitives::floor::Floor;
use rta1::primitives::quadric::{Ellipsoid, Sphere};
use rta1::primitives::Primitive;
use rta1::sampling::sobol::Sampling;
use rta1::scene::material::{Material, Params, Surface};
use rta1::scene::Query;
use rta1::scene::{Lamp, Object, Scene, Sky};
use rta1::trace::{Frame, RayCounts, Tracer};
use rta1::Rgb;
use std::f64::consts::PI;

/// Renders `scene` on two threads (rows split between them) and returns the pixels row
/// by row.
fn render(
    scene: &Scene,
    model: &dyn IlluminationModel,
    (nx, ny): (u32, u32),
    spp: u32,
    seed: u64,
    sampling: Sampling,
) -> Vec<Rgb> {
    let mut tracer = Tracer::new(scene, model, model.default_max_depth());
    tracer.sampling = sampling;
    let tracer = &tracer;
    let mut rows: Vec<(u32, Vec<Rgb>)> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..2u32)
            .map(|t| {
                s.spawn(move || {
                    let mut out = Vec::new();
                    let mut counts = RayCounts::default();
                    for j in (t..ny).step_by(2) {
                        let row = (0..nx)
                            .map(|i| {
                                tracer.pixel(
                                    i,
                                    j,
                                    Frame { width: nx, height: ny, spp, seed },
                                    &mut counts,
                                )
                            })
                            .collect();
                        out.push((j, row));
                    }
                    out
                })
            })
            .collect();
        handles.into_iter().flat_map(|h| h.join().unwrap_or_default()).collect()
    });
    rows.sort_by_key(|r| r.0);
    rows.into_iter().flat_map(|r| r.1).collect()
}

fn sphere(centre: DVec3, radius: f64, colour: Rgb, surface: Surface) -> Object {
    Object {
        shape: Primitive::Sphere(Sphere { centre, radius }),
        material: Material { colour, surface, ..Material::default() },
        ..Object::default()
    }
}

/// A black half-plane `x < 0` (a thin ellipsoid of radius 1e4) perpendicular to `axis`
/// (1: the plane y = at, 2: the plane z = at).
fn half_plane(axis: usize, at: f64) -> Object {
    let (centre, radii) = if axis == 1 {
        (DVec3::new(-1e4, at, 0.0), DVec3::new(1e4, 1e-4, 1e4))
    } else {
        (DVec3::new(-1e4, 0.0, at), DVec3::new(1e4, 1e4, 1e-4))
    };
    Object { shape: Primitive::Ellipsoid(Ellipsoid { centre, radii }), ..Object::default() }
}

fn uniform_sky(l: f64) -> Sky {
    Sky { horizon: Rgb::splat(l), zenith: Rgb::splat(l) }
}

/// The ray through the continuous pixel position `(px, py)` hits object `n` first.
fn hits(
    scene: &Scene,
    (nx, ny): (u32, u32),
    px: f64,
    py: f64,
) -> Option<(f64, rta1::scene::HitId)> {
    scene.closest(&Query::new(&scene.camera.ray(px, py, nx, ny)))
}

/// True when the whole of pixel `(i, j)` (its corners and centre) sees object 0.
fn fully_on_object(scene: &Scene, size: (u32, u32), i: u32, j: u32) -> bool {
    let (x, y) = (f64::from(i), f64::from(j));
    [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0), (0.5, 0.5)].iter().all(|(dx, dy)| {
        matches!(hits(scene, size, x + dx, y + dy), Some((_, rta1::scene::HitId::Object(0))))
    })
}

/// The mean of `f` over the pixel `(i, j)`, by an `m × m` midpoint rule.
fn pixel_mean(i: u32, j: u32, m: u32, f: impl Fn(f64, f64) -> f64) -> f64 {
    let mut s = 0.0;
    for a in 0..m {
        for b in 0..m {
            s += f(
                f64::from(i) + (f64::from(a) + 0.5) / f64::from(m),
                f64::from(j) + (f64::from(b) + 0.5) / f64::from(m),
            );
        }
    }
    s / f64::from(m * m)
}

/// The largest error of the red channel along row 1 of an image of `size` against the
/// pixel means (256 × 256 midpoint rule) of the closed form `f`.
fn worst_in_row_1(img: &[Rgb], size: (u32, u32), f: impl Fn(f64, f64) -> f64) -> f64 {
    (0..size.0)
        .map(|i| (img[(size.0 + i) as usize].x - pixel_mean(i, 1, 256, &f)).abs())
        .fold(0.0, f64::max)
}

/// Material parameters with roughness `alpha` (GGX) and nothing else.
fn rough(alpha: f64) -> Params {
    Params { roughness: (alpha > 0.0).then_some(alpha), ..Params::default() }
}

fn furnace_scene(surface: Surface, colour: Rgb) -> Scene {
    Scene {
        camera: Camera::thesis(DVec3::new(0.0, -3.0, 0.0), DVec3::Y, 1.0),
        objects: vec![sphere(DVec3::ZERO, 1.0, colour, surface)],
        sky: uniform_sky(1.0),
        ..Scene::default()
    }
}

/// White furnace: in a uniform environment of radiance 1 a closed object of albedo ρ
/// shows ρ; lossless glass and a mirror of reflectance 1 vanish (radiance 1).
#[test]
fn white_furnace_gives_the_albedo_everywhere() {
    let size = (16, 16);
    let pt = PathTrace::default();
    let rho = Rgb::new(0.2, 0.5, 0.8);
    let cases: [(&str, Surface, Rgb, u32, f64); 4] = [
        ("diffuse", Surface::Diffuse, rho, 64, 1e-3),
        ("mirror", Surface::Mirror, rho, 16, 1e-12),
        ("mix ks 0.3 kd 0.7", Surface::Mixed { ks: 0.3, kd: 0.7 }, rho, 64, 1e-3),
        ("glass 1.5", Surface::Transparent { ior: 1.5 }, Rgb::ONE, 1024, 1e-3),
    ];
    for (name, surface, colour, spp, tol) in cases {
        let scene = furnace_scene(surface, colour);
        let img = render(&scene, &pt, size, spp, 1, Sampling::Sobol);
        let (mut sum, mut n, mut worst) = (Rgb::ZERO, 0, 0.0f64);
        for j in 0..size.1 {
            for i in 0..size.0 {
                if fully_on_object(&scene, size, i, j) {
                    let v = img[(j * size.0 + i) as usize];
                    sum += v;
                    n += 1;
                    worst = worst.max((v - colour).abs().max_element());
                }
            }
        }
        assert!(n > 50, "{name}: {n} pixels on the sphere");
        let mean = sum / f64::from(n);
        let err = (mean - colour).abs().max_element();
        eprintln!("furnace {name}: mean {mean:?} (want {colour:?}), error of the mean {err:.2e}, worst pixel {worst:.2e}");
        assert!(err <= tol, "{name}: mean {mean:?}, want {colour:?} within {tol}");
        if surface != (Surface::Transparent { ior: 1.5 }) {
            assert!(worst <= tol, "{name}: worst pixel off by {worst}");
        } else {
            assert!(worst <= 0.05, "{name}: worst pixel off by {worst}");
        }
    }
}

/// A Lambertian floor of albedo ρ under the thesis sky `L(θ) = h + (z − h) cos θ`
/// reflects `ρ/π ∫ L cos θ dω = ρ (h + 2(z − h)/3)`.
#[test]
fn a_lambertian_plane_under_the_thesis_sky_matches_the_closed_form() {
    let (h, z, rho) = (0.2, 1.0, 0.6);
    let scene = Scene {
        camera: Camera::thesis(DVec3::new(0.0, -4.0, 3.0), DVec3::new(0.0, 1.0, -0.8), 1.0),
        floor: Some(Floor { colour1: Rgb::splat(rho), colour2: Rgb::splat(rho) }),
        sky: Sky { horizon: Rgb::splat(h), zenith: Rgb::splat(z) },
        ..Scene::default()
    };
    let want = rho * (h + 2.0 * (z - h) / 3.0);
    let size = (16, 12);
    let img = render(&scene, &PathTrace::default(), size, 256, 2, Sampling::Sobol);
    let mut worst = 0.0f64;
    let mut sum = 0.0;
    for v in &img {
        worst = worst.max((v.x - want).abs());
        sum += v.x;
    }
    let mean = sum / img.len() as f64;
    eprintln!("lambertian plane: want {want:.5}, mean {mean:.5}, worst pixel error {worst:.2e}");
    assert!((mean - want).abs() <= 1e-3 * want, "mean {mean}, want {want}");
    assert!(worst <= 0.01 * want, "worst pixel error {worst}");
}

/// A diffuse sphere lit by a lamp of intensity I: a point lamp, and a sphere lamp of
/// small radius r (radiance I/r²), both give `ρ I cos θ / d²` where the whole lamp is
/// above the horizon (a sphere light's irradiance is exactly that of a point light at
/// its centre there).
#[test]
fn a_sphere_lit_by_a_small_area_light_matches_the_closed_form() {
    let (rho, intensity) = (0.8, 100.0);
    let light = DVec3::new(0.0, -2.0, 10.0);
    let size = (48, 48);
    // The point lamp is exact up to the pixel-area integration (256 jittered positions
    // against a 16 × 16 midpoint rule): 2e-3; the area lamp adds light sampling: 1 %.
    for (radius, spp, tol) in [(0.0, 256, 2e-3), (0.2, 256, 0.01)] {
        let scene = Scene {
            camera: Camera::thesis(DVec3::new(0.0, -4.0, 0.0), DVec3::Y, 1.2),
            objects: vec![sphere(DVec3::ZERO, 1.0, Rgb::splat(rho), Surface::Diffuse)],
            lamps: vec![Lamp { position: light, colour: Rgb::splat(intensity), radius }],
            ..Scene::default()
        };
        let img = render(&scene, &PathTrace::default(), size, spp, 3, Sampling::Sobol);
        let closed = |px: f64, py: f64| {
            let ray = scene.camera.ray(px, py, size.0, size.1);
            let Some((t, _)) = scene.closest(&Query::new(&ray)) else { return f64::NAN };
            let p = ray.at(t);
            let to = light - p;
            let d2 = to.length_squared();
            let cos = p.normalize().dot(to / d2.sqrt());
            // The lamp must be wholly above the horizon: cos θ > sin α (+ margin).
            if cos < radius / d2.sqrt() + 0.05 {
                return f64::NAN;
            }
            rho * intensity * cos / d2
        };
        let (mut n, mut worst) = (0, 0.0f64);
        for j in 0..size.1 {
            for i in 0..size.0 {
                let want = pixel_mean(i, j, 16, closed);
                if !want.is_finite() || !fully_on_object(&scene, size, i, j) {
                    continue;
                }
                n += 1;
                let got = img[(j * size.0 + i) as usize].x;
                worst = worst.max((got - want).abs() / want);
            }
        }
        eprintln!(
            "sphere under a lamp of radius {radius}: {n} pixels, worst relative error {worst:.2e}"
        );
        assert!(n > 100, "{n} pixels compared");
        assert!(worst <= tol, "radius {radius}: worst relative error {worst}");
    }
}

fn mse(a: &[Rgb], b: &[Rgb]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (*x - *y).length_squared() / 3.0).sum::<f64>() / a.len() as f64
}

fn slope(xs: &[f64], ys: &[f64]) -> f64 {
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

/// Convergence: with independent samples the MSE against a 4096-spp reference falls
/// as 1/N — slope −1 ± 0.1 on log-log axes (the reference's own noise adds at most
/// 64/4096 to the last point). Owen-scrambled Sobol must do at least as well.
#[test]
fn mse_falls_as_one_over_spp() {
    let scene = rta::scene::load(None).unwrap();
    let size = (24, 18);
    let pt = PathTrace::default();
    let reference = render(&scene, &pt, size, 4096, 1000, Sampling::Independent);
    let spps = [1u32, 4, 16, 64];
    for sampling in [Sampling::Independent, Sampling::Sobol] {
        let mut xs = Vec::new();
        let mut ys = Vec::new();
        for &spp in &spps {
            // Two seeds per count steady the estimate.
            let m = (0..2)
                .map(|s| mse(&render(&scene, &pt, size, spp, 7 + s, sampling), &reference))
                .sum::<f64>()
                / 2.0;
            xs.push(f64::from(spp).ln());
            ys.push(m.ln());
        }
        let k = slope(&xs, &ys);
        eprintln!(
            "{sampling:?}: MSE {:?} at spp {spps:?}; log-log slope {k:.3}",
            ys.iter().map(|y| y.exp()).collect::<Vec<_>>()
        );
        match sampling {
            Sampling::Independent => assert!((k + 1.0).abs() <= 0.1, "slope {k}"),
            Sampling::Sobol => assert!(k <= -0.9, "slope {k}"),
        }
    }
}

/// Penumbra from a spherical lamp over a floor, half hidden by a black half-plane
/// `x < 0` through the lamp's axis: by mirror symmetry the lit parts of a point at x
/// and of its mirror point at −x add up to the whole lamp, so two mirrored pixels sum
/// to the closed form for one of them under the unoccluded lamp, `ρ I cos θ / d²`.
#[test]
fn penumbra_of_a_spherical_lamp_matches_the_mirror_closed_form() {
    let (rho, intensity, lamp) = (0.5, 16.0, DVec3::new(0.0, 0.0, 4.0));
    let scene = Scene {
        camera: Camera::thesis(DVec3::new(0.0, -3.0, 1.0), DVec3::new(0.0, 3.0, -1.0), 1.0),
        objects: vec![half_plane(2, 2.0)],
        lamps: vec![Lamp { position: lamp, colour: Rgb::splat(intensity), radius: 0.5 }],
        floor: Some(Floor { colour1: Rgb::splat(rho), colour2: Rgb::splat(rho) }),
        ..Scene::default()
    };
    let size = (32, 16);
    let img = render(&scene, &PathTrace::default(), size, 2048, 4, Sampling::Sobol);
    let unoccluded = |px: f64, py: f64| {
        let ray = scene.camera.ray(px, py, size.0, size.1);
        let t = -ray.origin.z / ray.dir.z;
        let p = ray.at(t);
        let to = lamp - p;
        rho * intensity * to.z / to.length_squared().powf(1.5)
    };
    let (mut worst, mut penumbra, mut dark) = (0.0f64, 0, 0);
    // Rows whose every ray goes down to the floor (none meets the half-plane above).
    for j in
        (0..size.1).filter(|&j| scene.camera.ray(0.0, f64::from(j), size.0, size.1).dir.z < -0.05)
    {
        for i in 0..size.0 / 2 {
            let m = size.0 - 1 - i;
            let got = img[(j * size.0 + i) as usize].x + img[(j * size.0 + m) as usize].x;
            let want = 0.5 * (pixel_mean(i, j, 8, unoccluded) + pixel_mean(m, j, 8, unoccluded));
            worst = worst.max((got - want).abs() / want);
            let frac = img[(j * size.0 + i) as usize].x / pixel_mean(i, j, 8, unoccluded);
            if (0.05..0.95).contains(&frac) {
                penumbra += 1;
            }
            if frac < 1e-9 {
                dark += 1;
            }
        }
    }
    eprintln!("penumbra: worst relative error of mirrored sums {worst:.2e}; {penumbra} penumbra pixels, {dark} umbra pixels");
    // 2048 samples leave a standard deviation of about 0.5 % in a penumbra pixel: 2 % is 4σ.
    assert!(worst <= 0.02, "worst {worst}");
    assert!(penumbra >= 16 && dark >= 16, "penumbra {penumbra}, umbra {dark}");
}

/// Gloss: a rough conductor (GGX α = 0.3, reflectance 0.9) plane under the thesis sky
/// against a midpoint quadrature of `∫ F D G / (4 cos θo cos θi) L(ωi) cos θi dωi`
/// written out here independently of the renderer.
#[test]
fn glossy_reflection_matches_a_quadrature_of_the_microfacet_lobe() {
    let (alpha, f0, h, z) = (0.3, 0.9, 0.1, 1.0);
    let mut plane = sphere(DVec3::new(0.0, 0.0, -1e4), 1e4, Rgb::splat(f0), Surface::Mirror);
    plane.material.params.roughness = Some(alpha);
    let scene = Scene {
        camera: Camera::thesis(DVec3::new(0.0, -3.0, 1.5), DVec3::new(0.0, 1.0, -0.45), 1.0),
        objects: vec![plane],
        sky: Sky { horizon: Rgb::splat(h), zenith: Rgb::splat(z) },
        ..Scene::default()
    };
    let size = (8, 8);
    let img = render(&scene, &PathTrace::default(), size, 1024, 5, Sampling::Sobol);
    let d = |c: f64| alpha * alpha / (PI * (c * c * (alpha * alpha - 1.0) + 1.0).powi(2));
    let g1 = |c: f64| 2.0 / (1.0 + (1.0 + alpha * alpha * (1.0 - c * c) / (c * c)).sqrt());
    let quadrature = |wo: DVec3| {
        let (nt, np) = (600, 600);
        let mut s = 0.0;
        for a in 0..nt {
            let th = (f64::from(a) + 0.5) / f64::from(nt) * PI / 2.0;
            for b in 0..np {
                let ph = (f64::from(b) + 0.5) / f64::from(np) * 2.0 * PI;
                let wi = DVec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
                let m = (wo + wi).normalize();
                let f = f0 * d(m.z) * g1(wo.z) * g1(wi.z) / (4.0 * wo.z * wi.z);
                s += f * (h + (z - h) * wi.z) * wi.z * th.sin();
            }
        }
        s * (PI / 2.0 / f64::from(nt)) * (2.0 * PI / f64::from(np))
    };
    let mut worst = 0.0f64;
    for (i, j) in [(1, 7), (4, 5), (6, 3), (3, 1)] {
        let ray = scene.camera.ray(f64::from(i) + 0.5, f64::from(j) + 0.5, size.0, size.1);
        let want = quadrature(-ray.dir);
        let got = img[(j * size.0 + i) as usize].x;
        eprintln!(
            "gloss pixel ({i}, {j}): view cos {:.3}: render {got:.5}, quadrature {want:.5}",
            -ray.dir.z
        );
        worst = worst.max((got - want).abs() / want);
    }
    assert!(worst <= 0.01, "worst relative error {worst}");
}

/// Translucency: the rough dielectric lobe (GGX α = 0.3, index 1.5). Its sampled
/// estimate of the light it gathers from a smooth environment equals a quadrature of
/// `f |cos θi|` over the sphere; in the near-smooth limit (α = 0.002) it reflects the
/// Fresnel fraction `F(θo)` and transmits `(1 − F)/η²` around Snell's direction.
#[test]
fn translucency_lobe_matches_quadrature_and_the_smooth_limit() {
    let pt = PathTrace::default();
    let env = |w: DVec3| 1.0 + 0.5 * w.x + 0.3 * w.z + 0.2 * w.y * w.y;
    let th_o = 35f64.to_radians();
    let wo = DVec3::new(th_o.sin(), 0.0, th_o.cos());
    let mut rng = rta1::sampling::sobol::PathSampler::new(Sampling::Independent, 9, 9);
    let estimate = |bsdf: &Bsdf, n: u32, rng: &mut rta1::sampling::sobol::PathSampler| {
        let (mut refl, mut trans, mut gathered, mut dir_t) = (0.0, 0.0, 0.0, DVec3::ZERO);
        for _ in 0..n {
            let u = rng.next_1d();
            let v = rng.next_2d();
            if let Some(s) = bsdf.sample(wo, u, v) {
                gathered += s.weight.x * env(s.wi);
                if s.wi.z > 0.0 {
                    refl += s.weight.x;
                } else {
                    trans += s.weight.x;
                    dir_t += s.weight.x * s.wi;
                }
            }
        }
        let k = f64::from(n);
        (refl / k, trans / k, gathered / k, dir_t.normalize())
    };
    for face in [1.0, -1.0] {
        // face −1: light arriving from inside the glass (the normal points away from ωo).
        let outward = DVec3::Z * face;
        let bsdf = pt.bsdf_for(
            Surface::Transparent { ior: 1.5 },
            Rgb::ONE,
            &rough(0.3),
            DVec3::Z,
            outward,
        );
        let (_, _, mc, _) = estimate(&bsdf, 400_000, &mut rng);
        let (nt, np) = (800, 400);
        let mut q = 0.0;
        for a in 0..nt {
            let th = (f64::from(a) + 0.5) / f64::from(nt) * PI;
            for b in 0..np {
                let ph = (f64::from(b) + 0.5) / f64::from(np) * 2.0 * PI;
                let wi = DVec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
                q += bsdf.eval(wo, wi).0.x * wi.z.abs() * env(wi) * th.sin();
            }
        }
        q *= (PI / f64::from(nt)) * (2.0 * PI / f64::from(np));
        eprintln!("translucency (side {face}): sampled {mc:.5}, quadrature {q:.5}");
        assert!((mc - q).abs() <= 0.01 * q, "side {face}: sampled {mc}, quadrature {q}");
    }
    let smooth = Bsdf {
        lobe: Lobe::Dielectric {
            tint: Rgb::ONE,
            ior: 1.5,
            facet: Microfacet::new(Kind::Ggx, 0.002),
        },
        n: DVec3::Z,
    };
    let (refl, trans, _, dir) = estimate(&smooth, 200_000, &mut rng);
    let f = fresnel(th_o.cos(), 1.5);
    let snell = rta1::optics::refract(-wo, DVec3::Z, 1.0 / 1.5).unwrap();
    eprintln!("near-smooth glass: reflected {refl:.5} (F = {f:.5}), transmitted {trans:.5} (want {:.5}), angle to Snell {:.2e}", (1.0 - f) / 2.25, dir.angle_between(snell));
    assert!((refl - f).abs() <= 0.02 * f && (trans - (1.0 - f) / 2.25).abs() <= 0.01 * trans);
    assert!(dir.angle_between(snell) <= 0.01);
}

/// Russian roulette looks at a path's weight without the radiance scaling of glass
/// (the path tracer divides it out with [`rta1::illum::pathtrace::BsdfSample::radiance_scale`]):
/// every sampled reflection reports 1, every transmission `(ηi/ηt)²` — 1/1.5² into
/// glass of index 1.5, 1.5² out of it — for smooth and rough glass, and smooth glass's
/// transmission weight is exactly the tint times it.
#[test]
fn glass_samples_report_the_radiance_scaling_of_their_crossing() {
    let pt = PathTrace::default();
    let tint = Rgb::new(0.9, 0.8, 0.7);
    let wo = DVec3::new(0.3, 0.1, 0.9).normalize();
    let mut rng = rta1::sampling::sobol::PathSampler::new(Sampling::Independent, 4, 4);
    for alpha in [0.0, 0.3] {
        for face in [1.0, -1.0] {
            let bsdf = pt.bsdf_for(
                Surface::Transparent { ior: 1.5 },
                tint,
                &rough(alpha),
                DVec3::Z,
                DVec3::Z * face,
            );
            let crossing = if face > 0.0 { 1.0 / 2.25 } else { 2.25 };
            let (mut reflected, mut transmitted) = (0, 0);
            for _ in 0..20_000 {
                let (u, v) = (rng.next_1d(), rng.next_2d());
                let Some(s) = bsdf.sample(wo, u, v) else { continue };
                if s.wi.z * wo.z > 0.0 {
                    reflected += 1;
                    assert_eq!(s.radiance_scale, 1.0, "α {alpha}, side {face}: a reflection");
                } else {
                    transmitted += 1;
                    assert!(
                        (s.radiance_scale - crossing).abs() <= 1e-12 * crossing,
                        "α {alpha}, side {face}: {}",
                        s.radiance_scale
                    );
                    if alpha == 0.0 {
                        assert_eq!(s.weight, tint * s.radiance_scale);
                    }
                }
            }
            assert!(
                reflected > 0 && transmitted > 0,
                "α {alpha}, side {face}: {reflected} reflected, {transmitted} transmitted"
            );
        }
    }
}

/// Fraction of the unit disc with `x < s`.
fn disc_below(s: f64) -> f64 {
    let s = s.clamp(-1.0, 1.0);
    1.0 - (s.acos() - s * (1.0 - s * s).sqrt()) / PI
}

/// Depth of field: a thin lens of radius A focused at distance f, and a black
/// half-plane `x < 0` at distance d. A ray from lens point ℓ crosses the half-plane at
/// `x = A ℓx (1 − d/f) + x_img d`, so a pixel's value is the mean over its width of
/// the fraction of the lens disc for which that is positive. In focus (d = f) the edge
/// is as sharp as a pinhole's.
#[test]
fn depth_of_field_matches_the_thin_lens_closed_form() {
    let model = rta1::illum::create("thesis").unwrap();
    let size = (48, 2);
    for (d, focus) in [(4.0, 2.0), (2.0, 2.0), (1.5, 3.0)] {
        let mut camera = Camera::thesis(DVec3::ZERO, DVec3::Y, 1.0);
        camera.aperture = 0.2;
        camera.focus_distance = focus;
        let scene = Scene {
            camera,
            objects: vec![half_plane(1, d)],
            sky: uniform_sky(1.0),
            ..Scene::default()
        };
        let img = render(&scene, model.as_ref(), size, 16384, 6, Sampling::Sobol);
        let k = 0.2 * (1.0 - d / focus);
        let open = |px: f64, _py: f64| {
            let x_img = (px - f64::from(size.0) / 2.0) / f64::from(size.1);
            let m = x_img * d;
            if k == 0.0 {
                return if m > 0.0 { 1.0 } else { 0.0 };
            }
            // ℓx k + m > 0
            if k > 0.0 {
                1.0 - disc_below(-m / k)
            } else {
                disc_below(-m / k)
            }
        };
        let worst = worst_in_row_1(&img, size, open);
        eprintln!("depth of field, edge at {d}, focus {focus}: worst pixel error {worst:.2e}");
        // Pixel position and lens point are each stratified but paired at random: about
        // 0.5/√16384 ≈ 4e-3 standard deviation in an edge pixel; 0.01 is 2.5σ.
        assert!(worst <= 0.01, "edge at {d}, focus {focus}: worst pixel error {worst}");
    }
}

/// Motion blur: a black half-plane `x < v t` moving with velocity v during the shutter
/// interval [0, 1]; a pinhole ray meeting its plane at x is blocked while `v t > x`, so
/// the pixel's value is the mean over its width of `clamp(x / v, 0, 1)`.
#[test]
fn motion_blur_matches_the_closed_form_of_a_moving_edge() {
    let model = rta1::illum::create("thesis").unwrap();
    let size = (48, 2);
    let (d, v) = (4.0, 1.5);
    let mut camera = Camera::thesis(DVec3::ZERO, DVec3::Y, 1.0);
    camera.shutter = (0.0, 1.0);
    let mut edge = half_plane(1, d);
    edge.velocity = DVec3::new(v, 0.0, 0.0);
    let scene = Scene { camera, objects: vec![edge], sky: uniform_sky(1.0), ..Scene::default() };
    let img = render(&scene, model.as_ref(), size, 16384, 8, Sampling::Sobol);
    let open = |px: f64, _py: f64| {
        ((px - f64::from(size.0) / 2.0) / f64::from(size.1) * d / v).clamp(0.0, 1.0)
    };
    let worst = worst_in_row_1(&img, size, open);
    eprintln!("motion blur: worst pixel error {worst:.2e}");
    // As for depth of field: about 4e-3 standard deviation in an edge pixel; 0.01 is 2.5σ.
    assert!(worst <= 0.01, "worst pixel error {worst}");
}

/// The path tracer's image is the same bits for any thread count and any row order.
#[test]
fn pathtrace_images_do_not_depend_on_the_thread_count() {
    let scene = rta::scene::load(None).unwrap();
    let pt = PathTrace::default();
    let a = render(&scene, &pt, (20, 12), 8, 3, Sampling::Sobol);
    let mut tracer = Tracer::new(&scene, &pt, pt.default_max_depth());
    tracer.sampling = Sampling::Sobol;
    let mut counts = RayCounts::default();
    let b: Vec<Rgb> = (0..12)
        .flat_map(|j| (0..20).map(move |i| (i, j)))
        .map(|(i, j)| {
            tracer.pixel(i, j, Frame { width: 20, height: 12, spp: 8, seed: 3 }, &mut counts)
        })
        .collect();
    assert!(a
        .iter()
        .zip(&b)
        .all(|(x, y)| x.to_array().map(f64::to_bits) == y.to_array().map(f64::to_bits)));
}

/// A model that any author could write: Lambert's term with the lamps sampled as
/// spherical area lights ([`rta1::trace::Context::for_each_lamp_area`]).
struct AreaLambert;

impl IlluminationModel for AreaLambert {
    fn shade(&self, hit: &rta1::scene::SurfaceHit, ctx: &mut rta1::trace::Context<'_>) -> Rgb {
        let n = hit.facing_normal();
        let mut i = Rgb::ZERO;
        ctx.for_each_lamp_area(hit, |l| i += rta1::illum::terms::lambert(&l, n, hit.colour));
        i
    }
}

/// Penumbra for any model: the same half-plane and lamp as above, shaded by
/// [`AreaLambert`]. Mirrored pixels again sum to the unoccluded value, which for
/// directions drawn uniformly in the lamp's cone (half-angle cosine c) is the mean of
/// `N·ω` over the cone, `(N·a)(1 + c)/2`, times `I C / d²`.
#[test]
fn area_lamps_give_any_model_a_penumbra() {
    let (rho, intensity, lamp, radius) = (0.5, 16.0, DVec3::new(0.0, 0.0, 4.0), 0.5);
    let scene = Scene {
        camera: Camera::thesis(DVec3::new(0.0, -3.0, 1.0), DVec3::new(0.0, 3.0, -1.0), 1.0),
        objects: vec![half_plane(2, 2.0)],
        lamps: vec![Lamp { position: lamp, colour: Rgb::splat(intensity), radius }],
        floor: Some(Floor { colour1: Rgb::splat(rho), colour2: Rgb::splat(rho) }),
        ..Scene::default()
    };
    let size = (32, 16);
    let img = render(&scene, &AreaLambert, size, 1024, 4, Sampling::Sobol);
    let unoccluded = |px: f64, py: f64| {
        let ray = scene.camera.ray(px, py, size.0, size.1);
        let p = ray.at(-ray.origin.z / ray.dir.z);
        let to = lamp - p;
        let d2 = to.length_squared();
        let s2 = radius * radius / d2;
        let cos_max = (1.0 - s2).sqrt();
        rho * intensity * (to.z / d2.sqrt()) * (1.0 + cos_max) / 2.0 / d2
    };
    let (mut worst, mut penumbra) = (0.0f64, 0);
    for j in
        (0..size.1).filter(|&j| scene.camera.ray(0.0, f64::from(j), size.0, size.1).dir.z < -0.05)
    {
        for i in 0..size.0 / 2 {
            let m = size.0 - 1 - i;
            let got = img[(j * size.0 + i) as usize].x + img[(j * size.0 + m) as usize].x;
            let want = 0.5 * (pixel_mean(i, j, 8, unoccluded) + pixel_mean(m, j, 8, unoccluded));
            worst = worst.max((got - want).abs() / want);
            let frac = img[(j * size.0 + i) as usize].x / pixel_mean(i, j, 8, unoccluded);
            if (0.05..0.95).contains(&frac) {
                penumbra += 1;
            }
        }
    }
    eprintln!("area lamps for any model: worst relative error of mirrored sums {worst:.2e}; {penumbra} penumbra pixels");
    // One shadow ray per sample, 1024 samples: about 0.5 % standard deviation; 2 % is 4σ.
    assert!(worst <= 0.02 && penumbra >= 16, "worst {worst}, penumbra pixels {penumbra}");
}

/// The pixel `(i, j)` of an `nx × ny` render of `scene` by `model` with the depth limit
/// `depth`, on this thread.
fn pixel_at(
    scene: &Scene,
    model: &dyn IlluminationModel,
    depth: u32,
    (nx, ny): (u32, u32),
    (i, j): (u32, u32),
    spp: u32,
) -> Rgb {
    let tracer = Tracer::new(scene, model, depth);
    tracer.pixel(
        i,
        j,
        rta1::trace::Frame { width: nx, height: ny, spp, seed: 1 },
        &mut RayCounts::default(),
    )
}

/// A lamp ball seen by the camera shows its radiance `I/r²` under `pathtrace` (the
/// thesis models show its glow, the colour scaled to a largest channel of 1).
#[test]
fn a_lamp_seen_by_the_camera_shows_its_radiance_under_pathtrace() {
    let scene = Scene {
        camera: Camera::thesis(DVec3::ZERO, DVec3::Y, 1.0),
        lamps: vec![Lamp {
            position: DVec3::new(0.0, 5.0, 0.0),
            colour: Rgb::new(3.0, 2.0, 1.0),
            radius: 2.0,
        }],
        ..Scene::default()
    };
    let pt = PathTrace::default();
    let seen = pixel_at(&scene, &pt, pt.default_max_depth(), (8, 8), (4, 4), 4);
    assert_eq!(seen, Rgb::new(3.0, 2.0, 1.0) / 4.0);
    let thesis = rta1::illum::create("thesis").unwrap();
    let glow = pixel_at(&scene, thesis.as_ref(), 5, (8, 8), (4, 4), 4);
    assert_eq!(glow, Rgb::new(1.0, 2.0 / 3.0, 1.0 / 3.0));
}

/// Under `pathtrace` a lamp ball is opaque to the other lamps' light: a black ball
/// (I = 0, r = 1) halfway between a point lamp and the floor leaves the floor below it
/// in its shadow (black, with a black sky), which is lit as `ρ I cos θ / d²` without it.
#[test]
fn a_lamp_ball_casts_a_shadow_of_the_other_lamps_light() {
    let point =
        Lamp { position: DVec3::new(0.0, 0.0, 10.0), colour: Rgb::splat(100.0), radius: 0.0 };
    let ball = Lamp { position: DVec3::new(0.0, 0.0, 5.0), colour: Rgb::ZERO, radius: 1.0 };
    let scene = |lamps: Vec<Lamp>| Scene {
        camera: Camera::thesis(DVec3::new(0.0, -3.0, 2.0), DVec3::new(0.0, 3.0, -2.0), 1.0),
        lamps,
        floor: Some(Floor { colour1: Rgb::ONE, colour2: Rgb::ONE }),
        ..Scene::default()
    };
    let pt = PathTrace::default();
    let at = |lamps| pixel_at(&scene(lamps), &pt, pt.default_max_depth(), (9, 9), (4, 4), 16);
    let shadowed = at(vec![point, ball]);
    let lit = at(vec![point]);
    // The centre pixel sees the floor around the origin: 100 · cos / d² ≈ 1.
    eprintln!("floor under a lamp ball: {shadowed:?}; without the ball: {lit:?}");
    assert_eq!(shadowed, Rgb::ZERO);
    assert!((lit.x - 1.0).abs() < 0.02, "{lit:?}");
}

/// `--max-depth D` counts bounces after the camera's hit: smooth glass (index 1.5) in a
/// furnace of radiance 1 shows at D = 0 only its reflection, the Fresnel factor (0.04 at
/// the sphere's centre), and never less with a bounce more, up to 1.
#[test]
fn max_depth_counts_the_bounces_after_the_camera_hit() {
    let scene = furnace_scene(Surface::Transparent { ior: 1.5 }, Rgb::ONE);
    let pt = PathTrace::default();
    let centre = |d| pixel_at(&scene, &pt, d, (15, 15), (7, 7), 1024).x;
    let by_depth: Vec<f64> = [0, 1, 2, 3, 256].iter().map(|&d| centre(d)).collect();
    eprintln!("glass furnace, centre pixel by depth 0, 1, 2, 3, 256: {by_depth:?}");
    assert!((by_depth[0] - fresnel(1.0, 1.5)).abs() < 5e-3, "{by_depth:?}");
    // (At the centre, paths of more than three bounces are rare: 1024 samples meet none.)
    assert!(by_depth[0] < by_depth[1] && by_depth[1] < by_depth[2], "{by_depth:?}");
    assert!(by_depth.windows(2).all(|w| w[0] <= w[1]), "{by_depth:?}");
    assert!((by_depth[4] - 1.0).abs() < 2e-3, "{by_depth:?}");
}
