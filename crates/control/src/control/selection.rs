//! The selection of paper §3.3: which share of each C axis the force/impedance laws get.
use crate::Real;

/// Eq. (16)-(18): the smooth switch `S(f)` for force `f` (N) with upper and lower thresholds
/// `f_ref1`, `f_ref2` and steepness `alpha` (1/N).
pub fn selection(f: Real, f_ref1: Real, f_ref2: Real, alpha: Real) -> Real {
    // eq. (16)
    let phi = if f >= 0.0 { f - f_ref1 } else { f_ref2 - f };
    if phi < 0.0 {
        0.0
    } else {
        // eq. (17)-(18): 1 - sech(αΦ)
        1.0 - 2.0 / ((alpha * phi).exp() + (-alpha * phi).exp())
    }
}

/// The trigger force of eq. (16): the C.y force, first-order low-passed (not in the paper:
/// keeps S from following single-sample transients such as the ring impact).
#[derive(Debug, Clone)]
pub struct Trigger {
    value: Option<Real>,
    /// `1 - exp(-2π f T)`, or `None` for the raw force.
    gain: Option<Real>,
}

impl Trigger {
    pub fn new(filter_hz: Real, rate_hz: Real) -> Trigger {
        Trigger {
            value: None,
            gain: (filter_hz > 0.0)
                .then(|| 1.0 - (-std::f64::consts::TAU * filter_hz / rate_hz).exp()),
        }
    }

    /// The filtered trigger after the reading `f`.
    pub fn update(&mut self, f: Real) -> Real {
        let v = match (self.value, self.gain) {
            (Some(prev), Some(g)) => prev + (f - prev) * g,
            _ => f,
        };
        self.value = Some(v);
        v
    }

    /// Restart from zero force (a completed release: a new contact engages smoothly).
    pub fn reset(&mut self) {
        self.value = Some(0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// S is exactly 0 inside the dead band [f_ref2, f_ref1] (and at its edges), rises as
    /// 1 - sech(α Φ) beyond either threshold, and is symmetric in Φ: the paper's thresholds
    /// ±20 N and α = 0.02/N give S(520 N) = 1 - sech(10) = 1 - 9.08e-5.
    #[test]
    fn selection_is_zero_in_the_dead_band_and_sech_beyond() {
        let (r1, r2, a) = (20.0, -20.0, 0.02);
        for f in [0.0, 19.999, 20.0, -20.0, -5.0] {
            assert_eq!(selection(f, r1, r2, a), 0.0, "f = {f}");
        }
        let s = selection(520.0, r1, r2, a);
        assert!((s - (1.0 - 1.0 / 10f64.cosh())).abs() < 1e-15);
        assert!((selection(20.0 + 1e-9, r1, r2, a)) < 1e-20);
        assert_eq!(selection(70.0, r1, r2, a), selection(-70.0, r1, r2, a));
        assert!(selection(70.0, r1, r2, a) < selection(71.0, r1, r2, a));
    }

    /// The trigger filter: first sample passes through, then the exact first-order step;
    /// after a reset it starts from 0.
    #[test]
    fn trigger_is_a_first_order_lowpass() {
        let mut t = Trigger::new(1.0, 1000.0);
        let g = 1.0 - (-std::f64::consts::TAU / 1000.0).exp();
        assert_eq!(t.update(100.0), 100.0);
        assert_eq!(t.update(0.0), 100.0 - 100.0 * g);
        t.reset();
        assert_eq!(t.update(10.0), 10.0 * g);
        let mut raw = Trigger::new(0.0, 1000.0);
        raw.update(5.0);
        assert_eq!(raw.update(7.0), 7.0);
    }
}
