//! A diffuse sphere lit by one lamp, with no ambient light and a black floor and sky:
//! every pixel on the sphere equals `cos θ / d² · I · C`, every other pixel is 0.
//!
//! The expected image is computed here from the camera formulas of the thesis (spec §3)
//! and the textbook ray–sphere quadratic, independently of rta1's camera and
//! intersection code.

use glam::DVec3;
use rta::render::{render, Settings};
use rta1::illum::create;
use rta2::image::ImageSink;

const SCENE: &str = "
0 -3.2 1.2   # eye
0 1 -0.1     # view direction
1.1          # focal distance
0 0
1
  0.3 0 1   0.8 0.6 0.4   1   0
1
  2.5 -4 5   30 24 18   0
0 0 0   0 0 0   0 0 0   0 0 0   0 0 0
";

/// The value the thesis model must give at pixel `(i, j)`, from first principles.
fn expected(i: u32, j: u32, nx: u32, ny: u32) -> DVec3 {
    let (eye, dir, df) = (DVec3::new(0.0, -3.2, 1.2), DVec3::new(0.0, 1.0, -0.1).normalize(), 1.1);
    let u = dir.cross(DVec3::Z).normalize();
    let v = u.cross(dir);
    let t = 1.0 / f64::from(ny);
    let x = (f64::from(i) + 0.5 - f64::from(nx) / 2.0) * t;
    let y = (f64::from(ny) / 2.0 - (f64::from(j) + 0.5)) * t;
    let p = eye + df * dir + y * v + x * u;
    let d = (p - eye).normalize();
    // |eye + s d − c|² = r²
    let (c, r) = (DVec3::new(0.3, 0.0, 1.0), 1.0);
    let f = eye - c;
    let (b, cc) = (f.dot(d), f.dot(f) - r * r);
    let disc = b * b - cc;
    if disc < 0.0 {
        return DVec3::ZERO;
    }
    let s = -b - disc.sqrt();
    let hit = eye + s * d;
    let n = (hit - c) / r;
    let lp = DVec3::new(2.5, -4.0, 5.0) - hit;
    let cos = n.dot(lp.normalize());
    if cos <= 0.0 {
        return DVec3::ZERO;
    }
    cos / lp.length_squared() * DVec3::new(30.0, 24.0, 18.0) * DVec3::new(0.8, 0.6, 0.4)
}

#[test]
fn a_diffuse_sphere_under_one_lamp_matches_cos_theta_over_d_squared() {
    let scene =
        rta::scene::rta_file::parse("closed-form.rta", SCENE).unwrap_or_else(|e| panic!("{e}"));
    let model = create("thesis").unwrap_or_else(|e| panic!("{e}"));
    let (nx, ny) = (96, 72);
    let settings = Settings { width: nx, height: ny, threads: Some(2), ..Settings::default() };
    let mut img = ImageSink::new();
    render(&scene, model.as_ref(), &settings, &mut img).unwrap_or_else(|e| panic!("{e}"));

    let mut brightest = 0.0f64;
    let mut want = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let e = expected(i, j, nx, ny);
            brightest = brightest.max(e.max_element());
            want.push((i, j, e));
        }
    }
    let tolerance = brightest / 512.0;
    let (mut on, mut off, mut worst) = (0, 0, 0.0f64);
    for (i, j, e) in want {
        let got = img.get(i, j).map(f64::from);
        if e == DVec3::ZERO {
            off += 1;
            assert_eq!(got, [0.0; 3], "pixel ({i}, {j}) off the sphere must be exactly 0");
        } else {
            on += 1;
            for k in 0..3 {
                worst = worst.max((got[k] - e[k]).abs());
                assert!(
                    (got[k] - e[k]).abs() <= tolerance,
                    "pixel ({i}, {j}) channel {k}: got {}, want {}",
                    got[k],
                    e[k]
                );
            }
        }
    }
    println!("closed form: {on} sphere pixels, {off} zero pixels, worst error {worst:.3e} (tolerance {tolerance:.3e})");
    assert!(on > 500 && off > 500, "the sphere must cover part of the image, not all of it");
}
