//! The joint encoders.
use super::gauss;
use crate::scenario::{self, Window};
use crate::Real;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Joint encoders: quantization and white noise on q and q̇.
pub struct Encoders {
    cfg: scenario::Encoder,
    glitch: scenario::EncoderGlitch,
    glitch_window: Window,
    /// Joints read exactly: the locked ones, whose value the controller knows (q0).
    exact: Vec<bool>,
    rng: ChaCha8Rng,
}

impl Encoders {
    pub fn new(
        cfg: &scenario::Encoder,
        faults: &scenario::Faults,
        seed: u64,
        locked: &[usize],
    ) -> Self {
        let n = locked.iter().max().map_or(0, |m| m + 1);
        Encoders {
            cfg: cfg.clone(),
            glitch: faults.encoder_glitch.clone(),
            glitch_window: faults.encoder_glitch.window(),
            exact: (0..n).map(|k| locked.contains(&k)).collect(),
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x454e_434f_4445),
        }
    }

    /// Whether the injected encoder glitch is on at time `t`.
    pub fn glitch_active(&self, t: Real) -> bool {
        self.glitch_window.active(t)
    }

    /// Reads `q`, `qd` (true) at time `t` into `q_out`, `qd_out`; locked joints (their value
    /// known, like q0) are exact.
    pub fn sample(
        &mut self,
        t: Real,
        q: &[Real],
        qd: &[Real],
        q_out: &mut [Real],
        qd_out: &mut [Real],
    ) {
        let c = &self.cfg;
        let glitch = self.glitch_active(t);
        for k in 0..q.len() {
            let mut a = q[k];
            let mut b = qd[k];
            if !self.exact.get(k).copied().unwrap_or(false) {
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
            if glitch && k == self.glitch.joint {
                a += self.glitch.offset;
            }
            q_out[k] = a;
            qd_out[k] = b;
        }
    }
}
