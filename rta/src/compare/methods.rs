//! `rta compare --aa`: antialiasing methods as rows beside the models.
//!
//! ```text
//! none       one ray through each pixel's centre (the thesis's image, figure 1.2)
//! adaptive   Whitted's adaptive supersampling, POV-Ray's +AM2 +A0.3 +R3
//! cone       Amanatides' cone tracing, one cone per pixel
//! jitter:N   N stratified jittered samples per pixel (what --spp N does)
//! ```
//!
//! Each method is resolved once into the render [`Settings`] it changes; a row of the
//! table and a point of the plots is one (model, method, run).

use crate::render::Settings;
use rta1::trace::adaptive::Adaptive;

/// One value of `rta compare --aa`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AaMethod {
    /// One sample per pixel.
    None,
    /// Adaptive supersampling with POV-Ray's defaults.
    Adaptive,
    /// Cone tracing, one cone per pixel.
    Cone,
    /// `N` stratified samples per pixel.
    Jitter(u32),
}

/// The largest `N` of `jitter:N`: as `--spp`.
pub const MAX_JITTER: u32 = 65536;

/// Parses one `--aa` value (clap calls it for each comma-separated item).
pub fn parse(s: &str) -> Result<AaMethod, String> {
    let bad = || {
        format!("expected none, adaptive, cone or jitter:N (N from 1 to {MAX_JITTER}), found {s:?}")
    };
    match s {
        "none" => Ok(AaMethod::None),
        "adaptive" => Ok(AaMethod::Adaptive),
        "cone" => Ok(AaMethod::Cone),
        _ => {
            let n = s.strip_prefix("jitter:").ok_or_else(bad)?;
            match n.parse::<u32>() {
                Ok(n) if (1..=MAX_JITTER).contains(&n) => Ok(AaMethod::Jitter(n)),
                _ => Err(bad()),
            }
        }
    }
}

impl AaMethod {
    /// The name as `--aa` spells it: the table's and the legend's label.
    pub fn label(&self) -> String {
        match self {
            AaMethod::None => "none".to_owned(),
            AaMethod::Adaptive => "adaptive".to_owned(),
            AaMethod::Cone => "cone".to_owned(),
            AaMethod::Jitter(n) => format!("jitter:{n}"),
        }
    }

    /// The label as a file name part (no colon, which some file systems refuse).
    pub fn stem(&self) -> String {
        self.label().replace(':', "")
    }

    /// The samples per pixel the method asks for (1 for the methods that choose their
    /// own rays).
    pub fn spp(&self) -> u32 {
        match self {
            AaMethod::Jitter(n) => *n,
            _ => 1,
        }
    }

    /// `s` with this method's antialiasing.
    pub fn apply(&self, s: Settings) -> Settings {
        let mut s = Settings { spp: self.spp(), adaptive: None, ..s };
        match self {
            AaMethod::Adaptive => s.adaptive = Some(Adaptive::default()),
            AaMethod::Cone => s.cone = Some(rta1::trace::cone::Cone::default()),
            AaMethod::None | AaMethod::Jitter(_) => {}
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_and_bad_ones_are_refused_word_for_word() {
        assert_eq!(parse("jitter:16"), Ok(AaMethod::Jitter(16)));
        assert_eq!(parse("cone").map(|m| m.label()), Ok("cone".to_owned()));
        assert_eq!(AaMethod::Jitter(4).stem(), "jitter4");
        for bad in ["jitter:0", "jitter", "jitter:x", "Cone", ""] {
            assert_eq!(
                parse(bad),
                Err(format!(
                    "expected none, adaptive, cone or jitter:N (N from 1 to 65536), found {bad:?}"
                ))
            );
        }
    }
}
