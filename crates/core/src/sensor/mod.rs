//! What the controller may see (docs/DESIGN.md §6): the 6-axis F/T sensor in S ([`ft`]), the
//! joint encoders ([`encoder`]), and each thrust cylinder's stroke sensor ([`stroke`]), from
//! which the controller computes the tip positions with the cylinder geometry it was given.
//! Noise, bias, low-pass, quantization and dropout are scenario options, all seeded.
pub mod effort;
pub mod encoder;
pub mod ft;
pub mod stroke;

pub use encoder::Encoders;
pub use ft::{FtReading, FtSensor};
pub use stroke::StrokeSensors;

use crate::Real;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// A standard normal draw (Box-Muller, our own so the stream is stable).
pub(crate) fn gauss(rng: &mut ChaCha8Rng) -> Real {
    let u1: Real = rng.random_range(Real::EPSILON..1.0);
    let u2: Real = rng.random_range(0.0..1.0);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Everything the controller receives at one sample.
#[derive(Debug, Clone)]
pub struct Measurements {
    pub t: Real,
    pub q: Vec<Real>,
    pub qd: Vec<Real>,
    pub ft: FtReading,
    /// Stroke of each acting cylinder (m), in the order of the plant's acting tips.
    pub strokes: Vec<Real>,
    /// The efforts the joints' actuators deliver, as their pressure sensors measure them (N m
    /// or N, model order; 0 for locked joints).
    pub efforts: Vec<Real>,
    /// The alignment sensor's radial step of the segment against the ring behind (m,
    /// outwards positive; NaN without one, see `controller.alignment_hz`).
    pub step_radial_m: Real,
    /// Its roll about the tunnel axis from the two ends' steps (rad; NaN without one).
    pub step_roll_rad: Real,
}

impl Measurements {
    /// Zeroed measurements for `nq` joints and `n_tips` acting cylinders.
    pub fn new(nq: usize, n_tips: usize) -> Measurements {
        Measurements {
            t: 0.0,
            q: vec![0.0; nq],
            qd: vec![0.0; nq],
            ft: FtReading::zero(),
            strokes: vec![0.0; n_tips],
            efforts: vec![0.0; nq],
            step_radial_m: Real::NAN,
            step_roll_rad: Real::NAN,
        }
    }
}
