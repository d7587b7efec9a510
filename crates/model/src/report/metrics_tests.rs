//! The tables against what they replaced and against [`Summary`].
use super::*;
use crate::report::criteria::{self, Judge, CRITERIA, NAMES};
use crate::report::{FinalState, Metrics, RunInfo};
use std::collections::HashSet;

/// `batch::METRICS` as it was written by hand before the table (issue 29): the derived list
/// must keep `runs.csv`'s columns and their order.
const FORMER_METRICS: &[&str] = &[
    "t_cylinder_contact_s",
    "t_ring_contact_s",
    "force_y_mean_n",
    "force_y_std_n",
    "force_y_final_n",
    "torque_x_peak_nm",
    "torque_x_align_mean_nm",
    "t_aligned_s",
    "face_angle_final_rad",
    "face_gap_final_m",
    "inplane_error_final_m",
    "inplane_radial_final_m",
    "inplane_tangential_final_m",
    "inplane_error_estimate_final_m",
    "selection_max_jump",
    "cond_max",
    "tip_impact_peak_n",
    "tip_impact_settle_s",
    "tip_impact_impulse_n_s",
    "force_y_final_std_n",
    "ring_force_final_std_n",
    "face_angle_max_after_flush_rad",
    "t_ring_lost_s",
    "speed_ratio_max",
    "force_y_push_rms_error_n",
    "force_y_hold_rms_error_n",
    "steps",
];

/// `criteria::NAMES` as it was written by hand: `summary.json`'s criteria order.
const FORMER_NAMES: &[&str] = &[
    "complete",
    "stable",
    "face_angle_final_rad",
    "face_gap_final_m",
    "inplane_error_final_m",
    "ring_held",
    "force_y_hold_rms_error_n",
    "force_y_push_rms_error_n",
];

/// The `summary.json` keys that are not metrics: the run's identity, verdicts, inputs and
/// wall time (not reproducible), and the nested blocks.
const NOT_METRICS: &[&str] = &[
    "scenario",
    "scenario_hash",
    "seed",
    "contact",
    "stable",
    "pass",
    "wall_s",
    "stop_reason",
    "t_end_s",
    "complete",
    "trace_rows",
    "sensing",
    "criteria",
];

/// A summary of a run that never touched anything (every optional metric null).
fn summary() -> Summary {
    let info = RunInfo {
        scenario: "t".into(),
        scenario_hash: "h".into(),
        seed: 1,
        contact: "analytic".into(),
        t_end_s: 20.0,
        steps: 10,
        wall_s: 0.5,
        stop_reason: None,
        stable: true,
        complete: true,
        f_d_n: 500.0,
    };
    let fin = FinalState {
        face_angle_rad: 0.001,
        face_gap_m: 0.002,
        inplane: (0.003, 0.004),
        inplane_estimate: (0.0, 0.0),
    };
    Summary::build(info, &Metrics::default(), &fin)
}

#[test]
fn derived_lists_equal_the_former_literals() {
    assert_eq!(COLUMNS, FORMER_METRICS);
    assert_eq!(NAMES, FORMER_NAMES);
    let judged: Vec<String> = criteria::judge(&summary(), 500.0)
        .into_iter()
        .map(|c| c.name)
        .collect();
    assert_eq!(judged, FORMER_NAMES);
}

#[test]
fn every_summary_metric_is_in_the_table_once() {
    let names: Vec<&str> = TABLE.iter().map(|d| d.name).collect();
    let unique: HashSet<&str> = names.iter().copied().collect();
    assert_eq!(
        unique.len(),
        names.len(),
        "a metric listed twice: {names:?}"
    );
    let json = serde_json::to_value(summary()).unwrap();
    let keys: Vec<&String> = json.as_object().unwrap().keys().collect();
    for k in &keys {
        let (metric, other) = (
            unique.contains(k.as_str()),
            NOT_METRICS.contains(&k.as_str()),
        );
        assert!(
            metric != other,
            "summary key {k}: metric {metric}, not a metric {other}"
        );
    }
    for n in &names {
        assert!(keys.iter().any(|k| k == n), "{n} is not a summary key");
    }
}

/// Each metric reads its own field: every metric of a summary set to its own value.
#[test]
fn every_metric_reads_its_own_field() {
    let mut json = serde_json::to_value(summary()).unwrap();
    for (k, d) in TABLE.iter().enumerate() {
        json[d.name] = (k + 1).into();
    }
    let s: Summary = serde_json::from_value(json).unwrap();
    for (k, d) in TABLE.iter().enumerate() {
        assert_eq!((d.read)(&s), Some((k + 1) as Real), "{}", d.name);
    }
    let values = column_values(&s);
    assert_eq!(values.len(), COLUMNS.len());
    for (v, name) in values.iter().zip(COLUMNS) {
        assert_eq!(Some(*v), (get(name).unwrap().read)(&s), "{name}");
    }
}

#[test]
fn a_missing_metric_is_nan_in_its_column() {
    let s = summary();
    let v = column_values(&s);
    let at = |n: &str| v[COLUMNS.iter().position(|c| *c == n).unwrap()];
    assert!(at("t_ring_contact_s").is_nan());
    assert_eq!(at("face_angle_final_rad"), 0.001);
    assert_eq!(at("steps"), 10.0);
}

/// A criterion under a limit judges a metric of its name; the others have rules.
#[test]
fn criteria_under_a_limit_judge_metrics() {
    let unique: HashSet<&str> = NAMES.iter().copied().collect();
    assert_eq!(unique.len(), NAMES.len());
    for c in CRITERIA {
        if let Judge::Below = c.judge {
            assert!(get(c.name).is_some(), "{}: no such metric", c.name);
            assert!(c.limit.value(500.0).is_some(), "{}: no limit", c.name);
        }
    }
    let list = criteria::judge(&summary(), 500.0);
    let by = |n: &str| list.iter().find(|c| c.name == n).unwrap();
    let angle = by("face_angle_final_rad");
    assert_eq!(
        (angle.value, angle.limit, angle.pass),
        (Some(0.001), Some(0.005), true)
    );
    // the face never came flush: the hold fails at 5% of f_d, the push is not judged
    let hold = by("force_y_hold_rms_error_n");
    assert_eq!(
        (hold.value, hold.limit, hold.pass),
        (None, Some(25.0), false)
    );
    let push = by("force_y_push_rms_error_n");
    assert_eq!((push.limit, push.pass), (None, true));
    assert!(!summary().pass);
}
