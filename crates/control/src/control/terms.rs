//! Stages 1, 2a and 2b of the controller: the model's terms at the control point, the
//! constraint frame from the tips that act, the sensed wrench.
use super::{payload, HybridController, Sensed};
use crate::dynamics::{jacobian, kinematics};
use crate::scene::acting_constraint_frame;
use crate::sensor::Measurements;
use crate::Real;
use nalgebra::{Matrix3, Matrix6, Rotation3, UnitQuaternion, Vector3, Vector6};

type V3 = Vector3<Real>;

/// The model's terms at one update, on the free joints. `J`, `jdqd` and `twist` are those of
/// the control point F (the segment frame T moved by `controller.control_point`).
pub(super) struct Terms {
    pub(super) J: Matrix6<Real>,
    pub(super) D: Matrix6<Real>,
    pub(super) jdqd: Vector6<Real>,
    pub(super) bias: [Real; 6],
    /// The model's joint friction at q̇ (viscous, the URDF damping), free joints.
    pub(super) fric: [Real; 6],
    pub(super) p_T: V3,
    /// The control point F in W (T's origin, or the leading face's centre).
    pub(super) p_F: V3,
    pub(super) q_T: UnitQuaternion<Real>,
    pub(super) R_WT: Matrix3<Real>,
    pub(super) p_S: V3,
    pub(super) R_WS: Matrix3<Real>,
    pub(super) twist: Vector6<Real>,
}

impl HybridController {
    /// Stage 1: the model's terms in one pass (RNEA with q̈ = 0, CRBA, J, J̇q̇), eq. (9),
    /// (11), (12), restricted to the free joints.
    pub(super) fn model_terms(&mut self, q: &[Real], qd: &[Real]) -> Terms {
        let seg = self.setup.segment_frame;
        let jdqd = jacobian::all_terms(&self.model, &mut self.data, q, qd, seg);
        let f = &self.free;
        let J = Matrix6::from_fn(|r, k| self.data.jacobian[(r, f[k])]);
        let D = Matrix6::from_fn(|r, k| self.data.mass_matrix[(f[r], f[k])]);
        let bias = std::array::from_fn(|k| self.data.tau[f[k]]);
        self.model.friction(qd, &mut self.fric);
        let fric = std::array::from_fn(|k| self.fric[f[k]]);
        let x_wt = kinematics::frame_pose(&self.model, &self.data, seg);
        let x_ws = kinematics::frame_pose(&self.model, &self.data, self.setup.sensor_frame);
        let qd6 = Vector6::from_fn(|k, _| qd[f[k]]);
        let (mut J, mut jdqd) = (J, jdqd);
        let r = x_wt.rot * self.control_offset_T;
        self.fill_redundant_terms(q, qd, &r);
        // with more than six free joints the twist is over all of them (once an update)
        let red_twist = self.redundant.as_ref().map(|red| red.twist());
        if self.control_offset_T != V3::zeros() {
            // a point r from T: v_F = v_T + ω × r, a_F = a_T + α × r + ω × (ω × r), with ω
            // of every free joint
            let w = match &red_twist {
                Some(t) => t.fixed_rows::<3>(3).into_owned(),
                None => J.fixed_rows::<3>(3) * qd6,
            };
            let rx = r.cross_matrix();
            let jv = J.fixed_rows::<3>(0) - rx * J.fixed_rows::<3>(3);
            J.fixed_rows_mut::<3>(0).copy_from(&jv);
            let a_lin =
                jdqd.fixed_rows::<3>(0) + jdqd.fixed_rows::<3>(3).cross(&r) + w.cross(&w.cross(&r));
            jdqd.fixed_rows_mut::<3>(0).copy_from(&a_lin);
        }
        let twist = red_twist.unwrap_or_else(|| J * qd6);
        Terms {
            J,
            D,
            jdqd,
            bias,
            fric,
            p_T: x_wt.pos,
            p_F: x_wt.pos + r,
            q_T: UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(x_wt.rot)),
            R_WT: x_wt.rot,
            p_S: x_ws.pos,
            R_WS: x_ws.rot,
            twist,
        }
    }

    /// The terms over every free joint when more than six are free (`redundant`), from the
    /// pass `model_terms` made: J of the control point `r` (W) from T, D̂, Ĉq̇ + φ̂, F̂_v q̇.
    fn fill_redundant_terms(&mut self, q: &[Real], qd: &[Real], r: &V3) {
        let Some(red) = &mut self.redundant else {
            return;
        };
        let d = &self.data;
        for (c, &k) in red.free.iter().enumerate() {
            let w = V3::new(d.jacobian[(3, k)], d.jacobian[(4, k)], d.jacobian[(5, k)]);
            // v_F = v_T + ω × r
            let v =
                V3::new(d.jacobian[(0, k)], d.jacobian[(1, k)], d.jacobian[(2, k)]) + w.cross(r);
            for row in 0..3 {
                red.j[(row, c)] = v[row];
                red.j[(row + 3, c)] = w[row];
            }
            for (c2, &k2) in red.free.iter().enumerate() {
                red.d[(c, c2)] = d.mass_matrix[(k, k2)];
            }
            red.bias[c] = d.tau[k];
            red.fric[c] = self.fric[k];
            red.q[c] = q[k];
            red.qd[c] = qd[k];
        }
    }

    /// Stage 2a: C from the tips that act (eq. 7-8 on the estimated segment pose), which the
    /// strokes and the cylinder geometry place; from every tip if none does.
    pub(super) fn constraint_frame(&mut self, strokes: &[Real], x: &Terms) -> (V3, Matrix3<Real>) {
        self.setup.cylinders.tips_into(strokes, &mut self.tips_W);
        acting_constraint_frame(
            &self.setup.reach,
            &self.tips_W,
            &x.p_T,
            &x.R_WT,
            &mut self.acting_W,
        )
    }

    /// Stage 2b: the supervised F/T reading, less the payload (flange sensor), moved to the
    /// control point F (W) and into C. Also returns the raw and the compensated readings
    /// `[f; τ]` in S.
    pub(super) fn sense_wrench(
        &mut self,
        m: &Measurements,
        x: &Terms,
        R_WC: &Matrix3<Real>,
    ) -> (Sensed, [Real; 6], [Real; 6]) {
        if self.cfg.force_source == crate::scenario::ForceSource::Observer {
            return self.observed(x, R_WC);
        }
        let held = self.ft.check(&m.ft);
        let (f, t) = (self.ft.force_S, self.ft.torque_S);
        let raw = Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z);
        let w = match &mut self.payload {
            Some(p) => p.compensate(
                m.t,
                &raw,
                held,
                &payload::Motion {
                    p_S: &x.p_S,
                    R_WS: &x.R_WS,
                    p_F: &x.p_F,
                    twist_F: &x.twist,
                },
            ),
            None => raw,
        };
        let f_W = x.R_WS * w.fixed_rows::<3>(0);
        let t_F = x.R_WS * w.fixed_rows::<3>(3) + (x.p_S - x.p_F).cross(&f_W);
        let sensed = sensed(f_W, t_F, R_WC, held);
        let arr = |v: &Vector6<Real>| [v[0], v[1], v[2], v[3], v[4], v[5]];
        (sensed, arr(&raw), arr(&w))
    }

    /// The observer's estimate as the sensed wrench (`force_source = "observer"`; the F/T
    /// reading is not looked at, and nothing is held). The raw reading is zero; the
    /// "compensated" one is the estimate in S about S, what the laws close on, so that the
    /// metrics and the trace judge the wrench the loop used.
    fn observed(&self, x: &Terms, R_WC: &Matrix3<Real>) -> (Sensed, [Real; 6], [Real; 6]) {
        let w = &self.sensorless.last.wrench_W;
        let (f_W, t_F) = (V3::new(w[0], w[1], w[2]), V3::new(w[3], w[4], w[5]));
        let rs = x.R_WS.transpose();
        let f_S = rs * f_W;
        let t_S = rs * (t_F + (x.p_F - x.p_S).cross(&f_W));
        let comp = [f_S.x, f_S.y, f_S.z, t_S.x, t_S.y, t_S.z];
        (sensed(f_W, t_F, R_WC, false), [0.0; 6], comp)
    }

    /// The observer's estimate in C about the control point (for the trace).
    pub(super) fn estimate_C(&self, R_WC: &Matrix3<Real>) -> [Real; 6] {
        let w = &self.sensorless.last.wrench_W;
        let rc = R_WC.transpose();
        let f = rc * V3::new(w[0], w[1], w[2]);
        let t = rc * V3::new(w[3], w[4], w[5]);
        [f.x, f.y, f.z, t.x, t.y, t.z]
    }
}

/// The sensed wrench from a force in W and a torque about the control point, with its
/// expression in C.
fn sensed(f_W: V3, t_F: V3, R_WC: &Matrix3<Real>, held: bool) -> Sensed {
    let rc = R_WC.transpose();
    let F_C = Vector6::from_iterator((rc * f_W).iter().chain((rc * t_F).iter()).copied());
    Sensed {
        f_W,
        t_F,
        F_C,
        held,
    }
}
