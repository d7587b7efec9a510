//! Issue 21, a newcomer's first hour, continued (`newcomer_runs.rs`): `check` that builds the
//! scene (7), a hold verdict that does not move with the run's end, a sweep in another TOML
//! spelling.
mod common;
use common::{erector, fresh_tmp, json, s, stderr};
use std::path::Path;

/// (7) `check` builds the scene: a start with the segment in the ring, the tips in the
/// segment, the ring turned over, or a joint outside its limits is refused naming the keys;
/// the paper's start (the ring face 0.25 m ahead) and a face touching at the start pass.
#[test]
fn check_refuses_a_scene_that_cannot_start() {
    for (set, names) in [
        ("ring.face_y_m=-0.2", "ring.face_y_m = -0.2"),
        ("cylinders.start_gap_m=-0.1", "cylinders.start_gap_m = -0.1"),
        ("ring.rot_x_rad=3.0", "ring.rot_x_rad = 3"),
        ("robot.q_start=[0,0,0,0,0,5]", "robot.q_start"),
    ] {
        let o = erector(&["check", "scenarios/paper.toml", "--set", set]);
        assert_eq!(o.status.code(), Some(2), "{set}: {}", stderr(&o));
        assert!(stderr(&o).contains(names), "{set}: {}", stderr(&o));
        assert_eq!(stderr(&o).lines().count(), 1, "{set}");
    }
    for set in ["ring.face_y_m=0.25", "ring.face_y_m=0.0"] {
        let o = erector(&["check", "scenarios/paper.toml", "--set", set]);
        assert!(o.status.success(), "{set}: {}", stderr(&o));
    }
}

/// (1) The hold's verdict does not move with the run's length: the ring met flush (rot_x =
/// 0, flush at contact, its force transient about 4 s long) is not judged at 12 s, passes at
/// 14 and 20 s (review: with the hold as the second half after flush it failed at 12 s, 88
/// N, and passed at 14).
#[test]
fn the_hold_verdict_does_not_move_with_t_end() {
    let mut seen = Vec::new();
    for t_end in ["12", "14", "20"] {
        let d = fresh_tmp("newcomer_runs", &format!("hold{t_end}"));
        let o = erector(&[
            "run",
            "scenarios/paper.toml",
            "--set",
            "ring.rot_x_rad=0",
            "--set",
            &format!("sim.t_end_s={t_end}"),
            "--quiet",
            "--out",
            s(&d),
        ]);
        let sum = json(&d.join("summary.json"));
        let c = sum["criteria"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["name"] == "force_y_hold_rms_error_n")
            .unwrap()
            .clone();
        seen.push((t_end, c["pass"].as_bool().unwrap(), c["value"].as_f64()));
        if t_end == "12" {
            assert!(c["note"].as_str().unwrap().contains("not judged"), "{c}");
        }
        let _ = (o, std::fs::remove_dir_all(&d));
    }
    assert!(seen.iter().all(|(_, p, _)| *p), "{seen:?}");
    assert!(
        seen[1].2.unwrap() < 25.0 && seen[2].2.unwrap() < 25.0,
        "{seen:?}"
    );
}

/// (8) A sweep in any TOML spelling of its parameters (an inline array, `[[ param ]]`) is a
/// sweep to `check` and to `sweep` alike (review: `check` and `sweep` contradicted each other
/// on the text test `[[param]]`).
#[test]
fn a_sweep_in_another_toml_spelling_is_a_sweep() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let base = root.join("scenarios/paper.toml");
    let d = fresh_tmp("newcomer_runs", "spelling");
    std::fs::create_dir_all(&d).unwrap();
    for (k, body) in [
        "param = [{ key = \"ring.rot_x_rad\", values = [0.0, 0.05] }]\n",
        "[[ param ]]\nkey = \"ring.rot_x_rad\"\nvalues = [0.0, 0.05]\n",
    ]
    .iter()
    .enumerate()
    {
        let f = d.join(format!("sw{k}.toml"));
        std::fs::write(&f, format!("name = \"sp\"\nbase = {:?}\n{body}", s(&base))).unwrap();
        let o = erector(&["check", s(&f)]);
        assert!(o.status.success(), "{body}: {}", stderr(&o));
        assert!(String::from_utf8_lossy(&o.stdout).contains("2 points"));
    }
    let _ = std::fs::remove_dir_all(&d);
}
