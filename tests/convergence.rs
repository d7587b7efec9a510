//! The engine's outcome does not move with a discretization choice (issue 14): the segment
//! collider's facet count, the plant step. Runs to 16 s (flush at 10.8 s, settled by then);
//! the tolerances are the (2 mm and 3% / 2 mm and 0.3 mrad); results/convergence/
//! has the full study at 30 s.
use erector::report::Summary;
use erector::scenario::load_scenario;
use erector::sim;

fn run(sets: &[String]) -> Summary {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml");
    let mut all = sets.to_vec();
    all.push("sim.t_end_s=16".into());
    let sc = load_scenario(path.as_ref(), &all).unwrap();
    let urdf = sim::setup::resolve_urdf(&sc, path.as_ref());
    let b = sim::build(&sc, &urdf).unwrap();
    sim::run::run(
        erector::control::simulation(b),
        &mut erector::trace::NoTrace,
        |_| {},
    )
    .unwrap()
    .summary
}

/// 7, 8, 9 and 24 facets (8 and 24 put a facet edge 10 mm from the tips; the former compound
/// collider ended 75.7, 43.5, -17.2 and 43.5 mm off tangentially with these four).
#[test]
fn facet_count_does_not_move_the_outcome() {
    let s: Vec<Summary> = [7, 8, 9, 24]
        .iter()
        .map(|p| run(&[format!("segment.pieces={p}")]))
        .collect();
    let t: Vec<f64> = s.iter().map(|x| x.inplane_tangential_final_m).collect();
    let tx: Vec<f64> = s
        .iter()
        .map(|x| x.torque_x_align_mean_nm.unwrap())
        .collect();
    let spread = |v: &[f64]| {
        v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min)
    };
    assert!(spread(&t) < 0.002, "tangential offsets {t:?}");
    assert!(spread(&tx) < 0.03 * tx[1], "τx plateaus {tx:?}");
    assert!(s.iter().all(|x| x.pass), "all four pass");
}

#[test]
fn plant_step_does_not_move_the_outcome() {
    let a = run(&[]);
    let b = run(&["sim.dt_s=0.0005".into()]);
    let d = (a.inplane_tangential_final_m - b.inplane_tangential_final_m)
        .abs()
        .max((a.inplane_radial_final_m - b.inplane_radial_final_m).abs());
    assert!(d < 0.002, "offsets differ by {d} m");
    let da = (a.face_angle_final_rad - b.face_angle_final_rad).abs();
    assert!(da < 3e-4, "face angles differ by {da} rad");
}

/// Runs the paper scenario with `sets` to `t_end` s (its trace kept when `trace`).
fn run_to(
    t_end: f64,
    sets: &[&str],
    trace: bool,
) -> (Summary, Option<erector::trace::MemoryTrace>) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml");
    let mut all: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    all.push(format!("sim.t_end_s={t_end}"));
    let sc = load_scenario(path.as_ref(), &all).unwrap();
    let urdf = sim::setup::resolve_urdf(&sc, path.as_ref());
    let s = erector::control::simulation(sim::build(&sc, &urdf).unwrap());
    if !trace {
        let r = sim::run::run(s, &mut erector::trace::NoTrace, |_| {}).unwrap();
        return (r.summary, None);
    }
    let mut m = erector::trace::MemoryTrace::new(&s.trace_schema());
    let r = sim::run::run(s, &mut m, |_| {}).unwrap();
    (r.summary, Some(m))
}

/// Issue 30: two model draws on which the ring's pieces gave a contact normal along the face
/// at the joint behind the segment's middle (a tangential wall, kept by contact recycling):
/// 2.37 / 2.42 mm off the slot at the shipped setting, 4.90-4.98 mm with recycling off. The
/// face as one plane gives both the same outcome; 1 mm is the bound (the two modes
/// were 2.5 mm apart). The former contact (`pieces`) still picks the mode on the first: the
/// test tells the two apart.
#[test]
fn no_draw_picks_a_mode_of_the_contact_cache() {
    for seed in ["4573685279124768742", "5014477956431868026"] {
        let seed = format!("seed={seed}");
        let t = |sets: &[&str]| {
            let mut all = vec![seed.as_str()];
            all.extend_from_slice(sets);
            run_to(16.0, &all, false).0.inplane_tangential_final_m
        };
        let (shipped, off) = (t(&[]), t(&["sim.contact_recycling=false"]));
        assert!(
            (shipped - off).abs() < 0.001,
            "{seed}: {shipped} m shipped, {off} m recycling off"
        );
        if seed.ends_with("742") {
            let pieces = t(&["ring.face_contact=\"pieces\""]);
            assert!(
                (pieces - off).abs() > 0.002,
                "{seed}: pieces {pieces} m, plane {off} m"
            );
        }
    }
}

/// Issue 30: at dt 0.25 ms with the controller at 1 kHz (and at dt 1 ms, 500 Hz) the hold's
/// force chattered, 47.6 N (39.5 N) RMS off f_d on this draw, because the flange truth took
/// the last engine step's acceleration while the compensation differenced over its period.
/// With the F/T averaged over the period it holds within the criterion's 5% of f_d (25 N).
/// The hold is judged from 4 s after flush (10.8 s): 20 s leaves 5 s of it, some 25 of the
/// former events (every 0.19 s). Only the hold: at 500 Hz the push fails on every draw since
/// the F/T's mean delays it by 0.5 ms (results/convergence/draws/README.md).
#[test]
fn the_hold_does_not_chatter_at_other_steps_and_rates() {
    for sets in [
        ["sim.dt_s=0.00025", "controller.rate_hz=1000"],
        ["sim.dt_s=0.001", "controller.rate_hz=500"],
    ] {
        let mut all = vec!["seed=5225608189600411232"];
        all.extend_from_slice(&sets);
        let s = run_to(20.0, &all, false).0;
        let rms = s.force_y_hold_rms_error_n.expect("came flush");
        assert!(rms < 25.0, "{sets:?}: hold RMS {rms} N");
    }
}

/// Issue 30: after the schedule's stroke is used (12.8 s) a loaded cylinder stays on its
/// relief valve: its force is the relief force, whatever the segment's creep (it had been a
/// spring 35 µm ahead of its tip: 699.2-699.4 N on this draw, 676 N on others when the
/// segment crept forward). 0.01 N: the motor's impulse is clamped at the limit and the
/// read-back is Newton on the tip, so only round-off remains (it reads 700.000).
#[test]
fn the_cylinders_push_at_their_relief_force_through_the_hold() {
    let (_, m) = run_to(20.0, &[], true);
    let m = m.unwrap();
    let h = m.header();
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let (t, c0, c1) = (col("t_s"), col("cyl0_force_n"), col("cyl1_force_n"));
    let row = |k: usize| &m.data()[k * h.len()..(k + 1) * h.len()];
    let mut n = 0;
    for k in 0..m.rows() {
        let r = row(k);
        if r[t] >= 13.0 {
            n += 1;
            for c in [c0, c1] {
                assert!((r[c] - 700.0).abs() < 0.01, "t {} s: {} N", r[t], r[c]);
            }
        }
    }
    assert!(n > 6000, "{n} samples after 13 s");
}
