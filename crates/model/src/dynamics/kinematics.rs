//! Forward kinematics: `X_W b` of every body and `X_W F` of any frame.
use super::spatial::{Xform, M3, V3};
use super::DynData;
use crate::model::{JointKind, RobotModel};
use crate::Real;

/// Rotation by `angle` about the unit `axis` (Rodrigues).
#[inline]
pub fn axis_angle(axis: &V3, angle: Real) -> M3 {
    // R = c I + s [a]x + (1 - c) a aᵀ (|a| = 1)
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    let (x, y, z) = (axis.x, axis.y, axis.z);
    M3::new(
        c + t * x * x,
        t * x * y - s * z,
        t * x * z + s * y,
        t * x * y + s * z,
        c + t * y * y,
        t * y * z - s * x,
        t * x * z - s * y,
        t * y * z + s * x,
        c + t * z * z,
    )
}

/// `X_λ(i) i(q_i)`: the fixed placement of joint `i` (`x_pj`, from [`DynData::x_pj`]) times
/// its motion.
#[inline]
pub fn joint_xform(model: &RobotModel, x_pj: &Xform, i: usize, q: Real) -> Xform {
    let j = &model.joints[i];
    let x_j = match j.kind {
        JointKind::Revolute => Xform {
            rot: axis_angle(&j.axis, q),
            pos: V3::zeros(),
        },
        JointKind::Prismatic => Xform {
            rot: M3::identity(),
            pos: j.axis * q,
        },
        JointKind::Fixed => Xform::IDENTITY,
    };
    x_pj.compose(&x_j)
}

/// `data.x_parent[i]` for joint value `q`, recomputed only if `q` changed since the last
/// call (bit for bit the same transform either way).
#[inline]
pub fn update_x_parent(model: &RobotModel, data: &mut DynData, i: usize, q: Real) -> Xform {
    if data.x_parent_q[i] != q.to_bits() {
        data.x_parent[i] = joint_xform(model, &data.x_pj[i], i, q);
        data.x_parent_q[i] = q.to_bits();
    }
    data.x_parent[i]
}

/// `X_W b` of body `i + 1` from its parent's and `x = X_λ(i) i` (the root is W itself).
#[inline]
pub fn update_x_world(model: &RobotModel, data: &mut DynData, i: usize, x: &Xform) {
    let p = model.joints[i].parent_body;
    data.x_world[i + 1] = if p == 0 {
        *x
    } else {
        data.x_world[p].compose(x)
    };
}

/// Computes `data.x_parent` and `data.x_world` for configuration `q` (length n).
pub fn forward_kinematics(model: &RobotModel, data: &mut DynData, q: &[Real]) {
    assert_eq!(q.len(), model.nq(), "q has the wrong length");
    data.x_world[0] = Xform::IDENTITY;
    for i in 0..model.nq() {
        let x = update_x_parent(model, data, i, q[i]);
        update_x_world(model, data, i, &x);
    }
}

/// `X_W F` of frame `frame` after [`forward_kinematics`].
pub fn frame_pose(model: &RobotModel, data: &DynData, frame: usize) -> Xform {
    let f = &model.frames[frame];
    data.x_world[f.body].compose(&data.x_bf[frame])
}
