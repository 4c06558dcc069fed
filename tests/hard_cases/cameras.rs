//! Rows K3 (the panorama's poles and seam) and K4 (the fisheye's rim) of the catalogue:
//! the directions where a projection's formula degenerates — every longitude at a pole,
//! the two ends of the seam, the image circle's edge and a 360° fisheye's rim, which
//! looks straight back — stay finite, unit and where the closed form puts them, and
//! whole renders through them have no non-finite pixel.

use super::{non_finite, opaque, render_image, Row};
use glam::DVec3;
use rta1::camera::{Camera, Projection};
use rta1::primitives::quadric::Sphere;
use rta1::primitives::Primitive;
use rta1::scene::{Lamp, Scene, Sky};
use std::f64::consts::PI;

/// A scene around the eye (spheres on every side, one above, one below) seen by `c`.
fn around(c: Camera) -> Scene {
    let mut objects = Vec::new();
    for (k, centre) in [
        DVec3::new(0.0, 4.0, 0.0),
        DVec3::new(0.0, -4.0, 0.0),
        DVec3::new(4.0, 0.0, 0.0),
        DVec3::new(-4.0, 0.0, 0.0),
        DVec3::new(0.0, 0.0, 4.0),
        DVec3::new(0.0, 0.0, -4.0),
    ]
    .into_iter()
    .enumerate()
    {
        let radius = 0.5 + 0.2 * k as f64;
        objects.push(opaque(Primitive::Sphere(Sphere { centre, radius })));
    }
    Scene {
        camera: c,
        objects,
        lamps: vec![Lamp { position: DVec3::new(1.0, 1.0, 1.0), ..Lamp::default() }],
        sky: Sky { horizon: DVec3::splat(0.2), zenith: DVec3::splat(0.6) },
        ..Scene::default()
    }
}

/// The bases the rows are checked on: level, tilted, and looking straight up (the
/// fallback up vector) and straight down.
fn cameras(projection: Projection) -> Vec<Camera> {
    [DVec3::Y, DVec3::new(0.3, 1.0, -0.4), DVec3::Z, -DVec3::Z]
        .into_iter()
        .map(|d| Camera { projection, ..Camera::thesis(DVec3::new(0.1, -0.2, 0.3), d, 1.0) })
        .collect()
}

pub(super) fn k3_panorama_poles_and_seam(rows: &mut Vec<Row>) {
    let (mut worst, mut bad) = (0.0f64, 0u32);
    for c in cameras(Projection::Panorama) {
        for (nx, ny) in [(64u32, 32u32), (7, 3), (1, 1)] {
            for k in 0..=16 {
                let px = f64::from(nx) * f64::from(k) / 16.0;
                // The top and bottom rows' edges are the poles, straight along ±v for
                // every longitude; the left and right edges are the seam, behind.
                for (py, want) in [(0.0, c.v), (f64::from(ny), -c.v)] {
                    let d = c.ray(px, py, nx, ny).dir;
                    bad += u32::from(!d.is_finite());
                    worst = worst.max((d - want).length());
                }
                let mid = f64::from(ny) / 2.0;
                for edge in [0.0, f64::from(nx)] {
                    let d = c.ray(edge, mid, nx, ny).dir;
                    bad += u32::from(!d.is_finite());
                    worst = worst.max((d + c.dir).length());
                }
            }
        }
    }
    let level = around(cameras(Projection::Panorama)[0]);
    let up = around(cameras(Projection::Panorama)[2]);
    let pixels = non_finite(&render_image(&level, 64, 32, 4, 3))
        + non_finite(&render_image(&up, 33, 17, 4, 3));
    rows.push(Row::new(
        "K3",
        "panorama: pole rows vs ±v and seam vs −d, 4 bases incl. looking along the zenith",
        worst,
        1e-15,
    ));
    rows.push(Row::new(
        "K3",
        "non-finite directions and pixels (poles, seam)",
        f64::from(bad + pixels),
        0.0,
    ));
}

pub(super) fn k4_fisheye_rim(rows: &mut Vec<Row>) {
    let (mut worst, mut bad, mut wrongly_covered) = (0.0f64, 0u32, 0u32);
    for fov in [1.0f64, 180.0, 359.0, 360.0] {
        for c in cameras(Projection::Fisheye { fov }) {
            let (nx, ny) = (48u32, 32u32);
            for k in 0..64 {
                // Points on the image circle (ρ = 1, where θ = fov/2) and just outside it.
                let a = 2.0 * PI * f64::from(k) / 64.0;
                let (px, py) = (24.0 + 16.0 * a.cos(), 16.0 - 16.0 * a.sin());
                let d = c.ray(px, py, nx, ny).dir;
                bad += u32::from(!d.is_finite() || (d.length() - 1.0).abs() > 1e-12);
                let angle = d.cross(c.dir).length().atan2(d.dot(c.dir));
                worst = worst.max((angle - (fov / 2.0).to_radians()).abs());
                let (ox, oy) = (24.0 + 16.001 * a.cos(), 16.0 - 16.001 * a.sin());
                wrongly_covered += u32::from(c.covers(ox, oy, nx, ny));
                bad += u32::from(!c.ray(ox, oy, nx, ny).dir.is_finite());
            }
            bad += u32::from(!c.ray(24.0, 16.0, nx, ny).dir.is_finite());
        }
    }
    let wide = around(cameras(Projection::Fisheye { fov: 360.0 })[2]);
    let pixels = non_finite(&render_image(&wide, 48, 32, 4, 3));
    rows.push(Row::new(
        "K4",
        "fisheye: angle from the axis on the image circle vs fov/2 (1°, 180°, 359°, 360°), rad",
        worst,
        1e-12,
    ));
    rows.push(Row::new(
        "K4",
        "non-finite or non-unit directions, pixels, and points just outside the circle covered",
        f64::from(bad + pixels + wrongly_covered),
        0.0,
    ));
}
