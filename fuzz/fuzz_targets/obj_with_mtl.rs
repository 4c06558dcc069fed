//! Fuzz target: an OBJ file and its MTL library together (split at the first NUL byte),
//! read by `rta::fuzzing::parse_obj_with_mtl` and framed. Any bytes give a scene or an
//! error naming one of the two files, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Err(e) = rta::fuzzing::parse_obj_with_mtl(data) {
        let msg = e.to_string();
        assert!(
            msg.starts_with("fuzz.obj") || msg.starts_with("fuzz.mtl:"),
            "error does not name the file: {msg}"
        );
        assert_eq!(e.exit_code(), 2, "bad input must exit with 2: {msg}");
    }
});
