//! One segment's build as `ring.csv` reports it (issue 18).
use super::build::Phase;
use super::phases::Poses;
use super::plan::Slot;
use crate::Real;

/// One segment's build, a row of `ring.csv`.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SegmentRecord {
    pub order: usize,
    pub slot: usize,
    pub key: bool,
    pub angle_deg: Real,
    pub mass_kg: Real,
    /// Ring time (s) of the pick-up, the arrival in front of the slot (travel done), ring
    /// contact, flush, and the release (after the bolting).
    pub t_pickup_s: Real,
    pub t_arrival_s: Real,
    pub t_contact_s: Option<Real>,
    pub t_flush_s: Option<Real>,
    pub t_release_s: Option<Real>,
    /// The erector's return to the feeder before this pick-up (not simulated: the joint
    /// move's duration without payload), the travel (joint move, lift, settle), the push
    /// (the placement's start to ring contact: the cylinders' start, their stroke to the
    /// segment and on to the ring), the turn flush, the bolting.
    pub return_s: Real,
    pub travel_s: Real,
    pub push_s: Option<Real>,
    pub align_s: Option<Real>,
    pub bolting_s: Real,
    pub cycle_s: Option<Real>,
    /// The bolted pose against the nominal slot pose (mm, mrad; radial, axial, tangential
    /// along the slot's axes, and the rotation angle).
    pub radial_mm: Real,
    pub axial_mm: Real,
    pub tangential_mm: Real,
    pub rotation_mrad: Real,
    pub face_gap_mm: Real,
    /// The ring behind's mount compression at the end of the hold (mm): kept out of the
    /// bolted pose, which is relative to the unloaded ring.
    pub mount_compression_mm: Real,
    pub force_y_final_n: Option<Real>,
    /// Peak contact force of the placed neighbours on it (N), and the largest commanded
    /// effort over its limit (any joint, both runs).
    pub neighbour_force_peak_n: Real,
    pub effort_ratio_max: Real,
    pub saturated_samples: usize,
    pub placement_pass: bool,
    pub stable: bool,
    pub stop_reason: Option<String>,
}

impl SegmentRecord {
    /// The record after the travel (`start`: when the erector left the feeder).
    pub(super) fn travelled(
        i: usize,
        s: &Slot,
        mass: Real,
        start: Real,
        return_s: Real,
        travel_s: Real,
        t: &Phase,
        bolting_s: Real,
    ) -> SegmentRecord {
        let ts = &t.summary;
        SegmentRecord {
            order: i + 1,
            slot: s.index,
            key: s.key,
            angle_deg: s.angle.to_degrees(),
            mass_kg: mass,
            t_pickup_s: start,
            t_arrival_s: start + travel_s,
            t_contact_s: None,
            t_flush_s: None,
            t_release_s: None,
            return_s,
            travel_s,
            push_s: None,
            align_s: None,
            bolting_s,
            cycle_s: None,
            radial_mm: Real::NAN,
            axial_mm: Real::NAN,
            tangential_mm: Real::NAN,
            rotation_mrad: Real::NAN,
            face_gap_mm: Real::NAN,
            mount_compression_mm: Real::NAN,
            force_y_final_n: None,
            neighbour_force_peak_n: t.neighbour_peak,
            effort_ratio_max: t.effort_ratio,
            saturated_samples: ts.saturated_samples,
            placement_pass: false,
            stable: ts.stable,
            stop_reason: ts.stop_reason.clone().map(|r| format!("travel: {r}")),
        }
    }

    /// The placement's figures; `cycle_from` is when this segment's cycle began.
    pub(super) fn placed(&mut self, pl: &Phase, p: &Poses, bolting_s: Real, cycle_from: Real) {
        let ps = &pl.summary;
        let t0 = self.t_arrival_s;
        self.t_contact_s = ps.t_ring_contact_s.map(|t| t0 + t);
        self.t_flush_s = ps.t_aligned_s.map(|t| t0 + t);
        self.push_s = ps.t_ring_contact_s;
        self.align_s = ps.t_aligned_s.zip(ps.t_ring_contact_s).map(|(a, c)| a - c);
        self.t_release_s = self.t_flush_s.map(|t| t + bolting_s);
        self.cycle_s = self.t_release_s.map(|t| t - cycle_from);
        let e = p.bolted.inverse() * pl.X_WT_end;
        let d = p.bolted.rotation * e.translation.vector; // W
        self.radial_mm = d.dot(&p.radial) * 1e3;
        self.axial_mm = d.y * 1e3;
        self.tangential_mm = d.dot(&p.tangent) * 1e3;
        self.rotation_mrad = e.rotation.angle() * 1e3;
        self.face_gap_mm = ps.face_gap_final_m * 1e3;
        self.mount_compression_mm = pl.mount_mm;
        self.force_y_final_n = ps.force_y_final_n;
        self.neighbour_force_peak_n = self.neighbour_force_peak_n.max(pl.neighbour_peak);
        self.effort_ratio_max = self.effort_ratio_max.max(pl.effort_ratio);
        self.saturated_samples += ps.saturated_samples;
        // the placement's criteria less the in-plane offset from the nominal slot: in a ring
        // the neighbour sets the tangential place, and the ring's measures judge it
        self.placement_pass =
            ps.stable && (ps.criteria.iter()).all(|c| c.pass || c.name == "inplane_error_final_m");
        self.stable = ps.stable;
        self.stop_reason = ps.stop_reason.clone().map(|r| format!("placement: {r}"));
    }
}
