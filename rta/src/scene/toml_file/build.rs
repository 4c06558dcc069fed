//! From the file's structure to the scene: the scene-level tables (sky, floor,
//! `[render]`; the camera is [`super::camera`]'s) and the loop over the objects and lights, whose own tables
//! [`super::objects`] reads.

use super::*;

impl Builder<'_> {
    pub(super) fn build(&self, f: File) -> Result<Loaded, Error> {
        let (mut camera, lens) = self.camera(&f.camera)?;
        if let Some(l) = &lens {
            // The file gives the lens diameter; the camera keeps its radius.
            camera.aperture = l.aperture / 2.0;
            camera.focus_distance = l.focus_distance;
        }
        let included = self.included(&f.include)?;
        let mut materials = BTreeMap::new();
        for (name, m) in &f.material {
            if let Some((_, file)) = included.get(name) {
                return Err(self.err(
                    m.span(),
                    &format!("the material \"{name}\" is already defined in {file}"),
                ));
            }
            materials.insert(name.clone(), self.material(m)?);
        }
        materials.extend(included.into_iter().map(|(k, (m, _))| (k, m)));
        let mut scene = Scene {
            camera,
            ambient: f.ambient.map_or(DVec3::ZERO, |a| a.0),
            floor: f.floor.map(|fl| Floor { colour1: fl.colour1.0, colour2: fl.colour2.0 }),
            ..Scene::default()
        };
        if let Some(sky) = &f.sky {
            if sky.get_ref().kind.as_ref().is_some_and(|k| k.get_ref() == "image") {
                let env = self.environment(sky)?;
                scene.sky = Sky { horizon: env.colour(DVec3::X), zenith: env.colour(DVec3::Z) };
                scene.environment = Some(std::sync::Arc::new(env));
            } else {
                scene.sky = self.sky(sky)?;
            }
        }
        let mut object_models = Vec::new();
        let mut material_keys = Vec::new();
        for (number, o) in f.object.iter().enumerate() {
            let (material, keys) = match &o.get_ref().material {
                None => (crate::scene::obj::default_material(), None),
                Some(m) => materials
                    .get(m.get_ref())
                    .map(|(mat, keys): &(Material, KeyLocations)| {
                        let given = MaterialKeys {
                            object: number + 1,
                            kind: String::new(),
                            material: m.get_ref().clone(),
                            keys: keys.clone(),
                        };
                        (*mat, Some(given).filter(|g| !g.keys.is_empty()))
                    })
                    .ok_or_else(|| {
                        let known: Vec<&str> = materials.keys().map(String::as_str).collect();
                        self.err(
                            m.span(),
                            &format!(
                                "unknown material \"{}\"; materials defined: {}",
                                m.get_ref(),
                                if known.is_empty() { "none".to_owned() } else { known.join(", ") }
                            ),
                        )
                    })?,
            };
            let model = match &o.get_ref().model {
                None => None,
                Some(m) => Some(self.model_name(m)?),
            };
            let before = scene.objects.len();
            self.object(o, material, &mut scene)?;
            let velocity = o.get_ref().velocity.as_ref().map_or(DVec3::ZERO, |v| v.get_ref().0);
            for n in before..scene.objects.len() {
                scene.objects[n].velocity = velocity;
                object_models.push(model.clone());
                let kind = scene.objects[n].shape.kind().to_owned();
                material_keys.push(keys.clone().map(|k| MaterialKeys { kind, ..k }));
            }
        }
        for l in &f.light {
            match self.other_light(l)? {
                Some(light) => scene.lights.push(light),
                None => scene.lamps.push(self.light(l)?),
            }
        }
        let mut settings = RenderSettings::default();
        if let Some(r) = &f.render {
            let positive =
                |v: &Option<Spanned<u32>>, max: u32, what: &str| -> Result<Option<u32>, Error> {
                    match v {
                        Some(s) if *s.get_ref() < 1 || *s.get_ref() > max => Err(self.err(
                            s.span(),
                            &format!("expected {what} from 1 to {max}, found {}", s.get_ref()),
                        )),
                        Some(s) => Ok(Some(*s.get_ref())),
                        None => Ok(None),
                    }
                };
            settings.width = positive(&r.width, 32768, "a width")?;
            settings.height = positive(&r.height, 32768, "a height")?;
            settings.spp = positive(&r.spp, 65536, "a number of samples")?;
            settings.max_depth = match &r.max_depth {
                Some(s) if *s.get_ref() > 256 => {
                    return Err(self.err(
                        s.span(),
                        &format!("expected a depth from 0 to 256, found {}", s.get_ref()),
                    ))
                }
                other => other.as_ref().map(|s| *s.get_ref()),
            };
            if let Some(m) = &r.model {
                settings.model = Some(self.model_name(m)?);
            }
            if let Some(s) = &r.shutter {
                let [open, close] = *s.get_ref();
                if !(open.is_finite() && close.is_finite() && open <= close) {
                    return Err(self.err(s.span(), &format!("expected a shutter interval [open, close] with open ≤ close, found [{open}, {close}]")));
                }
                scene.camera.shutter = (open, close);
            }
            if let Some(s) = &r.shading {
                settings.shading = Some(Shading::from_name(s.get_ref()).ok_or_else(|| {
                    self.err(
                        s.span(),
                        &format!(
                            "expected a shading ({}), found \"{}\"",
                            Shading::NAMES.join(", "),
                            s.get_ref()
                        ),
                    )
                })?);
            }
        }
        let animation = crate::scene::animation::parse(self.name, self.text, &scene)?;
        Ok(Loaded {
            scene,
            object_models,
            settings,
            lens,
            material_keys,
            animation,
            references: self.references.take(),
            ..Loaded::default()
        })
    }

    pub(super) fn model_name(&self, m: &Spanned<String>) -> Result<String, Error> {
        if rta1::illum::names().contains(&m.get_ref().as_str()) {
            Ok(m.get_ref().clone())
        } else {
            Err(self.err(
                m.span(),
                &format!(
                    "unknown illumination model \"{}\"; known models: {}",
                    m.get_ref(),
                    rta1::illum::names().join(", ")
                ),
            ))
        }
    }

    /// `[sky] kind = "image"`: a lat-long EXR or HDR file (see [`rta1::scene::environment`]).
    pub(super) fn environment(
        &self,
        s: &Spanned<SkyT>,
    ) -> Result<rta1::scene::environment::Environment, Error> {
        let span = s.span();
        let s = s.get_ref();
        if s.horizon.is_some() || s.zenith.is_some() || s.colour.is_some() {
            return Err(self.err(span, "an image sky takes file, not horizon, zenith or colour"));
        }
        let file = s.file.as_ref().ok_or_else(|| {
            self.err(
                span.clone(),
                "an image sky needs the key \"file\" (an .exr or .hdr lat-long map)",
            )
        })?;
        let (l, c) = location(self.text, file.span().start);
        let at = format!("{}:{l}:{c}", self.name);
        let dir = self.dir.unwrap_or(Path::new(""));
        let (w, h, pixels) =
            crate::scene::image_file::read_rgb(self.files, &at, "sky image", dir, file.get_ref())?;
        self.references.borrow_mut().sky_file = Some(dir.join(file.get_ref()));
        rta1::scene::environment::Environment::new(w, h, pixels).ok_or_else(|| {
            self.err(
                file.span(),
                &format!(
                    "the sky image \"{}\" is empty or has negative or non-finite values",
                    file.get_ref()
                ),
            )
        })
    }

    pub(super) fn sky(&self, s: &Spanned<SkyT>) -> Result<Sky, Error> {
        let span = s.span();
        let s = s.get_ref();
        if let Some(f) = &s.file {
            return Err(self.err(f.span(), "only an image sky (kind = \"image\") takes a file"));
        }
        let kind = s.kind.as_ref().map_or("gradient", |k| k.get_ref().as_str());
        match kind {
            "gradient" => {
                if let Some(c) = &s.colour {
                    return Err(
                        self.err(c.span(), "a gradient sky takes horizon and zenith, not colour")
                    );
                }
                let need = |w: &str| {
                    self.err(span.clone(), &format!("a gradient sky needs the key \"{w}\""))
                };
                Ok(Sky {
                    horizon: s.horizon.ok_or_else(|| need("horizon"))?.0,
                    zenith: s.zenith.ok_or_else(|| need("zenith"))?.0,
                })
            }
            "constant" => {
                if s.horizon.is_some() || s.zenith.is_some() {
                    return Err(
                        self.err(span, "a constant sky takes colour, not horizon or zenith")
                    );
                }
                let c = s
                    .colour
                    .as_ref()
                    .ok_or_else(|| {
                        self.err(span.clone(), "a constant sky needs the key \"colour\"")
                    })?
                    .get_ref()
                    .0;
                Ok(Sky { horizon: c, zenith: c })
            }
            other => {
                let k = s.kind.as_ref().map_or(span, Spanned::span);
                Err(self.err(
                    k,
                    &format!("expected a sky kind (gradient, constant, image), found \"{other}\""),
                ))
            }
        }
    }
}
