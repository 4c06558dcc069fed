//! Hard cases T1–T6 and B1–B2 of `tests/HARD_CASES.md`: watertight triangles,
//! re-intersection, pbrt's bad case, degenerate triangles, coplanar faces, a mesh far
//! from the origin, and the BVH against the brute-force loop (and packet traversal against
//! single rays). Each test prints its figure and asserts the threshold.

#![allow(clippy::unwrap_used, clippy::needless_update)]

use glam::DVec3;
use rta::render::{render, Settings};
use rta1::primitives::mesh::{Mesh, Shading};
use rta1::primitives::quadric::{Cylinder, Ellipsoid, Sphere};
use rta1::primitives::Primitive;
use rta1::ray::Ray;
use rta1::sampling::Rng;
use rta1::scene::material::{Material, Surface};
use rta1::scene::Query;
use rta1::scene::{HitId, Object, Scene};
use rta1::trace::accel::SceneIndex;
use rta2::image::ImageSink;
use std::sync::Arc;

/// A uniformly random unit vector.
pub fn random_dir(rng: &mut Rng) -> DVec3 {
    let z = 2.0 * rng.next_f64() - 1.0;
    let phi = std::f64::consts::TAU * rng.next_f64();
    let s = (1.0 - z * z).max(0.0).sqrt();
    DVec3::new(s * phi.cos(), s * phi.sin(), z)
}

/// A closed icosphere of radius 1 (subdivided `level` times), outward faces.
pub fn icosphere(level: u32) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut v: Vec<DVec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| DVec3::new(x, y, z).normalize())
    .collect();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..level {
        let mut mid = std::collections::HashMap::new();
        let mut m = |a: u32, b: u32, v: &mut Vec<DVec3>| -> u32 {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                v.push((v[a as usize] + v[b as usize]).normalize());
                (v.len() - 1) as u32
            })
        };
        let mut nf = Vec::new();
        for [a, b, c] in f {
            let (ab, bc, ca) = (m(a, b, &mut v), m(b, c, &mut v), m(c, a, &mut v));
            nf.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        f = nf;
    }
    (v, f)
}

/// A flat n × n grid of unit squares (two triangles each) in the plane z = `z`, from
/// (x0, y0): a "floor made of triangles", zero-thickness boxes everywhere.
pub fn grid(n: u32, x0: f64, y0: f64, z: f64) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mut v = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            v.push(DVec3::new(x0 + f64::from(i), y0 + f64::from(j), z));
        }
    }
    (v, rta1::primitives::mesh::grid_triangles(n))
}

fn mesh_object(scene: &mut Scene, mesh: Mesh, colour: DVec3, surface: Surface) {
    scene.meshes.push(Arc::new(mesh));
    let id = (scene.meshes.len() - 1) as u32;
    scene.objects.push(Object {
        shape: Primitive::Mesh(id),
        material: Material { colour, surface, ..Material::default() },
        ..Object::default()
    });
}

#[test]
fn t1_a_closed_mesh_leaks_no_ray_shot_from_inside_through_its_vertices_and_edges() {
    let (v, f) = icosphere(3);
    let mesh = Mesh::new(v.clone(), f.clone(), None);
    let mut scene = Scene::default();
    mesh_object(&mut scene, mesh, DVec3::ONE, Surface::Diffuse);
    let index = SceneIndex::new(&scene);
    let mut rng = Rng::for_pixel(1, 0);
    let (mut rays, mut escapes) = (0u64, 0u64);
    for k in 0..300_000u32 {
        let o = 0.5 * DVec3::new(rng.next_f64() - 0.5, rng.next_f64() - 0.5, rng.next_f64() - 0.5);
        let tri = f[(rng.next_u32() as usize) % f.len()];
        let (a, b) = (v[tri[0] as usize], v[tri[1] as usize]);
        // Aim at a vertex, at an edge's midpoint, or at a random point of an edge.
        let target = match k % 3 {
            0 => a,
            1 => 0.5 * (a + b),
            _ => a.lerp(b, rng.next_f64()),
        };
        let ray = Ray::new(o, target - o);
        rays += 1;
        if index.closest(&Query::new(&ray)).is_none() {
            escapes += 1;
        }
    }
    println!("T1 watertight: {escapes} escapes of {rays} rays from inside through vertices and edges (threshold 0)");
    assert_eq!(escapes, 0);
}

#[test]
fn t2_a_ray_spawned_from_a_triangle_never_hits_it_again() {
    let mut rng = Rng::for_pixel(2, 0);
    let p_exp = |rng: &mut Rng| {
        let mut c = || {
            let sign = if rng.next_f64() < 0.5 { -1.0 } else { 1.0 };
            sign * 10f64.powf(-8.0 + 16.0 * rng.next_f64())
        };
        DVec3::new(c(), c(), c())
    };
    let (mut spawned, mut rehits, mut tested) = (0u64, 0u64, 0u64);
    for _ in 0..1000 {
        let (a, b, c) = (p_exp(&mut rng), p_exp(&mut rng), p_exp(&mut rng));
        let mut scene = Scene::default();
        mesh_object(
            &mut scene,
            Mesh::new(vec![a, b, c], vec![[0, 1, 2]], None),
            DVec3::ONE,
            Surface::Diffuse,
        );
        for _ in 0..1000 {
            // A random point of the triangle, seen from a random origin.
            let (u, w) = (rng.next_f64(), rng.next_f64());
            let (u, w) = if u + w > 1.0 { (1.0 - u, 1.0 - w) } else { (u, w) };
            let p = a + u * (b - a) + w * (c - a);
            let o = p_exp(&mut rng);
            let ray = Ray::new(o, p - o);
            if !ray.is_valid() {
                continue;
            }
            tested += 1;
            let Some((t, id)) = scene.closest(&Query::new(&ray)) else { continue };
            let hit = scene.surface_hit_at(&ray, t, id, 0.0, Shading::Flat);
            let out = hit.spawn(random_dir(&mut rng));
            spawned += 1;
            if scene.closest(&Query::new(&out)).is_some() {
                rehits += 1;
            }
        }
    }
    println!("T2 reintersect: {rehits} re-hits of {spawned} spawned rays ({tested} rays aimed at 1000 log-uniform triangles; threshold 0)");
    assert!(spawned > 500_000, "too few hits to spawn from: {spawned}");
    assert_eq!(rehits, 0);
}

#[test]
fn t3_pbrts_bad_case_misses() {
    let p = [
        DVec3::new(-1113.45459, -79.049614, -56.2431908),
        DVec3::new(-1113.45459, -87.0922699, -56.2431908),
        DVec3::new(-1113.45459, -79.2090149, -56.2431908),
    ];
    let mut scene = Scene::default();
    mesh_object(
        &mut scene,
        Mesh::new(p.to_vec(), vec![[0, 1, 2]], None),
        DVec3::ONE,
        Surface::Diffuse,
    );
    let o = DVec3::new(-1081.47925, 99.9999542, 87.7701111);
    let d = DVec3::new(-32.1072998, -183.355865, -144.607635);
    let hit = scene.closest(&Query::new(&Ray::new(o, d)).within(0.9999 * d.length()));
    println!("T3 pbrt BadCases: {hit:?} (expected None)");
    assert_eq!(hit, None);
}

#[test]
fn t4_degenerate_sliver_and_needle_triangles_give_no_nan_and_zero_area_is_never_hit() {
    let z = 5.0;
    let tris: Vec<(&str, [DVec3; 3], bool)> = vec![
        (
            "collinear",
            [DVec3::new(-1.0, 0.0, z), DVec3::new(0.0, 0.0, z), DVec3::new(1.0, 0.0, z)],
            true,
        ),
        ("point", [DVec3::new(0.0, 0.0, z); 3], true),
        (
            "two equal vertices",
            [DVec3::new(-1.0, 0.0, z), DVec3::new(-1.0, 0.0, z), DVec3::new(1.0, 0.0, z)],
            true,
        ),
        (
            "sliver 1e-7",
            [DVec3::new(-1.0, 0.0, z), DVec3::new(1.0, 0.0, z), DVec3::new(0.0, 1e-7, z)],
            false,
        ),
        (
            "needle 1e-7",
            [DVec3::new(0.0, -1.0, z), DVec3::new(1e-7, 1.0, z), DVec3::new(-1e-7, 1.0, z)],
            false,
        ),
    ];
    let mut rng = Rng::for_pixel(4, 0);
    let (mut nan, mut zero_area_hits, mut rays) = (0u64, 0u64, 0u64);
    for (name, p, zero_area) in &tris {
        let mut scene = Scene::default();
        mesh_object(
            &mut scene,
            Mesh::new(p.to_vec(), vec![[0, 1, 2]], None),
            DVec3::ONE,
            Surface::Diffuse,
        );
        let mut hits = 0;
        for _ in 0..100_000 {
            let target = DVec3::new(2.0 * rng.next_f64() - 1.0, 2e-7 * rng.next_f64() - 1e-7, z);
            let ray = Ray::new(DVec3::new(0.0, 0.0, 0.0), target);
            rays += 1;
            if let Some((t, id)) = scene.closest(&Query::new(&ray)) {
                hits += 1;
                let h = scene.surface_hit(&ray, t, id);
                if !(t.is_finite()
                    && h.point.is_finite()
                    && h.normal.is_finite()
                    && h.err.is_finite())
                {
                    nan += 1;
                }
                if *zero_area {
                    zero_area_hits += 1;
                }
            }
        }
        println!("T4 {name}: {hits} hits of 100000 rays");
    }
    println!("T4 degenerate: {nan} NaN/Inf hits, {zero_area_hits} hits on zero-area triangles, {rays} rays (thresholds 0, 0)");
    assert_eq!(nan, 0);
    assert_eq!(zero_area_hits, 0);
}

fn coplanar_scene() -> Scene {
    // The same square twice in one mesh, and again as a second object, in three colours.
    let (v, f) = grid(4, -2.0, -2.0, 0.0);
    let mut f2 = f.clone();
    f2.extend(f.iter().copied());
    let mut scene = Scene {
        camera: rta1::camera::Camera::thesis(
            DVec3::new(0.3, -6.0, 4.0),
            DVec3::new(0.0, 1.0, -0.7),
            1.2,
        ),
        lamps: vec![rta1::scene::Lamp {
            position: DVec3::new(3.0, -3.0, 6.0),
            colour: DVec3::splat(60.0),
            radius: 0.0,
        }],
        ambient: DVec3::splat(0.2),
        ..Scene::default()
    };
    mesh_object(
        &mut scene,
        Mesh::new(v.clone(), f2, None),
        DVec3::new(0.9, 0.1, 0.1),
        Surface::Diffuse,
    );
    mesh_object(&mut scene, Mesh::new(v, f, None), DVec3::new(0.1, 0.9, 0.1), Surface::Diffuse);
    scene
}

fn render_image(scene: &Scene, threads: usize, w: u32, h: u32) -> Vec<[f32; 3]> {
    let model = rta1::illum::create("thesis").unwrap();
    let mut sink = ImageSink::new();
    let s = Settings { width: w, height: h, threads: Some(threads), ..Settings::default() };
    render(scene, model.as_ref(), &s, &mut sink).unwrap();
    sink.pixels
}

#[test]
fn t5_coplanar_duplicate_faces_have_a_deterministic_winner_and_bit_identical_images() {
    let scene = coplanar_scene();
    let mut rng = Rng::for_pixel(5, 0);
    let (mut rays, mut not_lowest) = (0u64, 0u64);
    for _ in 0..100_000 {
        let target = DVec3::new(4.0 * rng.next_f64() - 2.0, 4.0 * rng.next_f64() - 2.0, 0.0);
        let o = DVec3::new(0.0, 0.0, 3.0) + random_dir(&mut rng).abs() * DVec3::new(1.0, 1.0, 0.5);
        let ray = Ray::new(o, target - o);
        if let Some((_, id)) = scene.closest(&Query::new(&ray)) {
            rays += 1;
            // Object 0 wins, and within it the first copy (triangles 0..32).
            if !matches!(id, HitId::Triangle { object: 0, triangle } if triangle < 32) {
                not_lowest += 1;
            }
        }
    }
    let one = render_image(&scene, 1, 96, 64);
    let two = render_image(&scene, 2, 96, 64);
    let again = render_image(&scene, 2, 96, 64);
    let differing =
        one.iter().zip(&two).filter(|(a, b)| a.map(f32::to_bits) != b.map(f32::to_bits)).count();
    println!("T5 coplanar: {not_lowest} of {rays} hits not won by the lowest (object, triangle); {differing} pixels differ between 1 and 2 threads (thresholds 0, 0)");
    assert_eq!(not_lowest, 0);
    assert_eq!(differing, 0);
    assert_eq!(two, again);
}

fn bunny_scene(offset: DVec3) -> Scene {
    let mut s = rta::scene::load(Some(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/bunny.obj"
    ))))
    .unwrap();
    let moved: Vec<Arc<Mesh>> = s
        .meshes
        .iter()
        .map(|m| {
            Arc::new(Mesh::new(
                m.positions().iter().map(|p| *p + offset).collect(),
                m.triangles().to_vec(),
                Some(m.normals().to_vec()),
            ))
        })
        .collect();
    s.meshes = moved;
    s.camera.eye += offset;
    for l in &mut s.lamps {
        l.position += offset;
    }
    s
}

#[test]
fn t6_a_mesh_far_from_the_origin_renders_like_the_mesh_at_the_origin() {
    // Moved by 1e5 in x and y: the floor's checker parity is unchanged (an even shift).
    let near = render_image(&bunny_scene(DVec3::ZERO), 2, 160, 120);
    let far = render_image(&bunny_scene(DVec3::new(1e5, 1e5, 0.0)), 2, 160, 120);
    let diff: Vec<f32> = near
        .iter()
        .zip(&far)
        .map(|(a, b)| (0..3).map(|k| (a[k] - b[k]).abs()).fold(0.0, f32::max))
        .collect();
    let off = diff.iter().filter(|&&d| d > 2.0 / 255.0).count();
    let mean = diff.iter().sum::<f32>() / diff.len() as f32;
    let nan = far.iter().filter(|p| !p.iter().all(|v| v.is_finite())).count();
    println!(
        "T6 far mesh (offset 1e5): {off} of {} pixels differ by more than 2/255 ({:.3} %), mean difference {mean:.2e}, {nan} non-finite (thresholds 0.5 %, 0)",
        diff.len(),
        100.0 * off as f64 / diff.len() as f64
    );
    assert!((off as f64) <= 0.005 * diff.len() as f64);
    assert_eq!(nan, 0);
}

/// The mixed scene for B1/B2: triangle meshes with axis-aligned and zero-thickness
/// boxes, spheres, ellipsoids, an infinite cylinder and the floor.
pub fn mixed_scene() -> (Scene, Vec<DVec3>, Vec<(DVec3, DVec3)>) {
    let mut scene = Scene {
        floor: Some(rta1::primitives::floor::Floor { colour1: DVec3::ONE, colour2: DVec3::ZERO }),
        ..Scene::default()
    };
    let (gv, gf) = grid(6, -3.0, -3.0, 0.5);
    let (iv, i_f) = icosphere(2);
    let iv: Vec<DVec3> = iv.iter().map(|p| *p * 1.5 + DVec3::new(1.0, 0.5, 2.0)).collect();
    // A vertical wall of triangles (flat in y), to give zero-thickness boxes along y.
    let (wv, wf) = grid(4, -2.0, -2.0, 0.0);
    let wv: Vec<DVec3> = wv.iter().map(|p| DVec3::new(p.x, 1.0, p.y + 2.5)).collect();
    let mut vertices = Vec::new();
    let mut edges = Vec::new();
    for (v, f) in [(&gv, &gf), (&iv, &i_f), (&wv, &wf)] {
        vertices.extend(v.iter().copied());
        for t in f.iter() {
            edges.push((v[t[0] as usize], v[t[1] as usize]));
            edges.push((v[t[1] as usize], v[t[2] as usize]));
        }
    }
    mesh_object(&mut scene, Mesh::new(gv, gf, None), DVec3::ONE, Surface::Diffuse);
    mesh_object(
        &mut scene,
        Mesh::new(iv, i_f, None),
        DVec3::ONE,
        Surface::Transparent { ior: 1.5 },
    );
    mesh_object(&mut scene, Mesh::new(wv, wf, None), DVec3::ONE, Surface::Diffuse);
    let mut rng = Rng::for_pixel(99, 0);
    for k in 0..60 {
        let c = DVec3::new(
            8.0 * rng.next_f64() - 4.0,
            8.0 * rng.next_f64() - 4.0,
            4.0 * rng.next_f64(),
        );
        let shape = if k % 2 == 0 {
            Primitive::Sphere(Sphere { centre: c, radius: 0.1 + 0.5 * rng.next_f64() })
        } else {
            Primitive::Ellipsoid(Ellipsoid { centre: c, radii: DVec3::new(0.2, 0.5, 0.3) })
        };
        let surface = if k % 5 == 0 { Surface::Transparent { ior: 1.3 } } else { Surface::Diffuse };
        scene.objects.push(Object {
            shape,
            material: Material { colour: DVec3::splat(0.5), surface, ..Material::default() },
            ..Object::default()
        });
    }
    // Two identical spheres: equal t, so the lower index must win.
    for _ in 0..2 {
        scene.objects.push(Object {
            shape: Primitive::Sphere(Sphere { centre: DVec3::new(-2.0, -2.0, 1.0), radius: 0.7 }),
            ..Object::default()
        });
    }
    scene.objects.push(Object {
        shape: Primitive::Cylinder(Cylinder { centre: DVec3::new(3.5, -3.5, 0.0), radius: 0.3 }),
        ..Object::default()
    });
    (scene, vertices, edges)
}

/// The thesis's transmittance loop over every object, without the BVH.
fn transmittance_brute_force(scene: &Scene, ray: &Ray, t_max: f64) -> DVec3 {
    if !ray.is_valid() {
        return DVec3::ZERO;
    }
    if scene.floor.as_ref().and_then(|f| f.intersect(ray, t_max)).is_some() {
        return DVec3::ZERO;
    }
    let mut through = DVec3::ONE;
    for o in &scene.objects {
        let hit = match o.shape {
            Primitive::Mesh(m) => scene.meshes[m as usize]
                .closest_brute_force(ray, t_max)
                .is_some_and(|h| h.0 < t_max),
            _ => o.shape.shape().intersect(ray, t_max).is_some(),
        };
        if hit {
            if o.material.surface.is_transparent() {
                through *= o.material.colour;
            } else {
                return DVec3::ZERO;
            }
        }
    }
    through
}

/// Counts disagreements between the BVH and the brute-force loop over `rays`.
fn disagreements(scene: &Scene, rays: impl Iterator<Item = (Ray, f64)>) -> (u64, u64, u64) {
    let index = SceneIndex::new(scene);
    let (mut n, mut closest, mut shadow) = (0u64, 0u64, 0u64);
    for (ray, t_max) in rays {
        n += 1;
        let a = index.closest(&Query::new(&ray).within(t_max));
        let b = scene.closest(&Query::new(&ray).within(t_max));
        if a.map(|(t, id)| (t.to_bits(), id)) != b.map(|(t, id)| (t.to_bits(), id)) {
            if closest < 5 {
                println!("disagree: {ray:?} t_max {t_max}: bvh {a:?} brute {b:?}");
            }
            closest += 1;
        }
        if n % 8 == 0 {
            let lim = if t_max.is_finite() { t_max } else { 20.0 };
            let q = Query::new(&ray).within(lim);
            if index.transmittance(&q, true) != transmittance_brute_force(scene, &ray, lim) {
                shadow += 1;
            }
        }
    }
    (n, closest, shadow)
}

#[test]
fn b1_the_bvh_agrees_with_the_brute_force_loop_on_random_and_axis_aligned_rays() {
    let (scene, vertices, _) = mixed_scene();
    let mut rng = Rng::for_pixel(7, 0);
    let axes = [DVec3::X, -DVec3::X, DVec3::Y, -DVec3::Y, DVec3::Z, -DVec3::Z];
    // HARD_CASES.md asks for ≥ 1e7 rays; `cargo test` runs 900 000 and `.ci/run` the
    // full count (`RTA_B1_RAYS=10000000`). Rays are made as they are tested.
    let count: u32 =
        std::env::var("RTA_B1_RAYS").ok().and_then(|v| v.parse().ok()).unwrap_or(900_000);
    let rays = (0..count).map(move |k| {
        let ray = match k % 3 {
            // Random rays through the scene's box.
            0 => {
                let o = DVec3::new(
                    12.0 * rng.next_f64() - 6.0,
                    12.0 * rng.next_f64() - 6.0,
                    6.0 * rng.next_f64() - 1.0,
                );
                Ray::new(o, random_dir(&mut rng))
            }
            // Axis-aligned rays with origins on slab planes (vertex coordinates).
            1 => {
                let v = vertices[(rng.next_u32() as usize) % vertices.len()];
                let w = vertices[(rng.next_u32() as usize) % vertices.len()];
                let d = axes[(rng.next_u32() % 6) as usize];
                let o = DVec3::new(
                    if d.x != 0.0 { -d.x * 8.0 } else { v.x },
                    if d.y != 0.0 { -d.y * 8.0 } else { w.y },
                    if d.z != 0.0 { -d.z * 8.0 } else { v.z },
                );
                Ray { origin: o, dir: d }
            }
            // Axis-aligned rays starting on a face of a flat box (on the grid plane).
            _ => {
                let v = vertices[(rng.next_u32() as usize) % vertices.len()];
                let d = axes[(rng.next_u32() % 6) as usize];
                Ray { origin: v + d * -(rng.next_f64() * 3.0).floor(), dir: d }
            }
        };
        let t_max = if k % 7 == 0 { 1.0 + 5.0 * rng.next_f64() } else { f64::INFINITY };
        (ray, t_max)
    });
    let (n, closest, shadow) = disagreements(&scene, rays);
    println!("B1 BVH vs brute force: {closest} closest-hit and {shadow} shadow disagreements over {n} random and axis-aligned rays (threshold 0)");
    assert_eq!((closest, shadow), (0, 0));
}

/// Rays of one 4 × 4 packet for the packet test: `kind` 0 a camera tile, 1 a fan from one
/// vertex (directions of mixed signs, some axis-aligned), 2 incoherent random rays, 3
/// parallel axis-aligned rays with origins on vertex coordinates (slab planes).
fn packet(kind: u32, rng: &mut Rng, vertices: &[DVec3]) -> [Ray; 16] {
    let pick = |rng: &mut Rng| vertices[(rng.next_u32() as usize) % vertices.len()];
    let axes = [DVec3::X, -DVec3::X, DVec3::Y, -DVec3::Y, DVec3::Z, -DVec3::Z];
    match kind {
        0 => {
            let eye = 7.0 * random_dir(rng);
            let (target, spread) = (pick(rng), 0.002 + 0.05 * rng.next_f64());
            let (u, v) = (random_dir(rng).cross(target - eye).normalize(), random_dir(rng));
            std::array::from_fn(|k| {
                let (i, j) = ((k % 4) as f64 - 1.5, (k / 4) as f64 - 1.5);
                Ray::new(eye, (target - eye).normalize() + spread * (i * u + j * v.cross(u)))
            })
        }
        1 => {
            let o = pick(rng) + 3.0 * random_dir(rng);
            std::array::from_fn(|k| {
                Ray::new(
                    o,
                    if k % 5 == 0 { axes[(rng.next_u32() % 6) as usize] } else { pick(rng) - o },
                )
            })
        }
        2 => std::array::from_fn(|_| Ray::new(4.0 * random_dir(rng), random_dir(rng))),
        _ => {
            let d = axes[(rng.next_u32() % 6) as usize];
            std::array::from_fn(|_| {
                let v = pick(rng);
                Ray { origin: v - 5.0 * d, dir: d }
            })
        }
    }
}

#[test]
fn b1_packets_of_rays_find_the_same_hits_as_single_rays() {
    let (gv, gf) = grid(40, -3.0, -3.0, 0.5);
    let (iv, i_f) = icosphere(4);
    let mut rng = Rng::for_pixel(11, 0);
    let (mut n, mut differ, mut hits, mut all_miss) = (0u64, 0u64, 0u64, 0u64);
    for (v, f) in [(gv, gf), (iv, i_f)] {
        let mesh = Mesh::new(v.clone(), f, None);
        for k in 0..20_000u32 {
            let rays = packet(k % 4, &mut rng, &v);
            let t_max = if k % 7 == 0 { 2.0 + 6.0 * rng.next_f64() } else { f64::INFINITY };
            let got = mesh.closest_packet(&rays, t_max);
            all_miss += u64::from(got.iter().all(Option::is_none));
            for (r, g) in rays.iter().zip(got) {
                n += 1;
                let want = mesh.closest(r, t_max);
                hits += u64::from(want.is_some());
                if g.map(|(t, i)| (t.to_bits(), i)) != want.map(|(t, i)| (t.to_bits(), i)) {
                    if differ < 5 {
                        println!("differ: {r:?} t_max {t_max}: packet {g:?} single {want:?}");
                    }
                    differ += 1;
                }
            }
        }
    }
    println!("B1 packets: {differ} of {n} rays differ from single-ray traversal ({hits} hits, {all_miss} packets missing entirely; threshold 0)");
    assert_eq!(differ, 0);
    assert!(hits > n / 10 && all_miss > 100);
}

#[test]
fn b2_rays_through_shared_edges_and_vertices_find_the_same_hit_with_and_without_the_bvh() {
    let (scene, vertices, edges) = mixed_scene();
    let mut rng = Rng::for_pixel(8, 0);
    let mut rays = Vec::with_capacity(300_000);
    for k in 0..300_000u32 {
        let target = if k % 2 == 0 {
            let (a, b) = edges[(rng.next_u32() as usize) % edges.len()];
            a.lerp(b, rng.next_f64())
        } else {
            vertices[(rng.next_u32() as usize) % vertices.len()]
        };
        let o = DVec3::new(0.0, 0.0, 2.0) + 9.0 * random_dir(&mut rng);
        rays.push((Ray::new(o, target - o), f64::INFINITY));
    }
    let (n, closest, shadow) = disagreements(&scene, rays.into_iter());
    println!("B2 shared edges/vertices: {closest} closest-hit and {shadow} shadow disagreements over {n} rays (threshold 0)");
    assert_eq!((closest, shadow), (0, 0));
}
