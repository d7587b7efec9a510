//! The `sensing` block of `summary.json` (issue 15): how far what the controller uses is
//! from the truth while in contact (a tip or the ring carrying > 1 N): RMS and worst of the
//! compensated wrench's error in C, of the estimated pose's error along C, and of the
//! stroke readings.
use crate::trace::schema::{POSE, WRENCH};
use crate::Real;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// RMS and worst (largest magnitude) of one error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ErrorStat {
    pub rms: Real,
    pub worst: Real,
}

/// The `sensing` block: per wrench axis (`fx_n` ... in C), per pose axis (`x_m` ... along
/// C), and the strokes (all acting cylinders together), over the samples in contact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensingSummary {
    pub samples: u64,
    /// Samples whose compensated reading was not finite (left out of the statistics).
    pub non_finite: u64,
    /// The true contact force along C.y and the compensated reading's, means over the same
    /// samples in contact (the tips' impact included) (N): what the regulation of the
    /// reading achieved in truth.
    pub true_force_y_mean_n: Real,
    pub reading_force_y_mean_n: Real,
    pub wrench_C: BTreeMap<String, ErrorStat>,
    pub pose_C: BTreeMap<String, ErrorStat>,
    pub stroke_m: ErrorStat,
    /// The momentum observer's estimate (issue 16) against the truth, per wrench axis in C,
    /// in every run (whichever wrench the laws close on), and its C.y mean.
    #[serde(default)]
    pub estimate_C: BTreeMap<String, ErrorStat>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub estimate_force_y_mean_n: Option<Real>,
    /// The estimate's lag behind the truth along C.y (s): the shift, up to 250 samples
    /// (0.25 s at 1 kHz), that makes the estimate's RMS error from the shifted truth least,
    /// over the stretches of contact longer than that window (a first-order lag of time
    /// constant 1/K_O shows 1/K_O on a ramp, less on a force made of steps and impacts).
    #[serde(default)]
    pub estimate_lag_s: Option<Real>,
}

/// One sample's errors (compensated − true wrench, estimate − truth pose, sensed − true
/// strokes).
#[derive(Debug, Clone, Copy)]
pub struct SenseSample<'a> {
    pub wrench_err_C: &'a [Real; 6],
    pub true_fy: Real,
    pub pose_err_C: &'a [Real; 6],
    pub stroke_err: &'a [Real],
    pub est_err_C: &'a [Real; 6],
    pub t: Real,
}

/// RMS and worst of an error, sample by sample (non-finite samples left out: a run whose
/// truth goes non-finite stops unstable).
#[derive(Debug, Clone, Copy, Default)]
pub struct Acc {
    sq: Real,
    worst: Real,
    n: u64,
}

impl Acc {
    pub fn push(&mut self, e: Real) {
        if e.is_finite() {
            self.sq += e * e;
            self.n += 1;
            if e.abs() > self.worst.abs() {
                self.worst = e;
            }
        }
    }
    /// The statistic, if any sample came.
    pub fn stat_if_any(&self) -> Option<ErrorStat> {
        (self.n > 0).then(|| self.stat())
    }
    fn stat(&self) -> ErrorStat {
        ErrorStat {
            rms: (self.sq / self.n.max(1) as Real).sqrt(),
            worst: self.worst,
        }
    }
}

/// The least-squares lag between two series: per shift `k` of up to `LAG_WINDOW - 1`
/// samples, `Σ (est(t) − truth(t − k))²` over every sample with a full window of consecutive
/// samples behind it (the truth's last samples in a ring buffer, allocated once; a gap in the
/// sample times starts the window again).
#[derive(Debug, Clone)]
pub struct LagAcc {
    truth: Vec<Real>,
    sq: Vec<Real>,
    head: usize,
    filled: usize,
    /// Samples that had a full window behind them (and so entered the sums).
    counted: u64,
    /// The sample interval, from the first two samples.
    t_prev: Option<Real>,
    dt: Option<Real>,
}

/// The lag window (samples): 0.25 s at 1 kHz.
pub const LAG_WINDOW: usize = 251;

impl Default for LagAcc {
    fn default() -> Self {
        LagAcc {
            truth: vec![0.0; LAG_WINDOW],
            sq: vec![0.0; LAG_WINDOW],
            head: 0,
            filled: 0,
            counted: 0,
            t_prev: None,
            dt: None,
        }
    }
}

impl LagAcc {
    pub fn push(&mut self, t: Real, truth: Real, est: Real) {
        if !(truth.is_finite() && est.is_finite()) {
            return;
        }
        if let Some(tp) = self.t_prev.replace(t) {
            let dt = *self.dt.get_or_insert(t - tp);
            if t - tp > 1.5 * dt {
                // a gap (out of contact): the window starts again, so that a shift of k
                // samples is always k·dt
                self.filled = 0;
            }
        }
        let n = self.truth.len();
        self.head = (self.head + 1) % n;
        self.truth[self.head] = truth;
        self.filled = (self.filled + 1).min(n);
        if self.filled < n {
            return;
        }
        self.counted += 1;
        // shift k pairs with truth[(head + n - k) % n]: head down to 0, then n - 1 down to
        // head + 1 (two runs without the modulo, which was 1.8% of a run)
        let h = self.head;
        let (sq_now, sq_old) = self.sq.split_at_mut(h + 1);
        let (tr_now, tr_old) = self.truth.split_at(h + 1);
        for (sq, tr) in sq_now.iter_mut().zip(tr_now.iter().rev()) {
            let e = est - tr;
            *sq += e * e;
        }
        for (sq, tr) in sq_old.iter_mut().zip(tr_old.iter().rev()) {
            let e = est - tr;
            *sq += e * e;
        }
    }

    /// The best shift in seconds, once a full window was seen.
    pub fn lag_s(&self) -> Option<Real> {
        let dt = self.dt?;
        (self.counted > 0).then(|| {
            let k = (0..self.sq.len())
                .min_by(|&a, &b| self.sq[a].total_cmp(&self.sq[b]))
                .unwrap_or(0);
            // to the nanosecond: dt comes from a difference of sample times
            (k as Real * dt * 1e9).round() / 1e9
        })
    }
}

/// The accumulator (no allocation per sample).
#[derive(Debug, Clone, Default)]
pub struct SensingStats {
    samples: u64,
    non_finite: u64,
    true_fy_sum: Real,
    reading_fy_sum: Real,
    wrench: [Acc; 6],
    pose: [Acc; 6],
    stroke: Acc,
    est: [Acc; 6],
    /// The finite estimates' C.y sum and count (none with more than six free joints).
    est_fy_sum: Real,
    est_fy_n: u64,
    est_lag: LagAcc,
}

impl SensingStats {
    pub fn push(&mut self, s: &SenseSample) {
        self.samples += 1;
        self.true_fy_sum += s.true_fy;
        self.reading_fy_sum += s.true_fy + s.wrench_err_C[1];
        if s.wrench_err_C.iter().any(|e| !e.is_finite()) {
            self.non_finite += 1;
        }
        for k in 0..6 {
            self.wrench[k].push(s.wrench_err_C[k]);
            self.pose[k].push(s.pose_err_C[k]);
        }
        for e in s.stroke_err {
            self.stroke.push(*e);
        }
        for k in 0..6 {
            self.est[k].push(s.est_err_C[k]);
        }
        let est_fy = s.true_fy + s.est_err_C[1];
        if est_fy.is_finite() {
            self.est_fy_sum += est_fy;
            self.est_fy_n += 1;
        }
        self.est_lag
            .push(s.t, s.true_fy, s.true_fy + s.est_err_C[1]);
    }

    /// The block, if any sample was in contact.
    pub fn summary(&self) -> Option<SensingSummary> {
        (self.samples > 0).then(|| SensingSummary {
            samples: self.samples,
            non_finite: self.non_finite,
            true_force_y_mean_n: self.true_fy_sum / self.samples as Real,
            reading_force_y_mean_n: self.reading_fy_sum / self.samples as Real,
            wrench_C: WRENCH
                .iter()
                .zip(&self.wrench)
                .map(|(k, a)| (k.to_string(), a.stat()))
                .collect(),
            pose_C: POSE
                .iter()
                .zip(&self.pose)
                .map(|(k, a)| (k.to_string(), a.stat()))
                .collect(),
            stroke_m: self.stroke.stat(),
            // axes without a finite estimate (none with more than six free joints) left out
            estimate_C: WRENCH
                .iter()
                .zip(&self.est)
                .filter_map(|(k, a)| Some((k.to_string(), a.stat_if_any()?)))
                .collect(),
            estimate_force_y_mean_n: (self.est_fy_n > 0)
                .then(|| self.est_fy_sum / self.est_fy_n as Real),
            estimate_lag_s: self.est_lag.lag_s(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A series delayed by exactly 30 samples (a 2 Hz sine plus a step, sampled at 1 kHz) is
    /// found 0.030 s behind; the same series undelayed, 0 s behind.
    #[test]
    fn the_lag_is_the_shift_that_aligns_the_series() {
        let f = |i: i64| {
            (i as Real * 1e-3 * 4.0 * std::f64::consts::PI).sin() + (i > 600) as i64 as Real
        };
        for delay in [0, 30] {
            let mut acc = LagAcc::default();
            for i in 0..2000 {
                acc.push(i as Real * 1e-3, f(i), f(i - delay));
            }
            let lag = acc.lag_s().unwrap();
            assert!((lag - delay as Real * 1e-3).abs() < 1e-12, "{delay}: {lag}");
        }
        // a gap restarts the window: two stretches of 200 samples each never fill it, and
        // a full stretch after them still finds the shift
        let mut acc = LagAcc::default();
        for i in (0..200).chain(500..700) {
            acc.push(i as Real * 1e-3, f(i), f(i - 30));
        }
        assert_eq!(acc.lag_s(), None);
        for i in 1000..1400 {
            acc.push(i as Real * 1e-3, f(i), f(i - 30));
        }
        assert!((acc.lag_s().unwrap() - 0.030).abs() < 1e-12);
        // fewer samples than the window: no lag
        let mut acc = LagAcc::default();
        for i in 0..100 {
            acc.push(i as Real * 1e-3, 1.0, 1.0);
        }
        assert_eq!(acc.lag_s(), None);
    }
}
