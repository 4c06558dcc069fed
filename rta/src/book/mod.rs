//! # The walkthrough — *El recorrido*
//!
//! A teaching walkthrough of rta, one chapter per thesis module, in English ([`en`]) and
//! in Spanish ([`es`]), the language of the thesis. Every ` ```rust ` block in the
//! chapters is a doctest, and every program they mention (`rta/examples/`) is built and
//! run by `cargo test` (`tests/book.rs`), so nothing here can silently rot.
//!
//! The chapters are Markdown files under `rta/src/book/{en,es}/`; `rta/build.rs` embeds
//! the figures of `rta/src/book/figures/` into them, and
//! `cargo run --release --example figures -- rta/src/book/figures` regenerates those.
//!
//! | | English | Español |
//! |---|---|---|
//! | 0 | [Preface](en::ch0_preface) | [Prólogo](es::cap0_prologo) |
//! | — | [Glossary and map](en::glossary) | [Glosario y mapa](es::glosario) |
//! | 1 | [RTA: the main program](en::ch1_rta) | [RTA: el programa principal](es::cap1_rta) |
//! | 2 | [RTA1: rays and illumination](en::ch2_rta1) | [RTA1: rayos e iluminación](es::cap2_rta1) |
//! | 3 | [RTA2: display and storage](en::ch3_rta2) | [RTA2: despliegue y almacenamiento](es::cap3_rta2) |
//! | 4 | [The thesis's figures](en::ch4_figures) | [Las figuras de la tesis](es::cap4_figuras) |
//! | — | [Solutions to the exercises](solutions) | [Soluciones](solutions) |

pub mod solutions;

/// The walkthrough in English.
pub mod en {
    #[doc = include_str!(concat!(env!("OUT_DIR"), "/book/en/00_preface.md"))]
    pub mod ch0_preface {}
    #[doc = include_str!(concat!(env!("OUT_DIR"), "/book/en/00_glossary.md"))]
    pub mod glossary {}
    #[doc = include_str!(concat!(env!("OUT_DIR"), "/book/en/01_rta.md"))]
    pub mod ch1_rta {}
    #[doc = include_str!(concat!(env!("OUT_DIR"), "/book/en/02_rta1.md"))]
    pub mod ch2_rta1 {}
    #[doc = include_str!(concat!(env!("OUT_DIR"), "/book/en/03_rta2.md"))]
    pub mod ch3_rta2 {}
    #[doc = include_str!(concat!(env!("OUT_DIR"), "/book/en/04_figures.md"))]
    pub mod ch4_figures {}
}

/// El recorrido en español.
pub mod es {
    #[doc = include_str!(concat!(env!("OUT_DIR"), "/book/es/00_preface.md"))]
    pub mod cap0_prologo {}
    #[doc = include_str!(concat!(env!("OUT_DIR"), "/book/es/00_glossary.md"))]
    pub mod glosario {}
    #[doc = include_str!(concat!(env!("OUT_DIR"), "/book/es/01_rta.md"))]
    pub mod cap1_rta {}
    #[doc = include_str!(concat!(env!("OUT_DIR"), "/book/es/02_rta1.md"))]
    pub mod cap2_rta1 {}
    #[doc = include_str!(concat!(env!("OUT_DIR"), "/book/es/03_rta2.md"))]
    pub mod cap3_rta2 {}
    #[doc = include_str!(concat!(env!("OUT_DIR"), "/book/es/04_figures.md"))]
    pub mod cap4_figuras {}
}
