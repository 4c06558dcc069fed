//! Fuzz target: the whole path from bytes to pixels for TOML scenes — parse a `.toml`
//! scene, render a tiny image with every registered model — checking that no pixel is
//! NaN or infinite. (Mesh objects need files, so here they are errors.)
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(images) = rta::fuzzing::load_and_render("fuzz.toml", data) {
        for img in images {
            assert!(img.pixels.iter().flatten().all(|v| v.is_finite()), "a non-finite pixel");
        }
    }
});
