//! `rta export --to povray`: every scene in `scenes/` has a POV-Ray twin that POV-Ray
//! renders without errors (issue 8, acceptance 3), and the twin sees the scene through
//! the same camera (axes, handedness and field of view mapped correctly).
//!
//! These tests need the `povray` command (Debian package `povray`, installed by
//! `.ci/run`); without it they fail and say so, they are not skipped.

use super::support::{read_png, root, rta, scratch, stderr, write};
use std::path::Path;
use std::process::Command;

/// Renders `pov` with POV-Ray at `w × h` (with `+R2` supersampling when `aa`) into
/// `png`; panics with POV-Ray's messages if it fails or reports a problem.
fn povray(pov: &Path, png: &Path, w: u32, h: u32, aa: bool) {
    let mut cmd = Command::new("povray");
    cmd.arg(format!("+I{}", pov.display()))
        .arg(format!("+O{}", png.display()))
        .args([format!("+W{w}"), format!("+H{h}"), "-D".into(), "-V".into(), "+WT1".into()]);
    if aa {
        cmd.args(["+AM1", "+A0.0", "+R2", "-J"]);
    }
    // POV-Ray reads its configuration from $HOME/.povray; give it an empty one.
    let home = png.parent().unwrap_or(Path::new(".")).join("home");
    let _ = std::fs::create_dir_all(home.join(".povray/3.7"));
    let out = cmd.env("HOME", &home).output().unwrap_or_else(|e| {
        panic!("cannot run povray ({e}); install it with `apt-get install -y povray` (as .ci/run does)")
    });
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "povray failed on {}:\n{log}", pov.display());
    for bad in ["Parse Error", "Possible Parse Error", "Warning:"] {
        assert!(!log.contains(bad), "povray reports \"{bad}\" for {}:\n{log}", pov.display());
    }
    let (pw, ph, _) = read_png(png);
    assert_eq!((pw, ph), (w, h), "{}", pov.display());
}

#[test]
fn every_scene_has_a_twin_that_povray_renders_without_errors() {
    let dir = scratch("povray-twins");
    let mut scenes: Vec<_> = std::fs::read_dir(root().join("scenes"))
        .map(|d| d.flatten().map(|e| e.path()).filter(|p| p.extension().is_some_and(|x| x == "rta")).collect())
        .unwrap_or_default();
    scenes.sort();
    assert!(scenes.len() >= 3, "scenes/ holds the default, sparc and pcrt scenes at least: {scenes:?}");
    for scene in &scenes {
        let stem = scene.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let pov = dir.join(format!("{stem}.pov"));
        let o = rta(&["export", "--to", "povray", &scene.display().to_string(), "-o", &pov.display().to_string(), "--spp", "4"]);
        assert!(o.status.success(), "{}: {}", scene.display(), stderr(&o));
        povray(&pov, &dir.join(format!("{stem}.png")), 32, 24, true);
    }
}

#[test]
fn the_twin_sees_a_sphere_where_rta_sees_it() {
    // One white diffuse sphere up and to the right of the view centre, lit from the
    // eye; black floor, sky and ambient: a pixel is lit exactly where the sphere is.
    // A mirrored or rotated twin (wrong handedness or axes) or a different field of
    // view would move the sphere.
    let dir = scratch("povray-camera");
    let scene = "0 -6 2\n0 1 0.1\n0.9\n0\n0\n1  1.6 0 3.2  1 1 1  1.4  0\n1  0 -6 2  50 50 50  0\n0 0 0  0 0 0  0 0 0  0 0 0  0 0 0\n";
    let path = write(&dir, "sphere.rta", scene);
    let (w, h) = (80, 60);
    let rta_png = dir.join("rta.png");
    let o = rta(&["render", &path, "-o", &rta_png.display().to_string(), "--width", "80", "--height", "60"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let pov = dir.join("sphere.pov");
    let o = rta(&["export", "--to", "povray", &path, "-o", &pov.display().to_string()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let pov_png = dir.join("pov.png");
    povray(&pov, &pov_png, w, h, false);
    let mask = |p: &Path| -> Vec<bool> { read_png(p).2.iter().map(|c| c.iter().any(|&v| v > 8)).collect() };
    let (a, b) = (mask(&rta_png), mask(&pov_png));
    let covered = a.iter().filter(|&&x| x).count();
    let differ = a.iter().zip(&b).filter(|(x, y)| x != y).count();
    // The sphere covers a few hundred pixels; only pixels on its outline may differ
    // (the two renderers' lighting differs near the terminator, not the silhouette).
    assert!(covered > 300, "rta shows the sphere: {covered} pixels");
    assert!(differ * 10 < covered, "{differ} of {covered} sphere pixels differ between rta and its POV-Ray twin");
    // And the sphere is up and to the right of the centre in both.
    for m in [&a, &b] {
        let (mut sx, mut sy, mut n) = (0usize, 0usize, 0usize);
        for (k, _) in m.iter().enumerate().filter(|(_, &x)| x) {
            sx += k % w as usize;
            sy += k / w as usize;
            n += 1;
        }
        assert!(n > 0 && sx / n > w as usize / 2 && sy / n < h as usize / 2, "sphere centroid ({}, {})", sx / n.max(1), sy / n.max(1));
    }
}
