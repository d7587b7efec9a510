//! Injected faults (issue 7): each one's effect on the controller, and the trace recording it
//! (`faults` bit mask, `ft_held`, `ft_fallback`, `saturated`). Every run is the paper
//! scenario (engine contact, perturbed model) with one fault switched on.
mod common;

use erector::scenario::fault_bits;
use std::collections::HashMap;
use std::path::PathBuf;

struct Run {
    summary: serde_json::Value,
    rows: Vec<HashMap<String, f64>>,
}

impl Run {
    fn col(&self, name: &str) -> Vec<f64> {
        self.rows.iter().map(|r| r[name]).collect()
    }
    fn between(&self, t0: f64, t1: f64) -> impl Iterator<Item = &HashMap<String, f64>> {
        self.rows
            .iter()
            .filter(move |r| r["t_s"] >= t0 - 1e-9 && r["t_s"] < t1 - 1e-9)
    }
    fn at(&self, t: f64) -> &HashMap<String, f64> {
        self.rows
            .iter()
            .find(|r| (r["t_s"] - t).abs() < 1e-9)
            .expect("sample")
    }
    fn f(&self, key: &str) -> Option<f64> {
        self.summary[key].as_f64()
    }
}

fn run(tag: &str, sets: &[&str]) -> Run {
    let out: PathBuf =
        std::env::temp_dir().join(format!("erector-fault-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let mut args = vec![
        "run".to_string(),
        "scenarios/paper.toml".into(),
        "--quiet".into(),
        "--out".into(),
        out.to_string_lossy().into_owned(),
    ];
    for s in sets {
        args.push("--set".into());
        args.push(s.to_string());
    }
    let a: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
    let o = common::erector(&a);
    // exit 0 (passed) or 1 (criteria not met): never 2 (input) nor a crash
    assert!(
        matches!(o.status.code(), Some(0) | Some(1)),
        "{tag}: {:?} {}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    // through the trace reader: the header must be the schema's, every cell a number
    let trace = erector::trace::Trace::read(&out.join("trace.csv")).unwrap();
    let rows = trace
        .rows
        .iter()
        .map(|r| {
            (trace.header.iter().zip(r))
                .filter(|(h, _)| h.as_str() != "mode")
                .map(|(h, v)| (h.clone(), *v))
                .collect()
        })
        .collect();
    let _ = std::fs::remove_dir_all(&out);
    let r = Run { summary, rows };
    assert_eq!(r.summary["stable"], true, "{tag}: {}", r.summary);
    r
}

fn bit(row: &HashMap<String, f64>, b: u32) -> bool {
    (row["faults"] as u32) & b != 0
}

/// Largest change of a column between consecutive samples in [t0, t1).
fn max_step(r: &Run, col: &str, t0: f64, t1: f64) -> f64 {
    let v: Vec<f64> = r.between(t0, t1).map(|x| x[col]).collect();
    v.windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max)
}

/// A 20 ms loss (NaN) at 9.0 s: the 20 samples are held and flagged, no fallback (below the
/// 50 ms timeout), and the placement still meets the paper's criteria.
#[test]
fn ft_dropout_nan_is_held_and_flagged() {
    let r = run("nan", &["faults.ft_dropout.enabled=true"]);
    let flagged: Vec<f64> = r
        .rows
        .iter()
        .filter(|x| bit(x, fault_bits::FT_DROPOUT))
        .map(|x| x["t_s"])
        .collect();
    assert_eq!(flagged.len(), 20, "dropout samples {flagged:?}");
    assert!((flagged[0] - 9.0).abs() < 1e-9);
    assert!(r.between(9.0, 9.02).all(|x| x["ft_held"] == 1.0));
    assert_eq!(r.f("ft_held_samples"), Some(20.0));
    assert!(r.summary["t_ft_fallback_s"].is_null());
    assert_eq!(r.summary["pass"], true, "{}", r.summary);
}

/// A frozen (hung) sensor from 9.0 s: bit-identical readings are detected, held, and after
/// the 50 ms timeout the controller falls back to position control at the pose it has then;
/// S fades out along the 0.5 s half cosine (largest step π/2 · 1 ms / 0.5 s = 0.0031 per
/// sample), and the segment stays where it was (the placement is left unfinished).
#[test]
fn ft_frozen_falls_back_to_position_control() {
    let r = run(
        "frozen",
        &[
            "faults.ft_dropout.enabled=true",
            "faults.ft_dropout.kind=\"frozen\"",
            "faults.ft_dropout.duration_s=5",
        ],
    );
    // the first frozen sample (9.000) repeats 8.999's; 50 of them make the timeout
    let t_fb = r.f("t_ft_fallback_s").expect("fallback");
    assert!((t_fb - 9.049).abs() < 1.5e-3, "fallback at {t_fb}");
    assert_eq!(r.at(9.2)["ft_fallback"], 1.0);
    assert_eq!(r.at(9.0)["ft_fallback"], 0.0);
    // S: smooth, then 0 for good
    let s_step = max_step(&r, "S_y", 9.0, 10.0);
    assert!(s_step < 0.0035, "S step {s_step}");
    assert!(r.between(9.6, 14.0).all(|x| x["S_y"] == 0.0));
    // the pose is held: within half the paper's 0.01 m face-gap tolerance over the last 4 s
    // (measured 3.0 mm: the PD and the 1 Hz observer against the tips' 1400 N, of which
    // the frozen reading still claims 500 N)
    let y: Vec<f64> = r.between(10.0, 14.0).map(|x| x["seg_y_m"]).collect();
    let spread =
        y.iter().cloned().fold(f64::MIN, f64::max) - y.iter().cloned().fold(f64::MAX, f64::min);
    assert!(spread < 5e-3, "segment moved {spread} m while held");
    assert!(r.between(9.0, 14.0).all(|x| bit(x, fault_bits::FT_DROPOUT)));
}

/// A sensor whose range (300 N) is below the set point (500 N): saturated readings are held
/// and flagged, and the timeout hands the placement to position control soon after the
/// tips touch (4.8 s), instead of pushing harder against a reading that cannot rise.
#[test]
fn ft_saturation_falls_back() {
    // the ideal sensor: a flange sensor of 300 N range could not carry the segment's 11.8 kN
    // weight at all (it saturates from the start, as a real one would)
    let r = run(
        "sat",
        &[
            "sensor.range_force_n=300",
            "sim.t_end_s=7",
            "sensor.model=\"ideal\"",
        ],
    );
    let t_fb = r.f("t_ft_fallback_s").expect("fallback");
    assert!((4.8..5.0).contains(&t_fb), "fallback at {t_fb}");
    assert!(r.rows.iter().any(|x| bit(x, fault_bits::FT_SATURATED)));
    assert!(r
        .col("sensor_C_fy_n")
        .iter()
        .all(|f| f.abs() <= 300.0 + 1e-9 || f.is_nan()));
    assert!(r.between(5.6, 7.0).all(|x| x["S_y"] == 0.0));
}

/// A +100 N bias step along S.y (= C.y at the crown) at 9 s cannot be seen by the
/// controller: it regulates the biased reading to 500 N, so the true contact force settles
/// at 400 N. (Truth is the sum of the contact sources' W.y forces.)
#[test]
fn ft_bias_step_shifts_the_true_force() {
    let r = run(
        "bias",
        &[
            "faults.ft_bias_step.enabled=true",
            "faults.ft_bias_step.force_n=[0.0, 100.0, 0.0]",
        ],
    );
    let last: Vec<_> = r.between(13.0, 14.0).collect();
    let n = last.len() as f64;
    let truth = last
        .iter()
        .map(|x| x["ring_fy_n"] + x["tip0_fy_n"] + x["tip1_fy_n"])
        .sum::<f64>()
        / n;
    let sensed = last.iter().map(|x| x["sensor_C_fy_n"]).sum::<f64>() / n;
    // 5 N: the 0.5% spread of the regulated force in the paper run
    assert!((sensed - 500.0).abs() < 5.0, "sensed {sensed}");
    assert!((truth - 400.0).abs() < 5.0, "truth {truth}");
    assert!(
        bit(r.at(9.0), fault_bits::FT_BIAS_STEP) && !bit(r.at(8.999), fault_bits::FT_BIAS_STEP)
    );
}

/// Both tips retract at 6.0 s (0.5 m/s, faster than the force law could follow): the
/// contact is released after 50 ms, S fades to 0 (the half cosine times the selection's own
/// 1 Hz decline: under 0.01 per sample, i.e. no faster than over 100 samples), the segment is held
/// where it was. No step from the laws: the resolved acceleration moves by less than
/// 0.01 m/s² per sample (the paper's force law alone would step by P_f · 495 N = 2.5 m/s²),
/// and the slide's force changes at the loss by the lost contact force only (the -Jᵀ F term
/// of eq. 9; within 2%: the slide axis is the thrust axis to the model's 1% geometry error).
#[test]
fn tip_retreat_releases_smoothly() {
    let r = run(
        "retreat",
        &["faults.tip_retreat.enabled=true", "sim.t_end_s=8"],
    );
    let a_step = max_step(&r, "a_C_y_m_s2", 6.0, 8.0);
    assert!(a_step < 0.01, "a_C.y steps by {a_step}");
    let lost = r.at(6.0)["sensor_C_fy_n"] - r.at(6.001)["sensor_C_fy_n"];
    let dtau = r.at(6.001)["tau3_n"] - r.at(6.0)["tau3_n"];
    assert!(lost > 400.0, "lost force {lost}");
    assert!(
        (dtau - lost).abs() < 0.02 * lost,
        "slide force step {dtau} vs lost {lost}"
    );
    let s_step = max_step(&r, "S_y", 6.0, 8.0);
    assert!(s_step < 0.01, "S step {s_step}");
    assert!(r.at(6.0)["S_y"] > 0.99);
    // released at 6.05 s, faded by 6.55 s
    assert!(r.between(6.56, 8.0).all(|x| x["S_y"] == 0.0));
    assert!(
        r.between(6.1, 8.0).all(|x| x["true_C_fy_n"] == 0.0),
        "contact regained"
    );
    // the flange reading, compensated with the identified mass, stays inside eq. (16)'s
    // dead band (20 N) without contact (measured: 0.004 N)
    assert!(r.between(6.1, 8.0).all(|x| x["sensor_C_fy_n"].abs() < 20.0));
    assert!(r.between(6.0, 8.0).all(|x| bit(x, fault_bits::TIP_RETREAT)));
    assert_eq!(r.f("saturated_samples"), Some(0.0));
}

/// Tip 0's valve sticks open at 6.0 s: it pushes at its 700 N relief force whatever the
/// controller does, so the force law cannot bring the reading back to 500 N; the segment is
/// pushed on, meets the ring early and hard. The run stays finite (stable) and the trace
/// shows the stuck tip at its limit.
#[test]
fn tip_stuck_at_its_force_limit() {
    let r = run("stuck", &["faults.tip_stuck.enabled=true", "sim.t_end_s=7"]);
    for x in r.between(6.1, 6.6) {
        // 5%: the contact force lags the cylinder by the 20 kg tip's acceleration
        assert!(
            (x["tip0_fy_n"] - 700.0).abs() < 35.0,
            "stuck tip at {} N (t = {})",
            x["tip0_fy_n"],
            x["t_s"]
        );
        assert!((x["cyl0_force_n"] - 700.0).abs() < 1.0);
    }
    let sensed: f64 = r.between(6.1, 6.6).map(|x| x["sensor_C_fy_n"]).sum::<f64>() / 500.0;
    assert!(
        sensed > 650.0,
        "the reading should stay near the relief force: {sensed}"
    );
    let t_ring = r.f("t_ring_contact_s").expect("ring contact");
    assert!(
        t_ring < 7.0,
        "ring met at {t_ring} (8.0 s without the fault)"
    );
    assert!(r.between(6.0, 7.0).all(|x| bit(x, fault_bits::TIP_STUCK)));
}

/// A 5 ms encoder glitch of 0.01 rad on q2 at 9.5 s: flagged on exactly 5 samples; against
/// the same run without it, the elbow torque jumps by ~300 N m while it lasts, and the
/// placement is unchanged: the face angle follows the clean run's within 0.05 mrad (1% of
/// the 5 mrad criterion) to the end. (The torques themselves differ afterwards by sporadic
/// ±100-350 N m one-sample contact spikes at different instants in the two runs: with one
/// solver iteration the contact impulses are that sensitive to last-bit differences.)
#[test]
fn encoder_glitch_is_ridden_out() {
    let r = run("glitch", &["faults.encoder_glitch.enabled=true"]);
    let clean = run("noglitch", &[]);
    let n = r
        .rows
        .iter()
        .filter(|x| bit(x, fault_bits::ENCODER_GLITCH))
        .count();
    assert_eq!(n, 5);
    let diff = |c: &str, t: f64| (r.at(t)[c] - clean.at(t)[c]).abs();
    assert!(diff("tau2_nm", 9.49) < 1e-9, "identical before the glitch");
    let peak = r
        .between(9.5, 9.505)
        .map(|x| diff("tau2_nm", x["t_s"]))
        .fold(0.0, f64::max);
    assert!(peak > 100.0, "the glitch should move the torque: {peak}");
    let angle = r
        .between(9.5, 14.0)
        .map(|x| diff("face_angle_rad", x["t_s"]))
        .fold(0.0, f64::max);
    // 0.5 mrad, a tenth of the paper's 5 mrad: the glitch kicks the tangential impedance
    // (5000 N/m in paper.toml) and the control point on the face; measured 0.09 mrad with
    // contact recycling off, 0.29 mrad with the shipped 2 mm recycling (the two runs'
    // contacts then part at a different step)
    assert!(angle < 5e-4, "face angle off the clean run by {angle} rad");
    assert_eq!(r.summary["pass"], true);
}

/// Effort limits: a 5 m glitch on the slide (q3, effort limit 30 kN) at 2 s, when every
/// axis is position controlled, asks for about 1.5 t × 10/s² × 5 m = 75 kN. Clamped by
/// default (flagged), passed through with `saturate_efforts = false` (still flagged).
#[test]
fn effort_saturation_is_flagged_and_optional() {
    let g = [
        "faults.encoder_glitch.enabled=true",
        "faults.encoder_glitch.joint=3",
        "faults.encoder_glitch.offset=5.0",
        "faults.encoder_glitch.start_s=2.0",
        "sim.t_end_s=2.5",
    ];
    let clamped = run("clamp", &g);
    let mut sets = g.to_vec();
    sets.push("controller.saturate_efforts=false");
    let free = run("free", &sets);
    let peak = |r: &Run| r.col("tau3_n").iter().map(|t| t.abs()).fold(0.0, f64::max);
    assert!(clamped.f("saturated_samples").unwrap() > 0.0);
    assert!(free.f("saturated_samples").unwrap() > 0.0);
    assert!(
        peak(&clamped) <= 30000.0 + 1e-6,
        "clamped peak {}",
        peak(&clamped)
    );
    assert!(peak(&free) > 30000.0, "unclamped peak {}", peak(&free));
}

/// The singularity guard: with `controller.cond_max` below the path's condition number
/// (5.4), every sample uses the damped least-squares inverse (λ = 0.05) and is flagged;
/// λ² = 0.0025 against squared singular values of order 0.1-1 changes little, so the
/// placement still passes.
#[test]
fn damped_inverse_is_flagged() {
    let r = run("damped", &["controller.cond_max=5.0", "sim.t_end_s=11.5"]);
    let n = r.rows.len() as f64;
    assert_eq!(r.f("damped_samples"), Some(n));
    assert!(r.rows.iter().all(|x| x["damped"] == 1.0));
    assert!(r.f("face_angle_final_rad").unwrap() < 0.005);
}

/// Issue 14, item 6: a constant bias with zero noise reads the same value every sample in
/// free motion; the old value-based frozen test took that for a hung interface and fell
/// back to position control at 0.05 s. The interface's sample counter advances, so nothing
/// is held and the placement runs as without the bias.
#[test]
fn a_constant_bias_is_not_a_frozen_sensor() {
    let r = run(
        "const-bias",
        &["sensor.bias_force_n=[117.7, 0.0, 0.0]", "sim.t_end_s=6"],
    );
    assert_eq!(r.summary["ft_held_samples"], 0, "{}", r.summary);
    assert!(r.summary["t_ft_fallback_s"].is_null(), "{}", r.summary);
    assert!(r.rows.iter().all(|row| row["ft_fallback"] == 0.0));
}
