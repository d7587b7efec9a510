//! A full disk (issue 20, cases 3 and 6): an I/O failure (exit 74) naming the file, that
//! leaves nothing to be taken for a result and, for a batch, loses no finished run. On a
//! small tmpfs where the test may mount one (root); otherwise the write error is injected.
use std::path::Path;
use std::process::{Command, Stdio};

mod common;
use common::{erector, fresh_tmp, read, s, stderr};

/// Mounts a tmpfs of `size` at `dir` (root only); false where that is not allowed.
fn mount_tmpfs(dir: &Path, size: &str) -> bool {
    std::fs::create_dir_all(dir).unwrap();
    Command::new("mount")
        .args([
            "-t",
            "tmpfs",
            "-o",
            &format!("size={size}"),
            "tmpfs",
            s(dir),
        ])
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|st| st.success())
}

/// Case 6, a full disk: a run whose trace fills a 1 MiB tmpfs stops with exit 74 naming the
/// trace and "No space left on device"; no summary is written, so no reader takes the
/// directory for a result. Where no tmpfs can be mounted, the same write error is injected
/// by writing the trace to /dev/full.
#[test]
fn a_full_disk_is_an_io_failure_and_leaves_no_result() {
    let m = fresh_tmp("fulldisk", "run");
    if mount_tmpfs(&m, "1m") {
        let d = m.join("run");
        let o = erector(&["run", "scenarios/paper.toml", "--quiet", "--out", s(&d)]);
        let e = stderr(&o);
        let summary = d.join("summary.json").exists();
        Command::new("umount").arg(&m).status().ok();
        assert_eq!(o.status.code(), Some(74), "{e}");
        assert!(
            !summary,
            "a summary was written for a run that lost its trace"
        );
        assert_eq!(e.trim_end().lines().count(), 1, "{e}");
        assert!(
            e.contains("trace.csv.partial") && e.contains("writing the trace"),
            "{e}"
        );
        // the OS error once (before: "...: No space left on device (os error 28): No space
        // left on device (os error 28)")
        assert_eq!(e.matches("No space left on device").count(), 1, "{e}");
    } else {
        eprintln!("no tmpfs here: the write error is injected through /dev/full");
    }
    // the loop's own write path, whatever the machine: /dev/full fails every write
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml");
    let sc = erector::scenario::load_scenario(path.as_ref(), &["sim.t_end_s=2".into()]).unwrap();
    let urdf = erector::sim::setup::resolve_urdf(&sc, path.as_ref());
    let b = erector::sim::build(&sc, &urdf).unwrap();
    let sim = erector::control::simulation(b);
    let schema = sim.trace_schema();
    let mut w = erector::trace::TraceWriter::create(Path::new("/dev/full"), &schema).unwrap();
    let e = match erector::sim::run::run(sim, &mut w, |_| {}) {
        Ok(_) => w
            .finish()
            .map(|_| ())
            .expect_err("a write to /dev/full cannot succeed"),
        Err(e) => e,
    };
    let msg = e.to_string();
    assert!(
        msg.contains("/dev/full") && msg.contains("No space left"),
        "{msg}"
    );
    assert_eq!(e.exit_code(), 74);
    let _ = std::fs::remove_dir_all(&m);
}

/// A 12-run batch with traces (6.7 MB each) on a 30 MiB tmpfs fills it after about four
/// runs: exit 74 naming the file and "No space left on device", every run finished before
/// kept in the journal; with the tmpfs grown to 200 MiB, `--resume` recomputes only the
/// others and ends byte for byte equal to the batch run on a roomy disk. Before: `runs.csv`
/// was written at the end only, so the disk-full lost every finished run.
#[test]
fn a_full_disk_mid_batch_loses_no_finished_run() {
    let m = fresh_tmp("fulldisk", "batch");
    if !mount_tmpfs(&m, "30m") {
        eprintln!("no tmpfs here: the batch's full disk is not tested");
        return;
    }
    let mc = |out: &Path, resume: bool| {
        let mut a = vec![
            "montecarlo",
            "scenarios/paper.toml",
            "--runs",
            "12",
            "--jobs",
            "1",
            "--set",
            "sim.t_end_s=6",
            "--traces",
            "--out",
            s(out),
        ];
        if resume {
            a.push("--resume");
        } else {
            a.push("--quiet");
        }
        erector(&a)
    };
    let d = m.join("b");
    let o = mc(&d, false);
    let e = stderr(&o);
    let journal = std::fs::read_to_string(d.join("runs.journal")).unwrap_or_default();
    let kept = journal.lines().skip(1).count();
    let grown = Command::new("mount")
        .args(["-o", "remount,size=200m", s(&m)])
        .status()
        .map(|st| st.success())
        .unwrap_or(false);
    let resumed = grown.then(|| mc(&d, true));
    let roomy = fresh_tmp("fulldisk", "roomy");
    let full = mc(&roomy, false);
    let same = resumed.as_ref().map(|_| {
        ["runs.csv", "summary.json"]
            .iter()
            .all(|f| read(&d.join(f)) == read(&roomy.join(f)))
            && (0..12).all(|i| {
                let t = format!("runs/run{i:04}/trace.csv");
                read(&d.join(&t)) == read(&roomy.join(&t))
            })
    });
    let leftover = d.join("runs.journal").exists();
    Command::new("umount").arg(&m).status().ok();
    let _ = std::fs::remove_dir_all(&m);
    let _ = std::fs::remove_dir_all(&roomy);
    assert_eq!(o.status.code(), Some(74), "{e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    assert!(
        e.contains("No space left on device") && e.contains(s(&d)),
        "{e}"
    );
    assert!((1..12).contains(&kept), "{kept} runs journaled: {e}");
    assert!(matches!(full.status.code(), Some(0) | Some(1)));
    assert!(grown, "the tmpfs could not be grown");
    let r = resumed.unwrap();
    let re = stderr(&r);
    assert!(matches!(r.status.code(), Some(0) | Some(1)), "{re}");
    assert!(
        re.contains(&format!("{kept} of 12 runs already finished")),
        "{re}"
    );
    assert_eq!(
        same,
        Some(true),
        "the resumed batch differs from the roomy one"
    );
    assert!(!leftover, "the journal of a complete batch is left");
}
