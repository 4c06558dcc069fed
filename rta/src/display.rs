//! Choosing the display from the flags: `--display NAME[:OPTIONS]`, `--screen`,
//! `--palette`, `--dither`, `--wait`. The render loop sees only the [`rta2::PixelSink`]
//! this builds: an [`rta2::display::Display`] for the screen, feeding the file and the
//! display the registry ([`rta2::registry`]) opens by its name.

use crate::cli::RenderArgs;
use crate::Error;
use rta2::display::Display;
use rta2::dither::Dither;
use rta2::image::Encoding;
use rta2::palette::PaletteKind;
use rta2::registry::{OpenError, Setup};
use rta2::screen::Screen;
use rta2::store::{FileSink, Format};
use std::io::Write;

/// The display for `args`: the screen, its palette, the file, and the display named by
/// `--display` (drawing in `stdout` if it draws in the terminal). A display that cannot
/// run here (no display server) is reported on stderr and left out; one that fails
/// while rendering is dropped with a warning; either way the render goes on to the
/// file.
pub fn build<'a>(
    args: &RenderArgs,
    format: Format,
    encoding: Encoding,
    options: rta2::store::Options,
    stdout: &'a mut dyn Write,
    on_click: Option<Box<dyn FnMut(u32, u32) + 'a>>,
) -> Result<Display<'a>, Error> {
    let (width, height) = args.size();
    let mut display = screen_display(&args.screen, &args.palette, &args.dither, encoding)?;
    display.on_warning(|w| eprintln!("rta: {w}"));
    // The file first: it is stored before a window waits to be closed.
    display.add(FileSink::with_options(&args.output, format, encoding, options));
    let choice = &args.display;
    let mut setup = Setup::new(width, height, stdout);
    setup.encoding = encoding;
    setup.title = window_title(args);
    setup.wait = args.wait;
    setup.interrupted = crate::checkpoint::interrupted;
    setup.on_click = on_click;
    match choice.open(setup) {
        Ok(sink) => display.add_live(choice.entry.name, sink),
        Err(OpenError::Options(e)) => return Err(Error::Input(e)),
        Err(OpenError::Unavailable(_)) if args.quiet => {}
        Err(OpenError::Unavailable(e)) => eprintln!(
            "rta: {e}; going on without the {} display (the image still goes to {})",
            choice.entry.name,
            args.output.display()
        ),
    }
    Ok(display)
}

/// The display of the screen named `screen`, making palettes by `palette` and mapping
/// pixels with `dither` (names as the flags give them), without outputs yet.
pub fn screen_display<'a>(
    screen: &str,
    palette: &str,
    dither: &str,
    encoding: Encoding,
) -> Result<Display<'a>, Error> {
    let unknown = |what: &str, name: &str, known: &[&str]| {
        Error::Input(format!("unknown {what} {name:?}; known: {}", known.join(", ")))
    };
    let screen =
        Screen::by_name(screen).ok_or_else(|| unknown("screen", screen, rta2::screen::NAMES))?;
    let kind = PaletteKind::by_name(palette)
        .ok_or_else(|| unknown("palette", palette, rta2::palette::NAMES))?;
    let dither =
        Dither::by_name(dither).ok_or_else(|| unknown("dither", dither, rta2::dither::NAMES))?;
    Ok(Display::new(screen, kind, dither, encoding))
}

/// The window's title: `rta — FILE (SCREEN W×H)`.
pub fn window_title(args: &RenderArgs) -> String {
    let (width, height) = args.size();
    let file =
        args.output.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
    format!("rta — {file} ({} {width}×{height})", args.screen)
}
