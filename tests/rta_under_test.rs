//! The `rta` command for the tests: the same three lines as `rta/src/main.rs`.

use std::process::ExitCode;

fn main() -> ExitCode {
    rta::main_with_args(std::env::args_os())
}
