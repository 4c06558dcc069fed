//! Chapter 2, exercise ①: Romney's atmospheric attenuation `1/d^x` (thesis §3.5.2) on
//! diffuse surfaces, the thesis model everywhere else.
//!
//! [`LampLight`] carries `dist2 = |LP|²`, and [`lambert`] divides by it; scaling the
//! lamp's intensity by `|LP|² / |LP|^x` leaves `(LP̂·N)/|LP|^x` and changes nothing
//! else. With `x = 2` the model is the thesis model bit for bit; with `x = 1` a floor
//! point straight below a lamp at height `h` receives `IA·C + In·C/h` (the thesis model:
//! `In·C/h²`), so the floor far from the lamp is lit more evenly.

use rta1::illum::terms::{ambient, lambert};
use rta1::illum::thesis::Thesis;
use rta1::illum::IlluminationModel;
use rta1::scene::material::Surface;
use rta1::scene::SurfaceHit;
use rta1::trace::{Context, LampLight};
use rta1::Rgb;

/// The thesis model with `1/|LP|^x` in place of `1/|LP|²` on type-0 surfaces.
#[derive(Clone, Copy, Debug, Default)]
pub struct Romney {
    /// The exponent `x`.
    pub x: f64,
    /// The model for every other surface type, and the ambient constants.
    pub base: Thesis,
}

impl IlluminationModel for Romney {
    fn shade(&self, hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
        if hit.surface != Surface::Diffuse {
            return self.base.shade(hit, ctx);
        }
        let n = hit.facing_normal();
        let mut i = ambient(n, self.base.k1, self.base.k2, ctx.scene().ambient, hit.colour);
        ctx.for_each_lamp(hit, |light| {
            // lambert divides by |LP|²; scale by |LP|² / |LP|^x to leave 1/|LP|^x.
            let scale =
                if self.x == 2.0 { 1.0 } else { light.dist2 / light.dist2.sqrt().powf(self.x) };
            i += lambert(&LampLight { intensity: light.intensity * scale, ..light }, n, hit.colour);
        });
        i
    }
}
