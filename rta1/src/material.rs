//! Surface types of the `.rta` format (thesis §4.2, §4.4).

use crate::Rgb;

/// How a surface responds to light: the thesis's surface type `t`.
///
/// | t | variant | meaning |
/// |---|---|---|
/// | 0 | [`Diffuse`](Surface::Diffuse) | ideal diffuse |
/// | 1 | [`Mirror`](Surface::Mirror) | ideal mirror, specular only |
/// | 2 | [`Highlight`](Surface::Highlight) | diffuse with highlights from the lamps ("brillos") |
/// | 3 | [`Mixed`](Surface::Mixed) | `ks`·specular + `kd`·diffuse, `ks + kd = 1` |
/// | 4 | [`Transparent`](Surface::Transparent) | transparent, with a refractive index |
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Surface {
    /// Type 0.
    #[default]
    Diffuse,
    /// Type 1.
    Mirror,
    /// Type 2.
    Highlight,
    /// Type 3: weights of the specular and diffuse parts.
    Mixed {
        /// Specular weight.
        ks: f64,
        /// Diffuse weight.
        kd: f64,
    },
    /// Type 4: refractive index of the material (the outside is air, index 1).
    Transparent {
        /// Refractive index, > 0.
        ior: f64,
    },
}

impl Surface {
    /// The `.rta` type number.
    pub fn type_number(&self) -> u8 {
        match self {
            Surface::Diffuse => 0,
            Surface::Mirror => 1,
            Surface::Highlight => 2,
            Surface::Mixed { .. } => 3,
            Surface::Transparent { .. } => 4,
        }
    }

    /// True when the surface sends a mirror ray in the thesis model.
    pub fn reflects(&self) -> bool {
        matches!(self, Surface::Mirror | Surface::Mixed { .. } | Surface::Transparent { .. })
    }

    /// True when light passes through the surface.
    pub fn is_transparent(&self) -> bool {
        matches!(self, Surface::Transparent { .. })
    }
}

/// A surface type with its colour `C`, components in [0, 1].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Material {
    /// The surface colour `C`.
    pub colour: Rgb,
    /// The surface type.
    pub surface: Surface,
    /// Trowbridge–Reitz (GGX) roughness α of the physical interpretation (the
    /// `pathtrace` model, [`crate::illum::pathtrace`]): 0 keeps the type's own
    /// default (smooth mirror and glass, α = 0.2 for the type 2 coat); > 0 makes a
    /// type 1 a rough conductor, a type 4 a rough (translucent) dielectric.
    pub roughness: f64,
}
