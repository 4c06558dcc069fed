//! The error-versus-time picture: log-log axes, one line per model through its
//! sample counts, vertical bars from the smallest to the largest error over the runs.
//!
//! Drawn with `plotters`' bitmap backend and no font support (no system fonts needed
//! on any machine): tick labels are drawn with the tiny built-in 5 × 7 pixel font
//! below, and the legend (which colour is which model) is in the markdown report.

use plotters::prelude::*;

/// One model's points: `(time in seconds, mean error, smallest, largest)`.
pub struct Series {
    /// The model's name (for the caller's legend).
    pub name: String,
    /// Points in order of sample count.
    pub points: Vec<(f64, f64, f64, f64)>,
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

/// Draws the plot into an RGB8 buffer of `w × h` pixels.
pub fn error_vs_time(series: &[Series], w: u32, h: u32) -> Result<Vec<u8>, String> {
    let mut buf = vec![255u8; (w * h * 3) as usize];
    let all: Vec<(f64, f64, f64, f64)> = series
        .iter()
        .flat_map(|s| s.points.iter().copied())
        .filter(|p| p.0 > 0.0 && p.2 > 0.0)
        .collect();
    let (x0, x1) = decade_range(all.iter().map(|p| p.0));
    let (y0, y1) = decade_range(all.iter().flat_map(|p| [p.2, p.3]));
    let err = |e: &dyn std::fmt::Display| e.to_string();
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let mut chart = ChartBuilder::on(&root)
            .margin_left(58)
            .margin_bottom(30)
            .margin_top(12)
            .margin_right(16)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(|e| err(&e))?;
        let grid = RGBColor(220, 220, 220);
        let mut ticks = Vec::new();
        for e in x0.log10().round() as i32..=x1.log10().round() as i32 {
            let x = 10f64.powi(e);
            chart.draw_series(LineSeries::new([(x, y0), (x, y1)], grid)).map_err(|e| err(&e))?;
            let (px, py) = chart.backend_coord(&(x, y0));
            ticks.push((px, py + 6, decade_label(e), true));
        }
        for e in y0.log10().round() as i32..=y1.log10().round() as i32 {
            let y = 10f64.powi(e);
            chart.draw_series(LineSeries::new([(x0, y), (x1, y)], grid)).map_err(|e| err(&e))?;
            let (px, py) = chart.backend_coord(&(x0, y));
            ticks.push((px - 6, py - 3, decade_label(e), false));
        }
        let frame = BLACK;
        chart
            .draw_series(LineSeries::new([(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)], frame))
            .map_err(|e| err(&e))?;
        for (k, s) in series.iter().enumerate() {
            let (c, _) = PALETTE[k % PALETTE.len()];
            let colour = RGBColor(c.0, c.1, c.2);
            let pts: Vec<(f64, f64, f64, f64)> =
                s.points.iter().copied().filter(|p| p.0 > 0.0 && p.1 > 0.0).collect();
            chart
                .draw_series(LineSeries::new(
                    pts.iter().map(|p| (p.0, p.1)),
                    colour.stroke_width(2),
                ))
                .map_err(|e| err(&e))?;
            chart
                .draw_series(pts.iter().map(|p| Circle::new((p.0, p.1), 4, colour.filled())))
                .map_err(|e| err(&e))?;
            chart
                .draw_series(
                    pts.iter()
                        .filter(|p| p.3 > p.2 && p.2 > 0.0)
                        .map(|p| ErrorBar::new_vertical(p.0, p.2, p.1, p.3, colour, 6)),
                )
                .map_err(|e| err(&e))?;
        }
        for (px, py, text, below) in ticks {
            let width = text.len() as i32 * 6;
            let (x, y) = if below { (px - width / 2, py) } else { (px - width, py) };
            draw_text(&root, &text, x, y).map_err(|e| err(&e))?;
        }
        root.present().map_err(|e| err(&e))?;
    }
    Ok(buf)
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

/// Draws `text` with the 5 × 7 font, top-left corner at `(x, y)`, one pixel of
/// spacing between characters.
fn draw_text<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    text: &str,
    x: i32,
    y: i32,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    for (k, ch) in text.chars().enumerate() {
        let rows = glyph(ch);
        for (r, bits) in rows.iter().enumerate() {
            for c in 0..5 {
                if bits & (0x10 >> c) != 0 {
                    area.draw_pixel((x + k as i32 * 6 + c, y + r as i32), &BLACK)?;
                }
            }
        }
    }
    Ok(())
}

/// A 5 × 7 glyph: seven rows, bit 4 is the leftmost column.
fn glyph(c: char) -> [u8; 7] {
    match c {
        '0' => [0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E],
        '1' => [0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E],
        '2' => [0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F],
        '3' => [0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E],
        '4' => [0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02],
        '5' => [0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E],
        '6' => [0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E],
        '7' => [0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08],
        '8' => [0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E],
        '9' => [0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C],
        '.' => [0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C],
        '-' => [0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00],
        'e' => [0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E],
        _ => [0; 7],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plot_draws_its_lines_in_the_model_colours() {
        let s = vec![Series {
            name: "a".into(),
            points: vec![
                (0.01, 0.1, 0.08, 0.12),
                (0.04, 0.025, 0.02, 0.03),
                (0.16, 0.006, 0.005, 0.007),
            ],
        }];
        let buf = error_vs_time(&s, 320, 240).unwrap_or_default();
        assert_eq!(buf.len(), 320 * 240 * 3);
        let (r, g, b) = PALETTE[0].0;
        let red = buf.chunks(3).filter(|p| p == &[r, g, b]).count();
        assert!(red > 100, "{red} pixels in the first model's colour");
        assert!(buf.chunks(3).any(|p| p == [0, 0, 0]), "labels and frame are black");
    }
}
