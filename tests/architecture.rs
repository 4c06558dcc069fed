//! The invariants of ARCHITECTURE.md that a test can check.

use super::support::root;
use std::path::{Path, PathBuf};

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let p = e.path();
        let name = e.file_name().to_string_lossy().into_owned();
        if p.is_dir() {
            if name != "target" && !name.starts_with('.') {
                rust_files(&p, out);
            }
        } else if name.ends_with(".rs") {
            out.push(p);
        }
    }
}

fn dependencies(manifest: &str) -> String {
    std::fs::read_to_string(root().join(manifest)).unwrap_or_else(|e| panic!("{manifest}: {e}"))
}

#[test]
fn rta2_does_not_depend_on_rta1() {
    let root = root();
    let manifest = std::fs::read_to_string(root.join("rta2/Cargo.toml")).unwrap_or_default();
    for line in manifest.lines().map(|l| l.split('#').next().unwrap_or("")) {
        assert!(!line.contains("rta1"), "rta2/Cargo.toml names rta1: {line:?}");
    }
    // Nor through anything else: rta2's entry in the lock file lists its dependencies.
    let lock = std::fs::read_to_string(root.join("Cargo.lock")).unwrap_or_default();
    let entry =
        lock.split("[[package]]").find(|p| p.contains("name = \"rta2\"")).unwrap_or_default();
    assert!(entry.contains("\"png\""), "the lock entry lists rta2's dependencies:{entry}");
    assert!(!entry.contains("\"rta1\""), "rta2 depends on rta1 in Cargo.lock:{entry}");
}

#[test]
fn rta1_does_no_io() {
    let mut files = Vec::new();
    rust_files(&root().join("rta1/src"), &mut files);
    assert!(files.len() >= 5);
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap_or_default();
        for word in [
            "std::fs",
            "std::io",
            "File::",
            "println!",
            "eprintln!",
            "print!(",
            "std::env",
            "std::process",
        ] {
            assert!(!text.contains(word), "{} uses {word}: rta1 does no I/O", f.display());
        }
    }
    let m = dependencies("rta1/Cargo.toml");
    for dep in ["image", "png", "clap", "rta2"] {
        assert!(
            !m.contains(&format!("{dep}.workspace")) && !m.contains(&format!("{dep} =")),
            "rta1 depends on {dep}"
        );
    }
}

#[test]
fn every_rust_file_starts_with_a_module_doc() {
    let mut files = Vec::new();
    for dir in ["rta", "rta1", "rta2", "tests"] {
        rust_files(&root().join(dir), &mut files);
    }
    let missing: Vec<_> = files
        .iter()
        .filter(|f| !std::fs::read_to_string(f).unwrap_or_default().starts_with("//!"))
        .map(|f| f.display().to_string())
        .collect();
    assert!(missing.is_empty(), "files without a //! first line: {missing:?}");
}
