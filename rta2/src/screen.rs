//! The screens the thesis ran on (appendix A), as profiles: resolution, how many colours
//! can be shown at once, and how many intensity levels a palette entry has per channel.
//!
//! | profile      | machine                          | resolution | at once | levels per channel |
//! |--------------|----------------------------------|------------|---------|--------------------|
//! | `vga`        | IBM PS/2, MCGA/VGA               | 320 × 200  | 256     | 64 (6-bit DAC)     |
//! | `pcrt`       | IBM PC RT model 25, graPHIGS     | 1024 × 1024| 128     | 16                 |
//! | `sparc`      | Sun SPARCstation 1, pixrect      | 1152 × 900 | 256     | 256                |
//! | `sparc-grey` | the same, 256 grey tones         | 1152 × 900 | 256     | 256, R = G = B     |
//! | `truecolor`  | today's screen: no palette       | 640 × 480  | all     | 256                |
//!
//! The thesis complains of the PC RT's banding (16 levels) and of the stair steps at
//! 320 × 200; both come back with these profiles.

/// A screen profile.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Screen {
    /// The profile's name (one of [`NAMES`]).
    pub name: &'static str,
    /// Default image width.
    pub width: u32,
    /// Default image height.
    pub height: u32,
    /// How many colours the screen shows at once: the palette size. `None`: no
    /// palette, every pixel keeps its own 8-bit colour.
    pub colours: Option<u32>,
    /// Intensity levels per channel a palette entry can take (64 for a 6-bit DAC).
    pub levels: u32,
    /// The screen shows only grey tones.
    pub grey: bool,
    /// One line about the machine.
    pub about: &'static str,
}

/// The profile names, in the order `--help` lists them.
pub const NAMES: &[&str] = &["vga", "pcrt", "sparc", "sparc-grey", "truecolor"];

impl Default for Screen {
    fn default() -> Screen {
        Screen::truecolor()
    }
}

impl Screen {
    /// The profile called `name`, or `None` (the known names are [`NAMES`]).
    pub fn by_name(name: &str) -> Option<Screen> {
        let s = |name, width, height, colours, levels, grey, about| Screen {
            name,
            width,
            height,
            colours,
            levels,
            grey,
            about,
        };
        Some(match name {
            "vga" => s(
                "vga",
                320,
                200,
                Some(256),
                64,
                false,
                "IBM PS/2 MCGA/VGA: 256 of 262,144 colours",
            ),
            "pcrt" => s(
                "pcrt",
                1024,
                1024,
                Some(128),
                16,
                false,
                "IBM PC RT model 25: 128 colours, 16 levels",
            ),
            "sparc" => s(
                "sparc",
                1152,
                900,
                Some(256),
                256,
                false,
                "Sun SPARCstation 1: 256 of 16.7 M colours",
            ),
            "sparc-grey" => s(
                "sparc-grey",
                1152,
                900,
                Some(256),
                256,
                true,
                "Sun SPARCstation 1: 256 grey tones",
            ),
            "truecolor" => s(
                "truecolor",
                640,
                480,
                None,
                256,
                false,
                "no palette: 8 bits per channel per pixel",
            ),
            _ => return None,
        })
    }

    /// Today's screen, the default: no palette.
    pub fn truecolor() -> Screen {
        Screen {
            name: "truecolor",
            width: 640,
            height: 480,
            colours: None,
            levels: 256,
            grey: false,
            about: "",
        }
    }

    /// The 8-bit code a palette entry at `level` (0 ..= `levels − 1`) is stored as:
    /// `round(255 · level / (levels − 1))`, how a 6-bit VGA DAC value reads back in 8 bits.
    pub fn level_code(&self, level: u32) -> u8 {
        let top = self.levels.max(2) - 1;
        ((level.min(top) * 255 + top / 2) / top) as u8
    }

    /// The code of the level nearest to the 8-bit-scale value `v`.
    pub fn snap(&self, v: f32) -> u8 {
        let top = (self.levels.max(2) - 1) as f32;
        let level = (v.clamp(0.0, 255.0) / 255.0 * top).round() as u32;
        self.level_code(level)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_name_has_a_profile_and_back() {
        for name in NAMES {
            assert_eq!(Screen::by_name(name).map(|s| s.name), Some(*name));
        }
        assert_eq!(Screen::by_name("ega"), None);
        assert_eq!(
            Screen::by_name("truecolor").map(|s| s.colours),
            Some(Screen::truecolor().colours)
        );
    }

    #[test]
    fn vga_levels_are_the_six_bit_dac_values() {
        let vga = Screen::by_name("vga").unwrap_or_else(Screen::truecolor);
        let codes: Vec<u8> = (0..64).map(|l| vga.level_code(l)).collect();
        assert_eq!(codes[0], 0);
        assert_eq!(codes[1], 4); // 255 / 63 = 4.05
        assert_eq!(codes[63], 255);
        let mut distinct = codes.clone();
        distinct.dedup();
        assert_eq!(distinct.len(), 64);
        assert_eq!(vga.snap(130.0), vga.level_code(32)); // 130 / 255 · 63 = 32.1
    }
}
