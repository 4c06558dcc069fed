//! Chapter 2, exercise ①: soft shadows with the thesis model. A lamp with a radius
//! casts a hard shadow under `--model thesis`, because the model asks
//! [`Context::for_each_lamp`] for a shadow ray to the lamp's centre. The context also
//! offers [`Context::for_each_lamp_area`], which sends each sample's shadow ray to a
//! random point of the lamp's sphere (Cook's distributed ray tracing, thesis §3.6.6):
//! a model that asks it instead sees, averaged over a pixel's samples, the fraction of
//! the lamp in view — a penumbra.

use rta1::illum::terms::{ambient, lambert};
use rta1::illum::thesis::Thesis;
use rta1::illum::IlluminationModel;
use rta1::scene::material::Surface;
use rta1::scene::SurfaceHit;
use rta1::trace::Context;
use rta1::Rgb;

/// The thesis model whose diffuse surfaces (type 0) see lamps with a radius as area
/// lights; every other surface type is the thesis model's.
#[derive(Clone, Copy, Debug, Default)]
pub struct SoftThesis {
    /// The thesis model's constants, and the model for the other surface types.
    pub base: Thesis,
}

impl IlluminationModel for SoftThesis {
    fn shade(&self, hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
        if hit.surface != Surface::Diffuse {
            return self.base.shade(hit, ctx);
        }
        let n = hit.facing_normal();
        let mut i = ambient(n, self.base.k1, self.base.k2, ctx.scene().ambient, hit.colour);
        ctx.for_each_lamp_area(hit, |light| i += lambert(&light, n, hit.colour));
        i
    }
}
