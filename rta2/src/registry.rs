//! The displays `--display NAME[:OPTIONS]` can name: one table, each entry declared
//! beside its display's code (a `pub const DISPLAY: DisplayEntry` in the display's file),
//! listed by one line of `lib.rs`:
//!
//! ```text
//! registry::displays!(window, terminal, sixel, web);
//! ```
//!
//! That line declares each display's module and puts its entry in [`DISPLAYS`](crate::DISPLAYS).
//! Adding a display is its file plus its name on that line; `rta`'s command line reads
//! the table and needs no edit.
//!
//! An entry has a name, a line about it, its usage (`web:DIR`), and the function that
//! opens it from its [`Options`] and what every display gets to start with
//! ([`Setup`]: size, encoding, title, the terminal, whether to wait when done).

use crate::image::Encoding;
use crate::{Block, Flow, PixelSink};
use std::fmt;
use std::io::Write;

/// What an entry's `open` gives back: the display, ready for the frame.
pub type Opened<'a> = Result<Box<dyn PixelSink + 'a>, OpenError>;

/// One display that `--display` can name.
pub struct DisplayEntry {
    /// The name before the colon: `window`, `web`.
    pub name: &'static str,
    /// One line about it, for `rta displays` and error messages.
    pub about: &'static str,
    /// How it is written with its options: `web:DIR`, `terminal[:colors=256]`.
    pub usage: &'static str,
    /// Opens the display: parses its options (a bad one is
    /// [`OpenError::Options`]) and starts it.
    pub open: for<'a> fn(&Options, Setup<'a>) -> Opened<'a>,
}

impl fmt::Debug for DisplayEntry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "DisplayEntry({})", self.name)
    }
}

/// Why a display did not open.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum OpenError {
    /// Its options are wrong: the user must fix them (an input error).
    Options(String),
    /// It cannot run here (no display server, say): the render goes on without it.
    Unavailable(String),
}

impl fmt::Display for OpenError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OpenError::Options(m) | OpenError::Unavailable(m) => f.write_str(m),
        }
    }
}

/// What every display gets when it is opened. Built with [`Setup::new`]; new fields may
/// come with defaults (`#[non_exhaustive]`).
#[non_exhaustive]
pub struct Setup<'a> {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// How linear values become 8-bit codes.
    pub encoding: Encoding,
    /// A title for a window or a page.
    pub title: String,
    /// Stay open when the image is done, until the user closes it (`--wait`).
    pub wait: bool,
    /// Whether the user has interrupted the program (Ctrl-C, SIGTERM): a display that
    /// waits for its user stops waiting.
    pub interrupted: fn() -> bool,
    /// The program's standard output, for a display that draws in the terminal.
    pub stdout: &'a mut dyn Write,
    /// What a click on a pixel of the image does, for a display that can be clicked
    /// (`--display window:inspect`: the program prints the pixel's ray tree); `None`:
    /// clicks do nothing.
    pub on_click: Option<Box<dyn FnMut(u32, u32) + 'a>>,
}

impl<'a> Setup<'a> {
    /// The setup of a `width × height` display drawing in `stdout`: sRGB, no title, no
    /// waiting, never interrupted.
    pub fn new(width: u32, height: u32, stdout: &'a mut dyn Write) -> Setup<'a> {
        Setup {
            width,
            height,
            encoding: Encoding::Srgb,
            title: String::new(),
            wait: false,
            interrupted: || false,
            stdout,
            on_click: None,
        }
    }
}

/// A display's options: the text after `NAME:`, comma-separated, each `KEY=VALUE` or a
/// bare value (`web:DIR`, `terminal:colors=256`).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Options {
    /// The display's name (for messages).
    pub display: String,
    /// The bare values, in order.
    pub values: Vec<String>,
    /// The `KEY=VALUE` pairs, in order.
    pub pairs: Vec<(String, String)>,
}

impl Options {
    /// The options of `display` written as `text` (empty: none).
    pub fn parse(display: &str, text: &str) -> Options {
        let mut o = Options { display: display.to_owned(), ..Options::default() };
        for part in text.split(',').filter(|p| !p.is_empty()) {
            match part.split_once('=') {
                Some((k, v)) => o.pairs.push((k.trim().to_owned(), v.to_owned())),
                None => o.values.push(part.to_owned()),
            }
        }
        o
    }

    /// An error unless every key is one of `keys` and there are at most `values` bare
    /// values.
    pub fn only(&self, keys: &[&str], values: usize) -> Result<(), OpenError> {
        if let Some((k, _)) = self.pairs.iter().find(|(k, _)| !keys.contains(&k.as_str())) {
            let known = if keys.is_empty() { "none".to_owned() } else { keys.join(", ") };
            return Err(self.error(&format!("unknown option {k:?}; known: {known}")));
        }
        if self.values.len() > values {
            return Err(self.error(&format!("unexpected {:?}", self.values[values])));
        }
        Ok(())
    }

    /// The value of `key`, if given (the last one wins).
    pub fn get(&self, key: &str) -> Option<&str> {
        self.pairs.iter().rev().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }

    /// `key`'s value parsed as a number in `lo..=hi`, or `default`.
    pub fn number(&self, key: &str, lo: u32, hi: u32, default: u32) -> Result<u32, OpenError> {
        match self.get(key) {
            None => Ok(default),
            Some(v) => v.trim().parse().ok().filter(|n| (lo..=hi).contains(n)).ok_or_else(|| {
                self.error(&format!("{key}={v}: expected a whole number from {lo} to {hi}"))
            }),
        }
    }

    /// An options error naming the display.
    pub fn error(&self, what: &str) -> OpenError {
        OpenError::Options(format!("--display {}: {what}", self.display))
    }
}

/// A display chosen on the command line: its entry and its options.
#[derive(Clone, Debug)]
pub struct Choice {
    /// The entry.
    pub entry: &'static DisplayEntry,
    /// Its options.
    pub options: Options,
}

impl Choice {
    /// Opens it.
    pub fn open<'a>(&self, setup: Setup<'a>) -> Opened<'a> {
        (self.entry.open)(&self.options, setup)
    }
}

/// The entry called `name`.
pub fn find(name: &str) -> Option<&'static DisplayEntry> {
    crate::DISPLAYS.iter().copied().find(|e| e.name == name)
}

/// `NAME[:OPTIONS]` as the command line writes it; an unknown name is an error listing
/// the known ones.
pub fn parse(arg: &str) -> Result<Choice, String> {
    let (name, options) = arg.split_once(':').unwrap_or((arg, ""));
    match find(name) {
        Some(entry) => Ok(Choice { entry, options: Options::parse(name, options) }),
        None => Err(format!(
            "unknown display {name:?}; known: {}",
            crate::DISPLAYS.iter().map(|e| e.usage).collect::<Vec<_>>().join(", ")
        )),
    }
}

/// What `rta displays` prints: a line per display, its usage and what it is.
pub fn list_text() -> String {
    let line = |e: &&DisplayEntry| match e.usage.len() {
        0..=33 => format!("{:<34} {}\n", e.usage, e.about),
        _ => format!("{}\n{:<34} {}\n", e.usage, "", e.about),
    };
    crate::DISPLAYS.iter().map(line).collect()
}

/// No display: the file only.
pub const NONE: DisplayEntry = DisplayEntry {
    name: "none",
    about: "no display: the image file only (the default)",
    usage: "none",
    open: |options, _| {
        options.only(&[], 0)?;
        Ok(Box::new(crate::FnSink(|_: &Block<'_>| Ok(Flow::Continue))))
    },
};

/// Declares the display modules named and lists their entries, after
/// [`NONE`], as `crate::DISPLAYS`.
macro_rules! displays {
    ($($name:ident),* $(,)?) => {
        $(pub mod $name;)*
        /// The displays `--display` can name: `none`, then one entry per display module.
        pub const DISPLAYS: &[&registry::DisplayEntry] =
            &[&registry::NONE, $(&$name::DISPLAY),*];
    };
}
pub(crate) use displays;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_entry_is_found_by_its_name_and_names_are_unique() {
        let names: Vec<&str> = crate::DISPLAYS.iter().map(|e| e.name).collect();
        for n in &names {
            assert_eq!(find(n).map(|e| e.name), Some(*n));
            assert!(crate::DISPLAYS.iter().filter(|e| e.name == *n).count() == 1);
        }
        assert_eq!(names[0], "none");
        let e = parse("nope:x").err().unwrap_or_default();
        assert!(e.starts_with("unknown display \"nope\"; known: none, window"), "{e}");
    }

    #[test]
    fn options_split_into_values_and_pairs() {
        let o = Options::parse("web", "out/dir,every=2");
        assert_eq!(o.values, vec!["out/dir".to_owned()]);
        assert_eq!(o.get("every"), Some("2"));
        assert!(o.only(&["every"], 1).is_ok());
        assert_eq!(
            o.only(&[], 1),
            Err(OpenError::Options("--display web: unknown option \"every\"; known: none".into()))
        );
        assert_eq!(o.number("every", 1, 9, 5), Ok(2));
        assert!(o.number("every", 3, 9, 5).is_err());
    }
}
