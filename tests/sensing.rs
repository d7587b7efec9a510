//! The flange F/T sensor and its payload compensation (issue 15): the raw reading carries
//! the segment's weight, the controller's compensation removes it with its own model, the
//! tare removes what that model gets wrong at rest; the ideal sensor reads the contact
//! wrench alone. Runs to 12 s (the ring is met at 8.0 s, flush by about 10 s).
use erector::trace::{Mode, Trace};
use std::path::PathBuf;

mod common;
use common::{erector, fresh_tmp, s, stderr};

/// The paper scenario to 12 s with `sets`; its trace.
fn run(tag: &str, sets: &[&str]) -> Trace {
    let d: PathBuf = fresh_tmp("sensing", tag);
    let mut a = vec!["run", "scenarios/paper.toml", "--quiet", "--out", s(&d)];
    a.extend(["--set", "sim.t_end_s=12"]);
    for x in sets {
        a.extend(["--set", x]);
    }
    let o = erector(&a);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    let t = Trace::read(&d.join("trace.csv")).unwrap();
    let _ = std::fs::remove_dir_all(&d);
    t
}

/// Norms of the force and torque parts of the six columns `prefix{fx_n..tz_nm}` of a row.
fn norms(t: &Trace, row: &[f64], prefix: &str) -> (f64, f64) {
    let v: Vec<f64> = ["fx_n", "fy_n", "fz_n", "tx_nm", "ty_nm", "tz_nm"]
        .iter()
        .map(|a| row[t.col(&format!("{prefix}{a}")).unwrap()])
        .collect();
    (
        v[..3].iter().map(|x| x * x).sum::<f64>().sqrt(),
        v[3..].iter().map(|x| x * x).sum::<f64>().sqrt(),
    )
}

/// Rows with `t0 <= t <= t1`.
fn between<'a>(t: &'a Trace, t0: f64, t1: f64) -> impl Iterator<Item = (usize, &'a Vec<f64>)> {
    t.rows
        .iter()
        .enumerate()
        .filter(move |(_, r)| r[0] >= t0 && r[0] <= t1)
}

const WEIGHT_N: f64 = 1200.0 * 9.81;

/// No model error, no tare: the raw flange reading at rest is the segment's weight (11 772 N
/// within 0.1%: fails if the reading left the payload out), the compensated reading is
/// within 1 N and 1 N m of the true contact wrench at rest (fails by 11.8 kN if the weight
/// were left in it) and within 2% of it at every sample in contact, the tips' impact
/// included (measured: 1e-13 relative; the compensation and the truth are the same
/// Newton-Euler equations, one with the engine's motion, one with the encoders').
#[test]
fn the_flange_reading_weighs_the_segment_and_its_compensation_leaves_the_contact() {
    let t = run(
        "nominal",
        &["model_error.enabled=false", "sensor.tare=false"],
    );
    for (_, r) in between(&t, 1.0, 4.7) {
        let (raw_f, _) = norms(&t, r, "raw_S_");
        assert!(
            (raw_f - WEIGHT_N).abs() < 1e-3 * WEIGHT_N,
            "raw {raw_f} N at {}",
            r[0]
        );
        let (ef, et) = norms(&t, r, "sense_err_C_");
        assert!(
            ef < 1.0 && et < 1.0,
            "at rest: {ef} N, {et} N m at {}",
            r[0]
        );
    }
    let mut n = 0;
    for (i, r) in between(&t, 4.7, 12.0) {
        if t.modes[i] == Mode::Free {
            continue;
        }
        n += 1;
        let (ef, et) = norms(&t, r, "sense_err_C_");
        let (tf, tt) = norms(&t, r, "true_C_");
        assert!(ef <= 0.02 * tf, "in contact: {ef} N of {tf} at {}", r[0]);
        assert!(
            et <= 0.02 * tt.max(1.0),
            "in contact: {et} N m of {tt} at {}",
            r[0]
        );
    }
    assert!(n > 5000, "only {n} samples in contact");
}

/// The ideal sensor reads the contact wrench alone: with no model error its reading is the
/// true contact wrench to round-off (1e-6 N, N m) at every sample, and at rest it reads no
/// weight.
#[test]
fn the_ideal_sensor_reads_the_contact_wrench_alone() {
    let t = run(
        "ideal",
        &["model_error.enabled=false", "sensor.model=\"ideal\""],
    );
    for r in &t.rows {
        let (ef, et) = norms(&t, r, "sense_err_C_");
        assert!(ef < 1e-6 && et < 1e-6, "{ef} N, {et} N m at {}", r[0]);
    }
    for (_, r) in between(&t, 1.0, 4.7) {
        assert!(norms(&t, r, "raw_S_").0 < 1e-6);
    }
}

/// With the controller's 10% mass error (seed 1) and no tare, the compensated reading at
/// rest is off by the model's payload mass error times g (within 1%); the tare (3.5-4.5 s,
/// with the mass identified from the weight it reads) brings it within 1 N and 1 N m of
/// the truth at rest after the window.
#[test]
fn the_tare_removes_the_models_payload_error() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml");
    let sc = erector::scenario::load_scenario(path.as_ref(), &[]).unwrap();
    let b =
        erector::sim::build(&sc, &erector::sim::setup::resolve_urdf(&sc, path.as_ref())).unwrap();
    let m = &b.controller_model;
    let link = m.frames[b.sensor_frame].body_link(m);
    let m_model = m.description.payload(link).unwrap().mass;
    let want = (1200.0 - m_model).abs() * 9.81;
    assert!(
        want > 100.0,
        "seed 1's mass error is too small to test: {want} N"
    );
    let raw = run("untared", &["sensor.tare=false"]);
    for (_, r) in between(&raw, 3.0, 4.7) {
        let (ef, _) = norms(&raw, r, "sense_err_C_");
        assert!(
            (ef - want).abs() < 0.01 * want,
            "{ef} N against {want} at {}",
            r[0]
        );
    }
    let tared = run("tared", &[]);
    for (_, r) in between(&tared, 4.5, 4.79) {
        let (ef, et) = norms(&tared, r, "sense_err_C_");
        assert!(ef < 1.0 && et < 1.0, "tared: {ef} N, {et} N m at {}", r[0]);
    }
}
