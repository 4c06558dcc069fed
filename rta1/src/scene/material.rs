//! Surface types of the `.rta` format (thesis §4.2, §4.4).

use crate::illum::microfacet::Distribution;
use crate::texture::Texture;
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
    /// Explicit model parameters (none for `.rta` scenes).
    pub params: Params,
    /// A solid texture replacing the colour `C` by the pattern's colour at each hit
    /// point: `C` is its colour at 0 ([`crate::texture`]). None for `.rta` scenes.
    pub texture: Option<Texture>,
}

impl Material {
    /// The surface colour at the hit point `local`, in the object's space: `C`, or the
    /// texture's colour there.
    pub fn colour_at(&self, local: glam::DVec3) -> Rgb {
        match &self.texture {
            None => self.colour,
            Some(t) => t.colour_at(self.colour, local),
        }
    }
}

/// Explicit parameters for illumination models beyond the thesis's, as scene files
/// (TOML, MTL, glTF) give them. Every field is optional: a model uses those it declares
/// ([`IlluminationModel::material_keys`](crate::illum::IlluminationModel::material_keys))
/// and its own defaults for the rest; a material without any renders as its surface
/// type alone. Every hit carries its material's ([`SurfaceHit::params`](crate::scene::SurfaceHit::params)).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Params {
    /// Diffuse weight `kd`.
    pub kd: Option<f64>,
    /// Specular weight `ks`.
    pub ks: Option<f64>,
    /// Phong exponent `n` (shininess).
    pub shininess: Option<f64>,
    /// Microfacet roughness `m` (RMS slope) of the microfacet models' D. The `pathtrace`
    /// model reads it as the α of its physical interpretation, of the distribution
    /// `distribution` (GGX when none): unset keeps the type's own default (smooth mirror
    /// and glass, α = 0.2 for the type 2 coat); > 0 makes a type 1 a rough conductor, a
    /// type 4 a rough (translucent) dielectric.
    pub roughness: Option<f64>,
    /// Microfacet distribution `D`.
    pub distribution: Option<Distribution>,
    /// Refractive index `η`.
    pub ior: Option<f64>,
    /// Reflectance at normal incidence `F0`, per channel.
    pub f0: Option<Rgb>,
    /// Absorption per unit length inside the material, per channel.
    pub absorption: Option<Rgb>,
    /// Real part η of a conductor's complex refractive index, per channel.
    pub eta: Option<Rgb>,
    /// Extinction coefficient k of a conductor's complex refractive index, per channel.
    pub k: Option<Rgb>,
    /// Emitted light, per channel.
    pub emission: Option<Rgb>,
}

/// The names of the [`Params`] fields, as scene files spell the keys, in field order.
pub const KEYS: &[&str] = &[
    "kd",
    "ks",
    "shininess",
    "roughness",
    "distribution",
    "ior",
    "f0",
    "absorption",
    "eta",
    "k",
    "emission",
];

impl Params {
    /// No parameter given: what the floor, lamps and lights carry.
    pub const NONE: Params = Params {
        kd: None,
        ks: None,
        shininess: None,
        roughness: None,
        distribution: None,
        ior: None,
        f0: None,
        absorption: None,
        eta: None,
        k: None,
        emission: None,
    };

    /// The keys ([`KEYS`]) this material gives, in field order.
    pub fn given(&self) -> Vec<&'static str> {
        let set = [
            self.kd.is_some(),
            self.ks.is_some(),
            self.shininess.is_some(),
            self.roughness.is_some(),
            self.distribution.is_some(),
            self.ior.is_some(),
            self.f0.is_some(),
            self.absorption.is_some(),
            self.eta.is_some(),
            self.k.is_some(),
            self.emission.is_some(),
        ];
        KEYS.iter().zip(set).filter(|(_, s)| *s).map(|(k, _)| *k).collect()
    }
}
