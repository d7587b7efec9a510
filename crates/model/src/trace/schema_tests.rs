//! Tests of the trace schema.
use super::*;

/// The paper erector's header (7 joints, q3 prismatic, 2 tips): named and indexed group by
/// group, recognised by its reader, one value per column.
#[test]
fn schema_reproduces_the_paper_header_and_indexes_it() {
    use JointUnit::*;
    let s = Schema::new(vec![Rad, Rad, Rad, M, Rad, Rad, Rad], 2, hybrid_columns());
    let (h, c) = s.layout();
    assert_eq!(h.len(), s.width());
    assert_eq!(&h[..4], ["t_s", "mode", "q0_rad", "q1_rad"]);
    assert_eq!(h[5], "q3_m");
    assert_eq!(h[c.qd[3]], "qd3_m_s");
    assert_eq!(h[c.tau[3]], "tau3_n");
    assert_eq!(h[c.tau[4]], "tau4_nm");
    assert_eq!(h[c.sources[2][6]], "tip1_pen_m");
    assert_eq!(h[c.cylinders[1][1]], "cyl1_force_n");
    assert_eq!(h[c.cylinders[1][2]], "cyl1_stroke_sensed_m");
    assert_eq!(h[c.sense_err_C[3]], "sense_err_C_tx_nm");
    assert_eq!(h[c.pose_err_C[5]], "pose_err_C_rotz_rad");
    assert_eq!(h[c.face_angle()], "face_angle_rad");
    assert_eq!(h.last().unwrap(), "faults");
    assert_eq!(Schema::of_header(&h), Some(s.clone()));
    // a permuted or truncated header is not a schema's
    let mut p = h.clone();
    p.swap(3, 4);
    assert_eq!(Schema::of_header(&p), None);
    assert_eq!(Schema::of_header(&h[..h.len() - 1]), None);
    // the record writes exactly one value per numeric column
    let z = [0.0; 7];
    let src = [SourceRecord::default(); 3];
    let r = Record {
        t: 0.0,
        mode: Mode::Free,
        q: &z,
        qd: &z,
        tau: &z,
        seg: [0.0; 6],
        est: [0.0; 6],
        sensor_C: [0.0; 6],
        sensing: Sensing::default(),
        sources: &src,
        cylinders: &[(0.0, 0.0, 0.0); 2],
        controller: &[0.0; 12],
        status: Status::default(),
    };
    let mut v = Vec::new();
    r.values_into(&mut v);
    assert_eq!(v.len() + 2, h.len());
}

/// The hybrid controller's telemetry group (as `erector_control` declares it).
pub(crate) fn hybrid_columns() -> Vec<String> {
    use crate::trace::schema::{ACCEL, AXES};
    (AXES.iter().map(|a| format!("S_{a}")))
        .chain(ACCEL.iter().map(|a| format!("a_C_{a}")))
        .collect()
}
