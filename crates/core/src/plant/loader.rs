//! Our URDF-to-rapier loader: the merge plan (which links share a rapier body), the bodies
//! with the mass of every link they carry, the colliders from `<collision>`, the multibody
//! joints with the URDF's axes, limits and damping.
use super::multibody::PlantJoint;
use super::world::{groups, World};
use crate::model::{Iso, JointKind, RobotDescription, RobotModel, Shape};
use crate::Real;
use nalgebra::{Matrix3, Vector3};
use rapier3d_f64::math::{Pose, Vector};
use rapier3d_f64::prelude::*;

pub(super) fn pose(x: &Iso) -> Pose {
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

/// A parry shape for a URDF shape, and the turn from the URDF's axes to parry's. A mesh is
/// a triangle mesh with parry's internal-edge fix (contact normals across the edges between
/// a flat face's triangles are the face's, as for the segment), one-sided where it is a
/// closed solid, two-sided (contacts from either side kept) where it is open.
pub fn collider_shape(s: &Shape) -> (SharedShape, Iso) {
    let half_pi_x = Iso::rotation(Vector3::x() * std::f64::consts::FRAC_PI_2);
    match s {
        Shape::Box { size } => (
            SharedShape::cuboid(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0),
            Iso::identity(),
        ),
        // URDF cylinders and capsules run along local z; parry's along local y
        Shape::Cylinder { radius, length } => {
            (SharedShape::cylinder(length / 2.0, *radius), half_pi_x)
        }
        Shape::Capsule { radius, length } => {
            (SharedShape::capsule_y(length / 2.0, *radius), half_pi_x)
        }
        Shape::Sphere { radius } => (SharedShape::ball(*radius), Iso::identity()),
        Shape::Mesh(m) => {
            let v = m
                .vertices
                .iter()
                .map(|p| Vector::new(p.x, p.y, p.z))
                .collect();
            let flags = if m.closed {
                TriMeshFlags::ORIENTED | TriMeshFlags::FIX_INTERNAL_EDGES
            } else {
                TriMeshFlags::FIX_INTERNAL_EDGES_TWO_SIDED
            };
            let shape = SharedShape::trimesh_with_flags(v, m.triangles.clone(), flags)
                .expect("the model keeps only meshes with triangles");
            (shape, Iso::identity())
        }
    }
}

/// Which link heads each link's rapier body, and where each link frame sits in it.
pub(super) struct MergePlan {
    /// The link that heads each link's body.
    pub(super) host: Vec<usize>,
    /// The link frame in its body.
    pub(super) x_in: Vec<Iso>,
    /// Per URDF joint: its model joint index (movable ones) and its locked value.
    joint_k: Vec<Option<usize>>,
    joint_lock: Vec<Option<Real>>,
}

impl MergePlan {
    pub(super) fn new(model: &RobotModel, locked: &[(usize, Real)], merge: bool) -> MergePlan {
        let desc: &RobotDescription = &model.description;
        let nl = desc.links.len();
        let mut host: Vec<usize> = (0..nl).collect();
        let mut x_in: Vec<Iso> = vec![Iso::identity(); nl];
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
        MergePlan {
            host,
            x_in,
            joint_k,
            joint_lock,
        }
    }
}

/// One rapier body per host link, with the mass of every link it carries. Returns every
/// link's body and the bodies once each.
pub(super) fn insert_bodies(
    world: &mut World,
    desc: &RobotDescription,
    plan: &MergePlan,
) -> (Vec<RigidBodyHandle>, Vec<RigidBodyHandle>) {
    let nl = desc.links.len();
    let host = &plan.host;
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
            &plan.x_in[l],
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
    (link_bodies, bodies)
}

/// Colliders from the links' `<collision>` shapes: robot group, no density.
pub(super) fn insert_colliders(
    world: &mut World,
    desc: &RobotDescription,
    plan: &MergePlan,
    link_bodies: &[RigidBodyHandle],
) {
    for (l, link) in desc.links.iter().enumerate() {
        for c in &link.collision {
            let (shape, local) = collider_shape(&c.shape);
            let x = plan.x_in[l] * c.origin * local;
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

/// A multibody joint for every link that heads its own body: fixed (fixed or locked URDF
/// joints), else revolute or prismatic about the URDF axis with its limits.
pub(super) fn insert_joints(
    world: &mut World,
    model: &RobotModel,
    plan: &MergePlan,
    link_bodies: &[RigidBodyHandle],
) -> (Vec<PlantJoint>, MultibodyJointHandle) {
    let desc = &model.description;
    let mut joints = Vec::new();
    let mut multibody = None;
    for (ji, j) in desc.joints.iter().enumerate() {
        let (parent, child) = (link_bodies[j.parent], link_bodies[j.child]);
        let lock = plan.joint_lock[ji];
        if plan.host[j.child] == j.child {
            let x_pj = plan.x_in[j.parent] * j.origin;
            let data: GenericJoint = match (j.kind, lock, plan.joint_k[ji]) {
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
                // the rapier link id is read once the multibody is complete
                link_id: lock.is_none().then_some(usize::MAX),
                locked_value: lock.unwrap_or(0.0),
            });
        }
    }
    let multibody = multibody.expect("the robot has at least one joint");
    (joints, multibody)
}

/// Fixes the root (a fresh multibody root is free until forward kinematics), takes the link
/// ids from rapier, zeroes rapier's default damping and sets the URDF damping.
pub(super) fn set_up_multibody(
    world: &mut World,
    multibody: MultibodyJointHandle,
    joints: &mut [PlantJoint],
    model: &RobotModel,
) {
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
    let (mb, _) = world.multibody_joints.get_mut(multibody).unwrap();
    mb.damping_mut().fill(0.0);
    for (pj, mj) in joints.iter().zip(&model.joints) {
        if let Some(id) = pj.link_id {
            let dof = mb.link(id).unwrap().assembly_id();
            mb.damping_mut()[dof] = mj.damping;
        }
    }
}
