//! The paper's figures from output directories: Fig. 9-11 of a run, Fig. 12 of a Monte
//! Carlo with traces, the compare overlays, a sweep's pass/fail map; Fig. 13 of a run: the
//! sensed wrench against the truth.
mod decimate;
mod passmap;
pub mod plot;
pub mod ring;
mod sensing;
pub mod slot;

pub use passmap::sweep_figures;
use plot::{figure, read_columns, read_derived, series, Derived, Panel, Series};
use std::path::{Path, PathBuf};

type V3 = nalgebra::Vector3<crate::Real>;
type Columns = std::collections::HashMap<String, Vec<f64>>;

/// Fig. 9-11 and 13 of one run directory (with trace.csv and scenario.toml); the URDF's
/// packages also searched in `package_dirs` (the command line's `--package-path`).
pub fn run_figures(dir: &Path, package_dirs: &[PathBuf]) -> anyhow::Result<Vec<String>> {
    let rows = crate::output::check_run_dir(dir)?.summary.trace_rows;
    let (slot, where_) = if dir.join("scenario.toml").is_file() {
        let s = slot::slot_of_run_with(dir, package_dirs)?;
        let name = slot::slot_name(s.angle_deg());
        (s, name)
    } else {
        let s = slot::slot_of_trace(&dir.join("trace.csv"))?;
        let name = format!(
            "{} (C through the segment: no scenario copy)",
            slot::slot_name(s.angle_deg())
        );
        (s, name)
    };
    // one pass over the trace for every figure (fig. 13's columns too); the pose projected
    // on C row by row (the trace's seg_* are in W)
    let cols: Vec<&str> = [
        "t_s",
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
    let (R, p0) = (slot.R_WC, slot.p_WT0);
    let pos = ["seg_x_m", "seg_y_m", "seg_z_m"];
    let rot = ["seg_rotx_rad", "seg_roty_rad", "seg_rotz_rad"];
    let d = [0, 1, 2].map(|k| move |v: &[f64]| R.column(k).dot(&(V3::new(v[0], v[1], v[2]) - p0)));
    let r = [0, 1, 2].map(|k| move |v: &[f64]| R.column(k).dot(&V3::new(v[0], v[1], v[2])));
    let (dn, rn) = (["d_Cx", "d_Cy", "d_Cz"], ["rot_Cx", "rot_Cy", "rot_Cz"]);
    let derived: Vec<Derived> = (0..3)
        .map(|k| Derived::new(dn[k], &pos, &d[k]))
        .chain((0..3).map(|k| Derived::new(rn[k], &rot, &r[k])))
        .collect();
    let c = read_derived(&dir.join("trace.csv"), &cols, &derived, 3000, rows)?;
    pose_figures(dir, &c, &where_)?;
    sensor_figure(dir, &c, &where_)?;
    Ok(vec![
        "fig09_position".into(),
        "fig10_orientation".into(),
        "fig11_sensor".into(),
        sensing::sensing_figure(dir, &c)?,
        sensing::sensorless_figure(dir, &c)?,
    ])
}

/// A panel over time.
pub(super) fn panel(title: &str, y_label: &str, series: Vec<Series>) -> Panel {
    Panel {
        title: title.into(),
        x_label: "time (s)".into(),
        y_label: y_label.into(),
        series,
    }
}

/// Fig. 9 and 10: the segment's position and rotation in C (columns `d_C*`, `rot_C*`).
fn pose_figures(dir: &Path, c: &Columns, where_: &str) -> anyhow::Result<()> {
    figure(
        &dir.join("fig09_position"),
        &format!("Fig. 9: position of the segment in C, {where_} (truth, from its start)"),
        &[panel(
            "segment COG displacement along the slot's axes",
            "displacement (m)",
            vec![
                series(c, "t_s", "d_Cx", "along C.x (radial)", 1.0, 0.0),
                series(c, "t_s", "d_Cy", "along C.y (thrust)", 1.0, 0.0),
                series(c, "t_s", "d_Cz", "along C.z (tangential)", 1.0, 0.0),
            ],
        )],
    )?;
    figure(
        &dir.join("fig10_orientation"),
        &format!("Fig. 10: orientation of the segment in C, {where_} (rotation from its start)"),
        &[panel(
            "rotation vector in C and face angle to the ring",
            "rotation, face angle (rad)",
            vec![
                series(
                    &c,
                    "t_s",
                    "rot_Cx",
                    "about C.x (radial: the turn flush)",
                    1.0,
                    0.0,
                ),
                series(c, "t_s", "rot_Cy", "about C.y (thrust axis)", 1.0, 0.0),
                series(c, "t_s", "rot_Cz", "about C.z (tangential)", 1.0, 0.0),
                series(
                    &c,
                    "t_s",
                    "face_angle_rad",
                    "face angle to the ring",
                    1.0,
                    0.0,
                ),
            ],
        )],
    )?;
    Ok(())
}

/// Fig. 11: the sensed wrench in C and the selection S_y.
fn sensor_figure(dir: &Path, c: &Columns, where_: &str) -> anyhow::Result<()> {
    let sensor = |k: &str, name: &str| series(c, "t_s", &format!("sensor_C_{k}"), name, 1.0, 0.0);
    figure(
        &dir.join("fig11_sensor"),
        &format!("Fig. 11: F/T sensor in the constraint frame C, {where_} (one run)"),
        &[
            panel(
                "force",
                "force in C (N)",
                vec![
                    sensor("fx_n", "f_x along C.x (radial)"),
                    sensor("fy_n", "f_y along C.y (thrust)"),
                    sensor("fz_n", "f_z along C.z (tangential)"),
                ],
            ),
            panel(
                "torque about the control point (T, or the leading face centre)",
                "torque in C (N m)",
                vec![
                    sensor("tx_nm", "τ_x about C.x (radial)"),
                    sensor("ty_nm", "τ_y about C.y (thrust)"),
                    sensor("tz_nm", "τ_z about C.z (tangential)"),
                ],
            ),
            panel(
                "selection S_y, eq. (16)-(18)",
                "S_y (share of the force law, 0-1)",
                vec![series(c, "t_s", "S_y", "S_y", 1.0, 0.0)],
            ),
        ],
    )?;
    Ok(())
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
                y_label: "C.y force (N)".into(),
                series: fy,
            },
            Panel {
                title: "torque about C.x".into(),
                x_label: "time (s)".into(),
                y_label: "torque about C.x (N m)".into(),
                series: tx,
            },
        ],
    )?;
    Ok(vec!["fig12_montecarlo".into()])
}

/// Overlays of a compare directory (engine vs analytic).
pub fn compare_figures(dir: &Path) -> anyhow::Result<Vec<String>> {
    // the manifest, both halves, each of its own contact mode (issue 31)
    let [e, a] = crate::output::check_compare_dir(dir)?;
    let (rows_e, rows_a) = (e.summary.trace_rows, a.summary.trace_rows);
    let mut panels = Vec::new();
    let items = [
        ("sensor_C_fy_n", "sensor force along C.y", "C.y force (N)"),
        (
            "sensor_C_tx_nm",
            "sensor torque about C.x",
            "torque about C.x (N m)",
        ),
        (
            "ring_fy_n",
            "ring force on the segment (W.y)",
            "W.y force (N)",
        ),
        (
            "face_angle_rad",
            "face angle to the ring",
            "face angle (rad)",
        ),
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

/// Draws whatever `dir` holds: a run, a Monte Carlo batch, or a comparison (`package_dirs`
/// as for [`run_figures`]).
pub fn plot_dir(dir: &Path, package_dirs: &[PathBuf]) -> anyhow::Result<Vec<String>> {
    if !dir.is_dir() {
        anyhow::bail!("{}: no such directory", dir.display());
    }
    // a comparison by its manifest or either half: one missing is refused, not drawn
    if ["compare.json", "engine", "analytic"]
        .iter()
        .any(|f| dir.join(f).exists())
    {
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
        run_figures(dir, package_dirs)
    } else {
        anyhow::bail!(
            "{}: neither a run (summary.json, trace.csv), a batch (batch.json, runs.csv) nor a comparison (compare.json)",
            dir.display()
        )
    }
}

/// A batch's `batch.json`.
pub(crate) fn batch_meta(dir: &Path) -> anyhow::Result<serde_json::Value> {
    let p = dir.join("batch.json");
    let text = crate::error::input::read_text(&p, crate::error::input::TOML_MAX)
        .map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?;
    serde_json::from_str(&text)
        .map_err(|e| anyhow::anyhow!("{}: not a batch description: {e}", p.display()))
}

/// The rows of a finished batch's `runs.csv` (strict), its summary saying it is complete.
pub(crate) fn finished_batch(
    dir: &Path,
) -> anyhow::Result<Vec<(usize, u64, Vec<f64>, bool, bool)>> {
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
    let text =
        crate::error::input::read_table(&p).map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?;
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
