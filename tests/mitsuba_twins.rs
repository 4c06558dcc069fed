//! `rta export --to mitsuba`: the twin XML and its side files as a user gets them from
//! the command line — a mesh file's triangles go to a PLY file beside the XML, named
//! in it. (That Mitsuba 3 loads the twins, with the counts of these headers, is checked
//! by `rta/benches/vs_mitsuba.py`, which needs Mitsuba; CI does not install it.)

use super::support::{root, rta, scratch, stderr};

/// The header lines of a PLY file (up to `end_header`).
fn ply_header(bytes: &[u8]) -> Vec<String> {
    let end = bytes.windows(10).position(|w| w == b"end_header").unwrap_or(bytes.len());
    String::from_utf8_lossy(&bytes[..end]).lines().map(str::to_owned).collect()
}

#[test]
fn the_bunny_twin_has_its_triangles_in_a_ply_beside_the_xml() {
    let dir = scratch("mitsuba-bunny");
    let xml = dir.join("bunny.xml");
    let obj = root().join("tests/data/bunny.obj");
    let o = rta(&[
        "export",
        "--to",
        "mitsuba",
        &obj.display().to_string(),
        "-o",
        &xml.display().to_string(),
        "--width",
        "64",
        "--height",
        "48",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&xml).unwrap_or_default();
    assert!(
        text.contains("<shape type=\"ply\"><string name=\"filename\" value=\"bunny_mesh0.ply\"/>"),
        "{text}"
    );
    let ply = std::fs::read(dir.join("bunny_mesh0.ply")).unwrap_or_default();
    let header = ply_header(&ply);
    // tests/data/bunny.obj: 1839 vertices, 3674 triangles, no normals in the file
    // (rta's smooth normals are written, as it shades the mesh with them).
    for want in [
        "ply",
        "format binary_little_endian 1.0",
        "element vertex 1839",
        "property float nx",
        "element face 3674",
        "property list uchar int vertex_indices",
    ] {
        assert!(header.iter().any(|l| l == want), "missing {want:?} in {header:?}");
    }
    let body =
        ply.len() - (header.iter().map(|l| l.len() + 1).sum::<usize>() + "end_header\n".len());
    assert_eq!(
        body,
        1839 * 24 + 3674 * 13,
        "six f32 per vertex, a count byte and three i32 per face"
    );
}

/// A box becomes a `cube` and a disc a `disk`, each with the `to_world` that puts
/// Mitsuba's [−1, 1]³ and unit disc where rta's shapes are; a torus is refused by name.
#[test]
fn a_box_and_a_disc_export_as_cube_and_disk_and_a_torus_is_refused() {
    let dir = scratch("mitsuba-shapes");
    let camera = "[camera]\neye = [0, -6, 1]\ndirection = [0, 1, 0]\nfocal = 1.2\n";
    let scene = super::support::write(
        &dir,
        "shapes.toml",
        &format!(
            "{camera}[[object]]\nkind = \"box\"\nmin = [1, 2, 3]\nmax = [3, 6, 4]\n\
             [[object]]\nkind = \"disc\"\ncentre = [0, 0, 2]\nnormal = [0, 0, 1]\nradius = 0.5\n"
        ),
    );
    let xml = dir.join("shapes.xml");
    let o = rta(&["export", "--to", "mitsuba", &scene, "-o", &xml.display().to_string()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&xml).unwrap_or_default();
    // The cube: half-sizes (1, 2, 0.5) on the diagonal, centre (2, 4, 3.5).
    assert!(
        text.contains("<shape type=\"cube\"><transform name=\"to_world\"><matrix value=\"1 0 0 2 0 2 0 4 0 0 0.5 3.5 0 0 0 1\"/>"),
        "{text}"
    );
    assert!(
        text.contains("<shape type=\"disk\"><transform name=\"to_world\"><matrix value=\"0.5 0 0 0 0 0.5 0 0 0 0 1 2 0 0 0 1\"/>"),
        "{text}"
    );
    let torus = super::support::write(
        &dir,
        "torus.toml",
        &format!(
            "{camera}[[object]]\nkind = \"torus\"\ncentre = [0, 0, 0]\nmajor = 1\nminor = 0.2\n"
        ),
    );
    let o =
        rta(&["export", "--to", "mitsuba", &torus, "-o", &dir.join("t.xml").display().to_string()]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        stderr(&o),
        "rta: rta export --to mitsuba: object 0 is a torus, which Mitsuba 3 does not have (its shapes: sphere, cube, disk, rectangle, cylinder, meshes); export this scene --to povray, which has it\n"
    );
}

/// A solid texture has no Mitsuba 3 form: the export is refused naming it, and nothing is
/// written.
#[test]
fn a_solid_texture_is_refused_by_name() {
    let dir = super::support::scratch("mitsuba-texture");
    let xml = dir.join("t.xml");
    let o = rta(&[
        "export",
        "--to",
        "mitsuba",
        &super::support::root().join("scenes/textures.toml").display().to_string(),
        "-o",
        &xml.display().to_string(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        stderr(&o),
        "rta: rta export --to mitsuba: object 0's material has a checker texture, a solid texture, which Mitsuba 3 does not have (its procedural texture is the 2-D checkerboard); export this scene --to povray, which has it\n"
    );
    assert!(!xml.exists(), "nothing is written");
}
