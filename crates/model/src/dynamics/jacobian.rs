//! Frame Jacobian `J_0^{b4}(q)` of paper eq. (11) and the bias acceleration `J̇q̇` of eq. (12).
//! Rows are `[v; ω]` in W: `v` the velocity of the frame's origin, `ω` its angular velocity.
use super::kinematics::{forward_kinematics, frame_pose};
use super::spatial::{Motion, V3};
use super::DynData;
use crate::model::{JointKind, RobotModel};
use crate::Real;
use nalgebra::{DMatrix, Vector6};

/// `J_WF_W` (6 x n) of frame `frame` into `data.jacobian`; runs forward kinematics for `q`.
pub fn frame_jacobian<'a>(
    model: &RobotModel,
    data: &'a mut DynData,
    q: &[Real],
    frame: usize,
) -> &'a DMatrix<Real> {
    forward_kinematics(model, data, q);
    jacobian_after_kinematics(model, data, frame)
}

/// The frame Jacobian on the `x_world` already in `data`.
pub fn jacobian_after_kinematics<'a>(
    model: &RobotModel,
    data: &'a mut DynData,
    frame: usize,
) -> &'a DMatrix<Real> {
    let p_wf = frame_pose(model, data, frame).pos;
    let fb = model.frames[frame].body;
    data.jacobian.fill(0.0);
    if fb == 0 {
        return &data.jacobian;
    }
    for i in 0..model.nq() {
        if !data.ancestor[i * model.nq() + fb - 1] {
            continue;
        }
        let x = &data.x_world[i + 1];
        let a = x.rot * model.joints[i].axis;
        let (v, w) = match model.joints[i].kind {
            JointKind::Revolute => (a.cross(&(p_wf - x.pos)), a),
            _ => (a, V3::zeros()),
        };
        for r in 0..3 {
            data.jacobian[(r, i)] = v[r];
            data.jacobian[(r + 3, i)] = w[r];
        }
    }
    &data.jacobian
}

/// `J̇(q,q̇)q̇` of frame `frame`: the classical acceleration `[a; ω̇]` (in W) of the frame
/// origin when `q̈ = 0`, without gravity.
pub fn frame_jdot_qdot(
    model: &RobotModel,
    data: &mut DynData,
    q: &[Real],
    qd: &[Real],
    frame: usize,
) -> Vector6<Real> {
    let n = model.nq();
    assert!(q.len() == n && qd.len() == n);
    forward_kinematics(model, data, q);
    data.v[0] = Motion::ZERO;
    data.a[0] = Motion::ZERO;
    for i in 0..n {
        let b = i + 1;
        let p = model.joints[i].parent_body;
        let x = data.x_parent[i];
        let vj = data.s[i].scale(qd[i]);
        let v = x.motion_to_child(&data.v[p]).add(&vj);
        data.a[b] = x.motion_to_child(&data.a[p]).add(&v.cross_motion(&vj));
        data.v[b] = v;
    }
    classical_acceleration(model, data, frame, data.a[model.frames[frame].body])
}

/// `[a; ω̇]` (W) of the origin of `frame` from its body's velocity in `data.v` and the spatial
/// acceleration `a` (body coordinates) of that body.
fn classical_acceleration(
    model: &RobotModel,
    data: &DynData,
    frame: usize,
    a: Motion,
) -> Vector6<Real> {
    let b = model.frames[frame].body;
    let r = data.x_bf[frame].pos;
    let v = data.v[b];
    // spatial -> classical acceleration of the body-fixed point r
    let acc = a.v + a.w.cross(&r) + v.w.cross(&(v.v + v.w.cross(&r)));
    let rot = data.x_world[b].rot;
    let (al, aw) = (rot * acc, rot * a.w);
    Vector6::new(al.x, al.y, al.z, aw.x, aw.y, aw.z)
}

/// Everything the controller needs from the model at one state, with one forward pass
/// (Pinocchio's `computeAllTerms`): `data.tau = C(q,q̇)q̇ + φ(q)` (RNEA with q̈ = 0),
/// `data.mass_matrix = D(q)`, `data.jacobian = J` of `frame`; returns `J̇q̇`.
pub fn all_terms(
    model: &RobotModel,
    data: &mut DynData,
    q: &[Real],
    qd: &[Real],
    frame: usize,
) -> Vector6<Real> {
    let zeros = std::mem::take(&mut data.zeros);
    super::rnea::rnea(model, data, q, qd, zeros.as_slice());
    data.zeros = zeros;
    // the forward pass's accelerations include the fictitious base acceleration -g: remove
    // it (a pure translation, in body coordinates R_Wbᵀ(-g)) for J̇q̇
    let b = model.frames[frame].body;
    let mut a = data.a[b];
    a.v += data.x_world[b].rot.transpose() * model.gravity;
    let jd = classical_acceleration(model, data, frame, a);
    super::crba::crba_after_kinematics(model, data);
    jacobian_after_kinematics(model, data, frame);
    jd
}
