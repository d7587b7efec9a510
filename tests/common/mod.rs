//! Helpers shared by the integration tests.
#![allow(dead_code)]
use std::process::{Command, Output};

/// Runs the `erector` binary from the crate root.
pub fn erector(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_erector"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

/// A fresh (emptied) temporary directory for one test binary and `tag`.
pub fn fresh_tmp(binary: &str, tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("erector-{binary}-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The paper scenario run to 9 s (free until 4.8 s, tips, ring contact at 8.0 s) into `dir`,
/// with `extra` arguments; exit 1 is accepted, since 9 s is too short to pass the face
/// criteria.
pub fn paper_run_9s(dir: &std::path::Path, extra: &[&str]) {
    let d = dir.to_str().unwrap();
    let mut args = vec![
        "run",
        "scenarios/paper.toml",
        "--set",
        "sim.t_end_s=9.0",
        "--out",
        d,
        "--quiet",
    ];
    args.extend_from_slice(extra);
    let o = erector(&args);
    assert!(
        matches!(o.status.code(), Some(0) | Some(1)),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
