//! The truth: a rapier3d-f64 reduced-coordinate multibody built by our own loader from the
//! same validated URDF description the controller's model comes from.
//!
//! Links joined by fixed URDF joints, and by joints given in `locked` (the spine rotation
//! `q0` of a placement), are merged into one rapier body, as the model merges them; the body
//! carries the URDF inertials of its links (full tensors, `<inertial><origin rpy>` applied)
//! as its mass properties and zero-density colliders from their `<collision>`. The root link
//! is a fixed body at W. [`Plant::new_with`] can instead make every link its own body with
//! fixed multibody joints (the reference the merged loader is tested against). Joint
//! torques are applied as equal and opposite body torques (revolute) or forces at one point
//! (prismatic): rapier has no generalized-force API.
//!
//! This module and [`crate::scene`] are the only places that convert glam <-> nalgebra.
pub mod env;

use crate::model::{Iso, JointKind, RobotDescription, RobotModel};
use crate::Real;
use nalgebra::{Isometry3, Matrix3, Vector3};
use rapier3d_f64::math::{Pose, Vector};
use rapier3d_f64::prelude::*;

/// Collision groups of the world.
pub mod groups {
    use rapier3d_f64::prelude::Group;
    pub const ROBOT: Group = Group::GROUP_1;
    pub const SEGMENT: Group = Group::GROUP_2;
    pub const RING: Group = Group::GROUP_3;
    pub const TIPS: Group = Group::GROUP_4;
}

/// All rapier state of one world.
pub struct World {
    pub pipeline: PhysicsPipeline,
    pub gravity: Vector,
    pub params: IntegrationParameters,
    pub islands: IslandManager,
    pub broad_phase: BroadPhaseBvh,
    pub narrow_phase: NarrowPhase,
    pub bodies: RigidBodySet,
    pub colliders: ColliderSet,
    pub impulse_joints: ImpulseJointSet,
    pub multibody_joints: MultibodyJointSet,
    pub soft_bodies: SoftBodySet,
    pub ccd: CCDSolver,
}

impl World {
    pub fn new(dt: Real) -> Self {
        let params = IntegrationParameters {
            dt,
            ..Default::default()
        };
        World {
            pipeline: PhysicsPipeline::new(),
            gravity: Vector::new(0.0, 0.0, -9.81),
            params,
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies: RigidBodySet::new(),
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
        }
    }

    pub fn step(&mut self) {
        self.pipeline.step(
            self.gravity,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
    }
}

/// A movable joint of the plant, in the order of [`RobotModel::joints`].
#[derive(Debug, Clone)]
struct PlantJoint {
    kind: JointKind,
    child: RigidBodyHandle,
    parent: RigidBodyHandle,
    /// Joint axis in the child link frame.
    axis: Vector3<Real>,
    /// `None` if locked (built as a fixed joint).
    link_id: Option<usize>,
    locked_value: Real,
}

/// The erector in rapier.
pub struct Plant {
    pub world: World,
    /// Rapier body of every URDF link (description order; links merged into a body share
    /// its handle) and the link frame's placement in that body.
    pub link_bodies: Vec<RigidBodyHandle>,
    pub link_offsets: Vec<Iso>,
    /// Every rapier body of the robot, once.
    bodies: Vec<RigidBodyHandle>,
    joints: Vec<PlantJoint>,
    multibody: MultibodyJointHandle,
    /// Keep rapier's joint-limit constraints only for joints near their limits (see
    /// [`Plant::activate_limits`]); `false` leaves every limit on, as built. Default true.
    pub limit_active_set: bool,
    /// Commanded joint efforts (model joint order), applied at every step until changed.
    tau: Vec<Real>,
}

fn pose(x: &Iso) -> Pose {
    (*x).into()
}

/// Rotation taking local X onto `axis` (rapier's free joint axis is local X).
fn x_to(axis: &Vector3<Real>) -> nalgebra::UnitQuaternion<Real> {
    nalgebra::UnitQuaternion::rotation_between(&Vector3::x(), axis).unwrap_or_else(|| {
        // axis = -X: half turn about Z
        nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    })
}

/// Rapier mass properties from a full inertia tensor about the COM (link axes).
///
/// The principal frame comes from nalgebra's symmetric eigensolver: parry's
/// `MassProperties::with_inertia_matrix` (glam eigensolver) returns a wrong tensor when two
/// principal moments are equal and the tensor is not diagonal (measured: 45% error on the
/// sensor disc turned by rpy).
pub fn mass_properties(mass: Real, com: &Vector3<Real>, inertia: &Matrix3<Real>) -> MassProperties {
    let eig = nalgebra::SymmetricEigen::new(*inertia);
    let mut v = eig.eigenvectors;
    let mut e = eig.eigenvalues;
    if v.determinant() < 0.0 {
        v.swap_columns(1, 2);
        e.swap_rows(1, 2);
    }
    let rot = nalgebra::UnitQuaternion::from_matrix(&v);
    let q: rapier3d_f64::math::Rotation = rot.into();
    MassProperties::with_principal_inertia_frame(
        Vector::new(com.x, com.y, com.z),
        mass,
        Vector::new(e[0].max(0.0), e[1].max(0.0), e[2].max(0.0)),
        q,
    )
}

fn geometry_shape(g: &urdf_rs::Geometry) -> Option<(SharedShape, Iso)> {
    use urdf_rs::Geometry::*;
    let half_pi_x = Iso::rotation(Vector3::x() * std::f64::consts::FRAC_PI_2);
    match g {
        Box { size } => Some((
            SharedShape::cuboid(size.0[0] / 2.0, size.0[1] / 2.0, size.0[2] / 2.0),
            Iso::identity(),
        )),
        // URDF cylinders and capsules run along local z; parry's along local y
        Cylinder { radius, length } => {
            Some((SharedShape::cylinder(length / 2.0, *radius), half_pi_x))
        }
        Capsule { radius, length } => {
            Some((SharedShape::capsule_y(length / 2.0, *radius), half_pi_x))
        }
        Sphere { radius } => Some((SharedShape::ball(*radius), Iso::identity())),
        Mesh { .. } => None,
    }
}

impl Plant {
    /// Builds the multibody from the validated description `desc` (for its URDF collision
    /// geometry, `urdf` is the parsed file it came from; `None` = no robot colliders).
    /// `locked` lists `(model joint index, value)` pairs held at their value. Links on fixed
    /// (and locked) joints are merged into their parent's body, as the model does: see
    /// [`Plant::new_with`].
    pub fn new(
        model: &RobotModel,
        urdf: Option<&urdf_rs::Robot>,
        locked: &[(usize, Real)],
        dt: Real,
    ) -> Plant {
        Plant::new_with(model, urdf, locked, dt, true)
    }

    /// As [`Plant::new`]; `merge = false` makes every URDF link its own rapier body, joined
    /// to its parent by a fixed multibody joint where the URDF joint is fixed or locked (the
    /// loader's reference: the merged plant must move as this one does, tested). Merging
    /// takes the paper erector's multibody from 10 links to 7: rapier's mass matrix, its
    /// Jacobians and forward kinematics cost per link.
    pub fn new_with(
        model: &RobotModel,
        urdf: Option<&urdf_rs::Robot>,
        locked: &[(usize, Real)],
        dt: Real,
        merge: bool,
    ) -> Plant {
        let desc: &RobotDescription = &model.description;
        let nl = desc.links.len();
        let mut world = World::new(dt);
        // the link that heads each link's body, and the link's frame in that body
        let mut host: Vec<usize> = (0..nl).collect();
        let mut x_in: Vec<Iso> = vec![Iso::identity(); nl];
        // per URDF joint: its model joint index (movable ones) and the locked value
        let mut joint_k = vec![None; desc.joints.len()];
        let mut joint_lock = vec![None; desc.joints.len()];
        let mut k = 0;
        for (ji, j) in desc.joints.iter().enumerate() {
            if j.kind != JointKind::Fixed {
                joint_k[ji] = Some(k);
                joint_lock[ji] = locked.iter().find(|(i, _)| *i == k).map(|(_, v)| *v);
                k += 1;
            }
            let rigid = j.kind == JointKind::Fixed || joint_lock[ji].is_some();
            if merge && rigid {
                let motion = match (joint_k[ji], joint_lock[ji]) {
                    (Some(k), Some(v)) => model.joint_motion(k, v),
                    _ => Iso::identity(),
                };
                host[j.child] = host[j.parent];
                x_in[j.child] = x_in[j.parent] * j.origin * motion;
            }
        }
        // one rapier body per host link, with the mass of every link it carries
        let mut carried: Vec<crate::model::Body> = desc
            .links
            .iter()
            .map(|l| crate::model::Body {
                name: l.name.clone(),
                mass: 0.0,
                com: Vector3::zeros(),
                inertia: Matrix3::zeros(),
            })
            .collect();
        for (l, spec) in desc.links.iter().enumerate() {
            crate::model::add_mass(
                &mut carried[host[l]],
                spec.mass,
                &spec.com,
                &spec.inertia,
                &x_in[l],
            );
        }
        let mut link_bodies = vec![RigidBodyHandle::invalid(); nl];
        let mut bodies = Vec::new();
        for l in 0..nl {
            if host[l] != l {
                continue;
            }
            let builder = if l == desc.root {
                RigidBodyBuilder::fixed()
            } else {
                let c = &carried[l];
                RigidBodyBuilder::dynamic()
                    .can_sleep(false)
                    .additional_mass_properties(mass_properties(c.mass, &c.com, &c.inertia))
            };
            link_bodies[l] = world.bodies.insert(builder);
            bodies.push(link_bodies[l]);
        }
        for l in 0..nl {
            link_bodies[l] = link_bodies[host[l]];
        }
        // colliders from <collision>, robot group, no density
        if let Some(robot) = urdf {
            for (l, link) in robot.links.iter().enumerate() {
                // the description keeps URDF link order
                debug_assert_eq!(desc.links[l].name, link.name);
                for c in &link.collision {
                    if let Some((shape, local)) = geometry_shape(&c.geometry) {
                        let o = &c.origin;
                        let x = x_in[l]
                            * Iso::from_parts(
                                nalgebra::Translation3::new(o.xyz.0[0], o.xyz.0[1], o.xyz.0[2]),
                                nalgebra::UnitQuaternion::from_euler_angles(
                                    o.rpy.0[0], o.rpy.0[1], o.rpy.0[2],
                                ),
                            )
                            * local;
                        let col = ColliderBuilder::new(shape)
                            .density(0.0)
                            .position(pose(&x))
                            .collision_groups(InteractionGroups::new(
                                groups::ROBOT,
                                Group::ALL.difference(groups::ROBOT),
                                InteractionTestMode::And,
                            ));
                        world
                            .colliders
                            .insert_with_parent(col, link_bodies[l], &mut world.bodies);
                    }
                }
            }
        }
        let mut joints = Vec::new();
        let mut multibody = None;
        for (ji, j) in desc.joints.iter().enumerate() {
            let (parent, child) = (link_bodies[j.parent], link_bodies[j.child]);
            let lock = joint_lock[ji];
            if host[j.child] == j.child {
                // the child heads its own body: a multibody joint from the parent's body
                let x_pj = x_in[j.parent] * j.origin;
                let data: GenericJoint = match (j.kind, lock, joint_k[ji]) {
                    (JointKind::Fixed, _, _) => FixedJointBuilder::new()
                        .local_frame1(pose(&x_pj))
                        .local_frame2(Pose::IDENTITY)
                        .contacts_enabled(false)
                        .build()
                        .into(),
                    (_, Some(v), Some(k)) => FixedJointBuilder::new()
                        .local_frame1(pose(&(x_pj * model.joint_motion(k, v))))
                        .local_frame2(Pose::IDENTITY)
                        .contacts_enabled(false)
                        .build()
                        .into(),
                    (kind, _, _) => {
                        let r = Iso::from_parts(nalgebra::Translation3::identity(), x_to(&j.axis));
                        let (mask, axis) = if kind == JointKind::Revolute {
                            (JointAxesMask::LOCKED_REVOLUTE_AXES, JointAxis::AngX)
                        } else {
                            (JointAxesMask::LOCKED_PRISMATIC_AXES, JointAxis::LinX)
                        };
                        let mut b = GenericJointBuilder::new(mask)
                            .local_frame1(pose(&(x_pj * r)))
                            .local_frame2(pose(&r))
                            .contacts_enabled(false);
                        if !j.continuous && j.lower.is_finite() && j.upper.is_finite() {
                            b = b.limits(axis, [j.lower, j.upper]);
                        }
                        b.build()
                    }
                };
                let h = world
                    .multibody_joints
                    .insert(parent, child, data, true)
                    .expect("validated tree: each link has one parent");
                multibody.get_or_insert(h);
            }
            if j.kind != JointKind::Fixed {
                joints.push(PlantJoint {
                    kind: j.kind,
                    child,
                    parent,
                    axis: j.axis,
                    // the rapier link id is read below, once the multibody is complete
                    link_id: lock.is_none().then_some(usize::MAX),
                    locked_value: lock.unwrap_or(0.0),
                });
            }
        }
        assert_eq!(
            joints.len(),
            model.nq(),
            "plant and model disagree on the movable joints"
        );
        let multibody = multibody.expect("the robot has at least one joint");
        // Fix the root now (a fresh multibody root is free until forward kinematics), then
        // take the link ids from rapier, zero the default damping and set the URDF damping.
        {
            let (mb, _) = world.multibody_joints.get_mut(multibody).unwrap();
            mb.set_self_contacts_enabled(false);
            mb.forward_kinematics(&world.bodies, true);
        }
        for pj in joints.iter_mut() {
            if pj.link_id.is_some() {
                let (_, id) = world
                    .multibody_joints
                    .get(MultibodyJointHandle(pj.child.0))
                    .unwrap();
                pj.link_id = Some(id);
            }
        }
        {
            let (mb, _) = world.multibody_joints.get_mut(multibody).unwrap();
            mb.damping_mut().fill(0.0);
            for (pj, mj) in joints.iter().zip(&model.joints) {
                if let Some(id) = pj.link_id {
                    let dof = mb.link(id).unwrap().assembly_id();
                    mb.damping_mut()[dof] = mj.damping;
                }
            }
        }
        let n = model.nq();
        let mut plant = Plant {
            world,
            link_bodies,
            link_offsets: x_in,
            bodies,
            joints,
            multibody,
            limit_active_set: true,
            tau: vec![0.0; n],
        };
        plant.refresh_mass_properties();
        plant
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
    /// on the paper run's trace). Called by [`Plant::apply_torques`].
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

impl Plant {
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
