//! The cube of direction cells around an apex (a lamp, the eye, the ball a secondary ray
//! leaves), and which primitives each cell's cone of directions can meet.

use super::*;

/// Every cell of a cube of `res × res` cells per face, in [`cell_of`]'s order.
pub(super) fn cube_cells(res: usize) -> Vec<Cell> {
    let mut cells = Vec::with_capacity(6 * res * res);
    for face in 0..6 {
        for j in 0..res {
            for i in 0..res {
                let (axis, beta) = cell_cone(face, i, j, res);
                cells.push(Cell::around(axis, beta));
            }
        }
    }
    cells
}

/// The camera's candidates per block of [`EYE_BLOCK`]² pixels of one image size.
#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct EyeGrid {
    pub(super) nx: u32,
    pub(super) ny: u32,
    /// Blocks per row.
    pub(super) cols: u32,
    /// Block `c` lists `items[start[c]..start[c + 1]]`.
    pub(super) start: Vec<u32>,
    pub(super) items: Vec<u32>,
}

impl EyeGrid {
    pub(super) fn new(scene: &Scene, nx: u32, ny: u32) -> EyeGrid {
        let camera = &scene.camera;
        let covers: Vec<DirectionCone> =
            scene.objects.iter().map(|o| DirectionCone::of(&o.shape, camera.eye, 0.0)).collect();
        let (cols, rows) = (nx.div_ceil(EYE_BLOCK), ny.div_ceil(EYE_BLOCK));
        let mut start = Vec::with_capacity((cols * rows) as usize + 1);
        let mut items = Vec::new();
        for by in 0..rows {
            for bx in 0..cols {
                // The block's rays leave through the image-plane rectangle of its pixels;
                // their directions lie in the cone around the centre's direction that
                // holds the four corners' (the set of directions within an angle of an
                // axis meets the image plane in a convex region).
                let x0 = f64::from(bx * EYE_BLOCK);
                let x1 = f64::from(((bx + 1) * EYE_BLOCK).min(nx));
                let y0 = f64::from(by * EYE_BLOCK);
                let y1 = f64::from(((by + 1) * EYE_BLOCK).min(ny));
                let dir = |x: f64, y: f64| camera.ray(x, y, nx, ny).dir;
                let axis = dir(0.5 * (x0 + x1), 0.5 * (y0 + y1));
                let beta = [(x0, y0), (x1, y0), (x0, y1), (x1, y1)]
                    .iter()
                    .map(|&(x, y)| {
                        let c = dir(x, y);
                        axis.cross(c).length().atan2(axis.dot(c))
                    })
                    .fold(0.0, f64::max);
                let cell = Cell::around(axis, beta);
                start.push(items.len() as u32);
                items.extend(
                    (0..covers.len() as u32).filter(|&k| covers[k as usize].may_meet(&cell)),
                );
            }
        }
        start.push(items.len() as u32);
        EyeGrid { nx, ny, cols, start, items }
    }
}

/// One lamp's cells.
#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct LightBuffer {
    /// The lamp (or the eye) the directions start from.
    pub(super) apex: DVec3,
    res: usize,
    /// Cell `c` lists `items[start[c]..start[c + 1]]`.
    pub(super) start: Vec<u32>,
    pub(super) items: Vec<u32>,
    /// Cell `c`'s unit axis and the squared cosine of its half-angle β (no margin).
    cones: Vec<(DVec3, f64)>,
}

/// Margin of the cone tests, in radians.
const MARGIN: f64 = 1e-7;

impl LightBuffer {
    /// The cells around `apex` for rays that start within `spread` of it: each
    /// primitive's bound is widened by `spread` (a ray from `p`, `|p − apex| ≤ spread`,
    /// that meets a bound of radius `r` runs parallel to a ray from the apex that meets
    /// the same bound widened to `r + spread`). 0 for a lamp or the eye.
    pub(super) fn new(
        scene: &Scene,
        apex: DVec3,
        spread: f64,
        res: usize,
        cells: &[Cell],
    ) -> LightBuffer {
        // What each primitive covers of the directions from the apex.
        let covers: Vec<DirectionCone> =
            scene.objects.iter().map(|o| DirectionCone::of(&o.shape, apex, spread)).collect();
        let mut start = Vec::with_capacity(cells.len() + 1);
        let mut items = Vec::new();
        for cell in cells {
            start.push(items.len() as u32);
            items.extend((0..covers.len() as u32).filter(|&k| covers[k as usize].may_meet(cell)));
        }
        start.push(items.len() as u32);
        let cones = cells.iter().map(|c| (c.axis, c.beta_cos * c.beta_cos)).collect();
        LightBuffer { apex, res, start, items, cones }
    }

    /// [`candidates`](Self::candidates), through `memo`: when `dir` lies in the cone
    /// of the cell found last, that cell's list (`d·a ≥ cos β·|d|`, squared: no square
    /// root, no division); otherwise the cell of `dir`, remembered.
    #[inline]
    pub(super) fn candidates_near(&self, dir: DVec3, memo: &mut ShadowMemo) -> &[u32] {
        let along = dir.dot(memo.axis);
        if !(along > 0.0 && along * along >= memo.cos2 * dir.length_squared()) {
            let c = cell_of(dir, self.res);
            let (axis, cos2) = self.cones[c];
            (memo.first, memo.end, memo.axis, memo.cos2) =
                (self.start[c], self.start[c + 1], axis, cos2);
        }
        &self.items[memo.first as usize..memo.end as usize]
    }

    /// The primitives that may block light leaving the lamp along `dir`.
    #[inline]
    pub(super) fn candidates(&self, dir: DVec3) -> &[u32] {
        let c = cell_of(dir, self.res);
        let (a, b) = (self.start[c] as usize, self.start[c + 1] as usize);
        &self.items[a..b]
    }
}

/// The directions from the apex in which a primitive may be met.
#[derive(Clone, Copy, Debug)]
enum DirectionCone {
    /// Any direction (the apex is inside the primitive's bound, or it has none).
    All,
    /// The cone of a bounding ball: unit axis, half-angle α, sin α, cos α.
    Ball(DVec3, f64, f64, f64),
    /// An infinite z cylinder: directions whose azimuth lies within `half` of `azimuth`
    /// (the azimuth of the axis seen from the apex), i.e. whose vertical plane meets it.
    Wedge { azimuth: f64, half: f64 },
}

impl DirectionCone {
    /// What `p`'s bound, widened by `spread`, covers of the directions from `apex`.
    fn of(p: &Primitive, apex: DVec3, spread: f64) -> DirectionCone {
        let ball = |centre: DVec3, radius: f64| {
            let radius = radius + spread;
            let to = centre - apex;
            let d = to.length();
            if !(d > radius * (1.0 + 1e-6) + 1e-12) || !d.is_finite() {
                return DirectionCone::All;
            }
            let alpha = (radius / d).asin();
            let (sin_a, cos_a) = alpha.sin_cos();
            DirectionCone::Ball(to / d, alpha, sin_a, cos_a)
        };
        match p {
            Primitive::Sphere(s) => ball(s.centre, s.radius),
            Primitive::Ellipsoid(e) => ball(e.centre, e.radii.max_element()),
            Primitive::Cylinder(c) => {
                let to = (c.centre - apex).truncate();
                let d = to.length();
                let radius = c.radius + spread;
                if !(d > radius * (1.0 + 1e-6) + 1e-12) || !d.is_finite() {
                    return DirectionCone::All;
                }
                DirectionCone::Wedge { azimuth: to.y.atan2(to.x), half: (radius / d).asin() }
            }
            #[allow(unreachable_patterns)]
            _ => DirectionCone::All,
        }
    }

    /// False only when no direction of `cell` meets the primitive (with a margin).
    fn may_meet(&self, cell: &Cell) -> bool {
        match *self {
            DirectionCone::All => true,
            DirectionCone::Ball(u, alpha, sin_a, cos_a) => {
                // angle(u, axis) ≤ α + β  ⇔  u·axis ≥ cos(α + β), for α + β < π.
                alpha + cell.half >= std::f64::consts::PI
                    || u.dot(cell.axis) >= cos_a * cell.cos - sin_a * cell.sin
            }
            DirectionCone::Wedge { azimuth, half } => match cell.azimuths {
                None => true,
                Some((centre, spread)) => {
                    // Both azimuths are in [−π, π]: the angle between them is at most π.
                    let gap = (centre - azimuth).abs();
                    let gap =
                        if gap > std::f64::consts::PI { std::f64::consts::TAU - gap } else { gap };
                    gap <= half + spread + MARGIN
                }
            },
        }
    }
}

/// A cell's cone of directions, with its margin.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Cell {
    axis: DVec3,
    /// The cosine of the half-angle β without the margin.
    beta_cos: f64,
    /// Half-angle β of the cell's cone plus the margin, and its sine and cosine.
    half: f64,
    sin: f64,
    cos: f64,
    /// The azimuths of the cell's directions, as centre and half-width; `None` when the
    /// cone holds a vertical direction (every azimuth).
    azimuths: Option<(f64, f64)>,
}

impl Cell {
    /// The cell of the directions within `beta` of the unit `axis`, widened by the margin.
    fn around(axis: DVec3, beta: f64) -> Cell {
        let beta_cos = beta.cos();
        let half = beta + MARGIN;
        let (sin, cos) = half.sin_cos();
        // The polar angle θ of the axis; a cone of half-angle h around it that does not
        // hold a pole spans the azimuths φ ± asin(sin h / sin θ).
        let theta = axis.z.clamp(-1.0, 1.0).acos();
        let azimuths = (half < theta && half < std::f64::consts::PI - theta)
            .then(|| (axis.y.atan2(axis.x), (half.sin() / theta.sin()).min(1.0).asin()));
        Cell { axis, beta_cos, half, sin, cos, azimuths }
    }
}

/// Face and in-face coordinates of a direction: the face of its largest component
/// (`2·axis + negative`), and the other two components divided by it, in [−1, 1].
#[inline]
fn face_coords(d: DVec3) -> (usize, f64, f64) {
    // One reciprocal instead of two divisions (a cell index needs no more accuracy than
    // the 1e-7 rad margin of the cells), started before the face is known.
    let a = d.abs();
    let q = d * (1.0 / a.max_element());
    if a.x >= a.y && a.x >= a.z {
        (usize::from(d.x < 0.0), q.y, q.z)
    } else if a.y >= a.z {
        (2 + usize::from(d.y < 0.0), q.x, q.z)
    } else {
        (4 + usize::from(d.z < 0.0), q.x, q.y)
    }
}

/// The direction on `face` at in-face coordinates `(s, t)`.
fn face_dir(face: usize, s: f64, t: f64) -> DVec3 {
    let sign = if face % 2 == 1 { -1.0 } else { 1.0 };
    match face / 2 {
        0 => DVec3::new(sign, s, t),
        1 => DVec3::new(s, sign, t),
        _ => DVec3::new(s, t, sign),
    }
}

/// The cell a direction falls in. A NaN direction goes to cell 0; the ray is invalid
/// and never tested.
#[inline]
pub(super) fn cell_of(d: DVec3, res: usize) -> usize {
    let (face, s, t) = face_coords(d);
    // Through i32, not usize: the conversion to a signed 32-bit integer is one
    // instruction plus a clamp, the one to usize a dozen. The value is in [0, res] (or
    // a rounding below 0, or NaN, both of which become 0), so truncation is the floor.
    let cell = |x: f64| (((x + 1.0) * 0.5 * res as f64) as i32).clamp(0, res as i32 - 1) as usize;
    (face * res + cell(t)) * res + cell(s)
}

/// A cone holding every direction of cell `(i, j)` of `face`: the axis through its
/// centre and the largest angle to its corners.
pub(super) fn cell_cone(face: usize, i: usize, j: usize, res: usize) -> (DVec3, f64) {
    let at = |k: f64| 2.0 * k / res as f64 - 1.0;
    let (s0, s1, t0, t1) = (at(i as f64), at(i as f64 + 1.0), at(j as f64), at(j as f64 + 1.0));
    let axis = face_dir(face, 0.5 * (s0 + s1), 0.5 * (t0 + t1)).normalize();
    let half = [(s0, t0), (s1, t0), (s0, t1), (s1, t1)]
        .iter()
        .map(|&(s, t)| axis.dot(face_dir(face, s, t).normalize()).clamp(-1.0, 1.0).acos())
        .fold(0.0, f64::max);
    (axis, half)
}
