//! Chapter 4, exercise ①: Snell's window. Water's index is 1.33, so light inside it
//! stops leaving at the critical angle `asin(1/1.33) ≈ 48.75°`. Below that angle a ray
//! from under the surface leaves, bent away from the normal; beyond it the surface is a
//! perfect mirror, and an underwater observer sees the scene under water reflected.
//! The whole sky above is squeezed into a cone of half-angle 48.75° overhead.

use rta1::optics::{critical_angle, refract};
use rta1::DVec3;

/// The critical angle of water (1.33) to air, in degrees.
pub fn critical_angle_of_water() -> f64 {
    critical_angle(1.33, 1.0).to_degrees()
}

/// Whether a ray travelling up (+y) inside water at `degrees` from the normal leaves it.
pub fn leaves_water(degrees: f64) -> Option<DVec3> {
    let th = degrees.to_radians();
    // The surface normal facing the ray (which travels up) points down.
    refract(DVec3::new(th.sin(), th.cos(), 0.0), -DVec3::Y, 1.33)
}
