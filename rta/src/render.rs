//! The main loop (thesis §4.3): every pixel's ray traced, every finished block handed
//! to the display.
//!
//! The image is cut into 16 × 16 tiles that worker threads render in any order. Each
//! pixel draws its samples from a generator seeded by the render seed and the pixel's
//! index, and ray counts are sums, so the image and the statistics are the same bits
//! whatever the number of threads. Workers send finished tiles to the calling thread,
//! which alone talks to the [`PixelSink`]; a display therefore needs no locking.

use crate::checkpoint::{self, SavedTile};
use crate::Error;
use rta1::illum::IlluminationModel;
use rta1::scene::Scene;
use rta1::trace::atmosphere::Atmosphere;
use rta1::trace::{RayCounts, ShadowCache, Tracer};
use rta2::{Block, FrameInfo, Linear, PixelSink};
use std::fmt::Write as _;
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Side of a square tile, in pixels.
pub const TILE: u32 = 16;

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
    /// Save finished tiles to a checkpoint (and resume from it); see [`crate::checkpoint`].
    pub checkpoint: Option<checkpoint::Spec>,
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
            checkpoint: None,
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
}

/// Renders `scene` with `model` into `sink`.
pub fn render(
    scene: &Scene,
    model: &dyn IlluminationModel,
    s: &Settings,
    sink: &mut dyn PixelSink,
) -> Result<Report, Error> {
    let t0 = Instant::now();
    let mut tracer = Tracer::new(scene, model, s.max_depth);
    tracer.atmosphere = s.atmosphere;
    let built = t0.elapsed();
    let mut report = render_with(&tracer, s, sink)?;
    report.build += built;
    Ok(report)
}

/// Renders with a tracer prepared by the caller (say, with per-object models in
/// [`Tracer::object_models`]); `s.max_depth` and `s.atmosphere` are the tracer's own.
pub fn render_with(
    tracer: &Tracer<'_>,
    s: &Settings,
    sink: &mut dyn PixelSink,
) -> Result<Report, Error> {
    let t0 = Instant::now();
    let mut builder = rayon::ThreadPoolBuilder::new().stack_size(WORKER_STACK);
    if let Some(n) = s.threads {
        builder = builder.num_threads(n);
    }
    let pool =
        builder.build().map_err(|e| Error::Runtime(format!("cannot start worker threads: {e}")))?;
    let threads = pool.current_num_threads();
    let mut tiles: Vec<(u32, u32)> = (0..s.height.div_ceil(TILE))
        .flat_map(|ty| (0..s.width.div_ceil(TILE)).map(move |tx| (tx * TILE, ty * TILE)))
        .collect();
    let total_tiles = tiles.len();
    let sink_err = |e: rta2::SinkError| Error::Runtime(e.to_string());
    sink.begin_frame(&FrameInfo { width: s.width, height: s.height }).map_err(sink_err)?;
    let bar = progress_bar(s.progress, tiles.len() as u64);
    let build = t0.elapsed();

    // Nothing lost: tiles saved by an earlier, interrupted run go straight to the sink.
    let mut saved: Vec<SavedTile> = Vec::new();
    if let Some(spec) = s.checkpoint.as_ref().filter(|c| c.resume) {
        saved = checkpoint::load(spec, s.width, s.height)?;
        for t in &saved {
            let block =
                Block { x: t.x, y: t.y, width: t.width, height: t.height, pixels: &t.pixels };
            sink.put_block(&block).map_err(sink_err)?;
        }
        let done: std::collections::HashSet<(u32, u32)> =
            saved.iter().map(|t| (t.x, t.y)).collect();
        tiles.retain(|t| !done.contains(t));
        if let Some(b) = &bar {
            b.inc(saved.len() as u64);
        }
    }
    let loaded = saved.len();
    let mut received = 0usize;
    let mut last_save = Instant::now();
    let mut save_failure = None;

    let start = Instant::now();
    let (tx, rx) = mpsc::channel::<Tile>();
    let mut counts = RayCounts::default();
    let mut failure = None;
    std::thread::scope(|scope| {
        let tiles = &tiles;
        let tracer = &tracer;
        scope.spawn(move || {
            pool.install(|| {
                use rayon::prelude::*;
                tiles.par_iter().for_each_with(tx, |tx, &(x, y)| {
                    if checkpoint::interrupted() {
                        return;
                    }
                    let _ = tx.send(render_tile(tracer, s, x, y));
                });
            });
        });
        for tile in arrivals(&rx) {
            received += 1;
            counts += tile.counts;
            if failure.is_none() {
                let block = Block {
                    x: tile.x,
                    y: tile.y,
                    width: tile.width,
                    height: tile.height,
                    pixels: &tile.pixels,
                };
                failure = sink.put_block(&block).err();
            }
            if let Some(b) = &bar {
                b.inc(1);
            }
            if let Some(spec) = &s.checkpoint {
                saved.push(SavedTile {
                    x: tile.x,
                    y: tile.y,
                    width: tile.width,
                    height: tile.height,
                    pixels: tile.pixels,
                });
                if last_save.elapsed() >= spec.every && save_failure.is_none() {
                    save_failure = checkpoint::save(spec, s.width, s.height, &saved).err();
                    last_save = Instant::now();
                }
            }
        }
    });
    let render_time = start.elapsed();
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    if let Some(e) = failure {
        return Err(sink_err(e));
    }
    if let Some(e) = save_failure {
        return Err(e);
    }
    let finished = loaded + received;
    if checkpoint::interrupted() && finished < total_tiles {
        return Err(match &s.checkpoint {
            Some(spec) => {
                checkpoint::save(spec, s.width, s.height, &saved)?;
                Error::Interrupted(format!(
                    "interrupted; {finished} of {total_tiles} tiles saved in {} (continue with --resume)",
                    spec.path.display()
                ))
            }
            None => Error::Interrupted(
                "interrupted (--checkpoint FILE keeps finished tiles)".to_owned(),
            ),
        });
    }
    let t1 = Instant::now();
    sink.finish_frame().map_err(sink_err)?;
    if let Some(spec) = &s.checkpoint {
        // The image is stored: the checkpoint has done its work.
        let _ = std::fs::remove_file(&spec.path);
    }
    let pixels = u64::from(s.width) * u64::from(s.height);
    Ok(Report {
        counts,
        build,
        render: render_time,
        finish: t1.elapsed(),
        threads,
        pixels,
        plan: tracer.plan,
    })
}

/// A finished tile.
struct Tile {
    x: u32,
    y: u32,
    width: u32,
    height: u32,
    pixels: Vec<Linear>,
    counts: RayCounts,
}

fn render_tile(tracer: &Tracer<'_>, s: &Settings, x: u32, y: u32) -> Tile {
    let width = TILE.min(s.width - x);
    let height = TILE.min(s.height - y);
    let mut counts = RayCounts::default();
    let mut pixels = Vec::with_capacity((width * height) as usize);
    // One shadow cache for the tile: neighbouring pixels meet the same blockers.
    let mut cache = ShadowCache::default();
    for j in y..y + height {
        for i in x..x + width {
            let c =
                tracer.pixel_with(i, j, s.width, s.height, s.spp, s.seed, &mut counts, &mut cache);
            pixels.push([to_f32(c.x), to_f32(c.y), to_f32(c.z)]);
        }
    }
    Tile { x, y, width, height, pixels, counts }
}

/// How long the calling thread sleeps when no tile is waiting.
const POLL: Duration = Duration::from_millis(1);

/// The tiles as they arrive, without ever blocking in `recv`: a worker that sends to a
/// receiver asleep in `recv` must wake it with a system call (a futex wake), once per
/// tile — ~6 % of a one-thread render of `pcrt` in the profile, and a context switch
/// away from a worker each time. Looking every [`POLL`] costs the calling thread
/// nothing noticeable and leaves a worker's send as cheap as a push.
fn arrivals(rx: &mpsc::Receiver<Tile>) -> impl Iterator<Item = Tile> + '_ {
    std::iter::from_fn(move || loop {
        match rx.try_recv() {
            Ok(tile) => return Some(tile),
            Err(mpsc::TryRecvError::Empty) => std::thread::sleep(POLL),
            Err(mpsc::TryRecvError::Disconnected) => return None,
        }
    })
}

/// A linear `f64` value as the `f32` a pixel holds. Values beyond `f32`'s range (a lamp
/// of intensity 1e99 is legal in a scene) saturate at `±f32::MAX` instead of becoming
/// infinite, and a NaN (which the tracer already replaces per sample) becomes 0, so no
/// pixel is ever NaN or infinite (found by the `load_render` fuzzer).
fn to_f32(v: f64) -> f32 {
    if v.is_nan() {
        0.0
    } else {
        v.clamp(-f64::from(f32::MAX), f64::from(f32::MAX)) as f32
    }
}

fn progress_bar(show: bool, len: u64) -> Option<indicatif::ProgressBar> {
    if !show {
        return None;
    }
    let bar = indicatif::ProgressBar::new(len);
    let style = indicatif::ProgressStyle::with_template(
        "{spinner} [{elapsed_precise}] {wide_bar} {percent:>3}% ETA {eta}",
    )
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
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
        "time      parse {:.3} s  build {:.3} s  render {:.3} s  write {:.3} s  ({} threads)",
        parse.as_secs_f64(),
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
