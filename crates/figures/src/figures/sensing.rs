//! Fig. 13 (not in the paper): the wrench the controller uses beside the truth (issue 15):
//! the contact wrench in C, the compensated reading, and the raw flange reading.
use super::panel;
use super::plot::{figure, series};
use std::collections::HashMap;
use std::path::Path;

/// The trace columns Fig. 13 and 14 draw (read with the run's other figures, in one pass).
pub const COLUMNS: [&str; 15] = [
    "est_C_fy_n",
    "est_C_tx_nm",
    "true_C_fx_n",
    "true_C_fy_n",
    "true_C_tx_nm",
    "sensor_C_fx_n",
    "sensor_C_fy_n",
    "sensor_C_tx_nm",
    "sense_err_C_fx_n",
    "sense_err_C_fy_n",
    "sense_err_C_fz_n",
    "sense_err_C_tx_nm",
    "raw_S_fx_n",
    "raw_S_fy_n",
    "raw_S_fz_n",
];

/// `fig13_sensing` of one run directory from its columns `c` (with `t_s` and [`COLUMNS`]).
pub fn sensing_figure(dir: &Path, c: &HashMap<String, Vec<f64>>) -> anyhow::Result<String> {
    figure(
        &dir.join("fig13_sensing"),
        "Fig. 13: the wrench the controller uses against the truth (C, about the control point)",
        &[
            panel(
                "force along C.y (thrust)",
                "C.y force (N)",
                vec![
                    series(c, "t_s", "true_C_fy_n", "true contact", 1.0, 0.0),
                    series(c, "t_s", "sensor_C_fy_n", "compensated reading", 1.0, 0.0),
                ],
            ),
            panel(
                "torque about C.x",
                "torque about C.x (N m)",
                vec![
                    series(c, "t_s", "true_C_tx_nm", "true contact", 1.0, 0.0),
                    series(c, "t_s", "sensor_C_tx_nm", "compensated reading", 1.0, 0.0),
                ],
            ),
            panel(
                "error of the compensated reading (reading − truth)",
                "reading − truth (N; τ_x in N m)",
                vec![
                    series(c, "t_s", "sense_err_C_fx_n", "f_x", 1.0, 0.0),
                    series(c, "t_s", "sense_err_C_fy_n", "f_y", 1.0, 0.0),
                    series(c, "t_s", "sense_err_C_fz_n", "f_z", 1.0, 0.0),
                    series(c, "t_s", "sense_err_C_tx_nm", "τ_x", 1.0, 0.0),
                ],
            ),
            panel(
                "raw reading in S (the flange carries the segment's weight)",
                "force in S (N)",
                vec![
                    series(c, "t_s", "raw_S_fx_n", "f_x (S)", 1.0, 0.0),
                    series(c, "t_s", "raw_S_fy_n", "f_y (S)", 1.0, 0.0),
                    series(c, "t_s", "raw_S_fz_n", "f_z (S)", 1.0, 0.0),
                ],
            ),
        ],
    )?;
    Ok("fig13_sensing".into())
}

/// `fig14_sensorless` (issue 16): the true C.y force and τx, the reading the laws use (the
/// compensated F/T, or the estimate with `force_source = "observer"`) and the momentum
/// observer's estimate.
pub fn sensorless_figure(dir: &Path, c: &HashMap<String, Vec<f64>>) -> anyhow::Result<String> {
    let three = |truth: &str, reading: &str, est: &str| {
        vec![
            series(c, "t_s", truth, "true contact", 1.0, 0.0),
            series(c, "t_s", reading, "the laws' reading", 1.0, 0.0),
            series(c, "t_s", est, "momentum observer", 1.0, 0.0),
        ]
    };
    figure(
        &dir.join("fig14_sensorless"),
        "Fig. 14: the contact wrench without a force sensor (C, about the control point)",
        &[
            panel(
                "force along C.y (thrust)",
                "C.y force (N)",
                three("true_C_fy_n", "sensor_C_fy_n", "est_C_fy_n"),
            ),
            panel(
                "torque about C.x",
                "torque about C.x (N m)",
                three("true_C_tx_nm", "sensor_C_tx_nm", "est_C_tx_nm"),
            ),
        ],
    )?;
    Ok("fig14_sensorless".into())
}
