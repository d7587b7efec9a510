//! The joints' effort measurement (issue 16): what a hydraulic erector's chamber pressures
//! times its piston areas give, as a joint effort with the transducers' offset, resolution
//! and noise; and the per-joint draws of the friction the controller does not know exactly.
use super::gauss;
use crate::scenario::Actuators;
use crate::Real;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The actuators of one run: the plant's true Coulomb level and viscous scale per joint, the
/// controller's belief of the Coulomb level, and the effort sensors.
pub struct EffortSensors {
    cfg: Actuators,
    /// Each joint's URDF effort limit (full scale), offset and the noise stream.
    limit: Vec<Real>,
    offset: Vec<Real>,
    rng: ChaCha8Rng,
    pub coulomb_true: Vec<Real>,
    pub coulomb_model: Vec<Real>,
    pub viscous_scale: Vec<Real>,
}

impl EffortSensors {
    /// From the scenario's `[actuators]`, the joints' effort limits (0 for a locked or
    /// unlimited joint: nothing drawn) and the run's seed.
    pub fn new(cfg: &Actuators, limits: &[Real], seed: u64) -> EffortSensors {
        // streams of their own: the other sensors' draws do not move with these keys
        let mut draw = ChaCha8Rng::seed_from_u64(seed ^ 0x4143_5455_4154_4f52);
        // every draw taken whatever the fractions, so that turning one key on leaves the
        // other keys' draws as they were
        let mut pm = |a: Real| a * draw.random_range(-1.0..=1.0);
        let mut offset = Vec::new();
        let (mut ct, mut cm, mut vs) = (Vec::new(), Vec::new(), Vec::new());
        for &l in limits {
            let l = if l.is_finite() { l } else { 0.0 };
            offset.push(pm(cfg.effort_offset) * l);
            ct.push(cfg.coulomb * l);
            cm.push(cfg.coulomb * l * (1.0 + pm(cfg.coulomb_model_error)));
            vs.push(1.0 + pm(cfg.viscous_error));
        }
        EffortSensors {
            cfg: cfg.clone(),
            limit: limits
                .iter()
                .map(|l| if l.is_finite() { *l } else { 0.0 })
                .collect(),
            offset,
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x4546_464f_5254),
            coulomb_true: ct,
            coulomb_model: cm,
            viscous_scale: vs,
        }
    }

    /// Measures the delivered efforts `tau` (the actuators' forces before the joint's
    /// friction) into `out`.
    pub fn sample(&mut self, tau: &[Real], out: &mut [Real]) {
        let c = &self.cfg;
        for k in 0..out.len() {
            let l = self.limit[k];
            let mut v = tau[k] + self.offset[k];
            if c.effort_resolution > 0.0 && l > 0.0 {
                let q = c.effort_resolution * l;
                v = (v / q).round() * q;
            }
            if c.effort_noise > 0.0 {
                v += c.effort_noise * l * gauss(&mut self.rng);
            }
            out[k] = v;
        }
    }
}
