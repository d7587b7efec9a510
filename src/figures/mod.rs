//! The paper's figures from output directories: Fig. 9-11 of a run, Fig. 12 of a Monte
//! Carlo with traces, the compare overlays, a sweep's pass/fail map; Fig. 13 of a run: the
//! sensed wrench against the truth.
pub mod plot;
mod sensing;

use plot::{draw_map, drawing_failed, figure, read_columns, series, Panel, Series};
use plotters::prelude::*;
use std::path::Path;

/// Fig. 9-11 and 13 of one run directory (with trace.csv).
pub fn run_figures(dir: &Path) -> anyhow::Result<Vec<String>> {
    let rows = crate::output::check_run_dir(dir)?.summary.trace_rows;
    // one pass over the trace for every figure (fig. 13's columns too)
    let cols: Vec<&str> = [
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
    ]
    .into_iter()
    .chain(sensing::COLUMNS)
    .collect();
    let c = read_columns(&dir.join("trace.csv"), &cols, 3000, rows)?;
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
                title: "torque about the control point (T, or the leading face centre)".into(),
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
        sensing::sensing_figure(dir, &c)?,
    ])
}

/// Fig. 12: sensor f_y and τ_x of every Monte Carlo run with a trace (DIR/runs/run*/).
pub fn batch_figures(dir: &Path) -> anyhow::Result<Vec<String>> {
    // the runs are those runs.csv lists (a finished batch), each trace checked by its manifest
    let records = finished_batch(dir)?;
    let traces = dir.join("runs");
    if !traces.is_dir() {
        anyhow::bail!(
            "{}: no traces (run montecarlo with --traces)",
            traces.display()
        );
    }
    let runs: Vec<_> = records
        .iter()
        .map(|r| traces.join(format!("run{:04}", r.0)))
        .collect();
    let rows = runs
        .iter()
        .map(|r| Ok(crate::output::check_run_dir(r)?.summary.trace_rows))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let (mut fy, mut tx) = (Vec::new(), Vec::new());
    for (r, n) in runs.iter().zip(rows) {
        let c = read_columns(
            &r.join("trace.csv"),
            &["t_s", "sensor_C_fy_n", "sensor_C_tx_nm"],
            1500,
            n,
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
    let manifest = dir.join("compare.json");
    if !manifest.is_file() {
        anyhow::bail!(
            "{}: missing: the comparison did not finish (it is written last)",
            manifest.display()
        );
    }
    let [rows_e, rows_a] = ["engine", "analytic"]
        .map(|m| crate::output::check_run_dir(&dir.join(m)).map(|r| r.summary.trace_rows));
    let (rows_e, rows_a) = (rows_e?, rows_a?);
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
        rows_e,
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
        rows_a,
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
    if !dir.is_dir() {
        anyhow::bail!("{}: no such directory", dir.display());
    }
    if dir.join("engine").is_dir() && dir.join("analytic").is_dir() {
        compare_figures(dir)
    } else if dir.join("batch.json").exists() {
        let kind = batch_meta(dir)?["kind"].as_str().unwrap_or("").to_string();
        if kind == "sweep" {
            sweep_figures(dir)
        } else {
            batch_figures(dir)
        }
    } else if [
        "summary.json",
        "trace.csv",
        "trace.csv.partial",
        "trace.csv.unfinished",
        "scenario.toml",
    ]
    .iter()
    .any(|f| dir.join(f).exists())
    {
        // a run, finished or not: its manifest says which
        run_figures(dir)
    } else {
        anyhow::bail!(
            "{}: neither a run (summary.json, trace.csv), a batch (batch.json, runs.csv) nor a comparison (compare.json)",
            dir.display()
        )
    }
}

/// A batch's `batch.json`.
fn batch_meta(dir: &Path) -> anyhow::Result<serde_json::Value> {
    let p = dir.join("batch.json");
    let text = std::fs::read_to_string(&p).map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?;
    serde_json::from_str(&text)
        .map_err(|e| anyhow::anyhow!("{}: not a batch description: {e}", p.display()))
}

/// The rows of a finished batch's `runs.csv` (strict), its summary saying it is complete.
fn finished_batch(dir: &Path) -> anyhow::Result<Vec<(usize, u64, Vec<f64>, bool, bool)>> {
    let sp = dir.join("summary.json");
    let s: serde_json::Value = std::fs::read_to_string(&sp)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .ok_or_else(|| {
            anyhow::anyhow!(
                "{}: missing or unreadable: the batch did not finish",
                sp.display()
            )
        })?;
    if s["complete"] != serde_json::Value::Bool(true) {
        anyhow::bail!(
            "{}: the batch is incomplete (stopped): finish it with --resume first",
            sp.display()
        );
    }
    let p = dir.join("runs.csv");
    let text = std::fs::read_to_string(&p).map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?;
    let records =
        crate::batch::parse_runs_csv(&text).map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?;
    if s["runs"].as_u64() != Some(records.len() as u64) {
        anyhow::bail!(
            "{}: {} rows where {} says {} runs",
            p.display(),
            records.len(),
            sp.display(),
            s["runs"]
        );
    }
    Ok(records)
}

/// A sweep's pass/fail map over its first two parameters (pass fraction per point when
/// there are several runs per point).
pub fn sweep_figures(dir: &Path) -> anyhow::Result<Vec<String>> {
    let meta = batch_meta(dir)?;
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
    finished_batch(dir)?;
    let p = dir.join("runs.csv");
    let text = std::fs::read_to_string(&p).map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let col = |n: &str| {
        header
            .iter()
            .position(|h| *h == n)
            .ok_or_else(|| anyhow::anyhow!("{}: line 1: no column {n}", p.display()))
    };
    let (ia, ib, ip) = (col(&keys[0])?, col(&keys[1])?, col("pass")?);
    let mut cells: Vec<((f64, f64), (usize, usize))> = Vec::new();
    for (k, l) in lines.enumerate() {
        let f: Vec<&str> = l.split(',').collect();
        let num = |s: &str| {
            s.parse::<f64>().map_err(|_| {
                anyhow::anyhow!("{}: line {}: '{s}' is not a number", p.display(), k + 2)
            })
        };
        let (a, b) = (num(f[ia])?, num(f[ib])?);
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
    let (svg, png) = (stem.with_extension("svg"), stem.with_extension("png"));
    draw_map(
        SVGBackend::new(&svg, (900, 700)).into_drawing_area(),
        &title,
        &keys,
        &cells,
    )
    .map_err(|e| drawing_failed(&svg, e))?;
    draw_map(
        BitMapBackend::new(&png, (900, 700)).into_drawing_area(),
        &title,
        &keys,
        &cells,
    )
    .map_err(|e| drawing_failed(&png, e))?;
    Ok(vec!["fig_passfail".into()])
}
