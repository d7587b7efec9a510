//! The sensor module's options, and the loop's health checks.
use erector::scenario::{self, Scenario};
use erector::sensor::{Encoders, FtSensor};
use nalgebra::{Rotation3, Vector3};

mod common;

#[test]
fn ft_sensor_rotates_into_s_and_applies_bias_noise_lowpass_dropout() {
    let r = Rotation3::from_euler_angles(0.0, -std::f64::consts::FRAC_PI_2, 0.0);
    let f = Vector3::new(0.0, 500.0, 0.0);
    let t = Vector3::new(0.0, 0.0, 800.0);
    let mut ideal = FtSensor::new(
        &scenario::Sensor::default(),
        &scenario::Faults::default(),
        1,
    );
    let s = ideal.sample(0.0, &f, &t, &r, 1e-3);
    // exact: R_WS^T f
    assert!((s.force_S - r.inverse() * f).norm() < 1e-12 && s.valid);
    let mut cfg = scenario::Sensor {
        bias_force_n: [1.0, 2.0, 3.0],
        ..Default::default()
    };
    let s = FtSensor::new(&cfg, &scenario::Faults::default(), 1).sample(0.0, &f, &t, &r, 1e-3);
    assert!((s.force_S - r.inverse() * f - Vector3::new(1.0, 2.0, 3.0)).norm() < 1e-12);
    // noise: seeded, reproducible, with the stated standard deviation (5% over 20000 draws)
    cfg = scenario::Sensor {
        noise_force_n: 2.0,
        ..Default::default()
    };
    let (mut a, mut b) = (
        FtSensor::new(&cfg, &scenario::Faults::default(), 7),
        FtSensor::new(&cfg, &scenario::Faults::default(), 7),
    );
    let mut sum2 = 0.0;
    let n = 20000;
    for _ in 0..n {
        let (x, y) = (
            a.sample(0.0, &f, &t, &r, 1e-3),
            b.sample(0.0, &f, &t, &r, 1e-3),
        );
        assert_eq!(x.force_S, y.force_S);
        sum2 += (x.force_S - r.inverse() * f).norm_squared() / 3.0;
    }
    let sigma = (sum2 / n as f64).sqrt();
    assert!((sigma - 2.0).abs() < 0.1, "sigma {sigma}");
    // first-order low-pass: a step reaches 1 - e^-1 after one time constant (1 ms steps)
    cfg = scenario::Sensor {
        lowpass_hz: 10.0,
        ..Default::default()
    };
    let mut lp = FtSensor::new(&cfg, &scenario::Faults::default(), 1);
    lp.sample(
        0.0,
        &Vector3::zeros(),
        &Vector3::zeros(),
        &Rotation3::identity(),
        1e-3,
    );
    let tau_steps = (1.0 / (std::f64::consts::TAU * 10.0) / 1e-3).round() as usize; // 16
    let mut y = 0.0;
    for _ in 0..tau_steps {
        y = lp
            .sample(
                0.0,
                &Vector3::new(1.0, 0.0, 0.0),
                &Vector3::zeros(),
                &Rotation3::identity(),
                1e-3,
            )
            .force_S
            .x;
    }
    assert!(
        (y - (1.0 - (-1.0f64).exp())).abs() < 0.02,
        "after one time constant: {y}"
    );
    // dropout: NaN and flagged, at the stated rate (±2% over 20000)
    cfg = scenario::Sensor {
        dropout_probability: 0.1,
        ..Default::default()
    };
    let mut d = FtSensor::new(&cfg, &scenario::Faults::default(), 3);
    let lost = (0..n)
        .filter(|_| !d.sample(0.0, &f, &t, &r, 1e-3).valid)
        .count();
    assert!((lost as f64 / n as f64 - 0.1).abs() < 0.02, "{lost}");
}

#[test]
fn encoders_quantize_and_keep_q0_exact() {
    let cfg = scenario::Encoder {
        quantization: 0.01,
        ..Default::default()
    };
    let mut e = Encoders::new(&cfg, &scenario::Faults::default(), 1, &[0]);
    let (mut q, mut qd) = ([0.0; 7], [0.0; 7]);
    e.sample(0.0, &[0.123; 7], &[0.5; 7], &mut q, &mut qd);
    assert_eq!(q[0], 0.123);
    for k in 1..7 {
        assert!((q[k] - 0.12).abs() < 1e-12, "{}", q[k]);
    }
}

/// A controller that cannot hold the arm (absurd force gain) stops with a reason, keeps its
/// trace and writes summary.json with stable = false; the CLI exits 1.
#[test]
fn diverging_run_keeps_trace_and_reports_unstable() {
    let out = std::env::temp_dir().join(format!("erector-diverge-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let d = out.to_str().unwrap();
    let st = common::erector(&[
        "run",
        "scenarios/paper.toml",
        "--quiet",
        "--set",
        // 4000 × the paper's P_f: the contact loop runs away within 0.15 s of the tips
        // touching (5, 1000 ×, now stays bounded: the contact release catches it)
        "controller.force.p_f=20",
        "--set",
        "sim.t_end_s=7",
        "--out",
        d,
    ]);
    assert_eq!(
        st.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["stable"], false);
    assert!(
        s["stop_reason"].as_str().unwrap().contains("t = "),
        "{}",
        s["stop_reason"]
    );
    let trace = std::fs::read_to_string(out.join("trace.csv")).unwrap();
    let rows = trace.lines().count();
    assert!(
        rows > 4000,
        "the trace up to the divergence is kept: {rows} rows"
    );
    let _ = std::fs::remove_dir_all(&out);
    let _ = Scenario::default_named("x");
}

/// The runaway-contact check: a contact force above `sim.max_contact_force_n` stops the run
/// as unstable. With the bound at 300 N (below the tips' 500 N push, let alone the impact's
/// ~4.5 kN peak) the run must stop as the tips touch (4.80 s) naming a tip; at the default
/// 200 kN the whole placement passes (`paper.rs::paper_engine_nominal`), so the check
/// cannot be what a finite engine force trips by accident.
#[test]
fn a_runaway_contact_force_makes_the_run_unstable() {
    let out = std::env::temp_dir().join(format!("erector-runaway-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let d = out.to_str().unwrap();
    let st = common::erector(&[
        "run",
        "scenarios/paper.toml",
        "--quiet",
        "--set",
        "sim.max_contact_force_n=300",
        "--set",
        "sim.t_end_s=6",
        "--out",
        d,
    ]);
    assert_eq!(
        st.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["stable"], false);
    let why = s["stop_reason"].as_str().unwrap();
    assert!(why.starts_with("runaway contact: tip "), "{why}");
    let t: f64 = why
        .rsplit("t = ")
        .next()
        .unwrap()
        .trim_end_matches(" s)")
        .parse()
        .unwrap();
    assert!(
        (4.79..4.9).contains(&t),
        "stopped at {t} s, not as the tips touch"
    );
    let _ = std::fs::remove_dir_all(&out);
}
