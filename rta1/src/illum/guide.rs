//! # Changing the illumination model
//!
//! The thesis's last chapter does what this system is for: it takes the model of §4.3 —
//! ambient, diffuse, the lamps' highlights and mirror reflection — and adds
//! *transmission*, so that glass can be rendered (§4.4). This chapter does the same with
//! the [`IlluminationModel`](super::IlluminationModel) trait. Everything below is
//! compiled and run by `cargo test`.
//!
//! ## 1. The base model
//!
//! A model is a type with one method, `shade`: given the hit (point, normal, incoming
//! direction, colour `C`, surface type) and a [`Context`](crate::trace::Context), return
//! the light leaving the point towards the viewer. The context does everything that is
//! not the model's formula: it traces secondary rays, casts shadow rays and knows the
//! scene. Here is the base model of §4.3, written with the shared [`terms`](super::terms):
//!
//! ```text
//! I = [(N·ZENITH + k1) k2] IA C + Kd Σn Sn [ (1 − Bn) (LPn·N)/|LPn|² C + Bn ] In + Ks Iref C
//! ```
//!
//! ```
//! use rta1::illum::terms::{ambient, in_highlight, lambert, mirror};
//! use rta1::illum::IlluminationModel;
//! use rta1::scene::material::Surface;
//! use rta1::scene::SurfaceHit;
//! use rta1::trace::Context;
//! use rta1::Rgb;
//!
//! /// The thesis's model of §4.3: no transmission yet.
//! pub struct Base;
//!
//! impl IlluminationModel for Base {
//!     fn shade(&self, hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
//!         let n = hit.facing_normal();
//!         let c = hit.colour;
//!         // The weights of the procedures each surface type has: Kd, highlights, Ks.
//!         let (kd, highlights, ks) = match hit.surface {
//!             Surface::Diffuse => (1.0, false, 0.0),
//!             Surface::Mirror => (0.0, false, 1.0),
//!             Surface::Highlight => (1.0, true, 0.0),
//!             Surface::Mixed { ks, kd } => (kd, false, ks),
//!             Surface::Transparent { .. } => (0.0, true, 0.1),
//!         };
//!         let mut i = if kd > 0.0 { ambient(n, 1.0, 0.5, ctx.scene().ambient, c) } else { Rgb::ZERO };
//!         let r = hit.reflected();
//!         let cos13 = 13f64.to_radians().cos();
//!         ctx.for_each_lamp(hit, |light| {
//!             if highlights && in_highlight(light.dir, r, cos13) {
//!                 i += light.shadow * light.intensity; // Bn = 1
//!             } else {
//!                 i += kd * lambert(&light, n, c); // (1 − Bn) · Lambert
//!             }
//!         });
//!         if ks > 0.0 {
//!             i += ks * mirror(hit, ctx) * c; // only reflecting surfaces trace a ray
//!         }
//!         i
//!     }
//! }
//! # fn main() {}
//! ```
//!
//! ## 2. Adding transmission (§4.4)
//!
//! The thesis's three steps:
//!
//! 1. *Primitives get a refractive index.* That is the `.rta` surface type 4,
//!    [`Surface::Transparent { ior }`](crate::scene::material::Surface::Transparent).
//! 2. *Add `Kt Itra C`*, with `Itra` traced along Snell's direction
//!    `T = η I + (η cos θi − √(1 + η² (cos² θi − 1))) N`, and the mirror direction under
//!    total internal reflection. [`terms::transmitted`](super::terms::transmitted) is
//!    exactly that: it finds whether the ray enters or leaves, bends it and asks the
//!    context to trace it.
//! 3. *Shadows must let light through transparent objects.* Nothing to do in the
//!    model: the tracer's shadow function
//!    ([`Scene::transmittance`](crate::scene::Scene::transmittance)) filters a lamp's
//!    light by the colour of the glass it crosses, whenever the scene has glass.
//!
//! So the new model is the base one plus one term. It wraps the base model rather than
//! copying it — a model can call another model's `shade`:
//!
//! ```
//! # use rta1::illum::terms::{ambient, in_highlight, lambert, mirror};
//! use rta1::illum::terms::transmitted;
//! use rta1::illum::IlluminationModel;
//! use rta1::scene::material::{Material, Surface};
//! use rta1::scene::SurfaceHit;
//! use rta1::trace::Context;
//! use rta1::Rgb;
//! # pub struct Base;
//! # impl IlluminationModel for Base {
//! #     fn shade(&self, hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
//! #         let n = hit.facing_normal();
//! #         let c = hit.colour;
//! #         let (kd, highlights, ks) = match hit.surface {
//! #             Surface::Diffuse => (1.0, false, 0.0),
//! #             Surface::Mirror => (0.0, false, 1.0),
//! #             Surface::Highlight => (1.0, true, 0.0),
//! #             Surface::Mixed { ks, kd } => (kd, false, ks),
//! #             Surface::Transparent { .. } => (0.0, true, 0.1),
//! #         };
//! #         let mut i = if kd > 0.0 { ambient(n, 1.0, 0.5, ctx.scene().ambient, c) } else { Rgb::ZERO };
//! #         let r = hit.reflected();
//! #         let cos13 = 13f64.to_radians().cos();
//! #         ctx.for_each_lamp(hit, |light| {
//! #             if highlights && in_highlight(light.dir, r, cos13) {
//! #                 i += light.shadow * light.intensity;
//! #             } else {
//! #                 i += kd * lambert(&light, n, c);
//! #             }
//! #         });
//! #         if ks > 0.0 {
//! #             i += ks * mirror(hit, ctx) * c;
//! #         }
//! #         i
//! #     }
//! # }
//!
//! /// §4.4: the base model plus `Kt Itra C` on transparent surfaces.
//! pub struct WithTransmission {
//!     /// The model being extended.
//!     pub base: Base,
//!     /// Weight of the transmitted light, `Kt` (the base gives glass Ks = 0.1).
//!     pub kt: f64,
//! }
//!
//! impl IlluminationModel for WithTransmission {
//!     fn shade(&self, hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
//!         let mut i = self.base.shade(hit, ctx);
//!         if let Surface::Transparent { ior } = hit.surface {
//!             i += self.kt * transmitted(hit, ior, ctx) * hit.colour;
//!         }
//!         i
//!     }
//! }
//!
//! // ## 3. Trying it
//! //
//! // A glass ball in front of a red ball, seen through the middle pixel of a 9 × 9 image.
//! use rta1::camera::Camera;
//! use rta1::primitives::quadric::Sphere;
//! use rta1::primitives::Primitive;
//! use rta1::scene::{Lamp, Object, Scene};
//! use rta1::trace::{Frame, RayCounts, Tracer};
//! use rta1::DVec3;
//!
//! let ball = |x: f64, y: f64, r: f64, colour: Rgb, surface: Surface| Object {
//!     shape: Primitive::Sphere(Sphere { centre: DVec3::new(x, y, 1.0), radius: r }),
//!     material: Material { colour, surface, ..Material::default() },
//!     ..Default::default()
//! };
//! let scene = Scene {
//!     camera: Camera::thesis(DVec3::new(0.0, -6.0, 1.0), DVec3::Y, 1.0),
//!     objects: vec![
//!         ball(0.0, 0.0, 1.0, Rgb::new(0.95, 0.95, 1.0), Surface::Transparent { ior: 1.5 }),
//!         ball(0.0, 6.0, 2.5, Rgb::new(0.9, 0.1, 0.1), Surface::Diffuse),
//!     ],
//!     lamps: vec![Lamp { position: DVec3::new(0.0, -6.0, 5.0), colour: Rgb::splat(60.0), radius: 0.0 }],
//!     ambient: Rgb::splat(0.3),
//!     ..Default::default()
//! };
//! let centre = |model: &dyn IlluminationModel, counts: &mut RayCounts| {
//!     Tracer::new(&scene, model, 5).pixel(4, 4, Frame { width: 9, height: 9, spp: 1, seed: 0 }, counts)
//! };
//! let (mut before, mut after) = (RayCounts::default(), RayCounts::default());
//! let base = centre(&Base, &mut before);
//! let glass = centre(&WithTransmission { base: Base, kt: 0.9 }, &mut after);
//!
//! // The base model shows only the glass's faint reflection; with transmission the red
//! // ball shows through, and rays were refracted to find it.
//! assert_eq!(before.refraction, 0);
//! assert!(after.refraction >= 2, "in and out of the glass: {after:?}");
//! assert!(glass.x > base.x + 0.1, "base {base}, with transmission {glass}");
//! assert!(glass.x > 2.0 * glass.y, "the red ball is seen through the glass: {glass}");
//! ```
//!
//! ## 4. Making it selectable
//!
//! To offer the new model to `rta render --model`, give it a file in `rta1/src/illum/`
//! opening with its formula and thesis section, and declare its registry entry there,
//! beside its code:
//!
//! ```text
//! pub const ENTRY: ModelEntry = ModelEntry {
//!     name: "with-transmission",
//!     section: "§4.4",
//!     description: "the base model of §4.3 plus transmission",
//!     create: || Box::new(WithTransmission::default()),
//! };
//! ```
//!
//! Then name the file once in `illum/mod.rs`: `pub mod with_transmission;` and
//! `with_transmission::ENTRY,` in [`MODELS`](super::MODELS) — the two lines that
//! say where `rta models` lists it. Nothing else changes: `--model`, `rta models`, the
//! TOML `model` key and `--surface-model` all read the table.
//!
//! The test `every_registered_model_renders_the_default_scene_differently` in
//! `tests/models.rs` will then render it. A model can also live outside this crate
//! altogether and be handed to the tracer directly, as `rta/examples/07_new_model.rs`
//! does. (The `thesis` model in [`thesis`](super::thesis) is this chapter's
//! `WithTransmission`, written as one procedure per term.)
//!
//! ## 5. Reading material parameters
//!
//! A scene file may give a material explicit model parameters (`kd`, `shininess`,
//! `roughness`, … — [`crate::scene::material::KEYS`]); every hit carries them in
//! [`SurfaceHit::params`](crate::scene::SurfaceHit::params), `None` where the material
//! says nothing. A model reads those it has and keeps its own default for the rest, and
//! says which it reads with [`material_keys`](super::IlluminationModel::material_keys),
//! so that `rta models --params` lists them and a scene giving another key to an
//! object of this model gets a warning:
//!
//! ```
//! # use rta1::illum::IlluminationModel;
//! # use rta1::scene::SurfaceHit;
//! # use rta1::trace::Context;
//! # use rta1::Rgb;
//! /// A flat colour, `kd` of it (default 1).
//! struct Flat;
//!
//! impl IlluminationModel for Flat {
//!     fn shade(&self, hit: &SurfaceHit, _ctx: &mut Context<'_>) -> Rgb {
//!         hit.params.kd.unwrap_or(1.0) * hit.colour
//!     }
//!
//!     fn material_keys(&self) -> &'static [&'static str] {
//!         &["kd"]
//!     }
//! }
//! # assert_eq!(Flat.material_keys(), ["kd"]);
//! ```
//!
//! ## 6. Naming the terms
//!
//! `rta inspect` shows, at every hit, the terms of the model with their values, and
//! `rta render --aov` stores each lighting layer of them as an image. A model names a
//! term by passing its value through the [`Terms`](crate::trace::record::Terms) its
//! context lends it, which returns the value unchanged (without a record, a render, each
//! call is one branch), and declares the layers it uses. A model that names nothing still
//! renders and is still inspected: what it returns shows as one term, `unattributed`.
//!
//! ```
//! # use rta1::illum::IlluminationModel;
//! # use rta1::scene::SurfaceHit;
//! # use rta1::trace::record::Layer;
//! # use rta1::trace::Context;
//! # use rta1::Rgb;
//! /// Ambient light plus Lambert's term from each lamp.
//! struct Named;
//!
//! impl IlluminationModel for Named {
//!     fn shade(&self, hit: &SurfaceHit, ctx: &mut Context<'_>) -> Rgb {
//!         let t = ctx.terms();
//!         let n = hit.facing_normal();
//!         let mut i = t.add(Layer::Ambient, "ambient", ctx.scene().ambient * hit.colour);
//!         ctx.for_each_lamp(hit, |light| {
//!             let d = rta1::illum::terms::lambert(&light, n, hit.colour);
//!             i += t.lamp(Layer::Diffuse, "diffuse", light.index, d);
//!         });
//!         i
//!     }
//!
//!     fn layers(&self) -> &'static [Layer] {
//!         &[Layer::Ambient, Layer::Diffuse]
//!     }
//! }
//! # assert_eq!(Named.layers().len(), 2);
//! ```
