//! Run metrics (docs/DESIGN.md §8), accumulated sample by sample (nothing buffered), the pass
//! criteria, and the summary written to `summary.json`.

pub mod criteria;
pub mod metrics;
pub mod sensing;
mod summary;

pub use summary::{FinalState, RunInfo, Summary};

use crate::Real;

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
    pub force_hold: sensing::Acc,
    pub force_push: sensing::Acc,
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

    /// Force tracking: one sample of the true C.y force the erector transmits, counted in
    /// the push (from 1 s after the tips touch until ring contact, the window of
    /// `force_y_mean_n`) and in the hold ([`criteria::hold_start`] to the end), in contact or
    /// not (a segment bouncing off the tips is a force not tracked).
    pub fn push_force_tracking(&mut self, t: Real, true_fy: Real, f_d: Real) {
        let e = true_fy - f_d;
        let (pushing, holding) = self.windows(t);
        if pushing {
            self.force_push.push(e);
        }
        if holding {
            self.force_hold.push(e);
        }
    }

    /// Whether `t` (a sample already pushed) is in the push or the hold window (the hold:
    /// from [`criteria::HOLD_SETTLE_S`] after flush, once the ring impact's force transient
    /// has settled).
    fn windows(&self, t: Real) -> (bool, bool) {
        let pushing = self.t_cyl.is_some_and(|tc| t >= tc + 1.0) && self.t_ring.is_none();
        let holding = self
            .t_aligned
            .is_some_and(|ta| t >= criteria::hold_start(ta));
        (pushing, holding)
    }

    /// Whether the force-tracking criteria judge the sample at `t`.
    pub fn force_window(&self, t: Real) -> bool {
        let (p, h) = self.windows(t);
        p || h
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
