//! The loop's checks on one run's state: the health checks that stop a diverging run, the
//! trace's fault bits, the joint speed ratio, and the true final state the summary judges.
use super::stages::Loop;
use crate::model::Iso;
use crate::report::FinalState;
use crate::scenario::fault_bits;
use crate::Real;
use nalgebra::{Rotation3, UnitQuaternion};

impl Loop {
    /// The largest |q̇| / URDF velocity limit over the free joints (0 without limits).
    pub(super) fn speed_ratio(&self) -> Real {
        let j = &self.b.nominal.joints;
        (self.free.iter())
            .filter(|&&k| j[k].velocity.is_finite())
            .map(|&k| self.qd[k].abs() / j[k].velocity)
            .fold(0.0, Real::max)
    }

    /// The trace's `faults` column: which injected faults act at time `t`.
    pub(super) fn fault_bits(&self, t: Real) -> u32 {
        use fault_bits::*;
        let f = &self.b.scenario.faults;
        let n = self.b.plant.truth().n_tips();
        let mut bits = 0;
        for (on, bit) in [
            (self.ft.dropout_active(t), FT_DROPOUT),
            (self.meas.ft.saturated, FT_SATURATED),
            (self.ft.bias_step_active(t), FT_BIAS_STEP),
            ((0..n).any(|a| f.tip_retreat.acts_on(a, t)), TIP_RETREAT),
            ((0..n).any(|a| f.tip_stuck.acts_on(a, t)), TIP_STUCK),
            (self.enc.glitch_active(t), ENCODER_GLITCH),
        ] {
            if on {
                bits |= bit;
            }
        }
        bits
    }

    /// Health: a non-finite state or effort, or a runaway joint speed, stops the run.
    pub(super) fn health(&self, t: Real) -> Option<String> {
        let sim = &self.b.scenario.sim;
        let name = |k: usize| &self.b.nominal.joints[k].name;
        let (q, qd, tau) = (&self.q, &self.qd, &self.tau);
        if let Some(&k) = (self.free.iter())
            .find(|&&k| !q[k].is_finite() || !qd[k].is_finite() || !tau[k].is_finite())
        {
            return Some(format!(
                "non-finite state or torque at joint {} (t = {t:.3} s)",
                name(k)
            ));
        }
        for &k in &self.free {
            let limit = self.b.nominal.joints[k].velocity;
            let bound = if limit.is_finite() {
                sim.speed_limit_factor * limit
            } else {
                sim.max_joint_speed
            };
            if qd[k].abs() > bound {
                let what = if limit.is_finite() {
                    format!(
                        "sim.speed_limit_factor {} x its URDF limit {limit}",
                        sim.speed_limit_factor
                    )
                } else {
                    "sim.max_joint_speed".to_string()
                };
                return Some(format!(
                    "runaway: |q̇| of joint {} = {:.3} > {bound} ({what}) (t = {t:.3} s)",
                    name(k),
                    qd[k],
                ));
            }
        }
        let truth = self.b.plant.truth();
        if let Some((i, s)) = (truth.sources().iter().enumerate())
            .find(|(_, s)| !(s.force_W.norm() <= sim.max_contact_force_n))
        {
            let what = if i == 0 {
                "the ring".to_string()
            } else if i > truth.n_tips() {
                "the placed neighbours".to_string()
            } else {
                format!("tip {}", i - 1)
            };
            return Some(format!(
                "runaway contact: {what}'s force {:.0} N > sim.max_contact_force_n {} (t = {t:.3} s)",
                s.force_W.norm(),
                sim.max_contact_force_n
            ));
        }
        None
    }

    /// The true final state: face angle and gap, and the in-plane offsets of the truth and
    /// of the estimate.
    pub(super) fn final_state(&self) -> FinalState {
        let truth = self.b.plant.truth();
        let (fa, fg) = truth.face_metrics();
        let t = truth.in_plane(&truth.segment_pose());
        let inplane_estimate = match self.reported().0 {
            Some(e) => {
                let est = Iso::from_parts(
                    nalgebra::Translation3::from(e.p_WT),
                    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(e.R_WT)),
                );
                let e = truth.in_plane(&est);
                (e.radial_m, e.tangential_m)
            }
            None => (Real::NAN, Real::NAN),
        };
        FinalState {
            face_angle_rad: fa,
            face_gap_m: fg,
            inplane: (t.radial_m, t.tangential_m),
            inplane_estimate,
        }
    }
}
