//! Stage 5 of an update: the law of every C axis (eq. 19-24), blended by the selection
//! (eq. 14, 21).
use super::{laws, travel, HybridController, Sensed, Terms, V3};
use crate::scenario::Law;
use crate::Real;
use nalgebra::{Matrix3, Vector6};

impl HybridController {
    /// Stage 5: the laws of every C axis, blended by S (eq. 14, 21). Returns `a` in C and
    /// the selection diagonal.
    pub(super) fn laws(
        &mut self,
        x: &Terms,
        w: &Sensed,
        p_C: V3,
        R_WC: &Matrix3<Real>,
        s_y: Real,
        hold: bool,
    ) -> (Vector6<Real>, [Real; 6]) {
        let c = &self.cfg;
        let rc = R_WC.transpose();
        // errors in C: pose towards the hold pose, velocity absolute and (for the force law)
        // relative to the moving C
        let v_C = match self.prev_c {
            Some(prev) => (p_C - prev) / self.dt,
            None => V3::zeros(),
        };
        self.prev_c = Some(p_C);
        let (p_d, q_d) = self.p_d.expect("set by the supervision stage");
        let e_p = rc * (p_d - x.p_F);
        let e_o = rc * laws::quat_err(&q_d, &x.q_T);
        let mut e = Vector6::new(e_p.x, e_p.y, e_p.z, e_o.x, e_o.y, e_o.z);
        if let Some((_, Some((step, roll)))) = self.align {
            // the radial axis and the roll about C.y servo the measured step
            // against the ring behind to zero
            if self.laws[0] == Law::Position {
                e[0] = -step;
            }
            if self.laws[4] == Law::Position {
                e[4] = -roll;
            }
        }
        let (v_T, w_T) = (x.twist.fixed_rows::<3>(0), x.twist.fixed_rows::<3>(3));
        let vel = Vector6::from_iterator((rc * v_T).iter().chain((rc * w_T).iter()).copied());
        let v_Cc = rc * v_C;
        let vel_rel = vel - Vector6::new(v_Cc.x, v_Cc.y, v_Cc.z, 0.0, 0.0, 0.0);
        if s_y > 0.0 && !self.engaged {
            self.engaged = true;
            for a in &mut self.axes {
                a.x_rel = 0.0;
            }
        }
        if self.engaged {
            for (a, v) in self.axes.iter_mut().zip(vel_rel.iter()) {
                a.x_rel += v * self.dt;
            }
        }
        let h = -w.F_C; // the paper's f: segment on environment
                        // the feed-forward of a trajectory in C, once an update
        let ff_C = (self.ff_W.as_ref()).map(|(v, a)| (travel::rot6(&rc, v), travel::rot6(&rc, a)));
        let mut a = Vector6::zeros();
        let mut s_diag = [0.0; 6];
        for i in 0..6 {
            let g = &c.position;
            let (p_gain, d_gain) = if i < 3 {
                (g.p_l, g.d_l)
            } else {
                (g.p_o, g.d_o)
            };
            let law = self.laws[i];
            let st = &mut self.axes[i];
            let mut a_p = match &ff_C {
                // eq. (19)-(20) on a trajectory: ẍ_d + D(ẋ_d − ẋ) + P(x_d − x)
                Some((vd, ad)) => ad[i] + laws::position(e[i], vel[i] - vd[i], p_gain, d_gain),
                None => laws::position(e[i], vel[i], p_gain, d_gain),
            };
            if law == Law::Position && c.position_ki > 0.0 {
                st.pos_int += e[i] * self.dt;
                a_p += c.position_ki * st.pos_int;
            }
            let s_i = if laws::selected(law) { s_y } else { 0.0 };
            s_diag[i] = s_i;
            let a_f = match law {
                _ if hold => st.a_f_last,
                Law::Position => 0.0,
                Law::Force => {
                    let h_d = if i == 1 { -c.f_d_n } else { 0.0 };
                    let e_f = h_d - h[i];
                    st.force_int += s_i * e_f * self.dt;
                    laws::force(e_f, st.force_int, vel_rel[i], st.x_rel, &c.force)
                }
                Law::Impedance => {
                    let (m, d, p) = laws::impedance_gains(&c.impedance, i);
                    // a set-point offset along C (a ring segment pressed into its neighbour)
                    let off = if i < 3 {
                        c.impedance_setpoint_C_m[i]
                    } else {
                        0.0
                    };
                    let e_i = if off != 0.0 { e[i] + off } else { e[i] };
                    laws::impedance(e_i, vel[i], h[i], m, d, p)
                }
            };
            if !hold {
                st.a_f_last = a_f;
            }
            a[i] = (1.0 - s_i) * a_p + s_i * a_f;
        }
        (a, s_diag)
    }
}
