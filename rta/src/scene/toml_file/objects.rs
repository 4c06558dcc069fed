//! From the file's structure to the scene: one table each — a material (and where
//! its model keys are written), an object of any kind, a mesh file placed by its
//! object, a lamp.

use super::shapes::placement_of;
use super::*;
use rta1::texture::{Pattern, Texture};

impl Builder<'_> {
    pub(super) fn material(
        &self,
        m: &Spanned<MaterialT>,
    ) -> Result<(Material, KeyLocations), Error> {
        let span = m.span();
        let m = m.get_ref();
        let colour = m.colour.map_or(DVec3::splat(0.8), |c| c.0);
        let kind = m.surface.as_ref().map_or("diffuse", |s| s.get_ref().as_str());
        let surface = match kind {
            "diffuse" => Surface::Diffuse,
            "mirror" => Surface::Mirror,
            "highlight" => Surface::Highlight,
            "mixed" => {
                let need = |w: &str| {
                    self.err(span.clone(), &format!("a mixed surface needs the key \"{w}\""))
                };
                let ks = m.ks.as_ref().ok_or_else(|| need("ks"))?;
                let kd = m.kd.as_ref().ok_or_else(|| need("kd"))?;
                let (a, b) = (ks.get_ref().0, kd.get_ref().0);
                if (a + b - 1.0).abs() > 1e-6 {
                    return Err(self.err(kd.span(), &format!("expected kd with ks + kd = 1 for a mixed surface (ks is {a}), found {b}")));
                }
                Surface::Mixed { ks: a, kd: b }
            }
            "transparent" => Surface::Transparent {
                ior: m
                    .ior
                    .as_ref()
                    .ok_or_else(|| {
                        self.err(span.clone(), "a transparent surface needs the key \"ior\"")
                    })?
                    .get_ref()
                    .0,
            },
            other => {
                let s = m.surface.as_ref().map_or(span, Spanned::span);
                return Err(self.err(
                    s,
                    &format!(
                        "expected a surface type ({}), found \"{other}\"",
                        SURFACES.join(", ")
                    ),
                ));
            }
        };
        let distribution = match &m.distribution {
            None => None,
            Some(d) => Some(Distribution::from_name(d.get_ref()).ok_or_else(|| {
                self.err(
                    d.span(),
                    &format!(
                        "expected a distribution ({}), found \"{}\"",
                        Distribution::NAMES.join(", "),
                        d.get_ref()
                    ),
                )
            })?),
        };
        // A named metal is its complex index, which `eta` and `k` would give again.
        let (eta, k) = match &m.metal {
            None => (m.eta.as_ref().map(|s| s.get_ref().0), m.k.as_ref().map(|s| s.get_ref().0)),
            Some(name) => {
                let metals = rta1::illum::pathtrace::conductor::METALS;
                let names: Vec<&str> = metals.iter().map(|m| m.0).collect();
                let Some((eta, k)) = rta1::illum::pathtrace::conductor::metal(name.get_ref())
                else {
                    return Err(self.err(
                        name.span(),
                        &format!(
                            "expected a metal ({}), found \"{}\"",
                            names.join(", "),
                            name.get_ref()
                        ),
                    ));
                };
                if m.eta.is_some() || m.k.is_some() {
                    return Err(
                        self.err(name.span(), "expected either metal or eta and k, found both")
                    );
                }
                (Some(eta), Some(k))
            }
        };
        // What the surface type holds (ks, kd of a mixed surface; η of a transparent one)
        // is not repeated in the parameters.
        let mixed = matches!(surface, Surface::Mixed { .. });
        let params = Params {
            kd: m.kd.as_ref().filter(|_| !mixed).map(|k| k.get_ref().0),
            ks: m.ks.as_ref().filter(|_| !mixed).map(|k| k.get_ref().0),
            shininess: m.shininess.as_ref().map(|s| s.get_ref().0),
            roughness: m.roughness.as_ref().map(|s| s.get_ref().0),
            distribution,
            ior: m.ior.as_ref().filter(|_| !surface.is_transparent()).map(|s| s.get_ref().0),
            f0: m.f0.as_ref().map(|s| s.get_ref().0),
            absorption: m.absorption.as_ref().map(|s| s.get_ref().0),
            emission: m.emission.as_ref().map(|s| s.get_ref().0),
            eta,
            k,
        };
        // Where each key the parameters hold is written, for the report of unused keys.
        let spans = [
            ("kd", m.kd.as_ref().map(Spanned::span)),
            ("ks", m.ks.as_ref().map(Spanned::span)),
            ("shininess", m.shininess.as_ref().map(Spanned::span)),
            ("roughness", m.roughness.as_ref().map(Spanned::span)),
            ("distribution", m.distribution.as_ref().map(Spanned::span)),
            ("ior", m.ior.as_ref().map(Spanned::span)),
            ("f0", m.f0.as_ref().map(Spanned::span)),
            ("absorption", m.absorption.as_ref().map(Spanned::span)),
            ("emission", m.emission.as_ref().map(Spanned::span)),
            ("eta", m.eta.as_ref().map(Spanned::span)),
            ("k", m.k.as_ref().map(Spanned::span)),
            // A named metal gives `eta` and `k`; the report names it as written.
            ("metal", m.metal.as_ref().map(Spanned::span)),
        ];
        let given = params.given();
        let keys = spans
            .into_iter()
            .filter(|(k, _)| given.contains(k) || *k == "metal")
            .filter_map(|(k, s)| s.map(|s| (k, self.key_location(k, s.start))))
            .collect();
        let texture = match &m.texture {
            None => None,
            Some(t) => Some(self.texture(t.get_ref())?),
        };
        Ok((Material { colour, surface, params, texture }, keys))
    }

    /// A material's `texture` table.
    fn texture(&self, t: &TextureT) -> Result<Texture, Error> {
        let name = t.pattern.get_ref();
        let pattern = Pattern::from_name(name).ok_or_else(|| {
            self.err(
                t.pattern.span(),
                &format!("expected a pattern ({}), found \"{name}\"", Pattern::NAMES.join(", ")),
            )
        })?;
        let turbulence = match &t.turbulence {
            None => 0.0,
            Some(tau) if matches!(pattern, Pattern::Marble | Pattern::Wood) => tau.get_ref().0,
            Some(tau) => {
                return Err(self.err(
                    tau.span(),
                    &format!(
                        "expected no turbulence for a {name} texture (marble and wood take it)"
                    ),
                ))
            }
        };
        Ok(Texture { pattern, colour: t.colour.0, size: t.size.map_or(1.0, |s| s.0), turbulence })
    }

    /// `path:line:col` of the key `key` whose value starts at byte `value`: the last
    /// place the key's name is written before its value.
    pub(super) fn key_location(&self, key: &str, value: usize) -> String {
        let before = self.text.get(..value).unwrap_or(self.text);
        let (l, c) = location(self.text, before.rfind(key).unwrap_or(value));
        format!("{}:{l}:{c}", self.name)
    }

    pub(super) fn object(
        &self,
        o: &Spanned<ObjectT>,
        material: Material,
        scene: &mut Scene,
    ) -> Result<(), Error> {
        let span = o.span();
        let o = o.get_ref();
        let (kind, kind_span) = match (&o.kind, &o.mesh) {
            (Some(k), _) => (k.get_ref().as_str(), k.span()),
            (None, Some(m)) => ("mesh", m.span()),
            (None, None) => {
                let kinds: Vec<&str> = KINDS.iter().map(|k| k.0).collect();
                return Err(self.err(
                    span,
                    &format!("an object needs the key \"kind\" ({}) or \"mesh\"", kinds.join(", ")),
                ));
            }
        };
        let Some(allowed) = kind_keys(kind) else {
            let kinds: Vec<&str> = KINDS.iter().map(|k| k.0).collect();
            return Err(self.err(
                kind_span,
                &format!("expected an object kind ({}), found \"{kind}\"", kinds.join(", ")),
            ));
        };
        self.check_keys(o, kind, allowed)?;
        match kind {
            "mesh" => self.mesh(o, span, material, scene),
            // A union as the object itself is a group: each operand is an object of
            // the scene, with the union's material (its surfaces are all kept, and
            // the scene's BVH holds them).
            "union" => {
                for shape in self.operands(o, span)? {
                    scene.objects.push(Object { shape, material, ..Object::default() });
                }
                Ok(())
            }
            _ => {
                let shape = self.shape(o, kind, span)?;
                scene.objects.push(Object { shape, material, ..Object::default() });
                Ok(())
            }
        }
    }

    pub(super) fn mesh(
        &self,
        o: &ObjectT,
        span: Range<usize>,
        material: Material,
        scene: &mut Scene,
    ) -> Result<(), Error> {
        let file = o.mesh.as_ref().ok_or_else(|| {
            self.err(span.clone(), "a mesh needs the key \"mesh\" (a .obj, .gltf or .glb file)")
        })?;
        let (l, c) = location(self.text, file.span().start);
        let at = format!("{}:{l}:{c}", self.name);
        let dir = self.dir.unwrap_or(Path::new(""));
        let mut imported = crate::scene::read_mesh(self.files, &at, dir, file.get_ref())?;
        let y_up = match &o.up {
            None => true,
            Some(u) => match u.get_ref().as_str() {
                "y" => true,
                "z" => false,
                other => {
                    return Err(self.err(
                        u.span(),
                        &format!("expected the file's up axis (\"y\" or \"z\"), found \"{other}\""),
                    ))
                }
            },
        };
        if let Some(m) = &o.matrix {
            return Err(self.err(
                m.span(),
                "expected no matrix for a mesh (a mesh is placed by translate, rotate and scale)",
            ));
        }
        let (t, r, s) = placement_of(o);
        imported.transform(&crate::scene::import::placement(t, r, s, y_up));
        // An object's material replaces the file's own; without one the file's are kept.
        if o.material.is_some() {
            for p in &mut imported.parts {
                p.material = material;
            }
        }
        imported.cameras.clear();
        imported.lamps.clear();
        imported.lights.clear();
        let first = scene.objects.len();
        if imported.add_to(scene) == 0 {
            return Err(
                self.err(file.span(), &format!("mesh \"{}\" has no triangles", file.get_ref()))
            );
        }
        self.references.borrow_mut().meshes.push(crate::scene::references::MeshRef {
            file: dir.join(file.get_ref()),
            y_up,
            translate: t,
            rotate: r,
            scale: s,
            material: o.material.is_some(),
            objects: first..scene.objects.len(),
        });
        Ok(())
    }

    pub(super) fn light(&self, l: &Spanned<LightT>) -> Result<Lamp, Error> {
        let span = l.span();
        let l = l.get_ref();
        let kind = l.kind.as_ref().map_or("point", |k| k.get_ref().as_str());
        let need =
            |w: &str| self.err(span.clone(), &format!("a {kind} light needs the key \"{w}\""));
        let colour = l.intensity.as_ref().ok_or_else(|| need("intensity"))?.get_ref().0;
        let refuse = |s: Option<Range<usize>>, w: &str| match s {
            Some(s) => Err(self.err(s, &format!("a {kind} light does not take the key \"{w}\""))),
            None => Ok(()),
        };
        match kind {
            "point" | "sphere" => {
                refuse(l.direction.as_ref().map(Spanned::span), "direction")?;
                let radius = l.radius.as_ref().map_or(0.0, |r| r.get_ref().0);
                if kind == "point" {
                    if let Some(r) = &l.radius {
                        if r.get_ref().0 > 0.0 {
                            return Err(self.err(
                                r.span(),
                                "a point light has no radius; use kind = \"sphere\"",
                            ));
                        }
                    }
                } else if !(radius > 0.0) {
                    return Err(need("radius"));
                }
                Ok(Lamp {
                    position: l.position.as_ref().ok_or_else(|| need("position"))?.get_ref().0,
                    colour,
                    radius,
                    ..Lamp::default()
                })
            }
            "directional" => {
                refuse(l.position.as_ref().map(Spanned::span), "position")?;
                refuse(l.radius.as_ref().map(Spanned::span), "radius")?;
                let d = l.direction.as_ref().ok_or_else(|| need("direction"))?;
                let dir = d
                    .get_ref()
                    .0
                    .try_normalize()
                    .ok_or_else(|| self.err(d.span(), "expected a non-zero direction"))?;
                Ok(Lamp {
                    position: -DIRECTIONAL_DISTANCE * dir,
                    colour: colour * DIRECTIONAL_DISTANCE * DIRECTIONAL_DISTANCE,
                    ..Lamp::default()
                })
            }
            other => {
                let k = l.kind.as_ref().map_or(span, Spanned::span);
                Err(self.err(
                    k,
                    &format!(
                        "expected a light kind ({}), found \"{other}\"",
                        lights::KINDS.iter().map(|(k, _)| *k).collect::<Vec<_>>().join(", ")
                    ),
                ))
            }
        }
    }
}
