//! The flange F/T sensor's truth: the wrench the payload below the sensor link transmits
//! through it, from the payload's Newton-Euler equations with the engine's motion (the
//! payload is merged into the wrist's rapier body, so no joint force exists to read).
//!
//! Over one engine step the payload's momentum changes by what acts on it: contacts,
//! gravity and the flange. With `a` and `α` from the step's velocity change (what the
//! engine's symplectic Euler integrated; the velocities from the multibody's joint rates
//! through the URDF's kinematics: the rigid bodies' own velocities lag the joint rates by a
//! step, which made the compensated loop unstable), the wrench it exerts on the sensor is
//! `F = F_c + m g − m a`, `τ_o = τ_c,o + (c − o) × (m g − m a) − (I α + ω × I ω)`.
use super::multibody::Multibody;
use crate::dynamics::{jacobian, kinematics, payload, DynData};
use crate::model::{Body, RobotModel};
use crate::Real;
use nalgebra::{Matrix3, Vector3};

type V3 = Vector3<Real>;

/// The payload below the flange and its motion over the last step.
#[derive(Debug, Clone)]
pub struct Flange {
    /// The sensor's frame in `model` (the truth's description).
    frame: usize,
    model: RobotModel,
    data: DynData,
    q: Vec<Real>,
    qd: Vec<Real>,
    mass: Real,
    /// COM and inertia about it, in the sensor link's frame.
    com_L: V3,
    inertia_L: Matrix3<Real>,
    /// The payload COM's velocity and the angular velocity (W) after the previous step.
    prev: Option<(V3, V3)>,
    /// Over the last step: COM acceleration and angular acceleration (W).
    accel: V3,
    alpha: V3,
}

impl Flange {
    pub fn new(model: &RobotModel, frame: usize, payload: &Body) -> Flange {
        Flange {
            frame,
            data: DynData::new(model),
            q: vec![0.0; model.nq()],
            qd: vec![0.0; model.nq()],
            model: model.clone(),
            mass: payload.mass,
            com_L: payload.com,
            inertia_L: payload.inertia,
            prev: None,
            accel: V3::zeros(),
            alpha: V3::zeros(),
        }
    }

    /// The payload COM's velocity and the body's angular velocity now (W).
    fn velocity(&mut self, mb: &Multibody) -> (V3, V3) {
        mb.q_into(&mut self.q);
        mb.qd_into(&mut self.qd);
        let j = jacobian::frame_jacobian(&self.model, &mut self.data, &self.q, self.frame);
        let (mut v, mut w) = (V3::zeros(), V3::zeros());
        for (k, qd) in self.qd.iter().enumerate() {
            v += j.fixed_view::<3, 1>(0, k) * *qd;
            w += j.fixed_view::<3, 1>(3, k) * *qd;
        }
        let x = kinematics::frame_pose(&self.model, &self.data, self.frame);
        (v + w.cross(&(x.rot * self.com_L)), w)
    }

    /// After an engine step of `dt`: the accelerations over it.
    pub fn update(&mut self, mb: &Multibody, dt: Real) {
        let (v, w) = self.velocity(mb);
        if let Some((pv, pw)) = self.prev {
            self.accel = (v - pv) / dt;
            self.alpha = (w - pw) / dt;
        }
        self.prev = Some((v, w));
    }

    /// The wrench transmitted to the sensor about `o` (W), given the contact wrench on the
    /// payload about `o` and gravity `g`; the pose from the same kinematics as the velocities
    /// (the state after the last step).
    pub fn wrench_about(&self, o: &V3, contact: (V3, V3), g: &V3) -> (V3, V3) {
        let x = kinematics::frame_pose(&self.model, &self.data, self.frame);
        let c = x.pos + x.rot * self.com_L;
        let i_w = x.rot * self.inertia_L * x.rot.transpose();
        let omega = self.prev.map_or(V3::zeros(), |(_, w)| w);
        let (f, t) = payload::transmitted_wrench(
            self.mass,
            &c,
            o,
            &i_w,
            &self.accel,
            &self.alpha,
            &omega,
            g,
        );
        (contact.0 + f, contact.1 + t)
    }
}
