//! Free-space travel before a placement (issue 18; the paper's mode 1, which a single
//! placement never leaves at rest): a joint move from the start to the approach posture
//! (minimum jerk, within each joint's speed limit and one acceleration limit), on the model's
//! computed torque `τ = D̂(q̈_d + 3ω ė + 3ω² e + ω³∫e) + Ĉq̇ + φ̂ + F̂_v q̇`, `e = q_d − q`
//! (eq. (9) with the joints as the task, a PID with its three poles at −ω: the integral takes
//! out the model's gravity error, which left 10-17 mm of sag; the segment round the ring is
//! a rotation no straight task-space path can follow); then a straight task-space move of the control point (the radial lift
//! into the slot) on the position law eq. (19)-(20) with its feed-forward `ẍ_d`, `ẋ_d`; then
//! the hold.
use super::trajectory::{JointMove, Limits, Move};
use crate::model::RobotModel;
use crate::scenario;
use crate::Real;
use nalgebra::{Matrix3, UnitQuaternion, Vector3, Vector6};

type V3 = Vector3<Real>;

/// What the controller is told of the travel at build time.
#[derive(Debug, Clone)]
pub struct TravelSetup {
    pub cfg: scenario::Travel,
    /// Every joint at the start.
    pub q_start: Vec<Real>,
}

impl TravelSetup {
    fn joint_move(&self, m: &RobotModel) -> JointMove {
        let speed: Vec<Real> = (m.joints.iter())
            .map(|j| self.cfg.speed_fraction * j.velocity)
            .collect();
        let c = &self.cfg;
        JointMove::new(
            c.start_s,
            &self.q_start,
            &c.q_goal,
            &speed,
            c.joint_acceleration,
        )
    }

    fn limits(&self) -> Limits {
        Limits {
            speed_m_s: self.cfg.task_speed_m_s,
            acceleration_m_s2: self.cfg.task_acceleration_m_s2,
            rate_rad_s: 1.0,
            angular_acceleration_rad_s2: 1.0,
        }
    }

    /// When the travel ends (s): the joint move, then the lift.
    pub fn end_s(&self, m: &RobotModel) -> Real {
        let lift = V3::from(self.cfg.lift_W_m);
        let q = UnitQuaternion::identity();
        let jm = self.joint_move(m);
        Move::new(jm.t_end(), V3::zeros(), q, lift, q, &self.limits()).t_end()
    }
}

/// The travel in progress.
#[derive(Debug, Clone)]
pub struct Travel {
    joint: JointMove,
    /// `∫(q_d − q) dt` of the joint law, per joint.
    integral: Vec<Real>,
    omega: Real,
    lift: V3,
    lim: Limits,
    task: Option<Move>,
    /// Where the model puts the control point and T's orientation at the joint goal: the
    /// lift ends `lift` from there (the joint law's residual error does not carry over).
    goal: (V3, UnitQuaternion<Real>),
}

/// What the travel asks of one update.
pub enum Phase {
    /// The joint move: the efforts are the computed torque.
    Joint,
    /// The lift or the hold after it: the position law's desired pose and its feed-forward
    /// `[v; ω]`, `[a; α]` (W, of the control point).
    Task {
        p: V3,
        q: UnitQuaternion<Real>,
        vel: Vector6<Real>,
        acc: Vector6<Real>,
        /// The first update of the task phase (the posture and the observer restart).
        first: bool,
    },
}

impl Travel {
    /// The travel of `s` on the model `m`, whose segment frame is `frame` and control point
    /// `offset_T` from it.
    pub fn new(s: &TravelSetup, m: &RobotModel, frame: usize, offset_T: &V3) -> Travel {
        use crate::dynamics::{kinematics, DynData};
        use nalgebra::Rotation3;
        let mut d = DynData::new(m);
        kinematics::forward_kinematics(m, &mut d, &s.cfg.q_goal);
        let x = kinematics::frame_pose(m, &d, frame);
        let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(x.rot));
        Travel {
            integral: vec![0.0; m.nq()],
            joint: s.joint_move(m),
            omega: s.cfg.joint_omega_rad_s,
            lift: V3::from(s.cfg.lift_W_m),
            lim: s.limits(),
            task: None,
            goal: (x.pos + x.rot * offset_T, q),
        }
    }

    /// The phase at `t`; the lift starts from the pose `(p_F, q_T)` the segment has when the
    /// joint move ends (bumpless) and ends `lift` from the model's pose at the joint goal.
    pub fn phase(&mut self, t: Real, p_F: &V3, q_T: &UnitQuaternion<Real>) -> Phase {
        if t < self.joint.t_end() {
            return Phase::Joint;
        }
        let first = self.task.is_none();
        let (lim, lift, goal) = (self.lim, self.lift, self.goal);
        let mv = self
            .task
            .get_or_insert_with(|| Move::new(t, *p_F, *q_T, goal.0 + lift, goal.1, &lim));
        let d = mv.at(t);
        Phase::Task {
            p: d.p,
            q: d.q,
            vel: Vector6::new(d.v.x, d.v.y, d.v.z, d.w.x, d.w.y, d.w.z),
            acc: Vector6::new(d.a.x, d.a.y, d.a.z, d.alpha.x, d.alpha.y, d.alpha.z),
            first,
        }
    }

    /// The joint law's acceleration of joint `k` at `t` (measured `q`, `q̇`), its integral
    /// advanced by `dt`.
    pub fn joint_acceleration(&mut self, t: Real, k: usize, q: Real, qd: Real, dt: Real) -> Real {
        let (q_d, qd_d, qdd_d) = self.joint.at(t, k);
        let w = self.omega;
        self.integral[k] += (q_d - q) * dt;
        qdd_d + 3.0 * w * (qd_d - qd) + 3.0 * w * w * (q_d - q) + w * w * w * self.integral[k]
    }

    /// The joint acceleration the integral adds, joint `k` (handed to the task-space observer
    /// when the lift starts, so that the model's gravity error stays compensated).
    pub fn integral_acceleration(&self, k: usize) -> Real {
        self.omega.powi(3) * self.integral[k]
    }

    /// The joint move's goal (the posture the lift keeps in the null space).
    pub fn joint_goal(&self, k: usize) -> Real {
        self.joint.at(self.joint.t_end(), k).0
    }
}

/// `diag(R, R) v` for a 6-vector `[linear; angular]`.
pub(super) fn rot6(r: &Matrix3<Real>, v: &Vector6<Real>) -> Vector6<Real> {
    let (l, a) = (r * v.fixed_rows::<3>(0), r * v.fixed_rows::<3>(3));
    Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z)
}

impl super::HybridController {
    /// The travel's phase at this update: in the task phase it sets the desired pose and
    /// the feed-forward (restarting the observer and taking the posture at its first
    /// update). Returns whether the joint law gives the efforts.
    pub(super) fn travel_phase(&mut self, x: &super::Terms) -> bool {
        let Some(tr) = &mut self.travel else {
            return false;
        };
        let t = self.updates as Real * self.dt;
        match tr.phase(t, &x.p_F, &x.q_T) {
            Phase::Joint => true,
            Phase::Task {
                p,
                q,
                vel,
                acc,
                first,
            } => {
                if first {
                    if let Some(o) = &mut self.dob {
                        // restart, seeded with what the joint law's integral compensated:
                        // the task command less J u_i (the control point's share of it)
                        *o = super::observer::DisturbanceObserver::new(
                            self.cfg.dob_hz,
                            self.cfg.rate_hz,
                        );
                        let ui = |k: usize| tr.integral_acceleration(k);
                        o.estimate = match &self.redundant {
                            Some(r) => Vector6::from_fn(|row, _| {
                                -(0..r.free.len())
                                    .map(|c| r.j[(row, c)] * ui(r.free[c]))
                                    .sum::<Real>()
                            }),
                            None => Vector6::from_fn(|row, _| {
                                -(0..6)
                                    .map(|c| x.J[(row, c)] * ui(self.free[c]))
                                    .sum::<Real>()
                            }),
                        };
                    }
                    if let Some(r) = &mut self.redundant {
                        let goal: Vec<Real> = r.free.iter().map(|&k| tr.joint_goal(k)).collect();
                        r.set_posture(&goal);
                    }
                }
                self.p_d = Some((p, q));
                self.ff_W = Some((vel, acc));
                false
            }
        }
    }

    /// The travel's joint law (see the module header): computed torque on the model over the free
    /// joints, clamped as every effort. Returns whether any exceeded its limit.
    pub(super) fn joint_law(&mut self, m: &crate::sensor::Measurements) -> bool {
        let tr = self.travel.as_mut().expect("in the joint phase");
        let t = self.updates as Real * self.dt;
        let n = self.model.nq();
        for k in 0..n {
            self.u_joint[k] = if self.setup.locked.contains(&k) {
                0.0
            } else {
                tr.joint_acceleration(t, k, m.q[k], m.qd[k], self.dt)
            };
        }
        let d = &self.data.mass_matrix;
        let mut saturated = false;
        for k in 0..n {
            if self.setup.locked.contains(&k) {
                self.tau[k] = 0.0;
                continue;
            }
            let du: Real = (0..n).map(|c| d[(k, c)] * self.u_joint[c]).sum();
            let tau = du + self.data.tau[k] + self.fric[k];
            let limit = self.model.joints[k].effort;
            saturated |= tau.abs() > limit;
            self.tau[k] = if self.cfg.saturate_efforts {
                tau.clamp(-limit, limit)
            } else {
                tau
            };
        }
        saturated
    }
}
