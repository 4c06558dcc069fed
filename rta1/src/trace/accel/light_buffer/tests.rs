//! The light buffers against the plain loop: the same shadows and the same nearest hits.

use super::cells::{cell_cone, cell_of};
use super::*;
use crate::primitives::floor::Floor;
use crate::primitives::quadric::{Cylinder, Ellipsoid, Sphere};
use crate::sampling::Rng;
use crate::scene::material::{Material, Surface};
use crate::scene::{Lamp, Object};

impl Object {
    fn shape_centre(&self) -> DVec3 {
        match &self.shape {
            Primitive::Sphere(s) => s.centre,
            Primitive::Ellipsoid(e) => e.centre,
            Primitive::Cylinder(c) => c.centre,
            // The test scenes hold quadrics only.
            _ => DVec3::ZERO,
        }
    }
}

#[test]
fn every_direction_falls_in_a_cell_whose_cone_holds_it() {
    let mut rng = Rng::for_pixel(5, 6);
    for _ in 0..20_000 {
        let d = DVec3::new(rng.next_f64() - 0.5, rng.next_f64() - 0.5, rng.next_f64() - 0.5)
            .normalize();
        let c = cell_of(d, 8);
        let (face, rest) = (c / 64, c % 64);
        let (axis, half) = cell_cone(face, rest % 8, rest / 8, 8);
        assert!(axis.dot(d).clamp(-1.0, 1.0).acos() <= half + 1e-12, "{d:?} outside its cell {c}");
    }
}

/// `count` random spheres, ellipsoids and two cylinders: glass, mirrors and diffuse.
fn random_scene(count: usize, rng: &mut Rng) -> Scene {
    let mut u = || rng.next_f64();
    let mut objects = Vec::new();
    for k in 0..count {
        let c = DVec3::new(u() * 10.0 - 5.0, u() * 10.0 - 5.0, u() * 3.0);
        let surface = match k % 3 {
            0 => Surface::Transparent { ior: 1.5 },
            1 if k % 2 == 0 => Surface::Mirror,
            _ => Surface::Diffuse,
        };
        let shape = match k % 5 {
            0 => Primitive::Ellipsoid(Ellipsoid {
                centre: c,
                radii: DVec3::new(0.3 + u(), 0.3 + u(), 0.3 + u()),
            }),
            1 if k < 10 => Primitive::Cylinder(Cylinder { centre: c, radius: 0.2 + 0.3 * u() }),
            _ => Primitive::Sphere(Sphere { centre: c, radius: 0.2 + u() }),
        };
        objects.push(Object {
            shape,
            material: Material {
                colour: DVec3::new(0.9, 0.5 + 0.4 * u(), 0.7),
                surface,
                ..Material::default()
            },
            ..Object::default()
        });
    }
    let lamps = vec![
        Lamp { position: DVec3::new(4.0, -3.0, 9.0), colour: Rgb::ONE, radius: 0.0 },
        Lamp { position: DVec3::new(-1.0, 0.5, 1.5), colour: Rgb::ONE, radius: 0.0 },
    ];
    Scene {
        objects,
        lamps,
        floor: Some(Floor { colour1: Rgb::ONE, colour2: Rgb::ZERO }),
        ..Scene::default()
    }
}

/// The buffer's answer equals `Scene::transmittance` on shadow rays from random
/// points, through a scene of glass and opaque spheres, ellipsoids and cylinders.
#[test]
fn the_light_buffer_gives_the_same_shadows_as_the_full_loop() {
    let mut rng = Rng::for_pixel(9, 9);
    // Three objects: too few for buffers, shadow rays test them all in one loop.
    for (scene, least) in [(random_scene(40, &mut rng), 1000), (random_scene(3, &mut rng), 100)] {
        shadows_match(&scene, least, &mut rng);
    }
}

/// Shadow rays from random points, and camera rays from three eyes: the buffers'
/// answers equal the full loop's, each kind of answer seen at least `least` times.
fn shadows_match(scene: &Scene, least: usize, rng: &mut Rng) {
    let mut u = || rng.next_f64();
    let index = SceneIndex::new(scene);
    let buffers = &index.light_buffers;
    let (mut lit, mut dark, mut tinted) = (0, 0, 0);
    let mut cache = [ShadowMemo::default(); 2];
    let mut last = DVec3::ZERO;
    for k in 0..30_000 {
        // Every third point near the one before, as a pixel's samples are: the memo's
        // last cell is then used again, near the cell's edge too.
        let p = match k % 3 {
            0 => DVec3::new(u() * 14.0 - 7.0, u() * 14.0 - 7.0, u() * 4.0),
            _ => last + DVec3::new(u() - 0.5, u() - 0.5, u() - 0.5) * 0.05,
        };
        last = p;
        for (n, lamp) in scene.lamps.iter().enumerate() {
            let ray = Ray::new(p, lamp.position - p);
            let t_max = (lamp.position - p).length();
            for refraction in [true, false] {
                let want = scene.transmittance(&Query::new(&ray).within(t_max), refraction);
                assert_eq!(
                    buffers.transmittance(&index, n, p - lamp.position, &ray, t_max, refraction),
                    want,
                    "{ray:?}"
                );
                // With the last blocker remembered across rays (the shadow cache).
                assert_eq!(
                    buffers.shadow(
                        &index,
                        n,
                        p - lamp.position,
                        &ray,
                        t_max,
                        refraction,
                        &mut cache[n]
                    ),
                    want,
                    "{ray:?}"
                );
                match want {
                    w if w == Rgb::ONE => lit += 1,
                    w if w == Rgb::ZERO => dark += 1,
                    _ => tinted += 1,
                }
            }
        }
    }
    assert!(
        lit > least && dark > least && tinted > least,
        "all cases exercised: {lit} {dark} {tinted}"
    );

    // Camera rays from an eye among the objects, and one inside a sphere: the eye's
    // buffer finds the same nearest hit as the full loop.
    for eye in
        [DVec3::new(0.5, -9.0, 2.0), DVec3::new(0.0, 0.0, 1.0), scene.objects[2].shape_centre()]
    {
        let scene =
            Scene { camera: crate::camera::Camera::thesis(eye, DVec3::Y, 1.0), ..scene.clone() };
        let index = SceneIndex::new(&scene);
        let buffers = &index.light_buffers;
        let mut hits = 0;
        for _ in 0..30_000 {
            let ray = Ray::new(eye, DVec3::new(u() - 0.5, u() - 0.5, u() - 0.5));
            let want = scene.closest(&Query::new(&ray));
            assert_eq!(buffers.closest(&index, &ray, f64::INFINITY, false), want, "{ray:?}");
            hits += usize::from(matches!(want, Some((_, HitId::Object(_)))));
        }
        assert!(hits > least, "camera rays hit objects: {hits}");
    }
}

/// The pixel blocks' lists: camera rays through random points of random pixels
/// (their corners included) of an image whose sides are not multiples of the block,
/// from an eye outside the objects and one inside a sphere.
#[test]
fn camera_rays_through_a_pixel_meet_only_its_blocks_candidates() {
    let mut rng = Rng::for_pixel(11, 3);
    let base = random_scene(40, &mut rng);
    let (nx, ny) = (203, 141);
    for eye in [DVec3::new(0.5, -9.0, 2.0), base.objects[2].shape_centre()] {
        let scene = Scene {
            camera: crate::camera::Camera::thesis(eye, DVec3::new(0.1, 1.0, -0.2), 0.8),
            ..base.clone()
        };
        let index = SceneIndex::new(&scene);
        let buffers = &index.light_buffers;
        let (mut hits, mut listed) = (0, 0);
        for n in 0..40_000 {
            let (i, j) =
                ((rng.next_f64() * f64::from(nx)) as u32, (rng.next_f64() * f64::from(ny)) as u32);
            let (dx, dy) = match n % 4 {
                0 => (0.0, 0.0),
                1 => (1.0, 1.0),
                _ => (rng.next_f64(), rng.next_f64()),
            };
            let ray = scene.camera.ray(f64::from(i) + dx, f64::from(j) + dy, nx, ny);
            let Some(candidates) = buffers.camera_candidates(&scene, i, j, nx, ny) else {
                panic!("no lists")
            };
            let want = scene.closest(&Query::new(&ray));
            assert_eq!(
                buffers.closest_among(&scene, candidates, &ray, f64::INFINITY, false),
                want,
                "{ray:?}"
            );
            hits += usize::from(matches!(want, Some((_, HitId::Object(_)))));
            listed += candidates.len();
        }
        assert!(hits > 1000, "camera rays hit objects: {hits}");
        // The lists are short: a block sees a small part of the scene.
        assert!(listed < 40_000 * 8, "{listed} candidates listed for 40 000 rays");
        // Another image size, or a lens: no lists.
        assert_eq!(buffers.camera_candidates(&scene, 0, 0, nx + 1, ny), None);
        let lens = Scene {
            camera: crate::camera::Camera { aperture: 0.1, ..scene.camera },
            ..scene.clone()
        };
        assert_eq!(LightBuffers::new(&lens).camera_candidates(&lens, 0, 0, nx, ny), None);
    }
}

/// Mirror and glass rays leaving the surfaces of the objects with cells, and rays
/// from anywhere through the flat loop: the same nearest hit as the full loop.
#[test]
fn secondary_rays_meet_the_same_nearest_hit_as_the_full_loop() {
    let mut rng = Rng::for_pixel(2, 7);
    let scene = random_scene(40, &mut rng);
    let index = SceneIndex::new(&scene);
    let buffers = &index.light_buffers;
    let mut u = || rng.next_f64() - 0.5;
    let (mut from_cells, mut hits) = (0, 0);
    for (k, o) in scene.objects.iter().enumerate() {
        let with_cells = buffers.object_buffer(&scene, k).is_some();
        assert_eq!(
            with_cells,
            !matches!(o.shape, Primitive::Cylinder(_)) && o.material.surface != Surface::Diffuse,
            "object {k}"
        );
        for _ in 0..2_000 {
            // A surface point, and a ray leaving it to either side.
            let sp = o.shape.shape().surface_at(o.shape_centre() + DVec3::new(u(), u(), u()));
            let ray =
                Ray::spawn(sp.point, sp.normal, sp.err, DVec3::new(u(), u(), u()).normalize());
            let want = scene.closest(&Query::new(&ray));
            assert_eq!(
                buffers.closest_from(&index, Some(k as u32), &ray, f64::INFINITY, false),
                want,
                "object {k}, {ray:?}"
            );
            let b = buffers.object_buffer(&scene, k);
            from_cells += usize::from(
                b.is_some_and(|b| (ray.origin - b.cells.apex).length_squared() <= b.limit2),
            );
            hits += usize::from(matches!(want, Some((_, HitId::Object(n))) if n as usize != k));
        }
    }
    assert!(
        from_cells > 20_000 && hits > 5_000,
        "{from_cells} rays used cells, {hits} met another object"
    );
    assert!(buffers.flat.is_some(), "40 objects: the flat loop");
    for _ in 0..30_000 {
        let ray = Ray::new(DVec3::new(u(), u(), 0.3 + u()) * 12.0, DVec3::new(u(), u(), u()));
        let want = scene.closest(&Query::new(&ray));
        assert_eq!(buffers.closest(&index, &ray, f64::INFINITY, false), want, "{ray:?}");
    }
}
