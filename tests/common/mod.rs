//! Helpers shared by the integration tests.
#![allow(dead_code)]
use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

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

/// Starts the `erector` binary from the crate root, its stderr piped.
pub fn spawn(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_erector"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Polls `f` every 5 ms until it holds; fails after 2 min naming `what`.
pub fn wait_for(what: &str, f: impl Fn() -> bool) {
    let t0 = Instant::now();
    while !f() {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "waited 2 min for {what}"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// The process's stderr as text.
pub fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit 2 and one line that contains every `needle`.
pub fn refused(o: &std::process::Output, needles: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    for n in needles {
        assert!(e.contains(n), "'{n}' not in: {e}");
    }
}

/// A path as the &str a command line takes.
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A file's bytes; fails naming the file.
pub fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Sets one cell of a trace file: data row `row` (1-based after the header), column `name`.
#[allow(dead_code)]
pub fn set_trace_cell(p: &Path, row: usize, name: &str, value: &str) {
    let text = std::fs::read_to_string(p).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let col = lines[0].split(',').position(|h| h == name).unwrap();
    let mut f: Vec<String> = lines[row].split(',').map(String::from).collect();
    f[col] = value.into();
    lines[row] = f.join(",");
    std::fs::write(p, lines.join("\n") + "\n").unwrap();
}

/// The third-party-style package of tests/urdf/pkg and its erector.
pub const PKG: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/urdf/pkg");
pub const MY_ERECTOR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/urdf/pkg/my_erector/urdf/my_erector.urdf"
);

/// Load options that find [`PKG`]'s packages.
pub fn with_pkg() -> erector::model::LoadOptions {
    erector::model::LoadOptions {
        package_dirs: vec![PKG.into()],
        ..Default::default()
    }
}

/// A JSON file, parsed.
pub fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// `scenarios/paper.toml` with `sets`, built.
pub fn paper(sets: &[&str]) -> erector::sim::Built {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml");
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let sc = erector::scenario::load_scenario(path.as_ref(), &sets).unwrap();
    let urdf = erector::sim::setup::resolve_urdf(&sc, path.as_ref());
    erector::sim::build(&sc, &urdf).unwrap()
}

/// A short paper run into `dir` (0.05 s: exit 1, too short for the criteria).
pub fn short_run(dir: &Path) {
    let o = erector(&[
        "run",
        "scenarios/paper.toml",
        "--set",
        "sim.t_end_s=0.05",
        "--quiet",
        "--out",
        s(dir),
    ]);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
}
