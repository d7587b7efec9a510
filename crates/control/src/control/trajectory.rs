//! Free-space motion (the paper's mode 1: eq. (19)-(20) with a desired trajectory `x_d(t)`,
//! `ẋ_d`, `ẍ_d`, issue 18): a point-to-point profile in task space, minimum jerk (the quintic
//! time scaling `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵`, Flash and Hogan 1985), the position along the
//! straight line, the orientation about the fixed axis of the shortest rotation, its
//! duration the shortest that keeps the peak speeds and accelerations within the limits:
//! the quintic's extrema are `ṡ = 1.875/T` at mid-way and `s̈ = 5.7735/T²` at
//! `τ = (3 ∓ √3)/6` (Biagiotti and Melchiorri 2008, §2.1.7).
use crate::Real;
use nalgebra::{UnitQuaternion, Vector3};

type V3 = Vector3<Real>;

/// The quintic's peak speed and acceleration for a unit move in unit time.
pub const PEAK_SPEED: Real = 1.875;
pub const PEAK_ACCELERATION: Real = 5.773_502_691_896_258; // 10/√3

/// Task-space limits of a move.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    pub speed_m_s: Real,
    pub acceleration_m_s2: Real,
    pub rate_rad_s: Real,
    pub angular_acceleration_rad_s2: Real,
}

/// The quintic time scaling at time `t` into a move of duration `T`: `(s, ṡ, s̈)`, held at
/// the ends outside `[0, T]` (a move of no duration is done).
pub fn quintic(t: Real, T: Real) -> (Real, Real, Real) {
    if T <= 0.0 {
        return (1.0, 0.0, 0.0);
    }
    let x = (t / T).clamp(0.0, 1.0);
    let (x2, x3) = (x * x, x * x * x);
    (
        x3 * (10.0 - 15.0 * x + 6.0 * x2),
        30.0 * x2 * (1.0 - x) * (1.0 - x) / T,
        60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / (T * T),
    )
}

/// A joint-space move (every joint on the same quintic, so the path is the straight line in
/// joint space), the shortest within each joint's peak speed and one peak acceleration.
#[derive(Debug, Clone, PartialEq)]
pub struct JointMove {
    t0: Real,
    duration: Real,
    q0: Vec<Real>,
    dq: Vec<Real>,
}

impl JointMove {
    pub fn new(
        t0: Real,
        q0: &[Real],
        q1: &[Real],
        speed: &[Real],
        acceleration: Real,
    ) -> JointMove {
        let dq: Vec<Real> = q1.iter().zip(q0).map(|(b, a)| b - a).collect();
        let duration = dq
            .iter()
            .zip(speed)
            .flat_map(|(d, v)| {
                [
                    PEAK_SPEED * d.abs() / v,
                    (PEAK_ACCELERATION * d.abs() / acceleration).sqrt(),
                ]
            })
            .fold(0.0, Real::max);
        JointMove {
            t0,
            duration,
            q0: q0.to_vec(),
            dq,
        }
    }

    pub fn t_end(&self) -> Real {
        self.t0 + self.duration
    }

    /// Joint `k`'s desired `(q, q̇, q̈)` at `t`.
    pub fn at(&self, t: Real, k: usize) -> (Real, Real, Real) {
        let (s, sd, sdd) = quintic(t - self.t0, self.duration);
        (
            self.q0[k] + self.dq[k] * s,
            self.dq[k] * sd,
            self.dq[k] * sdd,
        )
    }
}

/// One point-to-point move from `(p0, q0)` to `(p1, q1)` (W), starting at `t0`.
#[derive(Debug, Clone, PartialEq)]
pub struct Move {
    t0: Real,
    duration: Real,
    p0: V3,
    dp: V3,
    q0: UnitQuaternion<Real>,
    /// The rotation from q0 to q1 as axis · angle (W).
    turn: V3,
}

/// The desired pose, twist and acceleration at one time (W; angular parts about the pose's
/// origin).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Desired {
    pub p: V3,
    pub v: V3,
    pub a: V3,
    pub q: UnitQuaternion<Real>,
    pub w: V3,
    pub alpha: V3,
}

impl Move {
    /// The shortest minimum-jerk move within `lim` (a zero move lasts zero).
    pub fn new(
        t0: Real,
        p0: V3,
        q0: UnitQuaternion<Real>,
        p1: V3,
        q1: UnitQuaternion<Real>,
        lim: &Limits,
    ) -> Move {
        let dp = p1 - p0;
        let turn = (q1 * q0.inverse()).scaled_axis();
        let (l, th) = (dp.norm(), turn.norm());
        let duration = [
            PEAK_SPEED * l / lim.speed_m_s,
            (PEAK_ACCELERATION * l / lim.acceleration_m_s2).sqrt(),
            PEAK_SPEED * th / lim.rate_rad_s,
            (PEAK_ACCELERATION * th / lim.angular_acceleration_rad_s2).sqrt(),
        ]
        .into_iter()
        .fold(0.0, Real::max);
        Move {
            t0,
            duration,
            p0,
            dp,
            q0,
            turn,
        }
    }

    pub fn duration(&self) -> Real {
        self.duration
    }

    /// When the move ends.
    pub fn t_end(&self) -> Real {
        self.t0 + self.duration
    }

    /// The desired motion at `t` (held at the ends before `t0` and after the end).
    pub fn at(&self, t: Real) -> Desired {
        let (s, sd, sdd) = quintic(t - self.t0, self.duration);
        Desired {
            p: self.p0 + self.dp * s,
            v: self.dp * sd,
            a: self.dp * sdd,
            // about a fixed axis: ω = axis · θ ṡ, α = axis · θ s̈
            q: UnitQuaternion::from_scaled_axis(self.turn * s) * self.q0,
            w: self.turn * sd,
            alpha: self.turn * sdd,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lim() -> Limits {
        Limits {
            speed_m_s: 0.2,
            acceleration_m_s2: 0.1,
            rate_rad_s: 0.1,
            angular_acceleration_rad_s2: 0.05,
        }
    }

    /// The move starts and ends at rest on its poses, holds them outside its time, and its
    /// velocity and acceleration are the derivatives of its pose (central differences at
    /// h = 1e-5 s: the quintic's third derivative bounds their error at about 1e-9).
    #[test]
    fn the_move_is_smooth_and_ends_at_rest_on_its_poses() {
        let q0 = UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3);
        let q1 = UnitQuaternion::from_euler_angles(-0.1, 0.05, 0.6);
        let (p0, p1) = (V3::new(0.0, -0.5, 2.0), V3::new(0.3, -0.2, 2.4));
        let m = Move::new(2.0, p0, q0, p1, q1, &lim());
        for t in [0.0, 2.0] {
            let d = m.at(t);
            assert!((d.p - p0).norm() < 1e-15 && d.v.norm() < 1e-15 && d.a.norm() < 1e-15);
            assert!(d.q.angle_to(&q0) < 1e-12 && d.w.norm() < 1e-15);
        }
        for t in [m.t_end(), m.t_end() + 1.0] {
            let d = m.at(t);
            assert!((d.p - p1).norm() < 1e-12 && d.v.norm() < 1e-12 && d.a.norm() < 1e-12);
            assert!(d.q.angle_to(&q1) < 1e-12 && d.w.norm() < 1e-12);
        }
        let h = 1e-5;
        for k in 1..20 {
            let t = 2.0 + m.duration() * k as Real / 20.0;
            let (a, b, d) = (m.at(t - h), m.at(t + h), m.at(t));
            assert!(((b.p - a.p) / (2.0 * h) - d.v).norm() < 1e-8, "v at {t}");
            assert!(((b.v - a.v) / (2.0 * h) - d.a).norm() < 1e-8, "a at {t}");
            // ω from the quaternions: (q(t+h) q(t-h)⁻¹) ≈ exp(2h ω)
            let w = (b.q * a.q.inverse()).scaled_axis() / (2.0 * h);
            assert!((w - d.w).norm() < 1e-8, "w at {t}");
        }
    }

    /// The duration is the shortest within every limit: the binding one is met (sampled peak
    /// within 0.1% at 2001 samples), the others are not exceeded.
    #[test]
    fn the_binding_limit_is_met_and_none_exceeded() {
        let q = UnitQuaternion::identity();
        let turn = UnitQuaternion::from_euler_angles(0.0, 0.0, 0.4);
        for (p1, q1) in [
            (V3::new(2.0, 0.0, 0.0), q),  // long: speed-bound
            (V3::new(0.05, 0.0, 0.0), q), // short: acceleration-bound
            (V3::zeros(), turn),          // a turn: rate- or angular-acceleration-bound
        ] {
            let m = Move::new(0.0, V3::zeros(), q, p1, q1, &lim());
            let (mut v, mut a, mut w, mut al) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
            for k in 0..=2000 {
                let d = m.at(m.duration() * k as Real / 2000.0);
                v = v.max(d.v.norm());
                a = a.max(d.a.norm());
                w = w.max(d.w.norm());
                al = al.max(d.alpha.norm());
            }
            let l = lim();
            let ratios = [
                v / l.speed_m_s,
                a / l.acceleration_m_s2,
                w / l.rate_rad_s,
                al / l.angular_acceleration_rad_s2,
            ];
            let top = ratios.iter().cloned().fold(0.0, Real::max);
            assert!(top <= 1.0 + 1e-12 && top > 0.999, "{p1}: {ratios:?}");
        }
        // no move: no time
        let m = Move::new(1.0, V3::zeros(), q, V3::zeros(), q, &lim());
        assert_eq!(m.duration(), 0.0);
        assert_eq!(m.at(1.0).p, V3::zeros());
    }
}
