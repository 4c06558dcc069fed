//! Nothing lost: a render interrupted by SIGINT, resumed, interrupted again by SIGTERM
//! and resumed once more stores the same bytes as one uninterrupted render; each
//! interrupt says how many tiles it saved and exits as a shell reports the signal:
//! 130 for SIGINT, 143 for SIGTERM.

use crate::support::{rta_command, scratch};
use std::path::Path;
use std::process::{Child, Command};
use std::time::{Duration, Instant};

/// The render: the default scene at 320 × 240 with 400 samples on one thread, some six
/// seconds of work in 300 tiles, saved every second (the shortest interval): each
/// interrupted run must still be rendering after its first save.
fn render_args(out: &Path, ckpt: &Path, resume: bool) -> Vec<String> {
    let mut a: Vec<String> = [
        "render",
        "--width",
        "320",
        "--height",
        "240",
        "--spp",
        "400",
        "--threads",
        "1",
        "--checkpoint-every",
        "1",
    ]
    .map(str::to_owned)
    .to_vec();
    a.extend([
        "-o".to_owned(),
        out.display().to_string(),
        "--checkpoint".to_owned(),
        ckpt.display().to_string(),
    ]);
    if resume {
        a.push("--resume".to_owned());
    }
    a
}

/// Waits until the checkpoint holds at least `tiles` more tiles than `before` bytes
/// show, then sends `signal`; returns the child's exit code and stderr.
fn interrupt_after_progress(
    mut child: Child,
    ckpt: &Path,
    before: u64,
    signal: &str,
) -> (Option<i32>, String) {
    let tile_bytes = 16 + 16 * 16 * 12;
    let start = Instant::now();
    while std::fs::metadata(ckpt).map_or(0, |m| m.len()) < before + 3 * tile_bytes {
        if start.elapsed() > Duration::from_secs(120) || child.try_wait().ok().flatten().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    signal_and_wait(child, signal)
}

/// Sends `signal` to `child` and waits for it; returns its exit code and stderr.
fn signal_and_wait(child: Child, signal: &str) -> (Option<i32>, String) {
    let _ = Command::new("kill").args([signal, &child.id().to_string()]).status();
    child
        .wait_with_output()
        .map(|o| (o.status.code(), String::from_utf8_lossy(&o.stderr).into_owned()))
        .unwrap_or_default()
}

/// Starts `rta ARGS` (stdout dropped, stderr kept), lets it run for `run`, then
/// interrupts it with SIGINT; returns its exit code and stderr.
fn interrupted_after(args: &[&str], run: Duration) -> (Option<i32>, String) {
    let child = rta_command(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start the child: {e}"));
    std::thread::sleep(run);
    signal_and_wait(child, "-INT")
}

/// "interrupted; N of 300 tiles saved" → N.
fn saved_tiles(msg: &str) -> Option<u32> {
    msg.split("interrupted; ").nth(1)?.split(' ').next()?.parse().ok()
}

#[test]
fn an_interrupted_and_resumed_render_is_bit_identical_to_an_uninterrupted_one() {
    let dir = scratch("resume");
    let (full, part, ckpt) = (dir.join("full.exr"), dir.join("part.exr"), dir.join("render.ckpt"));
    let spawn = |args: Vec<String>| {
        rta_command(args)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start the child: {e}"))
    };

    let (code, msg) =
        interrupt_after_progress(spawn(render_args(&part, &ckpt, false)), &ckpt, 0, "-INT");
    println!("SIGINT:  exit {code:?}: {}", msg.trim_end());
    assert_eq!(code, Some(130), "{msg}");
    let first = saved_tiles(&msg).unwrap_or(0);
    assert!(first > 0 && first < 300, "interrupted mid-render: {msg}");
    assert!(!part.exists(), "no image is stored by an interrupted render");

    let size = std::fs::metadata(&ckpt).map_or(0, |m| m.len());
    let (code, msg) =
        interrupt_after_progress(spawn(render_args(&part, &ckpt, true)), &ckpt, size, "-TERM");
    println!("SIGTERM: exit {code:?}: {}", msg.trim_end());
    assert_eq!(code, Some(143), "{msg}");
    let second = saved_tiles(&msg).unwrap_or(0);
    assert!(
        second > first && second < 300,
        "the resumed run kept the first run's tiles and added more: {msg}"
    );

    let o = spawn(render_args(&part, &ckpt, true)).wait_with_output();
    assert_eq!(o.as_ref().map(|o| o.status.code()).ok().flatten(), Some(0), "{o:?}");
    assert!(!ckpt.exists(), "the checkpoint is removed once the image is stored");

    let o = rta_command([
        "render",
        "--width",
        "320",
        "--height",
        "240",
        "--spp",
        "400",
        "--threads",
        "2",
        "-o",
        &full.display().to_string(),
    ])
    .output();
    assert_eq!(o.as_ref().map(|o| o.status.code()).ok().flatten(), Some(0), "{o:?}");
    let (a, b) =
        (std::fs::read(&full).unwrap_or_default(), std::fs::read(&part).unwrap_or_default());
    println!("resumed {} bytes, uninterrupted {} bytes, identical: {}", b.len(), a.len(), a == b);
    assert!(!a.is_empty() && a == b, "resumed image differs from the uninterrupted one");
}

#[test]
fn a_checkpoint_from_another_render_is_refused() {
    let dir = scratch("foreign-ckpt");
    let ckpt = dir.join("c.ckpt");
    // A sound checkpoint of an 8 × 6 render with another key.
    let spec = rta::checkpoint::Spec {
        path: ckpt.clone(),
        resume: true,
        every: rta::checkpoint::MIN_EVERY,
        key: 1,
    };
    assert!(rta::checkpoint::Saver::new(&spec, 8, 6).save(&[]).is_ok());
    let out = dir.join("o.png").display().to_string();
    let o = rta_command([
        "render",
        "--width",
        "8",
        "--height",
        "6",
        "-o",
        &out,
        "--checkpoint",
        &ckpt.display().to_string(),
        "--resume",
    ])
    .output();
    let (code, msg) = o
        .map(|o| (o.status.code(), String::from_utf8_lossy(&o.stderr).into_owned()))
        .unwrap_or_default();
    assert_eq!(code, Some(2), "{msg}");
    assert_eq!(msg, format!("rta: {}: the checkpoint was made for another scene, model or settings; remove it or drop --resume\n", ckpt.display()));
}

#[test]
fn an_interrupt_without_a_checkpoint_exits_130_and_stores_nothing() {
    let dir = scratch("no-ckpt");
    let out = dir.join("o.png");
    // About a minute of work on one thread; it is interrupted after 1.5 s.
    let out_arg = out.display().to_string();
    let (code, msg) = interrupted_after(
        &[
            "render",
            "--width",
            "320",
            "--height",
            "240",
            "--spp",
            "1000",
            "--threads",
            "1",
            "-o",
            &out_arg,
        ],
        Duration::from_millis(1500),
    );
    assert_eq!(code, Some(130), "{msg}");
    assert_eq!(msg, "rta: interrupted (--checkpoint FILE keeps finished tiles)\n");
    assert!(!out.exists());
}

#[test]
fn write_partial_stores_the_finished_tiles_on_an_interrupt() {
    let dir = scratch("write-partial");
    let out = dir.join("o.exr");
    let out_arg = out.display().to_string();
    let (code, _) = interrupted_after(
        &[
            "render",
            "--width",
            "320",
            "--height",
            "240",
            "--spp",
            "1000",
            "--threads",
            "1",
            "--write-partial",
            "-o",
            &out_arg,
        ],
        Duration::from_millis(2500),
    );
    assert_eq!(code, Some(130));
    let (w, h, px) = crate::support::read_exr(&out);
    assert_eq!((w, h), (320, 240));
    // Tiles are traced in a shuffled order: some 16 × 16 tiles are there, the others
    // are black.
    let (mut drawn, mut black) = (0, 0);
    for ty in 0..h / 16 {
        for tx in 0..w / 16 {
            let lit = (0..16 * 16).any(|k| {
                let (x, y) = (tx * 16 + k % 16, ty * 16 + k / 16);
                px[(y * w + x) as usize] != [0.0; 3]
            });
            if lit {
                drawn += 1;
            } else {
                black += 1;
            }
        }
    }
    println!("partial image: {drawn} tiles drawn, {black} black");
    assert!(drawn > 0 && black > 0, "{drawn} drawn, {black} black");
}
