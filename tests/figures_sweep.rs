//! The sweep's pass/fail map shows every parameter (a panel per pair) and tells pass from
//! fail by marker shape as well as colour (Okabe-Ito): on copies of the committed sweeps.
mod common;
use common::{erector, fresh_tmp, s};
use std::path::{Path, PathBuf};

/// A copy of `results/NAME` (batch.json, summary.json, runs.csv) with its map drawn.
fn drawn(name: &str) -> PathBuf {
    let src = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("results")
        .join(name);
    let d = fresh_tmp("figures_sweep", name);
    std::fs::create_dir_all(&d).unwrap();
    for f in ["batch.json", "summary.json", "runs.csv"] {
        std::fs::copy(src.join(f), d.join(f)).unwrap();
    }
    let o = erector(&["plot", s(&d)]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    d
}

/// The sweep's parameters and pass flags from its copy.
fn sweep(d: &Path) -> (Vec<String>, Vec<bool>) {
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("batch.json")).unwrap()).unwrap();
    let keys: Vec<String> = (meta["params"].as_array().unwrap().iter())
        .map(|v| v.as_str().unwrap().to_string())
        .collect();
    let text = std::fs::read_to_string(d.join("runs.csv")).unwrap();
    let mut lines = text.lines();
    let ip = (lines.next().unwrap().split(','))
        .position(|h| h == "pass")
        .unwrap();
    let pass = lines
        .map(|l| l.split(',').nth(ip) == Some("true"))
        .collect();
    (keys, pass)
}

/// The text contents of an SVG.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text ")
        .skip(1)
        .map(|t| {
            let body = t.split_once('>').unwrap().1;
            body.split("</text>").next().unwrap().trim().to_string()
        })
        .collect()
}

/// Every parameter names an axis, and each pair's panel marks every run: a blue circle
/// for a pass, a vermillion cross (two lines) for a fail, plus one of each in the key.
fn check_map(name: &str) {
    let d = drawn(name);
    let (keys, pass) = sweep(&d);
    let svg = std::fs::read_to_string(d.join("fig_passfail.svg")).unwrap();
    let t = texts(&svg);
    for k in &keys {
        assert!(t.iter().any(|x| x == k), "{name}: no axis names {k}");
    }
    let panels = (keys.len() * (keys.len() - 1) / 2).max(1);
    let n_pass = pass.iter().filter(|p| **p).count();
    let n_fail = pass.len() - n_pass;
    let circles = svg.matches("<circle").count();
    let pass_marks = svg.matches("fill=\"#0072B2\" stroke=\"none\"").count();
    let cross_lines = svg
        .matches("<line opacity=\"1\" stroke=\"#D55E00\"")
        .count();
    assert_eq!(circles, pass_marks, "{name}: circles of another colour");
    assert_eq!(pass_marks, panels * n_pass + 1, "{name}: pass markers");
    assert_eq!(
        cross_lines,
        2 * (panels * n_fail + 1),
        "{name}: fail crosses"
    );
    assert!(!svg.contains("green pass"), "{name}: a colour-only key");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn four_parameter_sweep_shows_every_parameter() {
    check_map("sweep_segment_tolerances");
}

#[test]
fn six_parameter_sweep_shows_every_parameter_and_its_fail() {
    check_map("sweep_variants");
}

#[test]
fn two_parameter_sweep_is_one_panel() {
    check_map("sweep_misalignment_slot");
}
