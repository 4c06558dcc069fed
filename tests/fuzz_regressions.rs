//! Every input the fuzzers keep (the committed corpus under `fuzz/corpus/`), every
//! malformed file under `tests/data/bad/` and every crash turned into a file under
//! `tests/data/fuzz/` goes through the fuzzers' entry points here, so a regression
//! shows up in `cargo test` without cargo-fuzz.

use std::path::Path;

/// The name a file is fed under, which picks its loader: its own extension when it has
/// a scene or mesh one, else its corpus directory's format (`corpus/obj_file/…` → OBJ);
/// `.rta` otherwise.
fn fuzz_name(f: &Path) -> &'static str {
    let ext = f.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let dir = f.parent().and_then(|d| d.file_name()).and_then(|d| d.to_str()).unwrap_or("");
    match (ext.as_deref(), dir) {
        (Some("toml"), _) | (_, "toml_file" | "toml_render") => "fuzz.toml",
        (Some("obj"), _) | (_, "obj_file") => "fuzz.obj",
        (Some("gltf"), _) | (_, "gltf_file") => "fuzz.gltf",
        (Some("glb"), _) => "fuzz.glb",
        _ => "fuzz.rta",
    }
}

fn files(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .map(|d| d.filter_map(|e| e.ok()).map(|e| e.path()).collect())
        .unwrap_or_default();
    v.sort();
    v
}

/// `load_render` crash: a lamp of intensity 8.9e99 (a finite f64) lit pixels beyond
/// f32's range, which became infinite in the image. Pixels now saturate at f32::MAX.
#[test]
fn regression_a_lamp_brighter_than_f32_gives_finite_pixels() {
    let path = crate::support::root().join("tests/data/fuzz/load_render-lamp-intensity-1e99.rta");
    let bytes = std::fs::read(path).unwrap_or_default();
    let images = rta::fuzzing::load_and_render("fuzz.rta", &bytes).unwrap_or_default();
    assert!(!images.is_empty(), "the scene parses and renders");
    let brightest =
        images.iter().flat_map(|i| i.pixels.iter().flatten()).fold(0.0f32, |a, &b| a.max(b));
    assert!(images.iter().all(|i| i.pixels.iter().flatten().all(|v| v.is_finite())));
    assert_eq!(brightest, f32::MAX, "the lamp's light saturates rather than overflowing");
}

/// `gltf_file` crash: a primitive whose POSITION names a missing accessor (the file has
/// none) panicked inside gltf-json's validation, which indexes it unchecked. The loader
/// now checks that index first.
#[test]
fn regression_a_gltf_position_without_its_accessor_is_an_error() {
    let path =
        crate::support::root().join("tests/data/fuzz/gltf_file-position-accessor-missing.gltf");
    let bytes = std::fs::read(path).unwrap_or_default();
    let err = rta::fuzzing::parse_scene("fuzz.gltf", &bytes)
        .err()
        .map(|e| (e.to_string(), e.exit_code()));
    assert_eq!(
        err,
        Some(("fuzz.gltf: meshes[0].primitives[0].attributes.POSITION: expected an accessor index below 0, found 0".to_owned(), 2))
    );
}

/// `gltf_file` crash: indices of signed shorts (component type 5122) reached an
/// `unreachable!()` in gltf's index reader. The loader now checks the type first.
#[test]
fn regression_gltf_indices_of_a_signed_type_are_an_error() {
    let path = crate::support::root().join("tests/data/fuzz/gltf_file-signed-short-indices.gltf");
    let bytes = std::fs::read(path).unwrap_or_default();
    let err = rta::fuzzing::parse_scene("fuzz.gltf", &bytes)
        .err()
        .map(|e| (e.to_string(), e.exit_code()));
    assert_eq!(
        err,
        Some(("fuzz.gltf: meshes[0].primitives[0]: indices: expected unsigned bytes, shorts or ints, found I16".to_owned(), 2))
    );
}

/// `gltf_file` crash: a bufferView's byteStride of 11, below the 12 bytes of a VEC3 of
/// floats, failed an assertion in gltf's accessor reader. Strides (and the component
/// types the readers assume) are now checked first.
#[test]
fn regression_a_gltf_stride_below_the_element_size_is_an_error() {
    let path =
        crate::support::root().join("tests/data/fuzz/gltf_file-stride-below-element-size.gltf");
    let bytes = std::fs::read(path).unwrap_or_default();
    let err = rta::fuzzing::parse_scene("fuzz.gltf", &bytes)
        .err()
        .map(|e| (e.to_string(), e.exit_code()));
    assert_eq!(
        err,
        Some(("fuzz.gltf: meshes[0].primitives[0]: accessors[1]: expected a byteStride of at least 12 bytes (its element), found 11".to_owned(), 2))
    );
}

#[test]
fn fuzz_corpus_and_bad_files_never_panic_and_render_finite_pixels() {
    let root = crate::support::root();
    let mut dirs = vec![root.join("tests/data/bad"), root.join("tests/data/fuzz")];
    dirs.extend(files(&root.join("fuzz/corpus")));
    let (mut n, mut parsed, mut rendered) = (0, 0, 0);
    for dir in dirs {
        for f in files(&dir) {
            let bytes = std::fs::read(&f).unwrap_or_default();
            let name = fuzz_name(&f);
            n += 1;
            match rta::fuzzing::parse_scene(name, &bytes) {
                Ok(_) => parsed += 1,
                Err(e) => {
                    assert!(e.to_string().starts_with(&format!("{name}:")), "{}: {e}", f.display());
                    assert_eq!(e.exit_code(), 2);
                }
            }
            if let Ok(images) = rta::fuzzing::load_and_render(name, &bytes) {
                rendered += 1;
                for img in images {
                    assert!(
                        img.pixels.iter().flatten().all(|v| v.is_finite()),
                        "{}: a non-finite pixel",
                        f.display()
                    );
                }
            }
        }
    }
    println!("{n} inputs: {parsed} parse, {rendered} render, none panic");
    assert!(n > 20, "the corpus and the bad files are there ({n} inputs)");
}
