//! Feedback linearization (paper §3.1): the resolved acceleration of eq. (13) and the joint
//! efforts of eq. (9) on the controller's own model.
use crate::dynamics::linalg::solve6;
use crate::Real;
use nalgebra::{Matrix6, Vector6};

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
