//! The display boundary in motion: a sink that stops the render (or fails) stops the
//! workers within a tile each and gets `abort_frame` once; `tick` is called while the
//! render runs; a failing live display is dropped with one warning and the file is
//! still stored; a palette known before rendering reaches every block; the Sixel stream
//! decoded back equals the stored image after the stated quantisation; the web page and
//! its frame exist during the render and equal the image at the end; `--progressive`
//! refines the whole image in passes and ends bit-identical to a render tile by tile.

use crate::support::{read_png, rta_command, scratch};
use rta2::image::{Encoding, ImageSink};
use rta2::palette::{PaletteKind, Rgb8};
use rta2::screen::Screen;
use rta2::{Abort, Block, Flow, Frame, FrameInfo, PixelSink, RenderReport, SinkError};
use std::io::Read;
use std::process::Stdio;
use std::time::{Duration, Instant};

/// A sink that stops the render (or fails) at its `at`-th block or first tick, and
/// records what it was told.
#[derive(Default)]
struct Stopper {
    at: usize,
    fail: bool,
    on_tick: bool,
    blocks: usize,
    ticks: usize,
    aborts: Vec<(Abort, RenderReport)>,
    finished: bool,
}

impl Stopper {
    fn answer(&self, why: &str) -> Result<Flow, SinkError> {
        if self.fail {
            Err(SinkError(format!("{why}: the device is gone")))
        } else {
            Ok(Flow::Stop(format!("{why}: enough")))
        }
    }
}

impl PixelSink for Stopper {
    fn put_block(&mut self, _: &Block<'_>) -> Result<Flow, SinkError> {
        self.blocks += 1;
        if !self.on_tick && self.blocks == self.at {
            return self.answer("block");
        }
        Ok(Flow::Continue)
    }
    fn tick(&mut self, _: &RenderReport) -> Result<Flow, SinkError> {
        self.ticks += 1;
        if self.on_tick {
            return self.answer("tick");
        }
        Ok(Flow::Continue)
    }
    fn finish_frame(&mut self, _: &Frame<'_>) -> Result<(), SinkError> {
        self.finished = true;
        Ok(())
    }
    fn abort_frame(&mut self, reason: &Abort, progress: &RenderReport) {
        self.aborts.push((reason.clone(), progress.clone()));
    }
}

fn render_into(
    sink: &mut dyn PixelSink,
    settings: &rta::render::Settings,
) -> Result<(), rta::Error> {
    let scene = rta::scene::load(None)?;
    let model = rta1::illum::create("thesis").map_err(|e| rta::Error::Input(e.to_string()))?;
    rta::render::render(&scene, model.as_ref(), settings, sink).map(|_| ())
}

fn big(threads: usize) -> rta::render::Settings {
    rta::render::Settings {
        width: 640,
        height: 480,
        spp: 64,
        threads: Some(threads),
        ..Default::default()
    }
}

#[test]
fn a_sink_that_stops_or_fails_at_block_1_stops_the_workers_within_a_tile_each() {
    // 640 × 480 in 16 × 16 tiles: 1200 tiles of 64 samples. After the stop no worker
    // starts a tile, so the render traces the tiles already waiting in the channel and
    // at most the one each worker is tracing: a handful, measured here in tiles (not in
    // wall time). The bound asserted is the acceptance's 5 % of the full render (60
    // tiles), which a loaded machine cannot break by delaying the calling thread; an
    // idle one traces at most 1 + 2 per worker.
    let threads = 2;
    for fail in [false, true] {
        let mut s = Stopper { at: 1, fail, ..Stopper::default() };
        let result = render_into(&mut s, &big(threads));
        assert_eq!(s.blocks, 1, "no block after the stop");
        assert!(!s.finished);
        assert_eq!(s.aborts.len(), 1, "abort_frame once");
        let (reason, progress) = &s.aborts[0];
        let traced = progress.tiles_traced;
        println!("fail {fail}: {reason}; {traced} of 1200 tiles traced with {threads} workers");
        assert!((1..=1200 / 20).contains(&traced), "{traced} tiles traced");
        assert_eq!(progress.blocks_total, 1200);
        let message = result.err().map(|e| (e.exit_code(), e.to_string()));
        if fail {
            assert_eq!(*reason, Abort::Failed("block: the device is gone".into()));
            assert_eq!(message, Some((1, "block: the device is gone".into())));
        } else {
            assert_eq!(*reason, Abort::Stopped("block: enough".into()));
            assert_eq!(
                message,
                Some((
                    130,
                    "stopped (block: enough); (--checkpoint FILE keeps finished tiles)".into()
                ))
            );
        }
    }
}

#[test]
fn tick_comes_while_the_render_runs_and_can_stop_it() {
    let mut s = Stopper { on_tick: true, ..Stopper::default() };
    let result = render_into(&mut s, &big(2));
    assert!(result.is_err());
    assert_eq!(s.ticks, 1, "stopped at the first tick");
    assert_eq!(s.aborts.len(), 1);
    assert_eq!(s.aborts[0].0, Abort::Stopped("tick: enough".into()));
    let traced = s.aborts[0].1.tiles_traced;
    assert!(traced < 1200 && s.blocks as u64 <= traced, "{} blocks, {traced} traced", s.blocks);
    // A sink that never stops is ticked about every 50 ms until the end.
    let mut s = Stopper::default();
    let settings = rta::render::Settings {
        width: 160,
        height: 120,
        spp: 64,
        threads: Some(1),
        ..Default::default()
    };
    let t0 = Instant::now();
    assert!(render_into(&mut s, &settings).is_ok());
    let elapsed = t0.elapsed();
    println!("{} ticks in {elapsed:?}", s.ticks);
    assert!(s.finished && s.aborts.is_empty());
    assert!(
        s.ticks >= 1 || elapsed < Duration::from_millis(100),
        "{} ticks in {elapsed:?}",
        s.ticks
    );
}

/// The blocks a live display of `--screen vga --palette cube` gets: its frame info's
/// palette and every block's indices.
#[test]
fn a_known_palette_reaches_the_display_from_the_first_block() {
    struct Probe {
        palette: Vec<Rgb8>,
        blocks: Vec<(Vec<Rgb8>, Vec<u8>)>,
    }
    impl PixelSink for &mut Probe {
        fn begin_frame(&mut self, info: &FrameInfo) -> Result<(), SinkError> {
            self.palette = info.palette.as_ref().map(|p| p.colours.clone()).unwrap_or_default();
            Ok(())
        }
        fn put_block(&mut self, b: &Block<'_>) -> Result<Flow, SinkError> {
            let truth = b.pixels.iter().map(|p| p.map(|v| Encoding::Srgb.encode(v))).collect();
            self.blocks.push((truth, b.indices.map(<[u8]>::to_vec).unwrap_or_default()));
            Ok(Flow::Continue)
        }
    }
    let cli = <rta::cli::Cli as clap::Parser>::try_parse_from([
        "rta",
        "render",
        "--screen",
        "vga",
        "--palette",
        "cube",
        "--width",
        "64",
        "--height",
        "40",
    ])
    .unwrap_or_else(|e| panic!("{e}"));
    let rta::cli::Command::Render(args) = &cli.command else { unreachable!() };
    let mut probe = Probe { palette: Vec::new(), blocks: Vec::new() };
    let mut out = Vec::new();
    let dir = scratch("known-palette");
    let args = rta::cli::RenderArgs { output: dir.join("v.png"), ..args.clone() };
    let options = rta2::store::Options::default();
    let mut display = rta::display::build(
        &args,
        rta2::store::Format::Png,
        Encoding::Srgb,
        options,
        &mut out,
        None,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    display.add_live("probe", Box::new(&mut probe));
    let settings =
        rta::render::Settings { width: 64, height: 40, threads: Some(2), ..Default::default() };
    assert!(render_into(&mut display, &settings).is_ok());
    drop(display);
    let vga = Screen::by_name("vga").unwrap_or_default();
    assert_eq!(probe.palette.len(), 216, "the 6 × 6 × 6 cube of the VGA's levels");
    assert_eq!(probe.palette, rta2::palette::build(PaletteKind::Cube, &vga, &[]).colours);
    assert_eq!(probe.blocks.len(), 4 * 3);
    let d2 =
        |a: Rgb8, b: Rgb8| (0..3).map(|k| (i32::from(a[k]) - i32::from(b[k])).pow(2)).sum::<i32>();
    for (n, (truth, indices)) in probe.blocks.iter().enumerate() {
        assert_eq!(indices.len(), truth.len(), "block {n} has no indices");
        for (t, &i) in truth.iter().zip(indices) {
            // An entry of the palette, and the nearest one (no dither).
            let shown = probe.palette[usize::from(i)];
            let best = probe.palette.iter().map(|&e| d2(e, *t)).min().unwrap_or(0);
            assert_eq!(d2(shown, *t), best, "block {n}: {t:?} shown as {shown:?}");
        }
    }
}

/// The pixels a Sixel stream leaves on the screen: every picture is drawn from the same
/// origin (each block's picture is wrapped in ESC 7 … ESC 8, the last is the whole
/// frame); `None` where nothing was painted. Also the number of pictures.
fn decode_sixel(stream: &[u8]) -> (Vec<Vec<Option<Rgb8>>>, usize) {
    let mut canvas: Vec<Vec<Option<Rgb8>>> = Vec::new();
    let mut pictures = 0;
    let mut i = 0;
    let number = |i: &mut usize| -> u32 {
        let mut n = 0;
        while *i < stream.len() && stream[*i].is_ascii_digit() {
            n = n * 10 + u32::from(stream[*i] - b'0');
            *i += 1;
        }
        n
    };
    while i < stream.len() {
        if stream[i..].starts_with(b"\x1bP") {
            pictures += 1;
            while stream[i] != b'q' {
                i += 1;
            }
            i += 1;
            let mut regs = vec![[0u8; 3]; 256];
            let (mut x, mut band, mut colour) = (0usize, 0usize, 0usize);
            loop {
                let c = stream[i];
                match c {
                    b'\x1b' => {
                        assert_eq!(stream[i + 1], b'\\', "a picture ends with ST");
                        i += 2;
                        break;
                    }
                    b'"' => {
                        i += 1;
                        for _ in 0..4 {
                            number(&mut i);
                            if stream[i] == b';' {
                                i += 1;
                            }
                        }
                    }
                    b'#' => {
                        i += 1;
                        colour = number(&mut i) as usize;
                        if stream[i] == b';' {
                            i += 1;
                            assert_eq!(number(&mut i), 2, "RGB colours");
                            let mut rgb = [0u32; 3];
                            for v in &mut rgb {
                                i += 1; // ';'
                                *v = number(&mut i);
                            }
                            // Percent back to 8 bits, rounded.
                            regs[colour] = rgb.map(|p| ((p * 255 + 50) / 100) as u8);
                        }
                    }
                    b'$' => {
                        x = 0;
                        i += 1;
                    }
                    b'-' => {
                        x = 0;
                        band += 1;
                        i += 1;
                    }
                    b'!' | 63..=126 => {
                        let mut run = 1;
                        if c == b'!' {
                            i += 1;
                            run = number(&mut i) as usize;
                        }
                        let bits = stream[i] - 63;
                        i += 1;
                        for dx in 0..run {
                            for k in 0..6 {
                                if bits & (1 << k) != 0 {
                                    let (px, py) = (x + dx, band * 6 + k);
                                    if canvas.len() <= py {
                                        canvas.resize(py + 1, Vec::new());
                                    }
                                    if canvas[py].len() <= px {
                                        canvas[py].resize(px + 1, None);
                                    }
                                    canvas[py][px] = Some(regs[colour]);
                                }
                            }
                        }
                        x += run;
                    }
                    other => panic!("unexpected byte {other} in a picture"),
                }
            }
        } else {
            i += 1;
        }
    }
    (canvas, pictures)
}

fn sixel_render(
    dir: &std::path::Path,
    name: &str,
    extra: &[&str],
) -> (Vec<u8>, std::path::PathBuf) {
    let png = dir.join(name);
    let p = png.display().to_string();
    let mut args =
        vec!["rta", "render", "--display", "sixel", "--width", "50", "--height", "37", "-o", &p];
    args.extend_from_slice(extra);
    let cli =
        <rta::cli::Cli as clap::Parser>::try_parse_from(args).unwrap_or_else(|e| panic!("{e}"));
    let mut out = Vec::new();
    rta::run_with_stdout(&cli, &mut out).unwrap_or_else(|e| panic!("{e}"));
    (out, png)
}

#[test]
fn the_sixel_stream_decodes_to_the_stored_image_in_the_colour_cube() {
    let dir = scratch("sixel");
    let (stream, png) = sixel_render(&dir, "s.png", &[]);
    let (canvas, pictures) = decode_sixel(&stream);
    // 50 × 37 is 4 × 3 tiles (the last column 2 wide, the last row 5 tall): a picture
    // per block, then the whole frame.
    assert_eq!(pictures, 12 + 1);
    let (w, h, px) = read_png(&png);
    assert!(canvas.len() >= h as usize);
    let cube = |v: u8| 51 * ((u32::from(v) + 25) / 51) as u8;
    let mut distinct = std::collections::BTreeSet::new();
    for y in 0..h as usize {
        for x in 0..w as usize {
            let want = px[y * w as usize + x].map(cube);
            assert_eq!(canvas[y].get(x).copied().flatten(), Some(want), "pixel ({x}, {y})");
            distinct.insert(want);
        }
    }
    assert!(distinct.len() > 8, "a flat picture: {distinct:?}");
    // Drawn per block: the first picture alone paints exactly its block.
    let first_end = stream.windows(2).position(|w| w == b"\x1b\\").unwrap_or(0) + 2;
    let (first, _) = decode_sixel(&stream[..first_end]);
    let painted: usize = first.iter().map(|r| r.iter().filter(|p| p.is_some()).count()).sum();
    assert!(painted > 0 && painted <= 16 * 16, "{painted} pixels in the first picture");
}

#[test]
fn a_palette_screen_draws_its_palette_in_sixel() {
    let dir = scratch("sixel-vga");
    let (stream, png) = sixel_render(&dir, "v.png", &["--screen", "vga", "--palette", "cube"]);
    let (canvas, _) = decode_sixel(&stream);
    let (w, h, px) = read_png(&png);
    // Sixel colours are whole percents: an entry v shows as round(255·round(100·v/255)/100).
    let percent = |v: u8| (((u32::from(v) * 100 + 127) / 255 * 255 + 50) / 100) as u8;
    for y in 0..h as usize {
        for x in 0..w as usize {
            let want = px[y * w as usize + x].map(percent);
            assert_eq!(canvas[y].get(x).copied().flatten(), Some(want), "pixel ({x}, {y})");
        }
    }
}

#[test]
fn a_closed_pipe_drops_the_sixel_display_with_one_warning_and_the_file_is_whole() {
    // `rta render --display sixel -o x.png | head -c 100`: the reader takes 100 bytes
    // and goes away.
    let dir = scratch("sixel-pipe");
    let (x, plain) = (dir.join("x.png"), dir.join("plain.png"));
    let size = ["--width", "320", "--height", "240", "--spp", "4"];
    let mut child = rta_command(["render", "--display", "sixel", "-o", &x.display().to_string()])
        .args(size)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("{e}"));
    let mut head = [0u8; 100];
    let mut stdout = child.stdout.take().unwrap_or_else(|| unreachable!());
    let _ = stdout.read_exact(&mut head);
    drop(stdout);
    let out = child.wait_with_output().unwrap_or_else(|e| panic!("{e}"));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(head.starts_with(b"\x1b7\x1bP0;1;0q"), "{:?}", String::from_utf8_lossy(&head));
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert_eq!(
        err,
        "rta: the sixel display failed (Broken pipe (os error 32)); going on without it, the image is still stored\n"
    );
    let o = rta_command(["render", "-o", &plain.display().to_string()]).args(size).output();
    assert_eq!(o.map(|o| o.status.code()).ok().flatten(), Some(0));
    let (a, b) = (std::fs::read(&x).unwrap_or_default(), std::fs::read(&plain).unwrap_or_default());
    assert!(!a.is_empty() && a == b, "x.png differs from a render without the display");
}

#[test]
fn the_web_page_and_its_frame_exist_while_rendering_and_equal_the_image_at_the_end() {
    let dir = scratch("web");
    let (web, x) = (dir.join("page"), dir.join("x.png"));
    let child = rta_command([
        "render",
        "--display",
        &format!("web:{}", web.display()),
        "--width",
        "160",
        "--height",
        "120",
        "--spp",
        "256",
        "--threads",
        "1",
        "-o",
        &x.display().to_string(),
    ])
    .stdout(Stdio::null())
    .stderr(Stdio::piped())
    .spawn()
    .unwrap_or_else(|e| panic!("{e}"));
    let mut child = crate::support::Killed(child);
    let (page, frame) = (web.join("index.html"), web.join("frame.png"));
    let t0 = Instant::now();
    let mut mid = None;
    while t0.elapsed() < Duration::from_secs(120) {
        if child.0.try_wait().ok().flatten().is_some() {
            break;
        }
        let html = std::fs::read_to_string(&page).unwrap_or_default();
        if html.contains("rendering: ")
            && !html.contains("rendering: 0 %")
            && frame.exists()
            && !x.exists()
        {
            mid = Some((html, read_png(&frame)));
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let Some((html, (w, h, shown))) = mid else { panic!("no page mid-render") };
    assert!(html.contains("<meta http-equiv=\"refresh\" content=\"1\">"), "{html}");
    assert_eq!((w, h), (160, 120));
    let out = child.wait();
    assert_eq!(out.as_ref().map(|o| o.status.code()).ok().flatten(), Some(0), "{out:?}");
    let html = std::fs::read_to_string(&page).unwrap_or_default();
    assert!(html.contains("<p id=\"status\">done in ") && !html.contains("refresh"), "{html}");
    let stored = read_png(&x);
    assert_eq!(read_png(&frame), stored, "the final frame is the stored image");
    // Mid-render the page showed the image partly drawn: some finished tiles, some still
    // black where the image is not.
    let pending = shown.iter().zip(&stored.2).filter(|(s, t)| **s == [0; 3] && **t != [0; 3]);
    let done = shown.iter().zip(&stored.2).filter(|(s, t)| s == t && **t != [0; 3]);
    let (pending, done) = (pending.count(), done.count());
    assert!(pending > 0 && done > 0, "mid-render: {done} pixels drawn, {pending} pending");
}

/// What a progressive render shows: `(samples, x, y)` of every block, in order.
#[test]
fn a_progressive_render_refines_the_whole_image_and_ends_bit_identical() {
    struct Passes(Vec<(u32, u32, u32)>);
    impl PixelSink for Passes {
        fn put_block(&mut self, b: &Block<'_>) -> Result<Flow, SinkError> {
            self.0.push((b.samples, b.x, b.y));
            Ok(Flow::Continue)
        }
    }
    let (w, h, spp) = (72, 40, 16);
    let base = rta::render::Settings { width: w, height: h, spp, ..Default::default() };
    let scene = rta::scene::load(None).unwrap_or_else(|e| panic!("{e}"));
    let model = rta1::illum::create("thesis").unwrap_or_else(|e| panic!("{e}"));
    let tiles = (w.div_ceil(16) * h.div_ceil(16)) as usize;
    let mut tile_render = ImageSink::new();
    let full = rta::render::render(&scene, model.as_ref(), &base, &mut tile_render)
        .unwrap_or_else(|e| panic!("{e}"));
    for threads in [1, 2] {
        let s = rta::render::Settings { progressive: true, threads: Some(threads), ..base.clone() };
        let mut image = ImageSink::new();
        let mut passes = Passes(Vec::new());
        let mut tee = rta2::Tee(vec![&mut image, &mut passes]);
        let report = rta::render::render(&scene, model.as_ref(), &s, &mut tee)
            .unwrap_or_else(|e| panic!("{e}"));
        drop(tee);
        let bits =
            |i: &ImageSink| i.pixels.iter().flatten().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert!(bits(&image) == bits(&tile_render), "{threads} threads: not bit-identical");
        assert_eq!(report.counts, full.counts, "the same rays");
        // Passes of 1, 2, 4, 8, 16 samples, each over every tile, in order.
        let samples: Vec<u32> = passes.0.iter().map(|b| b.0).collect();
        let want: Vec<u32> = [1, 2, 4, 8, 16].iter().flat_map(|&n| vec![n; tiles]).collect();
        assert_eq!(samples, want);
        let mut first: Vec<(u32, u32)> = passes.0[..tiles].iter().map(|b| (b.1, b.2)).collect();
        first.sort_unstable();
        first.dedup();
        assert_eq!(first.len(), tiles, "the first pass covers the whole image");
    }
    // The first pass is 1 sample of 16: its camera rays are 1/16 of the render's.
    let one = rta::render::Settings { spp: 1, ..base.clone() };
    let first = rta::render::render(&scene, model.as_ref(), &one, &mut ImageSink::new())
        .unwrap_or_else(|e| panic!("{e}"));
    println!("first pass {} rays of {}", first.counts.total(), full.counts.total());
    assert!(first.counts.total() * 10 <= full.counts.total());
}

#[test]
fn progressive_and_checkpoint_are_refused_together_and_the_cli_file_is_bit_identical() {
    let dir = scratch("progressive-cli");
    let (a, b) = (dir.join("a.exr"), dir.join("b.exr"));
    let size = ["--width", "48", "--height", "32", "--spp", "9"];
    for (out, extra) in [(&a, None), (&b, Some("--progressive"))] {
        let o = rta_command(["render", "-o", &out.display().to_string()])
            .args(size)
            .args(extra)
            .output();
        assert_eq!(o.map(|o| o.status.code()).ok().flatten(), Some(0));
    }
    let (x, y) = (std::fs::read(&a).unwrap_or_default(), std::fs::read(&b).unwrap_or_default());
    assert!(!x.is_empty() && x == y, "--progressive changed the EXR");
    let o = rta_command(["render", "--progressive", "--checkpoint"])
        .arg(dir.join("c.ckpt"))
        .args(["-o", &a.display().to_string()])
        .output()
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        "rta: --progressive and --checkpoint do not go together: a checkpoint keeps finished tiles, and a progressive render finishes none before its last pass\n"
    );
}
