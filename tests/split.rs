//! A frame split into parts (`rta render --tile K/N`, `--crop`) and stitched back
//! (`rta stitch`) is the one-process render, bit for bit: the EXR's values, the PNG's
//! bytes, and the palette PNG whose Floyd–Steinberg dithering runs over the whole frame.
//! The stitcher's refusals are asserted word for word; animation frames too.

use crate::support::{root, rta, scratch, stderr, stdout};
use clap::Parser;
use std::path::Path;

/// Runs `rta ARGS…` in this process (the bulk of the renders: no process start-up).
fn run(args: &[&str]) {
    let cli = rta::cli::Cli::try_parse_from(std::iter::once("rta").chain(args.iter().copied()))
        .unwrap_or_else(|e| panic!("rta {}: {e}", args.join(" ")));
    if let Err(e) = rta::run(&cli) {
        panic!("rta {}: {e}", args.join(" "));
    }
}

fn exr_values(path: &Path) -> Vec<u32> {
    let (_, _, px) = crate::support::read_exr(path);
    px.iter().flatten().map(|v| v.to_bits()).collect()
}

fn bytes(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The test scenes: the default scene, and it with area lamps, with depth of field, and
/// with a sphere in motion (keyframes, shutter open half a frame).
fn scenes(dir: &Path) -> Vec<(&'static str, String, Vec<&'static str>)> {
    let default = std::fs::read_to_string(root().join("scenes/default.toml")).unwrap_or_default();
    assert!(default.contains("focal = 1.2") && default.contains("intensity = [150.0"));
    let area = default
        .replace("kind = \"point\"", "kind = \"sphere\"")
        .replace(
            "intensity = [150.0, 150.0, 140.0]",
            "intensity = [150.0, 150.0, 140.0]\nradius = 1.5",
        )
        .replace("intensity = [50.0, 50.0, 65.0]", "intensity = [50.0, 50.0, 65.0]\nradius = 1.0");
    let dof = default.replace("focal = 1.2", "focal = 1.2\naperture = 0.6\nfocus_distance = 11.0");
    let motion = format!(
        "{default}\n[animation]\nshutter = 0.5\ninterpolation = \"catmull-rom\"\n\n\
         [[animation.object]]\nobject = 4\nframe = 0\ncentre = [1.9, -1.6, 0.7]\n\n\
         [[animation.object]]\nobject = 4\nframe = 4\ncentre = [1.0, -1.0, 1.5]\n\n\
         [[animation.object]]\nobject = 4\nframe = 8\ncentre = [0.0, -1.6, 0.7]\n"
    );
    let w = |name: &str, text: &str| crate::support::write(dir, name, text);
    let d = root().join("scenes/default.toml").display().to_string();
    vec![
        ("thesis", d.clone(), vec!["--model", "thesis"]),
        ("whitted", d.clone(), vec!["--model", "whitted"]),
        ("hall", d.clone(), vec!["--model", "hall"]),
        ("pathtrace", d, vec!["--model", "pathtrace"]),
        ("area lamps", w("area.toml", &area), vec!["--model", "thesis"]),
        ("depth of field", w("dof.toml", &dof), vec!["--model", "thesis"]),
        ("motion blur", w("motion.toml", &motion), vec!["--model", "thesis", "--frame", "3"]),
    ]
}

#[test]
fn any_split_stitches_to_the_bits_of_one_render() {
    let dir = scratch("split-bits");
    let p = |name: &str| dir.join(name).display().to_string();
    let parts_n = [1u32, 2, 3, 4, 7, 16];
    let mut table = String::from("| scene / model | spp |");
    for n in parts_n {
        for t in [1, 2] {
            table.push_str(&format!(" N={n} t={t} |"));
        }
    }
    table.push_str(" PNG | pcrt+FS PNG |\n");
    let mut failures = Vec::new();
    let mut plain = Vec::new();
    for (label, scene, extra) in scenes(&dir) {
        for spp in ["1", "16"] {
            let common: Vec<&str> =
                [&[scene.as_str(), "--width", "24", "--height", "20", "--spp", spp], &extra[..]]
                    .concat();
            let one = |out: &str, more: &[&str]| {
                run(&[&["render"], &common[..], &["-o", out, "--threads", "2"], more].concat())
            };
            one(&p("one.exr"), &[]);
            one(&p("one.png"), &[]);
            one(&p("one-pcrt.png"), &["--screen", "pcrt", "--dither", "floyd-steinberg"]);
            let want = exr_values(&dir.join("one.exr"));
            // The distributed effects are really on: each changes the thesis image.
            if spp == "16" {
                if label == "thesis" {
                    plain = want.clone();
                } else if ["area lamps", "depth of field", "motion blur"].contains(&label) {
                    assert_ne!(want, plain, "{label} changes nothing");
                }
            }
            let mut row = format!("| {label} | {spp} |");
            let (mut png_ok, mut pcrt_ok) = (true, true);
            for n in parts_n {
                for threads in ["1", "2"] {
                    let parts: Vec<String> = (0..n).map(|k| p(&format!("part{k}.exr"))).collect();
                    for (k, part) in parts.iter().enumerate() {
                        let tile = format!("{k}/{n}");
                        let args = [
                            &["render"],
                            &common[..],
                            &["--tile", &tile, "--threads", threads, "-o", part],
                        ]
                        .concat();
                        run(&args);
                    }
                    let parts: Vec<&str> = parts.iter().map(String::as_str).collect();
                    let stitch = |out: &str, more: &[&str]| {
                        run(&[&["stitch"], &parts[..], &["-o", out], more].concat())
                    };
                    stitch(&p("st.exr"), &[]);
                    let got = exr_values(&dir.join("st.exr"));
                    let differ = got.iter().zip(&want).filter(|(a, b)| a != b).count()
                        + got.len().abs_diff(want.len());
                    row.push_str(&format!(" {differ} |"));
                    if differ > 0 {
                        failures.push(format!(
                            "{label}, spp {spp}, N {n}, threads {threads}: {differ} values differ"
                        ));
                    }
                    stitch(&p("st.png"), &[]);
                    png_ok &= bytes(&dir.join("st.png")) == bytes(&dir.join("one.png"));
                    stitch(&p("st-pcrt.png"), &["--screen", "pcrt", "--dither", "floyd-steinberg"]);
                    pcrt_ok &= bytes(&dir.join("st-pcrt.png")) == bytes(&dir.join("one-pcrt.png"));
                }
            }
            let yn = |b: bool| if b { "equal" } else { "DIFFER" };
            row.push_str(&format!(" {} | {} |\n", yn(png_ok), yn(pcrt_ok)));
            if !png_ok || !pcrt_ok {
                failures.push(format!(
                    "{label}, spp {spp}: PNG {} pcrt PNG {}",
                    yn(png_ok),
                    yn(pcrt_ok)
                ));
            }
            table.push_str(&row);
        }
    }
    println!("differing EXR values, stitched --tile K/N parts vs one render (24×20):\n{table}");
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn crops_stitch_to_the_one_render_and_resume_from_a_checkpoint() {
    let dir = scratch("split-crops");
    let p = |name: &str| dir.join(name).display().to_string();
    let s = ["--width", "30", "--height", "21", "--spp", "4", "--model", "pathtrace"];
    run(&[&["render"], &s[..], &["-o", &p("one.exr")]].concat());
    // Four crops at odd places, none on the 16-pixel tile grid.
    let crops = ["0,13,0,9", "13,30,0,9", "0,7,9,21", "7,30,9,21"];
    for (k, c) in crops.iter().enumerate() {
        let ckpt = p(&format!("c{k}.ckpt"));
        let out = p(&format!("c{k}.exr"));
        let args =
            [&["render"], &s[..], &["--crop", c, "-o", &out, "--checkpoint", &ckpt, "--resume"]]
                .concat();
        run(&args);
        assert!(!Path::new(&ckpt).exists(), "the checkpoint is removed once the part is stored");
    }
    let parts: Vec<String> = (0..4).map(|k| p(&format!("c{k}.exr"))).collect();
    let parts: Vec<&str> = parts.iter().map(String::as_str).collect();
    run(&[&["stitch"], &parts[..], &["-o", &p("st.exr")]].concat());
    assert_eq!(exr_values(&dir.join("st.exr")), exr_values(&dir.join("one.exr")));
    // The whole file, header included: the parts carry the frame's render settings.
    assert!(bytes(&dir.join("st.exr")) == bytes(&dir.join("one.exr")), "the EXR bytes differ");
    // A part's header: the frame as display window, the crop as data window.
    let part = rta::split::part::read(&dir.join("c3.exr")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(part.frame, (30, 21));
    assert_eq!(part.region, rta::split::Region { x0: 7, x1: 30, y0: 9, y1: 21 });
    assert_eq!(part.meta.part, "crop 7,30,9,21");
    assert_eq!(part.meta.version, env!("CARGO_PKG_VERSION"));
}

/// `rta ARGS…` as a process: its exit code, stdout and stderr.
fn rta_out(args: &[&str]) -> (i32, String, String) {
    let o = rta(args);
    (o.status.code().unwrap_or(-1), stdout(&o), stderr(&o))
}

#[test]
fn stitch_refuses_gaps_overlaps_and_foreign_parts_naming_file_and_pixel() {
    let dir = scratch("split-errors");
    let p = |name: &str| dir.join(name).display().to_string();
    let s = ["--width", "24", "--height", "20", "--spp", "2"];
    let render = |more: &[&str], out: &str| {
        let (code, _, err) = rta_out(&[&["render"], &s[..], more, &["-o", &p(out)]].concat());
        assert_eq!(code, 0, "{err}");
    };
    for k in 0..3 {
        render(&["--tile", &format!("{k}/3")], &format!("t{k}.exr"));
    }
    let t1 = rta::split::part::read(&dir.join("t1.exr")).unwrap_or_else(|e| panic!("{e}"));
    let (t0, t2, out) = (p("t0.exr"), p("t2.exr"), p("full.png"));

    // A missing part: the first pixel nobody holds, and the part that would.
    let (code, _, err) = rta_out(&["stitch", &t0, &t2, "-o", &out]);
    assert_eq!(code, 2);
    assert_eq!(
        err,
        format!(
            "rta: {out}: pixel (0, {}) is in none of the parts; missing: --tile 1/3\n",
            t1.region.y0
        )
    );
    // --check prints what renders the missing part, one flag per line.
    let (code, so, err) = rta_out(&["stitch", "--check", &t0, &t2]);
    assert_eq!((code, so.as_str()), (1, "--tile 1/3\n"));
    assert_eq!(err, "rta: 1 part of the frame missing (the lines above render it)\n");
    let (code, so, _) = rta_out(&["stitch", "--check", &t0, &p("t1.exr"), &t2]);
    assert_eq!((code, so.as_str()), (0, "complete: 3 parts cover the 24×20 frame\n"));

    // Overlapping crops; a crop set with a hole is reported as the crop to render.
    render(&["--crop", "0,24,0,10"], "a.exr");
    render(&["--crop", "0,24,6,20"], "b.exr");
    let (code, _, err) = rta_out(&["stitch", &p("a.exr"), &p("b.exr"), "-o", &out]);
    assert_eq!(
        (code, err),
        (2, format!("rta: {}: pixel (0, 6) is also in {}\n", p("b.exr"), p("a.exr")))
    );
    render(&["--crop", "0,10,10,20"], "c.exr");
    let (code, so, _) = rta_out(&["stitch", "--check", &p("a.exr"), &p("c.exr")]);
    assert_eq!((code, so.as_str()), (1, "--crop 10,24,10,20\n"));

    // Parts of another seed, size or scene.
    render(&["--crop", "0,24,10,20", "--seed", "1"], "seed1.exr");
    let (code, _, err) = rta_out(&["stitch", &p("a.exr"), &p("seed1.exr"), "-o", &out]);
    assert_eq!(
        (code, err),
        (
            2,
            format!(
                "rta: {}: pixel (0, 10): rendered with seed 1, {} with seed 0\n",
                p("seed1.exr"),
                p("a.exr")
            )
        )
    );
    let (code, _, err) = rta_out(&[
        "render",
        "--width",
        "32",
        "--height",
        "20",
        "--spp",
        "2",
        "--crop",
        "0,32,10,20",
        "-o",
        &p("wide.exr"),
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = rta_out(&["stitch", &p("a.exr"), &p("wide.exr"), "-o", &out]);
    assert_eq!(
        (code, err),
        (
            2,
            format!(
                "rta: {}: pixel (0, 10): a part of a 32×20 frame, {} of a 24×20 frame\n",
                p("wide.exr"),
                p("a.exr")
            )
        )
    );
    render(&["--crop", "0,24,10,20", "--model", "whitted"], "whitted.exr");
    let (a, w) = (
        rta::split::part::read(&dir.join("a.exr")),
        rta::split::part::read(&dir.join("whitted.exr")),
    );
    let (Ok(a), Ok(w)) = (a, w) else { panic!("the parts read back") };
    let (code, _, err) = rta_out(&["stitch", &p("a.exr"), &p("whitted.exr"), "-o", &out]);
    assert_eq!((code, err), (2, format!("rta: {}: pixel (0, 10): a part of another scene or settings (hash {:016x}, {} has {:016x})\n", p("whitted.exr"), w.meta.hash, p("a.exr"), a.meta.hash)));

    // A part made by another version of rta (the same pixels, another header).
    let meta = rta::split::part::Meta { version: "9.9.9".to_owned(), ..w.meta.clone() };
    let bytes = rta::split::part::encode(w.frame, w.region, &meta, &w.pixels).unwrap_or_default();
    std::fs::write(dir.join("old.exr"), bytes).unwrap_or_else(|e| panic!("{e}"));
    let (code, _, err) = rta_out(&["stitch", &p("a.exr"), &p("old.exr"), "-o", &out]);
    assert_eq!(
        (code, err),
        (
            2,
            format!(
                "rta: {}: pixel (0, 10): made by rta 9.9.9, {} by rta {}\n",
                p("old.exr"),
                p("a.exr"),
                env!("CARGO_PKG_VERSION")
            )
        )
    );

    // An EXR that is not a part; reversed and empty --crop ranges; too many tiles.
    render(&[], "plain.exr");
    let (code, _, err) = rta_out(&["stitch", &p("plain.exr"), "-o", &out]);
    assert_eq!((code, err), (2, format!("rta: {}: not a part of an rta render (its header has no rta.hash; parts come from `rta render --crop` or `--tile`)\n", p("plain.exr"))));
    let bad = |flag: &str, v: &str| {
        rta_out(&[&["render"], &s[..], &[flag, v, "-o", &p("x.exr")]].concat())
    };
    assert_eq!(
        bad("--crop", "9,3,0,20"),
        (2, String::new(), "rta: --crop \"9,3,0,20\": the x range 9..3 is reversed\n".to_owned())
    );
    assert_eq!(
        bad("--crop", "0,24,5,5"),
        (2, String::new(), "rta: --crop \"0,24,5,5\": the y range 5..5 is empty\n".to_owned())
    );
    assert_eq!(bad("--tile", "3/3"), (2, String::new(), "rta: --tile \"3/3\": expected K/N with 0 ≤ K < N, e.g. 0/4 (part K of N, counted from 0)\n".to_owned()));
    assert_eq!(
        bad("--tile", "0/21"),
        (
            2,
            String::new(),
            "rta: --tile 0/21: the frame has only 20 rows; at most 20 parts\n".to_owned()
        )
    );
    let (code, _, err) =
        rta_out(&[&["render"], &s[..], &["--tile", "0/2", "-o", &p("x.png")]].concat());
    assert_eq!(
        (code, err),
        (
            2,
            format!(
                "rta: {}: --tile writes a part of the frame, stored as .exr for `rta stitch`\n",
                p("x.png")
            )
        )
    );
}

#[test]
fn tiles_balance_cost_not_rows() {
    // The default scene at 64×48: its top rows are sky, its bottom rows floor and
    // objects; the cost-estimated cuts give the sky band more rows than the others.
    let dir = scratch("split-balance");
    let p = |k: u32| dir.join(format!("b{k}.exr"));
    let mut rows = Vec::new();
    for k in 0..4 {
        let out = p(k).display().to_string();
        run(&[
            "render",
            "--width",
            "64",
            "--height",
            "48",
            "--tile",
            &format!("{k}/4"),
            "-o",
            &out,
        ]);
        let part = rta::split::part::read(&p(k)).unwrap_or_else(|e| panic!("{e}"));
        rows.push(part.region.height());
    }
    println!("rows per band of --tile K/4 on the default scene: {rows:?}");
    assert_eq!(rows.iter().sum::<u32>(), 48);
    assert!(rows[0] > rows[3], "the sky band is the widest: {rows:?}");
}

#[test]
fn an_animation_frame_is_the_same_alone_or_in_a_sequence() {
    let dir = scratch("split-frames");
    let orbit = root().join("scenes/orbit.toml").display().to_string();
    let seq = dir.join("orbit_%04d.png").display().to_string();
    let s = ["--width", "32", "--height", "24"];
    run(&[&["render", &orbit], &s[..], &["--frames", "10..13", "-o", &seq]].concat());
    let alone = dir.join("alone.png").display().to_string();
    run(&[&["render", &orbit], &s[..], &["--frame", "12", "-o", &alone]].concat());
    let frame = |f: u32| bytes(&rta::scene::animation::frame_path(Path::new(&seq), f));
    assert_eq!(frame(12), bytes(Path::new(&alone)));
    assert_ne!(frame(10), frame(11), "the camera moves");
    assert!(!rta::scene::animation::frame_path(Path::new(&seq), 13).exists());
    let (code, _, err) = rta_out(&["render", &orbit, "--frame", "48", "-o", &alone]);
    assert_eq!((code, err.as_str()), (2, "rta: --frame 48: the animation has frames 0..48\n"));
    let (code, _, err) = rta_out(&["render", "--frame", "1", "-o", &alone]);
    assert_eq!((code, err.as_str()), (2, "rta: <default scene>: --frame and --frames need a scene with an [animation] (scenes/README.md)\n"));
}

#[test]
fn bad_keyframes_point_at_themselves_and_convert_refuses_to_drop_them() {
    let dir = scratch("split-keyframes");
    let default = std::fs::read_to_string(root().join("scenes/default.toml")).unwrap_or_default();
    let lines = default.lines().count();
    let case = |name: &str, anim: &str| {
        let path = crate::support::write(&dir, name, &format!("{default}{anim}"));
        let (code, _, err) =
            rta_out(&["render", &path, "-o", &dir.join("x.png").display().to_string()]);
        assert_eq!(code, 2, "{err}");
        (path, err)
    };
    let (p, err) = case(
        "index.toml",
        "[animation]\n[[animation.object]]\nobject = 9\nframe = 0\ncentre = [0, 0, 1]\n",
    );
    assert_eq!(
        err,
        format!(
            "rta: {p}:{}:10: expected the index of an [[object]] (0 to 5), found 9\n",
            lines + 3
        )
    );
    let (p, err) = case("order.toml", "[animation]\n[[animation.camera]]\nframe = 4\nposition = [0, -9, 4]\n[[animation.camera]]\nframe = 2\nposition = [0, -8, 4]\n");
    assert_eq!(err, format!("rta: {p}:{}:9: expected keyframes in increasing frame order, found frame 2 after frame 4\n", lines + 6));
    let (p, err) = case("how.toml", "[animation]\ninterpolation = \"bezier\"\n[[animation.camera]]\nframe = 0\nposition = [0, -9, 4]\n");
    assert_eq!(
        err,
        format!(
            "rta: {p}:{}:17: expected an interpolation (linear, catmull-rom), found \"bezier\"\n",
            lines + 2
        )
    );
    let (p, err) = case("key.toml", "[animation]\nspeed = 2\n");
    assert!(err.starts_with(&format!("rta: {p}:{}:1: unknown key \"speed\"", lines + 2)), "{err}");
    let orbit = root().join("scenes/orbit.toml").display().to_string();
    let (code, _, err) =
        rta_out(&["convert", &orbit, "-o", &dir.join("o.toml").display().to_string()]);
    let out = dir.join("o.toml").display().to_string();
    let want = format!("rta: {orbit} → {out}: a .toml file cannot hold:\n  the [animation] keyframes\nnothing written (--lossy writes the rest)\n");
    assert_eq!((code, err), (2, want));
    assert!(!dir.join("o.toml").exists());
}

#[test]
fn a_part_is_the_same_bytes_run_after_run() {
    // Many blocks compressed in parallel: written as they finished, they came out in
    // another order (other bytes, the same pixels) from run to run.
    let dir = scratch("split-part-bytes");
    let scene = root().join("scenes/default.rta");
    let part = |name: &str| {
        let out = dir.join(name);
        run(&[
            "render",
            scene.to_str().unwrap_or_default(),
            "--width",
            "1024",
            "--height",
            "512",
            "--spp",
            "1",
            "--tile",
            "1/2",
            "--threads",
            "2",
            "-o",
            out.to_str().unwrap_or_default(),
        ]);
        bytes(&out)
    };
    let first = part("a.exr");
    for k in 0..3 {
        assert!(first == part(&format!("b{k}.exr")), "run {k}: other bytes");
    }
}
