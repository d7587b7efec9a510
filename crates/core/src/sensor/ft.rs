//! The 6-axis F/T sensor in S.
use super::gauss;
use crate::scenario::{self, Window};
use crate::Real;
use nalgebra::{Rotation3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

type V3 = Vector3<Real>;

/// One F/T reading: the contact wrench on the segment, in S, about S's origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FtReading {
    pub force_S: V3,
    pub torque_S: V3,
    /// False for a lost sample (its values are NaN).
    pub valid: bool,
    /// Some axis was clipped at the measuring range.
    pub saturated: bool,
    /// The interface's sample counter (as EtherCAT F/T interfaces report one): it advances
    /// with every fresh conversion; a hung interface repeats its last reading, counter
    /// included, which is how the controller tells a frozen reading from a steady one.
    pub seq: u64,
}

impl FtReading {
    /// A valid reading of zero (before the first sample).
    pub fn zero() -> FtReading {
        FtReading {
            force_S: V3::zeros(),
            torque_S: V3::zeros(),
            valid: true,
            saturated: false,
            seq: 0,
        }
    }
}

/// The F/T sensor: the wrench it is given (the flange's, or the contact wrench for the ideal
/// sensor), then bias, drift (and an injected bias step), white noise, the measuring range
/// (clipping, flagged), first-order low-pass, random dropout and an injected dropout window.
pub struct FtSensor {
    cfg: scenario::Sensor,
    dropout: scenario::FtDropout,
    dropout_window: Window,
    bias_step: scenario::FtBiasStep,
    bias_window: Window,
    rng: ChaCha8Rng,
    filt: Option<(V3, V3)>,
    last: Option<FtReading>,
    seq: u64,
}

impl FtSensor {
    pub fn new(cfg: &scenario::Sensor, faults: &scenario::Faults, seed: u64) -> Self {
        FtSensor {
            cfg: cfg.clone(),
            dropout: faults.ft_dropout.clone(),
            dropout_window: faults.ft_dropout.window(),
            bias_step: faults.ft_bias_step.clone(),
            bias_window: faults.ft_bias_step.window(),
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x5345_4e53_4f52),
            filt: None,
            last: None,
            seq: 0,
        }
    }

    /// Whether the injected dropout window covers time `t`.
    pub fn dropout_active(&self, t: Real) -> bool {
        self.dropout_window.active(t)
    }

    /// Whether the injected bias step is in effect at time `t`.
    pub fn bias_step_active(&self, t: Real) -> bool {
        self.bias_window.active(t)
    }

    /// Samples the wrench `(f_W, τ_W about p_S)` at time `t` with the sensor at pose
    /// `R_WS`, `dt` after the previous sample.
    pub fn sample(
        &mut self,
        t_s: Real,
        f_W: &V3,
        tau_W: &V3,
        R_WS: &Rotation3<Real>,
        dt: Real,
    ) -> FtReading {
        self.sample_S(t_s, &(R_WS.inverse() * f_W), &(R_WS.inverse() * tau_W), dt)
    }

    /// Samples the wrench `(f_S, τ_S)` the sensor's element takes, in S about S's origin
    /// (the mean over the controller period, see `sim::stages`).
    pub fn sample_S(&mut self, t_s: Real, f_S: &V3, tau_S: &V3, dt: Real) -> FtReading {
        let c = &self.cfg;
        // a warm-up drift: first order towards its final offset
        let k = 1.0 - (-t_s / c.drift_time_s).exp();
        let mut f = f_S + V3::from(c.bias_force_n) + V3::from(c.drift_force_n) * k;
        let mut t = tau_S + V3::from(c.bias_torque_nm) + V3::from(c.drift_torque_nm) * k;
        if self.bias_step_active(t_s) {
            f += V3::from(self.bias_step.force_n);
            t += V3::from(self.bias_step.torque_nm);
        }
        if c.noise_force_n > 0.0 || c.noise_torque_nm > 0.0 {
            for k in 0..3 {
                f[k] += c.noise_force_n * gauss(&mut self.rng);
                t[k] += c.noise_torque_nm * gauss(&mut self.rng);
            }
        }
        let mut saturated = false;
        for (v, r) in [(&mut f, c.range_force_n), (&mut t, c.range_torque_nm)] {
            if r > 0.0 {
                for x in v.iter_mut() {
                    if x.abs() > r {
                        saturated = true;
                        *x = x.clamp(-r, r);
                    }
                }
            }
        }
        if c.lowpass_hz > 0.0 {
            let a = 1.0 - (-std::f64::consts::TAU * c.lowpass_hz * dt).exp();
            let (pf, pt) = self.filt.get_or_insert((f, t));
            *pf += (f - *pf) * a;
            *pt += (t - *pt) * a;
            f = *pf;
            t = *pt;
        }
        let lost =
            c.dropout_probability > 0.0 && self.rng.random_range(0.0..1.0) < c.dropout_probability;
        if self.dropout_active(t_s) {
            if let (scenario::DropoutKind::Frozen, Some(last)) = (self.dropout.kind, self.last) {
                return last;
            }
        }
        self.seq += 1;
        if lost || self.dropout_active(t_s) {
            let nan = V3::repeat(Real::NAN);
            return FtReading {
                force_S: nan,
                torque_S: nan,
                valid: false,
                saturated: false,
                seq: self.seq,
            };
        }
        let r = FtReading {
            force_S: f,
            torque_S: t,
            valid: true,
            saturated,
            seq: self.seq,
        };
        self.last = Some(r);
        r
    }
}
