//! `Simulation.truth()`: the plant's true state at a sample, for evaluating a controller
//! (rewards, plots, checks). A controller must read `measurements()` only.
use super::arrays::{mat, v3, vec1};
use crate::sim;
use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Rows of 3-vectors as an `(n, 3)` array.
fn rows3<'py>(
    py: Python<'py>,
    v: &[nalgebra::Vector3<f64>],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let data: Vec<f64> = v.iter().flat_map(|x| [x.x, x.y, x.z]).collect();
    super::arrays::table(py, &data, 3)
}

/// The truth's dict (keys in the stubs).
pub fn truth<'py>(py: Python<'py>, s: &sim::Simulation) -> PyResult<Bound<'py, PyDict>> {
    let truth = s.plant().truth();
    let d = PyDict::new(py);
    d.set_item("t", s.t())?;
    d.set_item("q", vec1(py, &truth.q()))?;
    d.set_item("qd", vec1(py, &truth.qd()))?;
    let x = truth.segment_pose();
    d.set_item("segment_p_W", v3(py, &x.translation.vector))?;
    d.set_item(
        "segment_R_W",
        mat(py, x.rotation.to_rotation_matrix().matrix()),
    )?;
    let (f, t) = truth.wrench_about(&x.translation.vector);
    d.set_item("contact_force_W", v3(py, &f))?;
    d.set_item("contact_torque_T_W", v3(py, &t))?;
    let src = truth.sources();
    let forces: Vec<_> = src.iter().map(|s| s.force_W).collect();
    let points: Vec<_> = src.iter().map(|s| s.point_W).collect();
    let pen: Vec<f64> = src.iter().map(|s| s.penetration_m).collect();
    d.set_item("source_names", sources_names(src.len(), truth.n_tips()))?;
    d.set_item("source_force_W", rows3(py, &forces)?)?;
    d.set_item("source_point_W", rows3(py, &points)?)?;
    d.set_item("source_penetration_m", vec1(py, &pen))?;
    let n = truth.n_tips();
    let strokes: Vec<f64> = (0..n).map(|a| truth.stroke(a)).collect();
    let cyl: Vec<f64> = (0..n).map(|a| truth.cylinder_force(a)).collect();
    d.set_item("strokes", vec1(py, &strokes))?;
    d.set_item("cylinder_force_n", vec1(py, &cyl))?;
    let (fa, fg) = truth.face_metrics();
    d.set_item("face_angle_rad", fa)?;
    d.set_item("face_gap_m", fg)?;
    let ip = truth.in_plane(&x);
    d.set_item("inplane_radial_m", ip.radial_m)?;
    d.set_item("inplane_tangential_m", ip.tangential_m)?;
    d.set_item("ring_force_n", truth.ring().force_W.norm())?;
    Ok(d)
}

/// `ring`, `tip0`, ..., and `neighbours` when the plant has them (after the tips).
fn sources_names(n: usize, tips: usize) -> Vec<String> {
    (0..n)
        .map(|k| match k {
            0 => "ring".to_string(),
            k if k <= tips => format!("tip{}", k - 1),
            _ => "neighbours".to_string(),
        })
        .collect()
}
