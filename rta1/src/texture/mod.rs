//! Procedural solid textures: a colour as a function of the point in the object's space.
//!
//! [`noise`] holds Perlin's improved noise and turbulence, the ground of the patterns.
pub mod noise;
