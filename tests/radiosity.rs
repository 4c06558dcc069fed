//! Radiosity (thesis §3.7.5) against closed forms (`cornell-box.md` §8): form factors of
//! parallel, perpendicular and coaxial pairs by the three methods; a closed cube's row
//! sums and reciprocity; the furnace `B = E/(1 − ρ)` under Jacobi, Gauss–Seidel and
//! progressive refinement; the matrix bit-identical whatever the thread count. Each test
//! prints its figures.

use crate::support;
use glam::DVec3;
use rta1::radiosity::form_factor::{matrix, Method};
use rta1::radiosity::solve::{gauss_seidel, jacobi, Progressive};
use rta1::radiosity::Patch;
use std::f64::consts::PI;

/// A parallelogram `o, o + a, o + a + b, o + b` (lit side along `a × b`) cut into
/// `k × k` patches.
fn face(o: DVec3, a: DVec3, b: DVec3, k: usize) -> Vec<Patch> {
    let mut out = Vec::new();
    let (da, db) = (a / k as f64, b / k as f64);
    for i in 0..k {
        for j in 0..k {
            let c = o + da * i as f64 + db * j as f64;
            out.push(Patch::new([c, c + da, c + da + db, c + db]));
        }
    }
    out
}

/// A disc of radius `r` at height `z`, facing up or down, as `n` pie slices.
fn disc(r: f64, z: f64, up: bool, n: usize) -> Vec<Patch> {
    let rim = |k: usize| {
        let a = 2.0 * PI * k as f64 / n as f64;
        DVec3::new(r * a.cos(), r * a.sin(), z)
    };
    let c = DVec3::new(0.0, 0.0, z);
    (0..n)
        .map(|k| {
            if up {
                Patch::triangle(c, rim(k), rim(k + 1))
            } else {
                Patch::triangle(c, rim(k + 1), rim(k))
            }
        })
        .collect()
}

/// The factor from the first `n1` patches (as one surface) to the rest.
fn group_factor(patches: &[Patch], n1: usize, method: Method) -> f64 {
    let f = matrix(patches, method);
    let a1: f64 = patches[..n1].iter().map(Patch::area).sum();
    let mut s = 0.0;
    for (i, row) in f.iter().enumerate().take(n1) {
        s += patches[i].area() * row[n1..].iter().sum::<f64>();
    }
    s / a1
}

fn unit_cube(k: usize) -> Vec<Patch> {
    let (o, x, y, z) = (DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z);
    [
        face(o, x, y, k),
        face(z, y, x, k),
        face(o, y, z, k),
        face(x, z, y, k),
        face(o, z, x, k),
        face(y, x, z, k),
    ]
    .concat()
}

const RAYS: Method = Method::RayCast { receiver: 16, source: 16 };
const HEMICUBE: Method = Method::Hemicube { resolution: 128, placements: 3 };

#[test]
fn form_factors_match_the_closed_forms() {
    let parallel =
        [face(DVec3::ZERO, DVec3::X, DVec3::Y, 1), face(DVec3::Z, DVec3::Y, DVec3::X, 1)].concat();
    // Unit squares sharing the edge x = 0..1 along y = 0: the floor and the wall y = 0.
    let shared =
        [face(DVec3::ZERO, DVec3::X, DVec3::Y, 1), face(DVec3::ZERO, DVec3::Z, DVec3::X, 1)]
            .concat();
    let discs = [disc(1.0, 0.0, true, 64), disc(1.0, 1.0, false, 64)].concat();
    // (case, patches, how many belong to the first surface, closed form, methods with
    // their limits).
    type Case<'a> = (&'a str, &'a [Patch], usize, f64, &'a [(Method, f64)]);
    let cases: [Case<'_>; 3] = [
        (
            "parallel unit squares, distance 1",
            &parallel,
            1,
            0.199824895698,
            &[(Method::Contour, 0.01), (RAYS, 0.01), (HEMICUBE, 0.03)],
        ),
        (
            "perpendicular unit squares, shared edge",
            &shared,
            1,
            0.200043776075,
            &[(Method::Contour, 0.02), (RAYS, 0.02), (HEMICUBE, 0.02)],
        ),
        (
            "coaxial discs r = h = 1 (64 slices each)",
            &discs,
            64,
            0.381966011250,
            &[(Method::Contour, 0.01), (Method::RayCast { receiver: 2, source: 2 }, 0.01)],
        ),
    ];
    println!("| case | method | F | closed form | relative error | limit |");
    for (name, patches, n1, exact, methods) in cases {
        for &(m, limit) in methods {
            let f = group_factor(patches, n1, m);
            let err = (f - exact).abs() / exact;
            assert!(f.is_finite(), "{name}, {m:?}: F = {f}");
            println!("| {name} | {m:?} | {f:.6} | {exact:.6} | {err:.2e} | {limit} |");
            assert!(err <= limit, "{name}, {m:?}: F = {f}, closed form {exact}");
        }
    }
}

#[test]
fn a_closed_cube_sums_to_one_and_keeps_reciprocity() {
    // Half-unit patches meet their neighbours at right angles along shared edges: one
    // hemicube at a patch's centre sees such a neighbour quite differently from the
    // patch's far side (27 % off reciprocity), so the hemicube row is the mean of 4 × 4.
    let cube = unit_cube(2);
    for (m, sum_limit, reciprocity_limit) in [
        (Method::Contour, 1e-3, 1e-6),
        (Method::Hemicube { resolution: 128, placements: 4 }, 1e-3, 0.02),
    ] {
        let f = matrix(&cube, m);
        let worst_sum =
            f.iter().map(|row| (row.iter().sum::<f64>() - 1.0).abs()).fold(0.0, f64::max);
        let mut worst_rec = 0.0f64;
        for i in 0..cube.len() {
            for j in 0..cube.len() {
                let (a, b) = (cube[i].area() * f[i][j], cube[j].area() * f[j][i]);
                if a.max(b) > 0.0 {
                    worst_rec = worst_rec.max((a - b).abs() / a.max(b));
                }
            }
        }
        println!("{m:?}: 24 patches, worst |Σⱼ Fᵢⱼ − 1| = {worst_sum:.2e}, worst reciprocity error {worst_rec:.2e}");
        assert!(worst_sum <= sum_limit, "{m:?}: row sum off by {worst_sum}");
        assert!(worst_rec <= reciprocity_limit, "{m:?}: reciprocity off by {worst_rec}");
    }
}

#[test]
fn the_furnace_gives_e_over_one_minus_rho_under_every_solver() {
    let mut cube = unit_cube(2);
    for p in &mut cube {
        p.reflectance = DVec3::splat(0.5);
        p.emission = DVec3::ONE;
    }
    let f = matrix(&cube, Method::Contour);
    let j = jacobi(&cube, &f, 1e-9, 1000);
    let g = gauss_seidel(&cube, &f, 1e-9, 1000);
    let mut p = Progressive::new(&cube, &f);
    let trace = p.run(1e-9, 100_000);
    let worst = |b: &[DVec3]| {
        b.iter().map(|x| (*x - DVec3::splat(2.0)).abs().max_element()).fold(0.0, f64::max)
    };
    let apart = |a: &[DVec3], b: &[DVec3]| {
        a.iter().zip(b).map(|(x, y)| (*x - *y).abs().max_element()).fold(0.0, f64::max)
    };
    println!(
        "furnace, ρ = 0.5, E = 1: |B − 2| Jacobi {:.1e}, Gauss–Seidel {:.1e}, progressive {:.1e} ({} shots); Jacobi vs GS {:.1e}, vs progressive {:.1e}",
        worst(&j),
        worst(&g),
        worst(&p.b),
        p.shots,
        apart(&j, &g),
        apart(&j, &p.b)
    );
    for b in [&j, &g, &p.b] {
        assert!(worst(b) <= 1e-4);
    }
    assert!(apart(&j, &g) <= 1e-5 && apart(&j, &p.b) <= 1e-5 && apart(&g, &p.b) <= 1e-5);
    assert!(trace.windows(2).all(|w| w[1] < w[0]), "the unshot power falls at every shot");
    // The ambient term makes the first shots' picture close: after one shot per patch it
    // is nearer 2 than the radiosity without it.
    let mut early = Progressive::new(&cube, &f);
    early.run(0.0, 24);
    let (with, without) = (worst(&early.with_ambient()), worst(&early.b));
    println!("after 24 shots: |B − 2| {without:.3} without the ambient term, {with:.3} with it");
    assert!(with < without);
}

#[test]
fn the_matrix_does_not_depend_on_the_thread_count() {
    let cube = unit_cube(2);
    let m = Method::Hemicube { resolution: 32, placements: 2 };
    let run = |n: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap();
        pool.install(|| matrix(&cube, m))
    };
    let (one, two) = (run(1), run(2));
    let bits = |f: &Vec<Vec<f64>>| f.iter().flatten().map(|x| x.to_bits()).collect::<Vec<u64>>();
    assert_eq!(bits(&one), bits(&two));
}

/// A floor 556 × 560 (two triangles, ρ = 0.5) under the Cornell light (x 213…343,
/// y 227…332, 548.8 above it, radiance 1, emitting down), nothing else.
fn floor_under_the_cornell_light(dir: &std::path::Path) -> std::path::PathBuf {
    support::write(dir, "floor.mtl", "newmtl grey\nKd 0.5 0.5 0.5\n");
    support::write(
        dir,
        "floor.obj",
        "mtllib floor.mtl\nusemtl grey\nv 0 0 0\nv 556 0 0\nv 556 560 0\nv 0 560 0\nf 1 2 3\nf 1 3 4\n",
    );
    let scene = support::write(
        dir,
        "floor.toml",
        "[camera]\nposition = [278, -900, 400]\nlook_at = [278, 280, 0]\nfov = 40\n\n[sky]\nkind = \"constant\"\ncolour = [0, 0, 0]\n\n[[object]]\nmesh = \"floor.obj\"\nup = \"z\"\n\n[[light]]\nkind = \"quad\"\ncorner = [213, 227, 548.8]\nedge1 = [0, 105, 0]\nedge2 = [130, 0, 0]\nradiance = [1, 1, 1]\n",
    );
    std::path::PathBuf::from(scene)
}

/// `rta render SCENE --model radiosity -W w -H h -s 1 -o OUT EXTRA…`.
fn render_radiosity(
    scene: &std::path::Path,
    (w, h): (&str, &str),
    out: &std::path::Path,
    extra: &[&str],
) -> std::process::Output {
    let (scene, out) = (scene.to_str().unwrap(), out.to_str().unwrap());
    let args = ["render", scene, "--model", "radiosity", "-W", w, "-H", h, "-s", "1", "-o", out];
    support::rta(&[&args[..], extra].concat())
}

#[test]
fn the_floor_under_the_cornell_light_has_the_closed_form_radiance() {
    use rta1::radiosity::scene::{Options, Solution};
    use rta1::scene::HitId;
    let dir = support::scratch("radiosity-floor");
    let scene = rta::scene::load(Some(&floor_under_the_cornell_light(&dir))).unwrap();
    // The light's 4 × 4 patches (the most power each) shoot first; the floor sees only
    // the black light, so what it would shoot on is lost to the open scene: stop after
    // those 16 shots, without the ambient term (which assumes a closed scene).
    let options = Options {
        patch_size: Some(40.0),
        resolution: 512,
        threshold: 0.0,
        max_shots: 16,
        ambient: false,
    };
    let sol = Solution::solve(&scene, &options).unwrap();
    // cornell-box.md §8.5: F(dA → light) at three floor points; L = ρ L_light F.
    println!("| floor point | radiance | ρ L F (closed form) | relative error |");
    for (x, y, f) in [
        (278.0, 279.5, 0.014206957932),
        (450.0, 100.0, 0.009868968933),
        (100.0, 500.0, 0.008948280282),
    ] {
        let triangle = if y <= x * 560.0 / 556.0 { 0 } else { 1 };
        let l =
            sol.radiance(HitId::Triangle { object: 0, triangle }, DVec3::new(x, y, 0.0)).unwrap();
        let exact = 0.5 * f;
        let err = (l.x - exact).abs() / exact;
        println!("| ({x}, {y}) | {:.6} | {exact:.6} | {err:.2e} |", l.x);
        assert!(err <= 0.01, "({x}, {y}): {} against {exact}", l.x);
        assert_eq!((l.x, l.x), (l.y, l.z), "a grey scene stays grey");
    }
}

#[test]
fn a_radiosity_render_is_the_same_whatever_the_thread_count_or_the_split() {
    let dir = support::scratch("radiosity-threads");
    let scene = floor_under_the_cornell_light(&dir);
    let render = |name: &str, extra: &[&str]| {
        let out = dir.join(name);
        let o = render_radiosity(
            &scene,
            ("48", "32"),
            &out,
            &[&["--patch-size", "60"], extra].concat(),
        );
        assert!(o.status.success(), "{}", support::stderr(&o));
        out
    };
    let one = std::fs::read(render("t1.exr", &["-j", "1"])).unwrap();
    assert_eq!(one, std::fs::read(render("t2.exr", &["-j", "2"])).unwrap());
    // Two parts, each solving on its own, stitch to the one-process image byte for byte.
    let parts = [render("p0.exr", &["--tile", "0/2"]), render("p1.exr", &["--tile", "1/2"])];
    let full = dir.join("stitched.exr");
    let o = support::rta(&[
        "stitch",
        parts[0].to_str().unwrap(),
        parts[1].to_str().unwrap(),
        "-o",
        full.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", support::stderr(&o));
    assert_eq!(one, std::fs::read(&full).unwrap());
}

#[test]
fn what_radiosity_cannot_cut_into_patches_is_refused_by_name() {
    let o =
        support::rta(&["render", "--model", "radiosity", "-o", "/tmp/rta-radiosity-refused.png"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        support::stderr(&o),
        "rta: radiosity: object 1 (cylinder) cannot be cut into patches yet: only triangle meshes and quad lights are\n"
    );
    let o = support::rta(&[
        "render",
        "--model",
        "phong",
        "--patch-size",
        "3",
        "-o",
        "/tmp/rta-radiosity-refused.png",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        support::stderr(&o),
        "rta: --model-option patch-size=3: model phong has no option patch-size\n"
    );
    // An object's own model refuses the same way (no silent fallback to --model).
    let o = support::rta(&[
        "render",
        "--surface-model",
        "0=radiosity",
        "-o",
        "/tmp/rta-radiosity-refused.png",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        support::stderr(&o),
        "rta: radiosity: object 1 (cylinder) cannot be cut into patches yet: only triangle meshes and quad lights are\n"
    );
    let bad = |option: &str| {
        let o = support::rta(&[
            "render",
            "scenes/cornell-area.toml",
            "--model",
            "radiosity",
            "--model-option",
            option,
            "-o",
            "/tmp/rta-radiosity-refused.png",
        ]);
        assert_eq!(o.status.code(), Some(2), "{option}");
        support::stderr(&o)
    };
    assert_eq!(
        bad("ambient=maybe"),
        "rta: --model-option ambient=maybe: model radiosity expects on or off for ambient, found \"maybe\"\n"
    );
    assert_eq!(
        bad("colour=1"),
        "rta: --model-option colour=1: model radiosity has no option colour (it has patch-size, hemicube, threshold, ambient)\n"
    );
}

#[test]
fn every_radiosity_option_changes_the_solution() {
    let dir = support::scratch("radiosity-options");
    let scene = floor_under_the_cornell_light(&dir);
    let render = |name: &str, options: &[&str]| {
        let out = dir.join(name);
        let extra: Vec<&str> = options.iter().flat_map(|o| ["--model-option", o]).collect();
        let o = render_radiosity(&scene, ("32", "24"), &out, &extra);
        assert!(o.status.success(), "{}", support::stderr(&o));
        std::fs::read(&out).unwrap()
    };
    let base = ["patch-size=60", "hemicube=32", "threshold=0.5", "ambient=on"];
    let reference = render("base.exr", &base);
    for (k, changed) in
        ["patch-size=80", "hemicube=64", "threshold=0.01", "ambient=off"].iter().enumerate()
    {
        let mut options = base;
        options[k] = changed;
        assert_ne!(render(&format!("{k}.exr"), &options), reference, "{changed} changes nothing");
    }
}

#[test]
fn a_radiosity_cache_is_written_once_read_after_and_refused_when_it_does_not_fit() {
    let dir = support::scratch("radiosity-cache");
    let scene = floor_under_the_cornell_light(&dir);
    let cache = dir.join("solution.cache");
    let render = |patch: &str, out: &str| {
        let out = dir.join(out);
        let cache = cache.to_str().unwrap();
        let extra = ["--patch-size", patch, "-v", "--radiosity-cache", cache];
        (render_radiosity(&scene, ("32", "24"), &out, &extra), out)
    };
    let (o, first) = render("60", "first.exr");
    assert!(o.status.success(), "{}", support::stderr(&o));
    assert!(support::stderr(&o).contains("shots"), "solved: {}", support::stderr(&o));
    let written = std::fs::read(&cache).unwrap();
    let (o, second) = render("60", "second.exr");
    assert!(support::stderr(&o).contains("restored from a cache"), "{}", support::stderr(&o));
    assert_eq!(std::fs::read(&first).unwrap(), std::fs::read(&second).unwrap());
    assert_eq!(std::fs::read(&cache).unwrap(), written, "the cache is read, not rewritten");
    // Other options: another solution, refused; the file stays as it is.
    let (o, _) = render("50", "third.exr");
    assert_eq!(o.status.code(), Some(2));
    let msg = support::stderr(&o);
    assert!(
        msg.starts_with(&format!(
            "rta: {}: a model cache of another scene, model or options (key ",
            cache.display()
        )) && msg.ends_with("): remove it or name another file\n"),
        "{msg}"
    );
    assert_eq!(std::fs::read(&cache).unwrap(), written);
    // Damaged: cut short.
    std::fs::write(&cache, &written[..written.len() - 5]).unwrap();
    let (o, _) = render("60", "fourth.exr");
    assert_eq!(o.status.code(), Some(2));
    let header = String::from_utf8_lossy(&written[..96]).into_owned();
    let announced: usize =
        header.split("bytes ").nth(1).and_then(|t| t.split('\n').next()?.parse().ok()).unwrap();
    assert_eq!(
        support::stderr(&o),
        format!(
            "rta: {}: damaged model cache: {announced} bytes announced, {} found\n",
            cache.display(),
            announced - 5
        )
    );
    // A model that prepares nothing has nothing to cache.
    let none = dir.join("none.cache");
    let png = dir.join("x.png");
    let o = support::rta(&[
        "render",
        "--model",
        "phong",
        "--radiosity-cache",
        none.to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        support::stderr(&o),
        "rta: --radiosity-cache: model phong prepares nothing to cache\n"
    );
    assert!(!none.exists());
}
