//! The in-plane metric (issue 14) against an independent computation from the trace: the
//! leading face's centre rebuilt from the last row's `seg_*` columns (position of T and the
//! rotation vector of R_WT(t) R_WT(0)ᵀ) and the sector's geometry, its offset from the slot
//! measured along W (the crown slot: radial = W.z, tangential = -W.x).
#![allow(non_snake_case)]
mod common;

use erector::trace::Trace;
use nalgebra::{UnitQuaternion, Vector3};

#[test]
fn inplane_metric_equals_the_trace_reconstruction() {
    let dir = common::fresh_tmp("inplane", "paper");
    let d = dir.to_str().unwrap();
    let o = common::erector(&[
        "run",
        "scenarios/paper.toml",
        "--set",
        "sim.t_end_s=12",
        "--set",
        "controller.control_point=\"cog\"", // an offset of centimetres, not millimetres
        "--out",
        d,
        "--quiet",
    ]);
    assert!(matches!(o.status.code(), Some(0) | Some(1)));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let tr = Trace::read(&dir.join("trace.csv")).unwrap();
    let last = tr.rows.last().unwrap();
    let c = &tr.cols;
    let p_T = Vector3::new(last[c.seg[0]], last[c.seg[1]], last[c.seg[2]]);
    let rv = Vector3::new(last[c.seg[3]], last[c.seg[4]], last[c.seg[5]]);
    // T at the crown start: x radial (W.z), y axial (W.y), z = x × y = -W.x
    let R0 = nalgebra::Matrix3::from_columns(&[Vector3::z(), Vector3::y(), -Vector3::x()]);
    let R = UnitQuaternion::from_scaled_axis(rv)
        .to_rotation_matrix()
        .matrix()
        * R0;
    // the paper's sector: r1 2.35, r2 2.5, 44°, w 1 m; COG at x_c from the tunnel axis
    let (r1, r2, phi, w): (f64, f64, f64, f64) = (2.35, 2.5, 44f64.to_radians(), 1.0);
    let h = phi / 2.0;
    let x_c = 2.0 / 3.0 * (r2.powi(3) - r1.powi(3)) / (r2 * r2 - r1 * r1) * h.sin() / h;
    let r_mean = (r1 + r2) / 2.0;
    let face_T = Vector3::new(r_mean - x_c, w / 2.0, 0.0);
    let p = p_T + R * face_T;
    let radial = p.z - r_mean;
    let tangential = -p.x;
    let (mr, mt) = (
        s["inplane_radial_final_m"].as_f64().unwrap(),
        s["inplane_tangential_final_m"].as_f64().unwrap(),
    );
    // the metric measures along the ring face's own axes (turned 0.05 rad about the radial
    // axis): second order here, e·(1 - cos 0.05) + gap·sin 0.05 < 0.01 mm at these offsets;
    // 0.1 mm is the bound
    assert!(
        (mr - radial).abs() < 1e-4 && (mt - tangential).abs() < 1e-4,
        "metric ({mr}, {mt}) vs trace ({radial}, {tangential})"
    );
    // and the norm is theirs
    let n = s["inplane_error_final_m"].as_f64().unwrap();
    assert!((n - mr.hypot(mt)).abs() < 1e-12);
    // the case is not trivial: the COG-held segment turned flush leaves its face 25 mm and
    // more off its slot (0.5 m × sin 0.05 from the turn alone)
    assert!(tangential.abs() > 0.02, "tangential {tangential}");
    let _ = std::fs::remove_dir_all(&dir);
}
