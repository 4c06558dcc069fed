//! Cone tracing: Amanatides (1984, "Ray Tracing with Cones", SIGGRAPH '84, §2–§4). One
//! cone per pixel instead of rays; what it meets is a list of partial coverages.
//!
//! ```text
//! cone(pixel): apex the eye, axis through the pixel's centre, half-angle α with
//!              2π(1 − cos α) = the pixel's solid angle (its footprint as a disc)
//! fragments  = every primitive the cone meets, with the fraction f of the cone's
//!              cross-section it covers (coverage.rs) and a direction aimed at its
//!              covered part, nearest first; at most `fragments` of them are kept
//! colour     = Σᵢ fᵢ · Πⱼ<ᵢ (1 − fⱼ) · shade(aimᵢ)  +  Πᵢ (1 − fᵢ) · behind
//!              (Amanatides' fraction list: coverages taken as uncorrelated)
//! shadow cone towards a lamp of radius r at distance d (α = asin(r/d)), spheres
//! between: S = Πᵢ (1 − Ω(α, βᵢ, θᵢ) / 2π(1 − cos α)), a transparent sphere passing
//!              its colour on its share: 1 − f + f·C
//! ```
//!
//! Exact coverages: a sphere is a cap of the sphere of directions (the cap–cap overlap
//! in solid angle); the floor z = 0 is cut by its horizon and its checker edges,
//! straight lines in the cone's cross-section, and each square's share is a disc–polygon
//! area; the squares beyond the 64 nearest (towards the horizon, where they shrink
//! below the cone) count as the mean of the two colours; an infinite cylinder is the
//! strip between the two planes through the eye tangent to it. Each fragment is shaded
//! by the model through the normal tracer, with one ray aimed at its covered part
//! (the floor: one per colour, the squares' own colours kept), so reflections,
//! refraction and shadows are the tracer's. Behind the last fragment is the sky along
//! the axis; when the list overflows, the ray along the axis.
//!
//! Falls back to rays (the pixel's `--spp` samples, counted in `--stats`): the pixels
//! whose cone meets a primitive other than a sphere, the floor or an infinite cylinder
//! (ellipsoids, planes, finite cylinders, meshes: by their bounding sphere), or where
//! two primitives interpenetrate inside the cone (a sphere or cylinder cut by the floor,
//! intersecting spheres: the depth order is not one order there); every pixel when the
//! camera is not a pinhole perspective one, when something moves, or the scene has
//! area lights. Shadow cones fall back to the shadow ray when a primitive other than a
//! sphere, or the floor, could block the lamp's cap. Not done: the widening of
//! reflected and refracted cones by curvature and gloss (Amanatides §5); secondary rays
//! are the tracer's rays.
//!
//! A pixel's colour is a function of the pixel alone (its shading rays draw from a
//! sampler seeded by the render seed and the pixel's index): the same bits for any
//! split into threads, tiles or crops.
//!
//! Performance: a cone meets the objects of the camera's candidate lists of its pixel's
//! neighbourhood (the light buffers' per-block lists; every object on the frame's
//! border), each tested by its exact coverage; the floor's checker squares, up to 64 per
//! cone, are clipped against the disc, with fast paths for one square and for two split by
//! one edge. Most of a cone's time is that arithmetic (`atan2` of the disc–polygon arcs),
//! not its rays.

pub mod coverage;

use super::{finite_or_counted, Context, Frame, RayCounts, Sample, ShadowCache, Tracer};
use crate::camera::{Camera, Projection};
use crate::primitives::quadric::{Cylinder, Sphere};
use crate::primitives::{Primitive, Shape};
use crate::ray::Ray;
use crate::sampling::sobol::PathSampler;
use crate::scene::{HitId, Lamp, SurfaceHit};
use crate::Rgb;
use coverage::P2;
use glam::DVec3;

/// The settings of cone tracing (`--aa cone`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Cone {
    /// The most fragments (partial occluders) kept per cone, nearest first: Amanatides'
    /// fraction list. Up to [`MAX_FRAGMENTS`].
    pub fragments: usize,
    /// Shadow cones towards lamps with a radius: the fraction of the lamp in view (a
    /// penumbra) instead of one shadow ray to its centre.
    pub shadows: bool,
}

/// The longest fraction list.
pub const MAX_FRAGMENTS: usize = 64;

/// The most checker squares a cone's footprint is cut into; farther squares count as
/// the mean of the two colours.
const MAX_SQUARES: i64 = 64;

impl Default for Cone {
    /// Eight fragments, shadow cones on.
    fn default() -> Cone {
        Cone { fragments: 8, shadows: true }
    }
}

/// A cone: apex, unit axis, half-angle, and an orthonormal basis of its cross-section.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelCone {
    /// The apex (the eye, or a shaded point).
    pub apex: DVec3,
    /// Unit axis.
    pub axis: DVec3,
    /// Half-angle in radians.
    pub half_angle: f64,
    u: DVec3,
    v: DVec3,
}

impl PixelCone {
    /// The cone of half-angle `half_angle` about the unit `axis` from `apex`.
    pub fn new(apex: DVec3, axis: DVec3, half_angle: f64) -> PixelCone {
        let axis = axis.normalize();
        let helper = if axis.x.abs() < 0.6 { DVec3::X } else { DVec3::Y };
        let u = axis.cross(helper).normalize();
        let v = axis.cross(u);
        PixelCone { apex, axis, half_angle, u, v }
    }

    /// The cone of pixel centre `(px, py)` of an `nx × ny` image from a pinhole
    /// perspective camera: its solid angle is the pixel's, `(1/ny)² · cos φ / L²`
    /// (`L` the distance from the eye to the pixel on the image plane, `φ` its angle
    /// off the view axis).
    pub fn of_pixel(camera: &Camera, px: f64, py: f64, nx: u32, ny: u32) -> PixelCone {
        let d = camera.ray(px, py, nx, ny).dir;
        let l = d.length();
        let side = 1.0 / f64::from(ny);
        let omega = side * side * camera.focal / (l * l * l);
        let half_angle = 2.0 * (omega / (4.0 * std::f64::consts::PI)).sqrt().min(1.0).asin();
        PixelCone::new(camera.eye, d / l, half_angle)
    }

    /// The radius of the cross-section at unit distance: `tan α`.
    pub fn radius(&self) -> f64 {
        self.half_angle.tan()
    }

    /// The direction through cross-section point `p` (unit).
    pub fn direction(&self, p: P2) -> DVec3 {
        (self.axis + p.0 * self.u + p.1 * self.v).normalize()
    }

    /// A direction of the cone from `(s, t)` in [0, 1)², uniform in solid angle: the
    /// disc filter, as supersampled in the tests.
    pub fn sample(&self, s: f64, t: f64) -> DVec3 {
        crate::sampling::warps::uniform_cone(self.axis, self.half_angle.cos(), (s, t))
    }

    /// The line `n · p ≤ c` of the cross-section where the plane through the apex
    /// with normal `normal` has `normal · d ≤ 0`.
    fn half_plane(&self, normal: DVec3) -> (P2, f64) {
        ((normal.dot(self.u), normal.dot(self.v)), -normal.dot(self.axis))
    }

    /// The angle between the axis and the unit `dir`.
    fn angle_to(&self, dir: DVec3) -> f64 {
        self.axis.cross(dir).length().atan2(self.axis.dot(dir))
    }
}

/// What a primitive covers of a cone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cover {
    /// Nothing.
    Miss,
    /// The fraction `fraction` of the cone, and a unit direction into that part.
    Part {
        /// Covered fraction, in (0, 1].
        fraction: f64,
        /// A direction from the apex into the covered part.
        aim: DVec3,
    },
    /// Not computed exactly (the apex inside, say): the caller falls back to rays.
    Unsupported,
}

/// The sphere's coverage: the overlap of the cone's cap with the sphere's, exact.
pub fn sphere_cover(cone: &PixelCone, s: &Sphere) -> Cover {
    let to = s.centre - cone.apex;
    let dist = to.length();
    if !(dist > s.radius) {
        return Cover::Unsupported;
    }
    let dir = to / dist;
    let beta = (s.radius / dist).asin();
    let theta = cone.angle_to(dir);
    let alpha = cone.half_angle;
    if theta >= alpha + beta {
        return Cover::Miss;
    }
    let fraction = coverage::cap_fraction(alpha, beta, theta);
    if fraction <= 0.0 {
        return Cover::Miss;
    }
    // The middle of the covered arc on the great circle through the two centres.
    let side = dir - cone.axis * cone.axis.dot(dir);
    let w = if side.length() > 1e-300 { side.normalize() } else { cone.u };
    let phi = 0.5 * ((theta - beta).max(-alpha) + (theta + beta).min(alpha));
    Cover::Part { fraction, aim: phi.cos() * cone.axis + phi.sin() * w }
}

/// The infinite cylinder's coverage: the cone's disc between the two planes through
/// the apex tangent to the cylinder, exact (a disc–polygon area in the cross-section).
pub fn cylinder_cover(cone: &PixelCone, c: &Cylinder) -> Cover {
    let e = cone.apex;
    let (wx, wy) = (c.centre.x - e.x, c.centre.y - e.y);
    let d = wx.hypot(wy);
    if !(d > c.radius) {
        return Cover::Unsupported;
    }
    // The two planes meet along the vertical through the apex: it must lie outside
    // the cone (with room), so that they cut the disc as two lines of one strip.
    if cone.angle_to(DVec3::Z).min(cone.angle_to(-DVec3::Z)) <= 2.0 * cone.half_angle + 1e-3 {
        return Cover::Unsupported;
    }
    let w = (wx / d, wy / d);
    let gamma = (c.radius / d).asin();
    let (cg, sg) = (gamma.cos(), gamma.sin());
    let tp = (cg * w.0 - sg * w.1, cg * w.1 + sg * w.0);
    let tm = (cg * w.0 + sg * w.1, cg * w.1 - sg * w.0);
    // Inside: anticlockwise of t₋ and clockwise of t₊ (as seen from above), i.e.
    // n₁·d ≥ 0 and n₂·d ≥ 0; as `normal · d ≤ 0` half-planes, the normals negated.
    let n1 = DVec3::new(tm.1, -tm.0, 0.0);
    let n2 = DVec3::new(-tp.1, tp.0, 0.0);
    let r = cone.radius();
    let mut poly = coverage::circumscribed(16, 2.0 * r);
    for n in [n1, n2] {
        let (nn, cc) = cone.half_plane(n);
        poly = coverage::clip(&poly, nn, cc);
    }
    let area = coverage::disc_polygon(&poly, r);
    let fraction = (area / (std::f64::consts::PI * r * r)).clamp(0.0, 1.0);
    if fraction <= 0.0 || poly.len() < 3 {
        return Cover::Miss;
    }
    let mut inner = coverage::circumscribed(16, r);
    for n in [n1, n2] {
        let (nn, cc) = cone.half_plane(n);
        inner = coverage::clip(&inner, nn, cc);
    }
    let aim =
        if inner.len() >= 3 { coverage::vertex_mean(&inner) } else { coverage::vertex_mean(&poly) };
    Cover::Part { fraction, aim: cone.direction(aim) }
}

/// One colour's share of the floor in a cone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FloorPiece {
    /// Fraction of the cone.
    pub fraction: f64,
    /// A direction into it (on a square of its colour, or towards the far field).
    pub aim: DVec3,
    /// Which colour: 1, 2, or 0 for the far field's mean of the two.
    pub colour: u8,
}

/// The floor z = 0 in a cone: its pieces (one per checker colour and the far field),
/// and the outline of the near footprint on the floor (for the junction tests), or
/// `None` when the apex lies on the floor.
pub fn floor_cover(cone: &PixelCone) -> Option<(Vec<FloorPiece>, Vec<P2>)> {
    let e = cone.apex;
    if e.z == 0.0 || !e.z.is_finite() {
        return None;
    }
    let s = e.z.signum();
    let h = e.z.abs();
    let r = cone.radius();
    let disc = std::f64::consts::PI * r * r;
    // The floor side of the horizon: s·d_z < 0, d = axis + x u + y v.
    let (n, c) = cone.half_plane(DVec3::new(0.0, 0.0, s));
    // Axial depth L ≤ far: s·d_z ≤ −h/far.
    let near = |far: f64| {
        let mut p = coverage::circumscribed(16, r);
        p = coverage::clip(&p, n, c - h / far);
        p
    };
    let onto_floor = |p: P2| {
        let d = cone.axis + p.0 * cone.u + p.1 * cone.v;
        let t = -e.z / d.z;
        (e.x + t * d.x, e.y + t * d.y)
    };
    // The disc beyond the horizon line n·p = c (at distance c/|n| from the centre) is sky.
    let nl = n.0.hypot(n.1);
    let floor_area = disc
        * if nl > 0.0 {
            1.0 - coverage::segment(c / nl, r)
        } else if c > 0.0 {
            1.0
        } else {
            0.0
        };
    if floor_area <= 0.0 {
        return Some((Vec::new(), Vec::new()));
    }
    // The farthest axial depth whose footprint holds at most MAX_SQUARES squares.
    let mut far = 1e6 * h.max(1.0);
    let mut squares = None;
    let mut footprint = Vec::new();
    for k in 0..80 {
        let p = near(far);
        if p.len() < 3 {
            break;
        }
        let pts: Vec<P2> = p.iter().map(|&q| onto_floor(q)).collect();
        if k == 0 {
            footprint = pts.clone();
        }
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for q in &pts {
            x0 = x0.min(q.0);
            x1 = x1.max(q.0);
            y0 = y0.min(q.1);
            y1 = y1.max(q.1);
        }
        let (kx0, kx1, ky0, ky1) =
            (x0.floor() as i64, x1.floor() as i64, y0.floor() as i64, y1.floor() as i64);
        if k == 0 && kx0 == kx1 && ky0 == ky1 && floor_area >= disc {
            // The whole cone on one square (the 16-gon holding the disc maps into it):
            // one piece, aimed along the axis.
            let odd = (kx0 + ky0).rem_euclid(2) == 1;
            let piece = FloorPiece { fraction: 1.0, aim: cone.axis, colour: 1 + u8::from(odd) };
            return Some((vec![piece], footprint));
        }
        if k == 0 && floor_area >= disc && (kx1 - kx0) + (ky1 - ky0) == 1 {
            // Two squares, split by the one checker line x = X (or y = Y) between them:
            // in the cross-section, the line of the plane through the apex and it.
            let (normal, first) = if kx1 > kx0 {
                let x = kx1 as f64;
                (DVec3::new(-e.z, 0.0, e.x - x), DVec3::new(x - 0.5, 0.5 * (y0 + y1), 0.0))
            } else {
                let y = ky1 as f64;
                (DVec3::new(0.0, -e.z, e.y - y), DVec3::new(0.5 * (x0 + x1), y - 0.5, 0.0))
            };
            let (nn, cc) = cone.half_plane(normal);
            let nl = nn.0.hypot(nn.1);
            if nl > 0.0 {
                let d = cc / nl;
                let m = (nn.0 / nl, nn.1 / nl);
                let inside = 1.0 - coverage::segment(d, r);
                let at = |t: f64| cone.direction((t * m.0, t * m.1));
                // Which square lies on the side normal · dir ≤ 0: the first one's?
                let first_in = normal.dot(first - e) <= 0.0;
                let parity = |kx: i64, ky: i64| 1 + u8::from((kx + ky).rem_euclid(2) == 1);
                let (c_first, c_second) = (parity(kx0, ky0), parity(kx1, ky1));
                let (c_in, c_out) =
                    if first_in { (c_first, c_second) } else { (c_second, c_first) };
                let mut pieces = Vec::with_capacity(2);
                if inside > 0.0 {
                    pieces.push(FloorPiece {
                        fraction: inside,
                        aim: at(0.5 * (d.min(r) - r)),
                        colour: c_in,
                    });
                }
                if inside < 1.0 {
                    pieces.push(FloorPiece {
                        fraction: 1.0 - inside,
                        aim: at(0.5 * (d.max(-r) + r)),
                        colour: c_out,
                    });
                }
                return Some((pieces, footprint));
            }
        }
        if (kx1 - kx0 + 1).saturating_mul(ky1 - ky0 + 1) <= MAX_SQUARES {
            squares = Some((kx0, kx1, ky0, ky1));
            break;
        }
        far *= 0.5;
    }
    // Each square: on the floor, cut to the points well in front of the apex (every
    // point of the cone is, by cos α ≥ ½ of its distance ≥ h), then into the cross-section.
    let mut sums = [(0.0, (0.0, 0.0)); 2];
    let mut near_area = 0.0;
    if let Some((kx0, kx1, ky0, ky1)) = squares {
        let (an, ac) = ((-cone.axis.x, -cone.axis.y), -0.25 * h - cone.axis.dot(e));
        for ky in ky0..=ky1 {
            for kx in kx0..=kx1 {
                let (x, y) = (kx as f64, ky as f64);
                let square = [(x, y), (x + 1.0, y), (x + 1.0, y + 1.0), (x, y + 1.0)];
                // (P − e)·axis ≥ h/4, as −axis_xy · P ≤ −h/4 − (−e)·axis with P_z = 0.
                let front = coverage::clip(&square, an, ac);
                if front.len() < 3 {
                    continue;
                }
                let g: Vec<P2> = front
                    .iter()
                    .map(|&(px, py)| {
                        let q = DVec3::new(px, py, 0.0) - e;
                        let k = q.dot(cone.axis);
                        (q.dot(cone.u) / k, q.dot(cone.v) / k)
                    })
                    .collect();
                // Squares wholly outside the disc's bounding square cover nothing.
                if g.iter().all(|p| p.0 > r)
                    || g.iter().all(|p| p.0 < -r)
                    || g.iter().all(|p| p.1 > r)
                    || g.iter().all(|p| p.1 < -r)
                {
                    continue;
                }
                let g = coverage::clip(&g, n, c - h / far);
                let area = coverage::disc_polygon(&g, r);
                if area <= 0.0 {
                    continue;
                }
                // An aim into the square: the vertex mean of the square ∩ the disc's
                // bounding square (inside the square, and at most r√2 off the disc).
                let mut cut = g.clone();
                for (nn, cc) in
                    [((1.0, 0.0), r), ((-1.0, 0.0), r), ((0.0, 1.0), r), ((0.0, -1.0), r)]
                {
                    cut = coverage::clip(&cut, nn, cc);
                }
                let aim = if cut.len() >= 3 {
                    coverage::vertex_mean(&cut)
                } else {
                    coverage::vertex_mean(&g)
                };
                let odd = (kx + ky).rem_euclid(2) == 1;
                let slot = &mut sums[usize::from(odd)];
                slot.0 += area;
                slot.1 .0 += area * aim.0;
                slot.1 .1 += area * aim.1;
                near_area += area;
            }
        }
    }
    let mut pieces = Vec::new();
    for (k, (area, (ax, ay))) in sums.iter().enumerate() {
        if *area > 0.0 {
            pieces.push(FloorPiece {
                fraction: (area / disc).clamp(0.0, 1.0),
                aim: cone.direction((ax / area, ay / area)),
                colour: k as u8 + 1,
            });
        }
    }
    let far_area = floor_area - near_area;
    if far_area > 1e-12 * disc {
        // Towards the far field: the part of the disc's 16-gon beyond `far`, on the floor.
        let mut p = coverage::circumscribed(16, r);
        p = coverage::clip(&p, n, c);
        let beyond = if squares.is_some() {
            coverage::clip(&p, (-n.0, -n.1), -(c - h / far))
        } else {
            p.clone()
        };
        let aim = if beyond.len() >= 3 {
            coverage::vertex_mean(&beyond)
        } else {
            coverage::vertex_mean(&p)
        };
        pieces.push(FloorPiece {
            fraction: (far_area / disc).clamp(0.0, 1.0),
            aim: cone.direction(aim),
            colour: 0,
        });
    }
    Some((pieces, footprint))
}

/// Whether the circle of radius `radius` about `centre` on the floor crosses the
/// footprint polygon (so two primitives interpenetrate inside the cone).
fn circle_crosses(poly: &[P2], centre: P2, radius: f64) -> bool {
    if poly.len() < 3 || radius <= 0.0 {
        return false;
    }
    let dist = |p: P2| (p.0 - centre.0).hypot(p.1 - centre.1);
    let farthest = poly.iter().map(|&p| dist(p)).fold(0.0, f64::max);
    // The nearest point of the (convex) polygon: zero inside, else the nearest edge.
    let mut inside = true;
    let mut nearest = f64::INFINITY;
    let n = poly.len();
    let sign = {
        let a = coverage::polygon_area(poly);
        let mut s = 0.0;
        for k in 0..n {
            let (p, q) = (poly[k], poly[(k + 1) % n]);
            s += p.0 * q.1 - p.1 * q.0;
        }
        if a == 0.0 {
            1.0
        } else {
            s.signum()
        }
    };
    for k in 0..n {
        let (p, q) = (poly[k], poly[(k + 1) % n]);
        let (dx, dy) = (q.0 - p.0, q.1 - p.1);
        let cr = dx * (centre.1 - p.1) - dy * (centre.0 - p.0);
        if cr * sign < 0.0 {
            inside = false;
        }
        let len2 = dx * dx + dy * dy;
        let t = if len2 > 0.0 {
            (((centre.0 - p.0) * dx + (centre.1 - p.1) * dy) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        nearest = nearest.min(dist((p.0 + t * dx, p.1 + t * dy)));
    }
    let nearest = if inside { 0.0 } else { nearest };
    nearest <= radius && farthest >= radius
}

/// One entry of the fraction list: what covers which part of the cone, how far away.
struct Fragment {
    depth: f64,
    /// The order the primitives were met in, to break ties the same way every time.
    order: usize,
    fraction: f64,
    id: HitId,
    aim: DVec3,
    t: f64,
    /// For a floor piece: the colour to shade it with.
    colour: Option<Rgb>,
}

impl Tracer<'_> {
    /// Whether cone tracing can run at all: a pinhole perspective camera, nothing
    /// moving, no area lights (their surfaces are seen by rays only; spots have none,
    /// and emissive spheres are spheres).
    fn cones_apply(&self) -> bool {
        let camera = &self.scene.camera;
        matches!(camera.projection, Projection::Perspective)
            && camera.aperture == 0.0
            && !self.scene.has_motion()
            && self.scene.lights.iter().all(|l| matches!(l, crate::scene::lights::Light::Spot(_)))
    }

    /// The pixels of the block `(x, y, width, height)` of `frame` (row by row), each
    /// one cone (see the module doc) or, where the cone cannot be computed exactly, the
    /// pixel's `spp` rays. `counts` gets the rays and the two kinds of pixel.
    pub fn cone_block(
        &self,
        cone: &Cone,
        frame: Frame,
        block: (u32, u32, u32, u32),
        counts: &mut RayCounts,
        shadow_cache: &mut ShadowCache,
    ) -> Vec<Rgb> {
        let (x0, y0, w, h) = block;
        let apply = self.cones_apply();
        let mut out = Vec::with_capacity((w * h) as usize);
        for j in y0..y0 + h {
            for i in x0..x0 + w {
                let c = if apply {
                    self.cone_pixel(cone, i, j, frame, counts, shadow_cache)
                } else {
                    None
                };
                out.push(match c {
                    Some(c) => {
                        counts.cone_pixels += 1;
                        c
                    }
                    None => {
                        counts.cone_fallback += 1;
                        self.pixel_with(i, j, frame, counts, shadow_cache)
                    }
                });
            }
        }
        out
    }

    /// The objects pixel `(i, j)`'s cone can meet, in scene order: the union of the
    /// camera's candidate lists ([`LightBuffers::camera_candidates`]) of the blocks of
    /// the pixel's neighbours, since the cone's disc (radius 1/√π pixel) reaches past the
    /// pixel's square but not past its neighbours'; `None`: every object (and for the
    /// frame's border pixels, whose discs reach past it).
    ///
    /// [`LightBuffers::camera_candidates`]: crate::trace::accel::light_buffer::LightBuffers
    fn cone_candidates(&self, i: u32, j: u32, frame: Frame) -> Option<Vec<u32>> {
        let (w, h) = (frame.width, frame.height);
        // A border pixel's disc reaches past the frame, which no block covers.
        if i == 0 || j == 0 || i + 1 >= w || j + 1 >= h {
            return None;
        }
        let mut out: Vec<u32> = Vec::new();
        for (x, y) in [
            (i.saturating_sub(1), j.saturating_sub(1)),
            ((i + 1).min(w - 1), j.saturating_sub(1)),
            (i.saturating_sub(1), (j + 1).min(h - 1)),
            ((i + 1).min(w - 1), (j + 1).min(h - 1)),
        ] {
            out.extend_from_slice(
                self.index.light_buffers.camera_candidates(self.scene, x, y, w, h)?,
            );
        }
        out.sort_unstable();
        out.dedup();
        Some(out)
    }

    /// The fraction list of `cone` (nearest first), or `None` when it cannot be made.
    fn fragments(&self, cone: &PixelCone, candidates: Option<&[u32]>) -> Option<Vec<Fragment>> {
        let scene = self.scene;
        let mut list = Vec::new();
        let floor = match &scene.floor {
            Some(_) => floor_cover(cone),
            None => None,
        };
        let footprint = floor.as_ref().map(|f| f.1.clone()).unwrap_or_default();
        let on_floor = !footprint.is_empty();
        // Spheres and cylinders met, for the interpenetration tests.
        let mut met: Vec<&Primitive> = Vec::new();
        let push =
            |list: &mut Vec<Fragment>, shape: &dyn Shape, id: HitId, fraction: f64, aim: DVec3| {
                let ray = Ray::new(cone.apex, aim);
                if let Some((t0, t1)) = shape.roots(&ray) {
                    let t = if t0 > 0.0 { t0 } else { t1 };
                    if t > 0.0 {
                        let order = list.len();
                        list.push(Fragment { depth: t, order, fraction, id, aim, t, colour: None });
                    }
                }
            };
        let all: Vec<u32>;
        let indices = match candidates {
            Some(c) => c,
            None => {
                all = (0..scene.objects.len() as u32).collect();
                &all
            }
        };
        for &n in indices {
            let (n, o) = (n as usize, &scene.objects[n as usize]);
            let id = HitId::Object(n as u32);
            let cover = match &o.shape {
                Primitive::Sphere(s) => {
                    let cover = sphere_cover(cone, s);
                    if let Cover::Part { .. } = cover {
                        if on_floor && s.centre.z.abs() < s.radius {
                            let rr = (s.radius * s.radius - s.centre.z * s.centre.z).sqrt();
                            if circle_crosses(&footprint, (s.centre.x, s.centre.y), rr) {
                                return None;
                            }
                        }
                    }
                    cover
                }
                Primitive::Cylinder(c) => {
                    let cover = cylinder_cover(cone, c);
                    if let Cover::Part { .. } = cover {
                        if on_floor
                            && circle_crosses(&footprint, (c.centre.x, c.centre.y), c.radius)
                        {
                            return None;
                        }
                    }
                    cover
                }
                other => match other.bounds_in(&scene.meshes) {
                    None => return None,
                    Some(b) => {
                        let ball = Sphere {
                            centre: 0.5 * (b.min + b.max),
                            radius: 0.5 * (b.max - b.min).length(),
                        };
                        match sphere_cover(cone, &ball) {
                            Cover::Miss => Cover::Miss,
                            _ => return None,
                        }
                    }
                },
            };
            match cover {
                Cover::Miss => {}
                Cover::Unsupported => return None,
                Cover::Part { fraction, aim } => {
                    for m in &met {
                        if interpenetrate(m, &o.shape) {
                            return None;
                        }
                    }
                    met.push(&o.shape);
                    push(&mut list, o.shape.shape(), id, fraction, aim);
                }
            }
        }
        if self.plan.visible_lamps {
            for (n, l) in scene.lamps.iter().enumerate() {
                if l.radius > 0.0 {
                    let s = Sphere { centre: l.position, radius: l.radius };
                    match sphere_cover(cone, &s) {
                        Cover::Miss => {}
                        Cover::Unsupported => return None,
                        Cover::Part { fraction, aim } => {
                            push(&mut list, &s, HitId::Lamp(n as u32), fraction, aim)
                        }
                    }
                }
            }
        }
        if let (Some(f), Some((pieces, _))) = (&scene.floor, floor) {
            // The floor as one fragment per colour, at the depth of its largest piece.
            let depth = pieces
                .iter()
                .max_by(|a, b| a.fraction.total_cmp(&b.fraction))
                .map(|p| -cone.apex.z / p.aim.z)
                .unwrap_or(f64::INFINITY);
            for p in pieces {
                let t = -cone.apex.z / p.aim.z;
                if !(t > 0.0 && t.is_finite()) {
                    continue;
                }
                let colour = match p.colour {
                    1 => f.colour1,
                    2 => f.colour2,
                    _ => 0.5 * (f.colour1 + f.colour2),
                };
                let order = list.len();
                list.push(Fragment {
                    depth,
                    order,
                    fraction: p.fraction,
                    id: HitId::Floor,
                    aim: p.aim,
                    t,
                    colour: Some(colour),
                });
            }
        }
        list.sort_by(|a, b| a.depth.total_cmp(&b.depth).then(a.order.cmp(&b.order)));
        Some(list)
    }

    /// Pixel `(i, j)` by one cone, or `None` when it falls back to rays.
    fn cone_pixel(
        &self,
        cone: &Cone,
        i: u32,
        j: u32,
        frame: Frame,
        counts: &mut RayCounts,
        shadow_cache: &mut ShadowCache,
    ) -> Option<Rgb> {
        let camera = &self.scene.camera;
        let pc = PixelCone::of_pixel(
            camera,
            f64::from(i) + 0.5,
            f64::from(j) + 0.5,
            frame.width,
            frame.height,
        );
        let candidates = self.cone_candidates(i, j, frame);
        let list = self.fragments(&pc, candidates.as_deref())?;
        let index = u64::from(j) * u64::from(frame.width) + u64::from(i);
        let mut path = PathSampler::new(self.sampling, frame.seed ^ 0xC0E5_7A4C_E0F1_1A57, index);
        let mut remaining = 1.0;
        let mut colour = Rgb::ZERO;
        // Floor pieces share one entry of the list (they tile, not overlap, each other).
        let mut kept = 0usize;
        let mut last_floor = false;
        let mut floor_left = 1.0;
        let mut overflow = false;
        for (k, f) in list.iter().enumerate() {
            let is_floor = f.id == HitId::Floor;
            if !(is_floor && last_floor) {
                if kept == cone.fragments.clamp(1, MAX_FRAGMENTS) {
                    overflow = true;
                    break;
                }
                kept += 1;
                if is_floor {
                    floor_left = remaining;
                }
            }
            last_floor = is_floor;
            path.start(k as u32);
            let c = self.shade_fragment(f, &pc, &mut path, counts, shadow_cache);
            if is_floor {
                // The floor's pieces each take their share of what was left before it.
                colour += floor_left * f.fraction * c;
                remaining -= floor_left * f.fraction;
            } else {
                colour += remaining * f.fraction * c;
                remaining *= 1.0 - f.fraction;
            }
            if remaining <= 1e-12 {
                remaining = 0.0;
                break;
            }
        }
        if remaining > 0.0 {
            let behind = if overflow {
                path.start(list.len() as u32);
                let mut dropped = 0.0;
                let sample = Sample {
                    dropped: &mut dropped,
                    counts: &mut *counts,
                    sampler: &mut path,
                    shadow_cache: &mut *shadow_cache,
                    record: None,
                };
                let ray = Ray::new(pc.apex, pc.axis);
                Context::camera(self, sample, camera.shutter.0, None).radiance(&ray)
            } else {
                match &self.scene.environment {
                    Some(env) => env.colour(pc.axis),
                    None => self.scene.sky.colour(pc.axis),
                }
            };
            colour += remaining * behind;
        }
        Some(finite_or_counted(colour, counts))
    }

    /// The colour of one fragment: the model at the point its aimed ray meets.
    fn shade_fragment(
        &self,
        f: &Fragment,
        pc: &PixelCone,
        path: &mut PathSampler,
        counts: &mut RayCounts,
        shadow_cache: &mut ShadowCache,
    ) -> Rgb {
        let ray = Ray::new(pc.apex, f.aim);
        let mut dropped = 0.0;
        let sample =
            Sample { dropped: &mut dropped, counts, sampler: path, shadow_cache, record: None };
        let mut ctx = Context::camera(self, sample, self.scene.camera.shutter.0, None);
        match f.colour {
            None => ctx.light_from(&ray, Some((f.t, f.id))),
            Some(colour) => {
                let scene = self.scene;
                let mut hit = scene.surface_hit_at(&ray, f.t, f.id, 0.0, self.shading);
                hit.colour = colour;
                let light = self.model_for(f.id).shade(&hit, &mut ctx)
                    + crate::scene::lights::emission(&hit);
                self.atmosphere.apply(light, f.t, scene.sky.horizon)
            }
        }
    }

    /// With shadow cones on (`--aa cone`): the fraction of `lamp` (radius > 0) in view
    /// from `hit`, as a shadow colour, spheres between taken as uncorrelated
    /// occluders; `None` when the shadow ray is to decide (see the module doc).
    pub fn cone_shadow(&self, hit: &SurfaceHit, lamp: &Lamp) -> Option<Rgb> {
        if !self.cone_shadows || lamp.radius <= 0.0 {
            return None;
        }
        let p = hit.point;
        let to = lamp.position - p;
        let dist = to.length();
        if !(dist > lamp.radius) {
            return None;
        }
        let cone = PixelCone::new(p, to / dist, (lamp.radius / dist).asin());
        let scene = self.scene;
        if scene.floor.is_some() {
            // The floor blocks nothing of a cap wholly on the point's side of it.
            let side = if p.z != 0.0 { p.z.signum() } else { hit.facing_normal().z.signum() };
            let elevation = (side * cone.axis.z).clamp(-1.0, 1.0).asin();
            if elevation <= cone.half_angle {
                return None;
            }
        }
        let own = match hit.id {
            HitId::Object(n) => Some(n as usize),
            _ => None,
        };
        let mut through = Rgb::ONE;
        for (n, o) in scene.objects.iter().enumerate() {
            if Some(n) == own {
                continue;
            }
            if o.velocity != DVec3::ZERO {
                return None;
            }
            let ball = match &o.shape {
                Primitive::Sphere(s) => *s,
                other => {
                    let b = other.bounds_in(&scene.meshes)?;
                    let ball = Sphere {
                        centre: 0.5 * (b.min + b.max),
                        radius: 0.5 * (b.max - b.min).length(),
                    };
                    if (ball.centre - p).length() - ball.radius < dist
                        && sphere_cover(&cone, &ball) != Cover::Miss
                    {
                        return None;
                    }
                    continue;
                }
            };
            let d = (ball.centre - p).length();
            if d - ball.radius >= dist {
                continue;
            }
            match sphere_cover(&cone, &ball) {
                Cover::Miss => {}
                Cover::Unsupported => return None,
                Cover::Part { fraction, .. } => {
                    let m = &o.material;
                    through *= if self.plan.refraction && m.surface.is_transparent() {
                        Rgb::splat(1.0 - fraction) + fraction * m.colour
                    } else {
                        Rgb::splat(1.0 - fraction)
                    };
                }
            }
        }
        Some(through)
    }
}

/// Whether two primitives the same cone met interpenetrate (spheres and infinite
/// cylinders; a conservative test).
fn interpenetrate(a: &Primitive, b: &Primitive) -> bool {
    let xy = |p: DVec3, q: DVec3| (p.x - q.x).hypot(p.y - q.y);
    match (a, b) {
        (Primitive::Sphere(s), Primitive::Sphere(t)) => {
            let d = (s.centre - t.centre).length();
            d < s.radius + t.radius && d > (s.radius - t.radius).abs()
        }
        (Primitive::Sphere(s), Primitive::Cylinder(c))
        | (Primitive::Cylinder(c), Primitive::Sphere(s)) => {
            xy(s.centre, c.centre) < s.radius + c.radius
        }
        (Primitive::Cylinder(c), Primitive::Cylinder(d)) => {
            xy(c.centre, d.centre) < c.radius + d.radius
        }
        _ => true,
    }
}
