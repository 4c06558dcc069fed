//! # Appendix — solutions to the exercises — *Soluciones a los ejercicios*
//!
//! The chapters pose the exercises and grade them ① (a few lines, using what the
//! chapter showed), ② (a new piece: a model, a display, a primitive) and ③ (a change
//! across the system). Their reference solutions live here, out of the chapters' text,
//! so a reader sees the question before the answer; `tests/book.rs` checks every one
//! (`cargo test --release -p rta-tests -- book::`).
//!
//! Los capítulos plantean los ejercicios; sus soluciones de referencia están aquí, fuera
//! del texto, y `tests/book.rs` comprueba cada una.
//!
//! | chapter | exercise | grade | solution |
//! |---|---|---|---|
//! | 0 | the rays of a render | ① | [`ray_counts`] |
//! | 1 | a scene file that points at its error | ① | [`scene_error`] |
//! | 1 | splitting a frame | ② | [`split_frame`] |
//! | 2 | Romney's attenuation | ① | [`romney`] |
//! | 2 | soft shadows with the thesis model | ① | [`soft_shadows`] |
//! | 2 | a new primitive: the cone | ② | [`cone`] |
//! | 3 | Floyd–Steinberg by hand | ① | [`dither_by_hand`] |
//! | 3 | a grey screen | ② | [`grey_screen`] |
//! | 4 | Snell's window | ① | [`snell_window`] |
//! | 4 | the path of one ray | ② | [`ray_path`] |

pub mod cone;
pub mod dither_by_hand;
pub mod grey_screen;
pub mod ray_counts;
pub mod ray_path;
pub mod romney;
pub mod scene_error;
pub mod snell_window;
pub mod soft_shadows;
pub mod split_frame;
