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
    #[serde(default)]
    pub estimate_force_y_mean_n: Real,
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
    est_fy_sum: Real,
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
        self.est_fy_sum += s.true_fy + s.est_err_C[1];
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
            estimate_C: WRENCH
                .iter()
                .zip(&self.est)
                .map(|(k, a)| (k.to_string(), a.stat()))
                .collect(),
            estimate_force_y_mean_n: self.est_fy_sum / self.samples as Real,
        })
    }
}
