//! The `rta` command: parse the flags, run, turn the outcome into an exit code.
//! Everything else lives in the library, so tests drive the same code.

use std::process::ExitCode;

fn main() -> ExitCode {
    rta::main_with_args(std::env::args_os())
}
