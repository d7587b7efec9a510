//! Figures with plotters, as SVG and PNG: the one style of every figure (2 px lines in the
//! Okabe-Ito palette, axis labels with quantity and unit, tick labels without spurious
//! decimals, room for the last tick), and the trace reading with min/max decimation.
use plotters::prelude::*;
use std::collections::HashMap;
use std::path::Path;

pub use super::decimate::{read_columns, read_derived, Derived, MinMax};

/// A named series of (x, y) points.
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    /// Drawn translucent, without a legend entry (one of many runs) when true.
    pub faint: bool,
}

/// One panel of a figure.
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
}

/// The Okabe-Ito colour-blind-safe palette, in drawing order (black last: the axes are
/// black; the palette's yellow left out: it vanishes on white).
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
];

/// The `k`-th palette colour (cycling).
pub fn color(k: usize) -> RGBColor {
    PALETTE[k % PALETTE.len()]
}

/// Data lines: this many pixels wide.
pub const LINE_PX: u32 = 2;

/// A tick label for `v` on an axis spanning `span`: as many decimals as the span needs,
/// trailing zeros dropped ("4500", "0.05", never "4500.0" or "-0").
pub fn tick_label(v: f64, span: f64) -> String {
    let d = if span > 0.0 && span.is_finite() {
        (2.0 - span.log10().floor()).clamp(0.0, 12.0) as usize
    } else {
        3
    };
    let s = format!("{v:.d$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

/// The largest magnitude an axis end takes: beyond it a range's width overflows to inf.
const AXIS_MAX: f64 = 1e300;

/// An axis range plotters' tick search (`key_points`) finishes on, whatever it is given
/// (issue 31: an infinite range loops there for ever): non-finite ends are dropped (both:
/// 0..1), ends clamped to ±1e300, ends swapped into order, and a range narrower than 1e-14
/// of its magnitude (a tick step still tens of float spacings) widened to
/// that about its middle. Every range a finite figure had is returned unchanged.
pub fn axis(lo: f64, hi: f64) -> std::ops::Range<f64> {
    let (lo, hi) = match (lo.is_finite(), hi.is_finite()) {
        (true, true) => (lo.min(hi), lo.max(hi)),
        (true, false) => (lo, lo),
        (false, true) => (hi, hi),
        (false, false) => (0.0, 1.0),
    };
    let (lo, hi) = (lo.clamp(-AXIS_MAX, AXIS_MAX), hi.clamp(-AXIS_MAX, AXIS_MAX));
    let min_width = lo.abs().max(hi.abs()) * 1e-14;
    if hi - lo >= min_width {
        return lo..hi;
    }
    let mid = lo * 0.5 + hi * 0.5;
    (mid - min_width)..(mid + min_width)
}

fn bounds(panel: &Panel) -> ((f64, f64), (f64, f64)) {
    let mut x = (f64::INFINITY, f64::NEG_INFINITY);
    let mut y = (f64::INFINITY, f64::NEG_INFINITY);
    for s in &panel.series {
        for &(a, b) in &s.points {
            if a.is_finite() && b.is_finite() {
                x = (x.0.min(a), x.1.max(a));
                y = (y.0.min(b), y.1.max(b));
            }
        }
    }
    if !x.0.is_finite() {
        return ((0.0, 1.0), (0.0, 1.0));
    }
    let pad = ((y.1 - y.0) * 0.05).max(1e-9);
    ((x.0, x.1.max(x.0 + 1e-9)), (y.0 - pad, y.1 + pad))
}

/// One panel's axes, grid and lines (2 px, palette colours, faint ones translucent).
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    p: &Panel,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let er = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("{e}");
    let ((x0, x1), (y0, y1)) = bounds(p);
    // the right margin leaves room for the last x tick's label (it was cut in half)
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 17))
        .margin(8)
        .margin_right(36)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d(axis(x0, x1), axis(y0, y1))
        .map_err(er)?;
    let (xs, ys) = (x1 - x0, y1 - y0);
    chart
        .configure_mesh()
        .x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .x_label_formatter(&|v| tick_label(*v, xs))
        .y_label_formatter(&|v| tick_label(*v, ys))
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .light_line_style(BLACK.mix(0.05))
        .bold_line_style(BLACK.mix(0.12))
        .draw()
        .map_err(er)?;
    let mut k = 0;
    for s in &p.series {
        let c = color(k);
        k += 1;
        if s.faint {
            let style = c.mix(0.35).stroke_width(LINE_PX);
            chart
                .draw_series(LineSeries::new(s.points.iter().copied(), style))
                .map_err(er)?;
            continue;
        }
        chart
            .draw_series(LineSeries::new(
                s.points.iter().copied(),
                c.stroke_width(LINE_PX),
            ))
            .map_err(er)?
            .label(s.name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], c.stroke_width(3)));
    }
    if p.series.iter().any(|s| !s.faint) {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(er)?;
    }
    Ok(())
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    panels: &[Panel],
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
    let root = root
        .titled(title, ("sans-serif", 24))
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    let areas = root.split_evenly((panels.len(), 1));
    for (area, p) in areas.iter().zip(panels) {
        draw_panel(area, p)?;
    }
    root.present().map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(())
}

/// Writes `stem.svg` and `stem.png`.
pub fn figure(stem: &Path, title: &str, panels: &[Panel]) -> anyhow::Result<()> {
    let h = 300 * panels.len() as u32 + 40;
    let svg = stem.with_extension("svg");
    draw(
        SVGBackend::new(&svg, (1000, h)).into_drawing_area(),
        title,
        panels,
    )
    .map_err(|e| drawing_failed(&svg, e))?;
    let png = stem.with_extension("png");
    draw(
        BitMapBackend::new(&png, (1000, h)).into_drawing_area(),
        title,
        panels,
    )
    .map_err(|e| drawing_failed(&png, e))?;
    Ok(())
}

/// A figure that could not be written: an I/O failure naming the file (exit 74).
pub fn drawing_failed(path: &Path, e: anyhow::Error) -> anyhow::Error {
    crate::error::Error::io(
        path,
        "writing the figure",
        std::io::Error::other(e.to_string()),
    )
    .into()
}

/// The series `y * scale + offset` against `x` from columns `c`.
pub fn series(
    c: &HashMap<String, Vec<f64>>,
    x: &str,
    y: &str,
    name: &str,
    scale: f64,
    offset: f64,
) -> Series {
    let points = c[x]
        .iter()
        .zip(&c[y])
        .map(|(a, b)| (*a, b * scale + offset))
        .collect();
    Series {
        name: name.into(),
        points,
        faint: false,
    }
}

#[cfg(test)]
mod tests {
    use super::axis;
    use plotters::coord::ranged1d::Ranged;
    use plotters::coord::types::RangedCoordf64;

    /// Issue 31: plotters' ticks on any range `axis` makes finish (each in a thread with a
    /// deadline: a loop fails the test instead of hanging it).
    #[test]
    fn ticks_finish_on_any_range() {
        let (inf, nan) = (f64::INFINITY, f64::NAN);
        let cases = [
            (0.0, inf),
            (-inf, inf),
            (nan, 1.0),
            (nan, nan),
            (0.0, 0.0),
            (5.0, 5.0),
            (1e300, 1e300),
            (-1e300, 1e300),
            (0.0, 1e300),
            (-f64::MAX, f64::MAX),
            (1e300, 1e300 + 1e285),
            (3.0, 1.0),
            (0.0, 1e-300),
            (0.0, 0.05),
            (5000.0, 5000.0 + 1e-10),
        ];
        for (lo, hi) in cases {
            let r = axis(lo, hi);
            assert!(r.start.is_finite() && r.end.is_finite() && r.start <= r.end);
            let (tx, rx) = std::sync::mpsc::channel();
            std::thread::spawn(move || {
                let n = RangedCoordf64::from(r).key_points(10).len();
                let _ = tx.send(n);
            });
            let n = rx.recv_timeout(std::time::Duration::from_secs(5));
            assert!(n.is_ok_and(|n| n <= 11), "ticks of {lo}..{hi}: {n:?}");
        }
        // a finite figure's range is kept as it was
        assert_eq!(axis(0.0, 0.05), 0.0..0.05);
        assert_eq!(
            axis(4999.999999999, 5000.000000001),
            4999.999999999..5000.000000001
        );
    }
}
