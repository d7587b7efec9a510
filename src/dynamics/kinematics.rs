//! Forward kinematics: `X_W b` of every body and `X_W F` of any frame.
use super::spatial::{Xform, M3, V3};
use super::DynData;
use crate::model::{JointKind, RobotModel};
use crate::Real;

/// Rotation by `angle` about the unit `axis` (Rodrigues).
#[inline]
pub fn axis_angle(axis: &V3, angle: Real) -> M3 {
    let (s, c) = angle.sin_cos();
    let k = M3::new(
        0.0, -axis.z, axis.y, axis.z, 0.0, -axis.x, -axis.y, axis.x, 0.0,
    );
    M3::identity() + k * s + k * k * (1.0 - c)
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

/// Computes `data.x_parent` and `data.x_world` for configuration `q` (length n).
pub fn forward_kinematics(model: &RobotModel, data: &mut DynData, q: &[Real]) {
    assert_eq!(q.len(), model.nq(), "q has the wrong length");
    data.x_world[0] = Xform::IDENTITY;
    for i in 0..model.nq() {
        let x = joint_xform(model, &data.x_pj[i], i, q[i]);
        data.x_parent[i] = x;
        data.x_world[i + 1] = data.x_world[model.joints[i].parent_body].compose(&x);
    }
}

/// `X_W F` of frame `frame` after [`forward_kinematics`].
pub fn frame_pose(model: &RobotModel, data: &DynData, frame: usize) -> Xform {
    let f = &model.frames[frame];
    data.x_world[f.body].compose(&data.x_bf[frame])
}
