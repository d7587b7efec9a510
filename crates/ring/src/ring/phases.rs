//! The two runs of a segment's placement in a ring (issue 18): its poses, the erector's
//! joints for them, and the travel's and the placement's scenarios.
use super::build::Geometry;
use super::plan::Slot;
use crate::model::{Iso, RobotModel};
use crate::scenario::{RingBuild, Scenario};
use crate::scene::{around, sector_pose};
use crate::sim;
use crate::Real;
use nalgebra::{Translation3, Vector3};

type V3 = Vector3<Real>;

/// The hold after the travel's last move (s): the segment settles before the brake locks.
pub(super) const TRAVEL_SETTLE_S: Real = 1.0;
/// When the cylinders start advancing in a placement (s).
pub(super) const CYLINDERS_START_S: Real = 0.5;

/// A slot's poses of the segment frame (W) and the directions they are built on.
pub(super) struct Poses {
    /// Nominal bolted, the placement's start, the travel's approach below it, the pick-up.
    pub(super) bolted: Iso,
    pub(super) start: Iso,
    pub(super) approach: Iso,
    pub(super) pick: Iso,
    /// The lift from the approach to the start (W, m).
    pub(super) lift: V3,
    pub(super) radial: V3,
    /// `d around / dθ`: towards increasing angle.
    pub(super) tangent: V3,
    /// How far in front of its bolted pose the placement starts (m).
    pub(super) back: Real,
}

/// The poses of slot `s`, its placed neighbour on `side` (+1 higher angle, -1 lower, 0 none).
pub(super) fn poses(geo: &Geometry, rb: &RingBuild, s: &Slot, side: Real) -> Poses {
    let radial = around(s.angle);
    let tangent = V3::new(s.angle.cos(), 0.0, -s.angle.sin());
    let bolted = geo.final_pose(s);
    let back = if s.key { rb.key_insertion_m } else { rb.push_m };
    let shift = |p: &Iso, d: V3| Translation3::from(d) * p;
    let start = shift(&bolted, -V3::y() * back - tangent * side * rb.side_offset_m);
    // the lift into the slot: along the joint face of the placed neighbour (its radial
    // plane: the side slides parallel to it), else along the centre line
    let lift_dir = match side {
        0.0 => radial,
        sd => around(s.angle + sd * s.phi / 2.0),
    };
    let lift = lift_dir * rb.approach_radial_m;
    let pick_angle = rb.pickup_angle_deg.to_radians();
    let pick = sector_pose(&geo.sector(s), pick_angle, start.translation.vector.y);
    Poses {
        approach: shift(&start, -lift),
        pick: shift(&pick, -around(pick_angle) * rb.pickup_radial_m),
        bolted,
        start,
        lift,
        radial,
        tangent,
        back,
    }
}

/// The erector's model the poses are solved on, its segment frame and placement locks.
pub(super) struct Kinematics {
    pub(super) model: RobotModel,
    pub(super) frame: usize,
    pub(super) locks: Vec<usize>,
    pub(super) guess: Vec<Real>,
}

impl Kinematics {
    /// `target` solved with the first joint at `angle` (the erector's own convention).
    pub(super) fn solve(
        &self,
        base: &Scenario,
        k: usize,
        angle: Real,
        target: &Iso,
    ) -> anyhow::Result<Vec<Real>> {
        let mut guess = self.guess.clone();
        guess[0] = angle;
        sim::setup::solve_pose(&self.model, self.frame, &guess, &self.locks, target).map_err(
            |why| {
                // the scenario asks for a pose out of reach: bad input (exit 2)
                crate::error::Error::Input(format!(
                    "{}: ring_build: slot {k}: the erector cannot reach its pose: {}",
                    base.file.display(),
                    why.unwrap_or_else(|| "no joint configuration found (100 Newton steps)".into())
                ))
                .into()
            },
        )
    }
}

/// The joint move's duration from `from` to `to` with `base`'s travel limits.
pub(super) fn joint_move_s(base: &Scenario, m: &RobotModel, from: &[Real], to: &[Real]) -> Real {
    crate::control::travel::TravelSetup {
        cfg: crate::scenario::Travel {
            q_goal: to.to_vec(),
            start_s: 0.0,
            lift_W_m: [0.0; 3],
            ..base.travel.clone()
        },
        q_start: from.to_vec(),
    }
    .end_s(m)
}

/// `seconds` rounded up to whole steps of `dt`.
pub(super) fn whole_steps(seconds: Real, dt: Real) -> Real {
    (seconds / dt).ceil() * dt
}

/// The travel run: every joint free from the pick-up, the joint move to the approach, the
/// lift; the cylinders held retracted.
pub(super) fn travel_scenario(
    seg: &Scenario,
    q_pick: &[Real],
    q_approach: &[Real],
    p: &Poses,
    m: &RobotModel,
) -> Scenario {
    let mut tr = seg.clone();
    tr.name = format!("{}_travel", seg.name);
    tr.robot.q0_rad = q_pick[0];
    tr.robot.q_start = q_pick[1..].to_vec();
    tr.robot.locked_joints = Some(Vec::new());
    tr.travel.q_goal = q_approach.to_vec();
    tr.travel.lift_W_m = [p.lift.x, p.lift.y, p.lift.z];
    tr.cylinders.start_s = 1.0e9;
    let setup = crate::control::travel::TravelSetup {
        cfg: tr.travel.clone(),
        q_start: q_pick.to_vec(),
    };
    tr.sim.t_end_s = whole_steps(setup.end_s(m) + TRAVEL_SETTLE_S, tr.sim.dt_s);
    tr
}

/// The placement run: from where the travel left it (`q_end`), the placement's locks, the
/// cylinders pushing, pressed into the neighbour on `side`, the alignment sensing on.
pub(super) fn placement_scenario(
    seg: &Scenario,
    q_end: &[Real],
    side: Real,
    rb: &RingBuild,
    back: Real,
) -> Scenario {
    let mut pl = seg.clone();
    pl.name = format!("{}_place", seg.name);
    pl.robot.q0_rad = q_end[0];
    pl.robot.q_start = q_end[1..].to_vec();
    pl.cylinders.start_s = CYLINDERS_START_S;
    // towards +θ is -C.z (C.z = C.x × W.y)
    let press = side * (rb.side_offset_m + rb.press_m);
    pl.controller.impedance_setpoint_C_m = [0.0, 0.0, -press];
    pl.controller.alignment_hz = rb.alignment_hz;
    let c = &seg.cylinders;
    let t_contact = CYLINDERS_START_S + (c.start_gap_m + back) / c.speed_m_s;
    pl.sim.t_end_s = whole_steps(t_contact + rb.hold_s, pl.sim.dt_s);
    pl
}
