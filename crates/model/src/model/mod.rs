//! The controller's rigid-body model, read from URDF with urdf-rs.
//!
//! Two levels, Pinocchio style:
//! - [`RobotDescription`]: the URDF as validated data, one entry per link and per joint
//!   (link inertials in the link frame, joint origins, axes, limits). Perturbation
//!   ([`perturb`]) acts here, link by link.
//! - [`RobotModel`]: immutable and compiled for the algorithms of `dynamics`:
//!   links joined by fixed joints are merged into one *body* per movable joint (body 0 is
//!   the fixed root), every URDF link stays reachable as a [`Frame`].
//!
//! Joint `i` (in URDF order, parents before children) moves body `i + 1`. The body frame is
//! the child link frame of its joint, so the joint axis is constant in it.
pub mod error;
pub mod mesh;
mod payload;
pub mod perturb;
mod urdf;

pub use error::{ModelError, UrdfIssue};
pub use mesh::{LoadOptions, MeshIssue, MeshShape};
pub use urdf::{check_inertia, parse_urdf, principal_moments, read_urdf};

use crate::Real;
use nalgebra::{Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use std::path::Path;

pub type Iso = nalgebra::Isometry3<Real>;

/// Joint kinds we support.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointKind {
    /// Revolute with limits, or continuous (`lower = -inf`, `upper = +inf`).
    Revolute,
    Prismatic,
    Fixed,
}

/// One URDF link: its inertial, in the link frame, and its collision geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkSpec {
    pub name: String,
    pub mass: Real,
    /// Centre of mass in the link frame (m).
    pub com: Vector3<Real>,
    /// Rotational inertia about the COM, in link-frame axes (kg m^2), symmetric.
    pub inertia: Matrix3<Real>,
    /// `<collision>` elements, in file order (the plant's colliders; the replay draws them
    /// where the link has no `<visual>`). None for a link in `ignore_collisions`.
    pub collision: Vec<Collision>,
    /// `<visual>` elements, in file order (the replay's drawing only).
    pub visual: Vec<Visual>,
}

/// A URDF geometry, in the units and axes of the URDF (cylinders and capsules along the
/// local z).
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    Box {
        size: Vector3<Real>,
    },
    Cylinder {
        radius: Real,
        length: Real,
    },
    Capsule {
        radius: Real,
        length: Real,
    },
    Sphere {
        radius: Real,
    },
    /// A mesh file, read at load ([`mesh`]): shared, since models are cloned per run.
    Mesh(std::sync::Arc<MeshShape>),
}

/// One `<collision>`: a shape placed by `origin` in its link's frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Collision {
    pub origin: Iso,
    pub shape: Shape,
}

/// One `<visual>`: what the replay draws for its link.
#[derive(Debug, Clone, PartialEq)]
pub struct Visual {
    pub origin: Iso,
    pub geometry: VisualGeometry,
}

/// A visual's geometry: a primitive, or a mesh file resolved at load but read only by the
/// replay (a run never needs it: a visual-only format or a missing file stops no run).
#[derive(Debug, Clone, PartialEq)]
pub enum VisualGeometry {
    Shape(Shape),
    Mesh {
        filename: String,
        path: Result<std::path::PathBuf, MeshIssue>,
        scale: Vector3<Real>,
    },
}

/// One URDF joint.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSpec {
    pub name: String,
    pub kind: JointKind,
    pub continuous: bool,
    /// Index into `links`.
    pub parent: usize,
    pub child: usize,
    /// Pose of the joint (and child link) frame in the parent link frame at q = 0.
    pub origin: Iso,
    /// Unit axis in the joint frame.
    pub axis: Vector3<Real>,
    pub lower: Real,
    pub upper: Real,
    /// Effort limit (N m or N), `inf` if not given.
    pub effort: Real,
    pub velocity: Real,
    /// Viscous damping (N m s/rad or N s/m), URDF `<dynamics damping>`.
    pub damping: Real,
}

/// A validated URDF: links and joints, joints sorted parents first (URDF order where the
/// file already is).
#[derive(Debug, Clone, PartialEq)]
pub struct RobotDescription {
    pub name: String,
    pub links: Vec<LinkSpec>,
    pub joints: Vec<JointSpec>,
    pub root: usize,
}

/// A moving (or the root) rigid body after merging fixed links.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Name of the link whose frame is the body frame.
    pub name: String,
    pub mass: Real,
    /// COM in the body frame.
    pub com: Vector3<Real>,
    /// Inertia about the COM in body axes.
    pub inertia: Matrix3<Real>,
}

/// A movable joint of the compiled model.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    pub continuous: bool,
    /// Parent body index (0 = root); always `< self index + 1`.
    pub parent_body: usize,
    /// Placement of the joint frame in the parent body frame (fixed joints folded in).
    pub X_PJ: Iso,
    pub axis: Vector3<Real>,
    pub lower: Real,
    pub upper: Real,
    pub effort: Real,
    pub velocity: Real,
    pub damping: Real,
}

/// Every URDF link as a frame on a body.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub name: String,
    pub body: usize,
    /// Placement of the link frame in its body frame.
    pub X_BF: Iso,
}

/// The compiled, immutable model.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotModel {
    pub name: String,
    pub joints: Vec<Joint>,
    /// `bodies[0]` is the fixed root; `bodies[i + 1]` is moved by `joints[i]`.
    pub bodies: Vec<Body>,
    pub frames: Vec<Frame>,
    /// Gravity in the root (= world) frame.
    pub gravity: Vector3<Real>,
    /// The link-level description this model was compiled from.
    pub description: RobotDescription,
}

/// Mass properties (mass, COM, inertia about COM) of `b` placed by `x` into another frame,
/// added to `acc`.
/// Adds a rigid mass (COM and inertia about it in its own frame, placed by `x` in `acc`'s
/// frame) into `acc` (parallel-axis theorem). Used for fixed links merged into bodies, here
/// and in the plant.
pub fn add_mass(acc: &mut Body, mass: Real, com: &Vector3<Real>, inertia: &Matrix3<Real>, x: &Iso) {
    if mass == 0.0 {
        return;
    }
    let r = x.rotation.to_rotation_matrix();
    let c = x.transform_point(&(*com).into()).coords;
    let i = r.matrix() * inertia * r.matrix().transpose();
    let m = acc.mass + mass;
    let cm = (acc.com * acc.mass + c * mass) / m;
    let shift = |d: Vector3<Real>| Matrix3::identity() * d.norm_squared() - d * d.transpose();
    acc.inertia = acc.inertia + shift(acc.com - cm) * acc.mass + i + shift(c - cm) * mass;
    acc.com = cm;
    acc.mass = m;
}

impl RobotModel {
    /// Reads and validates a URDF file, its meshes found from its directory, the
    /// `--package-path` directories and `ROS_PACKAGE_PATH`.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, ModelError> {
        Self::from_file_with(path, &LoadOptions::default())
    }

    /// As [`RobotModel::from_file`] with the package roots and ignored links of `opts`
    /// (`opts.urdf_dir` defaults to the file's directory).
    pub fn from_file_with(path: impl AsRef<Path>, opts: &LoadOptions) -> Result<Self, ModelError> {
        let path = path.as_ref();
        let robot = read_urdf(path)?;
        let desc = RobotDescription::from_urdf_with(&robot, &opts.for_file(path))
            .map_err(|e| e.in_file(path))?;
        Self::compile(desc).map_err(|e| e.in_file(path))
    }

    pub fn from_urdf(robot: &urdf_rs::Robot) -> Result<Self, ModelError> {
        Self::compile(RobotDescription::from_urdf(robot)?)
    }

    /// Merges fixed links into bodies and builds the model.
    pub fn compile(desc: RobotDescription) -> Result<Self, ModelError> {
        let nl = desc.links.len();
        // body of each link, and placement of the link frame in that body
        let mut link_body: Vec<usize> = vec![usize::MAX; nl];
        let mut link_x: Vec<Iso> = vec![Iso::identity(); nl];
        let mut bodies = vec![Body {
            name: desc.links[desc.root].name.clone(),
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }];
        link_body[desc.root] = 0;
        let mut joints = Vec::new();
        for j in &desc.joints {
            let pb = link_body[j.parent];
            let x_pj = link_x[j.parent] * j.origin;
            if j.kind == JointKind::Fixed {
                link_body[j.child] = pb;
                link_x[j.child] = x_pj;
            } else {
                bodies.push(Body {
                    name: desc.links[j.child].name.clone(),
                    mass: 0.0,
                    com: Vector3::zeros(),
                    inertia: Matrix3::zeros(),
                });
                link_body[j.child] = bodies.len() - 1;
                link_x[j.child] = Iso::identity();
                joints.push(Joint {
                    name: j.name.clone(),
                    kind: j.kind,
                    continuous: j.continuous,
                    parent_body: pb,
                    X_PJ: x_pj,
                    axis: j.axis,
                    lower: j.lower,
                    upper: j.upper,
                    effort: j.effort,
                    velocity: j.velocity,
                    damping: j.damping,
                });
            }
        }
        for (l, spec) in desc.links.iter().enumerate() {
            let b = link_body[l];
            let mut acc = bodies[b].clone();
            add_mass(&mut acc, spec.mass, &spec.com, &spec.inertia, &link_x[l]);
            bodies[b] = acc;
        }
        for (k, j) in joints.iter().enumerate() {
            let b = &bodies[k + 1];
            if b.mass <= 0.0 {
                return Err(ModelError::new(UrdfIssue::MasslessBody {
                    link: b.name.clone(),
                    joint: j.name.clone(),
                }));
            }
            // what moves must have a positive definite inertia once its fixed links merged
            let merged: Vec<&str> = (0..nl)
                .filter(|&l| link_body[l] == k + 1)
                .map(|l| desc.links[l].name.as_str())
                .collect();
            urdf::check_inertia(&merged.join(" + "), &b.inertia).map_err(ModelError::new)?;
        }
        let frames = desc
            .links
            .iter()
            .enumerate()
            .map(|(l, spec)| Frame {
                name: spec.name.clone(),
                body: link_body[l],
                X_BF: link_x[l],
            })
            .collect();
        Ok(RobotModel {
            name: desc.name.clone(),
            joints,
            bodies,
            frames,
            gravity: Vector3::new(0.0, 0.0, -9.81),
            description: desc,
        })
    }

    /// Number of movable joints (generalized coordinates).
    pub fn nq(&self) -> usize {
        self.joints.len()
    }

    pub fn joint_names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    /// Index of the frame (URDF link) called `name`.
    pub fn frame_id(&self, name: &str) -> Result<usize, ModelError> {
        self.frames
            .iter()
            .position(|f| f.name == name)
            .ok_or_else(|| ModelError::new(UrdfIssue::MissingFrame(name.into())))
    }

    /// Viscous friction vector `F_v q̇` (paper eq. 1), written into `out`.
    pub fn friction(&self, qd: &[Real], out: &mut [Real]) {
        for (k, j) in self.joints.iter().enumerate() {
            out[k] = j.damping * qd[k];
        }
    }

    /// Joint-space pose of a movable joint: `X_J(q)`.
    pub fn joint_motion(&self, k: usize, q: Real) -> Iso {
        let j = &self.joints[k];
        match j.kind {
            JointKind::Revolute => Iso::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_rotation_matrix(&Rotation3::from_axis_angle(
                    &nalgebra::Unit::new_unchecked(j.axis),
                    q,
                )),
            ),
            JointKind::Prismatic => {
                Iso::from_parts(Translation3::from(j.axis * q), UnitQuaternion::identity())
            }
            JointKind::Fixed => Iso::identity(),
        }
    }
}

impl Frame {
    /// Index in the description's links of the link this frame is.
    pub fn body_link(&self, model: &RobotModel) -> usize {
        model
            .description
            .links
            .iter()
            .position(|l| l.name == self.name)
            .expect("frames are links")
    }
}
