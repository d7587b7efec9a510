//! The hybrid position/force/impedance controller of the paper (§3), on the controller's own,
//! mismatched [`RobotModel`] (Drake style: "the model of the plant for control").
//!
//! Control law, per update ([`Controller::update`], each stage a call):
//! 1. model terms: pose `X_WT`, Jacobian `J` (eq. 11), `J̇q̇` (eq. 12), `D̂`, `Ĉq̇ + φ̂` of
//!    the segment frame T over the free joints (locked ones, q0 of a placement, excluded);
//! 2. the F/T reading supervised ([`supervision`]), moved to T and into the constraint frame
//!    C, which the cylinders' strokes and their geometry place (paper Fig. 7: origin at the
//!    acting tips' midpoint, y = thrust, x radial, z = x × y);
//! 3. the contact supervised: a lost contact or an F/T timeout starts a release;
//! 4. the selection `S_i` of every force/impedance axis from the C.y force, eq. (16)-(18)
//!    ([`selection`]);
//! 5. per C axis ([`laws`]): position PD eq. (19)-(20), force PI with inner PD
//!    eq. (22)-(23), or impedance eq. (24); blended `a = (I - S) a_p + S a_f` (eq. 14, 21);
//! 6. the optional disturbance observer ([`observer`], not in the paper);
//! 7. feedback linearization ([`linearization`]): eq. (13) `u = J⁻¹(a - J̇q̇)` (damped least
//!    squares when `J` is ill-conditioned, flagged) and eq. (9) `τ = D̂u + Ĉq̇ + F̂_v q̇ + φ̂ + Jᵀf`,
//!    the paper's `f` being minus the sensed wrench; efforts clamped to the URDF limits.
//!
//! Before a placement, a free-space travel ([`travel`], issue 18) may give the efforts
//! (its joint move) or the position law's desired pose and feed-forward (its lift).
//!
//! Inputs: [`Measurements`] only (encoders, F/T, cylinder strokes) and, at build time, the
//! cylinders' geometry. Output: joint efforts (zero on locked joints). The sensor reads the
//! wrench `F` of the environment on the segment; the laws use `h = -F` and `h_d = -f_d` along
//! C.y, so `f_d = 500 N` means "the sensor reads +500 N along C.y". The force law's position
//! is the segment's displacement relative to the tips since the force axis engaged (bumpless
//! transfer; the tips move with C).
mod axes;
pub mod builtin;
mod io;
pub mod laws;
pub mod linearization;
pub mod momentum;
pub mod observer;
pub mod payload;
pub mod redundant;
pub mod selection;
pub mod supervision;
mod terms;
use terms::Terms;
pub mod trajectory;
pub mod travel;

pub use builtin::{builtin, simulation};
pub use io::{ControlStatus, ControllerSetup, CylinderGeometry};
pub use payload::PayloadSetup;
pub use selection::selection;

use crate::dynamics::DynData;
use crate::model::RobotModel;
use crate::scenario::{self, Law};
use crate::sensor::Measurements;
use crate::Real;
use laws::AxisState;
use nalgebra::{Matrix3, UnitQuaternion, Vector3, Vector6};
use observer::DisturbanceObserver;
use selection::Trigger;
use supervision::{ContactSupervisor, FtSupervisor, Release};

type V3 = Vector3<Real>;

/// The sensed wrench at one update, moved to T.
struct Sensed {
    /// Force in W and torque about the control point F (W): T, or the leading face centre.
    f_W: V3,
    t_F: V3,
    /// The same in C, `[f; τ]`.
    F_C: Vector6<Real>,
    held: bool,
}

pub struct HybridController {
    model: RobotModel,
    data: DynData,
    cfg: scenario::Controller,
    laws: [Law; 6],
    setup: ControllerSetup,
    /// The six free joints, in order (the first six when more are free: then `redundant`
    /// carries every one and these are not used for the efforts).
    free: [usize; 6],
    /// More than six free joints: the terms over all of them and the null-space posture.
    redundant: Option<redundant::Redundant>,
    dt: Real,
    /// The hold pose (the start pose as estimated at the first update; re-set by a release).
    p_d: Option<(V3, UnitQuaternion<Real>)>,
    axes: [AxisState; 6],
    engaged: bool,
    prev_c: Option<V3>,
    trigger: Trigger,
    ft: FtSupervisor,
    payload: Option<payload::PayloadCompensation>,
    contact: ContactSupervisor,
    dob: Option<DisturbanceObserver>,
    tips_W: Vec<V3>,
    /// The control point F in T (zero: the segment's centre of gravity, as the paper).
    control_offset_T: V3,
    /// The tips acting at this sample (eq. 7-8), scratch.
    acting_W: Vec<V3>,
    fric: Vec<Real>,
    /// The momentum observer's wrench estimate (issue 16), every update.
    sensorless: momentum::Sensorless,
    tau: Vec<Real>,
    /// Free-space travel before the placement (issue 18), its joint-law scratch, and the
    /// position law's feed-forward `([v; ω], [a; α])` in W while it moves.
    travel: Option<travel::Travel>,
    u_joint: Vec<Real>,
    ff_W: Option<(Vector6<Real>, Vector6<Real>)>,
    /// The alignment sensor's step and roll, low-passed (issue 18), and their last values.
    align: Option<([Trigger; 2], Option<(Real, Real)>)>,
    updates: u64,
    cond: Real,
    pub status: ControlStatus,
}

impl HybridController {
    pub fn new(model: RobotModel, cfg: &scenario::Controller, setup: ControllerSetup) -> Self {
        let n = model.nq();
        let free: Vec<usize> = (0..n).filter(|k| !setup.locked.contains(k)).collect();
        assert!(
            free.len() >= 6,
            "the controller needs six free joints (checked at setup)"
        );
        let redundant = (free.len() > 6).then(|| redundant::Redundant::new(free.clone()));
        let free: [usize; 6] = std::array::from_fn(|k| free[k]);
        let mut data = DynData::new(&model);
        // the CRBA may skip the rows and columns of leading locked joints: never used
        data.locked_leading = (0..n).take_while(|k| setup.locked.contains(k)).count();
        // the control point F in T
        let control_offset_T = match cfg.control_point {
            scenario::ControlPoint::Cog => V3::zeros(),
            scenario::ControlPoint::LeadingFace => setup.sector.face_centre(setup.sector.w / 2.0),
        };
        let l = &cfg.laws;
        HybridController {
            data,
            cfg: cfg.clone(),
            laws: [l.x, l.y, l.z, l.rx, l.ry, l.rz],
            free,
            redundant,
            dt: 1.0 / cfg.rate_hz,
            p_d: None,
            axes: [AxisState::default(); 6],
            engaged: false,
            prev_c: None,
            trigger: Trigger::new(cfg.selection.filter_hz, cfg.rate_hz),
            ft: FtSupervisor::default(),
            payload: setup
                .payload
                .clone()
                .map(|p| payload::PayloadCompensation::new(p, 1.0 / cfg.rate_hz)),
            contact: ContactSupervisor::default(),
            dob: (cfg.dob_hz > 0.0).then(|| DisturbanceObserver::new(cfg.dob_hz, cfg.rate_hz)),
            tips_W: vec![V3::zeros(); setup.cylinders.p0_W.len()],
            control_offset_T,
            acting_W: Vec::with_capacity(setup.cylinders.p0_W.len()),
            fric: vec![0.0; n],
            sensorless: momentum::Sensorless::new(
                &cfg.observer,
                setup.coulomb_model.clone(),
                setup.coulomb_velocity,
            ),
            tau: vec![0.0; n],
            travel: (setup.travel.as_ref())
                .map(|t| travel::Travel::new(t, &model, setup.segment_frame, &control_offset_T)),
            u_joint: vec![0.0; n],
            ff_W: None,
            align: (cfg.alignment_hz > 0.0).then(|| {
                let f = || Trigger::new(cfg.alignment_hz, cfg.rate_hz);
                ([f(), f()], None)
            }),
            updates: 0,
            cond: 1.0,
            status: ControlStatus::default(),
            setup,
            model,
        }
    }

    pub fn model(&self) -> &RobotModel {
        &self.model
    }

    /// The joint efforts of the last update (every joint; zero on locked ones).
    pub fn tau(&self) -> &[Real] {
        &self.tau
    }

    /// One controller update: the stages of the module header, in order.
    pub fn update(&mut self, m: &Measurements) -> &ControlStatus {
        let terms = self.model_terms(&m.q, &m.qd);
        let joint_phase = self.travel_phase(&terms);
        if let Some((lp, v)) = &mut self.align {
            let r = (m.step_radial_m, m.step_roll_rad);
            if r.0.is_finite() && r.1.is_finite() {
                *v = Some((lp[0].update(r.0), lp[1].update(r.1)));
            }
        }
        let (p_C, R_WC) = self.constraint_frame(&m.strokes, &terms);
        self.observe(m, &terms);
        let (sensed, raw_S, comp_S) = self.sense_wrench(m, &terms, &R_WC);
        let (hold_laws, gain) = self.supervise(&sensed, &terms);
        let s_y = gain * self.select(sensed.F_C[1]);
        let (a_C, s) = self.laws(&terms, &sensed, p_C, &R_WC, s_y, hold_laws);
        let a_W = self.task_command(&a_C, &R_WC, &terms.twist);
        let (mut damped, mut saturated) = self.linearize(&terms, &sensed, &a_W);
        if joint_phase {
            (damped, saturated) = (false, self.joint_law(m));
        }
        self.updates += 1;
        let F = &sensed.F_C;
        self.status = ControlStatus {
            s,
            cond: self.cond,
            damped,
            saturated,
            estimate: crate::sim::Estimate {
                p_WT: terms.p_T,
                R_WT: terms.R_WT,
                R_WC,
                p_WF: terms.p_F,
                wrench_C: [F[0], F[1], F[2], F[3], F[4], F[5]],
                raw_S,
                comp_S,
                est_C: self.estimate_C(&R_WC),
            },
            a_C: [a_C[0], a_C[1], a_C[2], a_C[3], a_C[4], a_C[5]],
            ft_held: sensed.held,
            ft_fallback: self.contact.fallback(),
            p_WC: p_C,
            tips_acting: self.acting_W.len(),
            est_outside: self.sensorless.last.outside,
        };
        &self.status
    }

    /// Stage 3: contact and F/T supervision. Returns (the laws' outputs held, the release's
    /// gain on S).
    fn supervise(&mut self, w: &Sensed, x: &Terms) -> (bool, Real) {
        let c = &self.cfg;
        let lost = self
            .contact
            .observe(self.engaged, w.held, w.F_C[1], c, self.dt);
        let timed_out = self.ft.timed_out(self.dt, c.ft_timeout_s);
        if let Some(fallback) = self.contact.begins(timed_out, self.dt, c.contact_loss_s) {
            // hold the pose the segment has now (bumpless) on every axis, fade S out
            self.contact.release = Some(Release {
                since: self.updates,
                fallback,
            });
            self.p_d = Some((x.p_F, x.q_T));
            for a in &mut self.axes {
                a.pos_int = 0.0;
            }
        }
        self.p_d.get_or_insert((x.p_F, x.q_T));
        let (gain, ended) = self.contact.gain(self.updates, self.dt, c);
        if ended {
            // a completed contact release: the selection starts afresh
            self.engaged = false;
            self.trigger.reset();
            for a in &mut self.axes {
                a.force_int = 0.0;
            }
        }
        (self.contact.holds_laws(lost), gain)
    }

    /// Stage 4: eq. (16)-(18) on the filtered C.y force.
    fn select(&mut self, f_cy: Real) -> Real {
        let f = self.trigger.update(f_cy);
        let s = &self.cfg.selection;
        selection(f, s.f_ref1_n, s.f_ref2_n, s.alpha_per_n)
    }

    /// Stage 6: the command in W, `a_W = diag(R_WC, R_WC) a_C`, less the observer's estimate.
    fn task_command(
        &mut self,
        a: &Vector6<Real>,
        R_WC: &Matrix3<Real>,
        twist: &Vector6<Real>,
    ) -> Vector6<Real> {
        let al = R_WC * a.fixed_rows::<3>(0);
        let ao = R_WC * a.fixed_rows::<3>(3);
        let mut a_W = Vector6::new(al.x, al.y, al.z, ao.x, ao.y, ao.z);
        if let Some(o) = &mut self.dob {
            o.apply(twist, &mut a_W, self.dt);
        }
        a_W
    }
}
