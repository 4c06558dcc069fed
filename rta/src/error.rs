//! Errors the program reports: bad input (exit code 2), a failure to write (1) or an
//! interrupt (130 for Ctrl-C, 143 for SIGTERM).

use std::fmt;

/// What went wrong, already phrased for the user, pointing at the input.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Error {
    /// The scene, a mesh or a flag is malformed: `path:line:col: expected …`. Exit 2.
    Input(String),
    /// The input was fine but the work could not be done (an output could not be
    /// written). Exit 1.
    Runtime(String),
    /// The user interrupted the render (Ctrl-C, SIGTERM) or a display stopped it (its
    /// window was closed); finished tiles may have been saved to a checkpoint. Exit
    /// 128 + the signal's number, as a shell reports a process ended by it: 130 for
    /// SIGINT (and for a stop without a signal), 143 for SIGTERM.
    Interrupted(String),
}

impl Error {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Input(_) => 2,
            Error::Runtime(_) => 1,
            Error::Interrupted(_) => crate::checkpoint::exit_code(),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Input(m) | Error::Runtime(m) | Error::Interrupted(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for Error {}

/// Longest token a message quotes, in characters; a longer one is cut and ends in `…`.
pub const QUOTE_CHARS: usize = 40;

/// A token of the input as a message shows it: in double quotes, cut after
/// [`QUOTE_CHARS`] characters (then `…`), with control characters, quotes and
/// backslashes escaped, so that a message stays one short line and never sends a
/// terminal escape sequence. Every loader quotes through this.
pub fn quote(token: &str) -> String {
    let mut out = String::from("\"");
    for (n, c) in token.chars().enumerate() {
        if n == QUOTE_CHARS {
            out.push_str("\"…");
            return out;
        }
        out.extend(c.escape_debug());
    }
    out.push('"');
    out
}

/// A message built by another crate (toml, gltf, image) made safe to print the same
/// way: control characters escaped, and every double-quoted run longer than
/// [`QUOTE_CHARS`] characters cut with `…`. Already-quoted tokens pass unchanged.
pub fn clean(message: &str) -> String {
    let mut out = String::with_capacity(message.len().min(512));
    let mut quoted: Option<usize> = None; // characters inside the current quotes
    let mut chars = message.chars();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('\\', Some(n)) => {
                // An escape inside quotes (`\"`, `\\`) stays a pair; it counts as one
                // character.
                if let Some(d) = chars.next().filter(|_| n < QUOTE_CHARS) {
                    if d.is_control() {
                        out.extend(d.escape_debug());
                    } else {
                        out.push('\\');
                        out.push(d);
                    }
                }
                quoted = Some(n + 1);
            }
            ('"', Some(n)) => {
                if n > QUOTE_CHARS {
                    out.push_str("\"…");
                } else {
                    out.push('"');
                }
                quoted = None;
            }
            ('"', None) => {
                out.push('"');
                quoted = Some(0);
            }
            (c, Some(n)) => {
                if n < QUOTE_CHARS {
                    out.extend(c.escape_debug());
                }
                quoted = Some(n + 1);
            }
            (c, None) if c.is_control() => out.extend(c.escape_debug()),
            (c, None) => out.push(c),
        }
    }
    if let Some(n) = quoted {
        if n > QUOTE_CHARS {
            out.push('…');
        }
    }
    out
}
