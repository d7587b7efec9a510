//! Issue 31's classes 3, 4, 7 and 8 through the CLI (results/reliability.md §7): a closed
//! stdout, OS resource errors, journal and merge rows, non-finite numbers in readers,
//! unbounded counts.
mod common;
use common::*;
use std::process::{Command, Stdio};

/// The binary with `args`, its stdout a pipe whose reader was closed before it started.
fn closed_stdout(args: &[&str]) -> (Option<i32>, String) {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader); // `| head -c 0`: the reader is gone
    let o = Command::new(env!("CARGO_BIN_EXE_erector"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    (o.status.code(), stderr(&o))
}

#[test]
fn a_closed_stdout_is_a_quiet_stop_not_a_panic() {
    let d = fresh_tmp("issue31", "pipe");
    let out = d.join("run");
    let (code, err) = closed_stdout(&[
        "run",
        "scenarios/paper.toml",
        "--set",
        "sim.t_end_s=0.05",
        "--json",
        "--quiet",
        "--out",
        s(&out),
    ]);
    assert_eq!(code, Some(141), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(err, "", "a quiet stop prints nothing");
    // the result was written before the output: it is whole
    assert!(out.join("summary.json").is_file());
    let (code, err) = closed_stdout(&["check", "scenarios/paper.toml"]);
    assert_eq!((code, err.as_str()), (Some(141), ""));
    let (code, err) = closed_stdout(&["model", "check", "models/erector.urdf"]);
    assert_eq!((code, err.as_str()), (Some(141), ""));
}

/// `ulimit -n 5`: the second worker cannot open the URDF. Too many open files is the
/// environment's failure (74, the path and the action), not bad input (2).
#[test]
fn too_many_open_files_is_an_io_failure_naming_the_file() {
    let d = fresh_tmp("issue31", "emfile");
    let b = env!("CARGO_BIN_EXE_erector");
    let o = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -n 5; exec {b} montecarlo scenarios/paper.toml --runs 2 --jobs 2 \
             --set sim.t_end_s=0.05 --quiet --out {}",
            d.display()
        ))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let e = stderr(&o);
    if e.contains("Too many open files") {
        assert_eq!(o.status.code(), Some(74), "{e}");
        assert!(e.contains("erector.urdf: reading the file"), "{e}");
    } else {
        // a machine where 5 descriptors suffice: nothing to classify
        assert!(matches!(o.status.code(), Some(0) | Some(1)), "{e}");
    }
}

/// The classification itself, whatever the machine's limits: the input's failures are 2,
/// the environment's 74.
#[test]
fn read_failures_are_classified_by_their_io_error_kind() {
    use erector::error::{environment_failure, exit, read_failed};
    use std::io::Error as E;
    for os in [24, 23, 28, 5, 12] {
        // EMFILE, ENFILE, ENOSPC, EIO, ENOMEM
        assert_eq!(environment_failure(&E::from_raw_os_error(os)), Some(os));
    }
    for os in [2, 13, 21, 20] {
        // ENOENT, EACCES, EISDIR, ENOTDIR
        assert_eq!(environment_failure(&E::from_raw_os_error(os)), None);
    }
    let utf8 = E::new(
        std::io::ErrorKind::InvalidData,
        "stream did not contain valid UTF-8",
    );
    assert_eq!(environment_failure(&utf8), None);
    let e = read_failed("m.urdf", 24);
    assert_eq!(e.exit_code(), exit::IO);
    assert_eq!(
        e.to_string(),
        "m.urdf: reading the file: Too many open files (os error 24)"
    );
    let m = erector::model::ModelError::new(erector::model::UrdfIssue::ReadFailed(24))
        .in_file("m.urdf");
    assert_eq!(erector::error::Error::from(m).exit_code(), exit::IO);
}

/// Class 3: counts with a stated finite range, refused before any work (and any thread).
#[test]
fn counts_out_of_their_stated_range_are_refused_before_any_work() {
    let d = fresh_tmp("issue31", "counts");
    let out = d.join("mc");
    let t0 = std::time::Instant::now();
    let mc = |extra: &[&str]| {
        let mut a = vec!["montecarlo", "scenarios/paper.toml", "--out", s(&out)];
        a.extend_from_slice(extra);
        erector(&a)
    };
    refused(
        &mc(&["--runs", "2", "--jobs", "100000"]),
        &["--jobs 100000: must be at most 1024 worker threads"],
    );
    refused(
        &mc(&["--runs", "18446744073709551615"]),
        &["--runs 18446744073709551615: must be in 1..=100000"],
    );
    let sw = erector(&[
        "sweep",
        "scenarios/sweep_variants.toml",
        "--jobs",
        "100000",
        "--out",
        s(&out),
    ]);
    refused(&sw, &["--jobs 100000: must be at most 1024"]);
    let ring = |extra: &[&str]| {
        let mut a = vec!["ring", "scenarios/ring.toml", "--out", s(&out)];
        a.extend_from_slice(extra);
        erector(&a)
    };
    refused(
        &ring(&["--runs", "2", "--jobs", "100000"]),
        &["--jobs 100000"],
    );
    refused(
        &ring(&["--runs", "18446744073709551615"]),
        &["must be in 1..=100000"],
    );
    assert!(!out.exists(), "nothing is created for a refused count");
    assert!(t0.elapsed().as_secs() < 20, "{:?}", t0.elapsed());
}

/// The binary with `args`, killed (and the test failed) if it takes over `secs`.
fn within(secs: u64, args: &[&str]) -> std::process::Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_erector"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    while c.try_wait().unwrap().is_none() {
        if t0.elapsed().as_secs() > secs {
            c.kill().unwrap();
            panic!("erector {args:?} still running after {secs} s");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    c.wait_with_output().unwrap()
}

/// Sets `runs.csv`'s row `row` (1-based after the header), column `name`, to `value`.
fn set_csv_cell(p: &std::path::Path, row: usize, name: &str, value: &str) {
    set_trace_cell(p, row, name, value);
}

/// Class 4: one `inf` in a sweep's parameter column or a trace's time looped for ever in
/// plotters' tick search; the readers refuse it (one line, file, row, column, exit 2).
#[test]
fn an_infinite_value_in_a_reader_is_refused_not_a_hang() {
    let d = fresh_tmp("issue31", "inf");
    std::fs::create_dir_all(&d).unwrap();
    let root = env!("CARGO_MANIFEST_DIR");
    let sw = d.join("sw.toml");
    std::fs::write(
        &sw,
        format!(
            "name = \"tiny\"\nbase = \"{root}/scenarios/paper.toml\"\nseed = 1\n\
             runs_per_point = 1\nset = [\"sim.t_end_s=0.05\"]\n\n[[param]]\n\
             key = \"ring.rot_x_rad\"\nvalues = [0.0, 0.05]\n"
        ),
    )
    .unwrap();
    let out = d.join("sweep");
    let o = erector(&["sweep", s(&sw), "--out", s(&out), "--quiet", "--jobs", "1"]);
    assert!(
        matches!(o.status.code(), Some(0) | Some(1)),
        "{}",
        stderr(&o)
    );
    set_csv_cell(&out.join("runs.csv"), 2, "ring.rot_x_rad", "inf");
    let o = within(60, &["plot", s(&out)]);
    refused(
        &o,
        &["runs.csv: line 3: column ring.rot_x_rad: 'inf' is not a finite number"],
    );
    let run = d.join("run");
    short_run(&run);
    let trace = run.join("trace.csv");
    let rows = std::fs::read_to_string(&trace).unwrap().lines().count() - 1;
    set_trace_cell(&trace, rows, "t_s", "inf");
    let o = within(60, &["plot", s(&run)]);
    let line = format!(
        "trace.csv: line {}: column t_s: 'inf' is not a finite number",
        rows + 1
    );
    refused(&o, &[&line]);
}

/// A batch directory of 3 short Monte Carlo runs, finished; its `runs.csv` lines.
fn small_batch(out: &std::path::Path) -> Vec<String> {
    let o = erector(&[
        "montecarlo",
        "scenarios/paper.toml",
        "--runs",
        "3",
        "--jobs",
        "1",
        "--set",
        "sim.t_end_s=0.05",
        "--quiet",
        "--out",
        s(out),
    ]);
    assert!(
        matches!(o.status.code(), Some(0) | Some(1)),
        "{}",
        stderr(&o)
    );
    let text = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    text.lines().map(String::from).collect()
}

/// `runs.csv` without its last run, and `row` in the journal with a valid checksum, as a
/// batch killed after its third run leaves them (with one row changed).
fn journal_with(out: &std::path::Path, lines: &[String], row: &str) {
    std::fs::write(out.join("runs.csv"), lines[..3].join("\n") + "\n").unwrap();
    let sum = erector::scenario::fnv64(row);
    let j = format!("# {}\n{row},{sum:016x}\n", lines[0]);
    std::fs::write(out.join("runs.journal"), j).unwrap();
    let _ = std::fs::remove_file(out.join("summary.json"));
}

/// Class 8: a journal row with a valid checksum is still checked against the batch: its
/// index, its field count, its seed (recomputed from the batch's seed and the index).
#[test]
fn journal_rows_out_of_the_batch_are_refused() {
    let d = fresh_tmp("issue31", "journal");
    let out = d.join("mc");
    let lines = small_batch(&out);
    let resume = || {
        erector(&[
            "montecarlo",
            "scenarios/paper.toml",
            "--runs",
            "3",
            "--jobs",
            "1",
            "--set",
            "sim.t_end_s=0.05",
            "--quiet",
            "--resume",
            "--out",
            s(&out),
        ])
    };
    let last = &lines[3];
    let (_, rest) = last.split_once(',').unwrap();
    journal_with(&out, &lines, &format!("99,{rest}"));
    refused(
        &resume(),
        &["runs.journal: the row of run 99: run 99 is not a run of this batch (3 runs here)"],
    );
    let five: Vec<&str> = last.split(',').take(5).collect();
    journal_with(&out, &lines, &five.join(","));
    refused(
        &resume(),
        &["runs.journal", "5 fields where the header has"],
    );
    let (seed, tail) = rest.split_once(',').unwrap();
    journal_with(&out, &lines, &format!("2,12345,{tail}"));
    let want = format!("column seed: 12345 where run 2's seed is {seed}");
    refused(&resume(), &["runs.journal: the row of run 2", &want]);
    // the same in a kept runs.csv row
    let mut edited = lines.clone();
    let (_, r1) = edited[2].split_once(',').unwrap();
    let (_, t1) = r1.split_once(',').unwrap();
    edited[2] = format!("1,777,{t1}");
    std::fs::write(out.join("runs.csv"), edited[..3].join("\n") + "\n").unwrap();
    std::fs::remove_file(out.join("runs.journal")).unwrap();
    refused(
        &resume(),
        &["runs.csv: line 3: column seed: 777 where run 1's seed"],
    );
    // the untouched batch still resumes
    std::fs::write(out.join("runs.csv"), lines[..3].join("\n") + "\n").unwrap();
    let o = resume();
    assert!(
        matches!(o.status.code(), Some(0) | Some(1)),
        "{}",
        stderr(&o)
    );
    let now = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    assert_eq!(now, lines.join("\n") + "\n");
}

/// Class 8: `merge` recomputes what a shard's row claims: the seed from the batch's seed
/// and the index, `pass` against the failed criteria.
#[test]
fn merge_refuses_hand_edited_shard_rows() {
    let d = fresh_tmp("issue31", "merge");
    let shard = |k: &str| {
        let out = d.join(format!("s{}", &k[..1]));
        let o = erector(&[
            "montecarlo",
            "scenarios/paper.toml",
            "--runs",
            "4",
            "--jobs",
            "1",
            "--shard",
            k,
            "--set",
            "sim.t_end_s=0.05",
            "--quiet",
            "--out",
            s(&out),
        ]);
        assert!(
            matches!(o.status.code(), Some(0) | Some(1)),
            "{}",
            stderr(&o)
        );
        out
    };
    let (s0, s1) = (shard("0/2"), shard("1/2"));
    let csv = s1.join("runs.csv");
    let good = std::fs::read_to_string(&csv).unwrap();
    let merge = || erector(&["merge", s(&s0), s(&s1), "--out", s(&d.join("m")), "--force"]);
    set_csv_cell(&csv, 2, "seed", "42");
    refused(
        &merge(),
        &["s1/runs.csv: line 3: column seed: 42 where run 3 of a batch seeded"],
    );
    std::fs::write(&csv, &good).unwrap();
    // 0.05 s runs fail their criteria: marked pass by hand
    set_csv_cell(&csv, 1, "pass", "true");
    refused(
        &merge(),
        &["s1/runs.csv: line 2: pass is true but failed lists"],
    );
    std::fs::write(&csv, &good).unwrap();
    let o = merge();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
}
