//! The trace's columns, in one table of groups (units in the names):
//!
//! | group | columns |
//! |---|---|
//! | time, mode | `t_s`, `mode` (`free`, `tips`, `ring`: which contact carries > 1 N) |
//! | joints | `q{k}_{rad,m}`, `qd{k}_{rad,m}_s`, `tau{k}_{nm,n}` for every joint (truth; efforts commanded) |
//! | segment pose | `seg_{x,y,z}_m`, `seg_rot{x,y,z}_rad` (truth; rotation vector of `R_WT(t) R_WT(0)ᵀ`) |
//! | estimate | `est_*`, as `seg_*`, the controller's own forward kinematics |
//! | sensed wrench | `sensor_C_{fx,fy,fz}_n`, `sensor_C_{tx,ty,tz}_nm` (in C, about the control point: T, or the leading face centre with `controller.control_point = "leading_face"`) |
//! | sensing beside truth | `raw_S_*` (the raw F/T reading in S, about S), `true_C_*` (the true contact wrench in the controller's C, about its control point), `sense_err_C_*` (`sensor_C − true_C`), `pose_err_C_{x,y,z}_m`, `_{rx,ry,rz}_rad` (estimate − truth of the segment pose, along C) |
//! | sensorless (issue 16) | `est_C_*` (the momentum observer's estimate of the contact wrench, in C about the control point), `est_err_C_*` (`est_C − true_C`) |
//! | contact sources | `{ring,tip0,..}_{fx,fy,fz}_n`, `_{px,py,pz}_m`, `_pen_m` (force on the segment, W) |
//! | cylinders | `cyl{k}_stroke_m`, `cyl{k}_force_n`, `cyl{k}_stroke_sensed_m` per acting cylinder (true stroke, force, the stroke sensor's reading) |
//! | controller | the controller's own telemetry, as it declares it ([`crate::sim::Controller`]); the hybrid controller's: `S_{x,y,z,rx,ry,rz}` (selection), `a_C_{x,y,z}_m_s2`, `a_C_{rx,ry,rz}_rad_s2` (the laws' output in C) |
//! | status | `cond`, `damped`, `saturated`, `ft_held`, `face_angle_rad`, `face_gap_m`, `ft_fallback`, `faults` |
use crate::Real;

/// A joint's unit: revolute (rad) or prismatic (m).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointUnit {
    Rad,
    M,
}

impl JointUnit {
    fn pos(self) -> &'static str {
        match self {
            JointUnit::Rad => "rad",
            JointUnit::M => "m",
        }
    }
    fn effort(self) -> &'static str {
        match self {
            JointUnit::Rad => "nm",
            JointUnit::M => "n",
        }
    }
}

/// Which contact carries force at a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Free,
    Tips,
    Ring,
}

impl Mode {
    pub fn as_str(self) -> &'static str {
        match self {
            Mode::Free => "free",
            Mode::Tips => "tips",
            Mode::Ring => "ring",
        }
    }
    /// `ring` if the ring carries more than 1 N, else `tips` if a tip does, else `free`.
    pub fn of(ring_force_n: Real, tip_force_n: Real) -> Mode {
        if ring_force_n > 1.0 {
            Mode::Ring
        } else if tip_force_n > 1.0 {
            Mode::Tips
        } else {
            Mode::Free
        }
    }
}

pub const POSE: [&str; 6] = ["x_m", "y_m", "z_m", "rotx_rad", "roty_rad", "rotz_rad"];
pub const WRENCH: [&str; 6] = ["fx_n", "fy_n", "fz_n", "tx_nm", "ty_nm", "tz_nm"];
pub const SOURCE: [&str; 7] = ["fx_n", "fy_n", "fz_n", "px_m", "py_m", "pz_m", "pen_m"];
pub const AXES: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];
pub const ACCEL: [&str; 6] = [
    "x_m_s2",
    "y_m_s2",
    "z_m_s2",
    "rx_rad_s2",
    "ry_rad_s2",
    "rz_rad_s2",
];
pub const STATUS: [&str; 8] = [
    "cond",
    "damped",
    "saturated",
    "ft_held",
    "face_angle_rad",
    "face_gap_m",
    "ft_fallback",
    "faults",
];

/// The layout of one trace: the joints (their units), the acting cylinders and the
/// controller's telemetry columns.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Schema {
    pub joints: Vec<JointUnit>,
    pub tips: usize,
    pub controller: Vec<String>,
}

/// Column indices of every group (the writer's order; the reader's lookup).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Columns {
    pub t: usize,
    pub mode: usize,
    pub q: Vec<usize>,
    pub qd: Vec<usize>,
    pub tau: Vec<usize>,
    pub seg: [usize; 6],
    pub est: [usize; 6],
    pub sensor_C: [usize; 6],
    pub raw_S: [usize; 6],
    pub true_C: [usize; 6],
    pub sense_err_C: [usize; 6],
    pub pose_err_C: [usize; 6],
    pub est_C: [usize; 6],
    pub est_err_C: [usize; 6],
    /// `[ring, tip0, ...]`, each `[fx fy fz px py pz pen]`.
    pub sources: Vec<[usize; 7]>,
    /// Per acting cylinder `[stroke, force, sensed stroke]`.
    pub cylinders: Vec<[usize; 3]>,
    /// The controller's telemetry, in its declared order.
    pub controller: Vec<usize>,
    /// In [`STATUS`] order.
    pub status: [usize; 8],
}

impl Columns {
    /// The controller's telemetry column of `name`'s position in `schema.controller`.
    pub fn controller_column(&self, schema: &Schema, name: &str) -> Option<usize> {
        let k = schema.controller.iter().position(|c| c == name)?;
        Some(self.controller[k])
    }
    pub fn face_angle(&self) -> usize {
        self.status[4]
    }
    pub fn face_gap(&self) -> usize {
        self.status[5]
    }
}

impl Schema {
    pub fn new(joints: Vec<JointUnit>, tips: usize, controller: Vec<String>) -> Schema {
        Schema {
            joints,
            tips,
            controller,
        }
    }

    /// Names of the contact sources: `ring`, `tip0`, ...
    pub fn source_names(&self) -> Vec<String> {
        std::iter::once("ring".to_string())
            .chain((0..self.tips).map(|k| format!("tip{k}")))
            .collect()
    }

    /// The header, and the index of every group, from one walk over the groups.
    pub fn layout(&self) -> (Vec<String>, Columns) {
        let mut h: Vec<String> = Vec::new();
        let mut push = |name: String| {
            h.push(name);
            h.len() - 1
        };
        let t = push("t_s".into());
        let mode = push("mode".into());
        let q = (self.joints.iter().enumerate())
            .map(|(k, u)| push(format!("q{k}_{}", u.pos())))
            .collect();
        let qd = (self.joints.iter().enumerate())
            .map(|(k, u)| push(format!("qd{k}_{}_s", u.pos())))
            .collect();
        let tau = (self.joints.iter().enumerate())
            .map(|(k, u)| push(format!("tau{k}_{}", u.effort())))
            .collect();
        let seg = POSE.map(|a| push(format!("seg_{a}")));
        let est = POSE.map(|a| push(format!("est_{a}")));
        let sensor_C = WRENCH.map(|a| push(format!("sensor_C_{a}")));
        let raw_S = WRENCH.map(|a| push(format!("raw_S_{a}")));
        let true_C = WRENCH.map(|a| push(format!("true_C_{a}")));
        let sense_err_C = WRENCH.map(|a| push(format!("sense_err_C_{a}")));
        let pose_err_C = POSE.map(|a| push(format!("pose_err_C_{a}")));
        let est_C = WRENCH.map(|a| push(format!("est_C_{a}")));
        let est_err_C = WRENCH.map(|a| push(format!("est_err_C_{a}")));
        let sources = (self.source_names().iter())
            .map(|s| SOURCE.map(|a| push(format!("{s}_{a}"))))
            .collect();
        let cylinders = (0..self.tips)
            .map(|k| {
                [
                    push(format!("cyl{k}_stroke_m")),
                    push(format!("cyl{k}_force_n")),
                    push(format!("cyl{k}_stroke_sensed_m")),
                ]
            })
            .collect();
        let controller = (self.controller.iter()).map(|c| push(c.clone())).collect();
        let status = STATUS.map(|a| push(a.to_string()));
        let cols = Columns {
            t,
            mode,
            q,
            qd,
            tau,
            seg,
            est,
            sensor_C,
            raw_S,
            true_C,
            sense_err_C,
            pose_err_C,
            est_C,
            est_err_C,
            sources,
            cylinders,
            controller,
            status,
        };
        (h, cols)
    }

    pub fn header(&self) -> Vec<String> {
        self.layout().0
    }

    pub fn columns(&self) -> Columns {
        self.layout().1
    }

    /// The schema a header was written with, if it is one: joints and tips counted by their
    /// names, then the whole header compared with the one the schema writes.
    pub fn of_header(header: &[String]) -> Option<Schema> {
        let s = Schema::guess(header);
        (s.header() == header).then_some(s)
    }

    /// Why a header is not a schema's: the first column that differs from the header of
    /// the schema its joint and tip names suggest.
    pub fn header_mismatch(header: &[String]) -> String {
        let want = Schema::guess(header).header();
        match (0..want.len().max(header.len())).find(|&i| want.get(i) != header.get(i)) {
            Some(i) => match (header.get(i), want.get(i)) {
                (Some(h), Some(w)) => format!("column {} is '{h}', expected '{w}'", i + 1),
                (None, Some(w)) => format!(
                    "{} columns, expected {} (no '{w}')",
                    header.len(),
                    want.len()
                ),
                (Some(h), None) => format!(
                    "{} columns, expected {} (extra '{h}')",
                    header.len(),
                    want.len()
                ),
                (None, None) => unreachable!(),
            },
            None => "matches".into(),
        }
    }

    /// The schema a header's joint (`q{k}_rad`, `q{k}_m`) and tip (`tip{k}_fx_n`) names
    /// suggest.
    fn guess(header: &[String]) -> Schema {
        let joints: Vec<JointUnit> = (0..)
            .map_while(|k| {
                let rad = format!("q{k}_rad");
                let m = format!("q{k}_m");
                if header.contains(&rad) {
                    Some(JointUnit::Rad)
                } else if header.contains(&m) {
                    Some(JointUnit::M)
                } else {
                    None
                }
            })
            .collect();
        let tips = (0..)
            .take_while(|k| header.contains(&format!("tip{k}_fx_n")))
            .count();
        // the controller's group: between the last cylinder's (or contact source's) column
        // and the status group
        let last = match tips {
            0 => "ring_pen_m".to_string(),
            n => format!("cyl{}_stroke_sensed_m", n - 1),
        };
        let from = header.iter().position(|h| *h == last).map_or(0, |i| i + 1);
        let to = header.len().saturating_sub(STATUS.len()).max(from);
        let controller = header[from.min(header.len())..to].to_vec();
        Schema::new(joints, tips, controller)
    }

    pub fn width(&self) -> usize {
        // poses and wrenches: seg, est, sensor_C, raw_S, true_C, sense_err_C, pose_err_C,
        // est_C, est_err_C
        2 + 3 * self.joints.len()
            + 54
            + 7 * (1 + self.tips)
            + 3 * self.tips
            + self.controller.len()
            + STATUS.len()
    }
}

pub use super::record::{Record, Sensing, SourceRecord, Status};

#[cfg(test)]
#[path = "schema_tests.rs"]
pub(crate) mod tests;
