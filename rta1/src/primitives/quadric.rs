//! The thesis's primitives: sphere, axis-aligned ellipsoid and infinite cylinder.
//!
//! Thesis §4.3.5: every primitive is a quadric `a(x−x0)² + b(y−y0)² + c(z−z0)² + d = 0`;
//! substituting the ray `o + t·d` gives a quadratic in `t`, and the smallest positive root
//! is the hit. §4.3.6: the normal is the normalized gradient
//! `(2a(x−x0), 2b(y−y0), 2c(z−z0))`.
//!
//! All three reduce to one computation, [`unit_roots`]: the roots of `|f + t·d|² = r²`.
//! A sphere uses `f = o − c`; an ellipsoid divides `f` and `d` by its radii and uses
//! `r = 1`; a cylinder along z drops the z components. The textbook form
//! `b² − 4ac` cancels catastrophically for small or distant spheres and grazing rays,
//! so the discriminant is computed from the ray's perpendicular distance to the centre
//! and the roots with the stable (`q`) form (Haines, Günther, Akenine-Möller, Ray Tracing
//! Gems ch. 7; the hard cases S1–S5 test it).
//!
//! Hit points are then projected back onto the surface, which leaves an error of a few
//! ULPs of the centre's and the radius's magnitude; that bound travels with the hit
//! (see [`crate::ray`]).

use super::{nearest, Shape, SurfacePoint};
use crate::ray::{point_error, Ray};
use crate::trace::accel::bvh::Aabb;
use glam::DVec3;

/// True when the ray `f + t·d` (`f`: origin minus centre) certainly has no hit with
/// `t > 0` in the ball of radius `r`: it starts outside and moves away from the centre,
/// or its line passes outside the ball.
///
/// This is the cheap test most rays stop at (most rays miss most primitives): three dot
/// products and no square root or division. It is *conservative*: it says "miss" only
/// with a margin far above its own rounding and that of [`unit_roots`] — a relative
/// 1e-9 on `r²` (beyond `fl ≈ r` rounding) and 1e-10·|f|² on the squared distance of
/// the line (against the absolute error of a few ULPs of `|f|²` in both computations) —
/// so whenever it answers true, [`unit_roots`] would have found no positive root
/// either, and images are unchanged to the bit. Anything else (NaN included) falls
/// through to the exact computation.
///
/// Why the first clause is exact: outside (`|f| > r`, so `c > 0`) and `b = f·d > 0`
/// make both `q/a` and `c/q` negative. The second: `|f|²|d|² − (f·d)² = |d|²·l²`,
/// Lagrange's identity, with `l` the line's distance from the centre.
#[inline]
fn misses_ball(f: DVec3, d: DVec3, r: f64) -> bool {
    misses_ball_parts([f.x, f.y, f.z], [d.x, d.y, d.z], ball_r2(r))
}

/// The widened squared radius [`misses_ball`] compares against.
#[inline]
pub(crate) fn ball_r2(r: f64) -> f64 {
    r * r * (1.0 + 1e-9)
}

/// [`misses_ball`] on components, with `r2` from [`ball_r2`]: the one formula, run by
/// each primitive's `intersect` and by [`crate::trace::accel::light_buffer::BoundingBalls`]'s loop over
/// every primitive — the same operations in the same order, so the same answer to the
/// bit.
///
/// Without branches: both clauses are computed and combined with `|` (`&` inside the
/// first). Which clause decides depends on where the ray passes, which the processor
/// cannot predict; a mispredicted branch costs more than the three products it would
/// skip (measured: the branch-free form renders `pcrt` ~20 % faster).
#[inline(always)]
pub(crate) fn misses_ball_parts(f: [f64; 3], d: [f64; 3], r2: f64) -> bool {
    // The dot products in glam's order: (x·x + y·y) + z·z.
    let b = f[0] * d[0] + f[1] * d[1] + f[2] * d[2];
    let ff = f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
    let a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    let away = (ff > r2) & (b > 0.0);
    away | (ff * a - b * b > a * r2 + 1e-10 * ff * a)
}

/// Roots of `|f + t·d|² = r²`, nearest first.
///
/// With `a = d·d` and `b = f·d`, the textbook discriminant `b² − a(f·f − r²)` equals
/// `a(r² − |l|²)`, where `l = f − (b/a)·d` is the perpendicular from the centre to the
/// ray's line; it is evaluated as `a(r − |l|)(r + |l|)`, which keeps its relative
/// accuracy when the ray passes far from the centre or grazes the surface. The roots
/// are `q/a` and `c/q` with `q = −(b + sign(b)·√disc)`, which never subtracts two
/// nearly equal numbers. Returns `None` for a parallel (`a = 0`) or non-finite ray.
pub fn unit_roots(f: DVec3, d: DVec3, r: f64) -> Option<(f64, f64)> {
    let a = d.dot(d);
    if !(a > 0.0) || !a.is_finite() {
        return None;
    }
    let b = f.dot(d);
    let l = (f - (b / a) * d).length();
    let disc = a * ((r - l) * (r + l));
    if !(disc >= 0.0) {
        return None;
    }
    let fl = f.length();
    let c = (fl - r) * (fl + r);
    let q = -(b + b.signum() * disc.sqrt());
    if q == 0.0 {
        // Only when b = 0 and disc = 0: the line touches the surface at t = 0.
        return Some((0.0, 0.0));
    }
    let (t0, t1) = (c / q, q / a);
    Some(if t0 <= t1 { (t0, t1) } else { (t1, t0) })
}

/// A sphere (thesis: `a = b = c = 1`, `d = −r²`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Centre.
    pub centre: DVec3,
    /// Radius, > 0.
    pub radius: f64,
}

impl Shape for Sphere {
    fn bounds(&self) -> Option<Aabb> {
        Some(Aabb { min: self.centre - self.radius, max: self.centre + self.radius }.padded())
    }

    fn roots(&self, ray: &Ray) -> Option<(f64, f64)> {
        unit_roots(ray.origin - self.centre, ray.dir, self.radius)
    }

    #[inline]
    fn intersect(&self, ray: &Ray, t_max: f64) -> Option<f64> {
        if misses_ball(ray.origin - self.centre, ray.dir, self.radius) {
            return None;
        }
        nearest(self.roots(ray)?, t_max)
    }

    fn surface_at(&self, p: DVec3) -> SurfacePoint {
        let q = p - self.centre;
        let normal = q.normalize_or(DVec3::Z);
        SurfacePoint {
            point: self.centre + normal * self.radius,
            normal,
            err: point_error(self.centre, self.radius),
        }
    }

    fn contains(&self, p: DVec3) -> bool {
        (p - self.centre).length_squared() < self.radius * self.radius
    }

    fn volume(&self) -> f64 {
        4.0 / 3.0 * std::f64::consts::PI * self.radius.powi(3)
    }
}

/// An ellipsoid with axes along x, y and z (thesis: `a = 1/rx²`, `b = 1/ry²`, `c = 1/rz²`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ellipsoid {
    /// Centre.
    pub centre: DVec3,
    /// Semi-axes along x, y, z; each > 0.
    pub radii: DVec3,
}

impl Shape for Ellipsoid {
    fn bounds(&self) -> Option<Aabb> {
        Some(Aabb { min: self.centre - self.radii, max: self.centre + self.radii }.padded())
    }

    fn roots(&self, ray: &Ray) -> Option<(f64, f64)> {
        unit_roots((ray.origin - self.centre) / self.radii, ray.dir / self.radii, 1.0)
    }

    /// First the ball around the largest semi-axis (no division by the radii). Its
    /// margin covers [`unit_roots`]' error in the scaled space as long as the axes
    /// differ by less than 10⁴ : 1; flatter ellipsoids always take the exact path.
    #[inline]
    fn intersect(&self, ray: &Ray, t_max: f64) -> Option<f64> {
        let big = self.radii.max_element();
        if big <= 1e4 * self.radii.min_element()
            && misses_ball(ray.origin - self.centre, ray.dir, big)
        {
            return None;
        }
        nearest(self.roots(ray)?, t_max)
    }

    fn surface_at(&self, p: DVec3) -> SurfacePoint {
        // Project in the space where the ellipsoid is the unit sphere; the gradient
        // there, divided once more by the radii, is the normal (inverse transpose).
        let q = ((p - self.centre) / self.radii).normalize_or(DVec3::Z);
        SurfacePoint {
            point: self.centre + q * self.radii,
            normal: (q / self.radii).normalize_or(DVec3::Z),
            err: point_error(self.centre, self.radii.max_element()),
        }
    }

    fn contains(&self, p: DVec3) -> bool {
        ((p - self.centre) / self.radii).length_squared() < 1.0
    }

    fn volume(&self) -> f64 {
        4.0 / 3.0 * std::f64::consts::PI * self.radii.x * self.radii.y * self.radii.z
    }
}

/// A cylinder of infinite length along z through `centre` (thesis: `c = 0`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder {
    /// A point on the axis; only x and y matter.
    pub centre: DVec3,
    /// Radius, > 0.
    pub radius: f64,
}

impl Shape for Cylinder {
    fn roots(&self, ray: &Ray) -> Option<(f64, f64)> {
        let xy = DVec3::new(1.0, 1.0, 0.0);
        unit_roots((ray.origin - self.centre) * xy, ray.dir * xy, self.radius)
    }

    /// The same test as a sphere's, on the projection onto the xy plane.
    #[inline]
    fn intersect(&self, ray: &Ray, t_max: f64) -> Option<f64> {
        let xy = DVec3::new(1.0, 1.0, 0.0);
        let (f, d) = ((ray.origin - self.centre) * xy, ray.dir * xy);
        if misses_ball(f, d, self.radius) {
            return None;
        }
        nearest(unit_roots(f, d, self.radius)?, t_max)
    }

    fn surface_at(&self, p: DVec3) -> SurfacePoint {
        // Only x and y are projected: an error in z moves the point along the surface.
        let q = DVec3::new(p.x - self.centre.x, p.y - self.centre.y, 0.0);
        let normal = q.normalize_or(DVec3::X);
        let on = self.centre.truncate() + normal.truncate() * self.radius;
        SurfacePoint {
            point: DVec3::new(on.x, on.y, p.z),
            normal,
            err: point_error(self.centre * DVec3::new(1.0, 1.0, 0.0), self.radius),
        }
    }

    fn contains(&self, p: DVec3) -> bool {
        (p - self.centre).truncate().length_squared() < self.radius * self.radius
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ray_through_the_centre_of_a_sphere_hits_at_distance_minus_radius() {
        let s = Sphere { centre: DVec3::new(0.0, 0.0, 10.0), radius: 2.0 };
        let r = Ray::new(DVec3::ZERO, DVec3::Z);
        assert_eq!(s.roots(&r), Some((8.0, 12.0)));
        assert_eq!(s.intersect(&r, f64::INFINITY), Some(8.0));
    }

    #[test]
    fn a_ray_from_inside_returns_the_far_root() {
        let s = Sphere { centre: DVec3::ZERO, radius: 1.0 };
        let r = Ray::new(DVec3::new(0.25, 0.0, 0.0), DVec3::X);
        assert_eq!(s.intersect(&r, f64::INFINITY), Some(0.75));
    }

    #[test]
    fn a_ray_parallel_to_the_cylinder_axis_never_hits_its_side() {
        let c = Cylinder { centre: DVec3::ZERO, radius: 1.0 };
        assert_eq!(c.roots(&Ray::new(DVec3::new(0.5, 0.0, -3.0), DVec3::Z)), None);
        assert_eq!(c.roots(&Ray::new(DVec3::new(5.0, 0.0, -3.0), -DVec3::Z)), None);
    }

    #[test]
    fn the_ellipsoid_normal_is_the_normalized_gradient() {
        let e = Ellipsoid { centre: DVec3::ZERO, radii: DVec3::new(2.0, 1.0, 1.0) };
        let p = DVec3::new(2.0f64.sqrt(), 0.5f64.sqrt(), 0.0);
        let sp = e.surface_at(p);
        let grad = DVec3::new(2.0 * p.x / 4.0, 2.0 * p.y, 0.0).normalize();
        assert!((sp.normal - grad).length() < 1e-15);
    }

    #[test]
    fn non_finite_rays_miss() {
        let s = Sphere { centre: DVec3::ZERO, radius: 1.0 };
        let r = Ray { origin: DVec3::new(f64::NAN, 0.0, 0.0), dir: DVec3::X };
        assert_eq!(s.roots(&r), None);
        let r = Ray { origin: DVec3::new(-5.0, 0.0, 0.0), dir: DVec3::ZERO };
        assert_eq!(s.roots(&r), None);
    }

    /// The quick rejection in `intersect` never changes an answer: on rays that miss
    /// widely, graze within 1e-12 of the surface on either side, start on or near the
    /// surface, and come from far away, `intersect` equals the exact `roots` path.
    #[test]
    fn the_quick_rejection_agrees_with_the_exact_roots() {
        let mut rng = crate::sampling::Rng::for_pixel(3, 4);
        let mut u = || rng.next_f64() * 2.0 - 1.0;
        let shapes: Vec<Box<dyn Shape>> = vec![
            Box::new(Sphere { centre: DVec3::new(0.3, -0.2, 1.1), radius: 0.7 }),
            Box::new(Sphere { centre: DVec3::new(1e4, 0.0, 0.0), radius: 1e-2 }),
            Box::new(Ellipsoid {
                centre: DVec3::new(-1.0, 2.0, 0.5),
                radii: DVec3::new(1.5, 0.4, 0.8),
            }),
            Box::new(Cylinder { centre: DVec3::new(0.5, 0.5, 0.0), radius: 0.6 }),
        ];
        let centres = [
            DVec3::new(0.3, -0.2, 1.1),
            DVec3::new(1e4, 0.0, 0.0),
            DVec3::new(-1.0, 2.0, 0.5),
            DVec3::new(0.5, 0.5, 0.0),
        ];
        let radii = [0.7, 1e-2, 1.5, 0.6];
        let (mut hits, mut misses) = (0, 0);
        for (k, s) in shapes.iter().enumerate() {
            for n in 0..20_000 {
                let scale = [1.0, 10.0, 1e3][n % 3];
                let origin = DVec3::new(u(), u(), u()) * scale;
                let dir = match n % 4 {
                    // Aimed to pass the centre at a distance of r·(1 ± tiny): grazing.
                    0 | 1 => {
                        let to = centres[k] - origin;
                        let side = to.cross(DVec3::new(u(), u(), u())).normalize_or(DVec3::X);
                        let miss = radii[k]
                            * (1.0 + [1e-12, -1e-12, 1e-7, -1e-7][n % 4 + (n / 4) % 2 * 2]);
                        to + side * miss
                    }
                    _ => DVec3::new(u(), u(), u()),
                };
                let ray = Ray::new(origin, dir);
                for t_max in [f64::INFINITY, 1.0] {
                    let exact = s.roots(&ray).and_then(|r| nearest(r, t_max));
                    assert_eq!(s.intersect(&ray, t_max), exact, "shape {k}, ray {ray:?}");
                    if exact.is_some() {
                        hits += 1
                    } else {
                        misses += 1
                    }
                }
                // From a point on the surface, outwards and inwards.
                if let Some((t0, _)) = s.roots(&ray) {
                    let p = ray.at(t0);
                    let sp = s.surface_at(p);
                    for d in [dir, -dir] {
                        let r = Ray::spawn(sp.point, sp.normal, sp.err, d.normalize());
                        assert_eq!(
                            s.intersect(&r, f64::INFINITY),
                            s.roots(&r).and_then(|x| nearest(x, f64::INFINITY))
                        );
                    }
                }
            }
        }
        assert!(hits > 1000 && misses > 1000, "both cases exercised: {hits} hits, {misses} misses");
    }
}
