//! Model mismatch (paper §3.7): a seeded, perturbed copy of the description in which every
//! link's mass and rotational inertia scale by independent factors within `±mass` /
//! `±inertia` and every length and position (joint-origin and COM-offset coordinates) by
//! independent factors within `±length`.
//!
//! Scaling the whole tensor by one positive factor keeps it physical (positive definite,
//! triangle inequality). Draws come from ChaCha8 seeded with the seed, in a fixed order
//! (links in URDF order: mass, inertia, com x/y/z; then joints: origin x/y/z), so the same
//! seed gives the same copy on every machine.
use super::{ModelError, RobotDescription, RobotModel};
use crate::Real;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// How a factor `1 + e` is drawn, with `|e| <= bound`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Distribution {
    /// `e` uniform in `[-bound, bound]` (the paper's "randomly chosen").
    #[default]
    Uniform,
    /// `e` normal with `sigma = bound / 2`, redrawn until `|e| <= bound`.
    TruncatedNormal,
}

/// Bounds (relative) and distribution of the mismatch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PerturbSpec {
    /// Relative bound on each link's mass (paper: 0.10).
    pub mass: Real,
    /// Relative bound on each link's rotational inertia (paper: 0.10).
    pub inertia: Real,
    /// Relative bound on each length/position coordinate (paper: 0.01).
    pub length: Real,
    pub distribution: Distribution,
}

impl Default for PerturbSpec {
    fn default() -> Self {
        PerturbSpec {
            mass: 0.10,
            inertia: 0.10,
            length: 0.01,
            distribution: Distribution::Uniform,
        }
    }
}

/// The factors that were drawn (for reports and tests).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PerturbFactors {
    /// Per link: mass, inertia, com x, y, z.
    pub links: Vec<[Real; 5]>,
    /// Per joint (description order): origin x, y, z.
    pub joints: Vec<[Real; 3]>,
}

/// A factor `1 + bound · u`, `u` in [-1, 1] from the distribution. The unit draw is taken
/// whatever the bound (also 0), so changing one bound leaves every other factor as it was:
/// experiments that switch one error source off are controlled.
fn draw(rng: &mut ChaCha8Rng, bound: Real, dist: Distribution) -> Real {
    let u = match dist {
        Distribution::Uniform => rng.random_range(-1.0..=1.0),
        Distribution::TruncatedNormal => loop {
            // Box-Muller, so the stream is ours and stable across rand versions
            let u1: Real = rng.random_range(Real::EPSILON..1.0);
            let u2: Real = rng.random_range(0.0..1.0);
            let z = (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
            let u = z / 2.0;
            if u.abs() <= 1.0 {
                break u;
            }
        },
    };
    1.0 + bound.max(0.0) * u
}

/// A perturbed copy of `desc` and the factors used.
pub fn perturb_description(
    desc: &RobotDescription,
    spec: &PerturbSpec,
    seed: u64,
) -> (RobotDescription, PerturbFactors) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = desc.clone();
    let mut factors = PerturbFactors::default();
    for l in &mut out.links {
        let km = draw(&mut rng, spec.mass, spec.distribution);
        let ki = draw(&mut rng, spec.inertia, spec.distribution);
        let kc = [(); 3].map(|_| draw(&mut rng, spec.length, spec.distribution));
        l.mass *= km;
        l.inertia *= ki;
        for a in 0..3 {
            l.com[a] *= kc[a];
        }
        factors.links.push([km, ki, kc[0], kc[1], kc[2]]);
    }
    for j in &mut out.joints {
        let k = [(); 3].map(|_| draw(&mut rng, spec.length, spec.distribution));
        for a in 0..3 {
            j.origin.translation.vector[a] *= k[a];
        }
        factors.joints.push(k);
    }
    (out, factors)
}

impl RobotModel {
    /// The controller's mismatched copy of this model (paper §3.7).
    pub fn perturbed(
        &self,
        spec: &PerturbSpec,
        seed: u64,
    ) -> Result<(RobotModel, PerturbFactors), ModelError> {
        let (d, f) = perturb_description(&self.description, spec, seed);
        let mut m = RobotModel::compile(d)?;
        m.gravity = self.gravity;
        Ok((m, f))
    }
}
