//! The setup's joints: which are locked, where they start (within their limits), and the
//! solve that places the segment in its slot (`robot.place_at_slot`).
use super::setup::SetupError;
use crate::model::RobotModel;
use crate::scenario::Scenario;
use crate::scene::Sector;
use nalgebra::Vector3;
use std::path::Path;

/// The names of joints `ks` (model indices), comma-separated, for messages.
fn names(m: &RobotModel, ks: impl Iterator<Item = usize>) -> String {
    ks.map(|k| m.joints[k].name.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The joints `robot.locked_joints` names (model indices), or by default the first when the
/// robot has more than six; at least six must stay free (more: the null space holds the
/// posture, `control::redundant`).
pub fn locked_joints(sc: &Scenario, m: &RobotModel, urdf: &Path) -> Result<Vec<usize>, SetupError> {
    let mut locked: Vec<usize> = Vec::new();
    match &sc.robot.locked_joints {
        None => locked.extend((m.nq() > 6).then_some(0)),
        Some(list) => {
            for n in list {
                let k = m.joints.iter().position(|j| &j.name == n).ok_or_else(|| {
                    SetupError::UnknownJoint {
                        file: sc.file.clone(),
                        urdf: urdf.into(),
                        joint: n.clone(),
                        movable: names(m, 0..m.nq()),
                    }
                })?;
                if locked.contains(&k) {
                    return Err(SetupError::LockedTwice {
                        file: sc.file.clone(),
                        joint: n.clone(),
                    });
                }
                locked.push(k);
            }
        }
    }
    let free = (0..m.nq()).filter(|k| !locked.contains(k)).count();
    if free < 6 {
        return Err(SetupError::JointCount {
            file: sc.file.clone(),
            urdf: urdf.into(),
            key: if sc.robot.locked_joints.is_some() {
                "robot.locked_joints"
            } else {
                "robot.locked_joints (not given: the first joint when more than six, none otherwise)"
            },
            n: m.nq(),
            free,
            locked: names(m, locked.iter().copied()),
        });
    }
    Ok(locked)
}

/// The start configuration: `q0_rad` for the first joint, `q_start` for the others, every
/// value finite.
pub fn start_q(sc: &Scenario, m: &RobotModel, urdf: &Path) -> Result<Vec<crate::Real>, SetupError> {
    let n = m.nq().saturating_sub(1);
    if sc.robot.q_start.len() != n {
        return Err(SetupError::StartLength {
            file: sc.file.clone(),
            urdf: urdf.into(),
            given: sc.robot.q_start.len(),
            n,
            names: names(m, 1..m.nq()),
        });
    }
    let mut q = vec![sc.robot.q0_rad];
    q.extend_from_slice(&sc.robot.q_start);
    if let Some(k) = q.iter().position(|v| !v.is_finite()) {
        return Err(SetupError::StartNotFinite {
            file: sc.file.clone(),
            key: if k == 0 { "q0_rad" } else { "q_start" },
            joint: m.joints[k].name.clone(),
            q: q[k],
        });
    }
    Ok(q)
}

/// The run's start configuration: [`start_q`], solved into the slot when
/// `robot.place_at_slot` says (the one place both the setup and a finished run's
/// [`crate::sim::RunStart`] take it from, so the replay's scene is the run's).
pub fn start_configuration(
    sc: &Scenario,
    m: &RobotModel,
    urdf: &Path,
    locked: &[usize],
) -> Result<Vec<crate::Real>, SetupError> {
    let q = start_q(sc, m, urdf)?;
    if !sc.robot.place_at_slot {
        return Ok(q);
    }
    let frame = m.frame_id(&sc.robot.segment_link)?;
    place_at_slot(m, sc, frame, &q, locked)
}

/// The free joints must move the segment along all six task axes at the start: the
/// segment frame's Jacobian over them has rank 6 (its smallest singular value over 1e-6 of
/// its largest; the controller's damped inverse would hold a singular direction forever).
pub(super) fn check_task_rank(
    sc: &Scenario,
    m: &RobotModel,
    q: &[crate::Real],
    locked: &[usize],
    frame: usize,
) -> Result<(), SetupError> {
    use crate::dynamics::{jacobian, DynData};
    let mut d = DynData::new(m);
    let j = jacobian::frame_jacobian(m, &mut d, q, frame);
    let free: Vec<usize> = (0..m.nq()).filter(|k| !locked.contains(k)).collect();
    let jf = nalgebra::DMatrix::from_fn(6, free.len(), |r, c| j[(r, free[c])]);
    let sv = jf.singular_values();
    if sv.min() <= 1e-6 * sv.max() {
        return Err(SetupError::TaskSingular {
            file: sc.file.clone(),
            locked: names(m, locked.iter().copied()),
            free: names(m, free.iter().copied()),
            ratio: sv.min() / sv.max(),
        });
    }
    Ok(())
}

/// Every joint's start value within its URDF limits (a locked one holds it all along).
pub(super) fn check_start_limits(
    sc: &Scenario,
    m: &RobotModel,
    q: &[crate::Real],
) -> Result<(), SetupError> {
    for (k, jt) in m.joints.iter().enumerate() {
        if jt.lower > jt.upper {
            continue;
        }
        if q[k] < jt.lower - 1e-9 || q[k] > jt.upper + 1e-9 {
            return Err(SetupError::StartOutside {
                file: sc.file.clone(),
                joint: jt.name.clone(),
                q: q[k],
                lower: jt.lower,
                upper: jt.upper,
            });
        }
    }
    Ok(())
}

/// `robot.place_at_slot`: the segment frame T with its centre of gravity at the sector's
/// `x_c` from the tunnel axis on the slot's centre line (angle q0), axes
/// radial/axial/tangential, at the axial position it starts at ([`solve_pose`]).
fn place_at_slot(
    m: &RobotModel,
    sc: &Scenario,
    frame: usize,
    q: &[crate::Real],
    locked: &[usize],
) -> Result<Vec<crate::Real>, SetupError> {
    use crate::dynamics::{kinematics, DynData};
    let mut d = DynData::new(m);
    kinematics::forward_kinematics(m, &mut d, q);
    let y0 = kinematics::frame_pose(m, &d, frame).pos.y;
    let x = crate::scene::around(sc.robot.q0_rad);
    let x_c = Sector::from_segment(&sc.segment).x_c();
    let target_p = x * x_c + Vector3::y() * y0;
    let target_R = nalgebra::Matrix3::from_columns(&[x, Vector3::y(), x.cross(&Vector3::y())]);
    let target = crate::model::Iso::from_parts(
        target_p.into(),
        nalgebra::UnitQuaternion::from_rotation_matrix(
            &nalgebra::Rotation3::from_matrix_unchecked(target_R),
        ),
    );
    solve_pose(m, frame, q, locked, &target).map_err(|why| SetupError::Unreachable {
        file: sc.file.clone(),
        why: why.unwrap_or_else(|| {
            format!(
                "no joint configuration puts its centre of gravity {x_c:.3} m from the tunnel axis"
            )
        }),
    })
}

/// Iterations the SVD of a 6 × n Jacobian may take (it converges in tens; unbounded, a
/// non-finite matrix never ends).
const SVD_MAX_ITERATIONS: usize = 10_000;

/// Newton on the free joints (from `q`, the pseudo-inverse step) until `frame` has the pose
/// `target` (W) within 1e-12. `Err(Some(why))`: a free joint would leave its limits or the
/// step failed; `Err(None)`: no convergence in 100 steps.
pub fn solve_pose(
    m: &RobotModel,
    frame: usize,
    q: &[crate::Real],
    locked: &[usize],
    target: &crate::model::Iso,
) -> Result<Vec<crate::Real>, Option<String>> {
    use crate::dynamics::{jacobian, kinematics, DynData};
    use nalgebra::{DMatrix, DVector, Rotation3, UnitQuaternion};
    let mut q = q.to_vec();
    let mut d = DynData::new(m);
    kinematics::forward_kinematics(m, &mut d, &q);
    let target_p = target.translation.vector;
    let target_q = target.rotation;
    let free: Vec<usize> = (0..m.nq()).filter(|k| !locked.contains(k)).collect();
    for _ in 0..100 {
        let j = jacobian::frame_jacobian(m, &mut d, &q, frame).clone();
        let x_wt = kinematics::frame_pose(m, &d, frame);
        let cur = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(x_wt.rot));
        let e_o = (target_q * cur.inverse()).scaled_axis();
        let e_p = target_p - x_wt.pos;
        let e = DVector::from_column_slice(&[e_p.x, e_p.y, e_p.z, e_o.x, e_o.y, e_o.z]);
        if e.norm() < 1e-12 {
            for &k in &free {
                let jt = &m.joints[k];
                if q[k] < jt.lower || q[k] > jt.upper {
                    return Err(Some(format!(
                        "joint {} would start at {:.4}, outside its limits [{}, {}]",
                        jt.name, q[k], jt.lower, jt.upper
                    )));
                }
            }
            return Ok(q);
        }
        // a non-finite target or Jacobian made nalgebra's SVD loop for ever (issue 31)
        if !e.iter().all(|x| x.is_finite()) {
            return Err(Some("the pose to reach is not finite".into()));
        }
        let jf = DMatrix::from_fn(6, free.len(), |r, c| j[(r, free[c])]);
        // `svd`'s own tolerance, its iterations capped (converged SVDs take tens)
        let eps = f64::EPSILON * 5.0;
        let dq = jf
            .try_svd(true, true, eps, SVD_MAX_ITERATIONS)
            .ok_or_else(|| Some("the Jacobian's SVD did not converge".to_string()))?
            .solve(&e, 1e-9)
            .map_err(|e| Some(e.to_string()))?;
        for (c, &k) in free.iter().enumerate() {
            q[k] += dq[c];
        }
    }
    Err(None)
}
