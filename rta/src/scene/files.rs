//! The files a scene reads, and the rules they obey (POV-Ray's I/O restrictions and the
//! image libraries' decode limits):
//!
//! - **Confinement.** A file the scene refers to (a mesh, an MTL library, a glTF buffer,
//!   a sky image, an included TOML file) resolves, after percent-decoding and following
//!   symlinks (its canonical path), inside the scene file's directory or a directory
//!   given with `--allow-path DIR`; anything else is an input error naming where the
//!   reference is and the flag.
//! - **Regular files only.** A FIFO, a device or a directory is refused before a byte is
//!   read (the file is opened without blocking, then checked with `fstat`).
//! - **Budgets over the whole scene.** `--max-scene-bytes` counts every byte read (the
//!   scene file and every referenced file, each refused from its size before it is
//!   read, and each read through a cap in case it grows) and the decoded size of images;
//!   `--max-objects` counts objects and triangles over all files.
//! - **A record.** Every file read is kept (canonical path), so that a checkpoint cannot
//!   overwrite one, and hashed as it is read: the content hash is the scene's key for
//!   `--resume`.

use super::Limits;
use crate::error::quote;
use crate::Error;
use std::cell::{Cell, RefCell};
use std::io::Read;
use std::path::{Path, PathBuf};

/// Where a scene's files may come from, and the limits on them.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Options {
    /// Resource limits.
    pub limits: Limits,
    /// The directory relative references start from, and the first one they may reach:
    /// the scene file's directory (set by the loader for a file; `None` for bytes
    /// without a file, where any reference is an error).
    pub base: Option<PathBuf>,
    /// More directories references may reach (`--allow-path`).
    pub allowed: Vec<PathBuf>,
}

/// What loading a scene read: the files and their content hash, and the warnings.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Inputs {
    /// Canonical paths of every file read, the scene file first.
    pub files: Vec<PathBuf>,
    /// FNV-1a hash of every byte read, in order, with each file's length.
    pub hash: u64,
    /// Things the user should know that did not stop the load (a missing MTL file).
    pub warnings: Vec<String>,
}

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const FNV_PRIME: u64 = 0x0100_0000_01b3;

/// Longest line the OBJ and TOML readers accept, in bytes: far above any real file's,
/// and it keeps a runaway line from filling the memory before it is refused.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// One scene load's view of the file system: the roots, the budgets spent so far and
/// the record of what was read. Shared by reference through the loaders (interior
/// mutability: the loaders hold it while they recurse).
#[derive(Debug)]
pub struct Files {
    limits: Limits,
    roots: Vec<PathBuf>,
    bytes: Cell<u64>,
    objects: Cell<u64>,
    hash: Cell<u64>,
    read: RefCell<Vec<PathBuf>>,
    warnings: RefCell<Vec<String>>,
}

impl Files {
    /// A view with `options`' limits and roots (canonicalized; a root that does not
    /// exist is an error naming the flag).
    pub fn new(options: &Options) -> Result<Files, Error> {
        let mut roots = Vec::new();
        if let Some(base) = &options.base {
            let b = if base.as_os_str().is_empty() { Path::new(".") } else { base };
            roots.push(b.canonicalize().map_err(|e| {
                Error::Input(format!("{}: cannot open the scene's directory: {e}", b.display()))
            })?);
        }
        for a in &options.allowed {
            let c = a.canonicalize().ok().filter(|c| c.is_dir()).ok_or_else(|| {
                Error::Input(format!(
                    "--allow-path {}: expected an existing directory",
                    a.display()
                ))
            })?;
            roots.push(c);
        }
        Ok(Files {
            limits: options.limits,
            roots,
            bytes: Cell::new(0),
            objects: Cell::new(0),
            hash: Cell::new(FNV_OFFSET),
            read: RefCell::new(Vec::new()),
            warnings: RefCell::new(Vec::new()),
        })
    }

    /// The limits in force.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// The directory relative references start from (`None`: references cannot be read).
    pub fn base(&self) -> Option<&Path> {
        self.roots.first().map(PathBuf::as_path)
    }

    /// The path a reference names, checked: `reference` (already percent-decoded where
    /// its format encodes) is taken relative to `dir`, made canonical, and must lie
    /// under one of the roots. `at` is the reference's location for messages
    /// (`scene.toml:4:8`), `what` says what it is ("mesh", "MTL library").
    pub fn resolve(
        &self,
        at: &str,
        what: &str,
        dir: &Path,
        reference: &str,
    ) -> Result<PathBuf, Error> {
        let Some(base) = self.base() else {
            return Err(Error::Input(format!(
                "{at}: the {what} {} cannot be read here (no directory for the scene)",
                quote(reference)
            )));
        };
        let joined = dir.join(reference);
        let canonical = joined.canonicalize().map_err(|e| {
            Error::Input(format!("{at}: cannot open the {what} {}: {e}", quote(reference)))
        })?;
        if !self.roots.iter().any(|r| canonical.starts_with(r)) {
            return Err(Error::Input(format!(
                "{at}: the {what} {} is outside the scene's directory {} (allow its directory with --allow-path DIR)",
                quote(reference),
                base.display()
            )));
        }
        Ok(canonical)
    }

    /// The contents of the scene file itself (not confined: it defines the root), read
    /// under the same rules as a referenced file.
    pub fn read_scene(&self, path: &Path, scan: Option<Box<dyn Scan>>) -> Result<Vec<u8>, Error> {
        self.read_checked(&path.display().to_string(), path, scan)
    }

    /// The contents of the resolved file `path` (from [`Files::resolve`]), counted
    /// against the byte budget and recorded; `scan` sees the bytes as they arrive and
    /// may stop the read (the OBJ and TOML counts). `name` names the file in messages.
    pub fn read_checked(
        &self,
        name: &str,
        path: &Path,
        mut scan: Option<Box<dyn Scan>>,
    ) -> Result<Vec<u8>, Error> {
        let cannot = |e: std::io::Error| Error::Input(format!("{name}: cannot read: {e}"));
        let file = open_no_block(path).map_err(cannot)?;
        let meta = file.metadata().map_err(cannot)?;
        if !meta.is_file() {
            return Err(Error::Input(format!(
                "{name}: expected a regular file, found {}",
                kind_of(&meta.file_type())
            )));
        }
        let left = self.limits.max_bytes.saturating_sub(self.bytes.get());
        if meta.len() > left {
            return Err(self.over_bytes(name, meta.len()));
        }
        let mut out = Vec::with_capacity(usize::try_from(meta.len()).unwrap_or(0).min(1 << 26));
        let mut capped = file.take(left.saturating_add(1));
        let mut buf = vec![0u8; 1 << 16];
        let mut hash = self.hash.get();
        loop {
            let n = capped.read(&mut buf).map_err(cannot)?;
            if n == 0 {
                break;
            }
            let chunk = &buf[..n];
            if let Some(s) = scan.as_mut() {
                s.feed(chunk)?;
            }
            hash = fnv(hash, chunk);
            out.extend_from_slice(chunk);
            if out.len() as u64 > left {
                return Err(self.over_bytes(name, out.len() as u64));
            }
        }
        self.hash.set(fnv(hash, &(out.len() as u64).to_le_bytes()));
        self.bytes.set(self.bytes.get() + out.len() as u64);
        let canonical = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
        self.read.borrow_mut().push(canonical);
        Ok(out)
    }

    /// Counts `bytes` that are not a file's (the scene text given as bytes, an image's
    /// decoded pixels) against `--max-scene-bytes`, and into the hash when `hash`.
    pub fn charge_bytes(&self, name: &str, bytes: u64) -> Result<(), Error> {
        let total = self.bytes.get().saturating_add(bytes);
        if total > self.limits.max_bytes {
            return Err(self.over_bytes(name, bytes));
        }
        self.bytes.set(total);
        Ok(())
    }

    /// Feeds bytes read without a file (a scene given as bytes) into the content hash.
    pub fn hash_bytes(&self, bytes: &[u8]) {
        let h = fnv(self.hash.get(), bytes);
        self.hash.set(fnv(h, &(bytes.len() as u64).to_le_bytes()));
    }

    fn over_bytes(&self, name: &str, len: u64) -> Error {
        Error::Input(format!(
            "{name}: {len} bytes would bring the scene's files over the limit of {} bytes (raise it with --max-scene-bytes)",
            self.limits.max_bytes
        ))
    }

    /// Objects and triangles counted so far over the whole scene.
    pub fn objects(&self) -> u64 {
        self.objects.get()
    }

    /// Counts `n` more objects or triangles; over `--max-objects` an error at `at`.
    pub fn charge_objects(&self, at: &str, n: u64) -> Result<(), Error> {
        let total = self.objects.get().saturating_add(n);
        if total > self.limits.max_objects {
            return Err(Error::Input(format!(
                "{at}: the scene has {total} objects and triangles, over the limit of {} (raise it with --max-objects)",
                self.limits.max_objects
            )));
        }
        self.objects.set(total);
        Ok(())
    }

    /// Records a warning (printed by the command; the load goes on).
    pub fn warn(&self, message: String) {
        self.warnings.borrow_mut().push(message);
    }

    /// What was read.
    pub fn into_inputs(self) -> Inputs {
        Inputs {
            files: self.read.into_inner(),
            hash: self.hash.get(),
            warnings: self.warnings.into_inner(),
        }
    }
}

/// Something that watches a file's bytes as they are read and stops the read with an
/// error (the OBJ and TOML readers' counts, checked before the parser sees the file).
pub trait Scan {
    /// The next bytes of the file.
    fn feed(&mut self, chunk: &[u8]) -> Result<(), Error>;
}

/// FNV-1a over `bytes`, continuing from `h`.
fn fnv(h: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(h, |h, &b| (h ^ u64::from(b)).wrapping_mul(FNV_PRIME))
}

/// Opens `path` for reading without blocking, so a FIFO does not wait for a writer;
/// the caller checks with `fstat` that it is a regular file.
fn open_no_block(path: &Path) -> std::io::Result<std::fs::File> {
    let mut o = std::fs::OpenOptions::new();
    o.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        o.custom_flags(libc::O_NONBLOCK);
    }
    o.open(path)
}

fn kind_of(t: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        "a directory"
    } else {
        "something else"
    }
}

/// `%XX` escapes decoded (URIs in glTF files); a `%` not followed by two hex digits
/// stays. Bytes that do not form UTF-8 become U+FFFD, which no file name matches.
pub fn percent_decode(s: &str) -> String {
    let hex = |c: u8| (c as char).to_digit(16);
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' && i + 2 < b.len() {
            if let (Some(h), Some(l)) = (hex(b[i + 1]), hex(b[i + 2])) {
                out.push((h * 16 + l) as u8);
                i += 3;
                continue;
            }
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// A line scanner for the [`Scan`] of text formats: counts lines, refuses a line longer
/// than [`MAX_LINE_BYTES`], and hands each line's words to `word` as they complete
/// (a word is cut at 64 bytes: enough to tell a keyword or a number).
pub struct Lines<F> {
    name: String,
    line: usize,
    line_bytes: usize,
    word: Vec<u8>,
    word_index: usize,
    on_word: F,
}

impl<F: FnMut(usize, usize, &[u8]) -> Result<(), String>> Lines<F> {
    /// A scanner of the file `name` calling `on_word(line, index_in_line, word)`; an
    /// `Err(msg)` stops the read with `name:line:1: msg`.
    pub fn new(name: &str, on_word: F) -> Lines<F> {
        Lines {
            name: name.to_owned(),
            line: 1,
            line_bytes: 0,
            word: Vec::new(),
            word_index: 0,
            on_word,
        }
    }

    fn end_word(&mut self) -> Result<(), Error> {
        if !self.word.is_empty() {
            let (line, k) = (self.line, self.word_index);
            (self.on_word)(line, k, &self.word)
                .map_err(|m| Error::Input(format!("{}:{line}:1: {m}", self.name)))?;
            self.word.clear();
            self.word_index += 1;
        }
        Ok(())
    }
}

impl<F: FnMut(usize, usize, &[u8]) -> Result<(), String>> Scan for Lines<F> {
    fn feed(&mut self, chunk: &[u8]) -> Result<(), Error> {
        for &b in chunk {
            if b == b'\n' {
                self.end_word()?;
                self.line += 1;
                self.line_bytes = 0;
                self.word_index = 0;
                continue;
            }
            self.line_bytes += 1;
            if self.line_bytes > MAX_LINE_BYTES {
                return Err(Error::Input(format!(
                    "{}:{}:1: expected a line of at most {MAX_LINE_BYTES} bytes, found a longer one",
                    self.name, self.line
                )));
            }
            if b.is_ascii_whitespace() {
                self.end_word()?;
            } else if self.word.len() < 64 {
                self.word.push(b);
            }
        }
        Ok(())
    }
}
