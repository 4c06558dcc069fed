//! Fuzz target: the `.toml` loader through `rta::scene::load_bytes`. Any bytes give a
//! scene or an error, never a panic; an error always names the input and exits with 2.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Err(e) = rta::fuzzing::parse_scene("fuzz.toml", data) {
        let msg = e.to_string();
        assert!(msg.starts_with("fuzz.toml:"), "error does not name the file: {msg}");
        assert_eq!(e.exit_code(), 2, "bad input must exit with 2: {msg}");
    }
});
