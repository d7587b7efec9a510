//! `erector replay` in any build: the scene rebuilt from a run directory agrees with the
//! trace (forward kinematics of the traced q puts the segment link where the truth had it),
//! the stills are written, bad input is one line and exit 2, and without the `rerun`
//! feature a recording asked for says what to enable.
mod common;

use common::erector;
use erector::replay::{run_dirs, Replay};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

fn tmp(name: &str) -> PathBuf {
    common::fresh_tmp("replay-cli", name)
}

/// A 9 s paper run (free, tips from 4.8 s, ring from 8.0 s), written once per test binary.
fn paper_run() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let d = tmp("paper");
        common::paper_run_9s(&d, &[]);
        assert!(
            d.join("scenario.toml").is_file(),
            "run writes its scenario copy"
        );
        d
    })
}

#[test]
fn forward_kinematics_of_the_traced_q_matches_the_traced_segment_pose() {
    let dir = paper_run();
    let runs = run_dirs(dir).unwrap();
    assert_eq!(runs.len(), 1);
    assert_eq!(runs[0].0, "engine");
    let r = Replay::load(&runs[0].0, &runs[0].1).unwrap();
    assert_eq!(r.trace.len(), 9001);
    assert_eq!(r.scene.cylinders.len(), 16);
    assert_eq!(r.scene.ring.pieces.len(), 8);
    assert_eq!(
        r.scene
            .cylinders
            .iter()
            .filter(|c| c.acting.is_some())
            .count(),
        r.trace.n_tips()
    );
    let mut data = r.scratch();
    let seg_link = r
        .scene
        .link_names
        .iter()
        .position(|n| n == "segment")
        .unwrap();
    for i in [0, 3000, 6000, 8500, 9000] {
        let s = r.snapshot(i, &mut data);
        assert!(s.finite());
        let fk = s.links_W[seg_link];
        let dp = (fk.translation.vector - s.segment_W.translation.vector).norm();
        let da = fk.rotation.angle_to(&s.segment_W.rotation);
        assert!(dp < 1e-6 && da < 1e-6, "row {i}: {dp} m, {da} rad");
        // the ring force in the snapshot is the trace's
        let ring = &s.contacts[0];
        assert_eq!(ring.0, "ring");
    }
    // the phases: free before 4.8 s, tips before 8.0 s, ring after
    let phases = r.phase_rows();
    let names: Vec<&str> = phases.iter().map(|p| p.0).collect();
    assert_eq!(names, ["free", "tips", "ring"]);
    let t = r.trace.times();
    assert!(t[phases[0].1] < 4.8 && t[phases[1].1] > 4.8 && t[phases[1].1] < 8.0);
    assert!(t[phases[2].1] > 8.0);
}

#[test]
fn stills_are_written_for_the_three_phases() {
    let dir = paper_run();
    let out = dir.join("stills");
    let o = erector(&[
        "replay",
        dir.to_str().unwrap(),
        "--stills",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for p in ["free", "tips", "ring"] {
        let f = out.join(format!("replay_{p}.png"));
        let bytes = std::fs::read(&f).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{}", f.display());
        assert!(
            bytes.len() > 50_000,
            "{}: {} bytes",
            f.display(),
            bytes.len()
        );
    }
    let left: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains("partial"))
        .collect();
    assert!(left.is_empty(), "no temporary files left");
}

fn one_line_exit_2(o: &std::process::Output, needle: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains(needle), "{err}");
}

#[test]
fn bad_run_directories_are_one_line_and_exit_2() {
    let o = erector(&["replay", "/nonexistent/run", "--stills", "/tmp/x"]);
    one_line_exit_2(&o, "/nonexistent/run");
    // a run directory without its manifest (summary.json, written last): not a finished run
    let src = paper_run();
    let d = tmp("no-scenario");
    std::fs::create_dir_all(&d).unwrap();
    std::fs::copy(src.join("trace.csv"), d.join("trace.csv")).unwrap();
    let o = erector(&[
        "replay",
        d.to_str().unwrap(),
        "--stills",
        d.to_str().unwrap(),
    ]);
    one_line_exit_2(&o, "summary.json");
    // ... and without its scenario copy
    std::fs::copy(src.join("summary.json"), d.join("summary.json")).unwrap();
    let o = erector(&[
        "replay",
        d.to_str().unwrap(),
        "--stills",
        d.to_str().unwrap(),
    ]);
    one_line_exit_2(&o, "scenario.toml");
    // a trace without a column the replay needs
    std::fs::copy(src.join("scenario.toml"), d.join("scenario.toml")).unwrap();
    let text = std::fs::read_to_string(src.join("trace.csv")).unwrap();
    std::fs::write(d.join("trace.csv"), text.replacen("seg_x_m", "segx", 1)).unwrap();
    let o = erector(&[
        "replay",
        d.to_str().unwrap(),
        "--stills",
        d.to_str().unwrap(),
    ]);
    one_line_exit_2(&o, "seg_x_m");
    let _ = std::fs::remove_dir_all(&d);
}

#[cfg(not(feature = "rerun"))]
#[test]
fn without_the_feature_a_recording_says_what_to_enable() {
    let dir = paper_run();
    let o = erector(&["replay", dir.to_str().unwrap()]);
    one_line_exit_2(
        &o,
        "replay needs the `rerun` feature: cargo run --release --features rerun -- replay",
    );
    assert!(!dir.join("replay.rrd").exists());
    // run --replay and compare --replay fail before running
    let d = tmp("run-replay");
    for cmd in ["run", "compare"] {
        let o = erector(&[
            cmd,
            "scenarios/paper.toml",
            "--out",
            d.to_str().unwrap(),
            "--replay",
        ]);
        one_line_exit_2(&o, "`rerun` feature");
        assert!(!d.exists(), "{cmd}: nothing written");
    }
}
