//! The paper's figures from output directories: Fig. 9-11 of a run, Fig. 12 of a Monte
//! Carlo with traces, the compare overlays, a sweep's pass/fail map.
use super::plot::{draw_map, figure, read_columns, series, Panel, Series};
use plotters::prelude::*;
use std::path::Path;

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
