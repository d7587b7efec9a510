//! Composite Rigid Body Algorithm: the joint-space mass matrix `D(q)` (Featherstone 2008,
//! §6.2, Table 6.2).
use super::kinematics::forward_kinematics;
use super::DynData;
use crate::model::RobotModel;
use crate::Real;
use nalgebra::DMatrix;

/// `D(q)` (n x n, symmetric positive definite) into `data.mass_matrix`; also runs
/// forward kinematics for `q`.
pub fn crba<'a>(model: &RobotModel, data: &'a mut DynData, q: &[Real]) -> &'a DMatrix<Real> {
    forward_kinematics(model, data, q);
    crba_after_kinematics(model, data)
}

/// CRBA on the `x_parent` already in `data` (from [`forward_kinematics`] or RNEA).
pub fn crba_after_kinematics<'a>(model: &RobotModel, data: &'a mut DynData) -> &'a DMatrix<Real> {
    let n = model.nq();
    for b in 0..=n {
        data.ic[b] = data.inertia_o[b];
    }
    let locked = data.locked_leading.min(n);
    // Backward pass: composite inertia of each subtree, in its body's frame (not into the
    // bodies of locked leading joints: only their own columns would use it).
    for i in (0..n).rev() {
        let p = model.joints[i].parent_body;
        if p != 0 && p - 1 >= locked {
            let c = data.ic[i + 1].to_parent(&data.x_parent[i]);
            data.ic[p] = data.ic[p].add(&c);
        }
    }
    // Columns: F = I^c_i S_i carried to each ancestor j: D_ij = S_j · F.
    for i in locked..n {
        let mut f = data.ic[i + 1].mul(&data.s[i]);
        data.mass_matrix[(i, i)] = data.s[i].dot(&f);
        let mut j = i;
        loop {
            let p = model.joints[j].parent_body;
            if p == 0 || p - 1 < locked {
                break;
            }
            f = data.x_parent[j].force_to_parent(&f);
            j = p - 1;
            let dij = data.s[j].dot(&f);
            data.mass_matrix[(i, j)] = dij;
            data.mass_matrix[(j, i)] = dij;
        }
    }
    // entries between joints on different branches are zero
    for i in 0..n {
        for j in 0..i {
            if !data.ancestor[j * n + i] {
                data.mass_matrix[(i, j)] = 0.0;
                data.mass_matrix[(j, i)] = 0.0;
            }
        }
    }
    &data.mass_matrix
}

/// Is joint `a` on the path from the root to joint `b` (or `a == b`)?
pub fn is_ancestor(model: &RobotModel, a: usize, b: usize) -> bool {
    let mut j = b;
    loop {
        if j == a {
            return true;
        }
        let p = model.joints[j].parent_body;
        if p == 0 {
            return false;
        }
        j = p - 1;
    }
}
