//! The files a scene reads: confinement to the scene's directory (`--allow-path`),
//! regular files only, scene-wide limits, MTL errors and a missing MTL, TOML includes;
//! and the checkpoint rules (`--checkpoint` refusals, an existing checkpoint without
//! `--resume`, `--write-partial`). `tests/hostile/run.sh` runs the hostile cases
//! side by side with an older binary; these are the exact messages.

use crate::support::{rta, scratch, stderr, write};

const CAMERA: &str = "[camera]\neye = [0, -5, 1]\ndirection = [0, 1, 0]\nfocal = 1.2\n";
const TRIANGLE: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

#[test]
fn a_mesh_outside_the_scene_directory_is_refused_unless_allowed() {
    let dir = scratch("confine");
    let (scene, outside) = (dir.join("scene"), dir.join("outside"));
    std::fs::create_dir_all(&scene).unwrap();
    std::fs::create_dir_all(&outside).unwrap();
    write(&outside, "m.obj", TRIANGLE);
    let s = write(&scene, "s.toml", &format!("{CAMERA}[[object]]\nmesh = \"../outside/m.obj\"\n"));
    let o = rta(&["check", &s]);
    assert_eq!(o.status.code(), Some(2));
    let canonical = scene.canonicalize().unwrap();
    assert_eq!(
        stderr(&o),
        format!("rta: {s}:6:8: the mesh \"../outside/m.obj\" is outside the scene's directory {} (allow its directory with --allow-path DIR)\n", canonical.display())
    );
    let o = rta(&["check", &s, "--allow-path", &outside.display().to_string()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn a_fifo_is_refused_without_waiting_for_a_writer() {
    let dir = scratch("fifo");
    let fifo = dir.join("m.obj");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    assert!(made.is_ok_and(|s| s.success()), "mkfifo");
    let s = write(&dir, "s.toml", &format!("{CAMERA}[[object]]\nmesh = \"m.obj\"\n"));
    let o = rta(&["check", &s]);
    assert_eq!(o.status.code(), Some(2));
    let canonical = fifo.canonicalize().unwrap();
    assert_eq!(
        stderr(&o),
        format!("rta: {}: expected a regular file, found a FIFO\n", canonical.display())
    );
}

#[test]
fn max_objects_counts_triangles_over_every_mesh_file() {
    let dir = scratch("objects-all-files");
    write(&dir, "m.obj", TRIANGLE);
    let objects: String = (0..3).map(|_| "[[object]]\nmesh = \"m.obj\"\n").collect();
    let s = write(&dir, "s.toml", &format!("{CAMERA}{objects}"));
    // 3 objects + 3 triangles fit in 6; the third mesh's triangle is the 7th of 6 + 1.
    assert_eq!(rta(&["check", &s, "--max-objects", "6"]).status.code(), Some(0));
    let o = rta(&["check", &s, "--max-objects", "5"]);
    assert_eq!(o.status.code(), Some(2));
    let m = dir.join("m.obj").canonicalize().unwrap();
    assert_eq!(
        stderr(&o),
        format!("rta: {}:4:1: this face brings the scene over the limit of 5 objects and triangles (raise it with --max-objects)\n", m.display())
    );
}

#[test]
fn a_missing_mtl_is_a_warning_and_a_bad_one_an_error_at_its_line() {
    let dir = scratch("mtl");
    let obj = write(&dir, "m.obj", &format!("mtllib none.mtl\n{TRIANGLE}"));
    let o = rta(&["check", &obj]);
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(
        stderr(&o),
        format!("rta: warning: {obj}:1:1: the MTL library \"none.mtl\" is missing; its faces get the default material\n")
    );
    write(&dir, "bad.mtl", "newmtl a\nKd 0.5 0.5\n");
    let obj = write(&dir, "b.obj", &format!("mtllib bad.mtl\n{TRIANGLE}"));
    let o = rta(&["check", &obj]);
    assert_eq!(o.status.code(), Some(2));
    let mtl = dir.join("bad.mtl").canonicalize().unwrap();
    assert_eq!(
        stderr(&o),
        format!("rta: {}:2:11: expected a third colour component after \"Kd\", found the end of the line\n", mtl.display())
    );
}

#[test]
fn included_materials_are_shared_and_defined_once() {
    let dir = scratch("include");
    write(&dir, "lib.toml", "[material.red]\ncolour = [1, 0, 0]\nsurface = \"highlight\"\n");
    let ball =
        "[[object]]\nkind = \"sphere\"\ncentre = [0, 0, 1]\nradius = 1\nmaterial = \"red\"\n";
    let s = write(&dir, "s.toml", &format!("include = [\"lib.toml\"]\n{CAMERA}{ball}"));
    let o = rta(&["check", &s]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(crate::support::stdout(&o).contains("0 diffuse, 0 mirror, 1 highlight"));
    let twice = write(
        &dir,
        "t.toml",
        &format!("include = [\"lib.toml\"]\n{CAMERA}[material.red]\ncolour = [1, 1, 1]\n{ball}"),
    );
    let o = rta(&["check", &twice]);
    assert_eq!(o.status.code(), Some(2));
    let lib = dir.join("lib.toml").canonicalize().unwrap();
    assert_eq!(
        stderr(&o),
        format!("rta: {twice}:6:1: the material \"red\" is already defined in {}\n", lib.display())
    );
}

#[test]
fn an_included_material_key_the_model_ignores_is_reported_in_the_included_file() {
    let dir = scratch("include-keys");
    write(&dir, "lib.toml", "[material.red]\ncolour = [1, 0, 0]\nshininess = 40\n");
    let ball =
        "[[object]]\nkind = \"sphere\"\ncentre = [0, 0, 1]\nradius = 1\nmaterial = \"red\"\n";
    let s = write(&dir, "s.toml", &format!("include = [\"lib.toml\"]\n{CAMERA}{ball}"));
    let out = dir.join("o.png").display().to_string();
    let lib = dir.join("lib.toml").canonicalize().unwrap_or_else(|e| panic!("lib.toml: {e}"));
    let line = format!(
        "{}:3:1: object 1 (sphere): key \"shininess\" of material \"red\" is not used by model \"thesis\"\n",
        lib.display()
    );
    let size = ["--width", "8", "--height", "6"];
    let o = rta(&[&["render", s.as_str(), "-o", out.as_str()][..], &size[..]].concat());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(stderr(&o), format!("rta: warning: {line}"));
    let o = rta(&[&["render", s.as_str(), "-o", out.as_str(), "--strict"][..], &size[..]].concat());
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(stderr(&o), format!("rta: {line}"));
}

#[test]
fn quoted_tokens_are_cut_and_control_characters_escaped() {
    let dir = scratch("quote");
    let s =
        write(&dir, "s.toml", &format!("{CAMERA}\"\\u001b]0;x\\u0007{}\" = 1\n", "k".repeat(100)));
    let o = rta(&["check", &s]);
    assert_eq!(o.status.code(), Some(2));
    let msg = stderr(&o);
    assert!(
        msg.starts_with(&format!("rta: {s}:5:1: unknown key \"\\u{{1b}}]0;x\\u{{7}}kkk")),
        "{msg}"
    );
    assert!(msg.contains("k\"…; allowed keys here"), "{msg}");
    assert!(!msg.contains('\u{1b}'), "{msg}");
}

#[test]
fn a_checkpoint_cannot_be_the_output_the_scene_or_an_existing_file_without_resume() {
    let dir = scratch("ckpt-rules");
    let s = write(&dir, "s.rta", include_str!("../scenes/default.rta"));
    let png = dir.join("o.png").display().to_string();
    let cases = [
        (png.clone(), format!("rta: --checkpoint {png}: it is the output image (-o); a checkpoint needs a file of its own\n")),
        (s.clone(), format!("rta: --checkpoint {s}: it is the scene file; a checkpoint needs a file of its own\n")),
    ];
    for (ckpt, want) in cases {
        let o = rta(&[
            "render",
            &s,
            "-o",
            &png,
            "--width",
            "8",
            "--height",
            "8",
            "--checkpoint",
            &ckpt,
        ]);
        assert_eq!((o.status.code(), stderr(&o)), (Some(2), want));
    }
    assert!(std::path::Path::new(&s).exists(), "the scene is still there");
    let old = write(&dir, "old.ckpt", "saved tiles");
    let o = rta(&["render", &s, "-o", &png, "--width", "8", "--height", "8", "--checkpoint", &old]);
    assert_eq!(
        (o.status.code(), stderr(&o)),
        (
            Some(2),
            format!("rta: --checkpoint {old}: the file exists; add --resume or remove {old}\n")
        )
    );
    assert_eq!(std::fs::read_to_string(&old).unwrap(), "saved tiles");
}
