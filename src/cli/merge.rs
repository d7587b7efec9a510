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

/// A shard as read: its `batch.json`, the header and rows of its `runs.csv`.
struct Shard {
    dir: PathBuf,
    meta: serde_json::Value,
    header: String,
    rows: Vec<(usize, String)>,
}

fn input(msg: String) -> anyhow::Error {
    Error::Input(msg).into()
}

/// Reads and checks one shard directory: a finished batch, its rows strict and its own.
fn read_shard(d: &Path) -> anyhow::Result<Shard> {
    let bj = d.join("batch.json");
    let text = std::fs::read_to_string(&bj)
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
    let p = d.join("runs.csv");
    let text = std::fs::read_to_string(&p)
        .map_err(|e| input(format!("{}: {e}: the shard has not finished", p.display())))?;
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
    let want = batch::shard_indices(runs as usize, (shard as usize, of as usize)).len();
    if rows.len() != want {
        return Err(input(format!(
            "{}: {} of the shard's {want} runs: it was stopped; finish it with --resume first",
            p.display(),
            rows.len()
        )));
    }
    Ok(Shard {
        dir: d.into(),
        meta,
        header,
        rows,
    })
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
        if s.header != first.header {
            return Err(input(format!(
                "{}: line 1: its columns differ from {}'s",
                s.dir.join("runs.csv").display(),
                first.dir.join("runs.csv").display()
            )));
        }
    }
    let of = first.meta["of"].as_u64().unwrap_or(1);
    let mut by_shard: Vec<Option<&Path>> = vec![None; of as usize];
    for s in &shards {
        let k = s.meta["shard"].as_u64().unwrap_or(0) as usize;
        if let Some(prev) = by_shard[k].replace(&s.dir) {
            return Err(input(format!(
                "{} and {}: both are shard {k}/{of}",
                prev.display(),
                s.dir.display()
            )));
        }
    }
    let missing: Vec<String> = (0..of as usize)
        .filter(|k| by_shard[*k].is_none())
        .map(|k| format!("{k}/{of}"))
        .collect();
    if !missing.is_empty() {
        return Err(input(format!(
            "shards {} are missing: merge needs every shard of the batch",
            missing.join(", ")
        )));
    }
    let mut meta = first.meta.clone();
    meta["shard"] = 0.into();
    meta["of"] = 1.into();
    let expected = meta["runs"].as_u64().unwrap_or(0) as usize;
    let (store, _) = BatchDir::open(&a.out, &meta, first.header.clone(), false, a.force)?;
    let lines: Vec<(usize, String)> = shards.iter().flat_map(|s| s.rows.clone()).collect();
    let n = lines.len();
    let summary = store.finish(lines, expected)?;
    println!(
        "merged {n} runs from {} shards into {}",
        shards.len(),
        a.out.display()
    );
    // the exit status the unsharded batch would have had
    super::batch_run::status_of(&summary, &a.out)
}
