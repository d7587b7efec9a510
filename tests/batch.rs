//! Monte Carlo: seeds from (batch seed, index) only; --jobs and sharding do not change a byte.
use erector::batch::{run_seed, shard_indices};
use std::path::Path;
use std::process::Command;

mod common;
use common::erector;

#[test]
fn run_seeds_and_shards() {
    let s: Vec<u64> = (0..1000).map(|i| run_seed(7, i)).collect();
    let mut u = s.clone();
    u.sort();
    u.dedup();
    assert_eq!(u.len(), 1000, "seeds collide");
    assert_eq!(run_seed(7, 3), s[3]);
    assert_ne!(run_seed(8, 3), s[3]);
    let mut all: Vec<usize> = (0..3).flat_map(|i| shard_indices(10, (i, 3))).collect();
    all.sort();
    assert_eq!(all, (0..10).collect::<Vec<_>>());
}

#[test]
fn jobs_and_shards_give_byte_identical_results() {
    let tmp = std::env::temp_dir().join(format!("erector-mc-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let d = |n: &str| tmp.join(n).to_string_lossy().into_owned();
    // a short placement (to 6 s: past the tips' contact) keeps the test at a few seconds
    let base = [
        "montecarlo",
        "scenarios/paper.toml",
        "--runs",
        "3",
        "--seed",
        "11",
        "--quiet",
        "--set",
        "sim.t_end_s=6",
    ];
    let run = |extra: &[&str]| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(extra);
        let o = erector(&a);
        // a shortened run fails the face criteria (exit 1), but writes its results
        assert!(
            o.status.code() == Some(0) || o.status.code() == Some(1),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
    };
    let (j1, j2) = (d("j1"), d("j2"));
    run(&["--jobs", "1", "--out", &j1]);
    run(&["--jobs", "2", "--out", &j2]);
    let read = |p: &str, f: &str| std::fs::read(Path::new(p).join(f)).unwrap();
    assert_eq!(read(&j1, "runs.csv"), read(&j2, "runs.csv"));
    assert_eq!(read(&j1, "summary.json"), read(&j2, "summary.json"));
    let shards: Vec<String> = (0..3).map(|i| d(&format!("s{i}"))).collect();
    for (i, s) in shards.iter().enumerate() {
        run(&["--jobs", "1", "--shard", &format!("{i}/3"), "--out", s]);
    }
    let merged = d("merged");
    let mut args = vec!["merge"];
    args.extend(shards.iter().map(|s| s.as_str()));
    args.extend(["--out", &merged]);
    let o = erector(&args);
    // these short runs fail their criteria: merge exits 1 as the unsharded batch does
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(read(&j1, "runs.csv"), read(&merged, "runs.csv"));
    assert_eq!(read(&j1, "summary.json"), read(&merged, "summary.json"));
    let csv = String::from_utf8(read(&j1, "runs.csv")).unwrap();
    assert_eq!(csv.lines().count(), 4);
    // the runs differ (each has its own model draw)
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_ne!(rows[0].split(',').nth(4), rows[1].split(',').nth(4));
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn bad_batch_arguments_exit_2() {
    for args in [
        vec!["montecarlo", "scenarios/paper.toml", "--runs", "0"],
        vec![
            "montecarlo",
            "scenarios/paper.toml",
            "--runs",
            "3",
            "--shard",
            "3/3",
        ],
        vec![
            "montecarlo",
            "scenarios/paper.toml",
            "--runs",
            "3",
            "--shard",
            "x",
        ],
        vec!["merge", "/nonexistent/dir", "--out", "/tmp/erector-never"],
    ] {
        let o = erector(&args);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert_eq!(
            String::from_utf8_lossy(&o.stderr).trim().lines().count(),
            1,
            "{args:?}"
        );
    }
}

/// Ctrl-C on a real batch process: what finished is kept as valid CSV, the summary says
/// incomplete, exit 1; `--resume` runs only the rest, and the result equals an uninterrupted
/// batch byte for byte.
#[test]
fn sigint_keeps_finished_runs_and_resume_completes_the_batch() {
    let tmp = std::env::temp_dir().join(format!("erector-int-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let (cut, full) = (tmp.join("cut"), tmp.join("full"));
    let args = |out: &Path| {
        vec![
            "montecarlo".to_string(),
            "scenarios/paper.toml".into(),
            "--runs".into(),
            "12".into(),
            "--jobs".into(),
            "1".into(),
            "--quiet".into(),
            "--set".into(),
            "sim.t_end_s=6".into(),
            "--traces".into(),
            "--out".into(),
            out.to_string_lossy().into_owned(),
        ]
    };
    let mut child = Command::new(env!("CARGO_BIN_EXE_erector"))
        .args(args(&cut))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .spawn()
        .unwrap();
    // interrupt as soon as the first run has finished (its trace is renamed from
    // trace.csv.partial to trace.csv when it ends); one run of 6 s simulated takes 0.2-0.5 s
    // here, the batch of 12 several s
    let finished = |dir: &Path| {
        std::fs::read_dir(dir)
            .map(|rd| {
                rd.flatten()
                    .filter(|e| e.path().join("trace.csv").exists())
                    .count()
            })
            .unwrap_or(0)
    };
    let t0 = std::time::Instant::now();
    while finished(&cut.join("runs")) == 0 {
        assert!(t0.elapsed().as_secs() < 120, "no run finished within 2 min");
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let st = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(st.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "an interrupted batch exits 130");
    let csv = std::fs::read_to_string(cut.join("runs.csv")).unwrap();
    let done = csv.lines().count() - 1;
    // at least the one seen before the interrupt; never all of them
    assert!(
        (1..12).contains(&done),
        "{done} runs kept: the interrupt came too late to test anything"
    );
    // every kept row is complete and parses
    erector::batch::parse_runs_csv(&csv).unwrap();
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(cut.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["complete"], false);
    assert_eq!(s["runs"], done);
    // resume, then compare with an uninterrupted batch
    let mut resume = args(&cut);
    resume.push("--resume".into());
    let o = erector(&resume.iter().map(|s| s.as_str()).collect::<Vec<_>>());
    assert!(
        o.status.code() == Some(0) || o.status.code() == Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let o = erector(&args(&full).iter().map(|s| s.as_str()).collect::<Vec<_>>());
    assert!(o.status.code() == Some(0) || o.status.code() == Some(1));
    assert_eq!(
        std::fs::read(cut.join("runs.csv")).unwrap(),
        std::fs::read(full.join("runs.csv")).unwrap()
    );
    assert_eq!(
        std::fs::read(cut.join("summary.json")).unwrap(),
        std::fs::read(full.join("summary.json")).unwrap()
    );
    let _ = std::fs::remove_dir_all(&tmp);
}
