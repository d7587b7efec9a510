//! The part `montecarlo` and `sweep` share: a batch run into a [`BatchDir`], checkpointed
//! run by run, resumable, and its exit status.
use crate::batch::{self, store::BatchDir, Job, RunRow};
use crate::error::Error;
use std::path::Path;

/// What a batch command asks for.
pub struct BatchRun<'a> {
    pub out: &'a Path,
    pub meta: serde_json::Value,
    pub header: String,
    /// The jobs of this batch (or shard).
    pub list: Vec<Job>,
    pub urdf: &'a Path,
    pub jobs: usize,
    pub traces: bool,
    pub resume: bool,
    pub force: bool,
    pub quiet: bool,
    pub label: String,
}

/// The end of a batch: its summary, how many runs are in it and how many it should hold.
pub struct Done {
    pub summary: serde_json::Value,
    pub present: usize,
    pub expected: usize,
}

/// Runs the jobs not already in `out` (with `resume`), each finished run recorded as it
/// ends; after a signal the runs that finished are kept and the error says how to resume.
pub fn run(b: BatchRun) -> anyhow::Result<Done> {
    let n_fields = b.header.split(',').count();
    let (store, kept) = BatchDir::open(b.out, &b.meta, b.header, b.resume, b.force)?;
    check_kept(b.out, &kept, &b.list, n_fields)?;
    let expected = b.list.len();
    let todo: Vec<Job> = b
        .list
        .into_iter()
        .filter(|j| !kept.iter().any(|(k, _)| *k == j.index))
        .collect();
    if b.resume && !b.quiet {
        eprintln!(
            "{}: resuming: {} of {expected} runs already finished, {} to run",
            b.out.display(),
            kept.len(),
            todo.len()
        );
    }
    let bar = super::progress_bar(
        b.quiet,
        expected as u64,
        "{msg} {bar} {pos}/{len} runs, {prefix}, {elapsed} elapsed, ETA {eta}",
        b.label,
    );
    let passed = std::sync::atomic::AtomicUsize::new(0);
    let failed = std::sync::atomic::AtomicUsize::new(0);
    let count = |p: &std::sync::atomic::AtomicUsize| p.load(std::sync::atomic::Ordering::Relaxed);
    if let Some(bar) = &bar {
        bar.set_position(kept.len() as u64);
        bar.set_prefix(format!("{} kept", kept.len()));
    }
    let done = |row: &RunRow| {
        store.record(row)?;
        let which = if row.summary.pass { &passed } else { &failed };
        which.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        if let Some(bar) = &bar {
            bar.set_prefix(format!(
                "{} passed, {} failed",
                count(&passed),
                count(&failed)
            ));
            bar.inc(1);
        }
        Ok(())
    };
    super::signals::stop();
    let traces = b.traces.then(|| b.out.join("runs"));
    let rows = batch::run_jobs(
        &todo,
        b.urdf,
        b.jobs,
        traces.as_deref(),
        super::signals::stop(),
        &done,
    )?;
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    // runs stopped by a signal are left out: the batch holds only runs that finished
    let mut lines = kept;
    lines.extend(
        rows.iter()
            .filter(|r| r.summary.complete)
            .map(|r| (r.index, batch::runs_row(r))),
    );
    let present = lines.len();
    let summary = store.finish(lines, expected)?;
    Ok(Done {
        summary,
        present,
        expected,
    })
}

impl Done {
    /// The batch's exit status: interrupted (128 + signal) if runs are missing, failed if
    /// a run did not pass, ok otherwise.
    pub fn status(&self, out: &Path) -> anyhow::Result<()> {
        if self.present < self.expected {
            let (name, sig) = super::signals::stop().signal().unwrap_or(("a signal", 2));
            return Err(Error::Interrupted(
                sig,
                format!(
                    "interrupted by {name}: {} of {} runs finished and are kept in {}; run the same command with --resume to finish",
                    self.present,
                    self.expected,
                    out.display()
                ),
            )
            .into());
        }
        status_of(&self.summary, out)
    }
}

/// A finished batch's exit status from its summary: failed (1) if a run did not pass, with
/// how many runs failed each criterion.
pub fn status_of(summary: &serde_json::Value, out: &Path) -> anyhow::Result<()> {
    let present = summary["runs"].as_u64().unwrap_or(0);
    let passed = summary["passed"].as_u64().unwrap_or(0);
    if passed < present {
        return Err(Error::RunFailed(format!(
            "{} of {present} runs failed ({}; see {}/runs.csv, column failed)",
            present - passed,
            failing_counts(summary).join(", "),
            out.display()
        ))
        .into());
    }
    Ok(())
}

/// `criterion N` for every criterion some run of the batch failed.
pub fn failing_counts(summary: &serde_json::Value) -> Vec<String> {
    summary["criteria"]
        .as_object()
        .map(|m| {
            m.iter()
                .filter_map(|(k, v)| {
                    let n = v["failed"].as_u64()?;
                    (n > 0).then(|| format!("{k} {n}"))
                })
                .collect()
        })
        .unwrap_or_default()
}

/// A kept row (a journal's, or a stopped batch's `runs.csv`) is trusted only as far as it
/// can be checked (issue 31): a run of this batch (or shard), as many fields as the header,
/// the seed that run has (recomputed from the batch's seed and the index). A checksum
/// proves a row was written whole, not that it is this batch's: a row that fails is refused
/// (exit 2) naming the file and the row, and is not counted as a finished run.
fn check_kept(
    out: &Path,
    kept: &[(usize, String)],
    list: &[Job],
    n_fields: usize,
) -> Result<(), Error> {
    let csv = crate::error::input::read_table(&out.join("runs.csv")).unwrap_or_default();
    for (i, row) in kept {
        let file = match csv.lines().position(|l| l == row) {
            Some(k) => format!("{}: line {}", out.join("runs.csv").display(), k + 1),
            None => format!("{}: the row of run {i}", out.join("runs.journal").display()),
        };
        let refuse = |why: String| {
            Error::Input(format!(
                "{file}: {why}; remove the row, then --resume runs it again"
            ))
        };
        let f: Vec<&str> = row.split(',').collect();
        if f.len() != n_fields {
            return Err(refuse(format!(
                "{} fields where the header has {n_fields}",
                f.len()
            )));
        }
        let Some(job) = list.iter().find(|j| j.index == *i) else {
            return Err(refuse(format!(
                "run {i} is not a run of this batch ({} runs here)",
                list.len()
            )));
        };
        if f[1] != job.scenario.seed.to_string() {
            return Err(refuse(format!(
                "column seed: {} where run {i}'s seed is {}",
                f[1], job.scenario.seed
            )));
        }
    }
    Ok(())
}
