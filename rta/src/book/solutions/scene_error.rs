//! Chapter 1, exercise ①: predict what the loader says of a scene whose only sphere
//! lacks its surface type, then check.
//!
//! The file is a stream of numbers: line breaks mean nothing to the loader. So the
//! sphere's line reads position, colour and radius, and the surface type is taken from
//! the next number, the lamp count `1` on line 8: a mirror. The lamp line then reads as
//! the number of lamps (4), the first lamp's position (−5, 6, 80) and colour
//! (80, 80, 0), and its radius meets the end of the file:
//!
//! ```text
//! nosurface.rta:10:1: expected lamp radius (a number), found end of file
//! ```
//!
//! (exit status 2). An error is reported where the stream stops making sense, which can
//! be lines after the mistake: the message says what the loader was reading there.

/// A one-sphere scene whose sphere has no surface type.
pub const SCENE: &str =
    "0 -6 1\n0 1 0\n1.5\n0\n0\n1\n0 0 1  0.9 0.2 0.15  1\n1\n4 -5 6  80 80 80  0\n";

/// What the loader says of [`SCENE`]: the message and the exit code.
pub fn message() -> (String, i32) {
    match crate::scene::rta_file::parse("nosurface.rta", SCENE) {
        Ok(_) => (String::from("parsed"), 0),
        Err(e) => (e.to_string(), i32::from(e.exit_code())),
    }
}
