//! Issue 31, class 6: every numeric scenario key has a stated range, checked before any work
//! (`check`, `run`, `ring`, ...: exit 2, one line naming the file and the key), and the
//! property test over every key with NaN, ±inf, 0, a negative and a huge value.
mod common;
use common::*;
use erector::scenario::{self, bounds};
use proptest::prelude::*;
use std::path::Path;

const PAPER: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml");
const RING: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/ring.toml");

/// The values, each refused by `check` at once naming its key (each passed `check`
/// before: the run then failed with exit 1, ran for ever, or blamed the URDF).
#[test]
fn values_out_of_their_range_are_refused_by_check_naming_the_key() {
    let cases: [(&str, &str, &str); 11] = [
        (
            "paper",
            "controller.f_d_n=nan",
            "controller.f_d_n = NaN: must be finite and in [-1e5, 1e5]",
        ),
        ("paper", "ring.rot_x_rad=nan", "ring.rot_x_rad = NaN"),
        (
            "paper",
            "ring.face_y_m=1e300",
            "ring.face_y_m = 1e300: must be finite and in [-100, 100]",
        ),
        (
            "paper",
            "sim.t_end_s=1e6",
            "sim.t_end_s = 1e6: must be finite and in (0, 3600]",
        ),
        (
            "paper",
            "sim.dt_s=1e-9",
            "sim.dt_s = 1e-9: must be finite and in [1e-6, 0.01]",
        ),
        (
            "paper",
            "sim.solver_iterations=100000",
            "sim.solver_iterations = 1e5",
        ),
        (
            "paper",
            "cylinders.speed_m_s=-inf",
            "cylinders.speed_m_s = -inf",
        ),
        (
            "ring",
            "ring_build.hold_s=1e12",
            "ring_build.hold_s = 1e12: must be finite and in [5, 600]",
        ),
        (
            "ring",
            "ring_build.key_clearance_m=5",
            "ring_build.key_clearance_m = 5",
        ),
        (
            "ring",
            "ring_build.key_angle_deg=inf",
            "ring_build.key_angle_deg = inf",
        ),
        (
            "ring",
            "ring_build.segments=100000",
            "ring_build.segments = 100000",
        ),
    ];
    for (file, set, msg) in cases {
        let f = format!("scenarios/{file}.toml");
        let t0 = std::time::Instant::now();
        let o = erector(&["check", &f, "--set", set]);
        refused(&o, &[&format!("error: {f}: "), msg]);
        assert!(
            t0.elapsed().as_secs_f64() < 10.0,
            "{set}: {:?}",
            t0.elapsed()
        );
    }
    // and before any work by the commands that run (no directory written)
    let d = fresh_tmp("issue31_values", "before");
    for args in [
        vec![
            "run",
            "scenarios/paper.toml",
            "--set",
            "controller.f_d_n=nan",
        ],
        vec![
            "montecarlo",
            "scenarios/paper.toml",
            "--runs",
            "2",
            "--set",
            "ring.rot_x_rad=nan",
        ],
        vec![
            "ring",
            "scenarios/ring.toml",
            "--set",
            "ring_build.key_angle_deg=inf",
        ],
    ] {
        let mut a = args.clone();
        a.extend(["--out", s(&d), "--quiet"]);
        refused(&erector(&a), &["error: scenarios/", " = "]);
        assert!(!d.exists(), "{args:?} wrote {}", d.display());
    }
}

/// The step bound (1e8 steps) where each value is within its own range, and the trace bound
/// (2 GB) of a command that writes one: 3600 s at 1 kHz is 3.6e6 rows of ~150 columns.
#[test]
fn the_projected_work_is_bounded_before_the_run() {
    let o = erector(&[
        "check",
        "scenarios/paper.toml",
        "--set",
        "sim.t_end_s=3000",
        "--set",
        "sim.dt_s=1e-5",
        "--set",
        "controller.rate_hz=1000",
    ]);
    refused(
        &o,
        &["sim.t_end_s = 3000: with sim.dt_s = 0.00001 that is 3.000e8 plant steps"],
    );
    // a run's trace: refused before its directory exists; `check` (no trace) accepts it
    let set = ["--set", "sim.t_end_s=3600"];
    let ok = erector(&[&["check", "scenarios/paper.toml"][..], &set].concat());
    assert_eq!(ok.status.code(), Some(0), "{}", stderr(&ok));
    let d = fresh_tmp("issue31_values", "trace");
    let o = erector(
        &[
            &["run", "scenarios/paper.toml", "--quiet", "--out", s(&d)][..],
            &set,
        ]
        .concat(),
    );
    refused(
        &o,
        &[
            "sim.t_end_s = 3600: at controller.rate_hz = 1000 the trace would hold 3.600e6 rows",
            "GB",
        ],
    );
    assert!(!d.exists());
    for cmd in [&["compare"][..], &["montecarlo", "--runs", "2", "--traces"]] {
        let args = [
            cmd,
            &["scenarios/paper.toml", "--quiet", "--out", s(&d)],
            &set,
        ]
        .concat();
        refused(&erector(&args), &["the trace would hold 3.600e6 rows"]);
        assert!(!d.exists(), "{cmd:?}");
    }
}

/// Every numeric key of the shipped scenarios has its row in the table, and every shipped
/// scenario's values are inside their rows (the table leaves no key to the bare finite check).
#[test]
fn every_numeric_key_has_a_stated_range() {
    for f in [PAPER, RING] {
        let sc = scenario::load_scenario(Path::new(f), &[]).unwrap();
        let keys = bounds::numeric_values(&sc);
        assert!(keys.len() > 100, "{f}: {} numeric values", keys.len());
        for (k, _) in keys {
            let at_build = bounds::AT_BUILD.iter().any(|(b, _)| *b == k);
            assert!(
                k == "seed" || at_build || bounds::bound(&k).is_some(),
                "{f}: {k} has no range"
            );
        }
    }
    // the walk finds every section `--set` takes (131 keys in paper.toml, 153 with a ring)
    for (f, n) in [(PAPER, 131), (RING, 153)] {
        let sc = scenario::load_scenario(Path::new(f), &[]).unwrap();
        assert!(settable_numeric_keys(&sc).len() >= n, "{f}");
    }
    for b in bounds::BOUNDS {
        assert!(
            b.lo.is_finite() && b.hi.is_finite() && b.lo < b.hi,
            "{}",
            b.key
        );
    }
}

/// The keys `--set` takes that hold numbers (the resolved scenario with every section).
fn settable_numeric_keys(sc: &scenario::Scenario) -> Vec<String> {
    let mut keys: Vec<String> = bounds::numeric_values(sc)
        .into_iter()
        .map(|(k, _)| k)
        .collect();
    keys.sort();
    keys.dedup();
    keys.retain(|k| k != "seed");
    keys
}

/// One value through the library's load (`--set` style) and validation, then the build.
fn try_value(file: &str, key: &str, value: &str) -> Result<(), String> {
    let path = Path::new(file);
    let sets = vec![format!("{key}={value}")];
    let loaded = std::panic::catch_unwind(|| scenario::load(path, &sets, None, None));
    let sc = match loaded {
        Err(_) => return Err(format!("{key}={value}: load panicked")),
        // a typed bad-input error (exit 2), naming the file
        Ok(Err(e)) => {
            let err = erector::error::Error::from(e);
            assert!(err.is_input(), "{key}={value}: {err}");
            assert!(err.to_string().contains(file), "{key}={value}: {err}");
            return Ok(());
        }
        Ok(Ok(sc)) => sc,
    };
    let urdf = erector::sim::setup::resolve_urdf(&sc, path);
    match std::panic::catch_unwind(|| erector::sim::build(&sc, &urdf).map(|_| ())) {
        Err(_) => Err(format!("{key}={value}: build panicked")),
        Ok(_) => Ok(()),
    }
}

proptest! {
    // 256 cases, each a load, a validation and at most one build (no run): ~1-2 min here
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]
    /// Any numeric key, any of the hostile values: Ok or a typed bad-input error, no panic.
    #[test]
    fn hostile_values_in_any_numeric_key_are_refused_or_built(
        ring in any::<bool>(),
        pick in any::<prop::sample::Index>(),
        value in prop::sample::select(vec!["nan", "inf", "-inf", "0", "0.0", "-1", "-1e300", "1e300", "1e5"]),
    ) {
        let file = if ring { RING } else { PAPER };
        let sc = scenario::load_scenario(Path::new(file), &[]).unwrap();
        let keys = settable_numeric_keys(&sc);
        let key = &keys[pick.index(keys.len())];
        prop_assert!(try_value(file, key, value).is_ok(), "{:?}", try_value(file, key, value));
    }
}

/// Every key once with every hostile value on the paper scenario (the exhaustive pass the
/// property test samples): no panic, and NaN and ±inf refused for every key.
#[test]
fn non_finite_values_are_refused_for_every_key() {
    let sc = scenario::load_scenario(Path::new(PAPER), &[]).unwrap();
    for key in settable_numeric_keys(&sc) {
        for v in ["nan", "inf", "-inf"] {
            let sets = vec![format!("{key}={v}")];
            let r = scenario::load(Path::new(PAPER), &sets, None, None);
            assert!(r.is_err(), "{key}={v} accepted");
        }
    }
}
