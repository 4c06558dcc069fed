//! Prepares the walkthrough (`rta/src/book`) for rustdoc: every image link
//! `](figures/NAME.png)` or `](figures/NAME.svg)` in a chapter becomes a `data:` URI
//! holding the image, so the
//! figures show in `cargo doc` output without copying files next to the HTML.
//! The chapters' text and code are otherwise passed through unchanged, so the code
//! blocks rustdoc tests are exactly the ones in the Markdown sources.

use std::fs;
use std::path::Path;

fn main() {
    let book = Path::new("src/book");
    println!("cargo:rerun-if-changed=src/book");
    let Some(out) = std::env::var_os("OUT_DIR") else { return };
    for lang in ["en", "es"] {
        let dir = book.join(lang);
        let dest = Path::new(&out).join("book").join(lang);
        let _ = fs::create_dir_all(&dest);
        let Ok(entries) = fs::read_dir(&dir) else { continue };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.extension().and_then(|e| e.to_str()) != Some("md") {
                continue;
            }
            let text = fs::read_to_string(&path).unwrap_or_default();
            let _ = fs::write(
                dest.join(entry.file_name()),
                embed_figures(&text, &book.join("figures")),
            );
        }
    }
}

/// Replaces `](figures/NAME.png)` by `](data:image/png;base64,…)` (and an `.svg` by
/// `data:image/svg+xml;base64,…`); a missing file
/// leaves the link as it is (rustdoc then shows a broken image, the test of the book
/// reports the missing file).
fn embed_figures(text: &str, figures: &Path) -> String {
    const KEY: &str = "](figures/";
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find(KEY) {
        out.push_str(&rest[..at]);
        let after = &rest[at + KEY.len()..];
        let Some(end) = after.find(')') else { break };
        let name = &after[..end];
        match fs::read(figures.join(name)) {
            Ok(bytes) => {
                let mime = if name.ends_with(".svg") { "image/svg+xml" } else { "image/png" };
                out.push_str("](data:");
                out.push_str(mime);
                out.push_str(";base64,");
                out.push_str(&base64(&bytes));
                out.push(')');
            }
            Err(_) => {
                out.push_str(KEY);
                out.push_str(name);
                out.push(')');
            }
        }
        rest = &after[end + 1..];
    }
    out.push_str(rest);
    out
}

fn base64(bytes: &[u8]) -> String {
    const ABC: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                s.push(ABC[((n >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}
