//! What the benchmarks time the kernels on (shared by `erector bench` and `benches/`): the
//! joint states a placement visits, the controller's measurements, and the timing loop.
use super::Built;
use crate::sensor::{FtReading, Measurements};
use serde::Serialize;
use std::time::Instant;

/// Median and 10th/90th percentile of per-call times (µs).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Stat {
    pub median_us: f64,
    pub p10_us: f64,
    pub p90_us: f64,
}

/// Times `f` in `batches` batches of `per` calls after a warm-up; per-call µs.
pub fn time_it(batches: usize, per: usize, mut f: impl FnMut()) -> Stat {
    for _ in 0..per {
        f();
    }
    let mut v: Vec<f64> = (0..batches)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..per {
                f();
            }
            t.elapsed().as_secs_f64() * 1e6 / per as f64
        })
        .collect();
    v.sort_by(|a, b| a.total_cmp(b));
    let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
    Stat {
        median_us: q(0.5),
        p10_us: q(0.1),
        p90_us: q(0.9),
    }
}

/// The joint state the kernels are timed at (a pose near the paper's start, moving).
pub const BENCH_Q: [f64; 7] = [0.0, 0.05, -0.05, 0.1, 0.01, -0.01, 0.02];
pub const BENCH_QD: [f64; 7] = [0.0, 0.01, -0.01, 0.05, 0.001, 0.002, 0.01];

/// The states the kernels cycle through: [`BENCH_Q`] with joints 1-6 moved by `k · 1e-4`
/// (rad or m) for `k = 0..16` and q0 fixed, as in a placement. No two consecutive calls see
/// the same q, as in a run: the model reuses a joint's transform only while its value is
/// unchanged (q0), and a bench on one repeated state would time that cache instead.
pub fn bench_states() -> Vec<[f64; 7]> {
    (0..16)
        .map(|k| {
            let mut q = BENCH_Q;
            for v in &mut q[1..] {
                *v += k as f64 * 1e-4;
            }
            q
        })
        .collect()
}

/// What the controller is timed on: the joint state, the built world's acting tips, and an
/// F/T reading of the alignment phase (500 N along the thrust, 800 N m).
pub fn bench_measurements(b: &Built, q: &[f64], qd: &[f64]) -> Measurements {
    let truth = b.plant.truth();
    Measurements {
        t: 0.0,
        q: q.to_vec(),
        qd: qd.to_vec(),
        ft: FtReading {
            force_S: nalgebra::Vector3::new(0.0, 500.0, 0.0),
            torque_S: nalgebra::Vector3::new(800.0, 0.0, 0.0),
            valid: true,
            saturated: false,
            seq: 1,
        },
        strokes: (0..truth.n_tips()).map(|a| truth.stroke(a)).collect(),
        efforts: vec![0.0; q.len()],
        step_radial_m: f64::NAN,
        step_roll_rad: f64::NAN,
    }
}
