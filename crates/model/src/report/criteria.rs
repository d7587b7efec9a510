//! The pass criteria of every run (docs/DESIGN.md §8): the paper's §4 precision, the ring
//! held, and the force tracked. Each is judged on its own and listed in `summary.json` with
//! its value, limit and verdict, so that a failing run says which criterion failed and by how
//! much.
use crate::Real;
use serde::{Deserialize, Serialize};

/// Final face angle between the segment's leading face and the ring face (rad).
pub const FACE_ANGLE_MAX_RAD: Real = 0.005;
/// Final face gap: largest distance of the leading face's corners from the ring face (m).
pub const FACE_GAP_MAX_M: Real = 0.01;
/// Final in-plane offset of the leading face's centre from its slot (m), paper §4's
/// "position precision is 0.01 m".
pub const INPLANE_MAX_M: Real = 0.01;
/// Force tracking in the hold: RMS of the true C.y force's error from `f_d`, as a fraction
/// of `|f_d|`. Not in the paper (its Fig. 11 shows the force settled at 500 N); 5% is the
/// band issue 16 asks of a sensorless estimate; the paper run holds it within 0.02 N RMS.
pub const FORCE_RMS_MAX_FRACTION: Real = 0.05;
/// The hold the force is judged over starts this long after the face first came flush (s):
/// the settled force, not the ring impact's transient (with the ring met flush it lasts
/// about 4 s: at `ring.rot_x_rad = 0`, flush at 8.0 s, 120 N RMS from 8 to 11 s, 31 N from
/// 11 to 12 s, 2.9 N from 12 to 15 s). A fixed delay, so that the verdict does not move with
/// `sim.t_end_s`.
pub const HOLD_SETTLE_S: Real = 4.0;
/// A hold shorter than this is not judged (s).
pub const HOLD_MIN_S: Real = 1.0;

/// When the judged hold starts, for a flush at `t_aligned`.
pub fn hold_start(t_aligned: Real) -> Real {
    t_aligned + HOLD_SETTLE_S
}

/// The criteria's names, in the order [`judge`] lists them.
pub const NAMES: &[&str] = &[
    "complete",
    "stable",
    "face_angle_final_rad",
    "face_gap_final_m",
    "inplane_error_final_m",
    "ring_held",
    "force_y_hold_rms_error_n",
    "force_y_push_rms_error_n",
];

/// One criterion's verdict: `value` (null when the run never reached what it measures),
/// `limit` (null for yes/no criteria) and `pass`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Criterion {
    pub name: String,
    pub value: Option<Real>,
    pub limit: Option<Real>,
    pub pass: bool,
    /// What the value is, in words (its unit, or why it is missing).
    pub note: String,
}

impl Criterion {
    fn below(name: &str, value: Option<Real>, limit: Real, note: &str) -> Criterion {
        Criterion {
            name: name.into(),
            value,
            limit: Some(limit),
            pass: value.is_some_and(|v| v < limit),
            note: note.into(),
        }
    }
    fn yes(name: &str, pass: bool, value: Option<Real>, note: String) -> Criterion {
        Criterion {
            name: name.into(),
            value,
            limit: None,
            pass,
            note,
        }
    }

    /// `name 0.0123 > 0.005 (rad, final face angle)` or `name: note` for a yes/no criterion.
    pub fn describe(&self) -> String {
        match (self.value, self.limit) {
            (Some(v), Some(l)) => {
                let rel = if self.pass { "<" } else { ">=" };
                format!("{} {} {rel} {} ({})", self.name, num(v), num(l), self.note)
            }
            (None, Some(l)) => format!("{} missing, limit {} ({})", self.name, num(l), self.note),
            _ => format!("{}: {}", self.name, self.note),
        }
    }
}

/// Four significant digits without a spurious exponent for ordinary magnitudes.
fn num(v: Real) -> String {
    if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e5) {
        format!("{v:.3e}")
    } else {
        format!("{}", (v * 1e4).round() / 1e4)
    }
}

/// What the criteria judge, gathered from a finished run.
pub struct Judged {
    pub stable: bool,
    pub stop_reason: Option<String>,
    pub complete: bool,
    pub face_angle_rad: Real,
    pub face_gap_m: Real,
    pub inplane_m: Real,
    pub t_ring_lost_s: Option<Real>,
    pub t_aligned_s: Option<Real>,
    /// RMS of (true C.y force − f_d) over the hold (N), None if the hold never began.
    pub force_rms_error_n: Option<Real>,
    /// The same in the push (tips touching, ring not yet), None if it lasted under 1 s.
    pub force_push_rms_error_n: Option<Real>,
    pub t_cylinder_contact_s: Option<Real>,
    pub f_d_n: Real,
    pub t_end_s: Real,
}

/// Every criterion of a run, in a fixed order; the run passes when all pass.
pub fn judge(j: &Judged) -> Vec<Criterion> {
    let why = j.stop_reason.clone().unwrap_or_default();
    let force_limit = FORCE_RMS_MAX_FRACTION * j.f_d_n.abs();
    let hold = hold_criterion(j, force_limit);
    vec![
        Criterion::yes(
            "complete",
            j.complete,
            None,
            if j.complete {
                "ran to t_end_s".into()
            } else {
                format!("interrupted: {why}")
            },
        ),
        Criterion::yes(
            "stable",
            j.stable,
            None,
            if j.stable {
                "no health check tripped".into()
            } else {
                format!("diverged: {why}")
            },
        ),
        Criterion::below(
            "face_angle_final_rad",
            Some(j.face_angle_rad).filter(|v| v.is_finite()),
            FACE_ANGLE_MAX_RAD,
            "rad, final angle of the leading face to the ring face",
        ),
        Criterion::below(
            "face_gap_final_m",
            Some(j.face_gap_m).filter(|v| v.is_finite()),
            FACE_GAP_MAX_M,
            "m, final largest gap of the leading face's corners",
        ),
        Criterion::below(
            "inplane_error_final_m",
            Some(j.inplane_m).filter(|v| v.is_finite()),
            INPLANE_MAX_M,
            "m, final offset of the leading face's centre from its slot",
        ),
        Criterion::yes(
            "ring_held",
            j.t_ring_lost_s.is_none(),
            j.t_ring_lost_s,
            match j.t_ring_lost_s {
                None => "the ring force stayed above 1 N after flush".into(),
                Some(t) => format!("ring lost at {t:.3} s (force under 1 N for 0.1 s)"),
            },
        ),
        hold,
        push_criterion(j, force_limit),
    ]
}

/// Force tracking in the hold: from `HOLD_SETTLE_S` after flush to the end; fails when the
/// face never came flush, not judged when the run ends within `HOLD_SETTLE_S + HOLD_MIN_S`
/// of the flush.
fn hold_criterion(j: &Judged, limit: Real) -> Criterion {
    let name = "force_y_hold_rms_error_n";
    let what = "N, RMS of the true C.y force's error from f_d";
    match (j.t_aligned_s, j.force_rms_error_n) {
        (None, _) => Criterion::below(name, None, limit, &format!("{what}: the face never came flush")),
        (Some(t), _) if j.t_end_s < hold_start(t) + HOLD_MIN_S => Criterion::yes(
            name,
            true,
            None,
            format!(
                "not judged: the run ended {:.1} s after the flush ({t:.3} s), the hold is judged from {HOLD_SETTLE_S} s after it for at least {HOLD_MIN_S} s",
                j.t_end_s - t
            ),
        ),
        (Some(_), v) => Criterion::below(
            name,
            v,
            limit,
            &format!("{what} from {HOLD_SETTLE_S} s after flush to the end, limit 5% of f_d"),
        ),
    }
}

/// Force tracking while the cylinders push the segment towards the ring: judged when that
/// phase lasted over 1 s (a scenario whose tips touch at the ring has none).
fn push_criterion(j: &Judged, limit: Real) -> Criterion {
    let name = "force_y_push_rms_error_n";
    match j.force_push_rms_error_n {
        Some(v) => Criterion::below(
            name,
            Some(v),
            limit,
            "N, RMS of the true C.y force's error from f_d from 1 s after the tips touch \
             until ring contact, limit 5% of f_d",
        ),
        None => Criterion::yes(
            name,
            true,
            None,
            match j.t_cylinder_contact_s {
                None => "not judged: the tips never touched".into(),
                Some(_) => "not judged: ring contact came within 1 s of the tips'".into(),
            },
        ),
    }
}

/// The failing criteria, one clause each (empty when the run passes).
pub fn failing(list: &[Criterion]) -> Vec<String> {
    list.iter()
        .filter(|c| !c.pass)
        .map(Criterion::describe)
        .collect()
}
