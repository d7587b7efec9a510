//! `erector montecarlo` and `erector merge`.
use super::run::{load, ContactArg};
use super::InputError;
use crate::batch;
use crate::sim;
use clap::Args;
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct MonteCarloArgs {
    pub scenario: PathBuf,
    /// Number of runs (each with its own controller-model draw).
    #[arg(long)]
    pub runs: usize,
    /// Batch seed (default: the scenario's); run i uses a seed derived from it and i.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Run only shard I of K (runs with index % K == I), e.g. --shard 0/3.
    #[arg(long)]
    pub shard: Option<String>,
    /// Output directory (default results/<scenario name>-montecarlo/).
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    #[arg(long, value_enum)]
    pub contact: Option<ContactArg>,
    /// Also write every run's trace (DIR/runs/runNNNN/trace.csv).
    #[arg(long)]
    pub traces: bool,
    #[arg(long)]
    pub quiet: bool,
}

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// Shard output directories.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Where the merged result goes.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn parse_shard(s: &str) -> Result<(usize, usize), InputError> {
    let bad = || InputError(format!("--shard {s}: expected I/K with 0 <= I < K"));
    let (i, k) = s.split_once('/').ok_or_else(bad)?;
    let (i, k): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        k.trim().parse().map_err(|_| bad())?,
    );
    if k == 0 || i >= k {
        return Err(bad());
    }
    Ok((i, k))
}

fn write_atomic(path: &Path, text: &str) -> std::io::Result<()> {
    let tmp = path.with_extension("partial");
    std::fs::write(&tmp, text)?;
    std::fs::rename(tmp, path)
}

/// Writes `runs.csv` and `summary.json` of the given rows (shard or whole batch).
fn write_batch(out: &Path, csv: &str) -> anyhow::Result<serde_json::Value> {
    let records = batch::parse_runs_csv(csv)?;
    let summary = batch::batch_summary(&records);
    write_atomic(&out.join("runs.csv"), csv)?;
    write_atomic(
        &out.join("summary.json"),
        &(serde_json::to_string_pretty(&summary)? + "\n"),
    )?;
    Ok(summary)
}

pub fn montecarlo(a: MonteCarloArgs) -> anyhow::Result<()> {
    if a.runs == 0 {
        return Err(InputError("--runs 0: a Monte Carlo needs at least one run".into()).into());
    }
    let sc = load(&a.scenario, &a.sets, None, a.contact)?;
    let shard = a
        .shard
        .as_deref()
        .map(parse_shard)
        .transpose()?
        .unwrap_or((0, 1));
    let seed = a.seed.unwrap_or(sc.seed);
    let urdf = sim::setup::resolve_urdf(&sc, &a.scenario);
    // validate once before spending cores
    sim::build(&sc, &urdf).map_err(|e| InputError(e.to_string()))?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(format!("{}-montecarlo", sc.name)));
    std::fs::create_dir_all(&out)?;
    let indices = batch::shard_indices(a.runs, shard);
    let jobs = a.jobs.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    let bar = (!a.quiet && std::io::IsTerminal::is_terminal(&std::io::stderr())).then(|| {
        let b = indicatif::ProgressBar::new(indices.len() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} runs {elapsed}")
                .unwrap(),
        );
        b.set_message(format!("{} Monte Carlo", sc.name));
        b
    });
    let done = || {
        if let Some(b) = &bar {
            b.inc(1);
        }
    };
    let traces = a.traces.then(|| out.join("runs"));
    let rows = batch::montecarlo(&sc, &urdf, seed, &indices, jobs, traces.as_deref(), &done)?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let summary = write_batch(&out, &batch::runs_csv(&rows))?;
    let meta = serde_json::json!({
        "scenario": sc.name, "scenario_hash": crate::scenario::scenario_hash(&sc),
        "seed": seed, "runs": a.runs, "shard": shard.0, "of": shard.1,
    });
    write_atomic(
        &out.join("batch.json"),
        &(serde_json::to_string_pretty(&meta)? + "\n"),
    )?;
    if !a.quiet {
        println!(
            "{} Monte Carlo: {} runs (shard {}/{}), {} stable, {} passed; wrote {}/runs.csv and summary.json",
            sc.name,
            rows.len(),
            shard.0,
            shard.1,
            summary["stable"],
            summary["passed"],
            out.display()
        );
    }
    if summary["passed"] != summary["runs"] {
        return Err(super::RunFailed(format!(
            "{} of {} runs failed",
            rows.len() - summary["passed"].as_u64().unwrap_or(0) as usize,
            rows.len()
        ))
        .into());
    }
    Ok(())
}

pub fn merge(a: MergeArgs) -> anyhow::Result<()> {
    let mut header: Option<String> = None;
    let mut lines: Vec<(usize, String)> = Vec::new();
    let mut meta: Option<serde_json::Value> = None;
    for d in &a.dirs {
        let p = d.join("runs.csv");
        let text = std::fs::read_to_string(&p)
            .map_err(|e| InputError(format!("{}: cannot read: {e}", p.display())))?;
        let m: serde_json::Value = std::fs::read_to_string(d.join("batch.json"))
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .ok_or_else(|| {
                InputError(format!(
                    "{}: no batch.json: not a montecarlo output",
                    d.display()
                ))
            })?;
        if let Some(prev) = &meta {
            for k in ["scenario_hash", "seed", "runs"] {
                if prev[k] != m[k] {
                    return Err(InputError(format!(
                        "{}: {k} {} differs from the first shard's {}",
                        d.display(),
                        m[k],
                        prev[k]
                    ))
                    .into());
                }
            }
        }
        meta.get_or_insert(m);
        let mut it = text.lines();
        let h = it.next().unwrap_or_default().to_string();
        if header.get_or_insert(h.clone()) != &h {
            return Err(InputError(format!(
                "{}: its columns differ from the first shard's",
                p.display()
            ))
            .into());
        }
        for l in it {
            let idx: usize = l
                .split(',')
                .next()
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| InputError(format!("{}: bad row '{l}'", p.display())))?;
            lines.push((idx, l.to_string()));
        }
    }
    lines.sort_by_key(|(i, _)| *i);
    if let Some(w) = lines.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(InputError(format!("run {} appears in two shards", w[0].0)).into());
    }
    let mut csv = header.unwrap_or_default();
    csv.push('\n');
    for (_, l) in &lines {
        csv.push_str(l);
        csv.push('\n');
    }
    std::fs::create_dir_all(&a.out)?;
    let summary = write_batch(&a.out, &csv)?;
    let mut m = meta.unwrap_or_default();
    m["shard"] = 0.into();
    m["of"] = 1.into();
    write_atomic(
        &a.out.join("batch.json"),
        &(serde_json::to_string_pretty(&m)? + "\n"),
    )?;
    let expected = m["runs"].as_u64().unwrap_or(0) as usize;
    println!(
        "merged {} runs ({} expected) from {} shards into {}",
        lines.len(),
        expected,
        a.dirs.len(),
        a.out.display()
    );
    if lines.len() != expected {
        eprintln!(
            "warning: {} of {} runs present: shards are missing",
            lines.len(),
            expected
        );
    }
    let _ = summary;
    Ok(())
}
