//! Every input the fuzzers keep (the committed corpus under `fuzz/corpus/`), every
//! malformed file under `tests/data/bad/` and every crash turned into a file under
//! `tests/data/fuzz/` goes through the fuzzers' entry points here, so a regression
//! shows up in `cargo test` without cargo-fuzz.

use std::path::Path;

fn files(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut v: Vec<_> = std::fs::read_dir(dir).map(|d| d.filter_map(|e| e.ok()).map(|e| e.path()).collect()).unwrap_or_default();
    v.sort();
    v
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
            n += 1;
            match rta::fuzzing::parse_scene("fuzz.rta", &bytes) {
                Ok(_) => parsed += 1,
                Err(e) => {
                    assert!(e.to_string().starts_with("fuzz.rta:"), "{}: {e}", f.display());
                    assert_eq!(e.exit_code(), 2);
                }
            }
            if let Ok(images) = rta::fuzzing::load_and_render("fuzz.rta", &bytes) {
                rendered += 1;
                for img in images {
                    assert!(img.pixels.iter().flatten().all(|v| v.is_finite()), "{}: a non-finite pixel", f.display());
                }
            }
        }
    }
    println!("{n} inputs: {parsed} parse, {rendered} render, none panic");
    assert!(n > 20, "the corpus and the bad files are there ({n} inputs)");
}
