//! Fuzz target: rta's MTL reader (`rta::scene::mtl::parse`). Any bytes give materials
//! or an error naming the file and a line, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Err(e) = rta::fuzzing::parse_mtl(data) {
        let msg = e.to_string();
        assert!(msg.starts_with("fuzz.mtl:"), "error does not name the file and line: {msg}");
        assert_eq!(e.exit_code(), 2, "bad input must exit with 2: {msg}");
    }
});
