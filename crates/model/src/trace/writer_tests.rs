//! The chunked writer's rows against the former writer's, byte for byte.
use super::*;
use crate::trace::schema::tests::hybrid_columns;
use crate::trace::{JointUnit, Sensing, SourceRecord, Status};

/// The former writer's row, formatted inline (the bytes the chunked writer must match).
fn direct(r: &Record) -> String {
    let mut v = Vec::new();
    r.values_into(&mut v);
    let mut s = format!("{},{}", r.t, r.mode.as_str());
    for x in v {
        if x.is_finite() {
            s += &format!(",{}", ryu::Buffer::new().format_finite(x));
        } else {
            s += &format!(",{x}");
        }
    }
    s + "\n"
}

/// Rows across several chunks, with repeats, signed zeros, NaN and inf, are written as
/// the former writer wrote them; no rows still give the header.
#[test]
fn chunked_rows_are_the_former_rows_byte_for_byte() {
    let schema = Schema::new(vec![JointUnit::Rad, JointUnit::M], 1, hybrid_columns());
    let dir = std::env::temp_dir().join(format!("erector-writer-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let special = [
        0.0,
        -0.0,
        Real::NAN,
        Real::INFINITY,
        -Real::INFINITY,
        1e-300,
        0.1,
    ];
    let p = dir.join("t.csv");
    let mut w = TraceWriter::create(&p, &schema).unwrap();
    let mut want = schema.header().join(",") + "\n";
    for i in 0..(3 * CHUNK_ROWS + 5) {
        let x = |k: usize| match (i + k) % 5 {
            0 => special[(i / 3 + k) % special.len()],
            1 => 7.0, // the same each row
            _ => (i as Real).sqrt() * (k as Real + 0.3),
        };
        let (q, qd, tau) = ([x(0), x(1)], [x(2), x(3)], [x(4), x(5)]);
        let src = [SourceRecord {
            force_W: [x(6), x(7), x(8)],
            point_W: [x(9), 0.0, -0.0],
            penetration_m: x(10),
        }; 2];
        let ctl: [Real; 12] = std::array::from_fn(|k| if k < 6 { 1.0 } else { x(7) });
        let r = Record {
            t: i as Real * 1e-3,
            mode: [Mode::Free, Mode::Tips, Mode::Ring][i % 3],
            q: &q,
            qd: &qd,
            tau: &tau,
            seg: std::array::from_fn(|k| x(11 + k)),
            est: [x(1); 6],
            sensor_C: [x(2); 6],
            sensing: Sensing::default(),
            sources: &src,
            cylinders: &[(x(3), x(4), x(5))],
            controller: &ctl,
            status: Status::default(),
        };
        want += &direct(&r);
        w.write(&r).unwrap();
    }
    assert_eq!(w.finish().unwrap(), 3 * CHUNK_ROWS + 5);
    assert!(std::fs::read_to_string(&p).unwrap() == want);
    let e = dir.join("e.csv");
    drop(TraceWriter::create(&e, &schema).unwrap());
    let header = schema.header().join(",") + "\n";
    assert_eq!(std::fs::read_to_string(&e).unwrap(), header);
    let _ = std::fs::remove_dir_all(&dir);
}
