//! Run metrics (docs/DESIGN.md §8), accumulated sample by sample (nothing buffered), the pass
//! criteria, and the summary written to `summary.json`.

pub mod criteria;
pub mod sensing;

use crate::Real;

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
    /// The largest joint speed over its URDF velocity limit during the run (the actuators
    /// cannot exceed 1; a run past `sim.speed_limit_factor` stops as diverging).
    #[serde(default)]
    pub speed_ratio_max: Real,
    /// Tip impact: the sensed C.y force's peak within 0.5 s of the first tip contact, and the
    /// time from that contact until it stays within 10% of f_d (until ring contact).
    #[serde(default)]
    pub tip_impact_peak_n: Option<Real>,
    #[serde(default)]
    pub tip_impact_settle_s: Option<Real>,
    /// ∫ sensed C.y force dt over the first 50 ms of tip contact (N s).
    #[serde(default)]
    pub tip_impact_impulse_n_s: Option<Real>,
    /// Contact noise in the hold: standard deviation of the sensed C.y force and of the ring
    /// force over the last second.
    #[serde(default)]
    pub force_y_final_std_n: Option<Real>,
    #[serde(default)]
    pub ring_force_final_std_n: Option<Real>,
    /// The hold, from 1 s after the face first came flush: the largest face angle and gap,
    /// and when the ring was lost
    /// (force under 1 N for 0.1 s), if it was (a lost ring fails the placement).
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
    /// Force tracking in the hold (from 1 s after flush): RMS and largest |true C.y force −
    /// f_d| (N), the true force the erector transmits (not the sensor's reading).
    #[serde(default)]
    pub force_y_hold_rms_error_n: Option<Real>,
    #[serde(default)]
    pub force_y_hold_max_error_n: Option<Real>,
    /// The same RMS in the push, from 1 s after the tips touch until ring contact.
    #[serde(default)]
    pub force_y_push_rms_error_n: Option<Real>,
    /// Every pass criterion with its value, limit and verdict; `pass` is all of them.
    #[serde(default)]
    pub criteria: Vec<criteria::Criterion>,
}

/// Streaming accumulator of the §8 metrics.
#[derive(Debug, Clone, Default)]
pub struct Metrics {
    pub sensing: sensing::SensingStats,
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
    pub speed_ratio_max: Real,
    /// Tip impact: peak sensed C.y force within 0.5 s of the first tip contact, and the last
    /// time before ring contact the force was off `f_d` by more than 10%.
    pub impact_peak: Option<Real>,
    /// ∫ sensed C.y force dt over the first 50 ms of tip contact (N s): the momentum the
    /// impact transfers, which does not depend on the contact stiffness that sets the peak.
    pub impact_impulse: Option<Real>,
    last_t: Option<Real>,
    last_excursion: Option<Real>,
    /// The last second's ring force spread (contact noise in the hold; the sensed C.y force's
    /// is `fy_final`'s).
    ring_final: Welford,
    /// After flush: the largest face angle and gap, and when the ring was lost (its force
    /// under 1 N for 0.1 s in a row), if it was.
    pub face_angle_max_after_flush: Option<Real>,
    pub face_gap_max_after_flush: Option<Real>,
    pub t_ring_lost: Option<Real>,
    ring_gone_since: Option<Real>,
    /// The hold's force tracking (true C.y force − f_d).
    pub force_hold: ErrAcc,
    pub force_push: ErrAcc,
}

/// Sum of squares and largest magnitude of an error.
#[derive(Debug, Clone, Copy, Default)]
pub struct ErrAcc {
    pub n: usize,
    pub sum_sq: Real,
    pub max: Option<Real>,
}

impl ErrAcc {
    fn push(&mut self, a: Real) {
        self.n += 1;
        self.sum_sq += a * a;
        self.max = Some(self.max.map_or(a, |m| m.max(a)));
    }
    /// RMS, if any sample came.
    pub fn rms(&self) -> Option<Real> {
        (self.n > 0).then(|| (self.sum_sq / self.n as Real).sqrt())
    }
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
    /// Truth: the largest joint speed over its URDF limit.
    pub speed_ratio: Real,
    /// Truth: face gap (m); the desired C.y force (N).
    pub face_gap: Real,
    pub f_d: Real,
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
        self.speed_ratio_max = self.speed_ratio_max.max(s.speed_ratio);
        self.push_phases(s);
    }

    /// The tip impact, the last second's noise and the hold after flush.
    fn push_phases(&mut self, s: &Sample) {
        if let Some(tc) = self.t_cyl {
            if s.t < tc + 0.5 && s.sensor_fy.is_finite() {
                self.impact_peak =
                    Some(self.impact_peak.map_or(s.sensor_fy, |p| p.max(s.sensor_fy)));
            }
            if s.t < tc + 0.05 && s.sensor_fy.is_finite() {
                let dt = self.last_t.map_or(0.0, |p| s.t - p);
                *self.impact_impulse.get_or_insert(0.0) += s.sensor_fy * dt;
            }
            let before_ring = self.t_ring.is_none_or(|tr| s.t < tr);
            if before_ring && (s.sensor_fy - s.f_d).abs() > 0.1 * s.f_d.abs() {
                self.last_excursion = Some(s.t);
            }
        }
        if s.t > s.t_end - 1.0 {
            self.ring_final.push(s.ring_force_n);
        }
        self.last_t = Some(s.t);
        if let Some(ta) = self.t_aligned {
            // the hold: from 1 s after the face first came flush (the turn has settled)
            let max = |m: &mut Option<Real>, v: Real| *m = Some(m.map_or(v, |p: Real| p.max(v)));
            if s.t >= ta + 1.0 {
                max(&mut self.face_angle_max_after_flush, s.face_angle);
                max(&mut self.face_gap_max_after_flush, s.face_gap);
            }
            if s.ring_force_n < 1.0 && s.t > ta {
                let since = *self.ring_gone_since.get_or_insert(s.t);
                if s.t - since >= 0.1 - 1e-9 && self.t_ring_lost.is_none() {
                    self.t_ring_lost = Some(since);
                }
            } else {
                self.ring_gone_since = None;
            }
        }
    }

    /// Time from the first tip contact until the C.y force stayed within 10% of f_d.
    pub fn impact_settle(&self) -> Option<Real> {
        let tc = self.t_cyl?;
        Some(self.last_excursion.map_or(0.0, |t| t - tc))
    }

    /// Force tracking: one in-contact sample of the true C.y force the erector transmits,
    /// counted in the push (from 1 s after the tips touch until ring contact, the window of
    /// `force_y_mean_n`) and in the hold (from `HOLD_AFTER_FLUSH_S` after flush).
    pub fn push_force_tracking(&mut self, t: Real, true_fy: Real, f_d: Real) {
        let e = true_fy - f_d;
        let a = if e.is_finite() {
            e.abs()
        } else {
            Real::INFINITY
        };
        let pushing = self.t_cyl.is_some_and(|tc| t >= tc + 1.0) && self.t_ring.is_none();
        let holding = self
            .t_aligned
            .is_some_and(|ta| t >= ta + criteria::HOLD_AFTER_FLUSH_S);
        if pushing {
            self.force_push.push(a);
        }
        if holding {
            self.force_hold.push(a);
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
        let criteria = criteria::judge(&criteria::Judged {
            stable: info.stable,
            stop_reason: info.stop_reason.clone(),
            complete: info.complete,
            face_angle_rad: fin.face_angle_rad,
            face_gap_m: fin.face_gap_m,
            inplane_m: fin.inplane.0.hypot(fin.inplane.1),
            t_ring_lost_s: m.t_ring_lost,
            t_aligned_s: m.t_aligned,
            force_rms_error_n: m.force_hold.rms(),
            force_push_rms_error_n: m.force_push.rms(),
            t_cylinder_contact_s: m.t_cyl,
            f_d_n: info.f_d_n,
        });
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
            pass: criteria.iter().all(|c| c.pass),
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
            force_y_hold_rms_error_n: m.force_hold.rms(),
            force_y_hold_max_error_n: m.force_hold.max,
            force_y_push_rms_error_n: m.force_push.rms(),
            criteria,
        }
    }
}
