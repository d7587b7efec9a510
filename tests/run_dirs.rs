//! Run directories an engineer can trust (issue 20, cases 1, 2, 5, 6): one writer at a time,
//! a manifest written last that every reader checks, old results never mixed with new ones,
//! malformed inputs refused with one line naming the file and the line (the full disk is in
//! `full_disk.rs`).
use std::path::{Path, PathBuf};

mod common;
use common::{erector, fresh_tmp, paper_run_9s, read, refused, s, spawn, stderr, wait_for};

/// Case 1: a second writer to the same directory is refused at once (exit 74, one line)
/// while the first goes on; the directory ends as the first run's, consistent, and plots.
/// Before: both wrote `trace.csv.partial`, one exited 2, the directory held a spliced trace.
#[test]
fn a_second_writer_is_refused_and_the_first_result_is_whole() {
    let d = fresh_tmp("rundirs", "concurrent");
    let first = spawn(&[
        "run",
        "scenarios/paper.toml",
        "--quiet",
        "--set",
        "sim.t_end_s=30",
        "--out",
        s(&d),
    ]);
    wait_for("the first run's partial trace", || {
        d.join("trace.csv.partial").is_file()
    });
    for args in [
        vec!["run", "scenarios/paper.toml", "--quiet", "--out", s(&d)],
        vec![
            "run",
            "scenarios/paper.toml",
            "--quiet",
            "--force",
            "--out",
            s(&d),
        ],
        vec![
            "montecarlo",
            "scenarios/paper.toml",
            "--runs",
            "2",
            "--quiet",
            "--out",
            s(&d),
        ],
    ] {
        let o = erector(&args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(74), "{args:?}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{e}");
        assert!(e.contains("another erector process is writing here"), "{e}");
        assert!(e.contains(s(&d)), "{e}");
    }
    let o = first.wait_with_output().unwrap();
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    // the manifest agrees with the files beside it, and the readers accept it
    let m = erector::output::check_run_dir(&d).unwrap();
    assert_eq!(m.summary.trace_rows, Some(30_001));
    let o = erector(&["plot", s(&d)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&d);
}

/// Case 2: a re-run over another scenario's result is refused without `--force`; a re-run
/// killed midway (SIGKILL: no handler runs) leaves no old summary beside a new trace:
/// the previous result's files go first, the summary first of all, so the readers refuse the
/// directory. Before: the old summary and trace stayed with the new scenario copy.
#[test]
fn a_killed_rerun_leaves_nothing_a_reader_takes_for_a_result() {
    let d = fresh_tmp("rundirs", "rerun");
    let long = |extra: &[&str]| {
        let mut args = vec![
            "run",
            "scenarios/paper.toml",
            "--quiet",
            "--set",
            "sim.t_end_s=30",
            "--out",
            s(&d),
        ];
        args.extend_from_slice(extra);
        args.iter().map(|x| x.to_string()).collect::<Vec<String>>()
    };
    let o = erector(&long(&[]).iter().map(|x| x.as_str()).collect::<Vec<_>>());
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    let before = read(&d.join("summary.json"));
    let o = erector(&[
        "run",
        "scenarios/paper.toml",
        "--quiet",
        "--set",
        "sim.t_end_s=30",
        "--set",
        "ring.rot_x_rad=0.02",
        "--out",
        s(&d),
    ]);
    refused(&o, &["holds the result of another scenario", "--force"]);
    assert_eq!(
        read(&d.join("summary.json")),
        before,
        "the refused run touched it"
    );
    for extra in [&[][..], &["--force", "--set", "ring.rot_x_rad=0.02"][..]] {
        let args = long(extra);
        let args: Vec<&str> = args.iter().map(|x| x.as_str()).collect();
        let mut c = spawn(&args);
        wait_for("the re-run's partial trace", || {
            d.join("trace.csv.partial").is_file()
        });
        c.kill().unwrap();
        c.wait().unwrap();
        assert!(
            !d.join("summary.json").exists(),
            "{extra:?}: an old summary stayed"
        );
        assert!(
            !d.join("trace.csv").exists(),
            "{extra:?}: an old trace stayed"
        );
        let o = erector(&["plot", s(&d)]);
        refused(&o, &["summary.json", "not a finished run"]);
        let o = erector(&["replay", s(&d), "--stills", s(&d.join("stills"))]);
        refused(&o, &["summary.json"]);
        // the same command again completes the directory
        let o = erector(&args);
        assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
        erector::output::check_run_dir(&d).unwrap();
    }
    // a run's result where a batch is: refused, the batch untouched
    let b = fresh_tmp("rundirs", "batch-then-run");
    let o = erector(&[
        "montecarlo",
        "scenarios/paper.toml",
        "--runs",
        "1",
        "--quiet",
        "--set",
        "sim.t_end_s=1",
        "--out",
        s(&b),
    ]);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    let before = read(&b.join("summary.json"));
    let o = erector(&["run", "scenarios/paper.toml", "--quiet", "--out", s(&b)]);
    refused(&o, &["holds a batch", "--force"]);
    assert_eq!(read(&b.join("summary.json")), before);
    let _ = std::fs::remove_dir_all(&d);
    let _ = std::fs::remove_dir_all(&b);
}

/// A copy of a finished run directory with its trace rewritten by `edit` (lines, header
/// first, each without its newline; `cut` bytes then removed from the end).
fn broken(src: &Path, tag: &str, edit: impl Fn(&mut Vec<String>), cut: usize) -> PathBuf {
    let d = fresh_tmp("rundirs", tag);
    std::fs::create_dir_all(&d).unwrap();
    for f in ["summary.json", "scenario.toml"] {
        std::fs::copy(src.join(f), d.join(f)).unwrap();
    }
    let text = String::from_utf8(read(&src.join("trace.csv"))).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    edit(&mut lines);
    let mut out = lines.join("\n") + "\n";
    out.truncate(out.len() - cut);
    std::fs::write(d.join("trace.csv"), out).unwrap();
    d
}

/// Case 5, run directories: every malformed trace or manifest is refused by `plot` and by
/// `replay --stills` with exit 2 and one line naming the file (and the line where there is
/// one); no figure is written. Before: all drawn with exit 0.
#[test]
fn readers_refuse_every_malformed_run_directory() {
    let good = fresh_tmp("rundirs", "good");
    paper_run_9s(&good, &[]);
    let n_rows = erector::output::check_run_dir(&good)
        .unwrap()
        .summary
        .trace_rows
        .unwrap();
    type Edit = Box<dyn Fn(&mut Vec<String>)>;
    let cases: Vec<(&str, Edit, usize, Vec<&str>)> = vec![
        // the file ends inside its last row
        ("cut", Box::new(|_| {}), 7, vec!["trace.csv", "cut"]),
        // a word in a number's place
        (
            "text",
            Box::new(|l| {
                let mut f: Vec<String> = l[5].split(',').map(String::from).collect();
                f[3] = "abc".into();
                l[5] = f.join(",");
            }),
            0,
            vec!["trace.csv", "line 6", "'abc' is not a number"],
        ),
        // the header and no rows
        (
            "empty",
            Box::new(|l| l.truncate(1)),
            0,
            vec!["trace.csv", "0 rows", "summary.json"],
        ),
        // two columns swapped, header and values alike
        (
            "permuted",
            Box::new(|l| {
                for x in l.iter_mut() {
                    let mut f: Vec<&str> = x.split(',').collect();
                    f.swap(2, 3);
                    *x = f.join(",");
                }
            }),
            0,
            vec!["trace.csv", "line 1", "not a trace header"],
        ),
        // rows of two runs spliced (row 2000 at line 101: time goes back at line 102)
        (
            "spliced",
            Box::new(|l| l.swap(100, 2000)),
            0,
            vec!["trace.csv", "line 102", "out of order"],
        ),
        // one row lost: the count disagrees with the manifest
        (
            "short",
            Box::new(|l| {
                l.remove(50);
            }),
            0,
            vec!["trace.csv", &"rows where"[..], "summary.json"],
        ),
    ];
    for (tag, edit, cut, needles) in cases {
        let d = broken(&good, tag, edit, cut);
        for cmd in [
            vec!["plot".to_string(), s(&d).into()],
            vec![
                "replay".into(),
                s(&d).into(),
                "--stills".into(),
                s(&d).into(),
            ],
        ] {
            let o = erector(&cmd.iter().map(|x| x.as_str()).collect::<Vec<_>>());
            let e = stderr(&o);
            assert_eq!(o.status.code(), Some(2), "{tag} {cmd:?}: {e}");
            assert_eq!(e.trim_end().lines().count(), 1, "{tag}: {e}");
            for n in &needles {
                assert!(e.contains(n), "{tag} {cmd:?}: '{n}' not in: {e}");
            }
        }
        let drawn: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .flatten()
            .filter(|e| {
                let n = e.file_name().to_string_lossy().into_owned();
                n.ends_with(".svg") || n.ends_with(".png")
            })
            .collect();
        assert!(drawn.is_empty(), "{tag}: a figure was written");
        let _ = std::fs::remove_dir_all(&d);
    }
    // a manifest of an interrupted run, of another scenario, or none at all
    let d = broken(&good, "interrupted", |_| {}, 0);
    let text = String::from_utf8(read(&d.join("summary.json"))).unwrap();
    std::fs::write(
        d.join("summary.json"),
        text.replace("\"complete\": true", "\"complete\": false"),
    )
    .unwrap();
    refused(&erector(&["plot", s(&d)]), &["summary.json", "interrupted"]);
    let d2 = broken(&good, "other-scenario", |_| {}, 0);
    let sc = String::from_utf8(read(&d2.join("scenario.toml"))).unwrap();
    let h = &sc[sc.find("scenario_hash of the run: ").unwrap() + 26..][..16];
    std::fs::write(d2.join("scenario.toml"), sc.replace(h, "0123456789abcdef")).unwrap();
    refused(
        &erector(&["plot", s(&d2)]),
        &["scenario.toml", "different runs"],
    );
    assert_eq!(n_rows, 9001);
    for x in [d, d2, good] {
        let _ = std::fs::remove_dir_all(x);
    }
}

/// Case 6: errors name the path and what was being done; I/O and environment failures exit
/// 74, never 2 ("bad input"); a bad model-error bound is blamed on its key, not the URDF.
#[test]
fn io_failures_name_their_path_and_exit_74() {
    let t = fresh_tmp("rundirs", "io");
    std::fs::create_dir_all(&t).unwrap();
    let file = t.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let sub = file.join("sub");
    for (out, want) in [
        (s(&file), "is a file, not a directory"),
        (s(&sub), "is a file, not a directory"),
        ("/proc/self/x", "creating the output directory"),
    ] {
        for cmd in ["run", "montecarlo"] {
            let mut args = vec![cmd, "scenarios/paper.toml", "--quiet", "--out", out];
            if cmd == "montecarlo" {
                args.extend(["--runs", "1"]);
            }
            let o = erector(&args);
            let e = stderr(&o);
            assert_eq!(o.status.code(), Some(74), "{args:?}: {e}");
            assert_eq!(e.trim_end().lines().count(), 1, "{e}");
            assert!(e.contains(out) && e.contains(want), "{e}");
            // the OS error once, not twice
            assert!(e.matches("(os error").count() <= 1, "{e}");
        }
    }
    let o = erector(&[
        "run",
        "scenarios/paper.toml",
        "--set",
        "model_error.mass=1.5",
        "--out",
        s(&t),
    ]);
    refused(&o, &["model_error.mass = 1.5", "[0, 1)"]);
    assert!(!stderr(&o).contains("urdf"));
    let _ = std::fs::remove_dir_all(&t);
}

/// A finished run's start as the replay and the figures rebuild it (`RunStart`) is the run's
/// own: with `robot.place_at_slot` (a segment 5 cm nearer the axis, solved into its slot) the
/// rebuilt start pose is the trace's first row within 1e-9 m (the solve's tolerance is
/// 1e-12; the trace rounds nothing). It took the unsolved pose before, 4.9 cm off.
#[test]
fn a_runs_start_is_rebuilt_as_the_run_had_it() {
    let d = common::fresh_tmp("run_dirs", "place_at_slot");
    let o = common::erector(&[
        "run",
        "scenarios/paper.toml",
        "--quiet",
        "--set",
        "robot.place_at_slot=true",
        "--set",
        "segment.r1_m=2.30",
        "--set",
        "segment.r2_m=2.45",
        "--set",
        "sim.t_end_s=0.5",
        "--out",
        common::s(&d),
    ]);
    assert!(
        matches!(o.status.code(), Some(0 | 1)),
        "{}",
        common::stderr(&o)
    );
    let start = erector::sim::RunStart::of(&d).unwrap();
    let t = erector::trace::Trace::read(&d.join("trace.csv")).unwrap();
    let row = &t.rows[0];
    let p = start.X_WT0.translation.vector;
    for (k, c) in ["seg_x_m", "seg_y_m", "seg_z_m"].iter().enumerate() {
        let v = row[t.col(c).unwrap()];
        assert!((v - p[k]).abs() < 1e-9, "{c}: trace {v}, rebuilt {}", p[k]);
    }
    let _ = std::fs::remove_dir_all(&d);
}
