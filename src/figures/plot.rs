//! Figures with plotters, as SVG and PNG (axes with units, legends): the paper's Fig. 9
//! (segment position), Fig. 10 (orientation), Fig. 11 (sensor force/torque) from one run,
//! Fig. 12 (the same over Monte Carlo runs), and compare overlays.
use plotters::prelude::*;
use std::collections::HashMap;
use std::path::Path;

/// A named series of (x, y) points.
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    /// Draw in the background colour cycle (thin, no legend entry) when true.
    pub faint: bool,
}

/// One panel of a figure.
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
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
        let ((x0, x1), (y0, y1)) = bounds(p);
        let mut chart = ChartBuilder::on(area)
            .caption(&p.title, ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        chart
            .configure_mesh()
            .x_desc(&p.x_label)
            .y_desc(&p.y_label)
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        let mut k = 0;
        for s in &p.series {
            if s.faint {
                let c = Palette99::pick(k).mix(0.35);
                chart
                    .draw_series(LineSeries::new(s.points.iter().copied(), c.stroke_width(1)))
                    .map_err(|e| anyhow::anyhow!("{e}"))?;
                k += 1;
                continue;
            }
            let c = Palette99::pick(k).to_rgba();
            k += 1;
            chart
                .draw_series(LineSeries::new(s.points.iter().copied(), c.stroke_width(1)))
                .map_err(|e| anyhow::anyhow!("{e}"))?
                .label(s.name.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2))
                });
        }
        if p.series.iter().any(|s| !s.faint) {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 12))
                .draw()
                .map_err(|e| anyhow::anyhow!("{e}"))?;
        }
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

/// Columns of a trace by name, decimated to about `max_points` rows, streamed through the
/// trace reader (which validates every row). Each bucket of rows gives two: every column's
/// minimum then its maximum (`t_s`: the bucket's first and last time), so the peaks a figure
/// shows are the trace's, placed within one bucket's width (10 ms for a 30 s run). `rows`:
/// the trace's row count where a checked manifest gave it (else the file is counted first).
pub fn read_columns(
    path: &Path,
    names: &[&str],
    max_points: usize,
    rows: Option<usize>,
) -> anyhow::Result<HashMap<String, Vec<f64>>> {
    let rows = match rows {
        Some(n) => n,
        None => crate::trace::count_rows(path)?,
    };
    let mut r = crate::trace::reader::TraceReader::open(path)?;
    let mut seen = std::collections::HashSet::new();
    let idx: Vec<(String, usize)> = names
        .iter()
        .filter(|n| seen.insert(**n)) // a column asked for twice is read once
        .map(|n| {
            r.header
                .iter()
                .position(|h| h == n)
                .map(|i| (n.to_string(), i))
                .ok_or_else(|| anyhow::anyhow!("{}: no column {n}", path.display()))
        })
        .collect::<anyhow::Result<_>>()?;
    let every = rows.div_ceil((max_points / 2).max(1)).max(1);
    let mut buckets: Vec<MinMax> = idx.iter().map(|(n, _)| MinMax::new(n == "t_s")).collect();
    let mut out: HashMap<String, Vec<f64>> =
        idx.iter().map(|(n, _)| (n.clone(), Vec::new())).collect();
    let mut row = Vec::new();
    let mut k = 0;
    let flush = |buckets: &mut [MinMax], out: &mut HashMap<String, Vec<f64>>| {
        for ((n, _), b) in idx.iter().zip(buckets.iter_mut()) {
            if let Some((lo, hi)) = b.take() {
                out.get_mut(n).unwrap().extend([lo, hi]);
            }
        }
    };
    while r.next_row(&mut row)?.is_some() {
        for ((_, i), b) in idx.iter().zip(buckets.iter_mut()) {
            b.push(row[*i]);
        }
        k += 1;
        if k % every == 0 {
            flush(&mut buckets, &mut out);
        }
    }
    flush(&mut buckets, &mut out);
    if k == 0 {
        return Err(crate::error::Error::input(format!(
            "{}: a header and no rows",
            path.display()
        ))
        .into());
    }
    Ok(out)
}

/// One column's bucket: its minimum and maximum (NaN only if every value is), or for the
/// time column its first and last value.
#[derive(Debug, Clone)]
pub struct MinMax {
    time: bool,
    lo: f64,
    hi: f64,
    n: usize,
}

impl MinMax {
    pub fn new(time: bool) -> MinMax {
        MinMax {
            time,
            lo: f64::NAN,
            hi: f64::NAN,
            n: 0,
        }
    }

    pub fn push(&mut self, v: f64) {
        if self.time {
            if self.n == 0 {
                self.lo = v;
            }
            self.hi = v;
        } else {
            // f64::min/max keep the number against a NaN
            self.lo = self.lo.min(v);
            self.hi = self.hi.max(v);
        }
        self.n += 1;
    }

    /// The bucket's pair, and a fresh bucket.
    pub fn take(&mut self) -> Option<(f64, f64)> {
        let out = (self.n > 0).then_some((self.lo, self.hi));
        *self = MinMax::new(self.time);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::MinMax;

    /// A one-sample spike in a bucket of 10 survives as the bucket's maximum (every N-th
    /// sampling drew the tips' 4.4 kN impact as about 2 kN); time keeps first and last.
    #[test]
    fn buckets_keep_the_peaks() {
        let (mut y, mut t) = (MinMax::new(false), MinMax::new(true));
        for k in 0..10 {
            y.push(if k == 7 { 4427.0 } else { 500.0 - k as f64 });
            t.push(k as f64 * 1e-3);
        }
        assert_eq!(y.take(), Some((491.0, 4427.0)));
        assert_eq!(t.take(), Some((0.0, 9.0 * 1e-3)));
        assert_eq!(y.take(), None);
        y.push(f64::NAN);
        y.push(3.0);
        assert_eq!(y.take(), Some((3.0, 3.0)));
    }
}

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

pub fn draw_map<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    keys: &[String],
    cells: &[((f64, f64), (usize, usize))],
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let er = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("{e}");
    root.fill(&WHITE).map_err(er)?;
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for ((a, b), _) in cells {
        x0 = x0.min(*a);
        x1 = x1.max(*a);
        y0 = y0.min(*b);
        y1 = y1.max(*b);
    }
    let (px, py) = (((x1 - x0) * 0.08).max(1e-9), ((y1 - y0) * 0.08).max(1e-9));
    let total_pass: usize = cells.iter().map(|c| c.1 .0).sum();
    let total: usize = cells.iter().map(|c| c.1 .1).sum();
    let caption = format!("{title}: {total_pass} of {total} runs pass (green pass, red fail)");
    let mut chart = ChartBuilder::on(&root)
        .caption(caption, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0 - px..x1 + px, y0 - py..y1 + py)
        .map_err(er)?;
    chart
        .configure_mesh()
        .x_desc(&keys[0])
        .y_desc(&keys[1])
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(er)?;
    chart
        .draw_series(cells.iter().map(|((a, b), (p, n))| {
            let f = *p as f64 / *n as f64;
            let c = RGBColor((220.0 * (1.0 - f)) as u8, (170.0 * f) as u8, 40);
            Circle::new((*a, *b), 12, c.filled())
        }))
        .map_err(er)?;
    root.present().map_err(er)?;
    Ok(())
}
