//! `rta convert`: every shipped scene converts to each format whole (it reads back to
//! the same scene) or is refused with the list of what the target cannot hold, and
//! nothing is written; `--lossy` writes the rest with one warning per thing left out;
//! mesh files are referred to, rebased on the new file's directory.

#![allow(clippy::unwrap_used)]

use crate::support::{root, rta, scratch, stderr, write};
use rta::scene::{load_arg, Loaded, Options};
use rta1::primitives::Primitive;
use std::path::Path;

/// The scene at `p`; the converted files in scratch directories refer to the
/// repository's files, which are allowed as `--allow-path` would allow them.
fn load(p: &Path) -> Loaded {
    let options = Options { allowed: vec![root()], ..Options::default() };
    load_arg(Some(p), &options).unwrap_or_else(|e| panic!("{e}"))
}

/// The scene as a `.rta` file holds it: objects grouped cylinders, ellipsoids, spheres.
fn grouped(mut l: Loaded) -> rta1::scene::Scene {
    let rank = |p: &Primitive| match p {
        Primitive::Cylinder(_) => 0,
        Primitive::Ellipsoid(_) => 1,
        _ => 2,
    };
    l.scene.objects.sort_by_key(|o| rank(&o.shape));
    l.scene
}

#[test]
fn every_shipped_scene_converts_whole_or_is_refused_with_the_list() {
    let dir = scratch("convert-all");
    let mut table = Vec::new();
    let mut scenes: Vec<_> = std::fs::read_dir(root().join("scenes"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| matches!(p.extension().and_then(|e| e.to_str()), Some("rta" | "toml")))
        .collect();
    scenes.sort();
    for scene in &scenes {
        let before = load(scene);
        let file = scene.file_name().unwrap().to_string_lossy().into_owned();
        for ext in ["toml", "rta"] {
            let out = dir.join(format!("{file}.{ext}"));
            let o = rta(&["convert", scene.to_str().unwrap(), "-o", out.to_str().unwrap()]);
            let outcome = match o.status.code() {
                Some(0) => {
                    let after = load(&out);
                    if ext == "toml" {
                        assert_eq!(after.scene, before.scene, "{file} → .toml");
                        assert_eq!(after.object_models, before.object_models, "{file} → .toml");
                        assert_eq!(after.settings, before.settings, "{file} → .toml");
                        assert_eq!(after.lens, before.lens, "{file} → .toml");
                    } else {
                        assert_eq!(grouped(after), grouped(before.clone()), "{file} → .rta");
                    }
                    "whole".to_owned()
                }
                Some(2) => {
                    let head = format!(
                        "rta: {} → {}: a .{ext} file cannot hold:\n",
                        scene.display(),
                        out.display()
                    );
                    let err = stderr(&o);
                    assert!(err.starts_with(&head), "{file} → .{ext}: {err}");
                    assert!(err.ends_with("nothing written (--lossy writes the rest)\n"), "{err}");
                    assert!(
                        !out.exists(),
                        "{file} → .{ext}: refused, yet {} exists",
                        out.display()
                    );
                    let list: Vec<&str> = err[head.len()..]
                        .lines()
                        .filter(|l| l.starts_with("  "))
                        .map(str::trim)
                        .collect();
                    format!("refused: {}", list.join("; "))
                }
                other => panic!("{file} → .{ext}: exit {other:?}: {}", stderr(&o)),
            };
            table.push(format!("{file} → .{ext}: {outcome}"));
        }
    }
    println!("{}", table.join("\n"));
    let refused: Vec<&String> = table.iter().filter(|l| l.contains("refused")).collect();
    let scenes = root().join("scenes");
    let (bunny, box_) = (scenes.join("bunny.obj"), scenes.join("cornell-box.obj"));
    let want = [
        format!(
            "cornell-area.toml → .rta: refused: the [render] settings; the absence of a floor (a .rta scene always has one: it would be black); light 0: a quad light; objects 0–2: the mesh {}",
            box_.display()
        ),
        "csg.toml → .rta: refused: object 0: a difference; object 1: a merge; object 2: an intersection; object 3: a torus; object 4: a cone; object 5: a disc; object 6: a placed ellipsoid".to_owned(),
        format!("mesh.toml → .rta: refused: object 0: the mesh {}", bunny.display()),
        "orbit.toml → .toml: refused: the [animation] keyframes".to_owned(),
        "orbit.toml → .rta: refused: the [animation] keyframes".to_owned(),
        "textures.toml → .rta: refused: object 0: its material's checker texture; object 1: its material's marble texture; object 2: a box; object 3: a torus".to_owned(),
    ];
    assert_eq!(refused, want.iter().collect::<Vec<_>>(), "{}", table.join("\n"));
}

const LOSSY: &str = r#"ambient = [0.2, 0.2, 0.2]
[render]
spp = 4
[camera]
position = [0, -6, 1]
look_at = [0, 0, 1]
up = [0.3, 0, 1]
fov = 40
[material.rough]
colour = [0.8, 0.5, 0.4]
surface = "highlight"
roughness = 0.3
[[object]]
kind = "plane"
point = [0, 3, 0]
normal = [0, -1, 0]
[[object]]
kind = "sphere"
centre = [0, 0, 1]
radius = 1
material = "rough"
model = "phong"
velocity = [0.5, 0, 0]
[[light]]
position = [2, -3, 4]
intensity = [9, 9, 9]
"#;

#[test]
fn a_conversion_to_rta_that_would_drop_things_is_refused_with_the_list() {
    let dir = scratch("convert-refuse");
    let input = write(&dir, "s.toml", LOSSY);
    let out = dir.join("s.rta");
    let o = rta(&["convert", &input, "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        stderr(&o),
        format!(
            "rta: {input} → {}: a .rta file cannot hold:\n  \
             the camera's up vector\n  \
             the [render] settings\n  \
             the absence of a floor (a .rta scene always has one: it would be black)\n  \
             object 0: a plane\n  \
             object 1: its material's roughness\n  \
             object 1: its model \"phong\"\n  \
             object 1: its velocity\n\
             nothing written (--lossy writes the rest)\n",
            out.display()
        )
    );
    assert!(!out.exists());

    // --lossy: the rest is written, with one warning per thing left out.
    let o = rta(&["convert", &input, "-o", out.to_str().unwrap(), "--lossy"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let warnings: Vec<String> = stderr(&o).lines().map(str::to_owned).collect();
    assert_eq!(warnings.len(), 7, "{warnings:?}");
    assert_eq!(warnings[3], format!("rta: warning: {}: left out object 0: a plane", out.display()));
    let back = load(&out).scene;
    assert_eq!(back.objects.len(), 1);
    assert!(matches!(back.objects[0].shape, Primitive::Sphere(_)));
}

#[test]
fn toml_output_keeps_everything_including_motion_blur_and_the_camera_up() {
    let dir = scratch("convert-toml");
    let input = write(&dir, "s.toml", &LOSSY.replace("spp = 4", "spp = 4\nshutter = [0.0, 0.5]"));
    let out = dir.join("t.toml");
    let o = rta(&["convert", &input, "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (a, b) = (load(Path::new(&input)), load(&out));
    assert_eq!(a.scene.camera.shutter, (0.0, 0.5));
    assert_eq!(a.scene.objects[1].velocity, glam::DVec3::new(0.5, 0.0, 0.0));
    assert_eq!((a.scene, a.object_models, a.settings), (b.scene, b.object_models, b.settings));
}

#[test]
fn a_mesh_reference_is_rebased_on_the_directory_of_the_new_file() {
    let dir = scratch("convert-rebase");
    let sub = dir.join("deeper/still");
    std::fs::create_dir_all(&sub).unwrap();
    // The mesh scene refers to bunny.obj beside it; placed two directories down from a
    // scratch directory, the copy must find the same file, and says that rendering it
    // needs that directory allowed (a scene reads only its own directory).
    let input = root().join("scenes/mesh.toml");
    let out = sub.join("mesh.toml");
    let o = rta(&["convert", input.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let scenes = root().join("scenes").canonicalize().unwrap();
    let note = format!(
        "rta: note: {} refers to files outside its directory; render it with --allow-path {}\n",
        out.display(),
        scenes.display()
    );
    assert_eq!(stderr(&o), note);
    let text = std::fs::read_to_string(&out).unwrap();
    let bunny = root().join("scenes/bunny.obj");
    let expected = rta::scene::references::relative_to(&bunny, &sub);
    assert!(text.contains(&format!("mesh = \"{}\"", expected.display())), "{text}");
    assert_eq!(load(&out).scene, load(&input).scene);
}

#[test]
fn a_mesh_file_converts_to_a_toml_scene_that_refers_to_it() {
    let dir = scratch("convert-mesh");
    for mesh in ["tests/data/bunny.obj", "tests/data/Box.gltf"] {
        let input = root().join(mesh);
        let out = dir.join("framed.toml");
        let o = rta(&["convert", input.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let text = std::fs::read_to_string(&out).unwrap();
        assert_eq!(text.matches("kind = \"mesh\"").count(), 1, "{text}");
        // The path as the converter writes it: relative to the new file's directory when
        // the two share more than the root, else absolute.
        let expected = rta::scene::references::relative_to(&input, &dir);
        assert!(text.contains(&format!("mesh = \"{}\"", expected.display())), "{text}");
        // The framed file and the scene referring to it are the same scene, bit for bit.
        assert_eq!(load(&out).scene, load(&input).scene, "{mesh}");
    }
}
