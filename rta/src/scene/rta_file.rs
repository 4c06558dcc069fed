//! The `.rta` scene file (thesis §4.2): plain numbers in a fixed order.
//!
//! ```text
//! eye position                 x y z
//! view direction               x y z            (not all zero)
//! focal distance               f                (> 0)
//! number of cylinders          n     then n times:
//!     position x y z   colour r g b   radius r          surface type t  [extra]
//! number of ellipsoids         n     then n times:
//!     position x y z   colour r g b   radii rx ry rz    surface type t  [extra]
//! number of spheres            n     then n times:
//!     position x y z   colour r g b   radius r          surface type t  [extra]
//!       extra: "ks kd" when t = 3 (each in [0, 1], ks + kd = 1);
//!              "refractive-index" when t = 4 (> 0); nothing otherwise
//! number of lamps              n     then n times:
//!     position x y z   colour r g b (≥ 0, may exceed 1)   radius r (≥ 0)
//! floor colour 1               r g b
//! floor colour 2               r g b
//! ambient light                r g b   (≥ 0)
//! horizon colour               r g b   (≥ 0)
//! zenith colour                r g b   (≥ 0)
//! ```
//!
//! Surface and floor colours are in [0, 1]. Counts are whole numbers from 0 to
//! 10 000 000. Numbers may be separated by any whitespace; `#` starts a comment that
//! runs to the end of the line. Anything after the zenith colour is an error.
//!
//! Every error reads `path:line:col: expected WHAT, found "TOKEN"` (or `found end of
//! file`), pointing at the token; nothing is allocated for a count before it is checked.

use crate::Error;
use glam::DVec3;
use rta1::camera::Camera;
use rta1::primitives::floor::Floor;
use rta1::primitives::quadric::{Cylinder, Ellipsoid, Sphere};
use rta1::primitives::Primitive;
use rta1::scene::material::{Material, Surface};
use rta1::scene::{Lamp, Object, Scene, Sky};

/// The largest count of any kind of primitive or lamp.
pub const MAX_COUNT: u64 = 10_000_000;

/// The `.rta` entry of [`super::FORMATS`].
pub const FORMAT: super::Format =
    super::Format { extensions: &["rta"], reader: super::Reader::Scene(read), scan: None };

fn read(input: &super::Input<'_>) -> Result<super::Loaded, Error> {
    let files = input.files;
    let scene = parse_limited(input.name, input.text()?, files.limits().max_objects)?;
    files.charge_objects(input.name, (scene.objects.len() + scene.lamps.len()) as u64)?;
    Ok(super::scene_only(scene))
}

/// Parses the text of a `.rta` file; `name` is the path used in messages.
pub fn parse(name: &str, text: &str) -> Result<Scene, Error> {
    parse_limited(name, text, u64::MAX)
}

/// [`parse`], refusing scenes that declare more than `max_objects` primitives and
/// lamps in all; the error points at the count that crosses the limit and names the
/// flag that raises it.
pub fn parse_limited(name: &str, text: &str, max_objects: u64) -> Result<Scene, Error> {
    let mut r = Reader { name, text, pos: 0, line: 1, col: 1, declared: 0, max_objects };
    let eye = r.vec3("eye position", Range::Any)?;
    let dir_at = r.peek_location();
    let dir = r.vec3("view direction", Range::Any)?;
    if dir == DVec3::ZERO {
        return Err(r.error_at(dir_at, "view direction (a non-zero vector)", "0 0 0"));
    }
    let focal = r.number("focal distance", Range::Positive)?;
    let camera = Camera::thesis(eye, dir, focal);

    let mut objects = Vec::new();
    for _ in 0..r.count("number of cylinders")? {
        objects.push(r.object("cylinder", |r, centre| {
            Ok(Primitive::Cylinder(Cylinder {
                centre,
                radius: r.number("cylinder radius", Range::Positive)?,
            }))
        })?);
    }
    for _ in 0..r.count("number of ellipsoids")? {
        objects.push(r.object("ellipsoid", |r, centre| {
            Ok(Primitive::Ellipsoid(Ellipsoid {
                centre,
                radii: r.vec3("ellipsoid radii", Range::Positive)?,
            }))
        })?);
    }
    for _ in 0..r.count("number of spheres")? {
        objects.push(r.object("sphere", |r, centre| {
            Ok(Primitive::Sphere(Sphere {
                centre,
                radius: r.number("sphere radius", Range::Positive)?,
            }))
        })?);
    }
    let mut lamps = Vec::new();
    for _ in 0..r.count("number of lamps")? {
        let position = r.vec3("lamp position", Range::Any)?;
        let colour = r.vec3("lamp colour", Range::NonNegative)?;
        let radius = r.number("lamp radius", Range::NonNegative)?;
        lamps.push(Lamp { position, colour, radius, ..Lamp::default() });
    }
    let colour1 = r.vec3("floor colour 1", Range::Unit)?;
    let colour2 = r.vec3("floor colour 2", Range::Unit)?;
    let ambient = r.vec3("ambient light", Range::NonNegative)?;
    let horizon = r.vec3("horizon colour", Range::NonNegative)?;
    let zenith = r.vec3("zenith colour", Range::NonNegative)?;
    if let Some(tok) = r.next_token() {
        return Err(r.error_at(tok.at, "end of file", tok.text));
    }
    Ok(Scene {
        camera,
        objects,
        lamps,
        floor: Some(Floor { colour1, colour2 }),
        ambient,
        sky: Sky { horizon, zenith },
        ..Scene::default()
    })
}

/// Writes `scene` in the `.rta` format; [`parse`] reads it back to the same scene.
/// Quadrics other than the three the format knows are skipped, as is a missing floor
/// (written black).
pub fn write(scene: &Scene) -> String {
    use std::fmt::Write;
    let v = |d: DVec3| format!("{} {} {}", d.x, d.y, d.z);
    let surface = |s: &Surface| match *s {
        Surface::Mixed { ks, kd } => format!("3 {ks} {kd}"),
        Surface::Transparent { ior } => format!("4 {ior}"),
        other => other.type_number().to_string(),
    };
    let mut out = String::new();
    let c = &scene.camera;
    let _ = writeln!(
        out,
        "{}        # eye\n{}        # view direction\n{}        # focal distance",
        v(c.eye),
        v(c.look),
        c.focal
    );
    for kind in ["cylinder", "ellipsoid", "sphere"] {
        let pick = || scene.objects.iter().filter(move |o| o.shape.kind() == kind);
        let _ = writeln!(out, "{}        # {kind}s", pick().count());
        for o in pick() {
            let (pos, size) = match o.shape {
                Primitive::Cylinder(s) => (s.centre, s.radius.to_string()),
                Primitive::Ellipsoid(e) => (e.centre, v(e.radii)),
                Primitive::Sphere(s) => (s.centre, s.radius.to_string()),
                // Not one of the three groups: never picked.
                _ => continue,
            };
            let _ = writeln!(
                out,
                "  {}   {}   {}   {}",
                v(pos),
                v(o.material.colour),
                size,
                surface(&o.material.surface)
            );
        }
    }
    let _ = writeln!(out, "{}        # lamps", scene.lamps.len());
    for l in &scene.lamps {
        let _ = writeln!(out, "  {}   {}   {}", v(l.position), v(l.colour), l.radius);
    }
    let floor = scene.floor.unwrap_or(Floor { colour1: DVec3::ZERO, colour2: DVec3::ZERO });
    let _ = writeln!(
        out,
        "{}        # floor colour 1\n{}        # floor colour 2",
        v(floor.colour1),
        v(floor.colour2)
    );
    let _ = writeln!(
        out,
        "{}        # ambient\n{}        # horizon\n{}        # zenith",
        v(scene.ambient),
        v(scene.sky.horizon),
        v(scene.sky.zenith)
    );
    out
}

/// The values a field accepts.
#[derive(Clone, Copy, PartialEq)]
enum Range {
    Any,
    Positive,
    NonNegative,
    Unit,
}

impl Range {
    fn contains(self, x: f64) -> bool {
        match self {
            Range::Any => true,
            Range::Positive => x > 0.0,
            Range::NonNegative => x >= 0.0,
            Range::Unit => (0.0..=1.0).contains(&x),
        }
    }

    fn phrase(self) -> &'static str {
        match self {
            Range::Any => "(a number)",
            Range::Positive => "(a number greater than 0)",
            Range::NonNegative => "(a number of at least 0)",
            Range::Unit => "(a number from 0 to 1)",
        }
    }
}

#[derive(Clone, Copy)]
struct Location {
    line: usize,
    col: usize,
}

struct Token<'t> {
    text: &'t str,
    at: Location,
}

struct Reader<'a> {
    name: &'a str,
    text: &'a str,
    pos: usize,
    line: usize,
    col: usize,
    /// Primitives and lamps declared so far, and the most allowed.
    declared: u64,
    max_objects: u64,
}

impl<'a> Reader<'a> {
    fn error_at(&self, at: Location, expected: &str, found: &str) -> Error {
        // A runaway token (a file that is one long word) is cut to keep the message short.
        Error::Input(format!(
            "{}:{}:{}: expected {expected}, found {}",
            self.name,
            at.line,
            at.col,
            crate::error::quote(found)
        ))
    }

    fn eof_error(&self, expected: &str) -> Error {
        Error::Input(format!(
            "{}:{}:{}: expected {expected}, found end of file",
            self.name, self.line, self.col
        ))
    }

    /// Skips whitespace and comments, leaving `pos` at the next token.
    fn skip(&mut self) {
        let mut in_comment = false;
        for ch in self.text[self.pos..].chars() {
            if ch == '\n' {
                in_comment = false;
            } else if ch == '#' {
                in_comment = true;
            } else if !in_comment && !ch.is_whitespace() {
                return;
            }
            self.advance(ch);
        }
    }

    fn advance(&mut self, ch: char) {
        self.pos += ch.len_utf8();
        if ch == '\n' {
            self.line += 1;
            self.col = 1;
        } else {
            self.col += 1;
        }
    }

    fn peek_location(&mut self) -> Location {
        self.skip();
        Location { line: self.line, col: self.col }
    }

    fn next_token(&mut self) -> Option<Token<'a>> {
        self.skip();
        let at = Location { line: self.line, col: self.col };
        let start = self.pos;
        let text = self.text;
        for ch in text[start..].chars() {
            if ch.is_whitespace() || ch == '#' {
                break;
            }
            self.advance(ch);
        }
        (self.pos > start).then(|| Token { text: &text[start..self.pos], at })
    }

    fn number(&mut self, what: &str, range: Range) -> Result<f64, Error> {
        let tok = self
            .next_token()
            .ok_or_else(|| self.eof_error(&format!("{what} {}", Range::Any.phrase())))?;
        let x: f64 = match tok.text.parse::<f64>() {
            Ok(x) if x.is_finite() => x,
            _ => {
                return Err(self.error_at(
                    tok.at,
                    &format!("{what} {}", Range::Any.phrase()),
                    tok.text,
                ))
            }
        };
        if !range.contains(x) {
            return Err(self.error_at(tok.at, &format!("{what} {}", range.phrase()), tok.text));
        }
        Ok(x)
    }

    fn vec3(&mut self, what: &str, range: Range) -> Result<DVec3, Error> {
        let x = self.number(&format!("{what} x"), range)?;
        let y = self.number(&format!("{what} y"), range)?;
        let z = self.number(&format!("{what} z"), range)?;
        Ok(DVec3::new(x, y, z))
    }

    fn count(&mut self, what: &str) -> Result<u64, Error> {
        let expected = format!("{what} (a whole number from 0 to {MAX_COUNT})");
        let tok = self.next_token().ok_or_else(|| self.eof_error(&expected))?;
        match tok.text.parse::<u64>() {
            Ok(n) if n <= MAX_COUNT => {
                self.declared += n;
                if self.declared > self.max_objects {
                    return Err(Error::Input(format!(
                        "{}:{}:{}: {what} {n} brings the scene to {} primitives and lamps, over the limit of {} (raise it with --max-objects)",
                        self.name, tok.at.line, tok.at.col, self.declared, self.max_objects
                    )));
                }
                Ok(n)
            }
            _ => Err(self.error_at(tok.at, &expected, tok.text)),
        }
    }

    /// One primitive: position, colour, its size (read by `size`), surface type.
    fn object(
        &mut self,
        kind: &str,
        size: impl FnOnce(&mut Self, DVec3) -> Result<Primitive, Error>,
    ) -> Result<Object, Error> {
        let centre = self.vec3(&format!("{kind} position"), Range::Any)?;
        let colour = self.vec3(&format!("{kind} colour"), Range::Unit)?;
        let shape = size(self, centre)?;
        let surface = self.surface(kind)?;
        Ok(Object {
            shape,
            material: Material { colour, surface, ..Material::default() },
            ..Object::default()
        })
    }

    fn surface(&mut self, kind: &str) -> Result<Surface, Error> {
        let expected = format!("{kind} surface type (0, 1, 2, 3 or 4)");
        let tok = self.next_token().ok_or_else(|| self.eof_error(&expected))?;
        Ok(match tok.text {
            "0" => Surface::Diffuse,
            "1" => Surface::Mirror,
            "2" => Surface::Highlight,
            "3" => {
                let ks = self.number(&format!("{kind} ks"), Range::Unit)?;
                let at = self.peek_location();
                let kd = self.number(&format!("{kind} kd"), Range::Unit)?;
                if (ks + kd - 1.0).abs() > 1e-6 {
                    let found = self.text_at(at);
                    return Err(self.error_at(
                        at,
                        &format!("{kind} kd with ks + kd = 1 (ks is {ks})"),
                        found,
                    ));
                }
                Surface::Mixed { ks, kd }
            }
            "4" => Surface::Transparent {
                ior: self.number(&format!("{kind} refractive index"), Range::Positive)?,
            },
            other => return Err(self.error_at(tok.at, &expected, other)),
        })
    }

    /// The token that starts at `at` (which was just read).
    fn text_at(&self, at: Location) -> &'a str {
        let line = self.text.lines().nth(at.line - 1).unwrap_or("");
        let rest: String = line.chars().skip(at.col - 1).collect();
        let len = rest.split(|c: char| c.is_whitespace() || c == '#').next().map_or(0, str::len);
        let start = line.char_indices().nth(at.col - 1).map_or(line.len(), |(i, _)| i);
        &line[start..start + len]
    }
}
