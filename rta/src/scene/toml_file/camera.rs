//! The `[camera]` table (`scenes/README.md`): the thesis's perspective camera in its
//! two forms (`eye`, `direction`, `focal` or `position`, `look_at`, `fov`), and the
//! other kinds — orthographic, panorama, fisheye — with their own keys. A key that
//! belongs to another kind is refused by name, with the kind it belongs to.

use super::*;
use rta1::camera::Projection;

/// The keys each kind takes, as its errors list them.
fn keys_of(kind: &str) -> &'static str {
    match kind {
        "perspective" => {
            "kind, eye, direction, focal or position, look_at, fov; up, aperture, focus_distance"
        }
        "orthographic" => "kind, eye, direction or position, look_at; up, view_height",
        "panorama" => "kind, eye, direction or position, look_at; up",
        _ => "kind, eye, direction or position, look_at; up, fov",
    }
}

/// Why `key` is not a key of every kind: the kinds it belongs to.
fn owner_of(key: &str) -> &'static str {
    match key {
        "focal" => "the focal distance belongs to the perspective camera",
        "aperture" | "focus_distance" => "a lens belongs to the perspective camera",
        "fov" => "a field of view belongs to the perspective and fisheye cameras",
        _ => "the view's size belongs to the orthographic camera",
    }
}

impl Builder<'_> {
    /// `key`, written at `span`, refused on a `kind` camera, naming the kinds it belongs to.
    fn refuse(&self, kind: &str, key: &str, span: Range<usize>) -> Error {
        let (keys, owner) = (keys_of(kind), owner_of(key));
        self.err(
            span,
            &format!("expected the {kind} camera's keys ({keys}), found \"{key}\" ({owner})"),
        )
    }

    /// The `[camera]` table: its kind, then the keys of that kind.
    pub(super) fn camera(&self, c: &Spanned<CameraT>) -> Result<(Camera, Option<Lens>), Error> {
        let span = c.span();
        let c = c.get_ref();
        let kind = match &c.kind {
            None => "perspective",
            Some(k) => match Projection::NAMES.iter().find(|n| **n == k.get_ref()) {
                Some(n) => n,
                None => {
                    return Err(self.err(
                        k.span(),
                        &format!(
                            "expected a camera kind ({}), found \"{}\"",
                            Projection::NAMES.join(", "),
                            k.get_ref()
                        ),
                    ))
                }
            },
        };
        if kind != "perspective" {
            return Ok((self.projected(kind, span, c)?, None));
        }
        if let Some(h) = &c.view_height {
            return Err(self.refuse("perspective", "view_height", h.span()));
        }
        let thesis = c.eye.is_some() || c.direction.is_some() || c.focal.is_some();
        // `up` belongs to both forms.
        let modern = c.position.is_some() || c.look_at.is_some() || c.fov.is_some();
        let camera = match (thesis, modern) {
            (true, true) => {
                let s = c.position.as_ref().map_or(span.clone(), Spanned::span);
                return Err(self.err(s, "expected either the thesis camera (eye, direction, focal) or position, look_at, fov, found keys of both"));
            }
            (true, false) => {
                let need = |what: &str| {
                    self.err(span.clone(), &format!("the camera needs the key \"{what}\" (thesis form: eye, direction, focal)"))
                };
                let eye = c.eye.as_ref().ok_or_else(|| need("eye"))?.get_ref().0;
                let dir = c.direction.as_ref().ok_or_else(|| need("direction"))?;
                let focal = c.focal.as_ref().ok_or_else(|| need("focal"))?.get_ref().0;
                if dir.get_ref().0 == DVec3::ZERO {
                    return Err(
                        self.err(dir.span(), "expected a non-zero view direction, found [0, 0, 0]")
                    );
                }
                self.oriented(eye, dir.get_ref().0, focal, c.up.as_ref())?
            }
            (false, _) => {
                let need = |what: &str| {
                    self.err(span.clone(), &format!("the camera needs the key \"{what}\" (position, look_at, fov; up is optional)"))
                };
                let eye = c.position.as_ref().ok_or_else(|| need("position"))?.get_ref().0;
                let look = c.look_at.as_ref().ok_or_else(|| need("look_at"))?;
                let fov = c.fov.as_ref().ok_or_else(|| need("fov"))?;
                let f = *fov.get_ref();
                if !(f > 0.0 && f < 180.0) {
                    return Err(self.err(fov.span(), &format!("expected a vertical field of view in degrees, between 0 and 180, found {f}")));
                }
                let dir = look.get_ref().0 - eye;
                if dir == DVec3::ZERO || !dir.is_finite() {
                    return Err(self
                        .err(look.span(), "expected a look_at point different from the position"));
                }
                let focal = 0.5 / (0.5 * f.to_radians()).tan();
                self.oriented(eye, dir, focal, c.up.as_ref())?
            }
        };
        let lens = match (&c.aperture, &c.focus_distance) {
            (None, None) => None,
            (a, fd) => Some(Lens {
                aperture: a.as_ref().map_or(0.0, |a| a.get_ref().0),
                focus_distance: fd.as_ref().map_or(camera.focal, |f| f.get_ref().0),
            }),
        };
        Ok((camera, lens))
    }

    /// The camera at `eye` looking along `dir`: the thesis's (up is the zenith) or, with
    /// an `up` key, one whose image-plane `v` is `up` made perpendicular to `dir`.
    pub(super) fn oriented(
        &self,
        eye: DVec3,
        dir: DVec3,
        focal: f64,
        up: Option<&Spanned<Vec3>>,
    ) -> Result<Camera, Error> {
        let Some(up) = up else { return Ok(Camera::thesis(eye, dir, focal)) };
        let d = dir.normalize();
        let u = d.cross(up.get_ref().0);
        if !(u.length() > 1e-9) {
            return Err(
                self.err(up.span(), "expected an up vector not parallel to the view direction")
            );
        }
        self.references.borrow_mut().camera_up = Some(up.get_ref().0);
        let u = u.normalize();
        Ok(Camera {
            eye,
            dir: d,
            look: dir,
            u,
            v: u.cross(d).normalize(),
            focal,
            ..Camera::default()
        })
    }

    /// An orthographic, panorama or fisheye camera (`kind` names it): placed like the
    /// perspective one, by `eye`, `direction` or `position`, `look_at`, and `up`.
    fn projected(&self, kind: &str, span: Range<usize>, c: &CameraT) -> Result<Camera, Error> {
        let spans = [
            ("focal", c.focal.as_ref().map(Spanned::span)),
            ("aperture", c.aperture.as_ref().map(Spanned::span)),
            ("focus_distance", c.focus_distance.as_ref().map(Spanned::span)),
            ("fov", c.fov.as_ref().filter(|_| kind != "fisheye").map(Spanned::span)),
            (
                "view_height",
                c.view_height.as_ref().filter(|_| kind != "orthographic").map(Spanned::span),
            ),
        ];
        if let Some((key, Some(s))) = spans.into_iter().find(|(_, s)| s.is_some()) {
            return Err(self.refuse(kind, key, s));
        }
        let need = |what: &str| {
            let keys = keys_of(kind);
            self.err(span.clone(), &format!("the {kind} camera needs the key \"{what}\" ({keys})"))
        };
        let thesis = c.eye.is_some() || c.direction.is_some();
        let modern = c.position.as_ref().or(c.look_at.as_ref());
        let (eye, dir, dir_span) = match (thesis, modern) {
            (true, Some(p)) => {
                return Err(self.err(
                    p.span(),
                    "expected either eye, direction or position, look_at, found keys of both",
                ));
            }
            (true, None) => {
                let eye = c.eye.as_ref().ok_or_else(|| need("eye"))?.get_ref().0;
                let d = c.direction.as_ref().ok_or_else(|| need("direction"))?;
                (eye, d.get_ref().0, d.span())
            }
            (false, _) => {
                let eye = c.position.as_ref().ok_or_else(|| need("position"))?.get_ref().0;
                let look = c.look_at.as_ref().ok_or_else(|| need("look_at"))?;
                (eye, look.get_ref().0 - eye, look.span())
            }
        };
        if dir == DVec3::ZERO || !dir.is_finite() {
            let msg = "expected a view direction that is not zero (a look_at point other than the position)";
            return Err(self.err(dir_span, msg));
        }
        let mut camera = self.oriented(eye, dir, 1.0, c.up.as_ref())?;
        camera.projection = match kind {
            "orthographic" => Projection::Orthographic {
                height: c.view_height.as_ref().ok_or_else(|| need("view_height"))?.get_ref().0,
            },
            "panorama" => Projection::Panorama,
            _ => Projection::Fisheye { fov: self.fisheye_fov(c.fov.as_ref())? },
        };
        Ok(camera)
    }

    /// A fisheye's `fov`: degrees in (0, 360], 180 when not given.
    fn fisheye_fov(&self, fov: Option<&Spanned<f64>>) -> Result<f64, Error> {
        let Some(f) = fov else { return Ok(180.0) };
        let x = *f.get_ref();
        if x > 0.0 && x <= 360.0 {
            return Ok(x);
        }
        let msg = format!(
            "expected a fisheye's field of view in degrees, greater than 0 and at most 360, found {x}"
        );
        Err(self.err(f.span(), &msg))
    }
}
