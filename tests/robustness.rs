//! Whole-scene robustness: the same scene translated by 10⁵ and scaled by 10⁻³ and 10⁴
//! renders the same image up to the offset floor (see `rta1::ray`), with no acne and
//! with its contact shadow; a hall of mirrors stops at depth 256 without overflowing a
//! worker's stack.

use crate::hard_cases::{acne_count, non_finite, render_image, scaled_scene};
use crate::support::{rta_command, scratch};
use glam::DVec3;
use rta1::primitives::Shape;
use rta1::scene::HitId;
use rta1::scene::Query;

#[test]
fn translated_and_scaled_scenes_render_the_same_image() {
    let (w, h) = (160, 120);
    let base = render_image(&scaled_scene(1.0, DVec3::ZERO), w, h, 1, 5);
    let base8 = base.to_rgb8(rta2::image::Encoding::Srgb);
    let (acne0, _) = acne_count(&scaled_scene(1.0, DVec3::ZERO), w, h);
    println!("| scene | max linear diff | 8-bit channels off by > 1 | acne (self-hits) / rays |\n|---|---|---|---|");
    println!("| baseline | 0 | 0 | {acne0} |");
    assert_eq!(acne0, 0);
    for (scale, shift) in [(1.0, 1e5), (1e-3, 0.0), (1e4, 0.0), (1e4, 1e5), (1e-3, 1e5)] {
        let scene = scaled_scene(scale, DVec3::new(shift, shift, 0.0));
        let img = render_image(&scene, w, h, 1, 5);
        let max = base
            .pixels
            .iter()
            .flatten()
            .zip(img.pixels.iter().flatten())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f32, f32::max);
        let off = base8
            .iter()
            .zip(img.to_rgb8(rta2::image::Encoding::Srgb))
            .filter(|(a, b)| a.abs_diff(*b) > 1)
            .count();
        let (acne, rays) = acne_count(&scene, w, h);
        println!("| scale {scale:e}, shift {shift:e} | {max:.2e} | {off} | {acne} / {rays} |");
        assert_eq!(non_finite(&img), 0);
        assert_eq!(acne, 0, "acne at scale {scale}, shift {shift}");
        assert_eq!(off, 0, "image differs at scale {scale}, shift {shift}");
        assert!(max <= 1e-5, "linear difference {max} at scale {scale}, shift {shift}");
    }
}

#[test]
fn a_sphere_resting_on_the_floor_casts_its_contact_shadow() {
    // Floor pixels near the contact that the lamp cannot see (reference: the segment to
    // the lamp passes through the sphere by more than 1e-9 of its radius) must show the
    // ambient light only: (N·Z + 1)·0.5 · 0.2 · 0.7 = 0.14.
    for (scale, shift) in [(1.0, 0.0), (1e-3, 1e5), (1e4, 0.0)] {
        let scene = scaled_scene(scale, DVec3::new(shift, shift, 0.0));
        let (w, h) = (320, 240);
        let img = render_image(&scene, w, h, 1, 5);
        let sphere = match scene.objects[0].shape {
            rta1::primitives::Primitive::Sphere(s) => s,
            _ => unreachable!(),
        };
        let contact = DVec3::new(sphere.centre.x, sphere.centre.y, 0.0);
        let lamp = scene.lamps[0].position;
        let (mut near, mut shadowed, mut leaks) = (0, 0, 0);
        for j in 0..h {
            for i in 0..w {
                let ray = scene.camera.ray(f64::from(i) + 0.5, f64::from(j) + 0.5, w, h);
                let Some((t, HitId::Floor)) = scene.closest(&Query::new(&ray)) else {
                    continue;
                };
                let p = ray.at(t);
                if (p - contact).length() > 0.5 * scale {
                    continue;
                }
                near += 1;
                let d = (lamp - p).normalize();
                let f = p - sphere.centre;
                let perp = (f - d * f.dot(d)).length();
                if perp < sphere.radius * (1.0 - 1e-9) && f.dot(d) < 0.0 {
                    shadowed += 1;
                    let px = img.get(i, j);
                    if (f64::from(px[0]) - 0.14).abs() > 1e-6 {
                        leaks += 1;
                    }
                }
            }
        }
        println!("scale {scale:e} shift {shift:e}: {near} floor pixels near the contact, {shadowed} in the sphere's shadow, {leaks} lit");
        assert!(shadowed > 20, "set-up: the contact shadow is in view");
        assert_eq!(leaks, 0);
        assert!(sphere.contains(sphere.centre), "sanity");
    }
}

#[test]
fn a_hall_of_mirrors_stops_at_depth_256_in_the_cli() {
    // The eye inside a mirror ball, 256 bounces per pixel: the worker threads' 64 MB
    // stacks hold the recursion.
    let dir = scratch("hall");
    let scene = dir.join("hall.rta");
    // Raised above the floor (z = 0), which every .rta scene has.
    let text = "0.1 0 10.2\n0.3 1 0.1\n1\n0\n0\n1\n 0 0 10  0.99 0.99 0.99  5  1\n1\n 0 0 13  5 5 5  0\n1 1 1\n0 0 0\n0.2 0.2 0.2\n1 1 1\n0 0 1\n";
    let _ = std::fs::write(&scene, text);
    let out = dir.join("hall.png");
    let o = rta_command([
        "render",
        &scene.display().to_string(),
        "-o",
        &out.display().to_string(),
        "--width",
        "24",
        "--height",
        "16",
        "--max-depth",
        "256",
        "--stats",
    ])
    .output();
    let (code, err) = o
        .map(|o| (o.status.code(), String::from_utf8_lossy(&o.stderr).into_owned()))
        .unwrap_or_default();
    println!("{err}");
    assert_eq!(code, Some(0), "{err}");
    // 384 camera rays, each bounced 256 times, then cut.
    assert!(err.contains("reflection 98304 "), "{err}");
    assert!(err.contains("depth-limited rays 384 "), "{err}");
    assert!(out.exists());
}
