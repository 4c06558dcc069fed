//! Rows M1 (rough refraction at grazing angles) and R2′ (rays inside a glass sphere) of
//! the catalogue: `pathtrace`'s rough dielectric sampled against an independent
//! quadrature of its own definition, and a camera inside a glass sphere in a furnace.

use super::Row;
use glam::DVec3;
use rta1::illum::microfacet::fresnel;
use rta1::illum::pathtrace::vndf::{Kind, Microfacet};
use rta1::illum::pathtrace::{Bsdf, Lobe};
use rta1::optics::refract;
use rta1::primitives::quadric::Sphere;
use rta1::primitives::Primitive;
use rta1::sampling::sobol::{PathSampler, Sampling};
use rta1::scene::material::{Material, Params, Surface};
use rta1::scene::{Object, Scene, Sky};
use std::f64::consts::PI;

const IOR: f64 = 1.5;

/// The directional albedo `∫ f |cos θi| dωi` of the rough dielectric for `wo` (unit,
/// normal +z, `wo` outside when `wo.z > 0`), written as an integral over microfacet
/// normals (the change of variables ωi → m of Walter et al. 2007, whose Jacobians cancel
/// the BSDF's): `∫ D(m) G1(ωo) |ωo·m| / |cos θo| · [F G1(ωr) + (1 − F) G1(ωt) s] dm`,
/// `s` the radiance scaling of the crossing. Midpoint rule in (u, φ), `tan θm = α tan(πu/2)`
/// (which puts the nodes where D is).
fn albedo_quadrature(f: &Microfacet, wo: DVec3) -> f64 {
    let n = if wo.z > 0.0 { DVec3::Z } else { -DVec3::Z };
    let (eta, s) = if wo.z > 0.0 { (1.0 / IOR, 1.0 / (IOR * IOR)) } else { (IOR, IOR * IOR) };
    let (nu, nphi) = (3000, 720);
    let mut sum = 0.0;
    for a in 0..nu {
        let u = (f64::from(a) + 0.5) / f64::from(nu);
        let x = (0.5 * PI * u).tan();
        let t = f.alpha * x;
        let th = t.atan();
        // dθ/du = α (π/2) sec²(πu/2) / (1 + t²)
        let dth = f.alpha * 0.5 * PI * (1.0 + x * x) / (1.0 + t * t) / f64::from(nu);
        let (st, ct) = th.sin_cos();
        for b in 0..nphi {
            let ph = (f64::from(b) + 0.5) / f64::from(nphi) * 2.0 * PI;
            let m = (st * ph.cos()) * DVec3::X + (st * ph.sin()) * DVec3::Y + ct * n;
            let om = wo.dot(m);
            let g_o = f.g1(wo, m, n);
            if om <= 0.0 || g_o == 0.0 {
                continue;
            }
            let fr = fresnel(if wo.z > 0.0 { om } else { -om }, IOR);
            let wr = 2.0 * om * m - wo;
            let mut v = fr * f.g1(wr, m, n);
            if fr < 1.0 {
                if let Some(wt) = refract(-wo, m, eta) {
                    v += (1.0 - fr) * f.g1(wt, m, n) * s;
                }
            }
            let dm = st * dth * 2.0 * PI / f64::from(nphi);
            sum += f.d(ct) * g_o * om / wo.dot(n) * v * dm;
        }
    }
    sum
}

/// M1: GGX and Beckmann, α ∈ {0.05, 0.3, 1}, index 1.5, incidence 85° and 89.9°, from
/// outside and from inside: the mean sampled weight over 2¹⁹ Owen-scrambled Sobol
/// points (lobe, normal) equals the quadrature's albedo within 1e-3, and no sample is
/// NaN. (A product grid of midpoints does not do: its lobe choice quantizes the Fresnel
/// probability to steps of the grid, a bias of 1e-3 near total internal reflection.) (Before visible-normal sampling, back-facing microfacets gave rough glass 2–3 %
/// too much energy at such angles.)
pub(super) fn m1_rough_refraction_at_grazing_angles(rows: &mut Vec<Row>) {
    let (mut worst, mut gain, mut nan, mut at) = (0.0f64, 0.0f64, 0u32, String::new());
    for kind in [Kind::Ggx, Kind::Beckmann] {
        for alpha in [0.05, 0.3, 1.0] {
            let f = Microfacet::new(kind, alpha);
            let bsdf = Bsdf {
                lobe: Lobe::Dielectric { tint: DVec3::ONE, ior: IOR, facet: f },
                n: DVec3::Z,
            };
            for deg in [85.0, 89.9] {
                for side in [1.0, -1.0] {
                    let th = f64::to_radians(deg);
                    let wo = DVec3::new(th.sin(), 0.0, side * th.cos());
                    let mut points = PathSampler::new(Sampling::Sobol, 7, 7);
                    let k = 1u32 << 19;
                    let mut sum = 0.0;
                    for i in 0..k {
                        points.start(i);
                        let (u_lobe, u) = (points.next_1d(), points.next_2d());
                        if let Some(s) = bsdf.sample(wo, u_lobe, u) {
                            if !s.weight.is_finite() {
                                nan += 1;
                            } else {
                                sum += s.weight.x;
                            }
                        }
                    }
                    let mean = sum / f64::from(k);
                    let want = albedo_quadrature(&f, wo);
                    let err = (mean - want).abs();
                    eprintln!("M1 {kind:?} α {alpha} {deg}° side {side}: sampled {mean:.5}, quadrature {want:.5}");
                    gain = gain.max(mean - want);
                    if err > worst {
                        worst = err;
                        at = format!(
                            "{kind:?} α {alpha} {deg}° {}",
                            if side > 0.0 { "outside" } else { "inside" }
                        );
                    }
                }
            }
        }
    }
    rows.push(Row::new(
        "M1",
        format!("rough glass at 85°–89.9°, GGX/Beckmann α 0.05–1, in and out: sampled albedo vs quadrature, worst |difference| ({at})"),
        worst,
        1e-3,
    ));
    rows.push(Row::new(
        "M1",
        "rough glass at grazing angles: energy gained over the quadrature",
        gain.max(0.0),
        1e-3,
    ));
    rows.push(Row::new(
        "M1",
        "rough glass at grazing angles: NaN sample weights",
        f64::from(nan),
        0.0,
    ));
}

/// Rays inside a sphere: the camera inside a glass sphere (index 1.5) in a furnace of
/// radiance 1. Radiance over η² is invariant across a lossless interface, so smooth
/// glass shows exactly η² = 2.25 everywhere; rough glass (GGX α 0.3), which loses some
/// energy to single scattering, must not show more.
pub(super) fn inside_the_sphere(rows: &mut Vec<Row>) {
    for alpha in [0.0, 0.3] {
        let scene = Scene {
            camera: rta1::camera::Camera::thesis(
                DVec3::new(0.1, -0.2, 0.05),
                DVec3::new(0.2, 1.0, 0.1),
                0.8,
            ),
            objects: vec![Object {
                shape: Primitive::Sphere(Sphere { centre: DVec3::ZERO, radius: 1.0 }),
                material: Material {
                    colour: DVec3::ONE,
                    surface: Surface::Transparent { ior: IOR },
                    params: Params {
                        roughness: (alpha > 0.0).then_some(alpha),
                        ..Params::default()
                    },
                    texture: None,
                },
                ..Object::default()
            }],
            sky: Sky { horizon: DVec3::ONE, zenith: DVec3::ONE },
            ..Scene::default()
        };
        let img = pathtrace(&scene, 12, 12, 256);
        let bad = super::non_finite(&img);
        let n = img.pixels.len() as f64;
        let mean = img.pixels.iter().map(|p| f64::from(p[0])).sum::<f64>() / n;
        if alpha == 0.0 {
            rows.push(Row::new(
                "R2",
                format!("camera inside a smooth glass sphere in a furnace of 1: |mean − η²| (mean {mean:.5})"),
                (mean - IOR * IOR).abs(),
                1e-3,
            ));
        } else {
            rows.push(Row::new(
                "R2",
                format!("camera inside a rough (α 0.3) glass sphere in a furnace of 1: mean − η² (mean {mean:.5}), no gain"),
                (mean - IOR * IOR).max(0.0),
                1e-3,
            ));
        }
        rows.push(Row::new(
            "R2",
            format!("inside a glass sphere (α {alpha}): non-finite pixels"),
            f64::from(bad),
            0.0,
        ));
    }
}

/// Renders `scene` with `pathtrace` into memory.
fn pathtrace(scene: &Scene, w: u32, h: u32, spp: u32) -> rta2::image::ImageSink {
    let model = rta1::illum::pathtrace::PathTrace::default();
    let settings = rta::render::Settings {
        width: w,
        height: h,
        spp,
        max_depth: rta1::illum::pathtrace::DEFAULT_MAX_DEPTH,
        threads: Some(2),
        ..rta::render::Settings::default()
    };
    let mut sink = rta2::image::ImageSink::new();
    let _ = rta::render::render(scene, &model, &settings, &mut sink);
    sink
}
