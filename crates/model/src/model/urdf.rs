//! Reading a URDF (urdf-rs) into a validated [`RobotDescription`]: every link's inertial and
//! collision geometry, every joint's kind, origin, axis, limits and damping, joints sorted
//! parents first. Errors name the link or joint ([`UrdfIssue`]).
use super::mesh::{self, LoadOptions};
use super::Iso;
use super::{JointKind, JointSpec, LinkSpec, ModelError, RobotDescription, UrdfIssue};
use crate::Real;
use nalgebra::{Matrix3, SymmetricEigen, Translation3, UnitQuaternion, Vector3};
use std::collections::HashMap;
use std::path::Path;

pub(super) fn iso_from_pose(p: &urdf_rs::Pose) -> Iso {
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
    check_inertia_with(link, inertia, false)
}

/// As [`check_inertia`]; `semidefinite` accepts zero principal moments (within 1e-12 of the
/// largest): a link's own inertia (a point mass, a thin rod), which only has to be positive
/// definite once merged into the body that moves (as Pinocchio and the URDF tools load it).
pub fn check_inertia_with(
    link: &str,
    inertia: &Matrix3<Real>,
    semidefinite: bool,
) -> Result<(), UrdfIssue> {
    if inertia.iter().any(|v| !v.is_finite()) {
        return Err(UrdfIssue::NonFiniteInertia { link: link.into() });
    }
    let m = principal_moments(inertia);
    let floor = if semidefinite {
        -1e-12 * m[2].abs()
    } else {
        0.0
    };
    if m[0] < floor || (!semidefinite && m[0] <= 0.0) {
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
    /// Validates a parsed URDF and sorts its joints parents first; relative mesh paths are
    /// relative to the working directory (see [`RobotDescription::from_urdf_with`]).
    pub fn from_urdf(robot: &urdf_rs::Robot) -> Result<Self, ModelError> {
        Self::from_urdf_with(robot, &LoadOptions::default())
    }

    /// As [`RobotDescription::from_urdf`], meshes found and links left out as `opts` says.
    pub fn from_urdf_with(robot: &urdf_rs::Robot, opts: &LoadOptions) -> Result<Self, ModelError> {
        let e = ModelError::new;
        if robot.links.is_empty() {
            return Err(e(UrdfIssue::NoLinks));
        }
        let mut index: HashMap<&str, usize> = HashMap::new();
        let mut links = Vec::with_capacity(robot.links.len());
        for l in &robot.links {
            if index.insert(l.name.as_str(), links.len()).is_some() {
                return Err(e(UrdfIssue::DuplicateLink(l.name.clone())));
            }
            links.push(link_spec(l, opts)?);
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
            joints.push(joint_spec(j, parent, child)?);
        }
        let root = single_root(&links, &child_of)?;
        let joints = parents_first(&links, joints, root)?;
        Ok(RobotDescription {
            name: robot.name.clone(),
            links,
            joints,
            root,
        })
    }
}

/// One link: its inertial (the tensor turned by `<inertial><origin rpy>`), collisions (their
/// meshes read) and visuals.
fn link_spec(l: &urdf_rs::Link, opts: &LoadOptions) -> Result<LinkSpec, ModelError> {
    let e = ModelError::new;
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
    // a link's own inertia may be semidefinite (a point-mass frame, a thin rod); the body it
    // merges into is checked positive definite when it moves (`RobotModel::compile`)
    check_inertia_with(&l.name, &inertia, true).map_err(e)?;
    let (collision, visual) = mesh::link_geometry(l, opts)?;
    Ok(LinkSpec {
        name: l.name.clone(),
        mass,
        com: x_li.translation.vector,
        inertia,
        collision,
        visual,
    })
}

/// One joint: kind, origin, unit axis, limits (continuous: ±inf), effort, velocity, damping.
fn joint_spec(j: &urdf_rs::Joint, parent: usize, child: usize) -> Result<JointSpec, ModelError> {
    let e = ModelError::new;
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
    Ok(JointSpec {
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
    })
}

/// The one link without a parent.
fn single_root(links: &[LinkSpec], child_of: &[Option<usize>]) -> Result<usize, ModelError> {
    let e = ModelError::new;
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
    Ok(roots[0])
}

/// Joints ordered parents first, keeping URDF order among ready joints (stable).
fn parents_first(
    links: &[LinkSpec],
    joints: Vec<JointSpec>,
    root: usize,
) -> Result<Vec<JointSpec>, ModelError> {
    let e = ModelError::new;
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
    Ok(order.into_iter().map(|k| joints[k].clone()).collect())
}

/// Reads a URDF file with urdf-rs, mapping failures to a [`ModelError`] naming the file.
pub fn read_urdf(path: &Path) -> Result<urdf_rs::Robot, ModelError> {
    let text =
        crate::error::input::read_text(path, crate::error::input::URDF_MAX).map_err(|e| {
            let issue = match crate::error::environment_failure(&e) {
                Some(os) => UrdfIssue::ReadFailed(os),
                None => UrdfIssue::Unreadable(e.to_string()),
            };
            ModelError::new(issue).in_file(path)
        })?;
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
