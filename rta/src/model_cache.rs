//! `--radiosity-cache FILE`: a model's prepared state (radiosity's solution) kept in a
//! file, so that the views of a walkthrough, the frames of an animation and the parts of
//! a split frame share one solve.
//!
//! ```text
//! rta model cache 1
//! key 0123456789abcdef            content hash of the scene's files, the model and its options
//! model radiosity
//! bytes N
//! <N bytes: the model's prepared state>
//! ```
//!
//! A missing file is solved and written (through a temporary file and a rename, like
//! every output); a file with this key is read instead of solving; a file with another
//! key, or a damaged one, is refused by name and left as it is.

use crate::Error;
use rta1::illum::IlluminationModel;
use rta1::scene::Scene;
use std::path::Path;

const MAGIC: &str = "rta model cache 1\n";

/// The model called `name` with `options`, prepared for `scene` through the cache `path`.
pub fn prepared(
    name: &str,
    options: &[String],
    scene: &Scene,
    path: &Path,
    key: u64,
) -> Result<Box<dyn IlluminationModel>, Error> {
    let mut model = crate::configured_model(name, options)?;
    let shown = path.display();
    match std::fs::read(path) {
        Ok(bytes) => {
            let state =
                parse(&bytes, key, name).map_err(|why| Error::Input(format!("{shown}: {why}")))?;
            model
                .restore(scene, state)
                .map_err(|why| Error::Input(format!("{shown}: damaged model cache: {why}")))?;
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            model.prepare(scene).map_err(Error::Input)?;
            let Some(state) = model.prepared_state() else {
                return Err(Error::Input(format!(
                    "--radiosity-cache: model {name} prepares nothing to cache"
                )));
            };
            rta2::store::write_atomic(path, |w| {
                write!(w, "{MAGIC}key {key:016x}\nmodel {name}\nbytes {}\n", state.len())?;
                w.write_all(&state)
            })
            .map_err(|e| Error::Runtime(format!("{shown}: cannot write: {e}")))?;
        }
        Err(e) => return Err(Error::Runtime(format!("{shown}: cannot read: {e}"))),
    }
    Ok(model)
}

/// The state in a cache file's bytes, if the file is whole and has this key and model.
fn parse<'b>(bytes: &'b [u8], key: u64, name: &str) -> Result<&'b [u8], String> {
    let damaged = |what: &str| format!("damaged model cache: {what}");
    let rest = bytes
        .strip_prefix(MAGIC.as_bytes())
        .ok_or_else(|| damaged("no \"rta model cache 1\" header"))?;
    let (line, rest) = split_line(rest).ok_or_else(|| damaged("no key line"))?;
    let found = line.strip_prefix("key ").and_then(|k| u64::from_str_radix(k, 16).ok());
    let found = found.ok_or_else(|| damaged("no key line"))?;
    let (line, rest) = split_line(rest).ok_or_else(|| damaged("no model line"))?;
    let model = line.strip_prefix("model ").ok_or_else(|| damaged("no model line"))?;
    if found != key || model != name {
        return Err(format!(
            "a model cache of another scene, model or options (key {found:016x}, model {model}; this render: key {key:016x}, model {name}): remove it or name another file"
        ));
    }
    let (line, rest) = split_line(rest).ok_or_else(|| damaged("no bytes line"))?;
    let n: usize = line
        .strip_prefix("bytes ")
        .and_then(|n| n.parse().ok())
        .ok_or_else(|| damaged("no bytes line"))?;
    if rest.len() != n {
        return Err(damaged(&format!("{n} bytes announced, {} found", rest.len())));
    }
    Ok(rest)
}

fn split_line(b: &[u8]) -> Option<(&str, &[u8])> {
    let end = b.iter().position(|&c| c == b'\n')?;
    Some((std::str::from_utf8(&b[..end]).ok()?, &b[end + 1..]))
}
