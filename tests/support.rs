//! Helpers shared by the test modules: running the command, scratch directories and
//! reading images back.

#![allow(dead_code)]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().map(Path::to_path_buf).unwrap_or_default()
}

/// Runs `rta ARGS…` from the workspace root, with a stable environment (no backtraces).
pub fn rta(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rta-under-test"))
        .args(args)
        .current_dir(root())
        .env_remove("RUST_BACKTRACE")
        .output()
        .unwrap_or_else(|e| panic!("cannot run rta: {e}"))
}

/// The standard error of a run, as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The standard output of a run, as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A fresh, empty scratch directory for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rta-tests-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir)
        .unwrap_or_else(|e| panic!("cannot create {}: {e}", dir.display()));
    dir
}

/// Writes `text` to `dir/name` and returns the path as a string.
pub fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap_or_else(|e| panic!("cannot write {}: {e}", p.display()));
    p.display().to_string()
}

/// Reads an EXR back as linear RGB pixels, with its size.
pub fn read_exr(path: &Path) -> (u32, u32, Vec<[f32; 3]>) {
    let img = image::open(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
        .into_rgb32f();
    let (w, h) = img.dimensions();
    (w, h, img.pixels().map(|p| p.0).collect())
}

/// Reads a PNG back as 8-bit RGB pixels, with its size.
pub fn read_png(path: &Path) -> (u32, u32, Vec<[u8; 3]>) {
    let img = image::open(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
        .into_rgb8();
    let (w, h) = img.dimensions();
    (w, h, img.pixels().map(|p| p.0).collect())
}

/// A [`Command`] for `rta ARGS…` from the workspace root, for tests that spawn and
/// signal it or set its environment themselves (`RUST_BACKTRACE` is removed; set it
/// again to check that stderr does not depend on it).
pub fn rta_command<I, S>(args: I) -> Command
where
    I: IntoIterator<Item = S>,
    S: AsRef<std::ffi::OsStr>,
{
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_rta-under-test"));
    cmd.args(args).current_dir(root()).env_remove("RUST_BACKTRACE");
    cmd
}

/// Whether the system program `program` is on `PATH`, for a test that needs it.
///
/// The README's `cargo test` must pass on a machine with only a Rust toolchain, so a test
/// whose peer is missing prints `skipped: TEST: PROGRAM not found (HOW TO INSTALL)` and
/// returns early. With `RTA_REQUIRE_PEERS=1` (set by `.ci/run`) a missing peer fails the
/// test instead, naming it, so CI runs every test or goes red.
pub fn peer(test: &str, program: &str, install: &str) -> bool {
    if on_path(program) {
        return true;
    }
    if std::env::var("RTA_REQUIRE_PEERS").is_ok_and(|v| v == "1") {
        panic!("{test}: {program} not found, and RTA_REQUIRE_PEERS=1 requires it ({install})");
    }
    let line = format!("skipped: {test}: {program} not found ({install})");
    // Written to the process's stderr directly, not through `eprintln!`, which the test
    // harness captures and hides for a passing test: the skip must show in `cargo test`.
    let _ = writeln!(std::io::stderr(), "{line}");
    false
}

/// Whether an executable file named `program` is in one of `PATH`'s directories.
pub fn on_path(program: &str) -> bool {
    use std::os::unix::fs::PermissionsExt;
    std::env::var_os("PATH").is_some_and(|paths| {
        std::env::split_paths(&paths).any(|dir| {
            std::fs::metadata(dir.join(program))
                .is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
        })
    })
}

/// A child process killed when dropped, so a failing test leaves nothing running.
pub struct Killed(pub std::process::Child);

impl Killed {
    /// Waits for the child to end and collects what it wrote to its piped streams.
    pub fn wait(&mut self) -> std::io::Result<Output> {
        use std::io::Read;
        let (mut stdout, mut stderr) = (Vec::new(), Vec::new());
        if let Some(mut e) = self.0.stderr.take() {
            e.read_to_end(&mut stderr)?;
        }
        if let Some(mut o) = self.0.stdout.take() {
            o.read_to_end(&mut stdout)?;
        }
        let status = self.0.wait()?;
        Ok(Output { status, stdout, stderr })
    }
}

impl Drop for Killed {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}
