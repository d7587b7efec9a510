//! `erector merge DIR... --out DIR`: joins shard outputs into the unsharded result.
use crate::batch::{self, store::BatchDir};
use crate::error::Error;
use clap::Args;
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// Shard output directories (every shard of one batch, each complete).
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Where the merged result goes (not one of the shards).
    #[arg(long)]
    pub out: PathBuf,
    /// Replace what --out holds (another batch or a run's result).
    #[arg(long)]
    pub force: bool,
}

/// A shard as read: its `batch.json`, its index and count, and, when it has finished, the
/// header and rows of its `runs.csv` (`Err`: why it has not, naming the file).
struct Shard {
    dir: PathBuf,
    meta: serde_json::Value,
    index: usize,
    of: usize,
    rows: std::result::Result<(String, Vec<(usize, String)>), String>,
}

fn input(msg: String) -> anyhow::Error {
    Error::Input(msg).into()
}

/// Reads one shard directory: its `batch.json` (refused when it is not one), then its
/// `runs.csv`, which must hold exactly the shard's own runs.
fn read_shard(d: &Path) -> anyhow::Result<Shard> {
    let bj = d.join("batch.json");
    let text = crate::error::input::read_text(&bj, crate::error::input::TOML_MAX)
        .map_err(|e| input(format!("{}: {e}: not a batch output", bj.display())))?;
    let meta: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| input(format!("{}: not a batch description: {e}", bj.display())))?;
    let (Some(shard), Some(of), Some(runs)) = (
        meta["shard"].as_u64(),
        meta["of"].as_u64(),
        meta["runs"].as_u64(),
    ) else {
        return Err(input(format!("{}: no shard, of or runs", bj.display())));
    };
    if of == 0 || shard >= of {
        return Err(input(format!("{}: shard {shard} of {of}", bj.display())));
    }
    let p = d.join("runs.csv");
    let rows = match crate::error::input::read_table(&p) {
        // killed, or not started: only batch.json and the journal are there
        Err(e) => Err(format!(
            "{}: {e}: shard {shard}/{of} has not finished",
            p.display()
        )),
        Ok(text) => {
            let records =
                batch::parse_runs_csv(&text).map_err(|e| input(format!("{}: {e}", p.display())))?;
            let header = text.lines().next().unwrap_or_default().to_string();
            let rows: Vec<(usize, String)> = records
                .iter()
                .zip(text.lines().skip(1))
                .map(|(r, l)| (r.0, l.to_string()))
                .collect();
            if let Some((i, _)) = rows
                .iter()
                .find(|(i, _)| *i as u64 % of != shard || *i as u64 >= runs)
            {
                return Err(input(format!(
                    "{}: run {i} is not one of shard {shard}/{of} of {runs} runs",
                    p.display()
                )));
            }
            check_rows(&p, &meta, &text)?;
            let want = batch::shard_indices(runs as usize, (shard as usize, of as usize)).len();
            if rows.len() == want {
                Ok((header, rows))
            } else {
                // stopped by a signal: the finished runs are written, the others are not
                Err(format!(
                    "{}: {} of the {want} runs of shard {shard}/{of}: it was stopped",
                    p.display(),
                    rows.len()
                ))
            }
        }
    };
    Ok(Shard {
        dir: d.into(),
        meta,
        index: shard as usize,
        of: of as usize,
        rows,
    })
}

/// What a shard's row claims is checked where it can be recomputed (issue 31): a Monte
/// Carlo run's seed from the batch's seed and the index (`pass` against the `failed`
/// criteria is `parse_runs_csv`'s). A hand-edited row is refused naming the file, the line
/// and the column.
fn check_rows(p: &Path, meta: &serde_json::Value, text: &str) -> anyhow::Result<()> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n);
    let Some(cs) = col("seed") else {
        return Ok(()); // no seed column: nothing here to recompute
    };
    let batch_seed = meta["seed"]
        .as_u64()
        .filter(|_| meta["kind"] == "montecarlo");
    for (k, l) in lines.enumerate() {
        let f: Vec<&str> = l.split(',').collect();
        let at = |c: &str, why: String| {
            input(format!(
                "{}: line {}: column {c}: {why}",
                p.display(),
                k + 2
            ))
        };
        let index: usize = f[0].parse().unwrap_or_default();
        if let Some(seed) = batch_seed {
            let want = batch::run_seed(seed, index);
            if f[cs] != want.to_string() {
                return Err(at(
                    "seed",
                    format!(
                        "{} where run {index} of a batch seeded {seed} has {want}",
                        f[cs]
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// A list of shards in words: "shard 1/4" or "shards 1/4, 3/4".
fn shards_named(ks: &[usize], of: usize) -> String {
    let list: Vec<String> = ks.iter().map(|k| format!("{k}/{of}")).collect();
    format!(
        "shard{} {}",
        if ks.len() == 1 { "" } else { "s" },
        list.join(", ")
    )
}

/// Whether two paths name the same directory (the second may not exist yet).
fn same_dir(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

pub fn run(a: MergeArgs) -> anyhow::Result<()> {
    if let Some(d) = a.dirs.iter().find(|d| same_dir(d, &a.out)) {
        return Err(input(format!(
            "{}: --out is one of the shards being merged: choose another directory",
            d.display()
        )));
    }
    let shards = a
        .dirs
        .iter()
        .map(|d| read_shard(d))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let first = &shards[0];
    for s in &shards[1..] {
        for k in ["kind", "scenario_hash", "seed", "runs", "of"] {
            if s.meta[k] != first.meta[k] {
                return Err(input(format!(
                    "{}: {k} {} where {} has {}: not shards of one batch",
                    s.dir.join("batch.json").display(),
                    s.meta[k],
                    first.dir.join("batch.json").display(),
                    first.meta[k]
                )));
            }
        }
    }
    let of = first.of;
    let mut by_shard: Vec<Option<&Path>> = vec![None; of];
    for s in &shards {
        if let Some(prev) = by_shard[s.index].replace(&s.dir) {
            return Err(input(if same_dir(prev, &s.dir) {
                format!(
                    "{}: given twice (shard {}/{of}): give each shard once",
                    s.dir.display(),
                    s.index
                )
            } else {
                format!(
                    "{} and {}: both are shard {}/{of}: give each shard once",
                    prev.display(),
                    s.dir.display(),
                    s.index
                )
            }));
        }
    }
    // every shard that is not there or not finished, in one message
    let missing: Vec<usize> = (0..of).filter(|k| by_shard[*k].is_none()).collect();
    let mut problems: Vec<String> = shards
        .iter()
        .filter_map(|s| s.rows.as_ref().err().cloned())
        .collect();
    if !problems.is_empty() {
        problems.push("finish each with --resume, then merge".into());
    }
    if !missing.is_empty() {
        problems.insert(
            0,
            format!(
                "{} {} missing (not among the {} given): merge needs every shard of the batch",
                shards_named(&missing, of),
                if missing.len() == 1 { "is" } else { "are" },
                shards.len()
            ),
        );
    }
    if !problems.is_empty() {
        return Err(input(problems.join("; ")));
    }
    let rows: Vec<&(String, Vec<(usize, String)>)> =
        shards.iter().filter_map(|s| s.rows.as_ref().ok()).collect();
    let header = &rows[0].0;
    if let Some(s) = shards
        .iter()
        .zip(&rows)
        .find(|(_, r)| &r.0 != header)
        .map(|(s, _)| s)
    {
        return Err(input(format!(
            "{}: line 1: its columns differ from {}'s",
            s.dir.join("runs.csv").display(),
            first.dir.join("runs.csv").display()
        )));
    }
    let mut meta = first.meta.clone();
    meta["shard"] = 0.into();
    meta["of"] = 1.into();
    let expected = meta["runs"].as_u64().unwrap_or(0) as usize;
    let (store, _) = BatchDir::open(&a.out, &meta, header.clone(), false, a.force)?;
    let lines: Vec<(usize, String)> = rows.iter().flat_map(|r| r.1.clone()).collect();
    let n = lines.len();
    let summary = store.finish(lines, expected)?;
    outln!(
        "merged {n} runs from {} shards into {}",
        shards.len(),
        a.out.display()
    );
    // the exit status the unsharded batch would have had
    super::batch_run::status_of(&summary, &a.out)
}
