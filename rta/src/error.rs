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
