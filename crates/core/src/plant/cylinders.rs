//! The thrust cylinders (paper §2.3): dynamic tips on prismatic impulse joints with a
//! force-limited position motor (the oil column and the relief valve), commanded along their
//! schedule, and their own forces measured from the tips' motion over each step.
use super::env::Environment;
use super::multibody::Multibody;
use crate::scene::{self, Cylinder};
use crate::Real;
use rapier3d_f64::prelude::*;

/// A thrust cylinder in the world.
#[derive(Debug, Clone)]
pub struct Tip {
    pub cylinder: Cylinder,
    pub body: RigidBodyHandle,
    pub collider: ColliderHandle,
    /// The prismatic joint of an acting cylinder (idle ones are fixed bodies).
    pub joint: Option<ImpulseJointHandle>,
    /// Motor target stroke (m) and the cylinder's own force on its tip along its axis (N).
    pub stroke_cmd_m: Real,
    pub cylinder_force_n: Real,
    /// The tip's axial velocity at the start of the step (m/s).
    pub v_start: Real,
}

impl Environment {
    /// Sets the cylinders' motor targets for the step from `t` to `t + dt`: the schedule's
    /// stroke at `t + dt` (the motor spring acts at the end of the step), except that the
    /// relief valve stops the flow, so the target never leads the tip by more than one
    /// step's advance plus `force_limit / stiffness`. The pump's flow (the schedule's speed)
    /// goes on after the schedule's stroke is used, until the tip bottoms out at `stroke_m`:
    /// a loaded cylinder on its relief valve pushes at the set pressure whatever its stroke
    /// (issue 30; it had been a spring 35 µm ahead of its tip from 12.8 s, 676 N when the
    /// segment crept forward).
    ///
    /// Faults: a retreating tip's target runs back at the fault's speed from its last
    /// target; a stuck valve keeps the target ahead of the tip in position and speed, so
    /// that its motor sits at the force limit whatever the schedule.
    pub fn command_cylinders(&mut self, plant: &mut Multibody, t: Real) {
        let dt = plant.world.params.dt;
        let sched = scene::stroke_command(&self.cyl, t + dt);
        let started = t + dt > self.cyl.start_s;
        for a in 0..self.acting.len() {
            let (retreat, stuck) = (
                self.faults.tip_retreat.acts_on(a, t),
                self.faults.tip_stuck.acts_on(a, t),
            );
            let tip = &mut self.tips[self.acting[a]];
            let y = plant.world.bodies[tip.body].translation().y;
            let stroke = y - tip.cylinder.p0_W.y;
            let flow = started && stroke < self.cyl.stroke_m;
            let v_cmd = if flow { self.cyl.speed_m_s } else { 0.0 };
            let lead = self.cyl.force_limit_n / self.cyl.stiffness_n_m + v_cmd * dt;
            let (cmd, v_cmd) = if retreat {
                let v = self.faults.tip_retreat.speed_m_s;
                ((tip.stroke_cmd_m - v * dt).max(0.0), -v)
            } else if stuck {
                // no flow control: rapier's motor is a soft velocity constraint, so a target
                // speed 1 m/s above the tip's (20 kN for a 20 kg tip in one step) keeps
                // its impulse at the force limit
                let v_tip = plant.world.bodies[tip.body].linvel().y;
                (
                    stroke + 2.0 * self.cyl.force_limit_n / self.cyl.stiffness_n_m,
                    v_tip + 1.0,
                )
            } else {
                (sched.min(stroke + lead), v_cmd)
            };
            tip.stroke_cmd_m = cmd;
            tip.v_start = plant.world.bodies[tip.body].linvel().y;
            if let Some(j) = tip.joint {
                let joint = plant.world.impulse_joints.get_mut(j, false).unwrap();
                joint.data.set_motor(
                    JointAxis::LinX,
                    cmd,
                    v_cmd,
                    self.cyl.stiffness_n_m,
                    self.cyl.damping_n_s_m,
                );
            }
        }
    }

    /// The cylinders' own forces (from the motor impulses of the last step).
    pub fn read_cylinders(&mut self, plant: &Multibody) {
        // Newton on the tip along its axis over the step: m Δv/dt = F_cyl + F_contact, the
        // contact on the tip being minus the tip source's force on the segment. (Rapier's
        // motor impulse is the last substep's and includes its warm start: it read -242.6 N
        // against a 248.9 N push at 4 iterations.)
        let dt = plant.world.params.dt;
        let m = self.cyl.tip_mass_kg;
        for (a, k) in self.acting.iter().enumerate() {
            let tip = &mut self.tips[*k];
            let v = plant.world.bodies[tip.body].linvel().y;
            tip.cylinder_force_n = m * (v - tip.v_start) / dt + self.sources[1 + a].force_W.y;
        }
    }
}
