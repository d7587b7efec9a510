//! One trace row by group ([`Record`]), in the order of [`super::schema`].
use crate::Real;

use super::schema::Mode;

/// One contact source at a sample: force on the segment (W), application point, penetration.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SourceRecord {
    pub force_W: [Real; 3],
    pub point_W: [Real; 3],
    pub penetration_m: Real,
}

/// Sensing beside truth at a sample (see the module's table).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sensing {
    pub raw_S: [Real; 6],
    pub true_C: [Real; 6],
    pub sense_err_C: [Real; 6],
    pub pose_err_C: [Real; 6],
    /// The momentum observer's estimate (issue 16) and its error from `true_C`.
    pub est_C: [Real; 6],
    pub est_err_C: [Real; 6],
}

/// The controller's and the checks' flags at a sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Status {
    pub cond: Real,
    pub damped: bool,
    pub saturated: bool,
    pub ft_held: bool,
    pub face_angle_rad: Real,
    pub face_gap_m: Real,
    pub ft_fallback: bool,
    /// Bit mask of the active faults ([`crate::scenario::fault_bits`]).
    pub faults: u32,
}

/// One row, by group: what the writer writes in the schema's order.
#[derive(Debug, Clone, Copy)]
pub struct Record<'a> {
    pub t: Real,
    pub mode: Mode,
    pub q: &'a [Real],
    pub qd: &'a [Real],
    pub tau: &'a [Real],
    pub seg: [Real; 6],
    pub est: [Real; 6],
    pub sensor_C: [Real; 6],
    pub sensing: Sensing,
    /// `[ring, tip0, ...]`.
    pub sources: &'a [SourceRecord],
    /// Per acting cylinder `(stroke_m, force_n, sensed stroke_m)`.
    pub cylinders: &'a [(Real, Real, Real)],
    /// The controller's telemetry, in the schema's `controller` order.
    pub controller: &'a [Real],
    pub status: Status,
}

impl Record<'_> {
    /// The numbers after `t_s` and `mode`, in the schema's order.
    pub fn values_into(&self, out: &mut Vec<Real>) {
        out.clear();
        out.extend_from_slice(self.q);
        out.extend_from_slice(self.qd);
        out.extend_from_slice(self.tau);
        out.extend_from_slice(&self.seg);
        out.extend_from_slice(&self.est);
        out.extend_from_slice(&self.sensor_C);
        let g = &self.sensing;
        for v in [
            &g.raw_S,
            &g.true_C,
            &g.sense_err_C,
            &g.pose_err_C,
            &g.est_C,
            &g.est_err_C,
        ] {
            out.extend_from_slice(v);
        }
        for s in self.sources {
            out.extend_from_slice(&s.force_W);
            out.extend_from_slice(&s.point_W);
            out.push(s.penetration_m);
        }
        for &(stroke, force, sensed) in self.cylinders {
            out.extend_from_slice(&[stroke, force, sensed]);
        }
        out.extend_from_slice(self.controller);
        let b = |x: bool| x as u8 as Real;
        let st = &self.status;
        out.extend_from_slice(&[
            st.cond,
            b(st.damped),
            b(st.saturated),
            b(st.ft_held),
            st.face_angle_rad,
            st.face_gap_m,
            b(st.ft_fallback),
            st.faults as Real,
        ]);
    }
}
