//! What the controller may see (DESIGN.md §6): the 6-axis F/T sensor in S, the joint
//! encoders, and the thrust cylinders' stroke sensors (the tip positions, from which the
//! controller aligns its constraint frame with the acting tips). Noise, bias, low-pass,
//! quantization and dropout are scenario options, all seeded.
use crate::scenario;
use crate::Real;
use nalgebra::{Rotation3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

type V3 = Vector3<Real>;

/// A standard normal draw (Box-Muller, our own so the stream is stable).
fn gauss(rng: &mut ChaCha8Rng) -> Real {
    let u1: Real = rng.random_range(Real::EPSILON..1.0);
    let u2: Real = rng.random_range(0.0..1.0);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// One F/T reading: the contact wrench on the segment, in S, about S's origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FtReading {
    pub force_S: V3,
    pub torque_S: V3,
    /// False for a lost sample (its values are NaN).
    pub valid: bool,
}

/// The F/T sensor: ideal gravity and inertia compensation (the reading is the contact
/// wrench), then bias, white noise, first-order low-pass and dropout.
pub struct FtSensor {
    cfg: scenario::Sensor,
    rng: ChaCha8Rng,
    filt: Option<(V3, V3)>,
}

impl FtSensor {
    pub fn new(cfg: &scenario::Sensor, seed: u64) -> Self {
        FtSensor {
            cfg: cfg.clone(),
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x5345_4e53_4f52),
            filt: None,
        }
    }

    /// Samples the wrench `(f_W, τ_W about p_S)` with the sensor at pose `R_WS`, `dt` after
    /// the previous sample.
    pub fn sample(&mut self, f_W: &V3, tau_W: &V3, R_WS: &Rotation3<Real>, dt: Real) -> FtReading {
        let c = &self.cfg;
        let mut f = R_WS.inverse() * f_W + V3::from(c.bias_force_n);
        let mut t = R_WS.inverse() * tau_W + V3::from(c.bias_torque_nm);
        if c.noise_force_n > 0.0 || c.noise_torque_nm > 0.0 {
            for k in 0..3 {
                f[k] += c.noise_force_n * gauss(&mut self.rng);
                t[k] += c.noise_torque_nm * gauss(&mut self.rng);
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
        if lost {
            let nan = V3::repeat(Real::NAN);
            return FtReading {
                force_S: nan,
                torque_S: nan,
                valid: false,
            };
        }
        FtReading {
            force_S: f,
            torque_S: t,
            valid: true,
        }
    }
}

/// Joint encoders: quantization and white noise on q and q̇.
pub struct Encoders {
    cfg: scenario::Encoder,
    rng: ChaCha8Rng,
}

impl Encoders {
    pub fn new(cfg: &scenario::Encoder, seed: u64) -> Self {
        Encoders {
            cfg: cfg.clone(),
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x454e_434f_4445),
        }
    }

    /// Reads `q`, `qd` (true) into `q_out`, `qd_out`; joint 0 (fixed `q0`, known) is exact.
    pub fn sample(&mut self, q: &[Real], qd: &[Real], q_out: &mut [Real], qd_out: &mut [Real]) {
        let c = &self.cfg;
        for k in 0..q.len() {
            let mut a = q[k];
            let mut b = qd[k];
            if k > 0 {
                if c.quantization > 0.0 {
                    a = (a / c.quantization).round() * c.quantization;
                }
                if c.noise_q > 0.0 {
                    a += c.noise_q * gauss(&mut self.rng);
                }
                if c.noise_qd > 0.0 {
                    b += c.noise_qd * gauss(&mut self.rng);
                }
            }
            q_out[k] = a;
            qd_out[k] = b;
        }
    }
}

/// Everything the controller receives at one sample.
#[derive(Debug, Clone)]
pub struct Measurements {
    pub t: Real,
    pub q: Vec<Real>,
    pub qd: Vec<Real>,
    pub ft: FtReading,
    /// Tip (ball-centre) positions of the acting cylinders, W, from their stroke sensors.
    pub tips_W: Vec<V3>,
}
