//! The thrust cylinders' stroke sensors: one scalar per acting cylinder, the piston's travel
//! along the cylinder axis from stroke 0, with quantization, noise and offset.
use super::gauss;
use crate::scenario;
use crate::Real;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

pub struct StrokeSensors {
    cfg: scenario::Stroke,
    rng: ChaCha8Rng,
}

impl StrokeSensors {
    pub fn new(cfg: &scenario::Stroke, seed: u64) -> Self {
        StrokeSensors {
            cfg: cfg.clone(),
            // a stream of its own: turning stroke noise on leaves the other sensors' draws
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x5354_524f_4b45),
        }
    }

    /// Reads the true strokes `truth` (m) into `out`.
    pub fn sample(&mut self, truth: &[Real], out: &mut [Real]) {
        let c = &self.cfg;
        for (o, &s) in out.iter_mut().zip(truth) {
            let mut v = s + c.bias_m;
            if c.quantization_m > 0.0 {
                v = (v / c.quantization_m).round() * c.quantization_m;
            }
            if c.noise_m > 0.0 {
                v += c.noise_m * gauss(&mut self.rng);
            }
            *o = v;
        }
    }
}
