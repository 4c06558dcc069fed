//! BVH benchmarks (`cargo bench -p rta1 --bench bvh`): build rate on a million
//! triangles, single-thread traversal rates for coherent primary rays and random rays,
//! render-time scaling from 10 to 100 000 spheres, and bytes per triangle. Each figure
//! is the median of several runs with the spread (min–max).
//!
//! The meshes and rays are also written to `$TMPDIR/rta-bench/` so that
//! `embree_peer.py` (beside this file) traces the same rays with Embree.
//!
//! Environment: `RTA_BENCH_QUICK=1` runs fewer repetitions and smaller sizes;
//! `RTA_BENCH_ONLY=scaling` runs only the sphere-scaling tables, `RTA_BENCH_ONLY=meshes`
//! only the mesh tables.

use glam::DVec3;
use rta1::camera::Camera;
use rta1::primitives::floor::Floor;
use rta1::primitives::mesh::Mesh;
use rta1::primitives::quadric::Sphere;
use rta1::primitives::Primitive;
use rta1::ray::Ray;
use rta1::sampling::Rng;
use rta1::scene::material::{Material, Surface};
use rta1::scene::{Lamp, Object, Scene, Sky};
use rta1::trace::accel::bvh::SlabRay;
use rta1::trace::{Frame, RayCounts, Tracer};
use std::hint::black_box;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// A mesh to measure: name, vertices, triangles.
type NamedMesh = (&'static str, Vec<DVec3>, Vec<[u32; 3]>);

fn main() {
    let quick = std::env::var_os("RTA_BENCH_QUICK").is_some();
    let reps = if quick { 3 } else { 7 };
    let out = std::env::temp_dir().join("rta-bench");
    let _ = std::fs::create_dir_all(&out);
    println!("rta1 BVH benchmarks ({} repetitions; median [min – max])", reps);
    println!("threads available: {}", std::thread::available_parallelism().map_or(1, |n| n.get()));

    if std::env::var("RTA_BENCH_ONLY").as_deref() != Ok("scaling") {
        meshes_benchmarks(quick, reps, &out);
    }
    if std::env::var("RTA_BENCH_ONLY").as_deref() != Ok("meshes") {
        scaling(quick, reps);
    }
}

fn meshes_benchmarks(quick: bool, reps: usize, out: &Path) {
    // Meshes: the bunny subdivided to ~1M triangles, and a procedural bumpy height field.
    let bunny = read_obj(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/bunny.obj"));
    let levels = if quick { 2 } else { 4 };
    let (bv, bf) = subdivide(bunny.0.clone(), bunny.1.clone(), levels);
    let n = if quick { 300 } else { 708 };
    let (gv, gf) = height_field(n);
    let meshes: Vec<NamedMesh> = vec![
        ("bunny (3674 tris)", bunny.0.clone(), bunny.1.clone()),
        ("bunny subdivided", bv, bf),
        ("procedural height field", gv, gf),
    ];

    println!("\n## BVH build (parallel, rayon) and memory");
    println!(
        "{:<26} {:>10} {:>26} {:>22} {:>12}",
        "mesh", "triangles", "build ms", "Mtris/s", "bytes/tri"
    );
    let mut built = Vec::new();
    for (name, v, f) in &meshes {
        let times = measure(reps, || {
            black_box(Mesh::new(v.clone(), f.clone(), None));
        });
        let mesh = Mesh::new(v.clone(), f.clone(), None);
        let nt = mesh.triangles().len() as f64;
        let (med, lo, hi) = stats(&times);
        println!(
            "{:<26} {:>10} {:>26} {:>22} {:>12.1}",
            name,
            mesh.triangles().len(),
            format!("{:.1} [{:.1} – {:.1}]", med * 1e3, lo * 1e3, hi * 1e3),
            format!("{:.2} [{:.2} – {:.2}]", nt / med / 1e6, nt / hi / 1e6, nt / lo / 1e6),
            mesh.bytes() as f64 / nt
        );
        built.push((name.to_string(), mesh));
    }
    println!("(build time includes computing vertex normals and copying the input; bytes = positions and normals (f32), indices, 8-wide BVH nodes and triangle blocks)");

    println!("\n## Traversal, one thread: closest hit");
    println!("(rta: Mesh::closest once per ray, single-ray 8-wide BVH traversal in SSE2 f32 lanes, ray setup included)");
    println!("{:<26} {:<8} {:>8} {:>26} {:>8}", "mesh", "rays", "count", "Mrays/s", "hit %");
    for (k, (name, mesh)) in built.iter().enumerate().skip(1) {
        let primary = primary_rays(mesh, if quick { 256 } else { 512 });
        let random = random_rays(mesh, if quick { 100_000 } else { 500_000 });
        for (kind, rays) in [("primary", &primary), ("random", &random)] {
            let mut hits = 0usize;
            let times = measure(reps, || {
                hits = 0;
                for r in rays.iter() {
                    if black_box(mesh.closest(r, f64::INFINITY)).is_some() {
                        hits += 1;
                    }
                }
            });
            let (med, lo, hi) = stats(&times);
            let n = rays.len() as f64;
            println!(
                "{:<26} {:<8} {:>8} {:>26} {:>8.1}",
                name,
                kind,
                rays.len(),
                format!("{:.2} [{:.2} – {:.2}]", n / med / 1e6, n / hi / 1e6, n / lo / 1e6),
                100.0 * hits as f64 / n
            );
            if kind == "primary" {
                class_costs(mesh, rays, reps);
                let side = if quick { 256 } else { 512 };
                packet_rate::<8, 64>(mesh, rays, side, reps, name);
                packet_rate::<16, 256>(mesh, rays, side, reps, name);
            }
            let file = out.join(format!("rays-{k}-{kind}.bin"));
            write_rays(&file, rays, mesh);
        }
        write_mesh(&out.join(format!("mesh-{k}.bin")), mesh);
    }
    println!("(rays and meshes written to {} for embree_peer.py)", out.display());
}

/// The time per ray of `Mesh::closest` for each class of `rays`: rays that hit the mesh,
/// rays that miss its bounding box, and rays that enter the box but miss the mesh
/// (`embree_peer.py` times Embree on the same classes).
fn class_costs(mesh: &Mesh, rays: &[Ray], reps: usize) {
    let b = mesh.bounds();
    let class = |r: &Ray| match mesh.closest(r, f64::INFINITY) {
        Some(_) => 0,
        None if SlabRay::new(r).enter(&b, f64::INFINITY).is_none() => 1,
        None => 2,
    };
    let classes: Vec<usize> = rays.iter().map(class).collect();
    let line: Vec<String> = ["hits", "box misses", "in-box misses"]
        .iter()
        .enumerate()
        .map(|(c, label)| {
            let sub: Vec<Ray> =
                rays.iter().zip(&classes).filter(|(_, &k)| k == c).map(|(r, _)| *r).collect();
            let (med, _, _) = stats(&measure(reps, || {
                for r in &sub {
                    black_box(mesh.closest(r, f64::INFINITY));
                }
            }));
            format!("{label} {} x {:.1} ns", sub.len(), med / sub.len().max(1) as f64 * 1e9)
        })
        .collect();
    println!("{:<26} (single rays by class: {})", "", line.join(", "));
}

/// The primary rays (`side × side`, row by row) traced as packets of `S × S` pixels
/// (`N = S²`) with `Mesh::closest_packet`; prints the rate and checks every hit against
/// `Mesh::closest`.
fn packet_rate<const S: usize, const N: usize>(
    mesh: &Mesh,
    rays: &[Ray],
    side: usize,
    reps: usize,
    name: &str,
) {
    let tiles: Vec<[Ray; N]> = (0..side / S)
        .flat_map(|tj| (0..side / S).map(move |ti| (ti, tj)))
        .map(|(ti, tj)| std::array::from_fn(|k| rays[(tj * S + k / S) * side + ti * S + k % S]))
        .collect();
    let mut hits = 0usize;
    let times = measure(reps, || {
        hits = 0;
        for t in &tiles {
            hits += black_box(mesh.closest_packet(t, f64::INFINITY))
                .iter()
                .filter(|h| h.is_some())
                .count();
        }
    });
    let differ = tiles
        .iter()
        .flat_map(|t| t.iter().zip(mesh.closest_packet(t, f64::INFINITY)))
        .filter(|(r, h)| mesh.closest(r, f64::INFINITY) != *h)
        .count();
    let (med, lo, hi) = stats(&times);
    let n = (tiles.len() * N) as f64;
    println!(
        "{:<26} {:<8} {:>8} {:>26} {:>8.1}   (packets of {S}x{S}: Mesh::closest_packet; {differ} differ from Mesh::closest)",
        name,
        "primary",
        tiles.len() * N,
        format!("{:.2} [{:.2} – {:.2}]", n / med / 1e6, n / hi / 1e6, n / lo / 1e6),
        100.0 * hits as f64 / n
    );
}

fn scaling(quick: bool, reps: usize) {
    for (layout, about) in [
        (Layout::Field, "a field of spheres of radius 0.3 on the floor at constant density (the field grows with N)"),
        (Layout::Cloud, "a cloud in a fixed 12 x 12 x 4 box, radius ∝ N^(-1/2) (constant total cross-section)"),
    ] {
    println!("\n## Scaling: render time for N spheres (320 x 240, 1 spp, one thread, thesis model): {about}");
    println!("{:>8} {:>26} {:>14} {:>10} {:>10} {:>12}", "spheres", "render ms", "vs 10", "build ms", "rays", "ns/ray vs 10");
    let mut base_ray = 0.0;
    let mut base = 0.0;
    let sizes: &[usize] = if quick { &[10, 100, 1000, 10_000] } else { &[10, 100, 1000, 10_000, 100_000] };
    for &n in sizes {
        let scene = spheres(n, layout);
        let model = rta1::illum::create("thesis").unwrap_or_else(|_| unreachable_model());
        // The tracer builds the scene's index (BVH and light buffers): that is the build.
        let t0 = Instant::now();
        let tracer = Tracer::new(&scene, model.as_ref(), 5);
        let build = t0.elapsed().as_secs_f64();
        let mut rays = 0u64;
        let times = measure(reps.min(5), || {
            let mut counts = RayCounts::default();
            for j in 0..240 {
                for i in 0..320 {
                    black_box(tracer.pixel(i, j, Frame { width: 320, height: 240, spp: 1, seed: 0 }, &mut counts));
                }
            }
            rays = counts.total();
        });
        let (med, lo, hi) = stats(&times);
        let per_ray = med / rays.max(1) as f64;
        if n == 10 {
            base = med;
            base_ray = per_ray;
        }
        println!(
            "{:>8} {:>26} {:>13.2}x {:>10.1} {:>10} {:>11.2}x",
            n,
            format!("{:.1} [{:.1} – {:.1}]", med * 1e3, lo * 1e3, hi * 1e3),
            med / base,
            build * 1e3,
            rays,
            per_ray / base_ray
        );
    }
    }
}

/// How the spheres of the scaling benchmark are laid out.
#[derive(Clone, Copy)]
enum Layout {
    /// Constant density on the floor: a ray meets about the same number of spheres
    /// before its first hit whatever N; what grows is the tree's depth.
    Field,
    /// A fixed volume with shrinking spheres: a ray passes through ~N^(1/3) leaf boxes
    /// of the cloud before it meets a sphere or leaves, for any BVH.
    Cloud,
}

fn unreachable_model() -> Box<dyn rta1::illum::IlluminationModel> {
    Box::new(rta1::illum::thesis::Thesis::default())
}

fn measure(reps: usize, mut f: impl FnMut()) -> Vec<f64> {
    (0..reps)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .collect()
}

fn stats(t: &[f64]) -> (f64, f64, f64) {
    let mut s = t.to_vec();
    s.sort_by(f64::total_cmp);
    (s[s.len() / 2], s[0], s[s.len() - 1])
}

fn read_obj(p: &Path) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let text = std::fs::read_to_string(p).unwrap_or_default();
    let mut v = Vec::new();
    let mut f = Vec::new();
    for line in text.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.first() {
            Some(&"v") if w.len() >= 4 => v.push(DVec3::new(
                w[1].parse().unwrap_or(0.0),
                w[2].parse().unwrap_or(0.0),
                w[3].parse().unwrap_or(0.0),
            )),
            Some(&"f") if w.len() >= 4 => {
                let i = |s: &str| {
                    s.split('/').next().and_then(|x| x.parse::<u32>().ok()).unwrap_or(1) - 1
                };
                f.push([i(w[1]), i(w[2]), i(w[3])]);
            }
            _ => {}
        }
    }
    (v, f)
}

/// Midpoint subdivision (each triangle into four), `levels` times.
fn subdivide(mut v: Vec<DVec3>, mut f: Vec<[u32; 3]>, levels: u32) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    for _ in 0..levels {
        let mut mid = std::collections::HashMap::new();
        let mut nf = Vec::with_capacity(f.len() * 4);
        for [a, b, c] in f {
            let mut m = |x: u32, y: u32| {
                *mid.entry((x.min(y), x.max(y))).or_insert_with(|| {
                    v.push(0.5 * (v[x as usize] + v[y as usize]));
                    (v.len() - 1) as u32
                })
            };
            let (ab, bc, ca) = (m(a, b), m(b, c), m(c, a));
            nf.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        f = nf;
    }
    (v, f)
}

/// An n × n grid of quads (2 n² triangles) displaced by a sum of sines.
fn height_field(n: u32) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mut v = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (
                f64::from(i) / f64::from(n) * 10.0 - 5.0,
                f64::from(j) / f64::from(n) * 10.0 - 5.0,
            );
            let z = 0.4 * (1.7 * x).sin() * (1.3 * y).cos() + 0.15 * (5.1 * x + 3.3 * y).sin();
            v.push(DVec3::new(x, y, z + 1.0));
        }
    }
    (v, rta1::primitives::mesh::grid_triangles(n))
}

/// A camera's rays through an `n × n` image, framing the mesh.
fn primary_rays(mesh: &Mesh, n: u32) -> Vec<Ray> {
    let b = mesh.bounds();
    let c = b.centre();
    let r = 0.5 * (b.max - b.min).length();
    let eye = c + DVec3::new(0.3, -2.2, 1.0).normalize() * (2.4 * r);
    let cam = Camera::thesis(eye, c - eye, 1.0);
    let mut rays = Vec::with_capacity((n * n) as usize);
    for j in 0..n {
        for i in 0..n {
            rays.push(cam.ray(f64::from(i) + 0.5, f64::from(j) + 0.5, n, n));
        }
    }
    rays
}

/// Rays from random points in the mesh's box in random directions.
fn random_rays(mesh: &Mesh, n: usize) -> Vec<Ray> {
    let b = mesh.bounds();
    let mut rng = Rng::for_pixel(42, 0);
    (0..n)
        .map(|_| {
            let o = b.min
                + (b.max - b.min) * DVec3::new(rng.next_f64(), rng.next_f64(), rng.next_f64());
            let z = 2.0 * rng.next_f64() - 1.0;
            let phi = std::f64::consts::TAU * rng.next_f64();
            let s = (1.0 - z * z).sqrt();
            Ray::new(o, DVec3::new(s * phi.cos(), s * phi.sin(), z))
        })
        .collect()
}

/// N random spheres over the floor, two lamps, laid out as `layout` says. In the cloud
/// the radius goes as N^(-1/2), so the spheres' total cross-section — how much of the
/// image they cover, and so how many secondary rays there are — stays about the same.
fn spheres(n: usize, layout: Layout) -> Scene {
    let mut rng = Rng::for_pixel(7, n as u64);
    let side = (n as f64).sqrt() * 1.5;
    let r = match layout {
        Layout::Cloud => 0.6 * (10.0 / n as f64).sqrt(),
        Layout::Field => 0.3,
    };
    let objects = (0..n)
        .map(|k| {
            let c = match layout {
                Layout::Cloud => DVec3::new(
                    12.0 * rng.next_f64() - 6.0,
                    12.0 * rng.next_f64() - 2.0,
                    0.3 + 4.0 * rng.next_f64(),
                ),
                Layout::Field => {
                    DVec3::new(side * (rng.next_f64() - 0.5), -6.0 + side * rng.next_f64(), 0.3)
                }
            };
            let surface = if k % 7 == 0 { Surface::Mirror } else { Surface::Highlight };
            Object {
                shape: Primitive::Sphere(Sphere { centre: c, radius: r }),
                material: Material {
                    colour: DVec3::new(rng.next_f64(), rng.next_f64(), rng.next_f64()),
                    surface,
                    ..Material::default()
                },
                ..Object::default()
            }
        })
        .collect();
    Scene {
        camera: Camera::thesis(DVec3::new(0.0, -12.0, 4.5), DVec3::new(0.0, 1.0, -0.3), 1.2),
        objects,
        lamps: vec![
            Lamp {
                position: DVec3::new(6.0, -6.0, 10.0),
                colour: DVec3::splat(150.0),
                radius: 0.0,
            },
            Lamp { position: DVec3::new(-8.0, -5.0, 7.0), colour: DVec3::splat(50.0), radius: 0.0 },
        ],
        floor: Some(Floor { colour1: DVec3::splat(0.9), colour2: DVec3::splat(0.15) }),
        ambient: DVec3::splat(0.3),
        sky: Sky { horizon: DVec3::new(0.85, 0.88, 0.95), zenith: DVec3::new(0.25, 0.45, 0.85) },
        ..Scene::default()
    }
}

fn write_mesh(p: &PathBuf, mesh: &Mesh) {
    let mut b = Vec::new();
    b.extend((mesh.positions().len() as u32).to_le_bytes());
    b.extend((mesh.triangles().len() as u32).to_le_bytes());
    for v in mesh.positions() {
        for x in v.to_array() {
            b.extend(x.to_le_bytes());
        }
    }
    for t in mesh.triangles() {
        for i in t {
            b.extend(i.to_le_bytes());
        }
    }
    let _ = std::fs::File::create(p).and_then(|mut f| f.write_all(&b));
}

/// Rays and our closest hits (t, or -1 for a miss, and the triangle) for comparison.
fn write_rays(p: &PathBuf, rays: &[Ray], mesh: &Mesh) {
    let mut b = Vec::new();
    b.extend((rays.len() as u32).to_le_bytes());
    for r in rays {
        for x in r.origin.to_array().into_iter().chain(r.dir.to_array()) {
            b.extend(x.to_le_bytes());
        }
        let h = mesh.closest(r, f64::INFINITY);
        b.extend(h.map_or(-1.0, |h| h.0).to_le_bytes());
        b.extend(h.map_or(u32::MAX, |h| h.1).to_le_bytes());
    }
    let _ = std::fs::File::create(p).and_then(|mut f| f.write_all(&b));
}
