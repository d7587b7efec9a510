//! Force control on the momentum observer (issue 16), end to end: closed on the estimate the
//! loop does not read the F/T sensor at all, and `scenarios/paper_sensorless.toml` places
//! the segment with the true C.y force within 5% of f_d.
use erector::trace::Trace;
use std::path::PathBuf;

mod common;
use common::{erector, fresh_tmp, s, stderr};

/// `scenario` to `t_end` s with `sets` (and `--seed seed`); its trace and summary.
fn run(tag: &str, scenario: &str, t_end: &str, sets: &[&str]) -> (Trace, serde_json::Value) {
    run_seeded(tag, scenario, t_end, sets, None)
}

fn run_seeded(
    tag: &str,
    scenario: &str,
    t_end: &str,
    sets: &[&str],
    seed: Option<&str>,
) -> (Trace, serde_json::Value) {
    let d: PathBuf = fresh_tmp("sensorless", tag);
    let end = format!("sim.t_end_s={t_end}");
    let mut a = vec!["run", scenario, "--quiet", "--out", s(&d), "--set", &end];
    for x in sets {
        a.extend(["--set", x]);
    }
    if let Some(seed) = seed {
        a.extend(["--seed", seed]);
    }
    let o = erector(&a);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    let t = Trace::read(&d.join("trace.csv")).unwrap();
    let sum = serde_json::from_slice(&std::fs::read(d.join("summary.json")).unwrap()).unwrap();
    let _ = std::fs::remove_dir_all(&d);
    (t, sum)
}

/// The names of the criteria a summary failed.
fn failed(sum: &serde_json::Value) -> Vec<&str> {
    sum["criteria"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["pass"] == false)
        .map(|c| c["name"].as_str().unwrap())
        .collect()
}

/// A flange sensor as wrong as it gets without failing its supervision: 3 kN of bias on
/// every force axis and 200 N of noise.
const BAD_FT: [&str; 2] = [
    "sensor.bias_force_n=[3000.0, 3000.0, 3000.0]",
    "sensor.noise_force_n=200.0",
];

/// The joint efforts the controller commanded, every sample.
fn efforts(t: &Trace) -> Vec<Vec<f64>> {
    let cols: Vec<usize> = t
        .header
        .iter()
        .enumerate()
        .filter(|(_, c)| c.starts_with("tau"))
        .map(|(i, _)| i)
        .collect();
    assert_eq!(cols.len(), 7, "{:?}", t.header);
    t.rows
        .iter()
        .map(|r| cols.iter().map(|&i| r[i]).collect())
        .collect()
}

/// Closed on the observer, the commanded efforts are bitwise the same whatever the F/T
/// reads (through the tips' impact and the ring contact, to 12 s); closed on the F/T, the
/// same bad sensor changes them (so the corruption reaches a loop that reads it).
#[test]
fn closed_on_the_observer_the_loop_never_reads_the_force_sensor() {
    let sc = "scenarios/paper_sensorless.toml";
    let (good, _) = run("obs_good", sc, "12", &[]);
    let (bad, _) = run("obs_bad", sc, "12", &BAD_FT);
    assert!(
        efforts(&good) == efforts(&bad),
        "the observer's loop changed with the F/T reading"
    );
    let ft = "controller.force_source=ft";
    let (good, _) = run("ft_good", sc, "12", &[ft]);
    let (bad, _) = run("ft_bad", sc, "12", &[ft, BAD_FT[0], BAD_FT[1]]);
    assert!(
        efforts(&good) != efforts(&bad),
        "the F/T loop did not see the sensor's bias"
    );
}

/// The first model-error draw of the Monte Carlo in results/sensorless (run 0 of seed 1).
const MC_RUN0: &str = "5225608189600411232";

/// The shipped sensorless scenario passes every criterion (angle, gap, in-plane position,
/// ring held, the true C.y force within 5% of 500 N in the push and the hold) with the
/// scenario's model draw and with the Monte Carlo's first; with the paper's force gains on
/// the same estimate that draw does not (measured since issue 30, with the cylinders on
/// their relief valves through the hold: the observer at 50 rad/s swings the hold between
/// -1.4 and +1.4 kN, the ring lost and regained, 981 N RMS off f_d; before, with the
/// cylinders a spring from 12.8 s, the ring was lost at 12.8 s), so the test fails if the
/// scenario's gains stop mattering.
#[test]
fn the_sensorless_scenario_places_the_segment_on_the_estimate_alone() {
    let sc = "scenarios/paper_sensorless.toml";
    for seed in [None, Some(MC_RUN0)] {
        let (_, sum) = run_seeded("placement", sc, "30", &[], seed);
        let failed = failed(&sum);
        assert!(failed.is_empty(), "seed {seed:?}: failed {failed:?}");
        // the headline metrics judge the wrench the loop closed on, the estimate (they read
        // 0 N while they looked at the unused F/T channel)
        let f = sum["force_y_final_n"].as_f64().unwrap();
        assert!(
            (f - 500.0).abs() < 25.0,
            "seed {seed:?}: final C.y force {f} N"
        );
    }
    let paper_gains = [
        "controller.force.p_f=5e-3",
        "controller.force.p_i=5e-3",
        "controller.observer.gain_rad_s=50",
    ];
    let (_, sum) = run_seeded("paper_gains", sc, "30", &paper_gains, Some(MC_RUN0));
    // it fails as measured: a stable run whose hold swings (not some other breakage)
    let failed = failed(&sum);
    assert_eq!(sum["stable"], true);
    assert_eq!(
        failed,
        ["force_y_hold_rms_error_n"],
        "the paper's gains on the estimate"
    );
}
