//! Building a ring (issue 18): every segment of the order from the feeder to its slot, each
//! in two engine runs with the segments already placed bolted to the ring:
//! - travel: every joint free (q0 turns the segment round the ring), a joint move from the
//!   pick-up posture to the approach one radially inside the slot, then the radial lift into
//!   the slot on the task-space position law ([`crate::control::travel`]), the slot's
//!   thrust cylinders retracted;
//! - placement: from where the travel left it, the erector's placement locks (q0 by
//!   default), the cylinders push the segment onto the ring behind, the laws of the paper
//!   bring it flush, the tangential impedance presses it into its placed neighbour; the
//!   pose at the end of the hold is the one bolted (the bolting itself, and the release, are
//!   not simulated: a frictionless contact cannot hold a released segment).
use super::phases::{joint_move_s, placement_scenario, poses, travel_scenario, Kinematics};
use super::plan::{self, Slot};
pub use super::record::SegmentRecord;
use crate::model::Iso;
use crate::scenario::{Placed, RingBuild, RingFrame, Scenario};
use crate::scene::{sector_pose, to_pose6, Sector, Tapered};
use crate::sim;
use crate::Real;
use nalgebra::Translation3;
use std::path::{Path, PathBuf};

/// The outcome of one ring.
pub struct RingOutcome {
    pub segments: Vec<SegmentRecord>,
    pub placed: Vec<Placed>,
    pub slots: Vec<Slot>,
    /// Every slot of the order was placed, stable.
    pub built: bool,
    /// How many of `placed` were bolted before the build (`ring_build.prebuilt`).
    pub prebuilt: usize,
    /// The erector's return from the last placement to the first pick-up, which the next
    /// ring's cycle starts with (not simulated: the joint move's duration; 0 if not built).
    pub return_after_s: Real,
}

/// The geometry of the build: the scenario's section, its density, the slots.
pub(super) struct Geometry {
    pub(super) seg: Sector,
    /// The tilt of the ring behind, about the tunnel axis on its face (W).
    pub(super) tilt: Iso,
    pub(super) density: Real,
    pub(super) slots: Vec<Slot>,
    /// The segment frame's axial position when the leading face is on the ring face.
    pub(super) y_final: Real,
}

impl Geometry {
    pub(super) fn new(sc: &Scenario, rb: &RingBuild) -> Geometry {
        let seg = Sector::from_segment(&sc.segment);
        let volume = seg.phi / 2.0 * (seg.r2 * seg.r2 - seg.r1 * seg.r1) * seg.w;
        // the ring's rotation about its axis' point on the face
        let c = Translation3::new(sc.ring.radial_offset_m, sc.ring.face_y_m, 0.0);
        Geometry {
            seg,
            tilt: c * crate::scene::tunnel_tilt(&sc.ring) * c.inverse(),
            density: sc.segment.mass_kg / volume,
            slots: plan::slots(rb, (seg.r1 + seg.r2) / 2.0),
            y_final: sc.ring.face_y_m - seg.w / 2.0,
        }
    }

    pub(super) fn sector(&self, s: &Slot) -> Sector {
        Sector {
            phi: s.phi,
            ..self.seg
        }
    }

    pub(super) fn mass(&self, s: &Slot) -> Real {
        let t = Tapered::new(self.sector(s), s.taper_deg);
        self.density * t.mass_properties(1.0).0
    }

    /// Slot `s`'s segment bolted at `pose`.
    pub(super) fn placed(&self, s: &Slot, pose: &Iso) -> Placed {
        Placed {
            slot: s.index,
            pose_W: to_pose6(pose),
            phi_deg: s.phi.to_degrees(),
            taper_deg: s.taper_deg,
        }
    }

    /// The slot's nominal bolted pose of the segment frame.
    pub(super) fn final_pose(&self, s: &Slot) -> Iso {
        sector_pose(&self.sector(s), s.angle, self.y_final)
    }
}

/// Where a phase's run writes (None: in memory, a Monte Carlo's rings).
pub(super) fn phase_dir(
    out: Option<&Path>,
    order: usize,
    slot: usize,
    phase: &str,
) -> Option<PathBuf> {
    out.map(|o| {
        o.join(format!("seg{:02}_slot{slot}", order + 1))
            .join(phase)
    })
}

/// What a phase's run left.
pub(super) struct Phase {
    pub(super) summary: crate::report::Summary,
    pub(super) q_end: Vec<Real>,
    /// The segment's pose at the end, relative to the ring behind as it stands unloaded.
    pub(super) X_WT_end: Iso,
    /// How far the ring behind's mount was compressed at the end (mm, along its normal).
    pub(super) mount_mm: Real,
    pub(super) neighbour_peak: Real,
    pub(super) effort_ratio: Real,
}

/// Runs one phase (its trace and summary into `dir` when given).
pub(super) fn run_phase(
    sc: &Scenario,
    urdf: &Path,
    dir: Option<&Path>,
    stop: &sim::StopFlag,
) -> anyhow::Result<Phase> {
    let b = sim::build(sc, urdf)?;
    let run_dir = match dir {
        Some(d) => {
            let rd = crate::output::RunDir::create(d, &crate::scenario::scenario_hash(sc), true)?;
            rd.write_scenario(sc, urdf)?;
            Some(rd)
        }
        None => None,
    };
    let limits: Vec<Real> = b.nominal.joints.iter().map(|j| j.effort).collect();
    let mut r = crate::control::simulation(b).with_stop(stop.clone());
    let mut trace = match &run_dir {
        Some(rd) => Some(rd.trace_writer(&r.trace_schema())?),
        None => None,
    };
    let (mut peak, mut ratio) = (0.0 as Real, 0.0 as Real);
    let mut none = crate::trace::NoTrace;
    loop {
        let sink: &mut dyn crate::trace::Sink = match trace.as_mut() {
            Some(w) => w,
            None => &mut none,
        };
        if !r.advance(sink)? {
            break;
        }
        if let Some(n) = r.plant().truth().neighbours() {
            peak = peak.max(n.force_W.norm());
        }
        for (t, l) in r.efforts().iter().zip(&limits) {
            ratio = ratio.max(t.abs() / l);
        }
    }
    let truth = r.plant().truth();
    let q_end = truth.q();
    // the pose against the unloaded ring behind: its mount's compression under the push
    // (about 1 mm at 900 N) is the ring's, not the placement's (issue 30), reported apart
    let (X_WR0, X_WR) = (truth.layout().ring.X_WR, truth.ring_pose());
    let X_WT_end = X_WR0 * X_WR.inverse() * truth.segment_pose();
    let mount_mm = (X_WR.translation.vector - X_WR0.translation.vector)
        .dot(&truth.layout().ring.face_normal_W())
        * 1e3;
    let summary = r.finish().0.summary;
    if let Some(rd) = &run_dir {
        rd.finish(trace, &summary)?;
    }
    Ok(Phase {
        summary,
        q_end,
        X_WT_end,
        mount_mm,
        neighbour_peak: peak,
        effort_ratio: ratio,
    })
}

/// Builds the ring of `base` (its `[ring_build]`), writing every phase under `out`.
pub fn build_ring(
    base: &Scenario,
    urdf: &Path,
    out: Option<&Path>,
    stop: &sim::StopFlag,
    mut progress: impl FnMut(usize, usize),
) -> anyhow::Result<RingOutcome> {
    let rb = base.ring_build.clone().unwrap_or_default();
    let geo = Geometry::new(base, &rb);
    let order = plan::order(&rb);
    // the poses are solved on the controller's model (its kinematics are what the erector
    // knows: the truth's 1% length errors show in where the segment ends up)
    let template = sim::build(base, urdf)?;
    let kin = Kinematics {
        guess: sim::setup::start_q(base, &template.controller_model, urdf)?,
        model: template.controller_model,
        frame: template.segment_frame,
        locks: template.locked,
    };
    let mut placed: Vec<Placed> = Vec::new();
    if rb.prebuilt {
        // bolted flush on the ring behind: the nominal pose turned with its tilt
        let rest = geo.slots.iter().filter(|s| !order.contains(&s.index));
        placed.extend(rest.map(|s| geo.placed(s, &(geo.tilt * geo.final_pose(s)))));
    }
    let mut records = Vec::new();
    let mut clock = 0.0;
    let mut built = true;
    let mut q_prev_slot: Option<Vec<Real>> = None;
    let prebuilt = placed.len();
    let mut first_pick: Option<Vec<Real>> = None;
    for (i, &k) in order.iter().enumerate() {
        // stopped (SIGTERM): plan no further segment (the phases poll the flag themselves)
        if stop.raised() {
            built = false;
            break;
        }
        progress(i, order.len());
        let s = &geo.slots[k];
        let nb = plan::neighbours(k, rb.segments);
        let placed_at = |j: usize| !geo.slots[j].key && placed.iter().any(|p| p.slot == j);
        // +1: the placed neighbour is at higher angle; -1: lower; 0: none or both
        let side: Real = match (placed_at(nb[0]), placed_at(nb[1])) {
            (false, true) => 1.0,
            (true, false) => -1.0,
            _ => 0.0,
        };
        let p = poses(&geo, &rb, s, side);
        let q_pick = kin.solve(base, k, rb.pickup_angle_deg.to_radians(), &p.pick)?;
        first_pick.get_or_insert_with(|| q_pick.clone());
        let q_approach = kin.solve(base, k, s.angle, &p.approach)?;
        let mut seg = base.clone();
        seg.ring_build = None;
        seg.name = format!("{}_seg{:02}_slot{k}", base.name, i + 1);
        seg.ring.frame = RingFrame::Tunnel;
        seg.segment.phi_deg = s.phi.to_degrees();
        seg.segment.taper_deg = s.taper_deg;
        seg.segment.mass_kg = geo.mass(s);
        seg.ring_state.slot_pose_W = Some(to_pose6(&p.start));
        seg.ring_state.placed = placed.clone();
        seg.robot.place_at_slot = false;
        seg.cylinders.stroke_m = base.cylinders.start_gap_m + p.back + 0.1;
        let tr = travel_scenario(&seg, &q_pick, &q_approach, &p, &kin.model);
        let t_run = run_phase(&tr, urdf, phase_dir(out, i, k, "travel").as_deref(), stop)?;
        // the return trip before this pick-up: the joint move back, not simulated
        let return_s = q_prev_slot
            .as_ref()
            .map_or(0.0, |q| joint_move_s(base, &kin.model, q, &q_pick));
        let start = clock + return_s;
        let mut rec = SegmentRecord::travelled(
            i,
            s,
            seg.segment.mass_kg,
            start,
            return_s,
            tr.sim.t_end_s,
            &t_run,
            rb.bolting_s,
        );
        if !t_run.summary.stable || !t_run.summary.complete {
            records.push(rec);
            built = false;
            break;
        }
        let pl = placement_scenario(&seg, &t_run.q_end, side, &rb, p.back);
        let p_run = run_phase(&pl, urdf, phase_dir(out, i, k, "place").as_deref(), stop)?;
        rec.placed(&p_run, &p, rb.bolting_s, clock);
        let ps = &p_run.summary;
        let ok = ps.stable && ps.complete && ps.t_ring_contact_s.is_some();
        clock = rec.t_release_s.unwrap_or(rec.t_arrival_s + pl.sim.t_end_s);
        records.push(rec);
        if !ok {
            built = false;
            break;
        }
        placed.push(geo.placed(s, &p_run.X_WT_end));
        q_prev_slot = Some(p_run.q_end);
    }
    progress(order.len(), order.len());
    // back to the feeder for the next ring's first segment
    let return_after_s = match (built, &q_prev_slot, &first_pick) {
        (true, Some(last), Some(first)) => joint_move_s(base, &kin.model, last, first),
        _ => 0.0,
    };
    Ok(RingOutcome {
        segments: records,
        placed,
        slots: geo.slots,
        built,
        prebuilt,
        return_after_s,
    })
}
