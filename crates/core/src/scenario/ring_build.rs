//! A whole ring (issue 18): the scene of one placement within a ring build (`[ring_state]`:
//! the segments already bolted, where the slot is), the free-space travel before it
//! (`[travel]`), and the build itself (`[ring_build]`, read by `erector ring`). Every key
//! is left out of the written scenario at its default, so single placements are unchanged.
use crate::Real;
use serde::{Deserialize, Serialize};

fn is_zero3(v: &[Real; 3]) -> bool {
    v.iter().all(|x| *x == 0.0)
}

/// A segment of the ring under construction, placed and bolted: fixed to the ring behind
/// it (one body in the engine), its longitudinal joint faces colliders.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Placed {
    /// Its slot in the build (for the reports).
    pub slot: usize,
    /// Pose of its segment frame T in W: translation (m) and rotation vector (rad).
    pub pose_W: [Real; 6],
    /// Span of its mean sector (deg) and the taper of its two sides (deg, see
    /// `segment.taper_deg`); radii and width are the segment's.
    pub phi_deg: Real,
    #[serde(default)]
    pub taper_deg: [Real; 2],
}

/// The scene of one placement of a ring build.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct RingState {
    /// The segment frame's pose at the start of its placement (translation, rotation
    /// vector; W): the cylinders' layout and the slot target are taken from it instead of
    /// the run's own start pose (a travel run starts at the feeder).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub slot_pose_W: Option<[Real; 6]>,
    /// The segments already placed.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub placed: Vec<Placed>,
}

impl RingState {
    pub fn is_default(&self) -> bool {
        *self == RingState::default()
    }
}

/// Free-space motion before the placement (the paper's mode 1 with a trajectory): a joint
/// move from the start to `q_goal` (every joint, minimum jerk within the joints' speed
/// and acceleration limits), then a straight task-space move of the control point by
/// `lift_W_m` (W), then hold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Travel {
    /// Goal of the joint move, every joint (empty: no travel).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub q_goal: Vec<Real>,
    #[serde(skip_serializing_if = "is_zero3")]
    pub lift_W_m: [Real; 3],
    /// When the joint move starts (s).
    pub start_s: Real,
    /// Peak joint speed as a fraction of the URDF's `velocity` limit.
    pub speed_fraction: Real,
    /// Peak joint acceleration (rad/s² or m/s²).
    pub joint_acceleration: Real,
    /// Peak speed and acceleration of the task-space move (m/s, m/s²).
    pub task_speed_m_s: Real,
    pub task_acceleration_m_s2: Real,
    /// Joint-space PD of the joint move: natural frequency (rad/s), damping ratio 1.
    pub joint_omega_rad_s: Real,
}

impl Default for Travel {
    fn default() -> Self {
        Travel {
            q_goal: Vec::new(),
            lift_W_m: [0.0; 3],
            start_s: 0.2,
            speed_fraction: 0.5,
            joint_acceleration: 0.1,
            task_speed_m_s: 0.05,
            task_acceleration_m_s2: 0.05,
            joint_omega_rad_s: 6.0,
        }
    }
}

impl Travel {
    pub fn is_default(&self) -> bool {
        *self == Travel::default()
    }
    pub fn enabled(&self) -> bool {
        !self.q_goal.is_empty()
    }
}

/// Ring-quality tolerances (mm, ‰). Defaults: the values usually quoted from GB 50446-2017
/// (Code for construction and acceptance of shield tunnelling method, segment assembly of
/// metro tunnels): radial step between neighbouring segments 5 mm, between rings 6 mm,
/// ovality ±5‰ of the diameter; the joint gap's limit is this tool's choice (the code
/// leaves it to the gasket design). Give the project's own values in the scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Tolerances {
    pub radial_step_mm: Real,
    pub ring_step_mm: Real,
    pub ovality_permille: Real,
    pub joint_gap_mm: Real,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            radial_step_mm: 5.0,
            ring_step_mm: 6.0,
            ovality_permille: 5.0,
            joint_gap_mm: 6.0,
        }
    }
}

/// `[ring_build]`: the ring `erector ring` builds on the scenario's erector, segment section
/// and previous ring.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RingBuild {
    /// Segments in the ring, the key included.
    pub segments: usize,
    /// The key's span at mid-width (deg; 0: the same pitch as the others).
    pub key_span_deg: Real,
    /// Angle of each of the key's sides to the tunnel axis (deg): narrower at its leading
    /// face, inserted axially; the neighbours' sides match.
    pub key_taper_deg: Real,
    /// The key's centre angle around the tunnel (deg, from the crown).
    pub key_angle_deg: Real,
    /// Design gap of the longitudinal joints between normal segments and of each side of
    /// the key (m, at the mean radius).
    pub joint_gap_m: Real,
    pub key_clearance_m: Real,
    /// Build order as slot numbers (slot 0 the key, then round the ring in +angle); empty:
    /// the slot opposite the key first, alternating sides, the key last.
    pub order: Vec<usize>,
    /// Place only the first `build_count` of the order (0: all).
    pub build_count: usize,
    /// The slots the order leaves out start bolted at their nominal poses (a key insertion
    /// alone: `order = [0]`).
    pub prebuilt: bool,
    /// The feeder's pick-up: angle (deg) and how far inside the slot radius (m).
    pub pickup_angle_deg: Real,
    pub pickup_radial_m: Real,
    /// The approach: radially inside the slot by `approach_radial_m`, shifted along the arc
    /// away from a placed neighbour by `side_offset_m`; after ring contact the tangential
    /// impedance presses the segment `press_m` into that neighbour (a set-point, so the
    /// joint force is `p_li` times it).
    pub approach_radial_m: Real,
    pub side_offset_m: Real,
    pub press_m: Real,
    /// A segment starts `push_m` in front of its final position (the key `key_insertion_m`)
    /// and the cylinders push it home.
    pub push_m: Real,
    pub key_insertion_m: Real,
    /// The placements' alignment sensing (`controller.alignment_hz`, 0: off: the radial
    /// position from the model's kinematics alone).
    pub alignment_hz: Real,
    /// The hold after the cylinders reach the ring (s), then bolting (not simulated, s).
    pub hold_s: Real,
    pub bolting_s: Real,
    /// The machine's advance: one ring width bored in `width / rate`.
    pub advance_rate_m_h: Real,
    pub tolerances: Tolerances,
}

impl Default for RingBuild {
    fn default() -> Self {
        RingBuild {
            segments: 8,
            key_span_deg: 22.5,
            key_taper_deg: 5.0,
            key_angle_deg: 0.0,
            joint_gap_m: 0.0002,
            key_clearance_m: 0.002,
            order: Vec::new(),
            build_count: 0,
            prebuilt: false,
            pickup_angle_deg: 180.0,
            pickup_radial_m: 0.4,
            approach_radial_m: 0.2,
            side_offset_m: 0.01,
            press_m: 0.01,
            push_m: 0.25,
            key_insertion_m: 0.45,
            alignment_hz: 2.0,
            hold_s: 6.0,
            bolting_s: 60.0,
            advance_rate_m_h: 2.0,
            tolerances: Tolerances::default(),
        }
    }
}

/// The checks of `[travel]`, `[ring_build]` and `segment.taper_deg` (one line naming the key).
pub(super) fn validate(
    sc: &super::Scenario,
    file: &std::path::Path,
) -> Result<(), super::ScenarioError> {
    let e = |k: &str, v: Real, want: &str| {
        Err(super::load::err(file, format!("{k} = {v}: must be {want}")))
    };
    let t = &sc.travel;
    for (k, v) in [
        ("travel.speed_fraction", t.speed_fraction),
        ("travel.joint_acceleration", t.joint_acceleration),
        ("travel.task_speed_m_s", t.task_speed_m_s),
        ("travel.task_acceleration_m_s2", t.task_acceleration_m_s2),
        ("travel.joint_omega_rad_s", t.joint_omega_rad_s),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return e(k, v, "finite and > 0");
        }
    }
    if t.speed_fraction > 1.0 {
        return e(
            "travel.speed_fraction",
            t.speed_fraction,
            "<= 1 (a fraction of the URDF's velocity limit)",
        );
    }
    if !(t.start_s.is_finite() && t.start_s >= 0.0) {
        return e("travel.start_s", t.start_s, "finite and >= 0");
    }
    let c = &sc.controller;
    if !(c.alignment_hz.is_finite() && c.alignment_hz >= 0.0 && c.alignment_hz <= c.rate_hz / 20.0)
    {
        return e(
            "controller.alignment_hz",
            c.alignment_hz,
            "in [0, controller.rate_hz / 20] (slower than the loop)",
        );
    }
    if !(c.alignment_resolution_m.is_finite() && c.alignment_resolution_m >= 0.0) {
        return e(
            "controller.alignment_resolution_m",
            c.alignment_resolution_m,
            "finite and >= 0",
        );
    }
    for (i, v) in c.impedance_setpoint_C_m.iter().enumerate() {
        if !v.is_finite() {
            return e(
                &format!("controller.impedance_setpoint_C_m[{i}]"),
                *v,
                "finite",
            );
        }
    }
    for (i, v) in sc.segment.taper_deg.iter().enumerate() {
        if !(v.is_finite() && v.abs() < 30.0) {
            return e(&format!("segment.taper_deg[{i}]"), *v, "finite, within ±30");
        }
    }
    validate_ring_build(sc, file)
}

/// The checks of `[ring_build]`.
fn validate_ring_build(
    sc: &super::Scenario,
    file: &std::path::Path,
) -> Result<(), super::ScenarioError> {
    let e = |k: &str, v: Real, want: &str| {
        Err(super::load::err(file, format!("{k} = {v}: must be {want}")))
    };
    let c = &sc.controller;
    let Some(rb) = &sc.ring_build else {
        return Ok(());
    };
    let n = rb.segments;
    if !(3..=64).contains(&n) {
        return Err(super::load::err(
            file,
            format!("ring_build.segments = {n}: must be in 3..=64 (the key and its two neighbours at least)"),
        ));
    }
    if !(rb.key_span_deg.is_finite()
        && rb.key_span_deg >= 0.0
        && rb.key_span_deg < 360.0 / (n - 1) as Real)
    {
        return e(
            "ring_build.key_span_deg",
            rb.key_span_deg,
            &format!(
                "in [0, 360 / (segments - 1) = {:.2}) (0: the pitch of the others)",
                360.0 / (n - 1) as Real
            ),
        );
    }
    let non_negative = [
        ("ring_build.key_taper_deg", rb.key_taper_deg),
        ("ring_build.joint_gap_m", rb.joint_gap_m),
        ("ring_build.key_clearance_m", rb.key_clearance_m),
        ("ring_build.pickup_radial_m", rb.pickup_radial_m),
        ("ring_build.side_offset_m", rb.side_offset_m),
        ("ring_build.press_m", rb.press_m),
        ("ring_build.bolting_s", rb.bolting_s),
        ("ring_build.alignment_hz", rb.alignment_hz),
    ];
    for (k, v) in non_negative {
        if !(v.is_finite() && v >= 0.0) {
            return e(k, v, "finite and >= 0");
        }
    }
    let positive = [
        ("ring_build.approach_radial_m", rb.approach_radial_m),
        ("ring_build.push_m", rb.push_m),
        ("ring_build.key_insertion_m", rb.key_insertion_m),
        ("ring_build.advance_rate_m_h", rb.advance_rate_m_h),
        (
            "ring_build.tolerances.radial_step_mm",
            rb.tolerances.radial_step_mm,
        ),
        (
            "ring_build.tolerances.ring_step_mm",
            rb.tolerances.ring_step_mm,
        ),
        (
            "ring_build.tolerances.ovality_permille",
            rb.tolerances.ovality_permille,
        ),
        (
            "ring_build.tolerances.joint_gap_mm",
            rb.tolerances.joint_gap_mm,
        ),
    ];
    for (k, v) in positive {
        if !(v.is_finite() && v > 0.0) {
            return e(k, v, "finite and > 0");
        }
    }
    if rb.key_taper_deg >= 30.0 {
        return e("ring_build.key_taper_deg", rb.key_taper_deg, "< 30");
    }
    // the hold criterion judges from 4 s after flush: a shorter hold would leave it unjudged
    if !(rb.hold_s.is_finite() && rb.hold_s >= 5.0) {
        return e(
            "ring_build.hold_s",
            rb.hold_s,
            "finite and >= 5 (the hold is judged from 4 s after flush)",
        );
    }
    if rb.alignment_hz > c.rate_hz / 20.0 {
        return e(
            "ring_build.alignment_hz",
            rb.alignment_hz,
            "<= controller.rate_hz / 20 (slower than the loop)",
        );
    }
    validate_order(rb, file)
}

/// The build order names every slot at most once, and `build_count` fits it.
fn validate_order(rb: &RingBuild, file: &std::path::Path) -> Result<(), super::ScenarioError> {
    let n = rb.segments;
    let mut seen = vec![false; n];
    for &k in &rb.order {
        if k >= n || seen[k] {
            let why = if k >= n {
                format!("not a slot (0..{})", n - 1)
            } else {
                "given twice".into()
            };
            return Err(super::load::err(
                file,
                format!("ring_build.order: slot {k} is {why}"),
            ));
        }
        seen[k] = true;
    }
    let planned = if rb.order.is_empty() {
        n
    } else {
        rb.order.len()
    };
    if rb.build_count > planned {
        return Err(super::load::err(
            file,
            format!(
                "ring_build.build_count = {}: the order has {planned} slots",
                rb.build_count
            ),
        ));
    }
    Ok(())
}
