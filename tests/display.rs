//! RTA2, the display layer: the thesis's screens and their palettes stored in
//! indexed PNGs, dithering, the window under Xvfb, the terminal's ANSI output, the
//! example display outside rta2, and rta2's independence from rta1.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use rta2::dither::{quality, quantise, Dither};
use rta2::palette::{build, PaletteKind, Rgb8};
use rta2::screen::Screen;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitCode, Stdio};
use std::time::{Duration, Instant};

#[allow(dead_code, clippy::duplicate_mod)] // its `main` is for `cargo run --example`; the tests call its functions
#[path = "../rta/examples/08_new_display.rs"]
mod example_08;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rta-display-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn rta(args: &[&str]) -> ExitCode {
    rta::main_with_args(std::iter::once("rta").chain(args.iter().copied()))
}

/// An indexed PNG read back: size, palette entries, indices.
struct Indexed {
    width: u32,
    height: u32,
    palette: Vec<Rgb8>,
    indices: Vec<u8>,
}

fn read_indexed(path: &Path) -> Indexed {
    let file = std::fs::File::open(path).unwrap();
    let mut reader = png::Decoder::new(std::io::BufReader::new(file)).read_info().unwrap();
    let info = reader.info();
    assert_eq!(info.color_type, png::ColorType::Indexed, "{}: not an indexed PNG", path.display());
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    let plte = info.palette.as_deref().expect("a PLTE chunk");
    let palette: Vec<Rgb8> = plte.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
    let (width, height) = (info.width, info.height);
    let mut indices = vec![0; reader.output_buffer_size().unwrap()];
    reader.next_frame(&mut indices).unwrap();
    Indexed { width, height, palette, indices }
}

fn render_screen(screen: &str, extra: &[&str]) -> Indexed {
    let out = scratch(&format!("{screen}.png"));
    let out_s = out.to_string_lossy().into_owned();
    let mut args = vec!["render", "--display", "none", "--screen", screen, "-o", &out_s];
    args.extend_from_slice(extra);
    assert_eq!(rta(&args), ExitCode::SUCCESS);
    let img = read_indexed(&out);
    assert!(
        img.indices.iter().all(|&i| usize::from(i) < img.palette.len()),
        "{screen}: an index past the palette"
    );
    img
}

fn distinct_per_channel(p: &[Rgb8]) -> [usize; 3] {
    [0, 1, 2].map(|k| p.iter().map(|c| c[k]).collect::<BTreeSet<_>>().len())
}

// The screens' palettes, stored with the image and read back.

#[test]
fn vga_writes_a_320_by_200_indexed_png_with_256_entries_of_64_levels() {
    let img = render_screen("vga", &[]);
    assert_eq!((img.width, img.height), (320, 200));
    assert!(img.palette.len() <= 256 && img.palette.len() > 128, "{} entries", img.palette.len());
    let levels = distinct_per_channel(&img.palette);
    assert!(levels.iter().all(|&n| n <= 64), "distinct values per channel {levels:?}");
    // Every value is one a 6-bit DAC gives back: round(255 · l / 63).
    let dac: BTreeSet<u8> = (0..64u32).map(|l| ((l * 255 + 31) / 63) as u8).collect();
    assert!(img.palette.iter().flatten().all(|v| dac.contains(v)));
}

#[test]
fn pcrt_gives_at_most_128_entries_of_16_levels() {
    let img = render_screen("pcrt", &[]);
    assert_eq!((img.width, img.height), (1024, 1024));
    assert!(img.palette.len() <= 128 && img.palette.len() > 64, "{} entries", img.palette.len());
    let levels = distinct_per_channel(&img.palette);
    assert!(levels.iter().all(|&n| n <= 16), "distinct values per channel {levels:?}");
    let cube = render_screen("pcrt", &["--palette", "cube", "--width", "64", "--height", "48"]);
    assert_eq!(cube.palette.len(), 125); // 5 × 5 × 5
}

#[test]
fn sparc_grey_gives_grey_entries_only() {
    let img = render_screen("sparc-grey", &["--dither", "floyd-steinberg"]);
    assert_eq!((img.width, img.height), (1152, 900));
    assert!(img.palette.len() <= 256);
    assert!(
        img.palette.iter().all(|c| c[0] == c[1] && c[1] == c[2]),
        "a coloured entry in a grey palette"
    );
    assert!(
        img.indices.iter().collect::<BTreeSet<_>>().len() > 64,
        "the image uses few of the greys"
    );
}

#[test]
fn a_palette_screen_keeps_true_colours_in_ppm() {
    let (vga, tc) = (scratch("vga.ppm"), scratch("truecolor.ppm"));
    for (path, screen) in [(&vga, "vga"), (&tc, "truecolor")] {
        let p = path.to_string_lossy().into_owned();
        let code = rta(&[
            "render",
            "--display",
            "none",
            "--screen",
            screen,
            "--width",
            "320",
            "--height",
            "200",
            "-o",
            &p,
        ]);
        assert_eq!(code, ExitCode::SUCCESS);
    }
    let (a, b) = (std::fs::read(&vga).unwrap(), std::fs::read(&tc).unwrap());
    assert!(a.starts_with(b"P6\n320 200\n255\n"));
    assert!(a == b, "the .ppm of a vga render differs from the true-colour one");
}

// Dithering.

/// A smooth colour gradient, blurred by construction: red rises left to right, green
/// top to bottom, blue is a slow sine.
fn gradient(w: u32, h: u32) -> Vec<Rgb8> {
    (0..w * h)
        .map(|i| {
            let (x, y) = (f64::from(i % w) / f64::from(w - 1), f64::from(i / w) / f64::from(h - 1));
            let b = 0.5 + 0.4 * (3.0 * x + 2.0 * y).sin();
            [x, y, b].map(|v| (v * 255.0).round() as u8)
        })
        .collect()
}

#[test]
fn floyd_steinberg_lowers_the_blurred_rmse_of_a_gradient() {
    let (w, h) = (256, 96);
    let truth = gradient(w, h);
    let grey: Vec<Rgb8> =
        truth.iter().map(|c| [rta2::palette::luma(c.map(f32::from)).round() as u8; 3]).collect();
    for (screen, kind) in
        [("pcrt", PaletteKind::Cube), ("pcrt", PaletteKind::Adaptive), ("pcrt", PaletteKind::Grey)]
    {
        // A grey screen is measured against the grey image: colour it cannot show anyway.
        let truth = if kind == PaletteKind::Grey { &grey } else { &truth };
        let screen = Screen::by_name(screen).unwrap();
        let palette = build(kind, &screen, truth);
        let q = |d| quality(truth, &quantise(truth, w, h, &palette, d).to_rgb8(), w, h);
        let (none, fs) = (q(Dither::None), q(Dither::FloydSteinberg));
        eprintln!(
            "{} {:?}: none RMSE {:.3} blurred {:.3}; floyd-steinberg RMSE {:.3} blurred {:.3}",
            screen.name, kind, none.rmse, none.blurred_rmse, fs.rmse, fs.blurred_rmse
        );
        // What the eye sees from a distance improves...
        assert!(fs.blurred_rmse < 0.8 * none.blurred_rmse, "{none:?} vs {fs:?}");
        // ...while pixel by pixel the nearest colour stays the least error possible.
        assert!(none.rmse <= fs.rmse, "{none:?} vs {fs:?}");
    }
}

// The terminal.

fn terminal_output(colours: &str) -> (String, Vec<Rgb8>, u32, u32) {
    let png_path = scratch(&format!("terminal-{colours}.png"));
    let p = png_path.to_string_lossy().into_owned();
    let cli = <rta::cli::Cli as clap::Parser>::try_parse_from([
        "rta",
        "render",
        "--display",
        &format!("terminal:colors={colours}"),
        "--width",
        "7",
        "--height",
        "5",
        "-o",
        &p,
    ])
    .unwrap();
    let mut out = Vec::new();
    rta::run_with_stdout(&cli, &mut out).unwrap();
    let img = image::open(&png_path).unwrap().to_rgb8();
    let px = img.pixels().map(|p| p.0).collect();
    (String::from_utf8(out).unwrap(), px, img.width(), img.height())
}

/// The half-block text for `px` with `code` giving a colour's SGR parameters.
fn expected_text(px: &[Rgb8], w: u32, h: u32, code: impl Fn(Rgb8, u8) -> String) -> String {
    let mut t = String::new();
    for y in (0..h).step_by(2) {
        for x in 0..w {
            let top = code(px[(y * w + x) as usize], 3);
            let bottom =
                if y + 1 < h { code(px[((y + 1) * w + x) as usize], 4) } else { "49".into() };
            t += &format!("\x1b[{top};{bottom}m▀");
        }
        t += "\x1b[0m\n";
    }
    t
}

#[test]
fn terminal_truecolour_output_is_the_image_exactly() {
    let (text, px, w, h) = terminal_output("truecolor");
    assert_eq!((w, h), (7, 5));
    let expected =
        expected_text(&px, w, h, |c, layer| format!("{layer}8;2;{};{};{}", c[0], c[1], c[2]));
    assert_eq!(text, expected);
    assert_eq!(text.lines().count(), 3); // 5 rows, two per line
}

#[test]
fn terminal_256_colour_output_uses_the_nearest_xterm_colours() {
    // xterm's 256 colours 16..=255, by brute force: the cube, then the grey ramp.
    let lv = [0u8, 95, 135, 175, 215, 255];
    let mut table: Vec<Rgb8> = Vec::new();
    for r in lv {
        for g in lv {
            for b in lv {
                table.push([r, g, b]);
            }
        }
    }
    table.extend((0..24u8).map(|k| [8 + 10 * k; 3]));
    let nearest = |c: Rgb8| -> usize {
        let d = |e: &Rgb8| (0..3).map(|k| (i32::from(e[k]) - i32::from(c[k])).pow(2)).sum::<i32>();
        16 + (0..table.len()).min_by_key(|&i| d(&table[i])).unwrap()
    };
    let (text, px, w, h) = terminal_output("256");
    let expected = expected_text(&px, w, h, |c, layer| format!("{layer}8;5;{}", nearest(c)));
    assert_eq!(text, expected);
}

// The display outside rta2, and the boundary.

#[test]
fn the_example_display_outside_rta2_prints_the_render() {
    let (w, h) = (40, 20);
    let page = example_08::print_default_scene(w, h).unwrap();
    let lines: Vec<&str> = page.lines().collect();
    assert_eq!(lines.len(), h as usize);
    assert!(lines.iter().all(|l| l.len() == w as usize));
    assert!(page.bytes().filter(|&b| b != b'\n').all(|b| example_08::RAMP.contains(&b)));
    // Tiles arrive in any order; each character is where its pixel is.
    let scene = rta::scene::load(None).unwrap();
    let model = rta1::illum::create("thesis").unwrap();
    let mut frame = rta2::image::ImageSink::new();
    let settings = rta::render::Settings { width: w, height: h, ..Default::default() };
    rta::render::render(&scene, model.as_ref(), &settings, &mut frame).unwrap();
    for (i, b) in page.bytes().filter(|&b| b != b'\n').enumerate() {
        assert_eq!(b, example_08::character(frame.pixels[i]), "pixel {i}");
    }
    assert!(page.bytes().collect::<BTreeSet<_>>().len() >= 5, "a flat page:\n{page}");
}

// The window, under Xvfb.

/// An X server to show windows on: `DISPLAY` when set, else an Xvfb started here
/// (killed on drop).
struct XServer {
    display: String,
    xvfb: Option<Child>,
}

impl Drop for XServer {
    fn drop(&mut self) {
        if let Some(child) = &mut self.xvfb {
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

/// One window test at a time: they may share a server, and they start their own.
static X_LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// `None` (the test is skipped, saying so) when neither a display nor Xvfb is there, or
/// when `xwd` is missing to grab the window.
fn x_server(test: &str) -> Option<XServer> {
    if !super::support::peer(test, "xwd", "apt-get install x11-apps, as .ci/run does") {
        return None;
    }
    if let Some(d) = std::env::var("DISPLAY").ok().filter(|d| !d.is_empty()) {
        return Some(XServer { display: d, xvfb: None });
    }
    if !super::support::peer(test, "Xvfb", "apt-get install xvfb libxcursor1, as .ci/run does") {
        return None;
    }
    // Other test runs may start servers on this machine at the same moment: Xvfb picks
    // a free display itself and writes its number to `-displayfd` once it accepts
    // connections, so the number read back is a server of ours that is ready.
    // `-noreset`: the grabs (xwd) come and go before rta's window exists, and a server
    // that resets when its last client leaves refuses a client arriving meanwhile.
    let mut child = Command::new("Xvfb")
        .args(["-displayfd", "1", "-noreset", "-screen", "0", "640x480x24", "-nolisten", "tcp"])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap_or_else(|e| panic!("the window test needs an X server: DISPLAY is unset and Xvfb cannot start ({e}); install the package `xvfb` (apt-get install xvfb, as .ci/run does)"));
    let mut line = String::new();
    if let Some(out) = child.stdout.take() {
        let _ = std::io::BufRead::read_line(&mut std::io::BufReader::new(out), &mut line);
    }
    let server = XServer { display: format!(":{}", line.trim()), xvfb: Some(child) };
    assert!(
        line.trim().parse::<u32>().is_ok(),
        "Xvfb did not report a display number (it wrote {line:?})"
    );
    Some(server)
}

/// A window's pixels grabbed with `xwd` (package x11-apps), or `None` when it is not
/// there (yet).
fn grab(display: &str, title: &str) -> Option<(u32, u32, Vec<Rgb8>)> {
    let out = Command::new("xwd")
        .args(["-display", display, "-name", title, "-silent"])
        .stderr(Stdio::null())
        .output()
        .unwrap_or_else(|e| {
            panic!(
                "the window test grabs the screen with xwd: install the package `x11-apps` ({e})"
            )
        });
    if !out.status.success() {
        return None;
    }
    parse_xwd(&out.stdout)
}

/// The pixels of an XWD dump (X11's `XWDFileHeader`: 25 big-endian 32-bit fields, the
/// window name, the colour map, then the rows) of a 24-bit TrueColor visual.
fn parse_xwd(d: &[u8]) -> Option<(u32, u32, Vec<Rgb8>)> {
    let field = |i: usize| -> Option<u32> {
        Some(u32::from_be_bytes(d.get(4 * i..4 * i + 4)?.try_into().ok()?))
    };
    let (header, format, w, h) = (field(0)? as usize, field(2)?, field(4)?, field(5)?);
    let (byte_order, bpp, bpl) = (field(7)?, field(11)?, field(12)? as usize);
    let masks = [field(14)?, field(15)?, field(16)?];
    let ncolours = field(19)? as usize;
    assert_eq!((format, bpp), (2, 32), "expected a 32-bit ZPixmap");
    let data = d.get(header + 12 * ncolours..)?;
    let mut px = Vec::with_capacity((w * h) as usize);
    for y in 0..h as usize {
        for x in 0..w as usize {
            let b: [u8; 4] = data.get(y * bpl + 4 * x..y * bpl + 4 * x + 4)?.try_into().ok()?;
            let v = if byte_order == 0 { u32::from_le_bytes(b) } else { u32::from_be_bytes(b) };
            px.push(masks.map(|m| ((v & m) >> m.trailing_zeros()) as u8));
        }
    }
    Some((w, h, px))
}

/// A child process killed when dropped, so a failing test leaves no window behind.
struct Running(Child);

impl Drop for Running {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Runs `rta` with `args` in a child process on `display` (a child, so that DISPLAY is
/// its own): the `rta-under-test` command.
fn spawn_rta(display: &str, args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_rta-under-test"))
        .args(args)
        .current_dir(super::support::root())
        .env("DISPLAY", display)
        .env_remove("RUST_BACKTRACE")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Grabs the window until it shows `want` (for up to 20 s); the last grab.
fn settle(display: &str, title: &str, want: &[Rgb8]) -> Option<Vec<Rgb8>> {
    let t0 = Instant::now();
    let mut last = None;
    while t0.elapsed() < Duration::from_secs(20) {
        last = grab(display, title).map(|g| g.2);
        if last.as_deref() == Some(want) {
            break;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    last
}

fn wait_with_timeout(child: &mut Child, limit: Duration) -> Option<std::process::ExitStatus> {
    let t0 = Instant::now();
    while t0.elapsed() < limit {
        if let Ok(Some(status)) = child.try_wait() {
            return Some(status);
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    None
}

#[test]
fn the_window_shows_the_image_progressively_and_stays_until_closed() {
    let _one = X_LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let Some(x) = x_server("the_window_shows_the_image_progressively_and_stays_until_closed")
    else {
        return;
    };
    let (w, h) = (96u32, 64u32);
    let out = scratch("window.png");
    let _ = std::fs::remove_file(&out);
    let out_s = out.to_string_lossy().into_owned();
    let (ws, hs) = (w.to_string(), h.to_string());
    let args = [
        "render",
        "--display",
        "window",
        "--wait",
        "--width",
        &ws,
        "--height",
        &hs,
        "--spp",
        "256",
        "--threads",
        "1",
        "-o",
        &out_s,
    ];
    let cli = <rta::cli::Cli as clap::Parser>::try_parse_from(std::iter::once("rta").chain(args))
        .unwrap();
    let rta::cli::Command::Render(render_args) = &cli.command else { unreachable!() };
    let title = rta::display::window_title(render_args);

    let mut running = Running(spawn_rta(&x.display, &args));
    let child = &mut running.0;
    let mut grabs = Vec::new();
    let t0 = Instant::now();
    let last = loop {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "no window showing the image after 2 minutes"
        );
        if let Ok(Some(status)) = child.try_wait() {
            let mut err = String::new();
            if let Some(mut e) = child.stderr.take() {
                let _ = std::io::Read::read_to_string(&mut e, &mut err);
            }
            panic!("rta exited ({status}) although the window was not closed; its stderr: {err}");
        }
        let Some((gw, gh, px)) = grab(&x.display, &title) else {
            std::thread::sleep(Duration::from_millis(20));
            continue;
        };
        assert_eq!((gw, gh), (w, h), "the window is not the image's size");
        grabs.push(px.clone());
        if out.exists() {
            break px;
        }
    };
    // The file is stored just before the window's last redraw; the window must show it.
    let file = image::open(&out).unwrap().to_rgb8();
    let want: Vec<Rgb8> = file.pixels().map(|p| p.0).collect();
    let last = settle(&x.display, &title, &want).unwrap_or(last);
    let differ = last.iter().zip(&want).filter(|(a, b)| a != b).count();
    let first = last.iter().zip(&want).find(|(a, b)| a != b);
    assert!(
        differ == 0,
        "the window does not show the stored image: {differ} pixels differ, first {first:?}"
    );
    assert_eq!(child.try_wait().unwrap(), None, "--wait: the window must stay open until closed");
    // SIGTERM closes the waiting window: exit 143, the image already stored.
    let _ = Command::new("kill").args(["-TERM", &child.id().to_string()]).status();
    let status = wait_with_timeout(child, Duration::from_secs(20));
    let mut err = String::new();
    if let Some(mut e) = child.stderr.take() {
        let _ = std::io::Read::read_to_string(&mut e, &mut err);
    }
    assert_eq!(status.and_then(|s| s.code()), Some(143), "SIGTERM on a waiting window: {err}");
    assert!(err.contains(&format!("{title}: done; Esc or Q closes the window\n")), "{err}");
    assert!(
        err.ends_with(&format!("rta: interrupted; the image was stored in {out_s}\n")),
        "{err}"
    );
    drop(running);

    // Progressive: some grab had finished tiles beside tiles still black.
    let tile_state = |px: &[Rgb8], tx: u32, ty: u32| -> (bool, bool) {
        let mut done = true;
        let mut black = true;
        for y in ty * 16..((ty + 1) * 16).min(h) {
            for x in tx * 16..((tx + 1) * 16).min(w) {
                let i = (y * w + x) as usize;
                done &= px[i] == want[i];
                black &= px[i] == [0, 0, 0];
            }
        }
        (done, black)
    };
    let partial = grabs.iter().filter(|g| {
        let states: Vec<(bool, bool)> = (0..h.div_ceil(16))
            .flat_map(|ty| (0..w.div_ceil(16)).map(move |tx| (tx, ty)))
            .map(|(tx, ty)| tile_state(g, tx, ty))
            .collect();
        states.iter().any(|&(done, black)| done && !black)
            && states.iter().any(|&(done, black)| black && !done)
    });
    let partial = partial.count();
    eprintln!("window: {} grabs, {partial} with the image partly drawn", grabs.len());
    assert!(partial > 0, "no grab showed the image partly drawn ({} grabs)", grabs.len());
}

#[test]
fn the_window_closes_when_done_and_falls_back_without_a_display() {
    let _one = X_LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let Some(x) = x_server("the_window_closes_when_done_and_falls_back_without_a_display") else {
        return;
    };
    let out = scratch("window-exit.png");
    let out_s = out.to_string_lossy().into_owned();
    // Without --wait the window closes when the image is stored.
    let args = ["render", "--display", "window", "--screen", "vga", "-o", &out_s];
    let mut running = Running(spawn_rta(&x.display, &args));
    let status = wait_with_timeout(&mut running.0, Duration::from_secs(120));
    let Some(status) = status else { panic!("without --wait: rta still running after 2 minutes") };
    assert!(status.success());
    assert_eq!(read_indexed(&out).width, 320);

    // No server at all: a clear message, and the file is still written.
    let out2 = scratch("window-none.png");
    let _ = std::fs::remove_file(&out2);
    let out2_s = out2.to_string_lossy().into_owned();
    let child = spawn_rta(
        ":7919",
        &["render", "--display", "window", "--width", "8", "--height", "8", "-o", &out2_s],
    );
    let result = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(result.status.success(), "{stderr}");
    assert!(stderr.contains("rta: cannot open a window (DISPLAY is \":7919\")"), "{stderr}");
    assert!(stderr.contains("going on without the window display"), "{stderr}");
    assert!(out2.exists());

    // A palette screen: the held window ends showing the palette image that was stored.
    let out3 = scratch("window-vga.png");
    let _ = std::fs::remove_file(&out3);
    let out3_s = out3.to_string_lossy().into_owned();
    let args = [
        "render",
        "--display",
        "window",
        "--wait",
        "--screen",
        "vga",
        "--width",
        "64",
        "--height",
        "40",
        "--dither",
        "ordered",
        "-o",
        &out3_s,
    ];
    let cli = <rta::cli::Cli as clap::Parser>::try_parse_from(std::iter::once("rta").chain(args))
        .unwrap();
    let rta::cli::Command::Render(render_args) = &cli.command else { unreachable!() };
    let title = rta::display::window_title(render_args);
    let running = Running(spawn_rta(&x.display, &args));
    let t0 = Instant::now();
    while !out3.exists() {
        assert!(t0.elapsed() < Duration::from_secs(120), "no image after 2 minutes");
        std::thread::sleep(Duration::from_millis(50));
    }
    let stored = read_indexed(&out3);
    let want: Vec<Rgb8> = stored.indices.iter().map(|&i| stored.palette[usize::from(i)]).collect();
    let shown = settle(&x.display, &title, &want);
    drop(running);
    assert!(shown.is_some_and(|px| px == want), "the window does not show the palette image");
}

// The quantisation error in --stats.

#[test]
fn stats_report_the_quantisation_error_against_true_colour() {
    let (vga, tc) = (scratch("stats-vga.png"), scratch("stats-tc.png"));
    let (vga_s, tc_s) = (vga.to_string_lossy().into_owned(), tc.to_string_lossy().into_owned());
    let size = ["--width", "160", "--height", "100"];
    let mut args = vec![
        "render",
        "--display",
        "none",
        "--stats",
        "--screen",
        "vga",
        "--dither",
        "floyd-steinberg",
        "-o",
        &vga_s,
    ];
    args.extend_from_slice(&size);
    let result = spawn_rta("", &args).wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&result.stderr).into_owned();
    assert!(result.status.success(), "{stderr}");
    let mut tc_args = vec!["render", "--display", "none", "-o", &tc_s];
    tc_args.extend_from_slice(&size);
    assert_eq!(rta(&tc_args), ExitCode::SUCCESS);

    let line = stderr
        .lines()
        .find(|l| l.starts_with("quantise  RMSE "))
        .unwrap_or_else(|| panic!("no quantise line:\n{stderr}"));
    let words: Vec<&str> = line.split_whitespace().collect();
    let (rmse, psnr): (f64, f64) = (words[2].parse().unwrap(), words[4].parse().unwrap());
    assert_eq!(words[5], "dB");
    assert!(stderr.contains("palette   vga: "), "{stderr}");
    // The same figures from the two files.
    let shown = read_indexed(&vga);
    let truth = image::open(&tc).unwrap().to_rgb8();
    let sum: f64 = truth
        .pixels()
        .zip(&shown.indices)
        .map(|(t, &i)| {
            (0..3)
                .map(|k| (f64::from(t.0[k]) - f64::from(shown.palette[usize::from(i)][k])).powi(2))
                .sum::<f64>()
        })
        .sum();
    let want = (sum / (160.0 * 100.0 * 3.0)).sqrt();
    assert!((rmse - want).abs() < 0.0005 + 1e-9, "reported RMSE {rmse}, from the files {want}");
    assert!((psnr - 20.0 * (255.0 / want).log10()).abs() < 0.005 + 1e-9, "reported PSNR {psnr}");
    assert!(rmse > 0.5, "a 256-colour image of a render is not exact: RMSE {rmse}");
}

#[test]
fn a_click_in_an_inspecting_window_prints_that_pixels_tree() {
    let _one = X_LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let test = "a_click_in_an_inspecting_window_prints_that_pixels_tree";
    let Some(x) = x_server(test) else { return };
    if !super::support::peer(test, "xdotool", "apt-get install xdotool, as .ci/run does") {
        return;
    }
    let out = scratch("inspect-window.png");
    let _ = std::fs::remove_file(&out);
    let out_s = out.to_string_lossy().into_owned();
    let args = ["render", "--display", "window:inspect", "-W", "96", "-H", "64", "-o", &out_s];
    let cli = <rta::cli::Cli as clap::Parser>::try_parse_from(std::iter::once("rta").chain(args))
        .unwrap();
    let rta::cli::Command::Render(render_args) = &cli.command else { unreachable!() };
    assert!(rta::display::window_title(render_args).contains("inspect-window"));
    let mut running = Running(spawn_rta(&x.display, &args));
    let xdotool = |a: &[&str]| {
        Command::new("xdotool")
            .args(a)
            .env("DISPLAY", &x.display)
            .output()
            .unwrap_or_else(|e| panic!("xdotool: {e}"))
    };
    // The window, once the image is stored and it waits for clicks.
    let t0 = Instant::now();
    let id = loop {
        assert!(t0.elapsed() < Duration::from_secs(60), "no window after 60 s");
        // `--name` is a regular expression: the file name alone, no parentheses.
        let found = xdotool(&["search", "--name", "inspect-window"]);
        let id = String::from_utf8_lossy(&found.stdout).lines().next().map(str::to_owned);
        match id {
            Some(id) if out.exists() => break id,
            _ => std::thread::sleep(Duration::from_millis(50)),
        }
    };
    std::thread::sleep(Duration::from_millis(300));
    // Press and hold past a redraw (the window sees the button's state at each redraw).
    xdotool(&["mousemove", "--window", &id, "40", "30"]);
    xdotool(&["mousedown", "1"]);
    std::thread::sleep(Duration::from_millis(300));
    xdotool(&["mouseup", "1"]);
    std::thread::sleep(Duration::from_millis(300));
    let child = &mut running.0;
    assert_eq!(child.try_wait().unwrap(), None, "window:inspect waits to be closed");
    let _ = Command::new("kill").args(["-TERM", &child.id().to_string()]).status();
    let _ = wait_with_timeout(child, Duration::from_secs(20));
    let mut err = String::new();
    if let Some(mut e) = child.stderr.take() {
        let _ = std::io::Read::read_to_string(&mut e, &mut err);
    }
    println!("{err}");
    assert!(err.contains("done; Esc or Q closes the window; click a pixel to inspect it"), "{err}");
    // The tree printed is `rta inspect`'s for that pixel.
    let inspect = super::support::rta(&["inspect", "-W", "96", "-H", "64", "--pixel", "40,30"]);
    let tree = String::from_utf8_lossy(&inspect.stdout).into_owned();
    assert!(tree.starts_with("pixel (40, 30) of the default scene"), "{tree}");
    assert!(err.contains(&tree), "the click printed no tree of (40, 30):\n{err}");
}
