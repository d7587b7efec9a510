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
    root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e:?}"))?;
    let root = root
        .titled(title, ("sans-serif", 24))
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    let areas = root.split_evenly((panels.len(), 1));
    for (area, p) in areas.iter().zip(panels) {
        let ((x0, x1), (y0, y1)) = bounds(p);
        let mut chart = ChartBuilder::on(area)
            .caption(&p.title, ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| anyhow::anyhow!("{e:?}"))?;
        chart
            .configure_mesh()
            .x_desc(&p.x_label)
            .y_desc(&p.y_label)
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(|e| anyhow::anyhow!("{e:?}"))?;
        let mut k = 0;
        for s in &p.series {
            if s.faint {
                let c = Palette99::pick(k).mix(0.35);
                chart
                    .draw_series(LineSeries::new(s.points.iter().copied(), c.stroke_width(1)))
                    .map_err(|e| anyhow::anyhow!("{e:?}"))?;
                k += 1;
                continue;
            }
            let c = Palette99::pick(k).to_rgba();
            k += 1;
            chart
                .draw_series(LineSeries::new(s.points.iter().copied(), c.stroke_width(1)))
                .map_err(|e| anyhow::anyhow!("{e:?}"))?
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
                .map_err(|e| anyhow::anyhow!("{e:?}"))?;
        }
    }
    root.present().map_err(|e| anyhow::anyhow!("{e:?}"))?;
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
    )?;
    let png = stem.with_extension("png");
    draw(
        BitMapBackend::new(&png, (1000, h)).into_drawing_area(),
        title,
        panels,
    )?;
    Ok(())
}

/// Columns of a trace by name, decimated to about `max_points` rows (every N-th row),
/// streamed through the trace reader (which validates every row).
pub fn read_columns(
    path: &Path,
    names: &[&str],
    max_points: usize,
) -> anyhow::Result<HashMap<String, Vec<f64>>> {
    let rows = {
        use std::io::BufRead;
        let f =
            std::fs::File::open(path).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        std::io::BufReader::new(f).lines().count().saturating_sub(1)
    };
    let mut r = crate::trace::reader::TraceReader::open(path)?;
    let idx: Vec<(String, usize)> = names
        .iter()
        .map(|n| {
            r.header
                .iter()
                .position(|h| h == n)
                .map(|i| (n.to_string(), i))
                .ok_or_else(|| anyhow::anyhow!("{}: no column {n}", path.display()))
        })
        .collect::<anyhow::Result<_>>()?;
    let every = (rows / max_points.max(1)).max(1);
    let mut out: HashMap<String, Vec<f64>> =
        idx.iter().map(|(n, _)| (n.clone(), Vec::new())).collect();
    let mut row = Vec::new();
    let mut k = 0;
    while r.next_row(&mut row)?.is_some() {
        if k % every == 0 {
            for (n, i) in &idx {
                out.get_mut(n).unwrap().push(row[*i]);
            }
        }
        k += 1;
    }
    Ok(out)
}

fn series(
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

/// Fig. 9-11 of one run directory (with trace.csv).
pub fn run_figures(dir: &Path) -> anyhow::Result<Vec<String>> {
    let cols = [
        "t_s",
        "seg_x_m",
        "seg_y_m",
        "seg_z_m",
        "seg_rotx_rad",
        "seg_roty_rad",
        "seg_rotz_rad",
        "face_angle_rad",
        "sensor_C_fx_n",
        "sensor_C_fy_n",
        "sensor_C_fz_n",
        "sensor_C_tx_nm",
        "sensor_C_ty_nm",
        "sensor_C_tz_nm",
        "S_y",
    ];
    let c = read_columns(&dir.join("trace.csv"), &cols, 3000)?;
    let y0 = c["seg_y_m"].first().copied().unwrap_or(0.0);
    let x0 = c["seg_x_m"].first().copied().unwrap_or(0.0);
    let z0 = c["seg_z_m"].first().copied().unwrap_or(0.0);
    let t = "time (s)";
    figure(
        &dir.join("fig09_position"),
        "Fig. 9: position of the segment (truth, from its start)",
        &[Panel {
            title: "segment COG displacement".into(),
            x_label: t.into(),
            y_label: "m".into(),
            series: vec![
                series(&c, "t_s", "seg_x_m", "x (W)", 1.0, -x0),
                series(&c, "t_s", "seg_y_m", "y (W, thrust)", 1.0, -y0),
                series(&c, "t_s", "seg_z_m", "z (W, up)", 1.0, -z0),
            ],
        }],
    )?;
    figure(
        &dir.join("fig10_orientation"),
        "Fig. 10: orientation of the segment (rotation from its start, W axes)",
        &[Panel {
            title: "rotation vector and face angle to the ring".into(),
            x_label: t.into(),
            y_label: "rad".into(),
            series: vec![
                series(&c, "t_s", "seg_rotx_rad", "about W.x (pitch)", 1.0, 0.0),
                series(&c, "t_s", "seg_roty_rad", "about W.y (roll)", 1.0, 0.0),
                series(&c, "t_s", "seg_rotz_rad", "about W.z = C.x (yaw)", 1.0, 0.0),
                series(
                    &c,
                    "t_s",
                    "face_angle_rad",
                    "face angle to the ring",
                    1.0,
                    0.0,
                ),
            ],
        }],
    )?;
    figure(
        &dir.join("fig11_sensor"),
        "Fig. 11: F/T sensor in the constraint frame C (one run)",
        &[
            Panel {
                title: "force".into(),
                x_label: t.into(),
                y_label: "N".into(),
                series: vec![
                    series(&c, "t_s", "sensor_C_fx_n", "f_x (radial)", 1.0, 0.0),
                    series(&c, "t_s", "sensor_C_fy_n", "f_y (thrust)", 1.0, 0.0),
                    series(&c, "t_s", "sensor_C_fz_n", "f_z (tangential)", 1.0, 0.0),
                ],
            },
            Panel {
                title: "torque".into(),
                x_label: t.into(),
                y_label: "N m".into(),
                series: vec![
                    series(&c, "t_s", "sensor_C_tx_nm", "τ_x (about C.x)", 1.0, 0.0),
                    series(&c, "t_s", "sensor_C_ty_nm", "τ_y", 1.0, 0.0),
                    series(&c, "t_s", "sensor_C_tz_nm", "τ_z", 1.0, 0.0),
                ],
            },
            Panel {
                title: "selection S_y, eq. (16)-(18)".into(),
                x_label: t.into(),
                y_label: "-".into(),
                series: vec![series(&c, "t_s", "S_y", "S_y", 1.0, 0.0)],
            },
        ],
    )?;
    Ok(vec![
        "fig09_position".into(),
        "fig10_orientation".into(),
        "fig11_sensor".into(),
    ])
}

/// Fig. 12: sensor f_y and τ_x of every Monte Carlo run with a trace (DIR/runs/run*/).
pub fn batch_figures(dir: &Path) -> anyhow::Result<Vec<String>> {
    let mut runs: Vec<_> = std::fs::read_dir(dir.join("runs"))
        .map_err(|e| anyhow::anyhow!("{}/runs: {e} (run montecarlo with --traces)", dir.display()))?
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.join("trace.csv").exists())
        .collect();
    runs.sort();
    let (mut fy, mut tx) = (Vec::new(), Vec::new());
    for r in &runs {
        let c = read_columns(
            &r.join("trace.csv"),
            &["t_s", "sensor_C_fy_n", "sensor_C_tx_nm"],
            1500,
        )?;
        let name = r.file_name().unwrap().to_string_lossy().into_owned();
        fy.push(Series {
            faint: true,
            ..series(&c, "t_s", "sensor_C_fy_n", &name, 1.0, 0.0)
        });
        tx.push(Series {
            faint: true,
            ..series(&c, "t_s", "sensor_C_tx_nm", &name, 1.0, 0.0)
        });
    }
    figure(
        &dir.join("fig12_montecarlo"),
        &format!(
            "Fig. 12: F/T sensor over {} Monte Carlo runs (controller model errors)",
            runs.len()
        ),
        &[
            Panel {
                title: "force along C.y".into(),
                x_label: "time (s)".into(),
                y_label: "N".into(),
                series: fy,
            },
            Panel {
                title: "torque about C.x".into(),
                x_label: "time (s)".into(),
                y_label: "N m".into(),
                series: tx,
            },
        ],
    )?;
    Ok(vec!["fig12_montecarlo".into()])
}

/// Overlays of a compare directory (engine vs analytic).
pub fn compare_figures(dir: &Path) -> anyhow::Result<Vec<String>> {
    let mut panels = Vec::new();
    let items = [
        ("sensor_C_fy_n", "sensor force along C.y", "N"),
        ("sensor_C_tx_nm", "sensor torque about C.x", "N m"),
        ("ring_fy_n", "ring force on the segment (W.y)", "N"),
        ("face_angle_rad", "face angle to the ring", "rad"),
    ];
    let e = read_columns(
        &dir.join("engine/trace.csv"),
        &[
            "t_s",
            "sensor_C_fy_n",
            "sensor_C_tx_nm",
            "ring_fy_n",
            "face_angle_rad",
        ],
        4000,
    )?;
    let a = read_columns(
        &dir.join("analytic/trace.csv"),
        &[
            "t_s",
            "sensor_C_fy_n",
            "sensor_C_tx_nm",
            "ring_fy_n",
            "face_angle_rad",
        ],
        4000,
    )?;
    for (col, title, unit) in items {
        panels.push(Panel {
            title: title.into(),
            x_label: "time (s)".into(),
            y_label: unit.into(),
            series: vec![
                series(&e, "t_s", col, "engine", 1.0, 0.0),
                series(&a, "t_s", col, "analytic", 1.0, 0.0),
            ],
        });
    }
    figure(
        &dir.join("fig_compare"),
        "engine vs analytic contact, same scenario and seed",
        &panels,
    )?;
    Ok(vec!["fig_compare".into()])
}

/// Draws whatever `dir` holds: a run, a Monte Carlo batch, or a comparison.
pub fn plot_dir(dir: &Path) -> anyhow::Result<Vec<String>> {
    if dir.join("engine/trace.csv").exists() && dir.join("analytic/trace.csv").exists() {
        compare_figures(dir)
    } else if dir.join("runs.csv").exists()
        && std::fs::read_to_string(dir.join("batch.json"))
            .map(|t| t.contains("\"sweep\""))
            .unwrap_or(false)
    {
        sweep_figures(dir)
    } else if dir.join("runs.csv").exists() {
        batch_figures(dir)
    } else if dir.join("trace.csv").exists() {
        run_figures(dir)
    } else {
        anyhow::bail!(
            "{}: neither a run (trace.csv), a batch (runs.csv) nor a comparison",
            dir.display()
        )
    }
}

/// A sweep's pass/fail map over its first two parameters (pass fraction per point when
/// there are several runs per point).
pub fn sweep_figures(dir: &Path) -> anyhow::Result<Vec<String>> {
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("batch.json"))?)?;
    let keys: Vec<String> = meta["params"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|v| v.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
    if keys.len() < 2 {
        anyhow::bail!(
            "{}: a pass/fail map needs a sweep over two parameters",
            dir.display()
        );
    }
    let text = std::fs::read_to_string(dir.join("runs.csv"))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let col = |n: &str| {
        header
            .iter()
            .position(|h| *h == n)
            .ok_or_else(|| anyhow::anyhow!("runs.csv: no column {n}"))
    };
    let (ia, ib, ip) = (col(&keys[0])?, col(&keys[1])?, col("pass")?);
    let mut cells: Vec<((f64, f64), (usize, usize))> = Vec::new();
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        let (a, b): (f64, f64) = (f[ia].parse()?, f[ib].parse()?);
        let pass = f[ip] == "true";
        match cells.iter_mut().find(|c| c.0 == (a, b)) {
            Some(c) => {
                c.1 .0 += pass as usize;
                c.1 .1 += 1;
            }
            None => cells.push(((a, b), (pass as usize, 1))),
        }
    }
    let stem = dir.join("fig_passfail");
    let title = format!("pass/fail over {} and {}", keys[0], keys[1]);
    draw_map(
        SVGBackend::new(&stem.with_extension("svg"), (900, 700)).into_drawing_area(),
        &title,
        &keys,
        &cells,
    )?;
    draw_map(
        BitMapBackend::new(&stem.with_extension("png"), (900, 700)).into_drawing_area(),
        &title,
        &keys,
        &cells,
    )?;
    Ok(vec!["fig_passfail".into()])
}

fn draw_map<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    keys: &[String],
    cells: &[((f64, f64), (usize, usize))],
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let er = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("{e:?}");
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
