//! Running rta as a separate process, for tests of exit codes, stderr and signals.
//!
//! The `rta` binary is `fn main() { rta::main_with_args(std::env::args_os()) }`. A test
//! in package `rta-tests` cannot name that binary (`CARGO_BIN_EXE_rta` exists only in
//! package `rta`), and a `target/<profile>/rta` found on disk may be older than the code
//! under test. So the child process is this test executable itself, re-run with only the
//! ignored test [`child_main`] selected, which calls `rta::main_with_args` with the
//! arguments passed in `RTA_CHILD_ARGS` and exits with its code: the same entry point,
//! always built from the current sources, in a real process that gets real signals.

use std::path::PathBuf;
use std::process::Command;

const ARGS_VAR: &str = "RTA_CHILD_ARGS";
const SEP: char = '\u{1f}';

/// A command that runs `rta ARGS…` in a child process.
pub fn rta<I, S>(args: I) -> Command
where
    I: IntoIterator<Item = S>,
    S: AsRef<str>,
{
    let exe = std::env::current_exe().unwrap_or_default();
    let joined: Vec<String> = args.into_iter().map(|a| a.as_ref().to_owned()).collect();
    let mut cmd = Command::new(exe);
    cmd.args(["--ignored", "--exact", "support::child_main", "--nocapture", "--test-threads=1", "-q"])
        .env(ARGS_VAR, joined.join(&SEP.to_string()));
    cmd
}

/// A fresh scratch directory for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rta-tests-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::create_dir_all(&dir);
    dir
}

/// The repository root (for `scenes/` and `tests/data/`).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The child side: not a test of its own (hence ignored), only run by [`rta`].
#[test]
#[ignore = "entry point of child processes started by support::rta"]
fn child_main() {
    let Ok(joined) = std::env::var(ARGS_VAR) else { return };
    let args = std::iter::once("rta".to_owned()).chain(joined.split(SEP).filter(|a| !a.is_empty()).map(str::to_owned));
    let code = rta::main_with_args(args);
    // ExitCode has no accessor; compare against the codes rta uses.
    let code = [0u8, 1, 2, 130].into_iter().find(|&c| std::process::ExitCode::from(c) == code).map_or(101, i32::from);
    std::process::exit(code);
}
