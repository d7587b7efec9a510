//! A sweep's pass/fail map: every pair of its parameters as a small panel (a lower-triangle
//! scatter matrix, one panel for two parameters), pass and fail told apart by marker shape as
//! well as by colour (Okabe-Ito blue circle, vermillion cross; an orange triangle where only
//! some runs of a point pass), so every parameter is shown and the map reads without colour.
use super::plot::{drawing_failed, tick_label, PALETTE};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One sweep run: its parameter values (in the sweep's order) and whether it passed.
pub struct Run {
    pub values: Vec<f64>,
    pub pass: bool,
}

/// A grid's panel size (px) and the legend strip's width.
const PANEL: (u32, u32) = (330, 300);
const LEGEND_W: u32 = 250;

/// `fig_passfail.svg` and `.png` of a finished sweep over one or more parameters.
pub fn sweep_figures(dir: &Path) -> anyhow::Result<Vec<String>> {
    let meta = super::batch_meta(dir)?;
    let keys: Vec<String> = meta["params"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|v| v.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
    if keys.is_empty() {
        anyhow::bail!(
            "{}: a pass/fail map needs a sweep over at least one parameter",
            dir.display()
        );
    }
    super::finished_batch(dir)?;
    let runs = read_runs(&dir.join("runs.csv"), &keys)?;
    let stem = dir.join("fig_passfail");
    let m = keys.len().saturating_sub(1).max(1) as u32;
    // one panel drawn larger; a grid's panels small
    let (pw, ph) = if m == 1 { (650, 560) } else { PANEL };
    let size = (LEGEND_W + m * pw, 50 + m * ph);
    let (svg, png) = (stem.with_extension("svg"), stem.with_extension("png"));
    draw(
        SVGBackend::new(&svg, size).into_drawing_area(),
        &keys,
        &runs,
    )
    .map_err(|e| drawing_failed(&svg, e))?;
    draw(
        BitMapBackend::new(&png, size).into_drawing_area(),
        &keys,
        &runs,
    )
    .map_err(|e| drawing_failed(&png, e))?;
    Ok(vec!["fig_passfail".into()])
}

/// The sweep's runs from `runs.csv`: the `keys` columns and `pass`.
pub fn read_runs(p: &Path, keys: &[String]) -> anyhow::Result<Vec<Run>> {
    let text =
        crate::error::input::read_table(p).map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let col = |n: &str| {
        header
            .iter()
            .position(|h| *h == n)
            .ok_or_else(|| anyhow::anyhow!("{}: line 1: no column {n}", p.display()))
    };
    let idx: Vec<usize> = keys.iter().map(|k| col(k)).collect::<anyhow::Result<_>>()?;
    let ip = col("pass")?;
    let mut runs = Vec::new();
    for (k, l) in lines.enumerate() {
        let f: Vec<&str> = l.split(',').collect();
        if f.len() != header.len() {
            anyhow::bail!("{}: line {}: {} fields", p.display(), k + 2, f.len());
        }
        let num = |i: usize| {
            let s = f[i];
            match s.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                // a parameter's value is a sweep file's, finite: an inf is an edited table
                Ok(_) => Err(anyhow::anyhow!(
                    "{}: line {}: column {}: '{s}' is not a finite number",
                    p.display(),
                    k + 2,
                    header[i]
                )),
                Err(_) => Err(anyhow::anyhow!(
                    "{}: line {}: '{s}' is not a number",
                    p.display(),
                    k + 2
                )),
            }
        };
        let values = idx.iter().map(|&i| num(i)).collect::<anyhow::Result<_>>()?;
        runs.push(Run {
            values,
            pass: f[ip] == "true",
        });
    }
    Ok(runs)
}

/// The points of the panel over parameters `a` (x) and `b` (y): each distinct pair of values
/// with its passing and total run counts (summed over the other parameters).
pub fn cells(runs: &[Run], a: usize, b: usize) -> Vec<((f64, f64), (usize, usize))> {
    let mut out: Vec<((f64, f64), (usize, usize))> = Vec::new();
    for r in runs {
        let key = (r.values[a], r.values[b]);
        match out.iter_mut().find(|c| c.0 == key) {
            Some(c) => {
                c.1 .0 += r.pass as usize;
                c.1 .1 += 1;
            }
            None => out.push((key, (r.pass as usize, 1))),
        }
    }
    out
}

/// Pass, fail and mixed markers' colours (Okabe-Ito blue, vermillion, orange).
const PASS: RGBColor = PALETTE[0];
const FAIL: RGBColor = PALETTE[1];
const SOME: RGBColor = PALETTE[4];

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    keys: &[String],
    runs: &[Run],
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let er = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("{e}");
    root.fill(&WHITE).map_err(er)?;
    let pass = runs.iter().filter(|r| r.pass).count();
    let title = format!(
        "pass/fail over {}: {pass} of {} runs pass",
        keys.join(", "),
        runs.len()
    );
    let font = if title.len() > 110 { 15 } else { 19 };
    let root = root.titled(&title, ("sans-serif", font)).map_err(er)?;
    let (w, _) = root.dim_in_pixel();
    let (grid, legend_area) = root.split_horizontally(w - LEGEND_W);
    legend(&legend_area, keys.len() > 2)?;
    if keys.len() == 1 {
        // one parameter: its values along x, the runs stacked along y
        panel(&grid, keys, runs, 0, None)?;
    }
    let m = keys.len().saturating_sub(1);
    let areas = grid.split_evenly((m.max(1), m.max(1)));
    for i in 1..keys.len() {
        for j in 0..i {
            panel(&areas[(i - 1) * m + j], keys, runs, j, Some(i))?;
        }
    }
    root.present().map_err(er)?;
    Ok(())
}

/// One panel: parameter `a` along x against `b` along y (or the run number without `b`).
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    keys: &[String],
    runs: &[Run],
    a: usize,
    b: Option<usize>,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let er = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("{e}");
    let pts: Vec<((f64, f64), (usize, usize))> = match b {
        Some(b) => cells(runs, a, b),
        None => (runs.iter().enumerate())
            .map(|(k, r)| ((r.values[a], k as f64), (r.pass as usize, 1)))
            .collect(),
    };
    let range = |v: &mut dyn Iterator<Item = f64>| {
        let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
            (l.min(x), h.max(x))
        });
        let pad = ((hi - lo) * 0.1).max(1e-9 + lo.abs() * 0.05);
        (lo - pad, hi + pad)
    };
    let (x0, x1) = range(&mut pts.iter().map(|p| p.0 .0));
    let (y0, y1) = range(&mut pts.iter().map(|p| p.0 .1));
    let mut chart = ChartBuilder::on(area)
        .margin(6)
        .margin_right(24)
        .x_label_area_size(42)
        .y_label_area_size(72)
        .build_cartesian_2d(super::plot::axis(x0, x1), super::plot::axis(y0, y1))
        .map_err(er)?;
    let y_desc = b.map_or("run".to_string(), |b| keys[b].clone());
    chart
        .configure_mesh()
        .x_desc(&keys[a])
        .y_desc(&y_desc)
        .x_labels(5)
        .y_labels(5)
        .x_label_formatter(&|v| tick_label(*v, x1 - x0))
        .y_label_formatter(&|v| tick_label(*v, y1 - y0))
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 14))
        .light_line_style(BLACK.mix(0.04))
        .bold_line_style(BLACK.mix(0.1))
        .draw()
        .map_err(er)?;
    // fails drawn last, on top of any pass they share a place with
    let mut order: Vec<_> = pts.iter().collect();
    order.sort_by_key(|c| c.1 .0 == 0);
    for &&((x, y), (p, n)) in &order {
        if p == n {
            chart
                .draw_series(std::iter::once(Circle::new((x, y), 7, PASS.filled())))
                .map_err(er)?;
        } else if p == 0 {
            chart
                .draw_series(std::iter::once(Cross::new((x, y), 7, FAIL.stroke_width(3))))
                .map_err(er)?;
        } else {
            let style = SOME.filled();
            chart
                .draw_series(std::iter::once(TriangleMarker::new((x, y), 9, style)))
                .map_err(er)?;
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("{p}/{n}"),
                    (x, y),
                    ("sans-serif", 12),
                )))
                .map_err(er)?;
        }
    }
    Ok(())
}

/// The key: the three markers and what they mean (and, when `pooled`, that a panel pools
/// the runs over the parameters it does not show).
fn legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, pooled: bool) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let er = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("{e}");
    let font = ("sans-serif", 15);
    let rows: [(&str, u8); 3] = [
        ("pass (every run at the point)", 0),
        ("fail (every run at the point)", 1),
        ("some pass (k/n runs)", 2),
    ];
    for (k, (label, kind)) in rows.iter().enumerate() {
        let y = 60 + 34 * k as i32;
        let c = (22, y);
        match kind {
            0 => area.draw(&Circle::new(c, 7, PASS.filled())),
            1 => area.draw(&Cross::new(c, 7, FAIL.stroke_width(3))),
            _ => area.draw(&TriangleMarker::new(c, 9, SOME.filled())),
        }
        .map_err(er)?;
        area.draw(&Text::new(label.to_string(), (40, y - 8), font))
            .map_err(er)?;
    }
    if !pooled {
        return Ok(());
    }
    let note = [
        "each panel: one pair of",
        "parameters, the runs at each",
        "pair of values pooled over",
        "the other parameters",
    ];
    for (k, l) in note.iter().enumerate() {
        area.draw(&Text::new(
            l.to_string(),
            (12, 180 + 20 * k as i32),
            ("sans-serif", 13),
        ))
        .map_err(er)?;
    }
    Ok(())
}
