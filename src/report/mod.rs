//! Run metrics (docs/DESIGN.md §8), accumulated sample by sample (nothing buffered), the pass
//! criteria, and the summary written to `summary.json`.
pub mod figures;
pub mod plot;

use crate::Real;

/// The paper's precision (§4), the pass criteria of every run.
pub mod criteria {
    use crate::Real;
    /// Final face angle between the segment's leading face and the ring face (rad).
    pub const FACE_ANGLE_MAX_RAD: Real = 0.005;
    /// Final face gap: largest distance of the leading face's corners from the ring face (m).
    pub const FACE_GAP_MAX_M: Real = 0.01;
    /// Final in-plane offset of the leading face's centre from its slot (m), paper §4's
    /// "position precision is 0.01 m".
    pub const INPLANE_MAX_M: Real = 0.01;
    /// The criteria in words, for messages.
    pub const TEXT: &str = "face angle < 0.005 rad, face gap < 0.01 m, in-plane offset < 0.01 m";
}
use serde::{Deserialize, Serialize};

/// `summary.json`: docs/DESIGN.md §8 keys, units in the names, plus a few more.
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
    /// The leading face centre's offset from its slot on the ring, in the ring face's plane
    /// (norm of the radial and tangential parts below).
    pub inplane_error_final_m: Real,
    pub stable: bool,
    pub pass: bool,
    pub steps: usize,
    pub wall_s: Real,
    /// Why the run stopped early (divergence), if it did.
    pub stop_reason: Option<String>,
    pub t_end_s: Real,
    /// Extras.
    pub selection_max_jump: Real,
    pub torque_x_peak_after_impact_nm: Option<Real>,
    /// Mean |torque about C.x| while the segment turns flush: from 0.1 s after ring contact
    /// until the face angle first drops below 0.005 rad (the quantity of the paper's
    /// "τx of 800 Nm").
    pub torque_x_align_mean_nm: Option<Real>,
    /// When the face angle first dropped below 0.005 rad after ring contact.
    pub t_aligned_s: Option<Real>,
    pub cond_max: Real,
    pub damped_samples: usize,
    pub saturated_samples: usize,
    pub ft_held_samples: usize,
    /// The same for the controller's estimate of the segment pose (its own belief).
    pub inplane_error_estimate_final_m: Real,
    /// The in-plane offset's parts: along the slot's radial (C.x) and tangential (C.z) axes.
    pub inplane_radial_final_m: Real,
    pub inplane_tangential_final_m: Real,
    pub inplane_estimate_radial_final_m: Real,
    pub inplane_estimate_tangential_final_m: Real,
    pub complete: bool,
    /// When the controller fell back to position control on an F/T timeout, if it did.
    #[serde(default)]
    pub t_ft_fallback_s: Option<Real>,
}

/// Streaming accumulator of the §8 metrics.
#[derive(Debug, Clone, Default)]
pub struct Metrics {
    pub t_cyl: Option<Real>,
    pub t_ring: Option<Real>,
    fy: Welford,
    fy_final: Welford,
    tx_peak: Option<Real>,
    tx_peak_late: Option<Real>,
    tx_align: Welford,
    pub t_aligned: Option<Real>,
    s_prev: Option<[Real; 6]>,
    pub s_jump: Real,
    pub cond_max: Real,
    pub damped: usize,
    pub saturated: usize,
    pub ft_held: usize,
    pub t_fallback: Option<Real>,
}

#[derive(Debug, Clone, Copy, Default)]
struct Welford {
    n: usize,
    mean: Real,
    m2: Real,
}

impl Welford {
    /// Adds a sample; lost ones (NaN) are skipped.
    fn push(&mut self, x: Real) {
        if !x.is_finite() {
            return;
        }
        self.n += 1;
        let d = x - self.mean;
        self.mean += d / self.n as Real;
        self.m2 += d * (x - self.mean);
    }
    fn mean(&self) -> Option<Real> {
        (self.n > 0).then_some(self.mean)
    }
    fn std(&self) -> Option<Real> {
        (self.n > 1).then(|| (self.m2 / (self.n - 1) as Real).sqrt())
    }
}

/// One sample as the metrics need it.
pub struct Sample<'a> {
    pub t: Real,
    pub t_end: Real,
    /// Truth: largest tip contact force and ring contact force magnitudes (N).
    pub tip_force_n: Real,
    pub ring_force_n: Real,
    /// Sensor force along C.y and torque about C.x (N, N m).
    pub sensor_fy: Real,
    pub sensor_tx: Real,
    pub s: &'a [Real; 6],
    pub cond: Real,
    pub damped: bool,
    pub saturated: bool,
    pub ft_held: bool,
    pub ft_fallback: bool,
    /// Truth: face angle to the ring (rad).
    pub face_angle: Real,
}

impl Metrics {
    pub fn push(&mut self, s: &Sample) {
        if self.t_cyl.is_none() && s.tip_force_n > 1.0 {
            self.t_cyl = Some(s.t);
        }
        if self.t_ring.is_none() && s.ring_force_n > 1.0 {
            self.t_ring = Some(s.t);
        }
        if let Some(tc) = self.t_cyl {
            if s.t >= tc + 1.0 && self.t_ring.is_none() {
                self.fy.push(s.sensor_fy);
            }
        }
        if s.t > s.t_end - 1.0 {
            self.fy_final.push(s.sensor_fy);
        }
        if let Some(tr) = self.t_ring {
            let a = s.sensor_tx.abs();
            self.tx_peak = Some(self.tx_peak.map_or(a, |p: Real| p.max(a)));
            // the quasi-static part: after the impact transient (0.1 s)
            if s.t >= tr + 0.1 {
                self.tx_peak_late = Some(self.tx_peak_late.map_or(a, |p: Real| p.max(a)));
            }
            if self.t_aligned.is_none() && s.face_angle < criteria::FACE_ANGLE_MAX_RAD {
                self.t_aligned = Some(s.t);
            }
            if s.t >= tr + 0.1 && self.t_aligned.is_none() {
                self.tx_align.push(a);
            }
        }
        if let Some(p) = self.s_prev {
            for k in 0..6 {
                self.s_jump = self.s_jump.max((s.s[k] - p[k]).abs());
            }
        }
        self.s_prev = Some(*s.s);
        self.cond_max = self.cond_max.max(s.cond);
        self.damped += s.damped as usize;
        self.saturated += s.saturated as usize;
        self.ft_held += s.ft_held as usize;
        if s.ft_fallback && self.t_fallback.is_none() {
            self.t_fallback = Some(s.t);
        }
    }

    pub fn force_y_mean(&self) -> Option<Real> {
        self.fy.mean()
    }
    pub fn force_y_std(&self) -> Option<Real> {
        self.fy.std()
    }
    pub fn force_y_final(&self) -> Option<Real> {
        self.fy_final.mean()
    }
    pub fn torque_x_peak(&self) -> Option<Real> {
        self.tx_peak
    }
    pub fn torque_x_peak_late(&self) -> Option<Real> {
        self.tx_peak_late
    }
    pub fn torque_x_align_mean(&self) -> Option<Real> {
        self.tx_align.mean()
    }
}

/// Pass criteria of docs/DESIGN.md §8 (paper §4's precision: 0.005 rad, 0.01 m).
pub fn passes(stable: bool, face_angle: Real, face_gap: Real, inplane: Real) -> bool {
    stable
        && face_angle < criteria::FACE_ANGLE_MAX_RAD
        && face_gap < criteria::FACE_GAP_MAX_M
        && inplane < criteria::INPLANE_MAX_M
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
        Summary {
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
            pass: passes(
                info.stable,
                fin.face_angle_rad,
                fin.face_gap_m,
                fin.inplane.0.hypot(fin.inplane.1),
            ) && info.complete,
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
        }
    }
}
