//! Tests of the Mitsuba exporter: what each kind of thing in a scene becomes in the twin.

use super::*;

#[test]
fn the_default_scene_exports_every_kind_of_thing() {
    let scene = crate::scene::load(None).unwrap_or_default();
    let t = write(
        &scene,
        &Options {
            width: 64,
            height: 48,
            spp: 16,
            stem: "twin".into(),
            max_depth: None,
            shading: Shading::Phong,
        },
    );
    for want in [
        "type=\"perspective\"",
        "type=\"sphere\"",
        "type=\"cylinder\"",
        "type=\"ply\"",
        "type=\"dielectric\"",
        "type=\"conductor\"",
        "type=\"blendbsdf\"",
        "type=\"roughplastic\"",
        "type=\"point\"",
        "type=\"envmap\"",
        "checkerboard",
    ] {
        assert!(t.xml.contains(want), "missing {want}");
    }
    assert_eq!(t.files.len(), 2, "an ellipsoid mesh and the sky map");
    assert!(t.files.iter().all(|(_, b)| !b.is_empty()));
}

/// Every physical parameter `pathtrace` reads reaches the twin: the distribution,
/// a conductor's complex index (and an `f0`'s real one), absorption as a medium with
/// the volumetric integrator, the lamp ball's black BSDF and the depth limit D + 2.
#[test]
fn physical_parameters_reach_the_twin() {
    use rta1::scene::material::Params;
    use rta1::scene::{Lamp, Object};
    let sphere = |x: f64| {
        Primitive::Sphere(rta1::primitives::quadric::Sphere {
            centre: DVec3::new(x, 0.0, 1.0),
            radius: 1.0,
        })
    };
    let object = |x: f64, surface: Surface, params: Params| Object {
        shape: sphere(x),
        material: Material { colour: DVec3::ONE, surface, params, texture: None },
        ..Object::default()
    };
    let gold = Params {
        roughness: Some(0.2),
        distribution: Some(Distribution::Beckmann),
        eta: Some(DVec3::new(0.18299, 0.42108, 1.3734)),
        k: Some(DVec3::new(3.4242, 2.3459, 1.7704)),
        ..Params::default()
    };
    let f0 = Params { f0: Some(DVec3::splat(0.04)), ..Params::default() };
    let absorbing = Params { absorption: Some(DVec3::new(0.5, 1.0, 2.0)), ..Params::default() };
    let scene = Scene {
        objects: vec![
            object(0.0, Surface::Mirror, gold),
            object(3.0, Surface::Mirror, f0),
            object(6.0, Surface::Transparent { ior: 1.5 }, absorbing),
        ],
        lamps: vec![Lamp { position: DVec3::new(0.0, 0.0, 9.0), colour: DVec3::ONE, radius: 0.5 }],
        ..Scene::default()
    };
    let o = Options {
        width: 8,
        height: 8,
        spp: 1,
        stem: "tw".into(),
        max_depth: Some(5),
        shading: Shading::Phong,
    };
    let xml = write(&scene, &o).xml;
    for want in [
        "<integrator type=\"volpath\"><integer name=\"max_depth\" value=\"7\"/>",
        "<bsdf type=\"roughconductor\"><rgb name=\"eta\" value=\"0.18299, 0.42108, 1.3734\"/><rgb name=\"k\" value=\"3.4242, 2.3459, 1.7704\"/><string name=\"distribution\" value=\"beckmann\"/><float name=\"alpha\" value=\"0.2\"/>",
        // (1 + √0.04) / (1 − √0.04) = 1.5 (to rounding), k = 0
        "<bsdf type=\"conductor\"><rgb name=\"eta\" value=\"1.49999",
        "<medium type=\"homogeneous\" name=\"interior\"><rgb name=\"sigma_t\" value=\"0.25, 0.5, 1\"/><float name=\"scale\" value=\"2\"/>",
        "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0\"/></bsdf><emitter type=\"area\"><rgb name=\"radiance\" value=\"4, 4, 4\"/>",
    ] {
        assert!(xml.contains(want), "missing {want} in\n{xml}");
    }
    let plain = write(&Scene::default(), &Options { max_depth: None, ..o }).xml;
    assert!(plain.contains("<integrator type=\"path\"><integer name=\"max_depth\" value=\"-1\"/>"));
}

/// Reads back a PLY written by [`ply`]: the header lines and the vertex and face
/// records as numbers.
fn read_ply(b: &[u8]) -> (Vec<String>, Vec<f32>, Vec<[i32; 3]>) {
    let end = b.windows(11).position(|w| w == b"end_header\n").map(|i| i + 11).unwrap_or(b.len());
    let header: Vec<String> =
        String::from_utf8_lossy(&b[..end]).lines().map(str::to_owned).collect();
    let count = |what: &str| {
        header
            .iter()
            .find_map(|l| l.strip_prefix(what))
            .and_then(|n| n.trim().parse::<usize>().ok())
            .unwrap_or(0)
    };
    let (nv, nf) = (count("element vertex "), count("element face "));
    let floats = header.iter().filter(|l| l.starts_with("property float")).count();
    let f32_at = |i: usize| f32::from_le_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    let verts: Vec<f32> = (0..nv * floats).map(|k| f32_at(end + 4 * k)).collect();
    let faces_at = end + 4 * nv * floats;
    let faces = (0..nf)
        .map(|k| {
            let o = faces_at + 13 * k;
            assert_eq!(b[o], 3, "face {k} has three corners");
            [0, 1, 2].map(|c| {
                i32::from_le_bytes([
                    b[o + 1 + 4 * c],
                    b[o + 2 + 4 * c],
                    b[o + 3 + 4 * c],
                    b[o + 4 + 4 * c],
                ])
            })
        })
        .collect();
    assert_eq!(b.len(), faces_at + 13 * nf, "no bytes after the faces");
    (header, verts, faces)
}

/// An 8 × 8 twin at 1 sample, side files named `tw_…`, its meshes shaded by `shading`.
fn tiny(shading: Shading) -> Options {
    Options { width: 8, height: 8, spp: 1, stem: "tw".into(), max_depth: None, shading }
}

fn tetrahedron_scene() -> Scene {
    let p = vec![
        DVec3::new(0.0, 0.0, 0.5),
        DVec3::new(1.0, 0.0, 0.5),
        DVec3::new(0.0, 1.0, 0.5),
        DVec3::new(0.0, 0.0, 1.5),
    ];
    let tris = vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
    let mesh = rta1::primitives::mesh::Mesh::new(p, tris, None);
    let obj = rta1::scene::Object {
        shape: Primitive::Mesh(0),
        material: rta1::scene::material::Material {
            colour: DVec3::new(0.7, 0.5, 0.3),
            surface: Surface::Mirror,
            params: rta1::scene::material::Params { roughness: Some(0.3), ..Default::default() },
            texture: None,
        },
        ..Default::default()
    };
    Scene { objects: vec![obj], meshes: vec![std::sync::Arc::new(mesh)], ..Scene::default() }
}

#[test]
fn a_mesh_is_written_as_a_ply_side_file_with_its_world_positions_indices_and_normals() {
    let scene = tetrahedron_scene();
    let t = write(&scene, &tiny(Shading::Phong));
    assert!(t.warnings.is_empty(), "{:?}", t.warnings);
    let shape = "<shape type=\"ply\"><string name=\"filename\" value=\"tw_mesh0.ply\"/><bsdf type=\"roughconductor\">";
    assert!(t.xml.contains(shape), "{}", t.xml);
    assert!(t.xml.contains("<float name=\"alpha\" value=\"0.3\"/><rgb name=\"specular_reflectance\" value=\"0.7, 0.5, 0.3\"/>"));
    let (name, bytes) = &t.files[0];
    assert_eq!(name, "tw_mesh0.ply");
    let (header, v, f) = read_ply(bytes);
    assert_eq!(header[1], "format binary_little_endian 1.0");
    assert!(
        header.contains(&"element vertex 4".to_owned())
            && header.contains(&"element face 4".to_owned())
    );
    assert!(header.contains(&"property float nx".to_owned()));
    let mesh = &scene.meshes[0];
    assert_eq!(f, mesh.triangles().iter().map(|t| t.map(|i| i as i32)).collect::<Vec<_>>());
    for (k, (p, n)) in mesh.positions().iter().zip(mesh.normals()).enumerate() {
        let want = [p.x, p.y, p.z, n.x, n.y, n.z].map(|c| c as f32);
        assert_eq!(v[6 * k..6 * k + 6], want, "vertex {k}");
    }
    // The corner at the origin has its smooth normal along −(1, 1, 1) minus the
    // apex: not a face normal, so the normals really are the mesh's.
    assert!((mesh.normals()[0].x - mesh.normals()[0].y).abs() < 1e-12 && mesh.normals()[0].z < 0.0);
}

#[test]
fn a_flat_shaded_mesh_has_no_normals_and_asks_mitsuba_for_face_normals() {
    let t = write(&tetrahedron_scene(), &tiny(Shading::Flat));
    assert!(
        t.xml.contains("value=\"tw_mesh0.ply\"/><boolean name=\"face_normals\" value=\"true\"/>"),
        "{}",
        t.xml
    );
    let (header, v, f) = read_ply(&t.files[0].1);
    assert!(!header.iter().any(|l| l.contains("nx")));
    assert_eq!((v.len(), f.len()), (12, 4));
    let g = write(&tetrahedron_scene(), &tiny(Shading::Gouraud));
    assert_eq!(g.warnings, ["Gouraud shading has no Mitsuba form: meshes are written with interpolated normals (Phong)"]);
}

/// The `to_world` matrices of the shapes of `kind` in `xml`, as rows.
fn matrices(xml: &str, kind: &str) -> Vec<[[f64; 4]; 4]> {
    xml.lines()
        .filter(|l| l.contains(&format!("<shape type=\"{kind}\">")))
        .filter_map(|l| l.split("<matrix value=\"").nth(1)?.split('"').next().map(str::to_owned))
        .map(|m| {
            let v: Vec<f64> = m.split(' ').filter_map(|x| x.parse().ok()).collect();
            std::array::from_fn(|i| {
                std::array::from_fn(|j| v.get(4 * i + j).copied().unwrap_or(f64::NAN))
            })
        })
        .collect()
}

fn apply(m: &[[f64; 4]; 4], p: DVec3, w: f64) -> DVec3 {
    let r = |i: usize| m[i][0] * p.x + m[i][1] * p.y + m[i][2] * p.z + m[i][3] * w;
    DVec3::new(r(0), r(1), r(2))
}

#[test]
fn planes_and_capped_cylinders_are_placed_by_their_frames() {
    use rta1::primitives::capped::CappedCylinder;
    use rta1::primitives::plane::Plane;
    let n = DVec3::new(0.0, -0.6, 0.8);
    let thing = |shape, surface| rta1::scene::Object {
        shape,
        material: rta1::scene::material::Material { surface, ..Default::default() },
        ..Default::default()
    };
    let scene = Scene {
        objects: vec![
            thing(
                Primitive::Plane(Plane { point: DVec3::new(1.0, 2.0, 3.0), normal: n }),
                Surface::Diffuse,
            ),
            thing(
                Primitive::CappedCylinder(CappedCylinder {
                    centre: DVec3::new(0.5, -1.0, 7.0),
                    radius: 0.25,
                    z0: 0.5,
                    z1: 2.0,
                    caps: true,
                }),
                Surface::Mirror,
            ),
        ],
        ..Scene::default()
    };
    let t = write(&scene, &tiny(Shading::Phong));
    assert!(t.warnings.is_empty(), "{:?}", t.warnings);
    let [plane] = matrices(&t.xml, "rectangle")[..] else { panic!("one rectangle: {}", t.xml) };
    // The rectangle's centre is the plane's point, its normal the plane's, and it
    // spans FLOOR_HALF along two directions in the plane.
    assert!((apply(&plane, DVec3::ZERO, 1.0) - DVec3::new(1.0, 2.0, 3.0)).length() < 1e-12);
    assert!((apply(&plane, DVec3::Z, 0.0) - n).length() < 1e-12);
    for a in [DVec3::X, DVec3::Y] {
        let e = apply(&plane, a, 0.0);
        assert!(e.dot(n).abs() < 1e-9 && (e.length() - FLOOR_HALF).abs() < 1e-9, "{e:?}");
    }
    let cross = apply(&plane, DVec3::X, 0.0).cross(apply(&plane, DVec3::Y, 0.0));
    assert!(cross.dot(n) > 0.0, "right-handed: the rectangle faces the normal");
    assert!(t.xml.contains("<bsdf type=\"twosided\"><bsdf type=\"diffuse\">"));
    assert!(t.xml.contains("<shape type=\"cylinder\"><point name=\"p0\" value=\"0.5, -1, 0.5\"/><point name=\"p1\" value=\"0.5, -1, 2\"/><float name=\"radius\" value=\"0.25\"/>"), "{}", t.xml);
    let disks = matrices(&t.xml, "disk");
    assert_eq!(disks.len(), 2);
    for (m, z, up) in [(&disks[0], 2.0, 1.0), (&disks[1], 0.5, -1.0)] {
        assert_eq!(apply(m, DVec3::ZERO, 1.0), DVec3::new(0.5, -1.0, z));
        assert_eq!(
            apply(m, DVec3::Z, 0.0),
            DVec3::new(0.0, 0.0, up),
            "the cap at z = {z} faces out"
        );
        assert_eq!(apply(m, DVec3::X, 0.0).length(), 0.25);
        assert!(apply(m, DVec3::X, 0.0).cross(apply(m, DVec3::Y, 0.0)).z * up > 0.0);
    }
}

#[test]
fn the_ellipsoid_tessellation_is_closed_and_wound_outward() {
    let (c, r) = (DVec3::new(1.0, -2.0, 0.5), DVec3::new(1.2, 0.7, 0.8));
    let (p, tris, n) = ellipsoid_mesh(c, r);
    // Closed: every edge (between corner positions: the pole's copies coincide) is
    // used once in each direction. Outward: the signed volume (divergence theorem) is
    // positive and close to 4/3 π abc.
    let key = |i: u32| p[i as usize].to_array().map(f64::to_bits);
    let mut edges = std::collections::HashMap::new();
    let mut volume = 0.0;
    for t in &tris {
        for k in 0..3 {
            *edges.entry((key(t[k]), key(t[(k + 1) % 3]))).or_insert(0) += 1;
        }
        let [a, b, d] = t.map(|i| p[i as usize] - c);
        volume += a.dot(b.cross(d)) / 6.0;
    }
    assert!(
        edges.iter().all(|(&(a, b), &k)| k == 1 && edges.get(&(b, a)) == Some(&1)),
        "not a closed 2-manifold"
    );
    let exact = 4.0 / 3.0 * PI * r.x * r.y * r.z;
    assert!((volume - exact).abs() < 1e-3 * exact, "{volume} vs {exact}");
    assert!(p.iter().zip(&n).all(|(q, m)| (m.length() - 1.0).abs() < 1e-12 && m.dot(*q - c) > 0.0));
}
