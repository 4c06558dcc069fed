//! Walkthrough, program 1: how pixel (i, j) becomes a ray (thesis §4.3.1–4.3.3).
//!
//! `cargo run --release --example 01_ray_through_a_pixel -- [WIDTH HEIGHT]`
//!
//! Builds the observer of the default scene, then for a few pixels computes the ray by
//! hand, exactly as the thesis writes it, and compares it with `Camera::ray`.

use glam::DVec3;
use rta1::camera::Camera;
use rta1::ZENITH;
use std::fmt::Write as _;

/// One pixel's ray, computed by hand from the thesis's formulas.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandRay {
    /// Pixel column.
    pub i: u32,
    /// Pixel row (0 at the top).
    pub j: u32,
    /// The point `P` on the image plane.
    pub p: DVec3,
    /// The unit direction `(P − EYE) / |P − EYE|`.
    pub dir: DVec3,
    /// Angle between this direction and `Camera::ray`'s, in radians.
    pub disagreement: f64,
}

/// The thesis's construction for pixel `(i, j)` of an `nx × ny` image.
pub fn ray_by_hand(
    eye: DVec3,
    dirvision: DVec3,
    df: f64,
    i: u32,
    j: u32,
    nx: u32,
    ny: u32,
) -> HandRay {
    let d = dirvision.normalize();
    let u = d.cross(ZENITH).normalize(); // u = DIRVISION × CENIT
    let v = u.cross(d); //                  v = u × DIRVISION
    let o = eye + df * d; //                O = EYE + df · DIRVISION
    let (tx, ty) = (1.0 / f64::from(ny), 1.0 / f64::from(ny)); // square pixels, plane 1 unit tall
    let x = (f64::from(i) + 0.5 - f64::from(nx) / 2.0) * tx; // the centre of the cell
    let y = (f64::from(ny) / 2.0 - (f64::from(j) + 0.5)) * ty;
    let p = o + y * v + x * u; //           P = O + y·v + x·u
    let dir = (p - eye).normalize();
    let camera = Camera::thesis(eye, dirvision, df);
    let library = camera.ray(f64::from(i) + 0.5, f64::from(j) + 0.5, nx, ny);
    HandRay { i, j, p, dir, disagreement: dir.angle_between(library.dir) }
}

/// Runs the program for an `nx × ny` image and returns what it prints.
pub fn run(nx: u32, ny: u32) -> Result<String, rta::Error> {
    let scene = rta::scene::load(None)?;
    let c = scene.camera;
    let mut out = String::new();
    let _ =
        writeln!(out, "observer: eye {}  direction {}  focal distance {}", c.eye, c.dir, c.focal);
    let _ = writeln!(out, "image plane basis: u {:.4}  v {:.4}", c.u, c.v);
    for (i, j) in [(0, 0), (nx / 2, ny / 2), (nx - 1, 0), (0, ny - 1), (nx - 1, ny - 1)] {
        let h = ray_by_hand(c.eye, c.dir, c.focal, i, j, nx, ny);
        let _ = writeln!(
            out,
            "pixel ({:>4}, {:>4})  P = {:.4}  direction {:.4}  (differs from Camera::ray by {:.1e} rad)",
            h.i, h.j, h.p, h.dir, h.disagreement
        );
    }
    Ok(out)
}

fn main() -> std::process::ExitCode {
    let args: Vec<u32> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    let (nx, ny) = match args[..] {
        [w, h, ..] if w > 0 && h > 0 => (w, h),
        _ => (320, 200),
    };
    match run(nx, ny) {
        Ok(text) => {
            print!("{text}");
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("01_ray_through_a_pixel: {e}");
            std::process::ExitCode::from(e.exit_code())
        }
    }
}
