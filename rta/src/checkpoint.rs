//! Nothing lost: a render's finished tiles saved to a checkpoint file, periodically and
//! when the user interrupts (Ctrl-C, SIGTERM) or a display stops the render, so that
//! `--resume` continues where it stopped.
//!
//! Pixels are deterministic (each has its own random stream, see
//! [`rta1::sampling`]), and a checkpoint stores them as the exact `f32` bits the sink
//! received, so a resumed render is bit-identical to an uninterrupted one.
//!
//! The file (little-endian):
//!
//! ```text
//! "RTACKPT1"                     magic
//! key: u64                       hash of the scene, the model and the settings
//! width, height: u32
//! then per finished tile:  x, y, w, h: u32,  w·h·3 f32 (linear RGB, row by row)
//! ```
//!
//! A checkpoint whose key does not match the render asked for is refused: resuming a
//! different scene or size would mix two images. The file is written atomically
//! (temporary file + rename), so an interrupt during a save leaves the previous one.

use crate::Error;
use rta2::Linear;
use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;

const MAGIC: &[u8; 8] = b"RTACKPT1";

/// Where and how often to save, and whether to continue from an earlier save.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Spec {
    /// The checkpoint file.
    pub path: PathBuf,
    /// Load the finished tiles from `path` first.
    pub resume: bool,
    /// Time between saves.
    pub every: Duration,
    /// Identifies the render: see [`key`].
    pub key: u64,
}

/// A finished tile as stored.
#[derive(Clone, Debug, PartialEq)]
pub struct SavedTile {
    /// Left column.
    pub x: u32,
    /// Top row.
    pub y: u32,
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// `width × height` pixels.
    pub pixels: Vec<Linear>,
}

/// The key of a render: an FNV-1a hash of everything that decides its pixels (the
/// scene's full description, the model's name, size, samples, seed and depth).
pub fn key(parts: &str) -> u64 {
    parts
        .bytes()
        .fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

/// Writes the tiles to `spec.path` atomically.
pub fn save(spec: &Spec, width: u32, height: u32, tiles: &[SavedTile]) -> Result<(), Error> {
    rta2::store::write_atomic(&spec.path, |w| {
        w.write_all(MAGIC)?;
        w.write_all(&spec.key.to_le_bytes())?;
        w.write_all(&width.to_le_bytes())?;
        w.write_all(&height.to_le_bytes())?;
        for t in tiles {
            for v in [t.x, t.y, t.width, t.height] {
                w.write_all(&v.to_le_bytes())?;
            }
            for p in &t.pixels {
                for c in p {
                    w.write_all(&c.to_le_bytes())?;
                }
            }
        }
        Ok(())
    })
    .map_err(|e| Error::Runtime(format!("{}: cannot write checkpoint: {e}", spec.path.display())))
}

/// Reads the tiles saved for this render. A missing file is an empty checkpoint (the
/// render starts from scratch); a file for another render, or a damaged one, is an
/// input error.
pub fn load(spec: &Spec, width: u32, height: u32) -> Result<Vec<SavedTile>, Error> {
    let name = spec.path.display();
    let bytes = match std::fs::read(&spec.path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(Error::Input(format!("{name}: cannot read checkpoint: {e}"))),
    };
    parse(&name.to_string(), &bytes, spec.key, width, height)
}

/// The tiles in the checkpoint file contents `bytes` (named `name` in messages), if
/// it belongs to the render with `key` and size `width × height`. Never panics.
pub fn parse(
    name: &str,
    bytes: &[u8],
    key: u64,
    width: u32,
    height: u32,
) -> Result<Vec<SavedTile>, Error> {
    let mut r = Bytes { b: bytes, pos: 0 };
    let damaged = |what: &str| Error::Input(format!("{name}: not a usable checkpoint: {what}"));
    if r.take(8) != Some(MAGIC.as_slice()) {
        return Err(damaged("expected it to start with RTACKPT1"));
    }
    let (k, w, h) = (r.u64(), r.u32(), r.u32());
    if k != Some(key) || w != Some(width) || h != Some(height) {
        return Err(Error::Input(format!(
            "{name}: the checkpoint was made for another scene, model or settings; remove it or drop --resume"
        )));
    }
    let mut tiles = Vec::new();
    while r.pos < bytes.len() {
        let (Some(x), Some(y), Some(tw), Some(th)) = (r.u32(), r.u32(), r.u32(), r.u32()) else {
            return Err(damaged("a tile header is cut short"));
        };
        if tw == 0
            || th == 0
            || x.checked_add(tw).is_none_or(|e| e > width)
            || y.checked_add(th).is_none_or(|e| e > height)
        {
            return Err(damaged("a tile lies outside the image"));
        }
        let n = tw as usize * th as usize;
        let Some(raw) = r.take(n * 12) else {
            return Err(damaged("a tile's pixels are cut short"));
        };
        let f = |i: usize| f32::from_le_bytes([raw[i], raw[i + 1], raw[i + 2], raw[i + 3]]);
        let pixels = (0..n).map(|p| [f(p * 12), f(p * 12 + 4), f(p * 12 + 8)]).collect();
        tiles.push(SavedTile { x, y, width: tw, height: th, pixels });
    }
    Ok(tiles)
}

struct Bytes<'a> {
    b: &'a [u8],
    pos: usize,
}

impl<'a> Bytes<'a> {
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let s = self.b.get(self.pos..self.pos.checked_add(n)?)?;
        self.pos += n;
        Some(s)
    }
    fn u32(&mut self) -> Option<u32> {
        self.take(4).and_then(|s| s.try_into().ok()).map(u32::from_le_bytes)
    }
    fn u64(&mut self) -> Option<u64> {
        self.take(8).and_then(|s| s.try_into().ok()).map(u64::from_le_bytes)
    }
}

/// The number of the last interrupting signal, 0 before any; shared with the handlers.
static SIGNAL: std::sync::OnceLock<Arc<AtomicUsize>> = std::sync::OnceLock::new();

/// Catches Ctrl-C (SIGINT), SIGTERM and SIGHUP from now on: they record their number,
/// which the render loop polls, instead of killing the process. Safe to call more than
/// once.
pub fn catch_interrupts() {
    SIGNAL.get_or_init(|| {
        let flag = Arc::new(AtomicUsize::new(0));
        for sig in [SIGINT, SIGTERM, SIGHUP] {
            // A signal that cannot be caught keeps its default action: it still ends
            // the program, only without a checkpoint.
            let _ = signal_hook::flag::register_usize(sig, Arc::clone(&flag), sig as usize);
        }
        flag
    });
}

/// True once an interrupt has arrived.
pub fn interrupted() -> bool {
    signal().is_some()
}

/// The interrupting signal's number, if one arrived.
pub fn signal() -> Option<i32> {
    let n = SIGNAL.get().map_or(0, |s| s.load(Ordering::Relaxed));
    (n != 0).then_some(n as i32)
}

/// The exit code of an interrupted run: 128 + the signal's number, as a shell reports a
/// process ended by it (130 for SIGINT, 143 for SIGTERM, 129 for SIGHUP); 130 when the
/// run was stopped without a signal (its window was closed).
pub fn exit_code() -> u8 {
    signal().map_or(130, |n| (128 + n).clamp(0, 255) as u8)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(name: &str) -> Spec {
        let dir = std::env::temp_dir().join(format!("rta-ckpt-{}-{name}", std::process::id()));
        let _ = std::fs::create_dir_all(&dir);
        Spec { path: dir.join("c.ckpt"), resume: true, every: Duration::ZERO, key: 42 }
    }

    #[test]
    fn saved_tiles_come_back_bit_for_bit() {
        let s = spec("roundtrip");
        let tiles = vec![
            SavedTile {
                x: 0,
                y: 0,
                width: 2,
                height: 1,
                pixels: vec![[0.1, -0.0, f32::MAX], [1e-40, 7.0, 0.5]],
            },
            SavedTile { x: 2, y: 0, width: 1, height: 1, pixels: vec![[3.0, 2.0, 1.0]] },
        ];
        assert!(save(&s, 3, 1, &tiles).is_ok());
        let back = load(&s, 3, 1).unwrap_or_default();
        let bits = |t: &[SavedTile]| {
            t.iter()
                .flat_map(|t| t.pixels.iter().flatten().map(|v| v.to_bits()))
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&back), bits(&tiles));
        assert_eq!(back.len(), 2);
    }

    #[test]
    fn a_missing_checkpoint_is_an_empty_one_and_a_damaged_one_an_error() {
        let s = spec("damaged");
        let _ = std::fs::remove_file(&s.path);
        assert_eq!(load(&s, 4, 4).map(|t| t.len()), Ok(0));
        let mut good = Vec::new();
        good.extend_from_slice(MAGIC);
        good.extend_from_slice(&42u64.to_le_bytes());
        good.extend_from_slice(&4u32.to_le_bytes());
        good.extend_from_slice(&4u32.to_le_bytes());
        let cases: Vec<(Vec<u8>, &str)> = vec![
            (b"nonsense".to_vec(), "start with RTACKPT1"),
            ([good.clone(), vec![0, 0, 0]].concat(), "header is cut short"),
            (
                [good.clone(), [3u32, 0, 2, 1].iter().flat_map(|v| v.to_le_bytes()).collect()]
                    .concat(),
                "outside the image",
            ),
            (
                [
                    good.clone(),
                    [0u32, 0, 1, 1].iter().flat_map(|v| v.to_le_bytes()).collect(),
                    vec![0; 5],
                ]
                .concat(),
                "pixels are cut short",
            ),
        ];
        for (bytes, want) in cases {
            let _ = std::fs::write(&s.path, &bytes);
            let msg = load(&s, 4, 4).err().map(|e| e.to_string()).unwrap_or_default();
            assert!(msg.contains(want), "{msg}");
        }
        let _ = std::fs::write(&s.path, &good);
        let other = Spec { key: 7, ..s.clone() };
        assert!(load(&other, 4, 4).is_err(), "another render's checkpoint is refused");
    }
}
