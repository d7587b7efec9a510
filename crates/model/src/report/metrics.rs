//! The run metrics, defined once (as `crates/model/src/trace/schema.rs` is for the trace's columns): every
//! metric of [`Summary`] with its name (the `summary.json` key, unit in the name), what it is,
//! how to read it, and whether it is a `runs.csv` column. `runs.csv`'s metric columns, their
//! values and a batch's `summary.json` statistics derive from [`TABLE`]; the pass criteria,
//! in their own order, are [`super::criteria::CRITERIA`] (those under a limit judge the
//! metric of their name).
use super::Summary;
use crate::Real;

/// One metric of a run.
#[derive(Debug, Clone, Copy)]
pub struct MetricDef {
    /// Its key in `summary.json` and its column in `runs.csv` (unit in the name).
    pub name: &'static str,
    /// What it measures, in a line.
    pub doc: &'static str,
    /// Whether `runs.csv` has it as a column (then a batch's `summary.json` gives its
    /// min/median/max too).
    pub column: bool,
    /// Its value in a summary, None when the run never reached what it measures.
    pub read: fn(&Summary) -> Option<Real>,
}

/// A `runs.csv` column.
const fn col(
    name: &'static str,
    doc: &'static str,
    read: fn(&Summary) -> Option<Real>,
) -> MetricDef {
    MetricDef {
        name,
        doc,
        column: true,
        read,
    }
}

/// A metric of `summary.json` only.
const fn extra(
    name: &'static str,
    doc: &'static str,
    read: fn(&Summary) -> Option<Real>,
) -> MetricDef {
    MetricDef {
        name,
        doc,
        column: false,
        read,
    }
}

/// Every metric; the columns in `runs.csv` order (each extra next to its relatives).
pub const TABLE: &[MetricDef] = &[
    col(
        "t_cylinder_contact_s",
        "first tip contact (a tip's force over 1 N, from the plant)",
        |s| s.t_cylinder_contact_s,
    ),
    col(
        "t_ring_contact_s",
        "first ring contact (the ring's force over 1 N, from the plant)",
        |s| s.t_ring_contact_s,
    ),
    col(
        "force_y_mean_n",
        "mean sensed C.y force from 1 s after tip contact until ring contact",
        |s| s.force_y_mean_n,
    ),
    col(
        "force_y_std_n",
        "standard deviation of the sensed C.y force over the same window",
        |s| s.force_y_std_n,
    ),
    col(
        "force_y_final_n",
        "mean sensed C.y force over the last second",
        |s| s.force_y_final_n,
    ),
    col(
        "torque_x_peak_nm",
        "largest |sensed torque about C.x| after ring contact",
        |s| s.torque_x_peak_nm,
    ),
    extra(
        "torque_x_peak_after_impact_nm",
        "the same from 0.1 s after ring contact (past the impact)",
        |s| s.torque_x_peak_after_impact_nm,
    ),
    col(
        "torque_x_align_mean_nm",
        "mean |torque about C.x| while the segment turns flush (the paper's \"τx of 800 Nm\")",
        |s| s.torque_x_align_mean_nm,
    ),
    col(
        "t_aligned_s",
        "when the face angle first dropped below 0.005 rad after ring contact",
        |s| s.t_aligned_s,
    ),
    col(
        "face_angle_final_rad",
        "final angle of the leading face to the ring face (truth)",
        |s| Some(s.face_angle_final_rad),
    ),
    col(
        "face_gap_final_m",
        "final largest distance of the leading face's corners from the ring face",
        |s| Some(s.face_gap_final_m),
    ),
    col(
        "inplane_error_final_m",
        "final offset of the leading face's centre from its slot, in the ring face's plane",
        |s| Some(s.inplane_error_final_m),
    ),
    col(
        "inplane_radial_final_m",
        "its part along the slot's radial axis (C.x)",
        |s| Some(s.inplane_radial_final_m),
    ),
    col(
        "inplane_tangential_final_m",
        "its part along the slot's tangential axis (C.z)",
        |s| Some(s.inplane_tangential_final_m),
    ),
    col(
        "inplane_error_estimate_final_m",
        "the same offset by the controller's estimate of the pose (its own belief)",
        |s| Some(s.inplane_error_estimate_final_m),
    ),
    extra(
        "inplane_estimate_radial_final_m",
        "its part along the slot's radial axis (C.x)",
        |s| Some(s.inplane_estimate_radial_final_m),
    ),
    extra(
        "inplane_estimate_tangential_final_m",
        "its part along the slot's tangential axis (C.z)",
        |s| Some(s.inplane_estimate_tangential_final_m),
    ),
    col(
        "selection_max_jump",
        "largest change of a selection-diagonal entry from one sample to the next",
        |s| Some(s.selection_max_jump),
    ),
    col(
        "cond_max",
        "largest condition number of the controller's 6x6 Jacobian",
        |s| Some(s.cond_max),
    ),
    extra(
        "damped_samples",
        "samples on the damped inverse of the Jacobian",
        |s| Some(s.damped_samples as Real),
    ),
    extra(
        "saturated_samples",
        "samples with an effort at its URDF limit",
        |s| Some(s.saturated_samples as Real),
    ),
    extra(
        "ft_held_samples",
        "samples on an F/T reading held from an earlier one (lost, frozen or saturated)",
        |s| Some(s.ft_held_samples as Real),
    ),
    col(
        "tip_impact_peak_n",
        "peak sensed C.y force within 0.5 s of the first tip contact",
        |s| s.tip_impact_peak_n,
    ),
    col(
        "tip_impact_settle_s",
        "time from tip contact until the C.y force stays within 10% of f_d (until ring contact)",
        |s| s.tip_impact_settle_s,
    ),
    col(
        "tip_impact_impulse_n_s",
        "∫ sensed C.y force dt over the first 50 ms of tip contact",
        |s| s.tip_impact_impulse_n_s,
    ),
    col(
        "force_y_final_std_n",
        "standard deviation of the sensed C.y force over the last second",
        |s| s.force_y_final_std_n,
    ),
    col(
        "ring_force_final_std_n",
        "standard deviation of the ring force over the last second",
        |s| s.ring_force_final_std_n,
    ),
    col(
        "face_angle_max_after_flush_rad",
        "largest face angle from 1 s after the face first came flush",
        |s| s.face_angle_max_after_flush_rad,
    ),
    extra(
        "face_gap_max_after_flush_m",
        "largest face gap over the same",
        |s| s.face_gap_max_after_flush_m,
    ),
    col(
        "t_ring_lost_s",
        "when the ring was lost after flush (its force under 1 N for 0.1 s), if it was",
        |s| s.t_ring_lost_s,
    ),
    extra(
        "t_ft_fallback_s",
        "when the controller fell back to position control on an F/T timeout, if it did",
        |s| s.t_ft_fallback_s,
    ),
    col(
        "speed_ratio_max",
        "largest joint speed over its URDF limit (past sim.speed_limit_factor the run diverges)",
        |s| Some(s.speed_ratio_max),
    ),
    col(
        "force_y_push_rms_error_n",
        "RMS of the true (not sensed) C.y force − f_d from 1 s after tip contact to ring contact",
        |s| s.force_y_push_rms_error_n,
    ),
    col(
        "force_y_hold_rms_error_n",
        "RMS of the true C.y force − f_d from 4 s after flush to the end",
        |s| s.force_y_hold_rms_error_n,
    ),
    extra(
        "force_y_hold_max_error_n",
        "largest |true C.y force − f_d| over the same",
        |s| s.force_y_hold_max_error_n,
    ),
    col("steps", "controller samples run", |s| Some(s.steps as Real)),
];

/// How many metrics are `runs.csv` columns.
const fn column_count() -> usize {
    let (mut n, mut i) = (0, 0);
    while i < TABLE.len() {
        n += TABLE[i].column as usize;
        i += 1;
    }
    n
}

/// The columns' names, in table order, computed at compile time so that [`COLUMNS`] is a
/// constant like the hand-kept list it replaces.
const COLUMN_NAMES: [&str; column_count()] = {
    let mut out = [""; column_count()];
    let (mut i, mut k) = (0, 0);
    while i < TABLE.len() {
        if TABLE[i].column {
            out[k] = TABLE[i].name;
            k += 1;
        }
        i += 1;
    }
    out
};

/// The metric columns of `runs.csv`, in order (wall time is not a metric: it is not
/// reproducible).
pub const COLUMNS: &[&str] = &COLUMN_NAMES;

/// The metrics that are `runs.csv` columns, in order.
pub fn columns() -> impl Iterator<Item = &'static MetricDef> {
    TABLE.iter().filter(|d| d.column)
}

/// The metric named `name`, if there is one.
pub fn get(name: &str) -> Option<&'static MetricDef> {
    TABLE.iter().find(|d| d.name == name)
}

/// A summary's `runs.csv` values, in [`COLUMNS`] order (NaN for a missing one).
pub fn column_values(s: &Summary) -> Vec<Real> {
    columns()
        .map(|d| (d.read)(s).unwrap_or(Real::NAN))
        .collect()
}

#[cfg(test)]
#[path = "metrics_tests.rs"]
mod tests;
