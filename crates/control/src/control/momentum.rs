//! Sensorless contact wrench (issue 16): the generalized-momentum observer (De Luca and
//! Mattone 2003; Haddadin, De Luca, Albu-Schäffer 2017, eq. 19) on the controller's own
//! model, `r = K_O (p − ∫(τ + Cᵀq̇ − g + r) dt − p0)` with `p = D(q) q̇`, so that
//! `ṙ = K_O (τ_ext − r)` without a joint acceleration; tared at rest, and mapped to a wrench
//! at the control point by a (damped) pseudo-inverse of Jᵀ.
use crate::scenario::Observer;
use crate::Real;
use nalgebra::{Matrix6, Vector6};

/// The residual `r` of the free joints.
#[derive(Debug, Clone)]
pub struct MomentumObserver {
    k_o: Real,
    /// `p0 + ∫(τ + Cᵀq̇ − g + r) dt`.
    integral: Vector6<Real>,
    r: Vector6<Real>,
    /// D at the previous update, for `Ḋ q̇` (backward difference).
    d_prev: Option<Matrix6<Real>>,
    /// The `Cᵀ q̇` term (on by default; off only to show what it does).
    pub coriolis: bool,
}

impl MomentumObserver {
    pub fn new(k_o: Real) -> MomentumObserver {
        MomentumObserver {
            k_o,
            integral: Vector6::zeros(),
            r: Vector6::zeros(),
            d_prev: None,
            coriolis: true,
        }
    }

    /// One update from the model's `D(q)`, `C(q,q̇)q̇` and `g(q)`, the velocities and the
    /// efforts the joints deliver (measured, less the friction model). `Cᵀq̇ = Ḋq̇ − Cq̇`
    /// (the skew-symmetry of `Ḋ − 2C`), Ḋ by a backward difference over the step.
    pub fn update(
        &mut self,
        dt: Real,
        d: &Matrix6<Real>,
        c_qd: &Vector6<Real>,
        g: &Vector6<Real>,
        qd: &Vector6<Real>,
        tau: &Vector6<Real>,
    ) -> &Vector6<Real> {
        let p = d * qd;
        let Some(d_prev) = self.d_prev.replace(*d) else {
            self.integral = p; // p0: the residual starts at zero
            return &self.r;
        };
        let ct_qd = if self.coriolis {
            (d - d_prev) * qd / dt - c_qd
        } else {
            Vector6::zeros()
        };
        self.integral += (tau + ct_qd - g + self.r) * dt;
        self.r = (p - self.integral) * self.k_o;
        &self.r
    }

    pub fn residual(&self) -> &Vector6<Real> {
        &self.r
    }
}

/// The observer with its tare and the map to a wrench.
#[derive(Debug, Clone)]
pub struct WrenchEstimator {
    pub obs: MomentumObserver,
    cfg: Observer,
    tare_sum: Vector6<Real>,
    tare_n: usize,
    tare: Option<Vector6<Real>>,
}

/// The estimate of one update: the wrench on the segment `[f; τ about F]` in W, and the
/// residual's part outside the range of Jᵀ (a consistency check; zero for 6 free joints
/// without damping).
#[derive(Debug, Clone, Copy)]
pub struct Estimate {
    pub wrench_W: Vector6<Real>,
    pub outside: Real,
}

impl WrenchEstimator {
    pub fn new(cfg: &Observer) -> WrenchEstimator {
        WrenchEstimator {
            obs: MomentumObserver::new(cfg.gain_rad_s),
            cfg: cfg.clone(),
            tare_sum: Vector6::zeros(),
            tare_n: 0,
            tare: None,
        }
    }

    /// The estimate at time `t` from the residual `r` (already updated) and the control
    /// point's Jacobian: zero until the tare window has ended (with `tare`), as the F/T.
    pub fn estimate(&mut self, t: Real, j: &Matrix6<Real>) -> Estimate {
        let r = *self.obs.residual();
        let c = &self.cfg;
        let offset = if c.tare {
            let end = c.tare_start_s + c.tare_duration_s;
            if t >= c.tare_start_s && t < end {
                self.tare_sum += r;
                self.tare_n += 1;
            }
            if t < end {
                return Estimate {
                    wrench_W: Vector6::zeros(),
                    outside: 0.0,
                };
            }
            *self
                .tare
                .get_or_insert_with(|| self.tare_sum / self.tare_n.max(1) as Real)
        } else {
            Vector6::zeros()
        };
        let e = r - offset;
        // τ_ext = Jᵀ F: F = (J Jᵀ + λ² I)⁻¹ J e
        let l2 = c.damping_lambda * c.damping_lambda;
        let a = j * j.transpose() + Matrix6::identity() * l2;
        let f = crate::dynamics::linalg::solve6(&a, &(j * e)).unwrap_or_else(Vector6::zeros);
        Estimate {
            wrench_W: f,
            outside: (e - j.transpose() * f).norm(),
        }
    }
}

/// The controller's sensorless channel: the estimator and the friction model it subtracts
/// from the measured efforts (the model's viscous damping and its belief of the Coulomb
/// level).
#[derive(Debug, Clone)]
pub struct Sensorless {
    pub est: WrenchEstimator,
    /// The Coulomb level it believes per model joint, and the smoothing velocity.
    coulomb: Vec<Real>,
    v_s: Real,
    /// Gravity of the model, scratch.
    g: Vec<Real>,
    pub last: Estimate,
}

impl Sensorless {
    pub fn new(cfg: &Observer, coulomb: Vec<Real>, v_s: Real) -> Sensorless {
        let n = coulomb.len();
        Sensorless {
            est: WrenchEstimator::new(cfg),
            coulomb,
            v_s,
            g: vec![0.0; n],
            last: Estimate {
                wrench_W: Vector6::zeros(),
                outside: 0.0,
            },
        }
    }
}

impl super::HybridController {
    /// Stage 2c: the momentum observer's estimate of the wrench on the segment, `[f; τ about
    /// F]` in W, from the measured efforts and the encoders on the controller's model.
    pub(super) fn observe(&mut self, m: &crate::sensor::Measurements, x: &super::Terms) {
        let s = &mut self.sensorless;
        if self.redundant.is_some() {
            // the observer is built for six free joints: no estimate (NaN) with more
            s.last = Estimate {
                wrench_W: Vector6::repeat(Real::NAN),
                outside: Real::NAN,
            };
            return;
        }
        crate::dynamics::gravity(&self.model, &mut self.data, &m.q, &mut s.g);
        let f = &self.free;
        let g = Vector6::from_fn(|k, _| s.g[f[k]]);
        let c_qd = Vector6::from_fn(|k, _| x.bias[k]) - g;
        let qd = Vector6::from_fn(|k, _| m.qd[f[k]]);
        let tau = Vector6::from_fn(|k, _| {
            let j = f[k];
            let coulomb = s.coulomb[j] * (m.qd[j] / s.v_s).tanh();
            m.efforts[j] - x.fric[k] - coulomb
        });
        s.est.obs.update(self.dt, &x.D, &c_qd, &g, &qd, &tau);
        s.last = s.est.estimate(m.t, &x.J);
    }
}
