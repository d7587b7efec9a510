//! The controller's rigid-body model, read from URDF with urdf-rs.
//!
//! Two levels, Pinocchio style:
//! - [`RobotDescription`]: the URDF as validated data, one entry per link and per joint
//!   (link inertials in the link frame, joint origins, axes, limits). Perturbation
//!   ([`perturb`]) acts here, link by link.
//! - [`RobotModel`]: immutable and compiled for the algorithms of [`crate::dynamics`]:
//!   links joined by fixed joints are merged into one *body* per movable joint (body 0 is
//!   the fixed root), every URDF link stays reachable as a [`Frame`].
//!
//! Joint `i` (in URDF order, parents before children) moves body `i + 1`. The body frame is
//! the child link frame of its joint, so the joint axis is constant in it.
pub mod error;
pub mod perturb;

pub use error::{ModelError, UrdfIssue};

use crate::Real;
use nalgebra::{Matrix3, Rotation3, SymmetricEigen, Translation3, UnitQuaternion, Vector3};
use std::collections::HashMap;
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

/// One URDF link: its inertial, in the link frame.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkSpec {
    pub name: String,
    pub mass: Real,
    /// Centre of mass in the link frame (m).
    pub com: Vector3<Real>,
    /// Rotational inertia about the COM, in link-frame axes (kg m^2), symmetric.
    pub inertia: Matrix3<Real>,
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

fn iso_from_pose(p: &urdf_rs::Pose) -> Iso {
    let [x, y, z] = p.xyz.0;
    let [r, pi, ya] = p.rpy.0;
    // URDF rpy: fixed-axis roll about x, then pitch about y, then yaw about z: R = Rz Ry Rx.
    Iso::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, pi, ya),
    )
}

/// Principal moments (ascending) of a symmetric 3x3 tensor.
pub fn principal_moments(i: &Matrix3<Real>) -> [Real; 3] {
    let e = SymmetricEigen::new(*i).eigenvalues;
    let mut m = [e[0], e[1], e[2]];
    m.sort_by(|a, b| a.total_cmp(b));
    m
}

/// Checks that `inertia` is a physical rotational inertia: finite, positive definite, and
/// satisfying the triangle inequality (relative slack 1e-9 for round-off).
pub fn check_inertia(link: &str, inertia: &Matrix3<Real>) -> Result<(), UrdfIssue> {
    if inertia.iter().any(|v| !v.is_finite()) {
        return Err(UrdfIssue::NonFiniteInertia { link: link.into() });
    }
    let m = principal_moments(inertia);
    if m[0] <= 0.0 {
        return Err(UrdfIssue::InertiaNotPositive {
            link: link.into(),
            moments: m,
        });
    }
    if m[2] > (m[0] + m[1]) * (1.0 + 1e-9) {
        return Err(UrdfIssue::InertiaTriangle {
            link: link.into(),
            moments: m,
        });
    }
    Ok(())
}

fn finite3(v: &[f64; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

impl RobotDescription {
    /// Validates a parsed URDF and sorts its joints parents first.
    pub fn from_urdf(robot: &urdf_rs::Robot) -> Result<Self, ModelError> {
        let e = |i| ModelError::new(i);
        if robot.links.is_empty() {
            return Err(e(UrdfIssue::NoLinks));
        }
        let mut index: HashMap<&str, usize> = HashMap::new();
        let mut links = Vec::with_capacity(robot.links.len());
        for l in &robot.links {
            if index.insert(l.name.as_str(), links.len()).is_some() {
                return Err(e(UrdfIssue::DuplicateLink(l.name.clone())));
            }
            let inl = &l.inertial;
            let mass = inl.mass.value;
            if !mass.is_finite() || mass < 0.0 {
                return Err(e(UrdfIssue::BadMass {
                    link: l.name.clone(),
                    mass,
                }));
            }
            if !finite3(&inl.origin.xyz.0) || !finite3(&inl.origin.rpy.0) {
                return Err(e(UrdfIssue::NonFiniteLink {
                    link: l.name.clone(),
                    what: "inertial origin",
                }));
            }
            let ii = &inl.inertia;
            let local = Matrix3::new(
                ii.ixx, ii.ixy, ii.ixz, ii.ixy, ii.iyy, ii.iyz, ii.ixz, ii.iyz, ii.izz,
            );
            let x_li = iso_from_pose(&inl.origin);
            // <inertial><origin rpy>: the tensor is given in the rotated frame: I_L = R I R^T.
            let r = x_li.rotation.to_rotation_matrix();
            let inertia = r.matrix() * local * r.matrix().transpose();
            if mass > 0.0 {
                check_inertia(&l.name, &inertia).map_err(e)?;
            } else if inertia.iter().any(|v| !v.is_finite() || *v != 0.0) {
                // a massless link may carry no rotational inertia either
                check_inertia(&l.name, &inertia).map_err(e)?;
            }
            links.push(LinkSpec {
                name: l.name.clone(),
                mass,
                com: x_li.translation.vector,
                inertia,
            });
        }
        let mut joint_names: HashMap<&str, ()> = HashMap::new();
        let mut child_of: Vec<Option<usize>> = vec![None; links.len()];
        let mut joints = Vec::with_capacity(robot.joints.len());
        for (ji, j) in robot.joints.iter().enumerate() {
            if joint_names.insert(j.name.as_str(), ()).is_some() {
                return Err(e(UrdfIssue::DuplicateJoint(j.name.clone())));
            }
            let find = |role: &'static str, name: &str| {
                index.get(name).copied().ok_or_else(|| {
                    e(UrdfIssue::MissingLink {
                        joint: j.name.clone(),
                        role,
                        link: name.into(),
                    })
                })
            };
            let parent = find("parent", &j.parent.link)?;
            let child = find("child", &j.child.link)?;
            if let Some(prev) = child_of[child] {
                return Err(e(UrdfIssue::TwoParents {
                    link: links[child].name.clone(),
                    first: robot.joints[prev].name.clone(),
                    second: j.name.clone(),
                }));
            }
            child_of[child] = Some(ji);
            let (kind, continuous) = match j.joint_type {
                urdf_rs::JointType::Revolute => (JointKind::Revolute, false),
                urdf_rs::JointType::Continuous => (JointKind::Revolute, true),
                urdf_rs::JointType::Prismatic => (JointKind::Prismatic, false),
                urdf_rs::JointType::Fixed => (JointKind::Fixed, false),
                ref other => {
                    return Err(e(UrdfIssue::UnsupportedJoint {
                        joint: j.name.clone(),
                        kind: format!("{other:?}").to_lowercase(),
                    }))
                }
            };
            if !finite3(&j.origin.xyz.0) || !finite3(&j.origin.rpy.0) {
                return Err(e(UrdfIssue::NonFinite {
                    joint: j.name.clone(),
                    what: "origin",
                    value: f64::NAN,
                }));
            }
            let a = Vector3::from(j.axis.xyz.0);
            let axis = if kind == JointKind::Fixed {
                Vector3::x()
            } else {
                let n = a.norm();
                if !(n.is_finite() && n > 1e-12) {
                    return Err(e(UrdfIssue::ZeroAxis {
                        joint: j.name.clone(),
                        axis: j.axis.xyz.0,
                    }));
                }
                a / n
            };
            let (mut lower, mut upper) = (j.limit.lower, j.limit.upper);
            if continuous {
                lower = Real::NEG_INFINITY;
                upper = Real::INFINITY;
            } else if kind != JointKind::Fixed {
                for (what, v) in [("lower limit", lower), ("upper limit", upper)] {
                    if v.is_nan() {
                        return Err(e(UrdfIssue::NonFinite {
                            joint: j.name.clone(),
                            what,
                            value: v,
                        }));
                    }
                }
                if lower > upper {
                    return Err(e(UrdfIssue::LimitOrder {
                        joint: j.name.clone(),
                        lower,
                        upper,
                    }));
                }
            }
            for (what, v) in [("effort", j.limit.effort), ("velocity", j.limit.velocity)] {
                if !(v >= 0.0) {
                    return Err(e(UrdfIssue::NegativeLimit {
                        joint: j.name.clone(),
                        what,
                        value: v,
                    }));
                }
            }
            let effort = if j.limit.effort > 0.0 {
                j.limit.effort
            } else {
                Real::INFINITY
            };
            let velocity = if j.limit.velocity > 0.0 {
                j.limit.velocity
            } else {
                Real::INFINITY
            };
            let damping = j.dynamics.as_ref().map(|d| d.damping).unwrap_or(0.0);
            if !damping.is_finite() || damping < 0.0 {
                return Err(e(UrdfIssue::NonFinite {
                    joint: j.name.clone(),
                    what: "damping",
                    value: damping,
                }));
            }
            joints.push(JointSpec {
                name: j.name.clone(),
                kind,
                continuous,
                parent,
                child,
                origin: iso_from_pose(&j.origin),
                axis,
                lower,
                upper,
                effort,
                velocity,
                damping,
            });
        }
        let roots: Vec<usize> = (0..links.len())
            .filter(|&l| child_of[l].is_none())
            .collect();
        if roots.is_empty() {
            // every link has a parent: there must be a cycle
            return Err(e(UrdfIssue::Cycle(links[0].name.clone())));
        }
        if roots.len() > 1 {
            let names: Vec<&str> = roots.iter().map(|&r| links[r].name.as_str()).collect();
            return Err(e(UrdfIssue::SeveralRoots(names.join(", "))));
        }
        let root = roots[0];
        // Order joints parents first, keeping URDF order among ready joints (stable).
        let mut placed = vec![false; links.len()];
        placed[root] = true;
        let mut order: Vec<usize> = Vec::with_capacity(joints.len());
        let mut used = vec![false; joints.len()];
        loop {
            let mut progress = false;
            for (k, j) in joints.iter().enumerate() {
                if !used[k] && placed[j.parent] {
                    used[k] = true;
                    placed[j.child] = true;
                    order.push(k);
                    progress = true;
                    break; // restart from the first joint: URDF order wherever possible
                }
            }
            if !progress {
                break;
            }
        }
        if let Some(k) = (0..joints.len()).find(|&k| !used[k]) {
            // unreachable from the root: part of a cycle
            return Err(e(UrdfIssue::Cycle(links[joints[k].child].name.clone())));
        }
        let joints = order.into_iter().map(|k| joints[k].clone()).collect();
        Ok(RobotDescription {
            name: robot.name.clone(),
            links,
            joints,
            root,
        })
    }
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
    /// Reads and validates a URDF file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, ModelError> {
        let robot = read_urdf(path.as_ref())?;
        Self::from_urdf(&robot).map_err(|e| e.in_file(path.as_ref()))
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

/// Reads a URDF file with urdf-rs, mapping failures to a [`ModelError`] naming the file.
pub fn read_urdf(path: &Path) -> Result<urdf_rs::Robot, ModelError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| ModelError::new(UrdfIssue::Unreadable(e.to_string())).in_file(path))?;
    parse_urdf(&text).map_err(|e| e.in_file(path))
}

/// Parses URDF text; errors are flattened to one line.
pub fn parse_urdf(text: &str) -> Result<urdf_rs::Robot, ModelError> {
    // urdf-rs (serde-xml) can panic on some malformed input; never let that escape.
    let parsed = std::panic::catch_unwind(|| urdf_rs::read_from_string(text));
    match parsed {
        Ok(Ok(r)) => Ok(r),
        Ok(Err(err)) => Err(ModelError::new(UrdfIssue::Parse(one_line(
            &err.to_string(),
        )))),
        Err(_) => Err(ModelError::new(UrdfIssue::Parse(
            "the XML parser failed on this input".into(),
        ))),
    }
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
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
