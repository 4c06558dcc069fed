//! # RTA — the main program
//!
//! The thesis's module RTA "is the main program; it coordinates the others and builds the
//! scene database from a text file" (thesis §4.3). Its main loop, beside the thesis's
//! pseudo-code:
//!
//! ```text
//! build the scene database                         scene::load
//! for j in rows, for i in columns:                 render::render (tiles, in parallel)
//!     make the ray through the centre of (i, j)        rta1::trace::Tracer::pixel
//!     trace it; get the pixel's colour
//!     light that pixel on the display                  rta2::PixelSink::put_block
//! store the image with its palette                 rta2::PixelSink::finish_frame
//! ```
//!
//! - [`cli`] — the command line.
//! - [`scene`] — the scene database and its loaders.
//! - [`render`] — the main loop.
//! - [`checkpoint`] — finished tiles saved on interrupt, and `--resume`.
//! - [`fuzzing`] — byte-level entry points that never panic, for `fuzz/`.
//! - [`display`] — the display the flags ask for (`--display`, `--screen`, …), an
//!   [`rta2::PixelSink`]: the only thing the main loop talks to.
//! - [`export`] — twins of a scene for other renderers.
//! - [`shell`] — shell completions and manual pages, generated from [`cli`].
//! - [`material_keys`] — which model reads which material key; warnings for the rest.
//! - [`book`] — the walkthrough, a teaching tour of all three modules in English and Spanish,
//!   and its exercises' solutions ([`book::solutions`], compiled always so tests can run them).

pub mod antialias;
pub mod aov;
pub mod book;
pub mod checkpoint;
pub mod cli;
pub mod compare;
pub mod convert;
pub mod denoise;
pub mod diff;
pub mod display;
pub mod error;
pub mod export;
pub mod fuzzing;
pub mod inspect;
pub mod material_keys;
pub mod model_cache;
pub mod output;
pub mod preflight;
pub mod render;
pub mod report;
pub mod scene;
pub mod shell;
pub mod split;
pub mod walkthrough;

pub use error::Error;

use clap::Parser;
use cli::{Cli, Command, EncodingArg, RenderArgs, ShadingArg};
use rta1::scene::material::Surface;
use rta1::scene::Scene;
use rta2::image::Encoding;
use std::ffi::OsString;
use std::fmt::Write as _;
use std::io::IsTerminal;
use std::process::ExitCode;
use std::time::Instant;

/// Runs the program with `args` (the first is the program name) and returns its exit
/// code: 0 on success, 2 for bad input or flags, 1 when output could not be written.
pub fn main_with_args<I, T>(args: I) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(e.exit_code().clamp(0, 255) as u8);
        }
    };
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("rta: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

/// Carries out a parsed command line.
pub fn run(cli: &Cli) -> Result<(), Error> {
    run_with_stdout(cli, &mut std::io::stdout())
}

/// [`run`], with what `rta render --display terminal` draws going to `stdout`.
pub fn run_with_stdout(cli: &Cli, stdout: &mut dyn std::io::Write) -> Result<(), Error> {
    match &cli.command {
        Command::Render(args) => render_command(args, stdout),
        Command::Inspect(args) => inspect::run(args, stdout),
        Command::Check { scene, limits, json } => {
            let s = scene::load_arg(Some(scene), &limits.options())?;
            warn(&s.inputs);
            if *json {
                print!("{}", report::check_json(&scene.display().to_string(), &s.scene));
            } else {
                print!("{}", summary(&scene.display().to_string(), &s.scene));
            }
            Ok(())
        }
        Command::Convert { scene, output, lossy } => convert::run(Some(scene), output, *lossy),
        Command::Compare(args) => compare::run(args),
        Command::Diff(args) => diff::run(args, stdout),
        Command::Export(args) => export::run(args),
        Command::Stitch(args) => split::stitch::run(args),
        Command::Models { params } => {
            if *params {
                print!("{}", material_keys::table());
            } else {
                print!("{}", models_text());
            }
            Ok(())
        }
        Command::Displays => {
            print!("{}", rta2::registry::list_text());
            Ok(())
        }
        Command::Completions { shell: sh } => shell::completions(*sh, stdout),
        Command::Man { output } => shell::man(output.as_deref(), stdout),
    }
}

fn render_command(args: &RenderArgs, stdout: &mut dyn std::io::Write) -> Result<(), Error> {
    if args.json && !args.stats {
        return Err(Error::Input(
            "--json prints the statistics of --stats as JSON: give --stats too".to_owned(),
        ));
    }
    let format = preflight::before_scene(args)?;
    let t0 = Instant::now();
    let mut loaded = scene::load_arg(args.scene.as_deref(), &args.limits.options())?;
    let parse_time = t0.elapsed();
    warn(&loaded.inputs);
    preflight::after_scene(args, &loaded.inputs)?;
    material_warnings(args, &loaded)?;
    let Some(anim) = &loaded.animation else {
        if args.frame.is_some() || args.frames.is_some() {
            return Err(Error::Input(format!(
                "{}: --frame and --frames need a scene with an [animation] (scenes/README.md)",
                args.scene
                    .as_deref()
                    .map_or(scene::DEFAULT_SCENE_NAME.to_owned(), |p| p.display().to_string())
            )));
        }
        let scene = std::mem::take(&mut loaded.scene);
        return render_scene(args, Frame { loaded: &loaded, scene, format, parse_time }, stdout);
    };
    // An animated scene renders one frame per `--frames` entry, else `--frame` (or 0).
    let frames = match &args.frames {
        Some(text) => scene::animation::parse_frames(text, anim.frames)?,
        None => {
            let f = args.frame.unwrap_or(0);
            if f >= anim.frames {
                return Err(Error::Input(format!(
                    "--frame {f}: the animation has frames 0..{}",
                    anim.frames
                )));
            }
            f..f + 1
        }
    };
    for f in frames {
        let output = if args.frames.is_some() || args.output.to_string_lossy().contains('%') {
            scene::animation::frame_path(&args.output, f)
        } else {
            args.output.clone()
        };
        let one = RenderArgs { frame: Some(f), frames: None, output, ..args.clone() };
        let scene = anim.apply(&loaded.scene, f);
        render_scene(&one, Frame { loaded: &loaded, scene, format, parse_time }, stdout)?;
    }
    Ok(())
}

/// Material keys an object's model ignores: warned about (or, with `--strict`, refused)
/// once, whatever the frames (keyframes move objects, never change their materials).
pub(crate) fn material_warnings(args: &RenderArgs, loaded: &scene::Loaded) -> Result<(), Error> {
    let model_name = model_name(args, &loaded.settings);
    let by_type = surface_models(&args.surface_model)?;
    let per_object = material_keys::per_object(&loaded.scene, &by_type, &loaded.object_models);
    let unused = material_keys::unused(&loaded.material_keys, &per_object, &model_name);
    match unused.first() {
        Some(first) if args.strict => Err(Error::Input(first.clone())),
        _ => {
            unused.iter().for_each(|w| eprintln!("rta: warning: {w}"));
            Ok(())
        }
    }
}

/// The tracer of a frame's plan: its model, and each object's own where it has one.
pub(crate) fn frame_tracer<'a>(
    plan: &'a FramePlan<'_>,
    scene: &'a Scene,
) -> Result<rta1::trace::Tracer<'a>, Error> {
    let mut tracer = render::tracer(scene, plan.model.as_ref(), &plan.settings);
    if plan.per_object.iter().any(Option::is_some) {
        // `--model-option`s are the main model's: an object's own model takes its
        // defaults, and a scene it refuses is an error, not a silent fallback.
        tracer.object_models = plan
            .per_object
            .iter()
            .map(|name| name.map(|n| prepared_model(n, &[], scene)).transpose())
            .collect::<Result<_, _>>()?;
    }
    Ok(tracer)
}

/// The model the render uses where no object names its own: `--model`, else the scene
/// file's, else the thesis's.
fn model_name(args: &RenderArgs, file: &scene::RenderSettings) -> String {
    args.model.clone().or_else(|| file.model.clone()).unwrap_or_else(|| "thesis".to_owned())
}

/// One frame to render: the scene as loaded (its files, settings, per-object models),
/// the frame's scene (keyframes applied), the output format and the parse time.
struct Frame<'a> {
    loaded: &'a scene::Loaded,
    scene: Scene,
    format: rta2::store::Format,
    parse_time: std::time::Duration,
}

/// Renders one frame as `args` and the file's `[render]` settings say, in three steps:
/// the flags and the file resolved into a plan ([`plan_frame`]), the tracer and the part
/// or checkpoint prepared from it, and the render into the chosen sink.
fn render_scene(
    args: &RenderArgs,
    frame: Frame<'_>,
    stdout: &mut dyn std::io::Write,
) -> Result<(), Error> {
    let Frame { loaded, scene, format, parse_time } = frame;
    let plan = plan_frame(args, loaded, &scene)?;
    checkpoint::catch_interrupts();
    let t_build = Instant::now();
    let tracer = frame_tracer(&plan, &scene)?;
    let hash = loaded.inputs.hash;
    // A part's pixels are scaled by the exposure before it stores them: parts of other
    // exposures are parts of another image.
    let part_key = checkpoint::key(hash, &format!("{}|exposure {}", plan.content, args.exposure));
    let part = split::requested(args, &tracer, &plan.settings, part_key)?;
    let region = part.as_ref().map(|p| p.0);
    let checkpoint = args.checkpoint.as_ref().map(|path| checkpoint::Spec {
        path: path.clone(),
        resume: args.resume,
        every: std::time::Duration::from_secs_f64(args.checkpoint_every),
        key: checkpoint::key(hash, &format!("{}|{region:?}", plan.content)),
    });
    let settings = render::Settings { checkpoint, region, ..plan.settings.clone() };
    let built = t_build.elapsed();
    if args.verbose {
        let about = (plan.model_name.as_str(), plan.model.parameters());
        print_plan(args, &settings, &tracer.plan, about, parse_time);
    }
    if let Some((region, meta)) = part {
        let mut sink = split::part::PartSink::new(&args.output, region, meta);
        let mut exposed = rta2::exposure::Exposure::new(&mut sink, args.exposure);
        let mut report = render::render_with(&tracer, &settings, &mut exposed)?;
        report.build += built;
        report.prepare = plan.prepare;
        stored_then_interrupted(args)?;
        print_stats(args, &report, parse_time, "");
        return Ok(());
    }
    let options = store_options(args, &scene, &settings, format);
    let on_click = inspect::click_printer(&tracer, &settings);
    let mut sink = display::build(args, format, plan.encoding, options, stdout, Some(on_click))?;
    let mut report = if args.denoise {
        let keep = aov::channels(&plan.asked_layers);
        let mut denoised = denoise::Denoise::new(&mut sink, keep);
        let mut exposed = rta2::exposure::Exposure::new(&mut denoised, args.exposure);
        render::render_with(&tracer, &settings, &mut exposed)?
    } else {
        let mut exposed = rta2::exposure::Exposure::new(&mut sink, args.exposure);
        render::render_with(&tracer, &settings, &mut exposed)?
    };
    // The build phase includes the tracer's own preparation (plan, light buffers).
    report.build += built;
    report.prepare = plan.prepare;
    stored_then_interrupted(args)?;
    print_stats(args, &report, parse_time, &sink.stats_text());
    Ok(())
}

/// A frame's render, resolved from the flags and the scene file before any work.
pub(crate) struct FramePlan<'a> {
    /// The render's settings (without its part and checkpoint, which need the tracer).
    pub(crate) settings: render::Settings,
    pub(crate) model_name: String,
    model: Box<dyn rta1::illum::IlluminationModel>,
    /// The time the model took to prepare (radiosity's solve).
    prepare: std::time::Duration,
    /// Each object's own model, if it has one.
    per_object: Vec<Option<&'a str>>,
    encoding: Encoding,
    /// Everything that decides the pixels besides the scene's files (their content
    /// hash), for the keys of parts and checkpoints.
    content: String,
    /// The image layers `--aov` asked for (without `--denoise`'s guides).
    asked_layers: Vec<aov::Aov>,
}

/// The model called `name` with its `options` (`NAME=VALUE`), prepared for `scene`
/// (radiosity solves its system here; the other models have nothing to do).
pub fn prepared_model(
    name: &str,
    options: &[String],
    scene: &Scene,
) -> Result<Box<dyn rta1::illum::IlluminationModel>, Error> {
    let mut model = configured_model(name, options)?;
    model.prepare(scene).map_err(Error::Input)?;
    Ok(model)
}

/// The model called `name` with its `options` set, not yet prepared.
pub(crate) fn configured_model(
    name: &str,
    options: &[String],
) -> Result<Box<dyn rta1::illum::IlluminationModel>, Error> {
    let mut model = rta1::illum::create(name).map_err(|e| Error::Input(e.to_string()))?;
    for o in options {
        let Some((key, value)) = o.split_once('=') else {
            return Err(Error::Input(format!(
                "--model-option: expected NAME=VALUE, found \"{o}\""
            )));
        };
        model
            .set_option(key, value)
            .map_err(|e| Error::Input(format!("--model-option {o}: model {name} {e}")))?;
    }
    Ok(model)
}

/// `--model-option`s with the named flags that stand for options (`--patch-size`).
fn model_options(args: &RenderArgs) -> Vec<String> {
    let mut out = args.model_option.clone();
    if let Some(s) = args.patch_size {
        out.push(format!("patch-size={s}"));
    }
    out
}

/// Resolves `args` over the scene file's `[render]` settings (flags override the file,
/// which overrides the defaults).
pub(crate) fn plan_frame<'a>(
    args: &'a RenderArgs,
    loaded: &'a scene::Loaded,
    scene: &Scene,
) -> Result<FramePlan<'a>, Error> {
    let file = &loaded.settings;
    let file_models = &loaded.object_models;
    let shading = args.shading.map(|s| match s {
        ShadingArg::Flat => rta1::primitives::mesh::Shading::Flat,
        ShadingArg::Gouraud => rta1::primitives::mesh::Shading::Gouraud,
        ShadingArg::Phong => rta1::primitives::mesh::Shading::Phong,
    });
    let model_name = model_name(args, file);
    let t_prepare = Instant::now();
    let options = model_options(args);
    let model = match &args.radiosity_cache {
        None => prepared_model(&model_name, &options, scene)?,
        Some(path) => {
            let key = checkpoint::key(loaded.inputs.hash, &format!("{model_name}|{options:?}"));
            model_cache::prepared(&model_name, &options, scene, path, key)?
        }
    };
    let prepare = t_prepare.elapsed();
    let atmosphere =
        rta1::trace::atmosphere::Atmosphere::parse(&args.atmosphere).map_err(Error::Input)?;
    let by_type = surface_models(&args.surface_model)?;
    // Per-object models: `--surface-model` (a flag) first, then the scene file's `model` keys.
    let per_object = material_keys::per_object(scene, &by_type, file_models);
    let encoding = match args.encoding {
        EncodingArg::Srgb => Encoding::Srgb,
        EncodingArg::Direct => Encoding::Direct,
    };
    let (width, height) = args.size();
    let width = if args.width.is_none() { file.width.unwrap_or(width) } else { width };
    let height = if args.height.is_none() { file.height.unwrap_or(height) } else { height };
    preflight::check_pixels(width, height, args.limits.max_pixels)?;
    let spp = args.spp.or(file.spp).unwrap_or(1);
    let asked_layers = match &args.aov {
        Some(list) => aov::parse(list)?,
        None => Vec::new(),
    };
    let mut settings = render::Settings {
        width,
        height,
        spp,
        max_depth: args.max_depth.or(file.max_depth).unwrap_or(model.default_max_depth()),
        threads: args.threads.map(|t| t as usize),
        seed: args.seed,
        progress: !args.quiet && std::io::stderr().is_terminal(),
        atmosphere,
        shading: shading.or(file.shading).unwrap_or_default(),
        checkpoint: None,
        write_partial: args.write_partial,
        progressive: args.progressive,
        scene: args
            .scene
            .as_ref()
            .map_or("the default scene".to_owned(), |p| p.display().to_string()),
        model: model_name.clone(),
        region: None,
        adaptive: args.aa.resolve(spp)?,
        aov: asked_layers.clone(),
        cone: args.aa.cone()?,
    };
    if args.denoise {
        // OIDN's guides, computed beside the colour; the file keeps only what --aov named.
        for g in denoise::GUIDES {
            if !settings.aov.contains(&g) {
                settings.aov.push(g);
            }
        }
    }
    // Models, size, samples, depth, seed, the frame, and the flags that change the scene.
    let content = format!(
        "{:?}|{:?}|{}{:?}|{:?}|{:?}|{:?}|{}x{}|{}|{}|{}|{:?}{}",
        args.shading,
        file,
        model_name,
        options,
        args.surface_model,
        file_models,
        settings.atmosphere,
        settings.width,
        settings.height,
        settings.spp,
        settings.max_depth,
        settings.seed,
        args.frame,
        // Only adaptive and cone renders add their settings: other keys stay as they were.
        settings.adaptive.map(|a| format!("|{a:?}")).unwrap_or_default()
            + &settings.cone.map(|c| format!("|{c:?}")).unwrap_or_default()
    );
    Ok(FramePlan {
        settings,
        model_name,
        model,
        prepare,
        per_object,
        encoding,
        content,
        asked_layers,
    })
}

/// `-v`: what the render will do, and what of the tracer's machinery the scene needs.
fn print_plan(
    args: &RenderArgs,
    settings: &render::Settings,
    p: &rta1::scene::Plan,
    (model_name, parameters): (&str, String),
    parse_time: std::time::Duration,
) {
    let yn = |b: bool| if b { "yes" } else { "skipped" };
    eprintln!(
        "rta: rendering {}×{} at {}, depth {}, model {model_name}, seed {}, to {} (parsed in {:.3} s)\nrta: plan: reflection {}, refraction {}, highlights {}, visible lamps {}",
        settings.width,
        settings.height,
        match (settings.adaptive, settings.cone) {
            (Some(aa), _) => format!("adaptive supersampling (depth {})", aa.depth),
            (None, Some(c)) => format!("one cone per pixel ({} fragments, {} spp where rays)", c.fragments, settings.spp),
            (None, None) => format!("{} spp", settings.spp),
        },
        settings.max_depth,
        settings.seed,
        args.output.display(),
        parse_time.as_secs_f64(),
        yn(p.reflection),
        yn(p.refraction),
        yn(p.highlights),
        yn(p.visible_lamps)
    );
    if !parameters.is_empty() {
        eprintln!("rta: model {model_name}: {parameters}");
    }
}

/// The render settings an EXR of this render stores (`rta:settings`); a part of the frame
/// carries them for `rta stitch` to write.
pub(crate) fn exr_settings(
    args: &RenderArgs,
    settings: &render::Settings,
) -> Vec<(String, String)> {
    let name = args.scene.as_ref().map_or(scene::DEFAULT_SCENE_NAME.to_owned(), |p| {
        if p.as_os_str() == "-" {
            scene::STDIN_NAME.to_owned()
        } else {
            p.display().to_string()
        }
    });
    output::metadata(&[
        ("scene", name),
        ("model", settings.model.clone()),
        ("width", settings.width.to_string()),
        ("height", settings.height.to_string()),
        ("spp", settings.spp.to_string()),
        ("max_depth", settings.max_depth.to_string()),
        ("seed", settings.seed.to_string()),
        ("shading", rta1::primitives::mesh::Shading::NAMES[settings.shading as usize].to_owned()),
        ("atmosphere", args.atmosphere.clone()),
        ("surface_models", args.surface_model.join(" ")),
    ])
}

/// What the file stores beyond its pixels: 16 bits (`--bit-depth 16`), the alpha of
/// `--alpha`, and in an EXR the render settings.
fn store_options(
    args: &RenderArgs,
    scene: &Scene,
    settings: &render::Settings,
    format: rta2::store::Format,
) -> rta2::store::Options {
    let mut options = rta2::store::Options {
        sixteen_bit: args.bit_depth == 16,
        alpha: args
            .alpha
            .then(|| output::coverage(scene, settings.width, settings.height, settings.spp)),
        metadata: Vec::new(),
    };
    if format == rta2::store::Format::Exr {
        options.metadata = exr_settings(args, settings);
    }
    options
}

/// `--stats` (as text, with the display's own lines `display`, or `--json`), or with
/// `--verbose` the time of each phase.
fn print_stats(
    args: &RenderArgs,
    report: &render::Report,
    parse_time: std::time::Duration,
    display: &str,
) {
    if args.stats && args.json {
        eprint!("{}", report::stats_json(report, parse_time));
    } else if args.stats {
        eprint!("{}", render::stats_text(report, parse_time));
        eprint!("{display}");
    } else if args.verbose {
        let text = render::stats_text(report, parse_time);
        eprintln!("rta: {}", text.lines().find(|l| l.starts_with("time")).unwrap_or(""));
    }
}

/// An interrupt that came after the image was stored (a window waiting to be closed,
/// say): the image is whole, and the exit code still says how the program ended.
fn stored_then_interrupted(args: &RenderArgs) -> Result<(), Error> {
    if checkpoint::interrupted() {
        return Err(Error::Interrupted(format!(
            "interrupted; the image was stored in {}",
            args.output.display()
        )));
    }
    Ok(())
}

/// Prints the warnings of a scene load to stderr.
pub(crate) fn warn(inputs: &scene::Inputs) {
    for w in &inputs.warnings {
        eprintln!("rta: warning: {w}");
    }
}

/// The models `--surface-model TYPE=NAME` gives each `.rta` surface type (index = type).
fn surface_models(specs: &[String]) -> Result<[Option<&'static str>; 5], Error> {
    let mut by_type = [None; 5];
    for spec in specs {
        let bad = || {
            Error::Input(format!(
                "--surface-model \"{spec}\": expected TYPE=NAME with TYPE a .rta surface type 0–4 and NAME one of: {}",
                rta1::illum::names().join(", ")
            ))
        };
        let (t, name) = spec.split_once('=').ok_or_else(bad)?;
        let t: usize = t.trim().parse().ok().filter(|t| *t < 5).ok_or_else(bad)?;
        let name = rta1::illum::entry(name.trim()).map(|e| e.name).ok_or_else(bad)?;
        by_type[t] = Some(name);
    }
    Ok(by_type)
}

/// What `rta models` prints: per model its name, thesis section and description, on the
/// next line its parameters with their default values, and on the third its lighting
/// layers (`--aov`).
pub fn models_text() -> String {
    let mut out = String::new();
    for e in rta1::illum::MODELS {
        let (name, section, about) = (e.name, e.section, e.description);
        let _ = writeln!(out, "{name:<34} {section:<16} {about}");
        let model = (e.create)();
        let _ = writeln!(out, "{:<34} parameters: {}", "", model.parameters());
        let layers: Vec<&str> = model.layers().iter().map(|l| l.name()).collect();
        let _ = writeln!(out, "{:<34} layers: {}", "", layers.join(", "));
    }
    let tracer: Vec<&str> = rta1::trace::record::Layer::TRACER.iter().map(|l| l.name()).collect();
    let _ = writeln!(
        out,
        "\nEvery model's image also has the layers the tracer adds: {} (rta render --aov).",
        tracer.join(", ")
    );
    out
}

/// The one-screen summary `rta check` prints.
pub fn summary(name: &str, s: &Scene) -> String {
    use rta1::camera::Projection;
    let v = |d: glam::DVec3| format!("({}, {}, {})", d.x, d.y, d.z);
    let c = &s.camera;
    let mut out = String::new();
    let _ = writeln!(out, "{name}: ok");
    let up = if c.uses_fallback_up() { ", looking along the zenith: up is +Y" } else { "" };
    let (eye, dir) = (v(c.eye), v(c.dir));
    let _ = match c.projection {
        Projection::Perspective => writeln!(
            out,
            "camera    eye {eye}  direction {dir}  focal {}  (vertical fov {:.1}°{up})",
            c.focal,
            c.vertical_fov_degrees(),
        ),
        Projection::Orthographic { height } => writeln!(
            out,
            "camera    orthographic  eye {eye}  direction {dir}  (view {height} units tall{up})"
        ),
        Projection::Panorama => {
            writeln!(out, "camera    panorama  eye {eye}  direction {dir}  (360° × 180°{up})")
        }
        Projection::Fisheye { fov } => {
            writeln!(
                out,
                "camera    fisheye  eye {eye}  direction {dir}  (field of view {fov}°{up})"
            )
        }
    };
    let count = |kind: &str| s.objects.iter().filter(|o| o.shape.kind() == kind).count();
    let _ = writeln!(
        out,
        "objects   {} cylinders, {} ellipsoids, {} spheres",
        count("cylinder"),
        count("ellipsoid"),
        count("sphere")
    );
    let by = |f: fn(&Surface) -> bool| s.objects.iter().filter(|o| f(&o.material.surface)).count();
    let _ = writeln!(
        out,
        "surfaces  {} diffuse, {} mirror, {} highlight, {} mixed, {} transparent",
        by(|t| matches!(t, Surface::Diffuse)),
        by(|t| matches!(t, Surface::Mirror)),
        by(|t| matches!(t, Surface::Highlight)),
        by(|t| matches!(t, Surface::Mixed { .. })),
        by(|t| matches!(t, Surface::Transparent { .. }))
    );
    let tris: usize = s.meshes.iter().map(|m| m.triangles().len()).sum();
    if !s.meshes.is_empty() || count("plane") + count("finite cylinder") > 0 {
        let _ = writeln!(
            out,
            "          {} meshes ({tris} triangles), {} planes, {} finite cylinders",
            count("mesh"),
            count("plane"),
            count("finite cylinder")
        );
    }
    let shapes = ["box", "disc", "torus", "cone"].map(count);
    let ops = ["union", "merge", "intersection", "difference"].map(count);
    let placed = s.objects.iter().filter(|o| o.shape.kind().starts_with("placed ")).count();
    if shapes.iter().chain(&ops).any(|&n| n > 0) || placed > 0 {
        let [b, d, t, c] = shapes;
        let [u, m, i, f] = ops;
        let _ = writeln!(out, "          {b} boxes, {d} discs, {t} tori, {c} cones, {placed} placed quadrics; CSG: {u} unions, {m} merges, {i} intersections, {f} differences");
    }
    let textured: Vec<&str> =
        s.objects.iter().filter_map(|o| o.material.texture.map(|t| t.pattern.name())).collect();
    if !textured.is_empty() {
        let n = |p: &str| textured.iter().filter(|&&t| t == p).count();
        let _ = writeln!(
            out,
            "textures  {} textured objects: {} checker, {} marble, {} wood, {} granite",
            textured.len(),
            n("checker"),
            n("marble"),
            n("wood"),
            n("granite")
        );
    }
    let _ = writeln!(out, "lamps     {}", s.lamps.len());
    for l in &s.lamps {
        let _ = writeln!(
            out,
            "          at {}  intensity {}  radius {}",
            v(l.position),
            v(l.colour),
            l.radius
        );
    }
    for (n, (lo, hi)) in report::mesh_bounds(s) {
        let b = |d: glam::DVec3| format!("({:.3}, {:.3}, {:.3})", d.x, d.y, d.z);
        let _ = writeln!(
            out,
            "mesh      object {n}: bounds {} to {}  (size {})",
            b(lo),
            b(hi),
            b(hi - lo)
        );
    }
    let p = s.plan();
    let yn = |b: bool| if b { "yes" } else { "no" };
    let _ = writeln!(
        out,
        "needs     reflection {}, refraction {}, highlights {}, visible lamps {}",
        yn(p.reflection),
        yn(p.refraction),
        yn(p.highlights),
        yn(p.visible_lamps)
    );
    for w in report::warnings(s) {
        let _ = writeln!(out, "warning   {w}");
    }
    out
}
