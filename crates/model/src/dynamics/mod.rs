//! Rigid-body algorithms on a [`RobotModel`], one algorithm a file (Featherstone 2008):
//! [`kinematics`] (forward kinematics of every body and frame), [`rnea`] (inverse dynamics,
//! ch. 5), [`crba`] (mass matrix, ch. 6), [`jacobian`] (frame Jacobian of paper eq. 11 and
//! `J̇q̇` of eq. 12). Model and data apart: the model is never changed; scratch lives in
//! [`DynData`], made once with [`DynData::new`]. After that no call allocates.
//!
//! Conventions: body `i + 1` is moved by joint `i`; body frames are the child link frames of
//! their joints; the root body 0 is fixed at the world origin (W). Generalized vectors are
//! indexed in joint order.
pub mod crba;
pub mod jacobian;
pub mod kinematics;
pub mod linalg;
pub mod payload;
pub mod rnea;
pub mod spatial;

use crate::model::{JointKind, RobotModel};
use crate::Real;
use nalgebra::{DMatrix, DVector};
pub use spatial::{Force, Inertia, Motion, OriginInertia, Xform};

/// Scratch and results of the algorithms, sized for one model.
#[derive(Debug, Clone)]
pub struct DynData {
    /// `X_λ(i) i` per joint: pose of body i+1 in its parent body.
    pub x_parent: Vec<Xform>,
    /// `X_W b` per body (index 0 = root).
    pub x_world: Vec<Xform>,
    /// Spatial velocity / acceleration / force per body, in body coordinates.
    pub v: Vec<Motion>,
    pub a: Vec<Motion>,
    pub f: Vec<Force>,
    /// Composite inertias (CRBA) per body, about the body's origin.
    pub ic: Vec<OriginInertia>,
    /// Body inertias in body frames (constant, from the model), about the COM and (for the
    /// CRBA) about the body's origin.
    pub inertia: Vec<Inertia>,
    pub inertia_o: Vec<OriginInertia>,
    /// Joint motion subspace in the body frame.
    pub s: Vec<Motion>,
    /// RNEA output τ (n).
    pub tau: DVector<Real>,
    /// CRBA output D(q) (n x n).
    pub mass_matrix: DMatrix<Real>,
    /// Frame Jacobian (6 x n, rows [v; ω] in W).
    pub jacobian: DMatrix<Real>,
    /// Scratch: zero vector of size n.
    pub zeros: DVector<Real>,
    /// The model's fixed placements as rotation matrices (converted once, not per call):
    /// joint frames in their parent bodies, and every frame in its body.
    pub x_pj: Vec<Xform>,
    pub x_bf: Vec<Xform>,
    /// `ancestor[a * n + b]`: joint `a` is on the path from the root to joint `b`.
    pub ancestor: Vec<bool>,
    /// CRBA does not compute the rows and columns of the first `locked_leading` joints
    /// (they keep what they held: zero in a fresh `DynData`); a caller that keeps those
    /// joints locked, like the controller with q0, needs only the rest, which is bit for bit
    /// the same either way. Default 0.
    pub locked_leading: usize,
    /// The joint value `x_parent[i]` was computed for (bits; NaN = none yet): a joint whose
    /// value is unchanged since the last call (a locked one, like q0) reuses its transform.
    pub x_parent_q: Vec<u64>,
}

impl DynData {
    pub fn new(model: &RobotModel) -> Self {
        let n = model.nq();
        let nb = n + 1;
        let inertia: Vec<Inertia> = model
            .bodies
            .iter()
            .map(|b| Inertia {
                m: b.mass,
                c: b.com,
                ic: b.inertia,
            })
            .collect();
        let inertia_o = inertia.iter().map(OriginInertia::from_com).collect();
        let s = model
            .joints
            .iter()
            .map(|j| match j.kind {
                JointKind::Revolute => Motion {
                    w: j.axis,
                    v: spatial::V3::zeros(),
                },
                _ => Motion {
                    w: spatial::V3::zeros(),
                    v: j.axis,
                },
            })
            .collect();
        DynData {
            x_parent: vec![Xform::IDENTITY; n],
            x_world: vec![Xform::IDENTITY; nb],
            v: vec![Motion::ZERO; nb],
            a: vec![Motion::ZERO; nb],
            f: vec![Force::ZERO; nb],
            ic: vec![OriginInertia::ZERO; nb],
            inertia,
            inertia_o,
            s,
            tau: DVector::zeros(n),
            mass_matrix: DMatrix::zeros(n, n),
            jacobian: DMatrix::zeros(6, n),
            zeros: DVector::zeros(n),
            x_pj: model
                .joints
                .iter()
                .map(|j| Xform::from_iso(&j.X_PJ))
                .collect(),
            x_bf: model
                .frames
                .iter()
                .map(|f| Xform::from_iso(&f.X_BF))
                .collect(),
            ancestor: (0..n * n)
                .map(|k| crba::is_ancestor(model, k / n.max(1), k % n.max(1)))
                .collect(),
            locked_leading: 0,
            x_parent_q: vec![Real::NAN.to_bits(); n],
        }
    }
}

/// Gravity vector `φ(q)` (paper eq. 1) = RNEA(q, 0, 0), written into `out`.
pub fn gravity(model: &RobotModel, data: &mut DynData, q: &[Real], out: &mut [Real]) {
    let zeros = std::mem::take(&mut data.zeros);
    rnea::rnea(model, data, q, zeros.as_slice(), zeros.as_slice());
    out.copy_from_slice(data.tau.as_slice());
    data.zeros = zeros;
}

/// Bias `C(q,q̇)q̇ + φ(q)` = RNEA(q, q̇, 0), written into `out`.
pub fn bias(model: &RobotModel, data: &mut DynData, q: &[Real], qd: &[Real], out: &mut [Real]) {
    let zeros = std::mem::take(&mut data.zeros);
    rnea::rnea(model, data, q, qd, zeros.as_slice());
    out.copy_from_slice(data.tau.as_slice());
    data.zeros = zeros;
}

/// Coriolis and centrifugal vector `C(q,q̇)q̇` = RNEA(q, q̇, 0) - RNEA(q, 0, 0), into `out`.
pub fn coriolis(model: &RobotModel, data: &mut DynData, q: &[Real], qd: &[Real], out: &mut [Real]) {
    gravity(model, data, q, out);
    let zeros = std::mem::take(&mut data.zeros);
    rnea::rnea(model, data, q, qd, zeros.as_slice());
    for (o, t) in out.iter_mut().zip(data.tau.iter()) {
        *o = t - *o;
    }
    data.zeros = zeros;
}
