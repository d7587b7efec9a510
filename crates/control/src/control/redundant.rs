//! More than six free joints (issue 17): the six task axes on the 6×n Jacobian of every free
//! joint, the joint space's remaining directions held near the start posture in the null
//! space (Siciliano et al. 2009, §3.5.1; Khatib 1987):
//! `u = u₀ + J⁺(a − J̇q̇ − J u₀)`, `J⁺ = Jᵀ(JJᵀ + λ²I)⁻¹` (λ = 0 unless damped),
//! `u₀ = −K (q − q_s) − 2√K q̇`, then eq. (9) over every free joint,
//! `τ = D̂u + Ĉq̇ + φ̂ + F̂_v q̇ − Jᵀ F`. J u equals the commanded task acceleration, so the
//! laws see the same closed loop as with six joints. Every buffer is sized once.
use crate::dynamics::linalg::solve6;
use crate::Real;
use nalgebra::{DMatrix, DVector, Matrix6, Vector6};

/// The null space's posture stiffness `K` (1/s²): 3.2 rad/s, critically damped, the position
/// law's own stiffness (eq. 19, P_l = 10); it acts only in the null space, so it never
/// fights the task.
pub const POSTURE_STIFFNESS: Real = 10.0;

/// The terms and buffers over every free joint.
#[derive(Debug, Clone)]
pub struct Redundant {
    /// The free joints (model indices), in order.
    pub free: Vec<usize>,
    /// 6×n Jacobian of the control point over the free joints (W), `D̂`, `Ĉq̇ + φ̂`, `F̂_v q̇`,
    /// `q`, `q̇` (free joints).
    pub j: DMatrix<Real>,
    pub d: DMatrix<Real>,
    pub bias: DVector<Real>,
    pub fric: DVector<Real>,
    pub q: DVector<Real>,
    pub qd: DVector<Real>,
    /// The posture held in the null space (the free joints at the first update).
    q_s: Option<DVector<Real>>,
    u0: DVector<Real>,
    u: DVector<Real>,
    /// The efforts of the last update, free joints.
    pub tau: DVector<Real>,
}

impl Redundant {
    pub fn new(free: Vec<usize>) -> Redundant {
        let n = free.len();
        Redundant {
            free,
            j: DMatrix::zeros(6, n),
            d: DMatrix::zeros(n, n),
            bias: DVector::zeros(n),
            fric: DVector::zeros(n),
            q: DVector::zeros(n),
            qd: DVector::zeros(n),
            q_s: None,
            u0: DVector::zeros(n),
            u: DVector::zeros(n),
            tau: DVector::zeros(n),
        }
    }

    /// Hold `q` (free joints, in order) in the null space from now on.
    pub fn set_posture(&mut self, q: &[Real]) {
        self.q_s = Some(DVector::from_column_slice(q));
    }

    /// The control point's twist `J q̇` (W).
    pub fn twist(&self) -> Vector6<Real> {
        Vector6::from_fn(|r, _| {
            (0..self.free.len())
                .map(|c| self.j[(r, c)] * self.qd[c])
                .sum()
        })
    }

    /// The resolved acceleration with the null-space posture, and eq. (9): writes `tau`.
    /// `rhs = a − J̇q̇`, `F_W` the sensed wrench on the segment `[f; τ about F]`.
    pub fn efforts(&mut self, rhs: &Vector6<Real>, F_W: &Vector6<Real>, lambda: Option<Real>) {
        let n = self.free.len();
        let q_s = self.q_s.get_or_insert_with(|| self.q.clone());
        let kd = 2.0 * POSTURE_STIFFNESS.sqrt();
        for k in 0..n {
            self.u0[k] = -POSTURE_STIFFNESS * (self.q[k] - q_s[k]) - kd * self.qd[k];
        }
        let mut jjt = self.jjt();
        if let Some(l) = lambda {
            jjt += Matrix6::identity() * (l * l);
        }
        let ju0 = Vector6::from_fn(|r, _| (0..n).map(|k| self.j[(r, k)] * self.u0[k]).sum());
        let y = solve6(&jjt, &(rhs - ju0)).unwrap_or_else(Vector6::zeros);
        for k in 0..n {
            self.u[k] = self.u0[k] + (0..6).map(|r| self.j[(r, k)] * y[r]).sum::<Real>();
        }
        for k in 0..n {
            let du: Real = (0..n).map(|c| self.d[(k, c)] * self.u[c]).sum();
            let jf: Real = (0..6).map(|r| self.j[(r, k)] * F_W[r]).sum();
            self.tau[k] = du + self.bias[k] + self.fric[k] - jf;
        }
    }

    /// The condition number of J, `√(λ_max/λ_min)` of `JJᵀ` (a 6×6 symmetric eigenproblem on
    /// the stack).
    pub fn condition_number(&self) -> Real {
        let ev = self.jjt().symmetric_eigenvalues();
        (ev.max() / ev.min().max(1e-300)).sqrt()
    }

    /// `J Jᵀ` (6×6).
    fn jjt(&self) -> Matrix6<Real> {
        let n = self.free.len();
        Matrix6::from_fn(|r, c| (0..n).map(|k| self.j[(r, k)] * self.j[(c, k)]).sum())
    }

    /// The joint acceleration of the last [`Redundant::efforts`].
    pub fn u(&self) -> &DVector<Real> {
        &self.u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 6×8 Jacobian: the resolved acceleration meets the task exactly (J u = rhs to 1e-12,
    /// the 6×6 solve's round-off), and among the solutions it is the one nearest the posture
    /// term u₀: any null-space step away from it makes `‖u − u₀‖` larger.
    #[test]
    fn the_task_is_met_and_the_rest_is_nearest_the_posture() {
        let n = 8;
        let mut r = Redundant::new((0..n).collect());
        r.j = DMatrix::from_fn(6, n, |i, k| {
            ((i * 7 + k * 3) % 5) as Real - 2.0 + (i == k) as i32 as Real * 3.0
        });
        r.d = DMatrix::identity(n, n);
        r.q = DVector::from_fn(n, |k, _| 0.1 * k as Real);
        r.qd = DVector::from_fn(n, |k, _| 0.01 * (k as Real - 3.0));
        r.q_s = Some(DVector::zeros(n));
        let rhs = Vector6::new(0.3, -0.1, 0.2, 0.05, -0.02, 0.0);
        r.efforts(&rhs, &Vector6::zeros(), None);
        let ju = &r.j * r.u();
        for i in 0..6 {
            assert!((ju[i] - rhs[i]).abs() < 1e-12, "{ju} against {rhs}");
        }
        let base = (r.u() - &r.u0).norm();
        // a null-space direction: (I − J⁺J) e for a unit e
        let jp = r.j.transpose() * (&r.j * r.j.transpose()).try_inverse().unwrap();
        let nproj = DMatrix::identity(n, n) - &jp * &r.j;
        for k in 0..n {
            let step = nproj.column(k) * 0.01;
            if step.norm() < 1e-9 {
                continue;
            }
            assert!((r.u() + &step - &r.u0).norm() > base, "direction {k}");
        }
        // with an identity D and no wrench, the efforts are u + bias + friction
        for k in 0..n {
            assert!((r.tau[k] - r.u()[k]).abs() < 1e-15);
        }
    }
}
