//! A batch's output directory, owned while the batch runs: its lock, `batch.json` (what the
//! batch is, written first), a journal of finished runs (`runs.journal`: each row appended,
//! flushed and synced as its run ends, with its own checksum), and at the end `runs.csv` and
//! `summary.json` (written last). After SIGKILL, a full disk or a power cut the journal
//! holds every run that finished; `--resume` recomputes only the others.
use super::{batch_summary, parse_runs_csv, runs_row, RunRow};
use crate::error::{Error, IoContext, Result};
use crate::output::{lock_dir, write_atomic, write_json, DirLock, Holds};
use crate::scenario::fnv64;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The keys of `batch.json` that make two batches the same batch.
const SAME: [&str; 6] = ["kind", "scenario_hash", "seed", "runs", "shard", "of"];

pub struct BatchDir {
    pub path: PathBuf,
    header: String,
    journal: Mutex<std::fs::File>,
    /// A shard's place in its batch (`shard`, `of`, the batch's `runs`), written into its
    /// summary so that it does not read as the whole batch; None for a whole batch.
    shard: Option<serde_json::Value>,
    _lock: DirLock,
}

/// The text after which a journal line's checksum follows.
fn checked(line: &str) -> String {
    format!("{line},{:016x}", fnv64(line))
}

/// The rows of a journal whose checksum holds (a line cut by a crash is dropped).
fn read_journal(path: &Path, header: &str) -> Result<Vec<(usize, String)>> {
    // none yet: no rows; a device, an oversized file or an endless line is refused
    let text = match crate::error::input::read_table(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => match crate::error::environment_failure(&e) {
            Some(os) => return Err(crate::error::read_failed(path, os)),
            None => return Err(Error::input(format!("{}: {e}", path.display()))),
        },
    };
    let mut lines = text.split_inclusive('\n');
    match lines.next() {
        Some(h) if h.trim_end() == format!("# {header}") => {}
        Some(_) => {
            return Err(Error::input(format!(
                "{}: line 1: its columns are not this batch's",
                path.display()
            )))
        }
        None => return Ok(Vec::new()),
    }
    let mut out = Vec::new();
    for l in lines {
        let Some(l) = l.strip_suffix('\n') else {
            continue; // cut mid-line
        };
        let Some((row, sum)) = l.rsplit_once(',') else {
            continue;
        };
        if format!("{:016x}", fnv64(row)) != sum {
            continue;
        }
        if let Some(i) = row.split(',').next().and_then(|s| s.parse().ok()) {
            out.push((i, row.to_string()));
        }
    }
    Ok(out)
}

impl BatchDir {
    /// Opens `out` for the batch described by `meta`, whose `runs.csv` has `header`.
    /// Refused while another process writes there; over another batch or a run's result
    /// unless `force` (which clears it) or, for another batch, ever with `resume`. Returns
    /// the rows kept from an earlier run of the same batch (`resume`: its `runs.csv` and
    /// journal; without `resume` nothing is kept and the old results are removed, the
    /// summary first).
    pub fn open(
        out: &Path,
        meta: &serde_json::Value,
        header: String,
        resume: bool,
        force: bool,
    ) -> Result<(BatchDir, Vec<(usize, String)>)> {
        crate::output::make_dir(out)?;
        let lock = lock_dir(out)?;
        let bj = out.join("batch.json");
        let old: Option<serde_json::Value> =
            crate::error::input::read_text(&bj, crate::error::input::TOML_MAX)
                .ok()
                .and_then(|t| serde_json::from_str(&t).ok());
        let differs = old
            .as_ref()
            .and_then(|o| SAME.iter().find(|k| o[**k] != meta[**k]).map(|k| (*k, o)));
        if let Some((k, o)) = differs {
            if resume || !force {
                return Err(Error::input(format!(
                    "{}: holds another batch ({k} {} there, {} here): {}",
                    bj.display(),
                    o[k],
                    meta[k],
                    if resume {
                        "--resume continues only the same batch"
                    } else {
                        "choose another --out, or --force to replace it"
                    }
                )));
            }
        }
        if matches!(crate::output::holds(out), Holds::Run(_)) && !force {
            return Err(Error::input(format!(
                "{}: holds a run's result (summary.json): choose another --out, or --force to replace it",
                out.display()
            )));
        }
        let journal_path = out.join("runs.journal");
        let mut kept = Vec::new();
        if resume && old.is_some() {
            if let Ok(text) = crate::error::input::read_table(&out.join("runs.csv")) {
                if text.lines().next() == Some(header.as_str()) {
                    parse_runs_csv(&text).map_err(|e| {
                        Error::input(format!("{}: {e}", out.join("runs.csv").display()))
                    })?;
                    kept.extend(text.lines().skip(1).filter_map(|l| {
                        let i = l.split(',').next()?.parse().ok()?;
                        Some((i, l.to_string()))
                    }));
                }
            }
            for (i, l) in read_journal(&journal_path, &header)? {
                if !kept.iter().any(|(k, _)| *k == i) {
                    kept.push((i, l));
                }
            }
        } else {
            // a fresh batch: the previous one's results go, the summary first
            for f in ["summary.json", "runs.csv", "runs.journal", "batch.json"] {
                let p = out.join(f);
                if p.exists() {
                    std::fs::remove_file(&p).at(&p, "removing the previous batch")?;
                }
            }
            let runs = out.join("runs");
            if runs.is_dir() {
                std::fs::remove_dir_all(&runs).at(&runs, "removing the previous traces")?;
            }
        }
        write_json(&bj, meta)?;
        // the journal restarts from what is kept
        let mut text = format!("# {header}\n");
        for (_, l) in &kept {
            text.push_str(&checked(l));
            text.push('\n');
        }
        write_atomic(&journal_path, &text)?;
        let f = std::fs::OpenOptions::new()
            .append(true)
            .open(&journal_path)
            .at(&journal_path, "opening the journal")?;
        Ok((
            BatchDir {
                path: out.into(),
                header,
                journal: Mutex::new(f),
                shard: (meta["of"].as_u64().unwrap_or(1) > 1).then(|| {
                    serde_json::json!({
                        "index": meta["shard"], "of": meta["of"], "batch_runs": meta["runs"],
                        "note": "one shard of the batch: merge every shard for the batch's result",
                    })
                }),
                _lock: lock,
            },
            kept,
        ))
    }

    /// Records a finished run in the journal, durably (flushed and synced).
    pub fn record(&self, row: &RunRow) -> Result<()> {
        let line = checked(&runs_row(row)) + "\n";
        let p = self.path.join("runs.journal");
        let mut f = self.journal.lock().unwrap_or_else(|e| e.into_inner());
        f.write_all(line.as_bytes())
            .at(&p, "appending a finished run")?;
        f.sync_data().at(&p, "syncing the journal")
    }

    /// Writes `runs.csv` (rows in index order) and `summary.json` (last; `complete`: all
    /// `expected` runs are in) and, when complete, drops the journal.
    pub fn finish(
        &self,
        mut lines: Vec<(usize, String)>,
        expected: usize,
    ) -> Result<serde_json::Value> {
        lines.sort_by_key(|(i, _)| *i);
        lines.dedup_by_key(|(i, _)| *i);
        let mut csv = self.header.clone() + "\n";
        for (_, l) in &lines {
            csv.push_str(l);
            csv.push('\n');
        }
        let complete = lines.len() == expected;
        let summary = write_batch(&self.path, &csv, complete, self.shard.clone())?;
        if complete {
            let p = self.path.join("runs.journal");
            std::fs::remove_file(&p).at(&p, "removing the journal")?;
        }
        Ok(summary)
    }
}

/// Writes `runs.csv` and `summary.json` of the given rows (shard or whole batch);
/// `complete`: every run of the batch (or shard) is in it.
pub fn write_batch(
    out: &Path,
    csv: &str,
    complete: bool,
    shard: Option<serde_json::Value>,
) -> Result<serde_json::Value> {
    let records = parse_runs_csv(csv)
        .map_err(|e| Error::input(format!("{}: {e}", out.join("runs.csv").display())))?;
    let mut summary = batch_summary(&records);
    summary["criteria"] = super::criteria_counts(csv);
    summary["complete"] = complete.into();
    if let Some(sh) = shard {
        summary["shard"] = sh;
    }
    write_atomic(&out.join("runs.csv"), csv)?;
    write_json(&out.join("summary.json"), &summary)?;
    Ok(summary)
}
