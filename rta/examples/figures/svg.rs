//! The walkthrough's labelled diagrams, written as SVG from the code they explain: the
//! camera (chapter 2), reflection and refraction (figs. 2.3 and 2.4) and the microfacet
//! distributions (fig. 2.8). SVG keeps the labels sharp and the files small; every
//! coordinate in them is computed by `rta1` (`Camera::ray`, `optics`, `microfacet`).

use super::Figure;
use glam::DVec3;
use rta1::camera::Camera;
use rta1::optics::{critical_angle, reflect, refract};
use std::fmt::Write as _;
use std::path::Path;

/// An SVG drawing being written: a canvas in pixels, y down.
pub struct Svg {
    width: u32,
    height: u32,
    body: String,
}

const INK: &str = "#222";

impl Svg {
    /// An empty drawing of `width × height` pixels.
    pub fn new(width: u32, height: u32) -> Svg {
        Svg { width, height, body: String::new() }
    }

    /// A segment; `arrow` puts an arrow head at `b`; `dash` draws it dashed.
    pub fn line(&mut self, a: (f64, f64), b: (f64, f64), colour: &str, width: f64, arrow: bool) {
        let _ = write!(
            self.body,
            r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{colour}" stroke-width="{width}"/>"#,
            a.0, a.1, b.0, b.1
        );
        if arrow {
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let l = (dx * dx + dy * dy).sqrt().max(1e-9);
            let (ux, uy) = (dx / l, dy / l);
            let p1 = (b.0 - 10.0 * ux + 4.0 * uy, b.1 - 10.0 * uy - 4.0 * ux);
            let p2 = (b.0 - 10.0 * ux - 4.0 * uy, b.1 - 10.0 * uy + 4.0 * ux);
            let _ = write!(
                self.body,
                r#"<polygon points="{:.1},{:.1} {:.1},{:.1} {:.1},{:.1}" fill="{colour}"/>"#,
                b.0, b.1, p1.0, p1.1, p2.0, p2.1
            );
        }
        self.body.push('\n');
    }

    /// A dashed segment.
    pub fn dashed(&mut self, a: (f64, f64), b: (f64, f64), colour: &str) {
        let _ = writeln!(
            self.body,
            r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{colour}" stroke-width="1" stroke-dasharray="4 3"/>"#,
            a.0, a.1, b.0, b.1
        );
    }

    /// A filled polygon.
    pub fn polygon(&mut self, points: &[(f64, f64)], fill: &str, stroke: &str) {
        let pts: Vec<String> = points.iter().map(|p| format!("{:.1},{:.1}", p.0, p.1)).collect();
        let _ = writeln!(
            self.body,
            r#"<polygon points="{}" fill="{fill}" stroke="{stroke}" stroke-width="1"/>"#,
            pts.join(" ")
        );
    }

    /// An open curve through `points`.
    pub fn polyline(&mut self, points: &[(f64, f64)], colour: &str, width: f64) {
        let pts: Vec<String> = points.iter().map(|p| format!("{:.1},{:.1}", p.0, p.1)).collect();
        let _ = writeln!(
            self.body,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="{width}"/>"#,
            pts.join(" ")
        );
    }

    /// A dot of radius `r`.
    pub fn dot(&mut self, p: (f64, f64), r: f64, colour: &str) {
        let _ = writeln!(
            self.body,
            r#"<circle cx="{:.1}" cy="{:.1}" r="{r}" fill="{colour}"/>"#,
            p.0, p.1
        );
    }

    /// A label; `anchor` is `start`, `middle` or `end`; `italic` for a symbol.
    pub fn text(&mut self, p: (f64, f64), s: &str, size: f64, anchor: &str, colour: &str) {
        let s = s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
        let _ = writeln!(
            self.body,
            r#"<text x="{:.1}" y="{:.1}" font-family="sans-serif" font-size="{size}" text-anchor="{anchor}" fill="{colour}">{s}</text>"#,
            p.0, p.1
        );
    }

    /// The arc of radius `r` around `c` from angle `a0` to `a1` (radians, counter-clockwise
    /// on the page, 0 along +x).
    pub fn arc(&mut self, c: (f64, f64), r: f64, a0: f64, a1: f64, colour: &str) {
        let pts: Vec<(f64, f64)> = (0..=24)
            .map(|k| {
                let a = a0 + (a1 - a0) * f64::from(k) / 24.0;
                (c.0 + r * a.cos(), c.1 - r * a.sin())
            })
            .collect();
        self.polyline(&pts, colour, 1.0);
    }

    /// Writes `outdir/name` and returns the figure with its notes.
    pub fn save(
        self,
        outdir: &Path,
        name: &str,
        notes: Vec<(&'static str, f64)>,
    ) -> Result<Figure, rta::Error> {
        let text = format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n{}</svg>\n",
            self.body,
            w = self.width,
            h = self.height
        );
        let path = outdir.join(name);
        rta2::store::write_atomic(&path, |w| w.write_all(text.as_bytes()))
            .map_err(|e| rta::Error::Runtime(format!("{}: {e}", path.display())))?;
        Ok(Figure { path, size: (self.width, self.height), notes })
    }
}

/// The observer of §4.3.1–4.3.3, drawn from `Camera::ray`: the eye, the image plane at
/// `O = EYE + df·DIRVISION` with a 4 × 3 grid of pixel cells, `u` and `v`, and the ray
/// through the centre of pixel (2, 0). The 3-D points are drawn in an oblique
/// projection (depth along `DIRVISION` goes up and to the right). Notes: the distance
/// from the drawn `P` to the image plane, and from `P` to `O + y·v + x·u` with the
/// chapter's formula.
pub fn camera(outdir: &Path) -> Result<Figure, rta::Error> {
    let (nx, ny, df) = (4u32, 3u32, 2.0);
    let cam = Camera::thesis(DVec3::ZERO, DVec3::Y, df);
    // World → page: x right, z up, depth y drawn at 35° up and to the right, foreshortened.
    let scale = 200.0;
    let to = |p: DVec3| {
        let (c, s) = (35f64.to_radians().cos(), 35f64.to_radians().sin());
        (90.0 + scale * (p.x + 0.55 * p.y * c), 330.0 - scale * (p.z + 0.55 * p.y * s))
    };
    let mut svg = Svg::new(640, 380);
    let o = cam.eye + df * cam.dir;
    let corner = |px: f64, py: f64| {
        // The image-plane point at continuous pixel coordinates (px, py).
        let r = cam.ray(px, py, nx, ny);
        r.at(df / r.dir.dot(cam.dir))
    };
    let (w, h) = (f64::from(nx), f64::from(ny));
    svg.polygon(
        &[to(corner(0.0, 0.0)), to(corner(w, 0.0)), to(corner(w, h)), to(corner(0.0, h))],
        "#eef3ff",
        "#5570aa",
    );
    for i in 1..nx {
        svg.line(to(corner(f64::from(i), 0.0)), to(corner(f64::from(i), h)), "#99aacc", 0.8, false);
    }
    for j in 1..ny {
        svg.line(to(corner(0.0, f64::from(j))), to(corner(w, f64::from(j))), "#99aacc", 0.8, false);
    }
    // The pixel cell (2, 0) shaded, its centre P.
    let (pi, pj) = (2.0, 0.0);
    svg.polygon(
        &[
            to(corner(pi, pj)),
            to(corner(pi + 1.0, pj)),
            to(corner(pi + 1.0, pj + 1.0)),
            to(corner(pi, pj + 1.0)),
        ],
        "#ffd27a",
        "#aa7700",
    );
    let p = corner(pi + 0.5, pj + 0.5);
    // The chapter's formula for the same point.
    let t = 1.0 / h;
    let (x, y) = ((pi + 0.5 - w / 2.0) * t, (h / 2.0 - (pj + 0.5)) * t);
    let formula = o + y * cam.v + x * cam.u;
    // Eye, DIRVISION, df.
    svg.dashed(to(cam.eye), to(o), "#666");
    svg.dot(to(cam.eye), 4.0, INK);
    svg.text((to(cam.eye).0 - 8.0, to(cam.eye).1 + 18.0), "EYE", 15.0, "middle", INK);
    let mid = to(cam.eye + 0.5 * df * cam.dir);
    svg.text((mid.0 + 4.0, mid.1 + 16.0), "df", 15.0, "start", "#444");
    svg.line(to(o), to(o + 1.3 * cam.dir), "#666", 1.2, true);
    let d_end = to(o + 1.3 * cam.dir);
    svg.text((d_end.0 + 6.0, d_end.1 + 14.0), "DIRVISION", 13.0, "start", "#444");
    // O, u, v.
    svg.dot(to(o), 3.5, "#1a3a8a");
    svg.text((to(o).0 - 6.0, to(o).1 + 16.0), "O", 15.0, "end", "#1a3a8a");
    svg.line(to(o), to(o + 0.42 * cam.u), "#c0392b", 2.0, true);
    let ue = to(o + 0.42 * cam.u);
    svg.text((ue.0 + 2.0, ue.1 + 16.0), "u = DIRVISION × CENIT", 13.0, "start", "#c0392b");
    svg.line(to(o), to(o + 0.42 * cam.v), "#1e8449", 2.0, true);
    let ve = to(o + 0.42 * cam.v);
    svg.text((ve.0 - 6.0, ve.1 + 20.0), "v = u × DIRVISION", 13.0, "end", "#1e8449");
    // The ray through P.
    svg.line(to(cam.eye), to(cam.eye + 1.35 * (p - cam.eye)), "#aa7700", 1.6, true);
    svg.dot(to(p), 3.5, "#aa7700");
    let top = to(corner(0.0, 0.0)).1;
    svg.text((to(p).0, top - 8.0), "P: centre of pixel (2, 0)", 13.0, "middle", "#7a5500");
    // The cell size.
    let c0 = to(corner(3.0, 3.0));
    let c1 = to(corner(4.0, 3.0));
    svg.text(((c0.0 + c1.0) / 2.0, c0.1 + 16.0), "tx = 1/ny", 12.0, "middle", "#5570aa");
    let r0 = to(corner(4.0, 2.0));
    svg.text((r0.0 + 6.0, r0.1 + 22.0), "ty = 1/ny", 12.0, "start", "#5570aa");
    let tl = to(corner(0.0, 0.0));
    svg.text((tl.0 - 4.0, tl.1 + 14.0), "pixel (0, 0)", 12.0, "end", "#5570aa");
    svg.text(
        (320.0, 372.0),
        "image plane, 1 unit tall, nx × ny = 4 × 3 cells",
        13.0,
        "middle",
        "#5570aa",
    );
    let notes = vec![
        ("distance of P from the image plane", ((p - cam.eye).dot(cam.dir) - df).abs()),
        ("distance of P from O + y·v + x·u", (p - formula).length()),
    ];
    svg.save(outdir, "ch2_camera.svg", notes)
}

/// Figs. 2.3 and 2.4 — the geometry of reflection and refraction, from `rta1::optics`,
/// labelled. Left: a ray at θi = 45° onto a mirror and `R = I − 2(N·I)N`. Middle: the
/// same ray entering glass of index 1.5, bent to θt = asin(sin θi / 1.5). Right: rays
/// leaving the glass at 20°, 35°, just under θc, 50° and 65°: past the critical angle
/// `refract` returns `None` and the thesis traces the mirror direction (red). Notes:
/// the critical angle, θt at 45°, and how many rays are totally reflected.
pub fn optics(outdir: &Path) -> Result<Figure, rta::Error> {
    let panel = 250.0;
    let mut svg = Svg::new(3 * 250 + 20, 280);
    let n = DVec3::Y;
    let mut tir_rays = 0.0;
    let mut theta_t = 0.0;
    let th_c = critical_angle(1.5, 1.0);
    for p in 0..3 {
        let x0 = f64::from(p) * (panel + 10.0);
        let origin = (x0 + panel / 2.0, 140.0);
        let at = |v: DVec3| (origin.0 + 95.0 * v.x, origin.1 - 95.0 * v.y);
        let below = if p == 0 { "#dddddd" } else { "#dde9ff" };
        svg.polygon(
            &[(x0, origin.1), (x0 + panel, origin.1), (x0 + panel, 260.0), (x0, 260.0)],
            below,
            "none",
        );
        svg.line((x0 + 5.0, origin.1), (x0 + panel - 5.0, origin.1), INK, 1.5, false);
        let (n_end, label_n) = if p == 2 { (-n * 1.15, "N") } else { (n * 1.15, "N") };
        svg.dashed(at(-n_end), at(n_end), "#777");
        svg.text((at(n_end).0 + 5.0, at(n_end).1 + 12.0), label_n, 14.0, "start", "#555");
        let title =
            ["reflection (fig. 2.3)", "refraction into glass (fig. 2.4)", "leaving the glass: TIR"];
        svg.text((origin.0, 18.0), title[p as usize], 13.0, "middle", INK);
        let medium = if p == 0 { ["air", "mirror"] } else { ["air, n = 1", "glass, n = 1.5"] };
        svg.text((x0 + 8.0, origin.1 - 8.0), medium[0], 12.0, "start", "#555");
        svg.text((x0 + 8.0, 252.0), medium[1], 12.0, "start", "#555");
        if p < 2 {
            let th = 45f64.to_radians();
            let i = DVec3::new(th.sin(), -th.cos(), 0.0);
            svg.line(at(-i), at(DVec3::ZERO), INK, 1.6, true);
            svg.text((at(-i).0 - 4.0, at(-i).1 - 4.0), "I", 14.0, "end", INK);
            // θi between −I and N.
            svg.arc(
                origin,
                34.0,
                std::f64::consts::FRAC_PI_2,
                std::f64::consts::FRAC_PI_2 + th,
                INK,
            );
            svg.text((origin.0 - 20.0, origin.1 - 40.0), "θi", 13.0, "middle", INK);
            if p == 0 {
                let r = reflect(i, n);
                svg.line(at(DVec3::ZERO), at(r), "#1f4fd0", 1.8, true);
                svg.text(
                    (at(r).0 + 4.0, at(r).1 - 4.0),
                    "R = I − 2(N·I)N",
                    13.0,
                    "start",
                    "#1f4fd0",
                );
                svg.arc(
                    origin,
                    44.0,
                    std::f64::consts::FRAC_PI_4,
                    std::f64::consts::FRAC_PI_2,
                    "#1f4fd0",
                );
                svg.text((origin.0 + 40.0, origin.1 - 12.0), "θr = θi", 13.0, "start", "#1f4fd0");
            } else if let Some(t) = refract(i, n, 1.0 / 1.5) {
                theta_t = t.x.asin().to_degrees();
                svg.line(at(DVec3::ZERO), at(t), "#138a36", 1.8, true);
                svg.text((at(t).0 + 4.0, at(t).1 + 4.0), "T", 14.0, "start", "#138a36");
                let a = t.x.asin();
                svg.arc(
                    origin,
                    40.0,
                    -std::f64::consts::FRAC_PI_2,
                    -std::f64::consts::FRAC_PI_2 + a,
                    "#138a36",
                );
                svg.text((origin.0 + 14.0, origin.1 + 56.0), "θt", 13.0, "start", "#138a36");
                svg.text(
                    (origin.0 + 60.0, origin.1 - 60.0),
                    &format!("θi = 45°, θt = {theta_t:.1}°"),
                    12.0,
                    "start",
                    "#138a36",
                );
            }
        } else {
            let list = [20.0, 35.0, th_c.to_degrees() - 0.5, 50.0, 65.0];
            for deg in list {
                let th = f64::to_radians(deg);
                // From below, inside the glass, travelling up and to the right.
                let i = DVec3::new(th.sin(), th.cos(), 0.0);
                svg.line(at(-i), at(DVec3::ZERO), INK, 1.2, true);
                match refract(i, -n, 1.5) {
                    Some(t) => svg.line(at(DVec3::ZERO), at(t), "#138a36", 1.4, true),
                    None => {
                        tir_rays += 1.0;
                        svg.line(at(DVec3::ZERO), at(reflect(i, -n)), "#c0392b", 1.4, true);
                    }
                }
            }
            svg.arc(
                origin,
                60.0,
                -std::f64::consts::FRAC_PI_2 - th_c,
                -std::f64::consts::FRAC_PI_2,
                "#7a5500",
            );
            svg.text(
                (x0 + 8.0, origin.1 + 100.0),
                &format!("θc = asin(1/1.5) = {:.1}°", th_c.to_degrees()),
                12.0,
                "start",
                "#7a5500",
            );
            svg.text((x0 + panel - 6.0, origin.1 + 16.0), "total internal", 12.0, "end", "#c0392b");
            svg.text((x0 + panel - 6.0, origin.1 + 30.0), "reflection", 12.0, "end", "#c0392b");
        }
    }
    let notes = vec![
        ("critical angle of glass (1.5) to air, degrees", th_c.to_degrees()),
        ("refraction angle into glass at 45°, degrees", theta_t),
        ("rays totally reflected in the right panel", tir_rays),
    ];
    svg.save(outdir, "fig2_3_2_4_optics.svg", notes)
}

/// Fig. 2.8 — the microfacet distributions of `rta1::illum::microfacet` for one mean
/// slope m = 0.5, with axes and a legend: left `D(α) cos α / D(0)` for α from −90° to
/// 90°, right `D(α) / D(0)` on a logarithmic axis from 0° to 90°, where the tails
/// differ by orders of magnitude. Notes: each `D(45°) cos 45° / D(0)` and `D(80°) / D(0)`.
pub fn microfacet_curves(outdir: &Path) -> Result<Figure, rta::Error> {
    use rta1::illum::microfacet::{Distribution, Microfacets};
    let m = 0.5;
    let curves = [
        (Microfacets::One(Distribution::Beckmann, m), "#1f4fd0", "Beckmann"),
        (Microfacets::One(Distribution::Gaussian, m), "#138a36", "Gaussian (Torrance–Sparrow)"),
        (Microfacets::One(Distribution::TrowbridgeReitz, m), "#c0392b", "Trowbridge–Reitz"),
        (Microfacets::Phong(2.0 / (m * m) - 2.0), "#e67e00", "Phong cosⁿ α, n = 2/m² − 2"),
    ];
    let mut svg = Svg::new(760, 300);
    // Left panel: linear.
    let (lx, ly, lw, lh) = (50.0, 30.0, 300.0, 220.0);
    let left = |deg: f64, y: f64| (lx + (deg + 90.0) / 180.0 * lw, ly + lh - y * lh);
    // Right panel: log10 from 1 down to 1e-6.
    let (rx, rw) = (440.0, 300.0);
    let right = |deg: f64, y: f64| {
        let l = y.max(1e-6).log10(); // 0 … −6
        (rx + deg / 90.0 * rw, ly - l / 6.0 * lh)
    };
    for (x0, w) in [(lx, lw), (rx, rw)] {
        svg.line((x0, ly + lh), (x0 + w, ly + lh), INK, 1.0, false);
        svg.line((x0, ly + lh), (x0, ly - 5.0), INK, 1.0, false);
    }
    for deg in [-90.0, -60.0, -30.0, 0.0, 30.0, 60.0, 90.0] {
        let p = left(deg, 0.0);
        svg.line(p, (p.0, p.1 + 4.0), INK, 1.0, false);
        svg.text((p.0, p.1 + 17.0), &format!("{deg}°"), 11.0, "middle", INK);
    }
    for y in [0.0, 0.25, 0.5, 0.75, 1.0] {
        let p = left(-90.0, y);
        svg.line((p.0 - 4.0, p.1), p, INK, 1.0, false);
        svg.text((p.0 - 7.0, p.1 + 4.0), &format!("{y}"), 11.0, "end", INK);
    }
    for deg in [0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0] {
        let p = right(deg, 1e-6);
        svg.line(p, (p.0, p.1 + 4.0), INK, 1.0, false);
        svg.text((p.0, p.1 + 17.0), &format!("{deg}°"), 11.0, "middle", INK);
    }
    for e in 0..=6 {
        let p = right(0.0, 10f64.powi(-e));
        svg.line((p.0 - 4.0, p.1), p, INK, 1.0, false);
        let label = if e == 0 { String::from("1") } else { format!("1e-{e}") };
        svg.text((p.0 - 7.0, p.1 + 4.0), &label, 11.0, "end", INK);
    }
    svg.text((lx + lw / 2.0, ly + lh + 36.0), "α, angle between N and H", 12.0, "middle", INK);
    svg.text((rx + rw / 2.0, ly + lh + 36.0), "α (log scale of D)", 12.0, "middle", INK);
    svg.text((lx - 40.0, ly - 12.0), "D(α) cos α / D(0)", 12.0, "start", INK);
    svg.text((rx - 40.0, ly - 12.0), "D(α) / D(0)", 12.0, "start", INK);
    let mut notes = Vec::new();
    for (k, (d, colour, name)) in curves.iter().enumerate() {
        let rel = |deg: f64| {
            let c = f64::to_radians(deg).cos();
            d.eval(c) * c / d.eval(1.0)
        };
        let lin: Vec<(f64, f64)> = (0..=360)
            .map(|s| {
                let deg = -90.0 + f64::from(s) * 0.5;
                left(deg, rel(deg))
            })
            .collect();
        svg.polyline(&lin, colour, 1.8);
        let log: Vec<(f64, f64)> = (0..=179)
            .map(|s| {
                let deg = f64::from(s) * 0.5;
                right(deg, d.eval(f64::to_radians(deg).cos()) / d.eval(1.0))
            })
            .collect();
        svg.polyline(&log, colour, 1.8);
        let ly_k = ly + 0.62 * lh + 16.0 * k as f64;
        svg.line((rx + 10.0, ly_k - 4.0), (rx + 30.0, ly_k - 4.0), colour, 2.5, false);
        svg.text((rx + 35.0, ly_k), name, 11.0, "start", INK);
        notes.push((rel(45.0), d.eval(80f64.to_radians().cos()) / d.eval(1.0)));
    }
    svg.text((rx + 10.0, ly + 0.62 * lh - 16.0), "m = 0.5", 11.0, "start", INK);
    let notes = vec![
        ("Beckmann D(45°) cos 45° / D(0)", notes[0].0),
        ("Gaussian D(45°) cos 45° / D(0)", notes[1].0),
        ("Trowbridge-Reitz D(45°) cos 45° / D(0)", notes[2].0),
        ("Phong D(45°) cos 45° / D(0)", notes[3].0),
        ("Beckmann D(80°) / D(0)", notes[0].1),
        ("Trowbridge-Reitz D(80°) / D(0)", notes[2].1),
    ];
    svg.save(outdir, "fig2_8_microfacets.svg", notes)
}
