//! Choosing the display from the flags: `--display`, `--screen`, `--palette`,
//! `--dither`. The render loop sees only the [`rta2::PixelSink`] this builds: an
//! [`rta2::display::Display`] for the screen, feeding the file and the window or the
//! terminal.

use crate::cli::{DisplayArg, RenderArgs, TerminalColorsArg};
use crate::Error;
use rta2::display::Display;
use rta2::dither::Dither;
use rta2::image::Encoding;
use rta2::palette::PaletteKind;
use rta2::screen::Screen;
use rta2::store::{FileSink, Format};
use rta2::terminal::{Colours, TerminalSink};
use rta2::window::WindowSink;
use std::io::{IsTerminal, Write};

/// The display for `args`: the screen, its palette, the file, and the window or the
/// terminal (writing to `stdout`). A window that cannot be opened is reported on
/// stderr and left out; the render goes on to the file.
pub fn build<'a>(
    args: &RenderArgs,
    format: Format,
    encoding: Encoding,
    options: rta2::store::Options,
    stdout: &'a mut dyn Write,
) -> Result<Display<'a>, Error> {
    let unknown = |what: &str, name: &str, known: &[&str]| {
        Error::Input(format!("unknown {what} {name:?}; known: {}", known.join(", ")))
    };
    let screen = Screen::by_name(&args.screen)
        .ok_or_else(|| unknown("screen", &args.screen, rta2::screen::NAMES))?;
    let kind = PaletteKind::by_name(&args.palette)
        .ok_or_else(|| unknown("palette", &args.palette, rta2::palette::NAMES))?;
    let dither = Dither::by_name(&args.dither)
        .ok_or_else(|| unknown("dither", &args.dither, rta2::dither::NAMES))?;
    let (width, height) = args.size();
    let mut display = Display::new(screen, kind, dither, encoding);
    // The file first: it is stored before a window waits to be closed.
    display.add(FileSink::with_options(&args.output, format, encoding, options));
    match args.display.unwrap_or_else(default_display) {
        DisplayArg::None => {}
        DisplayArg::Terminal => {
            let colours = match args.terminal_colors {
                Some(TerminalColorsArg::Truecolor) => Colours::Truecolor,
                Some(TerminalColorsArg::Xterm256) => Colours::Xterm256,
                None => Colours::detect(),
            };
            display.add(TerminalSink::new(
                stdout,
                colours,
                encoding,
                rta2::terminal::columns_from_env(),
            ));
        }
        DisplayArg::Window => {
            let title = window_title(args);
            match WindowSink::open(&title, width, height, encoding, !args.exit_when_done) {
                Ok(window) => display.add(window),
                Err(_) if args.quiet => {}
                Err(e) => eprintln!(
                    "rta: {e}; going on without a window (the image still goes to {})",
                    args.output.display()
                ),
            }
        }
    }
    Ok(display)
}

/// The window's title: `rta — FILE (SCREEN W×H)`.
pub fn window_title(args: &RenderArgs) -> String {
    let (width, height) = args.size();
    let file =
        args.output.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
    format!("rta — {file} ({} {width}×{height})", args.screen)
}

/// A window when there is a display server and a person at a terminal; otherwise none.
fn default_display() -> DisplayArg {
    let server = std::env::var_os("DISPLAY").is_some_and(|d| !d.is_empty());
    if server && std::io::stdin().is_terminal() && std::io::stderr().is_terminal() {
        DisplayArg::Window
    } else {
        DisplayArg::None
    }
}
