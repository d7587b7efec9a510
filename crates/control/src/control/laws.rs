//! The laws of one C axis (paper §3.4-3.6), each a function of that axis' errors. Errors are
//! "desired minus actual"; the desired velocity and acceleration are zero (a hold pose).
use crate::scenario::{ForceGains, ImpedanceGains, Law};
use crate::Real;
use nalgebra::{UnitQuaternion, Vector3};

/// The per-axis state the laws integrate.
#[derive(Debug, Clone, Copy, Default)]
pub struct AxisState {
    /// ∫ e dt of the position law's optional integral action.
    pub pos_int: Real,
    /// ∫ S (f_d - f) dt of eq. (23).
    pub force_int: Real,
    /// The segment's displacement relative to the tips since the force axis engaged.
    pub x_rel: Real,
    /// The last force/impedance output (held during a release).
    pub a_f_last: Real,
}

/// Eq. (19)/(20) with `ẍ_d = ω̇_d = 0`, `ẋ_d = ω_d = 0`: PD towards the desired pose.
pub fn position(e: Real, v: Real, p: Real, d: Real) -> Real {
    d * (-v) + p * e
}

/// Eq. (22)-(23): `x_c = P_fp⁻¹(P_f (f_d - f) + P_I ∫(f_d - f))`, then the inner PD
/// `-D_f ẋ + P_fp (x_c - x)`, with `e_f = f_d - f` (the paper's `f`: segment on environment),
/// `int` the integral so far, `v_rel`, `x_rel` relative to the moving tips.
pub fn force(e_f: Real, int: Real, v_rel: Real, x_rel: Real, g: &ForceGains) -> Real {
    let x_c = (g.p_f * e_f + g.p_i * int) / g.p_fp;
    -g.d_f * v_rel + g.p_fp * (x_c - x_rel)
}

/// Eq. (24): `ẍ_d + M⁻¹(D(ẋ_d - ẋ) + P(x_d - x) - f)`, `h` the paper's `f` on this axis.
pub fn impedance(e: Real, v: Real, h: Real, m: Real, d: Real, p: Real) -> Real {
    (d * (-v) + p * e - h) / m
}

/// The impedance of axis `i` (0-2 translations, 3-5 rotations): `(M, D, P)`.
pub fn impedance_gains(g: &ImpedanceGains, i: usize) -> (Real, Real, Real) {
    if i < 3 {
        (g.m_li, g.d_li, g.p_li)
    } else {
        (g.m_oi, g.d_oi, g.p_oi)
    }
}

/// The orientation error of eq. (20): the vector part of `Q_d Q⁻¹` (in W), the shortest way
/// round (a quaternion and its negative are the same rotation).
pub fn quat_err(q_d: &UnitQuaternion<Real>, q: &UnitQuaternion<Real>) -> Vector3<Real> {
    let e = q_d * q.inverse();
    let v = e.vector().into_owned();
    if e.w < 0.0 {
        -v
    } else {
        v
    }
}

/// Whether axis law `law` takes part in the selection (position axes keep `S = 0`).
pub fn selected(law: Law) -> bool {
    law != Law::Position
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each law's output for a known error, against the paper's gains (§3.7).
    #[test]
    fn laws_give_their_equations_output() {
        // eq. (19): P_l = 10, D_l = 6.3, 1 cm off and 2 mm/s away: 10·0.01 - 6.3·0.002
        assert!((position(0.01, 0.002, 10.0, 6.3) - (0.1 - 0.0126)).abs() < 1e-16);
        // eq. (22)-(23) with the paper's force gains: 100 N short, ∫ = 5 N s, at rest at
        // x = 0: x_c = (5e-3·100 + 5e-3·5)/10 = 0.0525 m, a_f = 10·0.0525
        let g = ForceGains::default();
        assert!((force(100.0, 5.0, 0.0, 0.0, &g) - 0.525).abs() < 1e-15);
        // the inner loop's damping and position: -6.3·0.1 + 10·(0 - 0.01)
        assert!((force(0.0, 0.0, 0.1, 0.01, &g) - (-0.63 - 0.1)).abs() < 1e-15);
        // eq. (24), rotational impedance of §3.7 (M 300, D 50000, P 100): turning at
        // 0.0017 rad/s against τ = -850 N m (h = +850): (-85 + 0 - 850) / 300
        let (m, d, p) = impedance_gains(&ImpedanceGains::default(), 3);
        assert_eq!((m, d, p), (300.0, 50000.0, 100.0));
        assert!((impedance(0.0, 0.0017, 850.0, m, d, p) - (-935.0 / 300.0)).abs() < 1e-12);
        // the paper's check of §3.7: at the steady turn (a_f = 0, e = 0) the damping
        // balances the contact torque, D ω = -h
        let w = -850.0 / d;
        assert!(impedance(0.0, w, 850.0, m, d, p).abs() < 1e-12);
    }

    /// The quaternion error is the rotation's sin(θ/2)·axis, the same for q and -q, and
    /// zero at the goal.
    #[test]
    fn quaternion_error_is_shortest_and_sign_free() {
        let q_d = UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3);
        assert!(quat_err(&q_d, &q_d).norm() < 1e-16);
        let turn = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.05);
        let q = turn.inverse() * q_d; // q_d = turn · q
        let e = quat_err(&q_d, &q);
        assert!((e - Vector3::x() * (0.025f64).sin()).norm() < 1e-15, "{e}");
        let neg = UnitQuaternion::new_unchecked(-q.into_inner());
        assert!((quat_err(&q_d, &neg) - e).norm() < 1e-15);
        // past a half turn the shortest way is the other way round
        let far = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 3.5);
        let e = quat_err(&UnitQuaternion::identity(), &far);
        assert!(e.z > 0.0, "{e}: turning back by 2π - 3.5 about +z");
    }
}
