//! The Rerun recording of a run, read back with the crate's own decoder (feature `rerun`;
//! `.ci/run` runs this file with `--features rerun`): its entities, its number of time
//! points and force values against the trace, the compare's two entity trees, and the same
//! content from two writes of the same run.
#![cfg(feature = "rerun")]
mod common;

use common::erector;
use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

fn tmp(name: &str) -> PathBuf {
    common::fresh_tmp("replay", name)
}

/// A 9 s paper run (free until 4.8 s, tips, ring contact at 8.0 s), written once per test
/// binary, with its recording from `run --replay`.
fn paper_run() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let d = tmp("paper");
        common::paper_run_9s(&d, &["--replay"]);
        assert!(d.join("replay.rrd").is_file());
        d
    })
}

/// What a recording holds, per entity: the `time` points of each of its chunks' rows, and
/// the scalar and arrow-vector values by time (ns).
#[derive(Default, Debug, PartialEq)]
struct Content {
    times: BTreeMap<String, BTreeSet<i64>>,
    scalars: BTreeMap<String, BTreeMap<i64, f64>>,
    arrows: BTreeMap<String, BTreeMap<i64, Vec<[f32; 3]>>>,
    texts: BTreeMap<String, Vec<String>>,
    stores: BTreeSet<String>,
}

fn decode(path: &Path) -> Content {
    let bytes = std::fs::read(path).unwrap();
    let mut c = Content::default();
    let time = rerun::TimelineName::from_static_str("time");
    let scalars_id = rerun::Scalars::descriptor_scalars().component;
    let vectors_id = rerun::Arrows3D::descriptor_vectors().component;
    let text_id = rerun::TextLog::descriptor_text().component;
    for msg in DecoderApp::decode_lazy(bytes.as_slice()) {
        let msg = msg.expect("a valid rrd message");
        let LogMsg::ArrowMsg(store, arrow) = &msg else {
            continue;
        };
        if store.kind() != rerun::StoreKind::Recording {
            continue;
        }
        c.stores.insert(store.recording_id().to_string());
        let chunk = Chunk::from_arrow_msg(arrow).expect("a chunk");
        let e = chunk.entity_path().to_string();
        let t: Vec<i64> = chunk
            .timelines()
            .get(&time)
            .map(|tc| tc.times_raw().to_vec())
            .unwrap_or_default();
        c.times.entry(e.clone()).or_default().extend(&t);
        for (k, v) in chunk.iter_slices::<f64>(scalars_id).enumerate() {
            if let (Some(t), Some(v)) = (t.get(k), v.first()) {
                c.scalars.entry(e.clone()).or_default().insert(*t, *v);
            }
        }
        for (k, v) in chunk.iter_slices::<[f32; 3]>(vectors_id).enumerate() {
            if let Some(t) = t.get(k) {
                c.arrows
                    .entry(e.clone())
                    .or_default()
                    .insert(*t, v.to_vec());
            }
        }
        for v in chunk.iter_slices::<String>(text_id) {
            c.texts
                .entry(e.clone())
                .or_default()
                .extend(v.iter().map(|s| s.to_string()));
        }
    }
    c
}

/// Trace column `name` and the time column (through the trace reader).
fn trace_column(dir: &Path, name: &str) -> (Vec<f64>, Vec<f64>) {
    let tr = erector::trace::Trace::read(&dir.join("trace.csv")).unwrap();
    (tr.times(), tr.column(name).unwrap())
}

fn ns(t: f64) -> i64 {
    (t * 1e9).round() as i64
}

#[test]
fn recording_holds_the_scene_the_curves_and_the_forces_of_the_trace() {
    let dir = paper_run();
    let c = decode(&dir.join("replay.rrd"));
    let (t, fy) = trace_column(dir, "sensor_C_fy_n");
    let n = t.len();
    assert_eq!(n, 9001, "a 9 s run at 1 kHz");
    // entities: the scene, the forces, the curves, the mode log
    let mut want: Vec<String> = [
        "world/segment",
        "world/segment_estimate",
        "world/erector/arm1",
        "world/erector/head_yaw",
        "world/cylinders/tips",
        "world/cylinders/rods",
        "world/cylinders/barrels",
        "world/C",
        "world/forces/ring",
        "world/forces/tip0",
        "world/forces/sensor_force",
        "world/forces/sensor_torque",
        "plots/sensor_force/sensor_C_fy_n",
        "plots/sensor_torque/sensor_C_tx_nm",
        "plots/selection/S_y",
        "plots/face_angle/face_angle_rad",
        "plots/face_gap/face_gap_m",
        "plots/joint_torque/tau3_n",
        "mode",
    ]
    .iter()
    .map(|s| format!("/engine/{s}"))
    .collect();
    want.extend((0..8).map(|k| format!("/engine/world/ring/piece{k}")));
    for e in &want {
        assert!(c.times.contains_key(e), "no entity {e}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        c.stores.iter().cloned().collect::<Vec<_>>(),
        vec![format!(
            "erector-paper-{}-engine",
            summary["scenario_hash"].as_str().unwrap()
        )],
        "one recording, its id from the run's scenario"
    );
    // every controller sample is a time point, on the poses and on the curves
    for e in [
        "/engine/world/segment",
        "/engine/plots/sensor_force/sensor_C_fy_n",
    ] {
        assert_eq!(c.times[e].len(), n, "{e}");
        assert_eq!(c.times[e].first(), Some(&0));
        assert_eq!(c.times[e].last(), Some(&ns(t[n - 1])));
    }
    // the sensed force along C.y is the trace's, exactly, at every sample
    let s = &c.scalars["/engine/plots/sensor_force/sensor_C_fy_n"];
    for (k, &tk) in t.iter().enumerate() {
        assert_eq!(s[&ns(tk)], fy[k], "t = {tk}");
    }
    // the ring's force arrow at 8.5 s: the trace's force at 1 m per 1000 N
    let k = t.iter().position(|&x| x >= 8.5).unwrap();
    let ring: Vec<f64> = ["ring_fx_n", "ring_fy_n", "ring_fz_n"]
        .iter()
        .map(|c| trace_column(dir, c).1[k])
        .collect();
    assert!(ring[1].abs() > 100.0, "ring contact at 8.5 s: {ring:?}");
    let a = &c.arrows["/engine/world/forces/ring"][&ns(t[k])];
    assert_eq!(a.len(), 1);
    for j in 0..3 {
        assert!(
            (a[0][j] as f64 - ring[j] / 1000.0).abs() < 1e-6,
            "{a:?} vs {ring:?}"
        );
    }
    // the mode log: an entry at every change of the trace's mode (the tips bounce on impact:
    // free and tips alternate a few times before they hold), ending in ring
    let tr = erector::trace::Trace::read(&dir.join("trace.csv")).unwrap();
    let mut changes: Vec<String> = Vec::new();
    for m in tr.modes.iter().map(|m| m.as_str()) {
        if changes.last().map(|x| x.as_str()) != Some(m) {
            changes.push(m.to_string());
        }
    }
    let want: Vec<String> = changes.iter().map(|m| format!("engine: {m}")).collect();
    assert_eq!(c.texts["/engine/mode"], want);
    assert_eq!(want.first().unwrap(), "engine: free");
    assert_eq!(want.last().unwrap(), "engine: ring");
}

#[test]
fn same_run_same_content() {
    let dir = paper_run();
    let again = dir.join("again.rrd");
    let o = erector(&[
        "replay",
        dir.to_str().unwrap(),
        "-o",
        again.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!dir.join("again.rrd.partial").exists());
    // the bytes differ (time-based chunk ids), the content does not
    assert_eq!(decode(&dir.join("replay.rrd")), decode(&again));
}

#[test]
fn compare_records_both_contact_modes_side_by_side() {
    let d = tmp("compare");
    let o = erector(&[
        "compare",
        "scenarios/paper.toml",
        "--set",
        "sim.t_end_s=5.5",
        "--out",
        d.to_str().unwrap(),
        "--quiet",
        "--replay",
    ]);
    // 5.5 s ends before the ring: both modes fail their criteria (exit 1), all written
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let c = decode(&d.join("replay.rrd"));
    for root in ["engine", "analytic"] {
        let e = format!("/{root}/world/segment");
        assert_eq!(c.times[&e].len(), 5501, "{e}");
        assert!(c.times.contains_key(&format!("/{root}/world/forces/tip0")));
        assert!(c
            .times
            .contains_key(&format!("/{root}/plots/sensor_force/sensor_C_fy_n")));
    }
    let _ = std::fs::remove_dir_all(&d);
}
