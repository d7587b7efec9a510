//! The hybrid position/force/impedance controller of the paper (§3), on the controller's own,
//! mismatched [`RobotModel`] (Drake style: "the model of the plant for control").
//!
//! Control law, per update (each step cites its equation):
//! 1. kinematics of the model: pose `X_WT`, Jacobian `J` (eq. 11) and `J̇q̇` (eq. 12) of the
//!    segment frame T over q1..q6 (q0 is fixed during a placement);
//! 2. the measured contact wrench (F/T in S) moved to T and into the constraint frame C,
//!    aligned with the acting thrust-cylinder tips (paper Fig. 7: origin at their midpoint,
//!    y = thrust, x radial, z = x × y);
//! 3. the selection `S_i` of every force/impedance axis from the C.y force, eq. (16)-(18);
//! 4. per C axis: position PD eq. (19)-(20) (quaternion error), force PI with inner PD
//!    eq. (22)-(23), or impedance eq. (24); blended `a = (I - S) a_p + S a_f` (eq. 14, 21);
//! 5. resolved acceleration eq. (13) `u = J⁻¹(a - J̇q̇)`, damped least squares when `J` is
//!    ill-conditioned (flagged);
//! 6. feedback linearization eq. (9) `τ = D̂u + Ĉq̇ + F̂_v q̇ + φ̂ + Jᵀf`, where the paper's
//!    `f` is the wrench the segment exerts on the environment, i.e. minus the sensed one.
//!
//! Inputs: [`Measurements`] only (encoders, F/T, cylinder strokes). Output: joint efforts
//! for q0..q6 (q0's is 0: it is locked). Sign conventions: the sensor reads the wrench of the
//! environment on the segment, `F`; the paper's laws use `h = -F` (segment on environment)
//! and `h_d = -f_d` along C.y, so `f_d = 500 N` means "the sensor reads +500 N along C.y".
//! The force law's position `x` is the segment's displacement relative to the tips since
//! the force axis engaged (bumpless transfer; the tips move with C).
use crate::dynamics::{jacobian, kinematics, DynData};
use crate::model::RobotModel;
use crate::scenario::{self, Law};
use crate::sensor::Measurements;
use crate::Real;
use nalgebra::{Matrix3, Matrix6, Rotation3, UnitQuaternion, Vector3, Vector6};

type V3 = Vector3<Real>;

/// Eq. (16)-(18): the smooth switch `S(f)` for force `f` (N).
pub fn selection(f: Real, f_ref1: Real, f_ref2: Real, alpha: Real) -> Real {
    // eq. (16)
    let phi = if f >= 0.0 { f - f_ref1 } else { f_ref2 - f };
    if phi < 0.0 {
        0.0
    } else {
        // eq. (17)-(18): 1 - sech(αΦ)
        1.0 - 2.0 / ((alpha * phi).exp() + (-alpha * phi).exp())
    }
}

/// What the controller reports each update (for the trace).
#[derive(Debug, Clone, Copy, Default)]
pub struct ControlStatus {
    /// Joint efforts q0..q6.
    pub tau: [Real; 7],
    /// Selection diagonal (C axes x, y, z, rx, ry, rz).
    pub s: [Real; 6],
    /// Condition number of the 6x6 Jacobian and whether the damped inverse was used.
    pub cond: Real,
    pub damped: bool,
    /// Whether any effort hit the URDF limit (saturated).
    pub saturated: bool,
    /// The controller's estimate of the segment pose (W).
    pub p_WT: V3,
    pub R_WT: Matrix3<Real>,
    /// Sensed wrench on the segment in C (about T): [f; τ].
    pub wrench_C: [Real; 6],
    /// Resolved acceleration in C.
    pub a_C: [Real; 6],
    /// Whether the F/T reading was held from an earlier sample (lost, frozen or saturated).
    pub ft_held: bool,
    /// Whether the controller has fallen back to position control (F/T timeout).
    pub ft_fallback: bool,
}

pub struct Controller {
    model: RobotModel,
    data: DynData,
    cfg: scenario::Controller,
    laws: [Law; 6],
    seg_frame: usize,
    sensor_frame: usize,
    dt: Real,
    // desired pose (the start pose as estimated at the first update)
    p_d: Option<(V3, UnitQuaternion<Real>)>,
    // states
    force_int: Vector6<Real>,
    pos_int: Vector6<Real>,
    // task-space disturbance observer (W, [linear; angular])
    dob: Vector6<Real>,
    prev_twist: Option<Vector6<Real>>,
    prev_a_cmd: Vector6<Real>,
    x_rel: Vector6<Real>,
    engaged: bool,
    prev_c: Option<V3>,
    trigger: Option<Real>,
    last_f: V3,
    last_t: V3,
    // F/T supervision: the previous raw reading (frozen test), suspect readings in a row,
    // and the update at which the fallback to position control began
    prev_raw: Option<(V3, V3)>,
    ft_bad_run: u64,
    // contact supervision: samples in a row with the raw C.y force below the selection
    // threshold while engaged, and the release (update at which it began, latched for an
    // F/T fallback) during which S fades out and the force/impedance laws' outputs are held
    below_run: u64,
    contact_run: u64,
    hold_spell: bool,
    release: Option<(u64, bool)>,
    a_f_last: Vector6<Real>,
    // scratch
    qd6: Vector6<Real>,
    bias: [Real; 7],
    fric: [Real; 7],
    updates: u64,
    cond: Real,
    /// First-order low-pass gains per update, `1 - exp(-2π f T)`, of the selection trigger
    /// and of the disturbance observer (the rate is fixed, so computed once).
    trigger_gain: Real,
    dob_gain: Real,
    pub status: ControlStatus,
}

/// Solves `a x = b` for a 6×6 `a` by Gaussian elimination with partial pivoting, on the
/// stack (nalgebra's generic LU with its permutation bookkeeping was a tenth of the
/// controller update). `None` if a pivot is exactly zero, as nalgebra's `LU::solve`.
pub fn solve6(a: &Matrix6<Real>, b: &Vector6<Real>) -> Option<Vector6<Real>> {
    let mut m = [[0.0; 7]; 6];
    for (r, row) in m.iter_mut().enumerate() {
        for (c, v) in row.iter_mut().take(6).enumerate() {
            *v = a[(r, c)];
        }
        row[6] = b[r];
    }
    for k in 0..6 {
        let p = (k..6)
            .max_by(|&i, &j| m[i][k].abs().total_cmp(&m[j][k].abs()))
            .unwrap_or(k);
        if m[p][k] == 0.0 {
            return None;
        }
        m.swap(k, p);
        let inv = 1.0 / m[k][k];
        for i in k + 1..6 {
            let f = m[i][k] * inv;
            if f != 0.0 {
                for c in k + 1..7 {
                    m[i][c] -= f * m[k][c];
                }
            }
        }
    }
    let mut x = Vector6::zeros();
    for k in (0..6).rev() {
        let mut acc = m[k][6];
        for c in k + 1..6 {
            acc -= m[k][c] * x[c];
        }
        x[k] = acc / m[k][k];
    }
    Some(x)
}

fn quat_err(q_d: &UnitQuaternion<Real>, q: &UnitQuaternion<Real>) -> V3 {
    // vector part of Q_d Q⁻¹ (W), shortest way round
    let e = q_d * q.inverse();
    let v = e.vector().into_owned();
    if e.w < 0.0 {
        -v
    } else {
        v
    }
}

impl Controller {
    pub fn new(
        model: RobotModel,
        cfg: &scenario::Controller,
        seg_frame: usize,
        sensor_frame: usize,
    ) -> Self {
        let mut data = DynData::new(&model);
        // q0 is locked during a placement: D's row and column of it are never used
        data.locked_leading = 1;
        let l = &cfg.laws;
        Controller {
            model,
            data,
            cfg: cfg.clone(),
            laws: [l.x, l.y, l.z, l.rx, l.ry, l.rz],
            seg_frame,
            sensor_frame,
            dt: 1.0 / cfg.rate_hz,
            p_d: None,
            force_int: Vector6::zeros(),
            pos_int: Vector6::zeros(),
            dob: Vector6::zeros(),
            prev_twist: None,
            prev_a_cmd: Vector6::zeros(),
            x_rel: Vector6::zeros(),
            engaged: false,
            prev_c: None,
            trigger: None,
            last_f: V3::zeros(),
            last_t: V3::zeros(),
            prev_raw: None,
            ft_bad_run: 0,
            below_run: 0,
            contact_run: 0,
            hold_spell: false,
            release: None,
            a_f_last: Vector6::zeros(),
            qd6: Vector6::zeros(),
            bias: [0.0; 7],
            fric: [0.0; 7],
            updates: 0,
            cond: 1.0,
            trigger_gain: 1.0
                - (-std::f64::consts::TAU * cfg.selection.filter_hz / cfg.rate_hz).exp(),
            dob_gain: 1.0 - (-std::f64::consts::TAU * cfg.dob_hz / cfg.rate_hz).exp(),
            status: ControlStatus::default(),
        }
    }

    pub fn model(&self) -> &RobotModel {
        &self.model
    }

    /// One controller update; returns the joint efforts (q0..q6).
    pub fn update(&mut self, m: &Measurements) -> &ControlStatus {
        let c = &self.cfg;
        let (q, qd) = (&m.q[..], &m.qd[..]);
        // 1. model terms in one pass (RNEA with q̈ = 0, CRBA, J, J̇q̇): eq. (9), (11), (12)
        let jdqd = jacobian::all_terms(&self.model, &mut self.data, q, qd, self.seg_frame);
        let mut J = Matrix6::zeros();
        let mut D6 = Matrix6::zeros();
        for r in 0..6 {
            for k in 0..6 {
                J[(r, k)] = self.data.jacobian[(r, k + 1)];
                D6[(r, k)] = self.data.mass_matrix[(r + 1, k + 1)];
            }
        }
        for k in 0..7 {
            self.bias[k] = self.data.tau[k];
        }
        let x_wt = kinematics::frame_pose(&self.model, &self.data, self.seg_frame);
        let x_ws = kinematics::frame_pose(&self.model, &self.data, self.sensor_frame);
        for k in 0..6 {
            self.qd6[k] = qd[k + 1];
        }
        let twist = J * self.qd6;
        let (v_T, w_T) = (
            twist.fixed_rows::<3>(0).into_owned(),
            twist.fixed_rows::<3>(3).into_owned(),
        );
        let p_T = x_wt.pos;
        let q_T = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(x_wt.rot));
        // 2. the sensed wrench, supervised: a lost (NaN), frozen (bit-identical to the last
        // reading and non-zero: a live sensor's noise and the contact's motion never repeat
        // to the bit, while free motion reads exactly 0) or saturated reading is replaced by
        // the last good one; `ft_timeout_s` of them in a row start the position fallback
        let (f_raw, t_raw) = (m.ft.force_S, m.ft.torque_S);
        let finite = f_raw.iter().chain(t_raw.iter()).all(|v| v.is_finite());
        let frozen = finite
            && self.prev_raw == Some((f_raw, t_raw))
            && f_raw.iter().chain(t_raw.iter()).any(|v| *v != 0.0);
        if finite {
            self.prev_raw = Some((f_raw, t_raw));
        }
        let held = !m.ft.valid || !finite || frozen || m.ft.saturated;
        if held {
            self.ft_bad_run += 1;
        } else {
            self.ft_bad_run = 0;
            self.last_f = f_raw;
            self.last_t = t_raw;
        }
        // a release to begin at this sample: Some(true) = the F/T fallback (latched)
        let mut begin: Option<bool> = (!matches!(self.release, Some((_, true)))
            && self.ft_bad_run as Real * self.dt >= c.ft_timeout_s - 1e-12)
            .then_some(true);
        let f_W = x_ws.rot * self.last_f;
        let t_T = x_ws.rot * self.last_t + (x_ws.pos - p_T).cross(&f_W);
        // the constraint frame C from the acting tips
        let (p_C, R_WC) = constraint_frame(&m.tips_W, &p_T);
        let v_C = match self.prev_c {
            Some(prev) => (p_C - prev) / self.dt,
            None => V3::zeros(),
        };
        self.prev_c = Some(p_C);
        let rc = R_WC.transpose();
        let F_C = Vector6::from_iterator((rc * f_W).iter().chain((rc * t_T).iter()).copied());
        // contact lost (the raw C.y force inside eq. (16)'s dead band (f_ref2, f_ref1) for
        // `contact_loss_s`, longer than the tips' bounces on first contact): release
        let lost =
            self.engaged && !held && F_C[1] < c.selection.f_ref1_n && F_C[1] > c.selection.f_ref2_n;
        if lost {
            if self.below_run == 0 {
                // a loss after a settled contact (10 × contact_loss_s without one) holds
                // the laws' outputs from before it; the bounces of a first contact do not
                self.hold_spell =
                    self.contact_run as Real * self.dt >= 10.0 * c.contact_loss_s - 1e-12;
            }
            self.below_run += 1;
            self.contact_run = 0;
        } else {
            self.below_run = 0;
            self.contact_run = if self.engaged {
                self.contact_run + 1
            } else {
                0
            };
        }
        if begin.is_none()
            && self.release.is_none()
            && self.below_run as Real * self.dt >= c.contact_loss_s - 1e-12
        {
            begin = Some(false);
        }
        if let Some(latched) = begin {
            // hold the pose the segment has now (bumpless) on every axis, fade S out
            self.release = Some((self.updates, latched));
            self.p_d = Some((p_T, q_T));
            self.pos_int = Vector6::zeros();
        }
        let (p_d, q_d) = *self.p_d.get_or_insert((p_T, q_T));
        // the release's gain on S: 1 → 0 along a half cosine over its ramp; once a contact
        // release is complete the selection starts afresh (a new contact engages again)
        let release_gain = match self.release {
            None => 1.0,
            Some((k0, latched)) => {
                let ramp = if latched {
                    c.ft_fallback_ramp_s
                } else {
                    c.release_ramp_s
                };
                let r = (self.updates - k0) as Real * self.dt / ramp.max(1e-12);
                if r >= 1.0 && !latched {
                    self.release = None;
                    self.engaged = false;
                    self.trigger = Some(0.0);
                    self.force_int = Vector6::zeros();
                }
                0.5 * (1.0 + (std::f64::consts::PI * r.min(1.0)).cos())
            }
        };
        // after a settled contact is lost, and while released, the force and impedance
        // laws' outputs are held at their values from before the loss (their reaction to a
        // vanished force, eq. 23: P_f · 500 N = 2.5 m/s², would be a step) and faded out
        // with S
        let hold_laws = self.release.is_some() || (lost && self.hold_spell);
        let h = -F_C; // the paper's f: segment on environment
                      // errors in C: position/orientation (absolute, towards the start pose) and relative
                      // velocity with respect to the moving C for the force law
        let e_p = rc * (p_d - p_T);
        let e_o = rc * quat_err(&q_d, &q_T);
        let e = Vector6::new(e_p.x, e_p.y, e_p.z, e_o.x, e_o.y, e_o.z);
        let vel = Vector6::from_iterator((rc * v_T).iter().chain((rc * w_T).iter()).copied());
        let v_Cc = rc * v_C;
        let vel_rel = vel - Vector6::new(v_Cc.x, v_Cc.y, v_Cc.z, 0.0, 0.0, 0.0);
        // 3. selection, eq. (16)-(18), triggered by the C.y force (low-passed)
        let f_trig = match (self.trigger, c.selection.filter_hz > 0.0) {
            (Some(prev), true) => prev + (F_C[1] - prev) * self.trigger_gain,
            _ => F_C[1],
        };
        self.trigger = Some(f_trig);
        let s_y = release_gain
            * selection(
                f_trig,
                c.selection.f_ref1_n,
                c.selection.f_ref2_n,
                c.selection.alpha_per_n,
            );
        if s_y > 0.0 && !self.engaged {
            self.engaged = true;
            self.x_rel = Vector6::zeros();
        }
        if self.engaged {
            self.x_rel += vel_rel * self.dt;
        }
        // 4. the laws, per C axis
        let g = &c.position;
        let fg = &c.force;
        let ig = &c.impedance;
        let mut a = Vector6::zeros();
        let mut s_diag = [0.0; 6];
        for i in 0..6 {
            let lin = i < 3;
            let (p_gain, d_gain) = if lin { (g.p_l, g.d_l) } else { (g.p_o, g.d_o) };
            // eq. (19)/(20): PD towards the desired pose (ẍ_d = ω̇_d = 0, ẋ_d = ω_d = 0)
            let mut a_p = d_gain * (-vel[i]) + p_gain * e[i];
            if self.laws[i] == Law::Position && c.position_ki > 0.0 {
                self.pos_int[i] += e[i] * self.dt;
                a_p += c.position_ki * self.pos_int[i];
            }
            let s_i = if self.laws[i] == Law::Position {
                0.0
            } else {
                s_y
            };
            s_diag[i] = s_i;
            let a_f = match self.laws[i] {
                _ if hold_laws => self.a_f_last[i],
                Law::Position => 0.0,
                Law::Force => {
                    // eq. (23): x_c = P_fp⁻¹(P_f(f_d - f) + P_I ∫(f_d - f)); eq. (22)
                    let h_d = if i == 1 { -c.f_d_n } else { 0.0 };
                    let ef = h_d - h[i];
                    self.force_int[i] += s_i * ef * self.dt;
                    let x_c = (fg.p_f * ef + fg.p_i * self.force_int[i]) / fg.p_fp;
                    -fg.d_f * vel_rel[i] + fg.p_fp * (x_c - self.x_rel[i])
                }
                Law::Impedance => {
                    // eq. (24): ẍ_d + M⁻¹(D(ẋ_d - ẋ) + P(x_d - x) - f)
                    let (mi, di, pi) = if lin {
                        (ig.m_li, ig.d_li, ig.p_li)
                    } else {
                        (ig.m_oi, ig.d_oi, ig.p_oi)
                    };
                    (di * (-vel[i]) + pi * e[i] - h[i]) / mi
                }
            };
            if !hold_laws {
                self.a_f_last[i] = a_f;
            }
            a[i] = (1.0 - s_i) * a_p + s_i * a_f;
        }
        // back to W: a_W = diag(R_WC, R_WC) a_C
        let al = R_WC * a.fixed_rows::<3>(0);
        let ao = R_WC * a.fixed_rows::<3>(3);
        let mut a_W = Vector6::new(al.x, al.y, al.z, ao.x, ao.y, ao.z);
        // optional disturbance observer (not in the paper): the model predicts ẍ = a_cmd, so
        // (ẋ_k - ẋ_{k-1})/T - a_cmd,k-1 is the residual of eq. (9) on the mismatched model
        if c.dob_hz > 0.0 {
            if let Some(prev) = self.prev_twist {
                let r = (twist - prev) / self.dt - self.prev_a_cmd;
                self.dob += (r - self.dob) * self.dob_gain;
            }
            self.prev_twist = Some(twist);
            a_W -= self.dob;
            self.prev_a_cmd = a_W;
        }
        // 5. eq. (13), damped least squares near singularities (the condition number from
        // an SVD every 50th update: J changes little in 50 ms, at the placement's joint
        // speeds of at most a few mrad, and one SVD costs about half an update)
        let rhs = a_W - jdqd;
        if self.updates % 50 == 0 {
            let sv = J.singular_values();
            self.cond = sv.max() / sv.min().max(1e-300);
        }
        self.updates += 1;
        let cond = self.cond;
        let damped = cond > c.cond_max;
        let u = if damped {
            let l2 = c.damping_lambda * c.damping_lambda;
            let jjt = J * J.transpose() + Matrix6::identity() * l2;
            J.transpose() * solve6(&jjt, &rhs).unwrap_or_else(Vector6::zeros)
        } else {
            solve6(&J, &rhs).unwrap_or_else(Vector6::zeros)
        };
        // 6. eq. (9) with the model's D̂, Ĉq̇ + φ̂ (RNEA with q̈ = 0), F̂_v q̇, and -Jᵀ F
        self.model.friction(qd, &mut self.fric);
        let F_W = Vector6::new(f_W.x, f_W.y, f_W.z, t_T.x, t_T.y, t_T.z);
        let tau6 = D6 * u - J.transpose() * F_W;
        let mut saturated = false;
        let mut tau = [0.0; 7];
        for k in 0..6 {
            let j = &self.model.joints[k + 1];
            let t = tau6[k] + self.bias[k + 1] + self.fric[k + 1];
            if t.abs() > j.effort {
                saturated = true;
            }
            tau[k + 1] = if c.saturate_efforts {
                t.clamp(-j.effort, j.effort)
            } else {
                t
            };
        }
        self.status = ControlStatus {
            tau,
            s: s_diag,
            cond,
            damped,
            saturated,
            p_WT: p_T,
            R_WT: x_wt.rot,
            wrench_C: [F_C[0], F_C[1], F_C[2], F_C[3], F_C[4], F_C[5]],
            a_C: [a[0], a[1], a[2], a[3], a[4], a[5]],
            ft_held: held,
            ft_fallback: matches!(self.release, Some((_, true))),
        };
        &self.status
    }
}

/// The constraint frame C (paper Fig. 7): origin at the midpoint of the acting tips, y along
/// the thrust (W.y), x radial through the midpoint, z = x × y. Without tips, C sits at the
/// segment with x radial through it.
pub fn constraint_frame(tips_W: &[V3], p_T: &V3) -> (V3, Matrix3<Real>) {
    let p = if tips_W.is_empty() {
        *p_T
    } else {
        tips_W.iter().fold(V3::zeros(), |s, t| s + t) / tips_W.len() as Real
    };
    let y = V3::y();
    let mut x = V3::new(p.x, 0.0, p.z);
    if x.norm() < 1e-9 {
        x = V3::z();
    }
    x.normalize_mut();
    let z = x.cross(&y);
    (p, Matrix3::from_columns(&[x, y, z]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// `solve6` against nalgebra's LU on random and badly scaled 6×6 systems: the residual
    /// `|A x - b|` within 1e-9 of `|A| |x|` (round-off of partial pivoting at these
    /// condition numbers, below 1e6), and `None` exactly when a row is zero.
    #[test]
    fn solve6_matches_lu_and_reports_a_singular_matrix() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for k in 0..500 {
            let mut a = Matrix6::from_fn(|_, _| rng.random_range(-1.0..1.0));
            if k % 5 == 0 {
                // rows of the erector's J differ by 10³ (m/rad against rad/rad)
                for c in 0..6 {
                    a[(0, c)] *= 1e3;
                }
            }
            let b = Vector6::from_fn(|_, _| rng.random_range(-10.0..10.0));
            let x = solve6(&a, &b).expect("a random matrix is regular");
            let y = a.lu().solve(&b).unwrap();
            let scale = a.abs().max() * x.abs().max();
            assert!((a * x - b).abs().max() < 1e-9 * scale, "residual, draw {k}");
            assert!(
                (x - y).abs().max() < 1e-6 * y.abs().max(),
                "vs LU, draw {k}"
            );
        }
        let mut a = Matrix6::<Real>::identity();
        a.row_mut(4).fill(0.0);
        assert!(solve6(&a, &Vector6::repeat(1.0)).is_none());
        assert!(a.lu().solve(&Vector6::repeat(1.0)).is_none());
    }
}
