//! The main loop (thesis §4.3): every pixel's ray traced, every finished block handed
//! to the display.
//!
//! The image is cut into 16 × 16 tiles that worker threads render in any order. Each
//! pixel draws its samples from a generator seeded by the render seed and the pixel's
//! index, and ray counts are sums, so the image and the statistics are the same bits
//! whatever the number of threads. Workers send finished tiles to the calling thread,
//! which alone talks to the [`PixelSink`]; a display therefore needs no locking.
//!
//! The calling thread also assembles the frame (handed to
//! [`PixelSink::finish_frame`]), calls [`PixelSink::tick`] every [`TICK`], and stops the
//! render when a sink asks ([`Flow::Stop`]), fails, or the user interrupts: the workers
//! look at one flag before each tile, so each finishes at most the tile it is tracing,
//! and the sink gets [`PixelSink::abort_frame`] once, with the reason.
//!
//! With [`Settings::progressive`] the image is rendered in passes over the whole image,
//! 1, 2, 4, … samples per pixel so far, each tile's block replacing the last; every pixel
//! keeps its generators between passes ([`rta1::trace::PixelSamples`]), so the final
//! image is the same bits as a render tile by tile.

use crate::checkpoint::{self, SavedTile};
use crate::Error;
use rta1::illum::IlluminationModel;
use rta1::primitives::mesh::Shading;
use rta1::scene::Scene;
use rta1::trace::adaptive::Adaptive;
use rta1::trace::atmosphere::Atmosphere;
use rta1::trace::{PixelSamples, RayCounts, ShadowCache, Tracer};
use rta2::image::ImageSink;
use rta2::{Abort, Block, Flow, Frame, FrameInfo, Linear, PixelSink, RenderReport, SinkError};
use std::fmt::Write as _;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Side of a square tile, in pixels.
pub const TILE: u32 = 16;

/// Time between two calls of [`PixelSink::tick`].
pub const TICK: Duration = Duration::from_millis(50);

/// Stack size of a worker thread: recursion to the deepest `--max-depth` fits.
const WORKER_STACK: usize = 64 * 1024 * 1024;

/// How to render.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// Maximum recursion depth.
    pub max_depth: u32,
    /// Worker threads; `None`: one per core.
    pub threads: Option<usize>,
    /// Seed of the sample positions.
    pub seed: u64,
    /// Show a progress bar on stderr.
    pub progress: bool,
    /// Atmospheric attenuation, applied whatever the model (thesis §3.5.2).
    pub atmosphere: Atmosphere,
    /// How triangle meshes are shaded (`--shading`, a TOML scene's `[render] shading`).
    pub shading: Shading,
    /// Save finished tiles to a checkpoint (and resume from it); see [`crate::checkpoint`].
    pub checkpoint: Option<checkpoint::Spec>,
    /// On an interrupt, store the image of the finished tiles (the others black)
    /// through the sink (`--write-partial`).
    pub write_partial: bool,
    /// Render in passes over the whole image, each adding samples to every pixel
    /// (1, 2, 4, … so far), instead of tile by tile; the final image is the same bits.
    pub progressive: bool,
    /// The scene's name, told to the display ([`FrameInfo::scene`]).
    pub scene: String,
    /// The model's name, told to the display ([`FrameInfo::model`]).
    pub model: String,
    /// Render only these pixels of the frame (a part, see [`crate::split`]); `None`: all.
    pub region: Option<crate::split::Region>,
    /// Adaptive supersampling (`--aa adaptive`) instead of `spp` samples per pixel;
    /// `None`: `spp` stratified samples (`--aa none`).
    pub adaptive: Option<Adaptive>,
    /// Image layers to store beside the colour (`--aov`, [`crate::aov`]); empty: none.
    pub aov: Vec<crate::aov::Aov>,
    /// Cone tracing (`--aa cone`): one cone per pixel, `spp` rays where it falls back.
    pub cone: Option<rta1::trace::cone::Cone>,
}

impl Default for Settings {
    fn default() -> Settings {
        Settings {
            width: 640,
            height: 480,
            spp: 1,
            max_depth: 5,
            threads: None,
            seed: 0,
            progress: false,
            atmosphere: Atmosphere::None,
            shading: Shading::default(),
            checkpoint: None,
            write_partial: false,
            progressive: false,
            scene: String::new(),
            model: String::new(),
            region: None,
            adaptive: None,
            aov: Vec::new(),
            cone: None,
        }
    }
}

/// What a render did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Report {
    /// Rays by kind.
    pub counts: RayCounts,
    /// Time spent preparing the render: the scene's plan, the tracer, the worker
    /// threads and the list of tiles.
    pub build: Duration,
    /// Time the model spent preparing for the scene before the render (radiosity's
    /// solve; next to nothing for the other models).
    pub prepare: Duration,
    /// Time spent tracing.
    pub render: Duration,
    /// Time the sink took to finish (store the file, say).
    pub finish: Duration,
    /// Threads used.
    pub threads: usize,
    /// Pixels rendered.
    pub pixels: u64,
    /// What the scene needed (the machinery it did not need was skipped).
    pub plan: rta1::scene::Plan,
    /// The adaptive supersampling the render used, if any.
    pub adaptive: Option<Adaptive>,
    /// The cone tracing the render used, if any.
    pub cone: Option<rta1::trace::cone::Cone>,
}

/// Renders `scene` with `model` into `sink`.
pub fn render(
    scene: &Scene,
    model: &dyn IlluminationModel,
    s: &Settings,
    sink: &mut dyn PixelSink,
) -> Result<Report, Error> {
    let t0 = Instant::now();
    let tracer = tracer(scene, model, s);
    let built = t0.elapsed();
    let mut report = render_with(&tracer, s, sink)?;
    report.build += built;
    Ok(report)
}

/// The tracer `s` describes for `scene` and `model`: its depth limit, atmosphere and
/// shading (per-object models, when a render has them, are set on it afterwards).
pub fn tracer<'a>(scene: &'a Scene, model: &'a dyn IlluminationModel, s: &Settings) -> Tracer<'a> {
    let mut tracer = Tracer::new(scene, model, s.max_depth);
    tracer.atmosphere = s.atmosphere;
    tracer.shading = s.shading;
    tracer.cone_shadows = s.cone.is_some_and(|c| c.shadows);
    tracer
}

/// The samples per pixel reached after each pass: `[spp]` for a render tile by tile;
/// 1, 2, 4, … up to `spp` for a progressive one.
pub fn passes(spp: u32, progressive: bool) -> Vec<u32> {
    let spp = spp.max(1);
    if !progressive {
        return vec![spp];
    }
    let mut out: Vec<u32> =
        std::iter::successors(Some(1u32), |&n| n.checked_mul(2)).take_while(|&n| n < spp).collect();
    out.push(spp);
    out
}

/// Renders with a tracer prepared by the caller (say, with per-object models in
/// [`Tracer::object_models`]); `s.max_depth` and `s.atmosphere` are the tracer's own.
pub fn render_with(
    tracer: &Tracer<'_>,
    s: &Settings,
    sink: &mut dyn PixelSink,
) -> Result<Report, Error> {
    if s.progressive && s.cone.is_some() {
        return Err(Error::Input(
            "--progressive and --aa cone do not go together: a cone is one sample per pixel, not passes".to_owned(),
        ));
    }
    if s.progressive && s.adaptive.is_some() {
        return Err(Error::Input(
            "--progressive and --aa adaptive do not go together: adaptive supersampling decides a pixel's samples from its corners, not in passes".to_owned(),
        ));
    }
    if !s.aov.is_empty() {
        let with = [
            (s.progressive, "--progressive"),
            (s.checkpoint.is_some(), "--checkpoint"),
            (s.adaptive.is_some(), "--aa adaptive"),
            (s.cone.is_some(), "--aa cone"),
            (s.region.is_some(), "--crop and --tile"),
        ];
        if let Some((_, flag)) = with.iter().find(|(on, _)| *on) {
            return Err(Error::Input(format!(
                "--aov (and --denoise) and {flag} do not go together: image layers are gathered per pixel from its own samples in one render of the whole frame"
            )));
        }
    }
    if s.progressive && s.checkpoint.is_some() {
        return Err(Error::Input(
            "--progressive and --checkpoint do not go together: a checkpoint keeps finished tiles, and a progressive render finishes none before its last pass".to_owned(),
        ));
    }
    let t0 = Instant::now();
    let mut builder = rayon::ThreadPoolBuilder::new().stack_size(WORKER_STACK);
    if let Some(n) = s.threads {
        builder = builder.num_threads(n);
    }
    let pool =
        builder.build().map_err(|e| Error::Runtime(format!("cannot start worker threads: {e}")))?;
    let threads = pool.current_num_threads();
    // The frame's grid of tiles, clipped to the part when there is one.
    let region = s.region.unwrap_or(crate::split::Region::full(s.width, s.height));
    let mut all: Vec<(u32, u32, u32, u32)> = region.tiles(TILE).collect();
    shuffle(&mut all);
    let total_tiles = all.len();
    let passes = passes(s.spp, s.progressive);
    let mut info = FrameInfo::new(s.width, s.height);
    info.spp = s.spp.max(1);
    info.passes = passes.len() as u32;
    info.tile = TILE;
    info.tiles = total_tiles as u32;
    info.scene = s.scene.clone();
    info.model = s.model.clone();
    info.extra_channels = crate::aov::channels(&s.aov);
    let sink_err = |e: SinkError| Error::Runtime(e.to_string());
    sink.begin_frame(&info).map_err(sink_err)?;
    let stop = AtomicBool::new(false);
    let mut feed = Feed {
        sink,
        frame: ImageSink::new(),
        report: RenderReport::default(),
        stop: &stop,
        stopped: None,
        last_tick: Instant::now(),
        start: Instant::now(),
    };
    feed.report.blocks_total = (total_tiles * passes.len()) as u64;
    feed.report.threads = threads;
    let _ = feed.frame.begin_frame(&info);
    let bar = progress_bar(s.progress, feed.report.blocks_total);
    let build = t0.elapsed();

    // Nothing lost: tiles saved by an earlier, interrupted run go straight to the sink.
    let mut tiles = all.clone();
    let mut saved: Vec<SavedTile> = Vec::new();
    if let Some(spec) = s.checkpoint.as_ref().filter(|c| c.resume) {
        saved = checkpoint::load(spec, s.width, s.height, region)?;
        for t in &saved {
            let mut block = Block::new(t.x, t.y, t.width, t.height, &t.pixels);
            block.samples = info.spp;
            feed.put(&block);
        }
        let done: std::collections::HashSet<(u32, u32)> =
            saved.iter().map(|t| (t.x, t.y)).collect();
        tiles.retain(|t| !done.contains(&(t.0, t.1)));
        if let Some(b) = &bar {
            b.inc(saved.len() as u64);
        }
    }
    let loaded = saved.len();
    let mut received = 0usize;
    let mut saver = s.checkpoint.as_ref().map(|c| checkpoint::Saver::new(c, s.width, s.height));
    let mut last_save = Instant::now();
    let mut save_failure = None;

    // Per pixel, its generators between passes: only a progressive render needs them.
    let mut states: Vec<Vec<PixelSamples>> =
        if passes.len() > 1 { vec![Vec::new(); tiles.len()] } else { Vec::new() };
    let mut counts = RayCounts::default();
    feed.start = Instant::now();
    for &until in &passes {
        if feed.stopped.is_some() {
            break;
        }
        let last = until == *passes.last().unwrap_or(&until);
        let (tx, rx) = mpsc::channel::<Tile>();
        std::thread::scope(|scope| {
            let (tiles, stop, pool) = (&tiles, &stop, &pool);
            let states = &mut states;
            scope.spawn(move || {
                pool.install(|| {
                    use rayon::prelude::*;
                    let go = |tx: &mut mpsc::Sender<Tile>, &t, state| {
                        if !stop.load(Ordering::Relaxed) && !checkpoint::interrupted() {
                            let _ = tx.send(render_tile(tracer, s, t, until, state));
                        }
                    };
                    if states.is_empty() {
                        tiles.par_iter().for_each_with(tx, |tx, t| go(tx, t, None));
                    } else {
                        tiles
                            .par_iter()
                            .zip(states.par_iter_mut())
                            .for_each_with(tx, |tx, (t, st)| go(tx, t, Some(st)));
                    }
                });
            });
            feed.arrivals(&rx, |feed, tile| {
                received += 1;
                counts += tile.counts;
                feed.report.tiles_traced += 1;
                feed.report.rays = counts.total();
                let mut block = Block::new(tile.x, tile.y, tile.width, tile.height, &tile.pixels);
                block.samples = until;
                block.extra = &tile.extra;
                feed.put(&block);
                if let Some(b) = &bar {
                    b.inc(1);
                }
                if let (Some(saver), true) = (&mut saver, last) {
                    saved.push(SavedTile {
                        x: tile.x,
                        y: tile.y,
                        width: tile.width,
                        height: tile.height,
                        pixels: tile.pixels,
                    });
                    if last_save.elapsed() >= saver.spec().every && save_failure.is_none() {
                        save_failure = saver.save(&saved).err();
                        last_save = Instant::now();
                    }
                }
            });
        });
    }
    let render_time = feed.start.elapsed();
    feed.report.elapsed = render_time;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    if let Some(e) = save_failure {
        feed.sink.abort_frame(&Abort::Failed(e.to_string()), &feed.report);
        return Err(e);
    }
    let finished = loaded + if s.progressive { 0 } else { received };
    if let Some(reason) = feed.stopped.take() {
        if s.write_partial && !matches!(reason, Abort::Failed(_)) {
            // The sinks get the frame of the finished tiles (the others black) as if it
            // were whole, so the file output stores it.
            feed.sink.finish_frame(&Frame::new(&feed.frame, &feed.report)).map_err(sink_err)?;
        } else {
            feed.sink.abort_frame(&reason, &feed.report);
        }
        let kept = match &mut saver {
            Some(saver) => {
                saver.save(&saved)?;
                format!(
                    "{finished} of {total_tiles} tiles saved in {} (continue with --resume)",
                    saver.spec().path.display()
                )
            }
            _ => "(--checkpoint FILE keeps finished tiles)".to_owned(),
        };
        return Err(match reason {
            Abort::Failed(e) => Error::Runtime(e),
            Abort::Stopped(why) => Error::Interrupted(format!("stopped ({why}); {kept}")),
            _ if s.checkpoint.is_some() => Error::Interrupted(format!("interrupted; {kept}")),
            _ => Error::Interrupted(format!("interrupted {kept}")),
        });
    }
    let t1 = Instant::now();
    feed.sink.finish_frame(&Frame::new(&feed.frame, &feed.report)).map_err(sink_err)?;
    if let Some(spec) = &s.checkpoint {
        // The image is stored: the checkpoint has done its work.
        let _ = std::fs::remove_file(&spec.path);
    }
    let pixels = u64::from(region.width()) * u64::from(region.height());
    Ok(Report {
        counts,
        build,
        prepare: Duration::ZERO,
        render: render_time,
        finish: t1.elapsed(),
        threads,
        pixels,
        plan: tracer.plan,
        adaptive: s.adaptive,
        cone: s.cone,
    })
}

/// The calling thread's side of the render: the sink, the frame it assembles, how far
/// the render got, and whether (and why) it stopped.
struct Feed<'s> {
    sink: &'s mut dyn PixelSink,
    frame: ImageSink,
    report: RenderReport,
    /// Read by the workers before each tile.
    stop: &'s AtomicBool,
    stopped: Option<Abort>,
    last_tick: Instant,
    start: Instant,
}

impl Feed<'_> {
    /// Hands `block` to the sink and the frame, unless the render is stopping.
    fn put(&mut self, block: &Block<'_>) {
        if self.stopped.is_some() {
            return;
        }
        let _ = self.frame.put_block(block);
        self.report.blocks += 1;
        let answer = self.sink.put_block(block);
        self.answer(answer);
    }

    /// Stops the render when the sink asked or failed.
    fn answer(&mut self, answer: Result<Flow, SinkError>) {
        let reason = match answer {
            Ok(Flow::Continue) => return,
            Ok(Flow::Stop(why)) => Abort::Stopped(why),
            Err(e) => Abort::Failed(e.to_string()),
        };
        self.halt(reason);
    }

    fn halt(&mut self, reason: Abort) {
        if self.stopped.is_none() {
            self.stopped = Some(reason);
            self.stop.store(true, Ordering::Relaxed);
        }
    }

    /// Takes the tiles as they arrive, without ever blocking in `recv`: a worker that
    /// sends to a receiver asleep in `recv` must wake it with a system call (a futex
    /// wake), once per tile — ~6 % of a one-thread render of `pcrt` in the profile, and a
    /// context switch away from a worker each time. Looking every [`POLL`] costs the
    /// calling thread nothing noticeable and leaves a worker's send as cheap as a push.
    /// The same polling ticks the sink and notices an interrupt.
    fn arrivals(&mut self, rx: &mpsc::Receiver<Tile>, mut each: impl FnMut(&mut Self, Tile)) {
        loop {
            match rx.try_recv() {
                Ok(tile) => each(self, tile),
                Err(mpsc::TryRecvError::Empty) => std::thread::sleep(POLL),
                Err(mpsc::TryRecvError::Disconnected) => return,
            }
            if checkpoint::interrupted() {
                self.halt(Abort::Interrupted);
            }
            if self.stopped.is_none() && self.last_tick.elapsed() >= TICK {
                self.last_tick = Instant::now();
                self.report.elapsed = self.start.elapsed();
                let answer = self.sink.tick(&self.report);
                self.answer(answer);
            }
        }
    }
}

/// Puts the tiles in a fixed pseudo-random order (Fisher–Yates with a xorshift
/// generator of constant seed). Tiles cost very different times (sky tiles next to
/// nothing, a mesh's tiles much more), so in reading order the progress bar's rate —
/// and its ETA — would follow the image's rows: 2–3× low while the sky is traced. In a
/// shuffled order every stretch of tiles is a sample of the whole image, and the
/// rate so far predicts the rest. The pixels do not depend on the order.
fn shuffle<T>(tiles: &mut [T]) {
    let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
    for i in (1..tiles.len()).rev() {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        tiles.swap(i, (x % (i as u64 + 1)) as usize);
    }
}

/// A finished tile.
struct Tile {
    x: u32,
    y: u32,
    width: u32,
    height: u32,
    pixels: Vec<Linear>,
    /// The values of the render's image layers ([`Settings::aov`]), pixel after pixel.
    extra: Vec<f32>,
    counts: RayCounts,
}

/// The tile `(x, y, width, height)`, its pixels' samples taken up to `until`; a
/// progressive render passes the pixels' `state` from the last pass.
fn render_tile(
    tracer: &Tracer<'_>,
    s: &Settings,
    tile: (u32, u32, u32, u32),
    until: u32,
    state: Option<&mut Vec<PixelSamples>>,
) -> Tile {
    let (x, y, width, height) = tile;
    let mut counts = RayCounts::default();
    let mut pixels = Vec::with_capacity((width * height) as usize);
    // One shadow cache for the tile: neighbouring pixels meet the same blockers.
    let mut cache = ShadowCache::default();
    let frame = rta1::trace::Frame { width: s.width, height: s.height, spp: s.spp, seed: s.seed };
    let mut extra = Vec::new();
    match (state, s.adaptive) {
        (None, None) if !s.aov.is_empty() => {
            // Each pixel traced with a record of its camera rays' terms: the same colour.
            let mut record = rta1::trace::record::Record::camera_only();
            // One clock read per pixel: a pixel ends when the next begins.
            let mut last = Instant::now();
            for j in y..y + height {
                for i in x..x + width {
                    let before = counts.total();
                    let c =
                        tracer.pixel_recorded(i, j, frame, &mut counts, &mut cache, &mut record);
                    let now = Instant::now();
                    let seconds = (now - last).as_secs_f64();
                    last = now;
                    pixels.push(c.to_array().map(to_f32));
                    let data = crate::aov::PixelData {
                        record: &record,
                        rays: counts.total() - before,
                        seconds,
                    };
                    crate::aov::push(&s.aov, &data, &mut extra);
                }
            }
        }
        (None, _) if s.cone.is_some() => {
            let cone = s.cone.unwrap_or_default();
            let block = tracer.cone_block(&cone, frame, tile, &mut counts, &mut cache);
            pixels.extend(block.iter().map(|c| c.to_array().map(to_f32)));
        }
        (None, Some(aa)) => {
            let block = tracer.adaptive_block(&aa, frame, tile, &mut counts, &mut cache);
            pixels.extend(block.iter().map(|c| c.to_array().map(to_f32)));
        }
        (None, None) => {
            for j in y..y + height {
                for i in x..x + width {
                    let c = tracer.pixel_with(i, j, frame, &mut counts, &mut cache);
                    pixels.push(c.to_array().map(to_f32));
                }
            }
        }
        (Some(state), _) => {
            if state.is_empty() {
                *state = (y..y + height)
                    .flat_map(|j| (x..x + width).map(move |i| (i, j)))
                    .map(|(i, j)| PixelSamples::new(tracer, i, j, frame))
                    .collect();
            }
            for p in state.iter_mut() {
                tracer.pixel_samples(p, until, &mut counts, &mut cache);
                pixels.push(p.mean().to_array().map(to_f32));
            }
        }
    }
    Tile { x, y, width, height, pixels, extra, counts }
}

/// How long the calling thread sleeps when no tile is waiting.
const POLL: Duration = Duration::from_millis(1);

/// A linear `f64` value as the `f32` a pixel holds. Values beyond `f32`'s range (a lamp
/// of intensity 1e99 is legal in a scene) saturate at `±f32::MAX` instead of becoming
/// infinite, and a NaN (which the tracer already replaces per sample) becomes 0, so no
/// pixel is ever NaN or infinite (found by the `load_render` fuzzer).
pub(crate) fn to_f32(v: f64) -> f32 {
    if v.is_nan() {
        0.0
    } else {
        v.clamp(-f64::from(f32::MAX), f64::from(f32::MAX)) as f32
    }
}

/// The bar's ETA: the time so far times the tiles left over the tiles done — the mean
/// rate of the whole render, which the shuffled tile order makes an estimate of the
/// rest (indicatif's own ETA follows the recent rate, which wanders with the tiles
/// that happen to finish together).
fn remaining(state: &indicatif::ProgressState, w: &mut dyn std::fmt::Write) {
    let _ = w.write_str(&eta_text(state.elapsed().as_secs_f64(), state.pos(), state.len()));
}

/// `hh:mm:ss` left when `done` of `len` tiles took `elapsed` seconds, or `--:--:--`
/// before the first tile. Rounded, not truncated: near the end a truncated ETA reads a
/// whole second low.
fn eta_text(elapsed: f64, done: u64, len: Option<u64>) -> String {
    let len = len.unwrap_or(0);
    if done == 0 || len == 0 {
        return "--:--:--".to_owned();
    }
    let s = (elapsed * (len - done.min(len)) as f64 / done as f64).round() as u64;
    format!("{:02}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}

fn progress_bar(show: bool, len: u64) -> Option<indicatif::ProgressBar> {
    if !show {
        return None;
    }
    let bar = indicatif::ProgressBar::new(len);
    let style = indicatif::ProgressStyle::with_template(
        "{spinner} [{elapsed_precise}] {wide_bar} {percent:>3}% ETA {remaining}",
    )
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
    .with_key("remaining", remaining);
    bar.set_style(style);
    Some(bar)
}

/// The `--stats` report: rays by kind (in all and per pixel), what the scene needed,
/// the time of each phase (parse the scene, build the tracer and threads, render,
/// write the image) and the tracing speed. Together they show what each feature costs:
/// a scene's shadow, mirror and glass rays are counted apart, and the machinery its
/// plan says it does not need is never run.
pub fn stats_text(r: &Report, parse: Duration) -> String {
    let c = &r.counts;
    let secs = r.render.as_secs_f64();
    let mut out = String::new();
    let _ = writeln!(
        out,
        "rays      camera {}  shadow {}  reflection {}  refraction {}  total {}",
        c.camera,
        c.shadow,
        c.reflection,
        c.refraction,
        c.total()
    );
    let per = |n: u64| if r.pixels > 0 { n as f64 / r.pixels as f64 } else { 0.0 };
    let _ = writeln!(
        out,
        "per pixel camera {:.2}  shadow {:.2}  reflection {:.2}  refraction {:.2}  total {:.2}",
        per(c.camera),
        per(c.shadow),
        per(c.reflection),
        per(c.refraction),
        per(c.total())
    );
    if c.depth_limited > 0 || c.non_finite > 0 {
        let _ = writeln!(
            out,
            "limits    depth-limited rays {}  non-finite samples {}",
            c.depth_limited, c.non_finite
        );
    }
    if c.scattered > 0 {
        let _ = writeln!(out, "sampled   scattered (diffuse and glossy bounces) {}", c.scattered);
    }
    if let Some(aa) = &r.adaptive {
        let how = match aa.contrast {
            Some([r, g, b]) => format!("contrast {r},{g},{b}"),
            None => format!("threshold {}", aa.threshold),
        };
        let _ = writeln!(
            out,
            "antialias adaptive {how}  depth {}{}: {:.2} samples per pixel (at most {})",
            aa.depth,
            if aa.jitter { "  jitter" } else { "" },
            per(c.camera),
            aa.max_samples_per_pixel()
        );
    }
    if let Some(cone) = &r.cone {
        let _ = writeln!(
            out,
            "antialias cone  {} fragments{}: {} pixels by cone, {} by rays (fallback: a primitive other than spheres, the floor and cylinders, or interpenetrating ones, in the cone)",
            cone.fragments,
            if cone.shadows { "  shadow cones" } else { "" },
            c.cone_pixels,
            c.cone_fallback
        );
    }
    if c.adaptive_saved > 0 {
        let _ = writeln!(out, "adaptive  rays saved by adaptive depth {}", c.adaptive_saved);
    }
    let p = &r.plan;
    let yn = |b: bool| if b { "yes" } else { "skipped" };
    let _ = writeln!(
        out,
        "plan      reflection {}  refraction {}  highlights {}  visible lamps {}",
        yn(p.reflection),
        yn(p.refraction),
        yn(p.highlights),
        yn(p.visible_lamps)
    );
    let _ = writeln!(
        out,
        "time      parse {:.3} s  {}build {:.3} s  render {:.3} s  write {:.3} s  ({} threads)",
        parse.as_secs_f64(),
        if r.prepare.as_secs_f64() >= 5e-4 {
            format!("prepare {:.3} s  ", r.prepare.as_secs_f64())
        } else {
            String::new()
        },
        r.build.as_secs_f64(),
        secs,
        r.finish.as_secs_f64(),
        r.threads
    );
    let rate = if secs > 0.0 { c.total() as f64 / secs / 1e6 } else { 0.0 };
    let _ = writeln!(
        out,
        "speed     {rate:.2} Mrays/s  ({:.2} Mrays/s per thread, {:.0} ns per ray per thread)",
        rate / r.threads.max(1) as f64,
        if rate > 0.0 { 1e3 * r.threads.max(1) as f64 / rate } else { 0.0 }
    );
    out
}

#[cfg(test)]
mod tests {
    use super::eta_text;

    #[test]
    fn the_eta_is_the_mean_rate_so_far_rounded_to_the_second() {
        assert_eq!(eta_text(3.0, 0, Some(10)), "--:--:--");
        // 95 of 100 tiles in 36 s: 1.89 s left, shown as 2 s (truncation showed 1 s).
        assert_eq!(eta_text(36.0, 95, Some(100)), "00:00:02");
        assert_eq!(eta_text(3600.0, 1, Some(3)), "02:00:00");
        assert_eq!(eta_text(5.0, 7, Some(7)), "00:00:00");
    }
}
