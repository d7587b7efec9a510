//! `summary.json`: what a finished run reports, built from its metrics and final state.
use super::{criteria, sensing, Metrics};
use crate::Real;
use serde::{Deserialize, Serialize};

/// `summary.json`: docs/DESIGN.md §8 keys, units in the names, plus a few more. The metrics
/// are described in [`super::metrics::TABLE`], which also makes `runs.csv`'s columns: a new
/// metric is a field here, its value in [`Summary::build`] and a row there.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub scenario: String,
    pub scenario_hash: String,
    pub seed: u64,
    pub contact: String,
    pub t_cylinder_contact_s: Option<Real>,
    pub t_ring_contact_s: Option<Real>,
    pub force_y_mean_n: Option<Real>,
    pub force_y_std_n: Option<Real>,
    pub force_y_final_n: Option<Real>,
    pub torque_x_peak_nm: Option<Real>,
    pub face_angle_final_rad: Real,
    pub face_gap_final_m: Real,
    pub inplane_error_final_m: Real,
    pub stable: bool,
    pub pass: bool,
    pub steps: usize,
    pub wall_s: Real,
    /// Why the run stopped early (divergence), if it did.
    pub stop_reason: Option<String>,
    pub t_end_s: Real,
    pub selection_max_jump: Real,
    pub torque_x_peak_after_impact_nm: Option<Real>,
    pub torque_x_align_mean_nm: Option<Real>,
    pub t_aligned_s: Option<Real>,
    pub cond_max: Real,
    pub damped_samples: usize,
    pub saturated_samples: usize,
    pub ft_held_samples: usize,
    pub inplane_error_estimate_final_m: Real,
    pub inplane_radial_final_m: Real,
    pub inplane_tangential_final_m: Real,
    pub inplane_estimate_radial_final_m: Real,
    pub inplane_estimate_tangential_final_m: Real,
    pub complete: bool,
    #[serde(default)]
    pub t_ft_fallback_s: Option<Real>,
    #[serde(default)]
    pub speed_ratio_max: Real,
    #[serde(default)]
    pub tip_impact_peak_n: Option<Real>,
    #[serde(default)]
    pub tip_impact_settle_s: Option<Real>,
    #[serde(default)]
    pub tip_impact_impulse_n_s: Option<Real>,
    #[serde(default)]
    pub force_y_final_std_n: Option<Real>,
    #[serde(default)]
    pub ring_force_final_std_n: Option<Real>,
    #[serde(default)]
    pub face_angle_max_after_flush_rad: Option<Real>,
    #[serde(default)]
    pub face_gap_max_after_flush_m: Option<Real>,
    #[serde(default)]
    pub t_ring_lost_s: Option<Real>,
    /// Rows of the run's `trace.csv` (the manifest readers check it against), when written.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trace_rows: Option<usize>,
    /// What the controller used against the truth while in contact ([`sensing`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensing: Option<sensing::SensingSummary>,
    #[serde(default)]
    pub force_y_hold_rms_error_n: Option<Real>,
    #[serde(default)]
    pub force_y_hold_max_error_n: Option<Real>,
    #[serde(default)]
    pub force_y_push_rms_error_n: Option<Real>,
    /// Every pass criterion with its value, limit and verdict; `pass` is all of them.
    #[serde(default)]
    pub criteria: Vec<criteria::Criterion>,
}

/// What a run knows about itself when it ends (besides its metrics).
pub struct RunInfo {
    pub scenario: String,
    pub scenario_hash: String,
    pub seed: u64,
    pub contact: String,
    pub t_end_s: Real,
    pub steps: usize,
    pub wall_s: Real,
    /// Why the run stopped early (divergence or interruption), if it did.
    pub stop_reason: Option<String>,
    pub stable: bool,
    pub complete: bool,
    /// The desired C.y force (N), for the force-tracking criterion.
    pub f_d_n: Real,
}

/// The true final state the summary judges.
pub struct FinalState {
    pub face_angle_rad: Real,
    pub face_gap_m: Real,
    /// (radial, tangential) offsets of the truth and of the estimate (m).
    pub inplane: (Real, Real),
    pub inplane_estimate: (Real, Real),
}

impl Summary {
    /// The summary of a run from its info, its metrics and its final state.
    pub fn build(info: RunInfo, m: &Metrics, fin: &FinalState) -> Summary {
        // judged on the summary itself, once it holds every metric
        let f_d_n = info.f_d_n;
        let mut s = Summary {
            scenario: info.scenario,
            scenario_hash: info.scenario_hash,
            seed: info.seed,
            contact: info.contact,
            t_cylinder_contact_s: m.t_cyl,
            t_ring_contact_s: m.t_ring,
            force_y_mean_n: m.force_y_mean(),
            force_y_std_n: m.force_y_std(),
            force_y_final_n: m.force_y_final(),
            torque_x_peak_nm: m.torque_x_peak(),
            face_angle_final_rad: fin.face_angle_rad,
            face_gap_final_m: fin.face_gap_m,
            inplane_error_final_m: fin.inplane.0.hypot(fin.inplane.1),
            stable: info.stable,
            pass: false,
            steps: info.steps,
            wall_s: info.wall_s,
            stop_reason: info.stop_reason,
            t_end_s: info.t_end_s,
            selection_max_jump: m.s_jump,
            torque_x_peak_after_impact_nm: m.torque_x_peak_late(),
            torque_x_align_mean_nm: m.torque_x_align_mean(),
            t_aligned_s: m.t_aligned,
            cond_max: m.cond_max,
            damped_samples: m.damped,
            saturated_samples: m.saturated,
            ft_held_samples: m.ft_held,
            inplane_error_estimate_final_m: fin.inplane_estimate.0.hypot(fin.inplane_estimate.1),
            inplane_radial_final_m: fin.inplane.0,
            inplane_tangential_final_m: fin.inplane.1,
            inplane_estimate_radial_final_m: fin.inplane_estimate.0,
            inplane_estimate_tangential_final_m: fin.inplane_estimate.1,
            complete: info.complete,
            t_ft_fallback_s: m.t_fallback,
            speed_ratio_max: m.speed_ratio_max,
            tip_impact_peak_n: m.impact_peak,
            tip_impact_settle_s: m.impact_settle(),
            tip_impact_impulse_n_s: m.impact_impulse,
            force_y_final_std_n: m.fy_final.std(),
            ring_force_final_std_n: m.ring_final.std(),
            face_angle_max_after_flush_rad: m.face_angle_max_after_flush,
            face_gap_max_after_flush_m: m.face_gap_max_after_flush,
            t_ring_lost_s: m.t_ring_lost,
            trace_rows: None,
            sensing: m.sensing.summary(),
            force_y_hold_rms_error_n: m.force_hold.stat_if_any().map(|s| s.rms),
            force_y_hold_max_error_n: m.force_hold.stat_if_any().map(|s| s.worst.abs()),
            force_y_push_rms_error_n: m.force_push.stat_if_any().map(|s| s.rms),
            criteria: Vec::new(),
        };
        s.criteria = criteria::judge(&s, f_d_n);
        s.pass = s.criteria.iter().all(|c| c.pass);
        s
    }
}
