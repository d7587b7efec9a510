//! The erector in rapier: a reduced-coordinate multibody built by our own loader from the
//! same validated URDF description the controller's model comes from.
//!
//! Links joined by fixed URDF joints, and by joints given in `locked` (the spine rotation
//! `q0` of a placement), are merged into one rapier body, as the model merges them; the body
//! carries the URDF inertials of its links (full tensors, `<inertial><origin rpy>` applied)
//! as its mass properties and zero-density colliders from their `<collision>`. The root link
//! is a fixed body at W. [`Multibody::new_with`] can instead make every link its own body with
//! fixed multibody joints (the reference the merged loader is tested against). Joint
//! torques are applied as equal and opposite body torques (revolute) or forces at one point
//! (prismatic): rapier has no generalized-force API.

use super::loader;
use super::world::World;
use crate::model::{Iso, JointKind, RobotModel};
use crate::Real;
use nalgebra::{Isometry3, Vector3};
use rapier3d_f64::math::Vector;
use rapier3d_f64::prelude::*;

/// A movable joint of the plant, in the order of [`RobotModel::joints`].
#[derive(Debug, Clone)]
pub(super) struct PlantJoint {
    pub(super) kind: JointKind,
    pub(super) child: RigidBodyHandle,
    pub(super) parent: RigidBodyHandle,
    /// Joint axis in the child link frame.
    pub(super) axis: Vector3<Real>,
    /// `None` if locked (built as a fixed joint).
    pub(super) link_id: Option<usize>,
    pub(super) locked_value: Real,
}

/// The erector in rapier, with the world it lives in.
pub struct Multibody {
    pub(super) world: World,
    /// Rapier body of every URDF link (description order; links merged into a body share
    /// its handle) and the link frame's placement in that body.
    pub link_bodies: Vec<RigidBodyHandle>,
    pub link_offsets: Vec<Iso>,
    /// Every rapier body of the robot, once.
    bodies: Vec<RigidBodyHandle>,
    joints: Vec<PlantJoint>,
    multibody: MultibodyJointHandle,
    /// Keep rapier's joint-limit constraints only for joints near their limits (see
    /// [`Multibody::activate_limits`]); `false` leaves every limit on, as built. Default true.
    pub limit_active_set: bool,
    /// Commanded joint efforts (model joint order), applied at every step until changed.
    tau: Vec<Real>,
}

impl Multibody {
    /// Builds the multibody from the validated description of `model` (with its URDF
    /// `<collision>` shapes as colliders if `colliders`). `locked` lists `(model joint index,
    /// value)` pairs held at their value. Links on fixed (and locked) joints are merged into
    /// their parent's body, as the model does: see [`Multibody::new_with`].
    pub fn new(
        model: &RobotModel,
        colliders: bool,
        locked: &[(usize, Real)],
        dt: Real,
    ) -> Multibody {
        Multibody::new_with(model, colliders, locked, dt, true)
    }

    /// As [`Multibody::new`]; `merge = false` makes every URDF link its own rapier body,
    /// joined to its parent by a fixed multibody joint where the URDF joint is fixed or locked
    /// (the loader's reference: the merged plant must move as this one does, tested). Merging
    /// takes the paper erector's multibody from 10 links to 7: rapier's mass matrix, its
    /// Jacobians and forward kinematics cost per link.
    pub fn new_with(
        model: &RobotModel,
        colliders: bool,
        locked: &[(usize, Real)],
        dt: Real,
        merge: bool,
    ) -> Multibody {
        let plan = loader::MergePlan::new(model, locked, merge);
        let mut world = World::new(dt);
        let (link_bodies, bodies) = loader::insert_bodies(&mut world, &model.description, &plan);
        if colliders {
            loader::insert_colliders(&mut world, &model.description, &plan, &link_bodies);
        }
        let (mut joints, multibody) = loader::insert_joints(&mut world, model, &plan, &link_bodies);
        assert_eq!(
            joints.len(),
            model.nq(),
            "plant and model disagree on the movable joints"
        );
        loader::set_up_multibody(&mut world, multibody, &mut joints, model);
        let mut plant = Multibody {
            world,
            link_bodies,
            link_offsets: plan.x_in,
            bodies,
            joints,
            multibody,
            limit_active_set: true,
            tau: vec![0.0; model.nq()],
        };
        plant.refresh_mass_properties();
        plant
    }

    /// The engine settings of a scenario (solver, penetration, contact softness).
    pub fn configure(&mut self, sim: &crate::scenario::Sim) {
        self.world.configure(sim);
    }

    /// Gravity (m/s², W); default `(0, 0, -9.81)`.
    pub fn set_gravity(&mut self, g: Vector3<Real>) {
        self.world.gravity = Vector::new(g.x, g.y, g.z);
    }

    /// Rapier bodies in the world (the robot's and any other).
    pub fn body_count(&self) -> usize {
        self.world.bodies.len()
    }

    pub fn dt(&self) -> Real {
        self.world.params.dt
    }

    /// Mass properties and `world_com` become valid only after a step: take one of dt = 0.
    pub fn refresh_mass_properties(&mut self) {
        let dt = self.world.params.dt;
        self.world.params.dt = 0.0;
        self.world.step();
        self.world.params.dt = dt;
    }

    pub fn nq(&self) -> usize {
        self.joints.len()
    }

    /// Sets the configuration and velocities of the movable joints (model order; values of
    /// locked joints are ignored) and updates every body pose.
    pub fn set_state(&mut self, q: &[Real], qd: &[Real]) {
        let mut dq = vec![0.0; self.ndofs()];
        let cur = self.q();
        let (mb, _) = self.world.multibody_joints.get_mut(self.multibody).unwrap();
        for (k, pj) in self.joints.iter().enumerate() {
            if let Some(id) = pj.link_id {
                let dof = mb.link(id).unwrap().assembly_id();
                dq[dof] = q[k] - cur[k];
                mb.generalized_velocity_mut()[dof] = qd[k];
            }
        }
        mb.apply_displacements(&dq);
        mb.forward_kinematics(&self.world.bodies, false);
        mb.update_rigid_bodies(&mut self.world.bodies, true);
        self.refresh_mass_properties();
    }

    fn ndofs(&self) -> usize {
        self.world
            .multibody_joints
            .get(self.multibody)
            .unwrap()
            .0
            .ndofs()
    }

    /// Joint positions (model order; locked joints report their value).
    pub fn q(&self) -> Vec<Real> {
        let mut out = vec![0.0; self.nq()];
        self.q_into(&mut out);
        out
    }

    pub fn q_into(&self, out: &mut [Real]) {
        let (mb, _) = self.world.multibody_joints.get(self.multibody).unwrap();
        for (k, pj) in self.joints.iter().enumerate() {
            out[k] = match pj.link_id {
                None => pj.locked_value,
                Some(id) => {
                    let c = mb.link(id).unwrap().joint().coords();
                    if pj.kind == JointKind::Revolute {
                        c[3]
                    } else {
                        c[0]
                    }
                }
            };
        }
    }

    /// Joint velocities (model order; 0 for locked joints).
    pub fn qd(&self) -> Vec<Real> {
        let mut out = vec![0.0; self.nq()];
        self.qd_into(&mut out);
        out
    }

    pub fn qd_into(&self, out: &mut [Real]) {
        let (mb, _) = self.world.multibody_joints.get(self.multibody).unwrap();
        let v = mb.generalized_velocity();
        for (k, pj) in self.joints.iter().enumerate() {
            out[k] = match pj.link_id {
                None => 0.0,
                Some(id) => v[mb.link(id).unwrap().assembly_id()],
            };
        }
    }

    /// Commands joint efforts (N m or N, model order), held until the next call.
    pub fn set_torques(&mut self, tau: &[Real]) {
        self.tau.copy_from_slice(tau);
    }

    /// World pose of URDF link `l` (description index).
    pub fn link_pose(&self, l: usize) -> Isometry3<Real> {
        let x: Isometry3<Real> = (*self.world.bodies[self.link_bodies[l]].position()).into();
        x * self.link_offsets[l]
    }

    /// Applies the commanded efforts as body forces (reset first: rapier keeps user forces).
    pub fn apply_torques(&mut self) {
        for h in &self.bodies {
            let b = &mut self.world.bodies[*h];
            b.reset_forces(false);
            b.reset_torques(false);
        }
        for (k, pj) in self.joints.iter().enumerate() {
            if pj.link_id.is_none() || self.tau[k] == 0.0 {
                continue;
            }
            let x: Isometry3<Real> = (*self.world.bodies[pj.child].position()).into();
            let a = x.rotation * pj.axis * self.tau[k];
            let a = Vector::new(a.x, a.y, a.z);
            match pj.kind {
                JointKind::Revolute => {
                    self.world.bodies[pj.child].add_torque(a, false);
                    self.world.bodies[pj.parent].add_torque(-a, false);
                }
                _ => {
                    let p = x.translation.vector;
                    let p = Vector::new(p.x, p.y, p.z);
                    self.world.bodies[pj.child].add_force_at_point(a, p, false);
                    self.world.bodies[pj.parent].add_force_at_point(-a, p, false);
                }
            }
        }
        self.activate_limits();
    }

    /// Rapier builds a limit constraint for every limited joint at every step (each with a
    /// solve of the mass matrix), with zero impulse bounds unless the joint is past the
    /// limit where rapier evaluates it (within the step: a joint that crosses its limit
    /// during a step is already held in that step). Only joints within a margin of a limit
    /// keep their limit axis here, the margin being 10 mm (or mrad) plus four steps of
    /// their current motion: the constraints that can act are the same, the others are
    /// not built (bit for bit the same motion, tested on a joint driven into its limit and
    /// on the paper run's trace). Called by [`Multibody::apply_torques`].
    pub fn activate_limits(&mut self) {
        if !self.limit_active_set {
            return;
        }
        let dt = self.world.params.dt;
        let (mb, _) = self.world.multibody_joints.get_mut(self.multibody).unwrap();
        for pj in &self.joints {
            let Some(id) = pj.link_id else { continue };
            let axis = if pj.kind == JointKind::Revolute {
                JointAxis::AngX
            } else {
                JointAxis::LinX
            };
            let i = axis as usize;
            let joint = &mut mb.link_mut(id).unwrap().joint;
            let lim = joint.data.limits[i];
            if lim.min == -Real::MAX && lim.max == Real::MAX {
                continue; // never limited (continuous, or no finite URDF limits)
            }
            let c = joint.coords()[i];
            let v = mb.generalized_velocity()[mb.link(id).unwrap().assembly_id()];
            let margin = 0.01 + 4.0 * v.abs() * dt;
            let joint = &mut mb.link_mut(id).unwrap().joint;
            let mask: JointAxesMask = axis.into();
            if c < lim.min + margin || c > lim.max - margin {
                joint.data.limit_axes.insert(mask);
            } else {
                joint.data.limit_axes.remove(mask);
            }
        }
    }

    /// One engine step of `dt` with the commanded efforts.
    pub fn step(&mut self) {
        self.apply_torques();
        self.world.step();
    }
}

impl Multibody {
    /// Viscous damping per movable joint as the engine has it (model order; 0 if locked).
    pub fn damping(&self) -> Vec<Real> {
        let (mb, _) = self.world.multibody_joints.get(self.multibody).unwrap();
        self.joints
            .iter()
            .map(|pj| {
                pj.link_id
                    .map(|id| mb.damping()[mb.link(id).unwrap().assembly_id()])
                    .unwrap_or(0.0)
            })
            .collect()
    }

    /// Overrides the engine's viscous damping (model order; locked joints ignored).
    pub fn set_damping(&mut self, d: &[Real]) {
        let (mb, _) = self.world.multibody_joints.get_mut(self.multibody).unwrap();
        for (k, pj) in self.joints.iter().enumerate() {
            if let Some(id) = pj.link_id {
                let dof = mb.link(id).unwrap().assembly_id();
                mb.damping_mut()[dof] = d[k];
            }
        }
    }
}
