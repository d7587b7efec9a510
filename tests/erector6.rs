//! Other erectors (issue 17): models/erector6.urdf, a ring-type layout with six joints, none
//! locked (its model against closed forms, its placement), the first erector with all seven
//! joints free (the null space holds the posture), and the scenario keys that say which
//! joints are locked.
use erector::dynamics::{crba::crba, gravity, jacobian::frame_jacobian, DynData};
use erector::model::RobotModel;

mod common;
use common::{erector, fresh_tmp, read, refused, s, stderr};

/// The masses below each joint, from tools/gen_erector6_urdf.py: telescope 500, slide 250,
/// head 150 + 120 + 100, sensor 25, segment 1200 (kg).
const BELOW_LIFT_KG: f64 = 500.0 + 250.0 + 370.0 + 25.0 + 1200.0;
const BELOW_SLIDE_KG: f64 = 250.0 + 370.0 + 25.0 + 1200.0;

/// At q = 0 (the crown): the lift carries the weight of everything below it and the slide
/// none; the prismatic joints' mass-matrix entries are those masses; the ring carriage's
/// Jacobian column at the segment frame is a rotation about the tunnel axis (W.y) with the
/// segment's centre `r` from it, `v = ŷ × p`. To 1e-9 relative (the URDF's 10-digit
/// numbers; the model's arithmetic is exact to 1e-14).
#[test]
fn its_model_agrees_with_closed_forms_at_the_crown() {
    let m = RobotModel::from_file("models/erector6.urdf").unwrap();
    assert_eq!(m.nq(), 6);
    let q = vec![0.0; 6];
    let mut d = DynData::new(&m);
    let mut g = vec![0.0; 6];
    gravity(&m, &mut d, &q, &mut g);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
    assert!(close(g[1], BELOW_LIFT_KG * 9.81), "lift: {}", g[1]);
    assert!(g[2].abs() < 1e-9, "slide: {}", g[2]);
    let dm = crba(&m, &mut d, &q).clone();
    assert!(close(dm[(1, 1)], BELOW_LIFT_KG), "{}", dm[(1, 1)]);
    assert!(close(dm[(2, 2)], BELOW_SLIDE_KG), "{}", dm[(2, 2)]);
    let seg = m.frame_id("segment").unwrap();
    let j = frame_jacobian(&m, &mut d, &q, seg).clone();
    let p = erector::dynamics::kinematics::frame_pose(&m, &d, seg).pos;
    let v = nalgebra::Vector3::y().cross(&p);
    let col: Vec<f64> = (0..6).map(|r| j[(r, 0)]).collect();
    let want = [v.x, v.y, v.z, 0.0, 1.0, 0.0];
    for (a, b) in col.iter().zip(want) {
        assert!((a - b).abs() < 1e-12, "{col:?} against {want:?}");
    }
    // the six columns span the task space (no joint to lock): at the crown each task axis
    // has a joint of unit gain or more (the carriage's lever is 2.37 m), so the smallest
    // singular value is of order 1; 0.1 leaves room for the head's coupling
    let sv = j.clone().svd(false, false).singular_values;
    assert!(sv.min() > 0.1, "{sv}");
}

/// The paper's placement with the second erector passes every criterion; `check` names its
/// locked joints (none) and the first erector's (q0_spine, by default).
#[test]
fn the_second_erector_places_the_segment() {
    let d = fresh_tmp("erector6", "paper");
    let o = erector(&[
        "run",
        "scenarios/paper_erector6.toml",
        "--quiet",
        "--out",
        s(&d),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let sum: serde_json::Value = serde_json::from_slice(&read(&d.join("summary.json"))).unwrap();
    assert_eq!(sum["pass"], true);
    let _ = std::fs::remove_dir_all(&d);
    let o = erector(&["check", "scenarios/paper_erector6.toml"]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("locked joints []"));
    let o = erector(&["check", "scenarios/paper.toml"]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("locked joints [q0_spine]"));
}

/// Naming the default lock changes nothing: the same trace, byte for byte.
#[test]
fn the_default_lock_is_the_first_joint() {
    let (a, b) = (
        fresh_tmp("erector6", "lock_a"),
        fresh_tmp("erector6", "lock_b"),
    );
    common::paper_run_9s(&a, &[]);
    common::paper_run_9s(&b, &["--set", "robot.locked_joints=[\"q0_spine\"]"]);
    assert!(read(&a.join("trace.csv")) == read(&b.join("trace.csv")));
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

/// Locked joints that are not the robot's, that leave other than six free, or start values
/// of the wrong count: one line naming the scenario, the key and what is wrong, exit 2.
#[test]
fn bad_joint_keys_are_refused_by_name() {
    let e6 = "scenarios/paper_erector6.toml";
    let o = erector(&["check", e6, "--set", "robot.locked_joints=[\"q0_spine\"]"]);
    refused(&o, &[e6, "robot.locked_joints", "'q0_spine'", "r0_ring"]);
    let o = erector(&["check", e6, "--set", "robot.locked_joints=[\"r0_ring\"]"]);
    refused(&o, &[e6, "robot.locked_joints", "5 free", "at least 6"]);
    let o = erector(&[
        "check",
        e6,
        "--set",
        "robot.q_start=[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
    ]);
    refused(
        &o,
        &[e6, "robot.q_start has 6 values for the 5 joints", "r5_yaw"],
    );
    let o = erector(&[
        "check",
        e6,
        "--set",
        "robot.locked_joints=[\"r0_ring\", \"r1_lift\"]",
    ]);
    refused(&o, &[e6, "robot.locked_joints", "4 free", "at least 6"]);
    let p = "scenarios/paper.toml";
    let o = erector(&[
        "check",
        p,
        "--set",
        "robot.locked_joints=[\"q0_spine\", \"q0_spine\"]",
    ]);
    refused(&o, &[p, "robot.locked_joints", "'q0_spine' is given twice"]);
    // the slide locked: nothing else moves the segment along the tunnel axis
    let o = erector(&["check", p, "--set", "robot.locked_joints=[\"q3_slide\"]"]);
    refused(
        &o,
        &[p, "robot.locked_joints", "[q3_slide]", "every task axis"],
    );
    let o = erector(&["check", p, "--set", "robot.q_start=[nan, 0, 0, 0, 0, 0]"]);
    refused(&o, &[p, "robot.q_start", "q1_shoulder", "not a number"]);
    let o = erector(&["check", p, "--set", "robot.locked_joints=[1]"]);
    refused(
        &o,
        &[p, "--set robot.locked_joints=[1]", "expected a string"],
    );
    // a locked joint holds its start value, which must be within its limits too
    let o = erector(&[
        "check",
        p,
        "--set",
        "robot.locked_joints=[\"q6_yaw\"]",
        "--set",
        "robot.q_start=[0, 0, 0, 0, 0, 3.0]",
    ]);
    refused(&o, &[p, "robot.q_start", "q6_yaw", "outside its limits"]);
}

/// The first erector with every joint free (seven for six task axes, the null space held at
/// the start posture, `control::redundant`): the placement passes, and the spine q0 does move
/// (more than 0.1 mrad: measured up to 5.3 mrad) so it was not held some other way; the
/// momentum observer, built for six free joints, is refused as the force source there.
#[test]
fn seven_free_joints_place_the_segment_through_the_null_space() {
    let d = fresh_tmp("erector6", "seven");
    let o = erector(&[
        "run",
        "scenarios/paper.toml",
        "--quiet",
        "--out",
        s(&d),
        "--set",
        "robot.locked_joints=[]",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let t = erector::trace::Trace::read(&d.join("trace.csv")).unwrap();
    let q0 = t.column("q0_rad").unwrap();
    let moved = q0.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(moved > 1e-4, "q0 stayed within {moved} rad");
    // the summary reads back as one (plot parses it typed: a NaN written as null did not)
    let o = erector(&["plot", s(&d)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let sum: serde_json::Value = serde_json::from_slice(&read(&d.join("summary.json"))).unwrap();
    assert!(
        sum["sensing"]["estimate_C"].as_object().unwrap().is_empty(),
        "no estimate with seven free joints: {}",
        sum["sensing"]["estimate_C"]
    );
    let _ = std::fs::remove_dir_all(&d);
    let o = erector(&[
        "check",
        "scenarios/paper.toml",
        "--set",
        "robot.locked_joints=[]",
        "--set",
        "controller.force_source=observer",
    ]);
    refused(
        &o,
        &["scenarios/paper.toml", "controller.force_source", "7"],
    );
}

/// Every command that takes a scenario or a run works on the second erector: compare (both
/// contact modes), a 2-run Monte Carlo, a 2-point sweep, plot and the replay's stills, each
/// to 9 s (ring contact at 8.0 s); exit 0 or 1 (9 s is too short to pass the face criteria),
/// never 2, and the files each promises.
#[test]
fn every_command_works_on_the_second_erector() {
    let sc = "scenarios/paper_erector6.toml";
    let short = "sim.t_end_s=9.0";
    let d = fresh_tmp("erector6", "commands");
    let ok = |o: &std::process::Output| {
        assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(o));
    };
    let cmp = d.join("compare");
    ok(&erector(&[
        "compare",
        sc,
        "--quiet",
        "--set",
        short,
        "--out",
        s(&cmp),
    ]));
    assert!(cmp.join("engine/trace.csv").is_file() && cmp.join("analytic/trace.csv").is_file());
    let mc = d.join("mc");
    ok(&erector(&[
        "montecarlo",
        sc,
        "--runs",
        "2",
        "--jobs",
        "2",
        "--quiet",
        "--set",
        short,
        "--out",
        s(&mc),
    ]));
    assert_eq!(
        String::from_utf8(read(&mc.join("runs.csv")))
            .unwrap()
            .lines()
            .count(),
        3
    );
    let sweep = d.join("sweep.toml");
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(
        &sweep,
        format!(
            "name = \"e6\"\nbase = \"{}/{sc}\"\nset = [\"{short}\"]\n[[param]]\nkey = \"ring.rot_x_rad\"\nvalues = [0.0, 0.05]\n",
            env!("CARGO_MANIFEST_DIR")
        ),
    )
    .unwrap();
    let sw = d.join("sw");
    ok(&erector(&["sweep", s(&sweep), "--quiet", "--out", s(&sw)]));
    assert_eq!(
        String::from_utf8(read(&sw.join("runs.csv")))
            .unwrap()
            .lines()
            .count(),
        3
    );
    let run = cmp.join("engine");
    ok(&erector(&["plot", s(&run)]));
    assert!(run.join("fig09_position.png").is_file());
    let stills = d.join("stills");
    ok(&erector(&["replay", s(&run), "--stills", s(&stills)]));
    assert!(stills.join("replay_ring.png").is_file());
    let _ = std::fs::remove_dir_all(&d);
}
