//! The pass criteria of every run (docs/DESIGN.md §8): the paper's §4 precision, the ring
//! held, and the force tracked. Each is judged on its own and listed in `summary.json` with
//! its value, limit and verdict, so that a failing run says which criterion failed and by how
//! much. Defined once, in [`CRITERIA`] (name, limit, how judged): [`NAMES`] and [`judge`]
//! derive from it.
use super::Summary;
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

/// How a criterion's limit is set.
#[derive(Debug, Clone, Copy)]
pub enum Limit {
    /// None: a yes/no criterion.
    None,
    /// A fixed limit, in the unit of the metric judged.
    Fixed(Real),
    /// A fraction of `|f_d|` (N).
    OfForce(Real),
}

impl Limit {
    /// The limit for a run whose desired C.y force is `f_d_n`.
    pub fn value(self, f_d_n: Real) -> Option<Real> {
        match self {
            Limit::None => None,
            Limit::Fixed(l) => Some(l),
            Limit::OfForce(f) => Some(f * f_d_n.abs()),
        }
    }
}

/// How a criterion is judged.
#[derive(Debug, Clone, Copy)]
pub enum Judge {
    /// The metric of the criterion's name ([`super::metrics::TABLE`]), finite and under the
    /// limit; its note is the criterion's `doc`.
    Below,
    /// A rule of its own, on the run's summary.
    Rule(fn(&Summary) -> Verdict),
}

/// A rule's verdict, named and given its limit by [`judge`].
pub enum Verdict {
    /// Judged against the limit: passes when the value is under it (a missing one fails).
    Below(Option<Real>, String),
    /// Not against a limit: the verdict, a value to show (if any) and the note.
    Yes(bool, Option<Real>, String),
}

/// One pass criterion.
#[derive(Debug, Clone, Copy)]
pub struct CriterionDef {
    /// Its name in `summary.json`'s `criteria` and `runs.csv`'s `failed` (a metric's name when
    /// it judges that metric).
    pub name: &'static str,
    /// What it judges, in a line (the note of a [`Judge::Below`]).
    pub doc: &'static str,
    pub limit: Limit,
    pub judge: Judge,
}

/// Every criterion, in the order `summary.json` lists them (the criteria defined once).
pub const CRITERIA: &[CriterionDef] = &[
    CriterionDef {
        name: "complete",
        doc: "the run ran to t_end_s",
        limit: Limit::None,
        judge: Judge::Rule(complete),
    },
    CriterionDef {
        name: "stable",
        doc: "no health check tripped",
        limit: Limit::None,
        judge: Judge::Rule(stable),
    },
    CriterionDef {
        name: "face_angle_final_rad",
        doc: "rad, final angle of the leading face to the ring face",
        limit: Limit::Fixed(FACE_ANGLE_MAX_RAD),
        judge: Judge::Below,
    },
    CriterionDef {
        name: "face_gap_final_m",
        doc: "m, final largest gap of the leading face's corners",
        limit: Limit::Fixed(FACE_GAP_MAX_M),
        judge: Judge::Below,
    },
    CriterionDef {
        name: "inplane_error_final_m",
        doc: "m, final offset of the leading face's centre from its slot",
        limit: Limit::Fixed(INPLANE_MAX_M),
        judge: Judge::Below,
    },
    CriterionDef {
        name: "ring_held",
        doc: "the ring force stayed above 1 N after flush",
        limit: Limit::None,
        judge: Judge::Rule(ring_held),
    },
    CriterionDef {
        name: "force_y_hold_rms_error_n",
        doc: "RMS of the true C.y force's error from f_d in the hold, under 5% of f_d",
        limit: Limit::OfForce(FORCE_RMS_MAX_FRACTION),
        judge: Judge::Rule(hold),
    },
    CriterionDef {
        name: "force_y_push_rms_error_n",
        doc: "RMS of the true C.y force's error from f_d in the push, under 5% of f_d",
        limit: Limit::OfForce(FORCE_RMS_MAX_FRACTION),
        judge: Judge::Rule(push),
    },
];

/// The criteria's names, computed at compile time from [`CRITERIA`].
const NAME_LIST: [&str; CRITERIA.len()] = {
    let mut out = [""; CRITERIA.len()];
    let mut i = 0;
    while i < CRITERIA.len() {
        out[i] = CRITERIA[i].name;
        i += 1;
    }
    out
};

/// The criteria's names, in the order [`judge`] lists them.
pub const NAMES: &[&str] = &NAME_LIST;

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

/// Every criterion of a run (its summary, and its desired C.y force for the force limits),
/// in [`CRITERIA`] order; the run passes when all pass.
pub fn judge(s: &Summary, f_d_n: Real) -> Vec<Criterion> {
    CRITERIA
        .iter()
        .map(|c| {
            let limit = c.limit.value(f_d_n);
            let verdict = match c.judge {
                Judge::Below => Verdict::Below(
                    super::metrics::get(c.name)
                        .and_then(|m| (m.read)(s))
                        .filter(|v| v.is_finite()),
                    c.doc.into(),
                ),
                Judge::Rule(rule) => rule(s),
            };
            match verdict {
                Verdict::Below(value, note) => Criterion {
                    name: c.name.into(),
                    value,
                    limit,
                    pass: value.zip(limit).is_some_and(|(v, l)| v < l),
                    note,
                },
                Verdict::Yes(pass, value, note) => Criterion {
                    name: c.name.into(),
                    value,
                    limit: None,
                    pass,
                    note,
                },
            }
        })
        .collect()
}

fn complete(s: &Summary) -> Verdict {
    let note = if s.complete {
        "ran to t_end_s".into()
    } else {
        format!(
            "interrupted: {}",
            s.stop_reason.as_deref().unwrap_or_default()
        )
    };
    Verdict::Yes(s.complete, None, note)
}

fn stable(s: &Summary) -> Verdict {
    let note = if s.stable {
        "no health check tripped".into()
    } else {
        format!("diverged: {}", s.stop_reason.as_deref().unwrap_or_default())
    };
    Verdict::Yes(s.stable, None, note)
}

fn ring_held(s: &Summary) -> Verdict {
    let note = match s.t_ring_lost_s {
        None => "the ring force stayed above 1 N after flush".into(),
        Some(t) => format!("ring lost at {t:.3} s (force under 1 N for 0.1 s)"),
    };
    Verdict::Yes(s.t_ring_lost_s.is_none(), s.t_ring_lost_s, note)
}

/// Force tracking in the hold: from `HOLD_SETTLE_S` after flush to the end; fails when the
/// face never came flush, not judged when the run ends within `HOLD_SETTLE_S + HOLD_MIN_S`
/// of the flush.
fn hold(s: &Summary) -> Verdict {
    let what = "N, RMS of the true C.y force's error from f_d";
    match s.t_aligned_s {
        None => Verdict::Below(None, format!("{what}: the face never came flush")),
        Some(t) if s.t_end_s < hold_start(t) + HOLD_MIN_S => Verdict::Yes(
            true,
            None,
            format!(
                "not judged: the run ended {:.1} s after the flush ({t:.3} s), the hold is judged from {HOLD_SETTLE_S} s after it for at least {HOLD_MIN_S} s",
                s.t_end_s - t
            ),
        ),
        Some(_) => Verdict::Below(
            s.force_y_hold_rms_error_n,
            format!("{what} from {HOLD_SETTLE_S} s after flush to the end, limit 5% of f_d"),
        ),
    }
}

/// Force tracking while the cylinders push the segment towards the ring: judged when that
/// phase lasted over 1 s (a scenario whose tips touch at the ring has none).
fn push(s: &Summary) -> Verdict {
    match s.force_y_push_rms_error_n {
        Some(v) => Verdict::Below(
            Some(v),
            "N, RMS of the true C.y force's error from f_d from 1 s after the tips touch \
             until ring contact, limit 5% of f_d"
                .into(),
        ),
        None => Verdict::Yes(
            true,
            None,
            match s.t_cylinder_contact_s {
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
