//! Shell completions and manual pages, made from the command line's own definition
//! ([`crate::cli::Cli`]) by `clap_complete` and `clap_mangen`, so they cannot drift
//! from the flags: `rta completions bash`, `rta man`, `rta man -o DIR`.
//!
//! They are generated, not committed: CI writes them into `target/` and checks them
//! (`.ci/run`), and a packager runs the same two commands.

use crate::cli::Cli;
use crate::error::Error;
use clap::CommandFactory;
use std::io::Write;
use std::path::Path;

/// Writes the completion script of `shell` to `out`.
pub fn completions(shell: clap_complete::Shell, out: &mut dyn Write) -> Result<(), Error> {
    let mut cmd = Cli::command();
    clap_complete::generate(shell, &mut cmd, "rta", out);
    out.flush().map_err(|e| Error::Runtime(format!("cannot write the completions: {e}")))
}

/// Writes the manual page of `rta` to `out`, or, with `dir`, `rta.1` and one page per
/// command (`rta-render.1`, …) into that directory.
pub fn man(dir: Option<&Path>, out: &mut dyn Write) -> Result<(), Error> {
    let cmd = Cli::command();
    let Some(dir) = dir else {
        let mut page = Vec::new();
        render(&cmd, &mut page)?;
        return out
            .write_all(&page)
            .map_err(|e| Error::Runtime(format!("cannot write the manual page: {e}")));
    };
    if !dir.is_dir() {
        return Err(Error::Input(format!("{}: expected a directory for the pages", dir.display())));
    }
    let mut pages = vec![("rta".to_owned(), cmd.clone())];
    for sub in cmd.get_subcommands().filter(|s| s.get_name() != "help") {
        let name = format!("rta-{}", sub.get_name());
        pages.push((name.clone(), sub.clone().name(name)));
    }
    for (name, page) in pages {
        let mut bytes = Vec::new();
        render(&page, &mut bytes)?;
        let path = dir.join(format!("{name}.1"));
        rta2::store::write_atomic(&path, |w| w.write_all(&bytes))
            .map_err(|e| Error::Runtime(format!("{}: cannot write: {e}", path.display())))?;
    }
    Ok(())
}

fn render(cmd: &clap::Command, out: &mut Vec<u8>) -> Result<(), Error> {
    clap_mangen::Man::new(cmd.clone())
        .render(out)
        .map_err(|e| Error::Runtime(format!("cannot make the manual page: {e}")))
}
