//! Recursive Newton-Euler Algorithm: inverse dynamics (Featherstone 2008, §5.3, Table 5.1).
use super::kinematics::{update_x_parent, update_x_world};
use super::spatial::Motion;
use super::DynData;
use crate::model::RobotModel;
use crate::Real;
use nalgebra::DVector;

/// `τ = D(q)q̈ + C(q,q̇)q̇ + φ(q)` (rigid-body terms only, no friction) into `data.tau`.
/// Also leaves `x_parent`, `x_world` and the body velocities `v` of `(q, q̇)` in `data`.
pub fn rnea<'a>(
    model: &RobotModel,
    data: &'a mut DynData,
    q: &[Real],
    qd: &[Real],
    qdd: &[Real],
) -> &'a DVector<Real> {
    let n = model.nq();
    assert!(
        q.len() == n && qd.len() == n && qdd.len() == n,
        "rnea: vectors must have length {n}"
    );
    // Forward pass: velocities and accelerations from the root out; gravity enters as a
    // fictitious upward acceleration of the fixed root, a_0 = -g.
    data.v[0] = Motion::ZERO;
    data.a[0] = Motion {
        w: Default::default(),
        v: -model.gravity,
    };
    data.x_world[0] = super::Xform::IDENTITY;
    for i in 0..n {
        let b = i + 1;
        let p = model.joints[i].parent_body;
        let x = update_x_parent(model, data, i, q[i]);
        update_x_world(model, data, i, &x);
        let s = data.s[i];
        let vj = s.scale(qd[i]);
        let v = x.motion_to_child(&data.v[p]).add(&vj);
        let a = x
            .motion_to_child(&data.a[p])
            .add(&s.scale(qdd[i]))
            .add(&v.cross_motion(&vj));
        let inertia = &data.inertia[b];
        data.f[b] = inertia.mul(&a).add(&v.cross_force(&inertia.mul(&v)));
        data.v[b] = v;
        data.a[b] = a;
    }
    // Backward pass: joint forces from the leaves in.
    for i in (0..n).rev() {
        let b = i + 1;
        data.tau[i] = data.s[i].dot(&data.f[b]);
        let p = model.joints[i].parent_body;
        if p != 0 {
            let fp = data.x_parent[i].force_to_parent(&data.f[b]);
            data.f[p] = data.f[p].add(&fp);
        }
    }
    &data.tau
}
