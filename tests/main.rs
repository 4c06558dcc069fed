//! Whole-system tests.

// RTA2, the display layer: screens and palettes in indexed PNGs, dithering, the window
// under Xvfb, the terminal's ANSI text, the example display outside rta2, rta2 ⊥ rta1.
mod display;
