//! Feedback linearization (paper §3.1): the resolved acceleration of eq. (13) and the joint
//! efforts of eq. (9) on the controller's own model.
use crate::dynamics::linalg::solve6;
use crate::Real;
use nalgebra::{Matrix6, Vector6};

use super::{Sensed, Terms};

/// Eq. (13): `u = J⁻¹(a - J̇q̇)` (`rhs = a - J̇q̇`), or the damped least-squares inverse
/// `Jᵀ(JJᵀ + λ²I)⁻¹` near singularities. A singular system gives `u = 0`.
pub fn resolved_acceleration(
    J: &Matrix6<Real>,
    rhs: &Vector6<Real>,
    damped: bool,
    lambda: Real,
) -> Vector6<Real> {
    if damped {
        let l2 = lambda * lambda;
        let jjt = J * J.transpose() + Matrix6::identity() * l2;
        J.transpose() * solve6(&jjt, rhs).unwrap_or_else(Vector6::zeros)
    } else {
        solve6(J, rhs).unwrap_or_else(Vector6::zeros)
    }
}

/// Eq. (9) on the free joints: `τ = D̂ u + (Ĉq̇ + φ̂) + F̂_v q̇ - Jᵀ F`, with `bias = Ĉq̇ + φ̂`
/// (RNEA at q̈ = 0), `fric = F̂_v q̇`, and `F` the sensed wrench of the environment on the
/// segment (the paper's `f` is the segment's on the environment: `-F`).
pub fn joint_efforts(
    D: &Matrix6<Real>,
    u: &Vector6<Real>,
    J: &Matrix6<Real>,
    F_W: &Vector6<Real>,
    bias: &[Real; 6],
    fric: &[Real; 6],
) -> [Real; 6] {
    let tau6 = D * u - J.transpose() * F_W;
    std::array::from_fn(|k| tau6[k] + bias[k] + fric[k])
}

impl super::HybridController {
    /// Stage 7: eq. (13) and eq. (9); writes the efforts. Returns (damped, saturated).
    pub(super) fn linearize(&mut self, x: &Terms, w: &Sensed, a_W: &Vector6<Real>) -> (bool, bool) {
        let c = &self.cfg;
        // the condition number from an SVD every 50th update: J changes little in 50 ms at
        // the placement's joint speeds (a few mrad/s), and one SVD costs half an update
        if self.updates % 50 == 0 {
            self.cond = match &self.redundant {
                Some(r) => r.condition_number(),
                None => {
                    let sv = x.J.singular_values();
                    sv.max() / sv.min().max(1e-300)
                }
            };
        }
        let damped = self.cond > c.cond_max;
        let F_W = Vector6::new(w.f_W.x, w.f_W.y, w.f_W.z, w.t_F.x, w.t_F.y, w.t_F.z);
        if let Some(r) = &mut self.redundant {
            r.efforts(&(a_W - x.jdqd), &F_W, damped.then_some(c.damping_lambda));
            return (damped, self.write_efforts([0.0; 6]));
        }
        let u = resolved_acceleration(&x.J, &(a_W - x.jdqd), damped, c.damping_lambda);
        let tau6 = joint_efforts(&x.D, &u, &x.J, &F_W, &x.bias, &x.fric);
        (damped, self.write_efforts(tau6))
    }

    /// The efforts of the free joints (`tau6` of the six, or the redundant set's own),
    /// clamped to the URDF limits when the scenario says; zero on locked joints. Returns
    /// whether any exceeded its limit.
    fn write_efforts(&mut self, tau6: [Real; 6]) -> bool {
        let c = &self.cfg;
        let mut saturated = false;
        self.tau.fill(0.0);
        let n = self.redundant.as_ref().map_or(6, |r| r.free.len());
        for k in 0..n {
            let (j, t) = match &self.redundant {
                Some(r) => (r.free[k], r.tau[k]),
                None => (self.free[k], tau6[k]),
            };
            let limit = self.model.joints[j].effort;
            saturated |= t.abs() > limit;
            self.tau[j] = if c.saturate_efforts {
                t.clamp(-limit, limit)
            } else {
                t
            };
        }
        saturated
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eq. (13) inverts eq. (12): J u + J̇q̇ gives back the commanded a; the damped inverse
    /// is close to it on a well-conditioned J (λ = 0.05 on singular values of order 1).
    #[test]
    fn resolved_acceleration_inverts_the_jacobian() {
        let J = Matrix6::from_fn(|r, c| if r == c { 1.0 + r as Real } else { 0.1 });
        let rhs = Vector6::new(1.0, -2.0, 0.5, 0.1, 0.0, 3.0);
        let u = resolved_acceleration(&J, &rhs, false, 0.05);
        assert!((J * u - rhs).norm() < 1e-12);
        let ud = resolved_acceleration(&J, &rhs, true, 0.05);
        assert!((J * ud - rhs).norm() < 0.01 * rhs.norm());
        assert!(
            (J * ud - rhs).norm() > 1e-6,
            "damping must change the answer"
        );
    }
}
