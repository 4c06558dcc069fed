//! The geometry of an `[[object]]` table: its keys checked against its kind, the shape
//! built from them, placed by `translate`/`rotate`/`scale`, and the operands of a CSG
//! node (`[[object.operand]]` tables, nested to any depth).

use super::*;
use glam::DAffine3;
use rta1::primitives::cone::Cone;
use rta1::primitives::csg::{Csg, Op};
use rta1::primitives::cuboid::Cuboid;
use rta1::primitives::disc::Disc;
use rta1::primitives::frame::{place, Frame};
use rta1::primitives::torus::Torus;
use std::sync::Arc;

/// The object's `translate`, `rotate` and `scale` (identity where absent).
pub(super) fn placement_of(o: &ObjectT) -> (DVec3, DVec3, DVec3) {
    let t = o.translate.as_ref().map_or(DVec3::ZERO, |t| t.get_ref().0);
    let r = o.rotate.as_ref().map_or(DVec3::ZERO, |r| r.get_ref().0);
    let s = o.scale.as_ref().map_or(DVec3::ONE, |s| s.get_ref().0);
    (t, r, s)
}

/// The kinds a CSG operand may be: the closed solids.
const SOLIDS: &str = "sphere, ellipsoid, cylinder (infinite, or finite with caps), box, torus, cone with caps, union, merge, intersection, difference";

impl Builder<'_> {
    /// Keys of other kinds are errors, with the keys this kind allows.
    pub(super) fn check_keys(
        &self,
        o: &ObjectT,
        kind: &str,
        allowed: &[&str],
    ) -> Result<(), Error> {
        let present: [(&str, Option<Range<usize>>); 23] = [
            ("matrix", o.matrix.as_ref().map(Spanned::span)),
            ("centre", o.centre.as_ref().map(Spanned::span)),
            ("radius", o.radius.as_ref().map(Spanned::span)),
            ("radii", o.radii.as_ref().map(Spanned::span)),
            ("point", o.point.as_ref().map(Spanned::span)),
            ("normal", o.normal.as_ref().map(Spanned::span)),
            ("z_min", o.z_min.as_ref().map(Spanned::span)),
            ("z_max", o.z_max.as_ref().map(Spanned::span)),
            ("caps", o.caps.as_ref().map(Spanned::span)),
            ("mesh", o.mesh.as_ref().map(Spanned::span)),
            ("up", o.up.as_ref().map(Spanned::span)),
            ("translate", o.translate.as_ref().map(Spanned::span)),
            ("rotate", o.rotate.as_ref().map(Spanned::span)),
            ("scale", o.scale.as_ref().map(Spanned::span)),
            ("min", o.min.as_ref().map(Spanned::span)),
            ("max", o.max.as_ref().map(Spanned::span)),
            ("major", o.major.as_ref().map(Spanned::span)),
            ("minor", o.minor.as_ref().map(Spanned::span)),
            ("base", o.base.as_ref().map(Spanned::span)),
            ("base_radius", o.base_radius.as_ref().map(Spanned::span)),
            ("cap", o.cap.as_ref().map(Spanned::span)),
            ("cap_radius", o.cap_radius.as_ref().map(Spanned::span)),
            ("operand", o.operand.as_ref().and_then(|v| v.first()).map(Spanned::span)),
        ];
        for (key, s) in &present {
            if let Some(s) = s {
                if !allowed.contains(key) && !PLACEMENT.contains(key) {
                    return Err(self.err(
                        s.clone(),
                        &format!("the key \"{key}\" does not belong to a {kind}; allowed keys for a {kind}: kind, material, model, velocity, {}, {}", allowed.join(", "), PLACEMENT.join(", ")),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The shape of a table of any kind but a mesh, placed.
    pub(super) fn shape(
        &self,
        o: &ObjectT,
        kind: &str,
        span: Range<usize>,
    ) -> Result<Primitive, Error> {
        let need = |key: &str| self.err(span.clone(), &format!("a {kind} needs the key \"{key}\""));
        let shape = match kind {
            "sphere" => Primitive::Sphere(Sphere {
                centre: o.centre.as_ref().ok_or_else(|| need("centre"))?.get_ref().0,
                radius: o.radius.as_ref().ok_or_else(|| need("radius"))?.get_ref().0,
            }),
            "ellipsoid" => Primitive::Ellipsoid(Ellipsoid {
                centre: o.centre.as_ref().ok_or_else(|| need("centre"))?.get_ref().0,
                radii: o.radii.as_ref().ok_or_else(|| need("radii"))?.get_ref().0,
            }),
            "cylinder" => {
                let centre = o.centre.as_ref().ok_or_else(|| need("centre"))?.get_ref().0;
                let radius = o.radius.as_ref().ok_or_else(|| need("radius"))?.get_ref().0;
                match (&o.z_min, &o.z_max) {
                    (None, None) => {
                        if let Some(c) = &o.caps {
                            return Err(self.err(c.span(), "an infinite cylinder has no caps; give z_min and z_max for a finite one"));
                        }
                        Primitive::Cylinder(Cylinder { centre, radius })
                    }
                    (Some(a), Some(b)) => {
                        let (z0, z1) = (*a.get_ref(), *b.get_ref());
                        if !(z0.is_finite() && z1.is_finite() && z0 < z1) {
                            return Err(self.err(b.span(), &format!("expected z_max greater than z_min ({z0}), found {z1}")));
                        }
                        let caps = o.caps.as_ref().is_none_or(|c| *c.get_ref());
                        Primitive::CappedCylinder(CappedCylinder { centre, radius, z0, z1, caps })
                    }
                    _ => return Err(self.err(span, "a finite cylinder needs both z_min and z_max (or neither, for the thesis's infinite one)")),
                }
            }
            "plane" => {
                let point = o.point.as_ref().ok_or_else(|| need("point"))?.get_ref().0;
                let n = o.normal.as_ref().ok_or_else(|| need("normal"))?;
                let normal = n
                    .get_ref()
                    .0
                    .try_normalize()
                    .ok_or_else(|| self.err(n.span(), "expected a non-zero normal"))?;
                Primitive::Plane(Plane { point, normal })
            }
            "box" => {
                let lo = o.min.as_ref().ok_or_else(|| need("min"))?;
                let hi = o.max.as_ref().ok_or_else(|| need("max"))?;
                let (a, b) = (lo.get_ref().0, hi.get_ref().0);
                if !a.cmplt(b).all() {
                    return Err(self.err(
                        hi.span(),
                        &format!("expected max above min ({a}) on every axis, found {b}"),
                    ));
                }
                Primitive::Cuboid(Arc::new(Cuboid::aligned(a, b)))
            }
            "disc" => {
                let centre = o.centre.as_ref().ok_or_else(|| need("centre"))?.get_ref().0;
                let radius = o.radius.as_ref().ok_or_else(|| need("radius"))?.get_ref().0;
                let n = o.normal.as_ref().ok_or_else(|| need("normal"))?;
                let normal = n
                    .get_ref()
                    .0
                    .try_normalize()
                    .ok_or_else(|| self.err(n.span(), "expected a non-zero normal"))?;
                let turn = glam::DQuat::from_rotation_arc(DVec3::Z, normal);
                let m = DAffine3::from_rotation_translation(turn, centre);
                Primitive::Disc(Arc::new(Disc { radius, frame: frame(m) }))
            }
            "torus" => {
                let centre = o.centre.as_ref().ok_or_else(|| need("centre"))?.get_ref().0;
                let major = o.major.as_ref().ok_or_else(|| need("major"))?.get_ref().0;
                let minor = o.minor.as_ref().ok_or_else(|| need("minor"))?;
                if minor.get_ref().0 >= major {
                    return Err(self.err(
                        minor.span(),
                        &format!(
                            "expected a minor radius below the major radius ({major}), found {}",
                            minor.get_ref().0
                        ),
                    ));
                }
                let frame = frame(DAffine3::from_translation(centre));
                Primitive::Torus(Arc::new(Torus { major, minor: minor.get_ref().0, frame }))
            }
            "cone" => {
                let base = o.base.as_ref().ok_or_else(|| need("base"))?.get_ref().0;
                let cap = o.cap.as_ref().ok_or_else(|| need("cap"))?;
                let r0 = o.base_radius.as_ref().ok_or_else(|| need("base_radius"))?.get_ref().0;
                let r1 = o.cap_radius.as_ref().ok_or_else(|| need("cap_radius"))?;
                let axis = cap.get_ref().0 - base;
                let height = axis.length();
                if !(height > 0.0) {
                    return Err(self.err(cap.span(), "expected a cap away from the base"));
                }
                if r0 == 0.0 && r1.get_ref().0 == 0.0 {
                    return Err(
                        self.err(r1.span(), "expected a cap_radius or a base_radius above 0")
                    );
                }
                let turn = glam::DQuat::from_rotation_arc(DVec3::Z, axis / height);
                let m = DAffine3::from_rotation_translation(turn, base);
                let caps = o.caps.as_ref().is_none_or(|c| *c.get_ref());
                Primitive::Cone(Arc::new(Cone {
                    r0,
                    r1: r1.get_ref().0,
                    height,
                    caps,
                    frame: frame(m),
                }))
            }
            op => {
                let op = Op::ALL.into_iter().find(|o| o.name() == op).unwrap_or(Op::Union);
                Primitive::Csg(Arc::new(Csg::new(op, self.operands(o, span.clone())?)))
            }
        };
        if let Some(m) = &o.matrix {
            let trs = [&o.translate, &o.rotate].iter().find_map(|k| k.as_ref().map(Spanned::span));
            if let Some(s) = trs.or(o.scale.as_ref().map(Spanned::span)) {
                return Err(
                    self.err(s, "expected either matrix or translate, rotate and scale, not both")
                );
            }
            let [a, b, c] = *m.get_ref();
            let world = DAffine3::from_cols_array(&[
                a[0], b[0], c[0], a[1], b[1], c[1], a[2], b[2], c[2], a[3], b[3], c[3],
            ]);
            return place(&shape, world).map_err(|e| self.err(m.span(), &e));
        }
        let (t, r, s) = placement_of(o);
        if (t, r, s) == (DVec3::ZERO, DVec3::ZERO, DVec3::ONE) {
            return Ok(shape);
        }
        let key = o.scale.as_ref().map(Spanned::span);
        let at = key.or(o.rotate.as_ref().map(Spanned::span)).unwrap_or(span);
        place(&shape, Frame::placement(t, r, s)).map_err(|e| self.err(at, &e))
    }

    /// The operands of a CSG table: at least one, each a closed solid, none with a
    /// material or a model of its own (the node's colours its whole surface).
    pub(super) fn operands(
        &self,
        o: &ObjectT,
        span: Range<usize>,
    ) -> Result<Vec<Primitive>, Error> {
        let list = o.operand.as_deref().unwrap_or(&[]);
        if list.is_empty() {
            return Err(
                self.err(span, "expected at least one [[object.operand]] table in a CSG object")
            );
        }
        let mut out = Vec::with_capacity(list.len());
        for c in list {
            let cs = c.span();
            let c = c.get_ref();
            for (key, s) in [
                ("material", c.material.as_ref().map(Spanned::span)),
                ("model", c.model.as_ref().map(Spanned::span)),
                ("velocity", c.velocity.as_ref().map(Spanned::span)),
            ] {
                if let Some(s) = s {
                    return Err(self.err(s, &format!("expected no \"{key}\" in an operand (an operand takes the material, model and velocity of its CSG object)")));
                }
            }
            let (kind, ks) = match &c.kind {
                Some(k) => (k.get_ref().as_str(), k.span()),
                None => {
                    return Err(self
                        .err(cs, &format!("expected the key \"kind\" in an operand ({SOLIDS})")))
                }
            };
            let open = match kind {
                "disc" | "plane" | "mesh" => true,
                "cylinder" | "cone" => c.caps.as_ref().is_some_and(|c| !*c.get_ref()),
                _ => false,
            };
            let Some(allowed) = kind_keys(kind).filter(|_| !open) else {
                return Err(self.err(
                    ks,
                    &format!("expected a closed solid as an operand ({SOLIDS}), found \"{kind}\""),
                ));
            };
            self.check_keys(c, kind, allowed)?;
            out.push(self.shape(c, kind, cs)?);
        }
        Ok(out)
    }
}

/// The frame whose local → scene map is the rigid motion `m`.
fn frame(m: DAffine3) -> Frame {
    Frame::from_world(m).unwrap_or_default()
}
