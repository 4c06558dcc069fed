//! The output path, checked before any work: a render that would take an hour must not
//! find at the end that its file cannot be written. [`probe_dir`] makes sure the file
//! can be created (its directory exists, is a directory and takes a new file) and that
//! the path is not a directory; `-` is the standard output and always passes.

use crate::Error;
use std::path::Path;

/// Whether `path` means the standard output.
pub fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Checks that a file can be written at `path` (see the module docs): a file is
/// created beside it, exclusively, and removed again.
pub fn probe_dir(path: &Path) -> Result<(), Error> {
    if is_stdout(path) {
        return Ok(());
    }
    let shown = path.display();
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if path.is_dir() {
        return Err(Error::Input(format!("{shown}: cannot write the output: it is a directory")));
    }
    match std::fs::metadata(dir) {
        Err(_) => {
            return Err(Error::Input(format!(
                "{shown}: cannot write the output: the directory {} does not exist",
                dir.display()
            )))
        }
        Ok(m) if !m.is_dir() => {
            return Err(Error::Input(format!(
                "{shown}: cannot write the output: {} is not a directory",
                dir.display()
            )))
        }
        Ok(_) => {}
    }
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let probe = dir.join(format!(".{name}.probe{}", std::process::id()));
    match std::fs::OpenOptions::new().write(true).create_new(true).open(&probe) {
        Ok(_) => {
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        Err(e) => Err(Error::Input(format!(
            "{shown}: cannot write the output in {}: {}",
            dir.display(),
            io_reason(&e)
        ))),
    }
}

/// An I/O error's reason without the OS's error number.
pub fn io_reason(e: &std::io::Error) -> String {
    let s = e.to_string();
    match s.find(" (os error") {
        Some(i) => s[..i].to_owned(),
        None => s,
    }
}
