//! Batches an engineer can trust (issue 20, cases 2-5): every finished run journaled as it
//! ends, SIGKILL/SIGTERM/SIGHUP mid-batch followed by `--resume` recomputing only the rest
//! (bytes identical to an uninterrupted batch, traces included), no queued run started after
//! a signal, one batch per directory, strict `merge`, and `plot` reading only what
//! `runs.csv` lists.
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::SystemTime;

mod common;
use common::{erector, fresh_tmp, read, refused, s, spawn, stderr, wait_for};

/// A 12-run Monte Carlo to 6 s (past the tips' contact; about 0.2 s per run here) with
/// traces on one thread, into `out`, with `extra` arguments.
fn mc(out: &Path, extra: &[&str]) -> Vec<String> {
    let mut a: Vec<String> = [
        "montecarlo",
        "scenarios/paper.toml",
        "--runs",
        "12",
        "--jobs",
        "1",
        "--quiet",
        "--set",
        "sim.t_end_s=6",
        "--traces",
        "--out",
        s(out),
    ]
    .iter()
    .map(|x| x.to_string())
    .collect();
    a.extend(extra.iter().map(|x| x.to_string()));
    a
}

fn run_ok(args: &[String]) -> std::process::Output {
    let o = erector(&args.iter().map(|x| x.as_str()).collect::<Vec<_>>());
    // a run to 6 s fails the face criteria (exit 1) but writes its result
    assert!(
        matches!(o.status.code(), Some(0) | Some(1)),
        "{args:?}: {}",
        stderr(&o)
    );
    o
}

/// The finished runs a journal holds (lines after its header).
fn journaled(dir: &Path) -> usize {
    std::fs::read_to_string(dir.join("runs.journal"))
        .map(|t| t.lines().skip(1).count())
        .unwrap_or(0)
}

/// Every file under `dir`, relative path to bytes; a run summary's `wall_s` line (the
/// wall-clock time the run took, the one field that is not a result) is left out.
fn files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    fn walk(root: &Path, d: &Path, out: &mut BTreeMap<PathBuf, Vec<u8>>) {
        for e in std::fs::read_dir(d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                let mut bytes = read(&p);
                if p.parent() != Some(root) && p.ends_with("summary.json") {
                    let t = String::from_utf8(bytes).unwrap();
                    bytes = t
                        .lines()
                        .filter(|l| !l.trim_start().starts_with("\"wall_s\""))
                        .collect::<Vec<_>>()
                        .join("\n")
                        .into_bytes();
                }
                out.insert(p.strip_prefix(root).unwrap().into(), bytes);
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

fn mtime(p: &Path) -> SystemTime {
    std::fs::metadata(p).unwrap().modified().unwrap()
}

/// The run directories under `runs/` and, for each, whether it holds a finished trace.
fn run_dirs(dir: &Path) -> Vec<(String, bool)> {
    let mut v: Vec<(String, bool)> = std::fs::read_dir(dir.join("runs"))
        .map(|rd| {
            rd.flatten()
                .map(|e| {
                    let n = e.file_name().to_string_lossy().into_owned();
                    (n, e.path().join("trace.csv").is_file())
                })
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// Case 3 and 4: a batch stopped by SIGKILL, SIGTERM or SIGHUP once a run has finished
/// keeps every finished run in its journal (TERM exits 143, HUP 129, the message says how
/// to resume); after TERM or HUP no queued run has started (with one thread at most the
/// run in flight, its trace kept as `trace.csv.unfinished`); `--resume` says how many runs
/// it keeps, leaves their traces untouched and ends byte for byte equal to an uninterrupted
/// batch, traces included, with no journal or partial file left. Before: nothing was
/// checkpointed except on SIGINT, queued runs started and left 1-row traces.
#[test]
fn signals_mid_batch_keep_finished_runs_and_resume_recomputes_only_the_rest() {
    let tmp = fresh_tmp("batchstore", "signals");
    let full = tmp.join("full");
    run_ok(&mc(&full, &[]));
    let want = files(&full);
    for (sig, code) in [("KILL", None), ("TERM", Some(143)), ("HUP", Some(129))] {
        let cut = tmp.join(sig);
        let args = mc(&cut, &[]);
        let child = spawn(&args.iter().map(|x| x.as_str()).collect::<Vec<_>>());
        wait_for("a journaled run", || journaled(&cut) >= 1);
        let st = Command::new("kill")
            .args([&format!("-{sig}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(st.success());
        let o = child.wait_with_output().unwrap();
        let e = stderr(&o);
        assert_eq!(o.status.code(), code, "SIG{sig}: {e}");
        let kept = journaled(&cut);
        assert!((1..12).contains(&kept), "SIG{sig}: {kept} runs journaled");
        let dirs = run_dirs(&cut);
        let finished = dirs.iter().filter(|d| d.1).count();
        assert_eq!(finished, kept, "SIG{sig}: {dirs:?}");
        if sig != "KILL" {
            assert!(
                e.contains(&format!("interrupted by SIG{sig}"))
                    && e.contains(&format!("{kept} of 12 runs finished"))
                    && e.contains("--resume"),
                "{e}"
            );
            // one thread: at most the run in flight started after the last finished one
            assert!(
                dirs.len() <= kept + 1,
                "SIG{sig}: queued runs started: {dirs:?}"
            );
            for (d, done) in dirs.iter().filter(|d| !d.1) {
                let p = cut.join("runs").join(d);
                assert!(p.join("trace.csv.unfinished").is_file(), "{d}: {dirs:?}");
                assert!(!done);
            }
            let sj: serde_json::Value =
                serde_json::from_slice(&read(&cut.join("summary.json"))).unwrap();
            assert_eq!(sj["complete"], false);
            assert_eq!(sj["runs"], kept);
        }
        let kept_traces: Vec<(PathBuf, SystemTime)> = dirs
            .iter()
            .filter(|d| d.1)
            .map(|d| {
                let p = cut.join("runs").join(&d.0).join("trace.csv");
                let t = mtime(&p);
                (p, t)
            })
            .collect();
        let mut resume = args.clone();
        resume.retain(|a| a != "--quiet");
        resume.push("--resume".into());
        let o = run_ok(&resume);
        let e = stderr(&o);
        assert!(
            e.contains(&format!(
                "resuming: {kept} of 12 runs already finished, {} to run",
                12 - kept
            )),
            "SIG{sig}: {e}"
        );
        for (p, t) in &kept_traces {
            assert_eq!(mtime(p), *t, "{} was recomputed", p.display());
        }
        let got = files(&cut);
        let names = |m: &BTreeMap<PathBuf, Vec<u8>>| m.keys().cloned().collect::<Vec<_>>();
        assert_eq!(names(&got), names(&want), "SIG{sig}: other files");
        for (k, v) in &want {
            assert!(got[k] == *v, "SIG{sig}: {} differs", k.display());
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
}

/// Case 2: a killed `--traces` re-run over another seed's batch. Without `--force` it is
/// refused (exit 2, naming both seeds in order); with `--force` the old batch goes first,
/// so after SIGKILL and `--resume` the directory holds the new seed's batch only, equal to
/// an uninterrupted one; resuming it with the old seed is refused. Before: traces of both
/// seeds, and `--resume` reported done.
#[test]
fn a_killed_rerun_over_another_seed_leaves_only_the_new_batch() {
    let tmp = fresh_tmp("batchstore", "reseed");
    let (d, full) = (tmp.join("d"), tmp.join("full"));
    let four = |out: &Path, seed: &str| {
        let mut a = mc(out, &["--seed", seed]);
        let i = a.iter().position(|x| x == "12").unwrap();
        a[i] = "4".into();
        a
    };
    run_ok(&four(&d, "1"));
    run_ok(&four(&full, "2"));
    let o = erector(&four(&d, "2").iter().map(|x| x.as_str()).collect::<Vec<_>>());
    refused(&o, &["batch.json", "seed 1 there, 2 here", "--force"]);
    let mut forced = four(&d, "2");
    forced.push("--force".into());
    let child = spawn(&forced.iter().map(|x| x.as_str()).collect::<Vec<_>>());
    wait_for("a journaled run", || journaled(&d) >= 1);
    Command::new("kill")
        .args(["-KILL", &child.id().to_string()])
        .status()
        .unwrap();
    child.wait_with_output().unwrap();
    let mut old_seed = four(&d, "1");
    old_seed.push("--resume".into());
    let o = erector(&old_seed.iter().map(|x| x.as_str()).collect::<Vec<_>>());
    refused(
        &o,
        &[
            "seed 2 there, 1 here",
            "--resume continues only the same batch",
        ],
    );
    let mut resume = four(&d, "2");
    resume.push("--resume".into());
    run_ok(&resume);
    assert!(files(&d) == files(&full), "not the seed-2 batch alone");
    let _ = std::fs::remove_dir_all(&tmp);
}

/// Case 5, merge: a complete shard set merges; a row with `stable=maybe`, a duplicated row,
/// missing shards (each named), the same shard twice (the same directory or a copy), an
/// unfinished shard, shards of different batches and `--out` onto one of the inputs are
/// each refused with exit 2 and one line naming the file or shard, and the input is left as
/// it was. Before: `stable=maybe` and duplicates merged, and `--out`
/// onto an input overwrote it.
#[test]
fn merge_refuses_what_is_not_one_whole_batch() {
    let tmp = fresh_tmp("batchstore", "merge");
    let shard = |i: usize, seed: &str| {
        let out = tmp.join(format!("s{i}-{seed}"));
        let mut a = mc(&out, &["--seed", seed, "--shard", &format!("{i}/2")]);
        let k = a.iter().position(|x| x == "12").unwrap();
        a[k] = "4".into();
        a.retain(|x| x != "--traces");
        run_ok(&a);
        out
    };
    let (s0, s1, t1) = (shard(0, "5"), shard(1, "5"), shard(1, "6"));
    let merge = |dirs: &[&Path], out: &Path| {
        let mut a = vec!["merge"];
        a.extend(dirs.iter().map(|d| s(d)));
        a.extend(["--out", s(out)]);
        erector(&a)
    };
    let o = merge(&[&s0, &s1], &tmp.join("m"));
    // merged; its short runs fail their criteria, so 1 as the unsharded batch
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert_eq!(
        String::from_utf8(read(&tmp.join("m/runs.csv")))
            .unwrap()
            .lines()
            .count(),
        5
    );
    let before = files(&s0);
    refused(&merge(&[&s0, &s1], &s0), &["--out is one of the shards"]);
    assert!(files(&s0) == before, "merge --out onto an input changed it");
    refused(
        &merge(&[&s0], &tmp.join("m2")),
        &["shard 1/2 is missing (not among the 1 given)"],
    );
    // of three shards, only shard 0 given: both others named
    let mut a = mc(&tmp.join("t0"), &["--seed", "5", "--shard", "0/3"]);
    let k = a.iter().position(|x| x == "12").unwrap();
    a[k] = "4".into();
    a.retain(|x| x != "--traces");
    run_ok(&a);
    refused(
        &merge(&[&tmp.join("t0")], &tmp.join("m2")),
        &["shards 1/3, 2/3 are missing"],
    );
    // the same directory twice, and a copy of a shard in another directory
    refused(
        &merge(&[&s0, &s1, &s1], &tmp.join("m3")),
        &[s(&s1), "given twice (shard 1/2)"],
    );
    let copy = tmp.join("copy");
    std::fs::create_dir_all(&copy).unwrap();
    for f in ["batch.json", "runs.csv", "summary.json"] {
        std::fs::copy(s1.join(f), copy.join(f)).unwrap();
    }
    refused(
        &merge(&[&s0, &s1, &copy], &tmp.join("m3")),
        &["s1-5 and ", "copy: both are shard 1/2"],
    );
    // shard 1 killed (batch.json, no runs.csv) or stopped (some of its rows): each unfinished
    // shard named with its file, together with the missing ones
    std::fs::remove_file(copy.join("runs.csv")).unwrap();
    refused(
        &merge(&[&copy], &tmp.join("m3")),
        &[
            "shard 0/2 is missing",
            "copy/runs.csv",
            "shard 1/2 has not finished",
            "finish each with --resume, then merge",
        ],
    );
    let csv = String::from_utf8(read(&s1.join("runs.csv"))).unwrap();
    let cut: Vec<&str> = csv.lines().take(2).collect();
    std::fs::write(copy.join("runs.csv"), cut.join("\n") + "\n").unwrap();
    refused(
        &merge(&[&s0, &copy], &tmp.join("m3")),
        &["copy/runs.csv: 1 of the 2 runs of shard 1/2: it was stopped"],
    );
    assert!(!tmp.join("m2").exists() && !tmp.join("m3").exists());
    refused(
        &merge(&[&s0, &t1], &tmp.join("m4")),
        &["batch.json", "seed 6 where", "not shards of one batch"],
    );
    // a shard's runs.csv edited: a stable cell that is neither true nor false, a row twice
    let csv = String::from_utf8(read(&s1.join("runs.csv"))).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    let mut cells: Vec<&str> = rows[1].split(',').collect();
    let stable = cells.len() - 3; // the columns end stable,pass,failed
    cells[stable] = "maybe";
    let maybe = format!("{}\n{}\n{}\n", rows[0], cells.join(","), rows[2]);
    let dup = format!("{}\n{}\n{}\n{}\n", rows[0], rows[1], rows[1], rows[2]);
    for (text, needles) in [
        (maybe, ["runs.csv", "line 2", "stable 'maybe'"]),
        (dup, ["runs.csv", "line 3", "appears twice"]),
    ] {
        std::fs::write(s1.join("runs.csv"), text).unwrap();
        refused(&merge(&[&s0, &s1], &tmp.join("m5")), &needles);
    }
    assert!(!tmp.join("m5/summary.json").exists());
    let _ = std::fs::remove_dir_all(&tmp);
}

/// Case 5, plot of a batch: it draws the runs `runs.csv` lists and no others (a stray
/// `runs/run0099` with a broken trace changes nothing), and refuses a batch whose listed
/// trace is gone, naming it. Before: it counted whatever lay under `runs/`.
#[test]
fn batch_plot_reads_only_the_runs_its_table_lists() {
    let tmp = fresh_tmp("batchstore", "plot");
    let d = tmp.join("b");
    let mut a = mc(&d, &[]);
    let k = a.iter().position(|x| x == "12").unwrap();
    a[k] = "3".into();
    run_ok(&a);
    let stray = d.join("runs/run0099");
    std::fs::create_dir_all(&stray).unwrap();
    std::fs::write(stray.join("trace.csv"), "t,x\n0,not a number\n").unwrap();
    let o = erector(&["plot", s(&d)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    std::fs::remove_file(d.join("runs/run0001/trace.csv")).unwrap();
    let o = erector(&["plot", s(&d)]);
    refused(&o, &["run0001"]);
    let _ = std::fs::remove_dir_all(&tmp);
}
