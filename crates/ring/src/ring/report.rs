//! What a ring build reports (issue 18): `summary.json` (the verdict, the quality, the cycle
//! time and what limits it), `ring.csv` (a row a segment), `joints.csv`, `placed.csv`.
use super::{plan, quality, RingOutcome, SegmentRecord};
use crate::scenario::{self, Scenario};
use crate::Real;

/// The ring's verdict and figures of merit, `summary.json`.
#[derive(Debug, Clone, serde::Serialize)]
pub struct RingSummary {
    pub scenario: String,
    pub seed: u64,
    pub segments_planned: usize,
    pub segments_placed: usize,
    /// Every planned segment placed (the key last) and stable.
    pub built: bool,
    /// Built, every placement passed its criteria, every quality measure within tolerance,
    /// no effort over its limit.
    pub pass: bool,
    pub quality: quality::Quality,
    pub tolerances: scenario::Tolerances,
    /// Cycle per segment (s), the ring's (s), and the time the machine bores one ring
    /// width (s): the build keeps up when the ring's cycle is shorter.
    pub cycle_mean_s: Option<Real>,
    pub ring_cycle_s: Option<Real>,
    pub bore_time_s: Real,
    /// The phases' share of the ring's cycle (s): return, travel, push, align, bolting.
    pub phase_s: [Real; 5],
    pub longest_phase: String,
    pub effort_ratio_max: Real,
    pub neighbour_force_peak_n: Real,
    pub key_effort_ratio_max: Option<Real>,
    pub failures: Vec<String>,
}

pub fn summarize(sc: &Scenario, o: &RingOutcome) -> RingSummary {
    let rb = sc.ring_build.clone().unwrap_or_default();
    let planned = plan::order(&rb).len();
    let seg = crate::scene::Sector::from_segment(&sc.segment);
    let q = quality::measure(
        &o.slots,
        &o.placed,
        &seg,
        sc.ring.radial_offset_m,
        &rb.tolerances,
    );
    let s = &o.segments;
    let cycles: Vec<Real> = s.iter().filter_map(|r| r.cycle_s).collect();
    // the steady cycle: every segment's, and the return to the feeder the next ring starts with
    let ring_cycle = (o.built && cycles.len() == s.len())
        .then(|| cycles.iter().sum::<Real>() + o.return_after_s);
    let sum = |f: &dyn Fn(&SegmentRecord) -> Real| s.iter().map(f).sum::<Real>();
    let phase_s = [
        sum(&|r| r.return_s) + o.return_after_s,
        sum(&|r| r.travel_s),
        sum(&|r| r.push_s.unwrap_or(0.0)),
        sum(&|r| r.align_s.unwrap_or(0.0)),
        sum(&|r| r.bolting_s),
    ];
    let names = ["return", "travel", "push", "align", "bolting"];
    let longest = (0..5).fold(0, |b, i| if phase_s[i] > phase_s[b] { i } else { b });
    let mut failures = Vec::new();
    for r in s {
        if let Some(why) = &r.stop_reason {
            failures.push(format!("slot {}: {why}", r.slot));
        } else if !r.placement_pass {
            failures.push(format!(
                "slot {}: the placement failed its criteria",
                r.slot
            ));
        }
        if r.saturated_samples > 0 {
            failures.push(format!(
                "slot {}: efforts over their limits in {} samples",
                r.slot, r.saturated_samples
            ));
        }
    }
    if !q.within_tolerance {
        failures.push(format!(
            "quality outside tolerance: radial step {:.2} mm, ring step {:.2} mm, gaps {} mm, ovality {}",
            q.radial_step_max_mm,
            q.ring_step_max_mm,
            gaps_text(&q),
            q.ovality_permille.map_or("-".into(), |v| format!("{v:.2} ‰"))
        ));
    }
    if !o.built {
        failures.push(format!(
            "ring not built: {} of {planned} placed",
            o.placed.len() - o.prebuilt
        ));
    }
    let fmax = |f: &dyn Fn(&SegmentRecord) -> Real| s.iter().map(f).fold(0.0, Real::max);
    RingSummary {
        scenario: sc.name.clone(),
        seed: sc.seed,
        segments_planned: planned,
        segments_placed: o.placed.len() - o.prebuilt,
        built: o.built,
        pass: o.built && failures.is_empty(),
        tolerances: rb.tolerances.clone(),
        cycle_mean_s: ring_cycle.map(|c| c / s.len() as Real),
        ring_cycle_s: ring_cycle,
        bore_time_s: sc.segment.w_m / rb.advance_rate_m_h * 3600.0,
        phase_s,
        longest_phase: names[longest].into(),
        effort_ratio_max: fmax(&|r| r.effort_ratio_max),
        neighbour_force_peak_n: fmax(&|r| r.neighbour_force_peak_n),
        key_effort_ratio_max: s.iter().find(|r| r.key).map(|r| r.effort_ratio_max),
        quality: q,
        failures,
    }
}

/// `lo..hi` of the joint gaps, or `-` without a joint.
pub fn gaps_text(q: &quality::Quality) -> String {
    match (q.gap_min_mm, q.gap_max_mm) {
        (Some(a), Some(b)) => format!("{a:.2}..{b:.2}"),
        _ => "-".into(),
    }
}

pub fn csv_opt(v: Option<Real>) -> String {
    v.map_or(String::new(), |x| format!("{x}"))
}

/// `ring.csv`: one row a segment.
pub fn ring_csv(o: &RingOutcome) -> String {
    let mut t = String::from("order,slot,key,angle_deg,mass_kg,t_pickup_s,t_arrival_s,t_contact_s,t_flush_s,t_release_s,return_s,travel_s,push_s,align_s,bolting_s,cycle_s,radial_mm,axial_mm,tangential_mm,rotation_mrad,face_gap_mm,mount_compression_mm,force_y_final_n,neighbour_force_peak_n,effort_ratio_max,saturated_samples,placement_pass,stable,stop_reason\n");
    for r in &o.segments {
        let row = [
            r.order.to_string(),
            r.slot.to_string(),
            r.key.to_string(),
            format!("{}", r.angle_deg),
            format!("{}", r.mass_kg),
            format!("{}", r.t_pickup_s),
            format!("{}", r.t_arrival_s),
            csv_opt(r.t_contact_s),
            csv_opt(r.t_flush_s),
            csv_opt(r.t_release_s),
            format!("{}", r.return_s),
            format!("{}", r.travel_s),
            csv_opt(r.push_s),
            csv_opt(r.align_s),
            format!("{}", r.bolting_s),
            csv_opt(r.cycle_s),
            format!("{}", r.radial_mm),
            format!("{}", r.axial_mm),
            format!("{}", r.tangential_mm),
            format!("{}", r.rotation_mrad),
            format!("{}", r.face_gap_mm),
            format!("{}", r.mount_compression_mm),
            csv_opt(r.force_y_final_n),
            format!("{}", r.neighbour_force_peak_n),
            format!("{}", r.effort_ratio_max),
            r.saturated_samples.to_string(),
            r.placement_pass.to_string(),
            r.stable.to_string(),
            format!(
                "\"{}\"",
                r.stop_reason.clone().unwrap_or_default().replace('"', "'")
            ),
        ];
        t.push_str(&row.join(","));
        t.push('\n');
    }
    t
}

/// `placed.csv`: the bolted pose of every placed segment (its frame T in W: translation and
/// rotation vector), its span and tapers: the as-built ring.
pub fn placed_csv(o: &RingOutcome) -> String {
    let mut t =
        String::from("slot,x_m,y_m,z_m,rx_rad,ry_rad,rz_rad,phi_deg,taper0_deg,taper1_deg\n");
    for p in &o.placed {
        let v: Vec<String> = (p.pose_W.iter().chain(&[p.phi_deg]).chain(&p.taper_deg))
            .map(|x| format!("{x}"))
            .collect();
        t.push_str(&format!("{},{}\n", p.slot, v.join(",")));
    }
    t
}

/// `joints.csv`: one row a longitudinal joint between two placed segments.
pub fn joints_csv(q: &quality::Quality) -> String {
    let mut t = String::from("slot_lo,slot_hi,radial_step_mm,gap_min_mm,gap_max_mm\n");
    for j in &q.joints {
        t.push_str(&format!(
            "{},{},{},{},{}\n",
            j.slots[0], j.slots[1], j.radial_step_mm, j.gap_min_mm, j.gap_max_mm
        ));
    }
    t
}
