//! A task-space disturbance observer (not in the paper): the model predicts the segment's
//! acceleration to be the commanded one, so `(ẋ_k - ẋ_{k-1}) / T - a_cmd,k-1` is the residual
//! of eq. (9) on the mismatched model; low-passed, it is subtracted from the next command.
use crate::Real;
use nalgebra::Vector6;

#[derive(Debug, Clone)]
pub struct DisturbanceObserver {
    /// The estimate (W, `[linear; angular]`).
    pub estimate: Vector6<Real>,
    prev_twist: Option<Vector6<Real>>,
    prev_a_cmd: Vector6<Real>,
    /// `1 - exp(-2π f T)`.
    gain: Real,
}

impl DisturbanceObserver {
    pub fn new(hz: Real, rate_hz: Real) -> Self {
        DisturbanceObserver {
            estimate: Vector6::zeros(),
            prev_twist: None,
            prev_a_cmd: Vector6::zeros(),
            gain: 1.0 - (-std::f64::consts::TAU * hz / rate_hz).exp(),
        }
    }

    /// Updates the estimate from the segment's twist and subtracts it from the command
    /// `a_W` (in place), `dt` after the previous update.
    pub fn apply(&mut self, twist: &Vector6<Real>, a_W: &mut Vector6<Real>, dt: Real) {
        if let Some(prev) = self.prev_twist {
            let r = (twist - prev) / dt - self.prev_a_cmd;
            self.estimate += (r - self.estimate) * self.gain;
        }
        self.prev_twist = Some(*twist);
        *a_W -= self.estimate;
        self.prev_a_cmd = *a_W;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A constant unmodelled acceleration d (the segment accelerates by a_cmd + d) is
    /// learnt: the estimate converges to d and the corrected command cancels it.
    #[test]
    fn observer_learns_a_constant_disturbance() {
        let dt = 1e-3;
        let mut o = DisturbanceObserver::new(5.0, 1000.0);
        let d = Vector6::new(0.1, -0.2, 0.0, 0.0, 0.03, 0.0);
        let mut twist = Vector6::zeros();
        for _ in 0..5000 {
            let mut a = Vector6::zeros();
            o.apply(&twist, &mut a, dt);
            twist += (a + d) * dt;
        }
        assert!((o.estimate - d).norm() < 1e-9, "{}", o.estimate);
    }
}
