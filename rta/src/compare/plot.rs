//! The error-versus-time picture: log-log axes, one line per model through its
//! sample counts, vertical bars from the smallest to the largest error over the runs,
//! a title, axis labels and a legend.
//!
//! One drawing routine ([`draw`]) lays the picture out on a [`Canvas`]; two canvases
//! receive it: an SVG document (its text is the viewer's, so it stays sharp and
//! searchable) and an RGB8 raster for the PNG (text from a built-in bitmap font, no
//! system fonts needed).

use super::raster::{text_width, Anchor, Raster};
use std::fmt::Write as _;

/// One model's points: `(time in seconds, mean error, smallest, largest)`.
pub struct Series {
    /// The model's name, shown in the legend.
    pub name: String,
    /// Points in order of sample count.
    pub points: Vec<(f64, f64, f64, f64)>,
}

/// The plot's words.
pub struct Labels<'a> {
    /// Above the plot.
    pub title: &'a str,
    /// Under the horizontal axis.
    pub x: &'a str,
    /// Above the vertical axis.
    pub y: &'a str,
}

/// Line colours, in model order, with the names the report uses.
pub const PALETTE: &[((u8, u8, u8), &str)] = &[
    ((214, 39, 40), "red"),
    ((31, 119, 180), "blue"),
    ((44, 160, 44), "green"),
    ((255, 127, 14), "orange"),
    ((148, 103, 189), "purple"),
    ((140, 86, 75), "brown"),
    ((227, 119, 194), "pink"),
    ((127, 127, 127), "grey"),
    ((188, 189, 34), "olive"),
    ((23, 190, 207), "cyan"),
];

/// What [`draw`] needs of a picture; coordinates in pixels from the top left.
pub trait Canvas {
    /// A polyline `width` pixels wide.
    fn line(&mut self, points: &[(f64, f64)], c: [u8; 3], width: u32);
    /// A filled disc.
    fn dot(&mut self, at: (f64, f64), r: f64, c: [u8; 3]);
    /// Text whose baseline's anchor point is `at`; `size` is the font scale (1 = 8 px).
    fn text(&mut self, at: (f64, f64), text: &str, anchor: Anchor, size: u32);
}

impl Canvas for Raster {
    fn line(&mut self, points: &[(f64, f64)], c: [u8; 3], width: u32) {
        for w in points.windows(2) {
            Raster::line(self, w[0], w[1], c, width);
        }
    }
    fn dot(&mut self, at: (f64, f64), r: f64, c: [u8; 3]) {
        Raster::dot(self, at, r, c);
    }
    fn text(&mut self, at: (f64, f64), text: &str, anchor: Anchor, size: u32) {
        Raster::text(self, at, text, anchor, size, [0; 3]);
    }
}

/// An SVG document being written.
pub struct Svg(pub String);

impl Canvas for Svg {
    fn line(&mut self, points: &[(f64, f64)], c: [u8; 3], width: u32) {
        let pts: Vec<String> = points.iter().map(|p| format!("{:.1},{:.1}", p.0, p.1)).collect();
        let _ = writeln!(
            self.0,
            r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="{width}"/>"#,
            pts.join(" "),
            hex(c)
        );
    }
    fn dot(&mut self, at: (f64, f64), r: f64, c: [u8; 3]) {
        let _ = writeln!(
            self.0,
            r#"<circle cx="{:.1}" cy="{:.1}" r="{r}" fill="{}"/>"#,
            at.0,
            at.1,
            hex(c)
        );
    }
    fn text(&mut self, at: (f64, f64), text: &str, anchor: Anchor, size: u32) {
        let a = match anchor {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        };
        let _ = writeln!(
            self.0,
            r#"<text x="{:.1}" y="{:.1}" font-family="sans-serif" font-size="{}" text-anchor="{a}">{}</text>"#,
            at.0,
            at.1,
            11 * size,
            escape(text)
        );
    }
}

fn hex(c: [u8; 3]) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// Text as XML character data.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// The plot as RGB8, `w × h` pixels.
pub fn png(series: &[Series], labels: &Labels<'_>, w: u32, h: u32) -> Vec<u8> {
    let mut r = Raster::new(w, h, [255; 3]);
    draw(&mut r, series, labels, w, h);
    r.rgb
}

/// The plot as an SVG document of `w × h` user units.
pub fn svg(series: &[Series], labels: &Labels<'_>, w: u32, h: u32) -> String {
    let mut s = Svg(format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"#ffffff\"/>\n"
    ));
    draw(&mut s, series, labels, w, h);
    s.0.push_str("</svg>\n");
    s.0
}

/// Lays the plot out on `c`: frame, decade grid and tick labels, a line, dots and error
/// bars per series, title, axis labels, and the legend in the top right corner (where
/// error-against-time lines, falling to the right, leave room).
pub fn draw(c: &mut dyn Canvas, series: &[Series], labels: &Labels<'_>, w: u32, h: u32) {
    let all: Vec<(f64, f64, f64, f64)> = series
        .iter()
        .flat_map(|s| s.points.iter().copied())
        .filter(|p| p.0 > 0.0 && p.2 > 0.0)
        .collect();
    let (x0, x1) = decade_range(all.iter().map(|p| p.0));
    let (y0, y1) = decade_range(all.iter().flat_map(|p| [p.2, p.3]));
    let (left, right, top, bottom) = (70.0, f64::from(w) - 20.0, 48.0, f64::from(h) - 48.0);
    let px = |x: f64| left + (x.log10() - x0.log10()) / (x1.log10() - x0.log10()) * (right - left);
    let py =
        |y: f64| bottom - (y.log10() - y0.log10()) / (y1.log10() - y0.log10()) * (bottom - top);
    let grid = [220; 3];
    for e in x0.log10().round() as i32..=x1.log10().round() as i32 {
        let x = px(10f64.powi(e));
        c.line(&[(x, top), (x, bottom)], grid, 1);
        c.text((x, bottom + 16.0), &decade_label(e), Anchor::Middle, 1);
    }
    for e in y0.log10().round() as i32..=y1.log10().round() as i32 {
        let y = py(10f64.powi(e));
        c.line(&[(left, y), (right, y)], grid, 1);
        c.text((left - 6.0, y + 4.0), &decade_label(e), Anchor::End, 1);
    }
    c.line(&[(left, top), (right, top), (right, bottom), (left, bottom), (left, top)], [0; 3], 1);
    for (k, s) in series.iter().enumerate() {
        let colour = colour(k);
        let pts: Vec<&(f64, f64, f64, f64)> =
            s.points.iter().filter(|p| p.0 > 0.0 && p.1 > 0.0).collect();
        let line: Vec<(f64, f64)> = pts.iter().map(|p| (px(p.0), py(p.1))).collect();
        c.line(&line, colour, 2);
        for p in &pts {
            c.dot((px(p.0), py(p.1)), 4.0, colour);
            if p.3 > p.2 && p.2 > 0.0 {
                let x = px(p.0);
                c.line(&[(x, py(p.2)), (x, py(p.3))], colour, 1);
                for y in [py(p.2), py(p.3)] {
                    c.line(&[(x - 3.0, y), (x + 3.0, y)], colour, 1);
                }
            }
        }
    }
    // The title is drawn twice as large where it fits.
    let size = if text_width(labels.title, 2) <= f64::from(w) - 20.0 { 2 } else { 1 };
    c.text((f64::from(w) / 2.0, 24.0), labels.title, Anchor::Middle, size);
    c.text(((left + right) / 2.0, f64::from(h) - 12.0), labels.x, Anchor::Middle, 1);
    c.text((left, top - 8.0), labels.y, Anchor::Start, 1);
    let widest = series.iter().map(|s| text_width(&s.name, 1)).fold(0.0, f64::max);
    let lx = right - widest - 40.0;
    for (k, s) in series.iter().enumerate() {
        let y = top + 18.0 + 16.0 * k as f64;
        c.line(&[(lx, y - 4.0), (lx + 22.0, y - 4.0)], colour(k), 2);
        c.text((lx + 30.0, y), &s.name, Anchor::Start, 1);
    }
}

fn colour(k: usize) -> [u8; 3] {
    let (r, g, b) = PALETTE[k % PALETTE.len()].0;
    [r, g, b]
}

/// Powers of ten enclosing `values` (at least one decade).
fn decade_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && *v > 0.0) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.1, 1.0);
    }
    let (a, mut b) = (lo.log10().floor(), hi.log10().ceil());
    if b <= a {
        b = a + 1.0;
    }
    (10f64.powf(a), 10f64.powf(b))
}

fn decade_label(e: i32) -> String {
    match e {
        0 => "1".to_owned(),
        1 => "10".to_owned(),
        2 => "100".to_owned(),
        -1 => "0.1".to_owned(),
        -2 => "0.01".to_owned(),
        _ => format!("1e{e}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one() -> Vec<Series> {
        vec![Series {
            name: "a<b".into(),
            points: vec![
                (0.01, 0.1, 0.08, 0.12),
                (0.04, 0.025, 0.02, 0.03),
                (0.16, 0.006, 0.005, 0.007),
            ],
        }]
    }

    const LABELS: Labels<'static> = Labels { title: "T", x: "seconds", y: "relMSE" };

    #[test]
    fn the_png_draws_its_lines_in_the_model_colours_and_its_words_in_black() {
        let buf = png(&one(), &LABELS, 320, 240);
        assert_eq!(buf.len(), 320 * 240 * 3);
        let (r, g, b) = PALETTE[0].0;
        let red = buf.chunks(3).filter(|p| p == &[r, g, b]).count();
        assert!(red > 100, "{red} pixels in the first model's colour");
        // The title sits in the top band, above the frame.
        let title = buf[..320 * 30 * 3].chunks(3).filter(|p| p == &[0, 0, 0]).count();
        assert!(title > 10, "{title} black pixels of the title");
    }

    #[test]
    fn the_svg_carries_the_title_axis_labels_and_an_escaped_legend() {
        let s = svg(&one(), &LABELS, 320, 240);
        assert!(s.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""));
        assert!(s.ends_with("</svg>\n"));
        for t in
            [">T</text>", ">seconds</text>", ">relMSE</text>", ">a&lt;b</text>", ">0.01</text>"]
        {
            assert!(s.contains(t), "{t} in the SVG");
        }
        assert_eq!(s.matches("<circle").count(), 3, "a dot per point");
    }
}
