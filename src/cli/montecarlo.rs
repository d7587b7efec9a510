//! `erector montecarlo SCENARIO --runs N`: a batch over the controller-model error.
use super::ContactArg;
use crate::batch;
use crate::error::Error;
use crate::output::write_json;
use crate::scenario;
use crate::sim;
use clap::Args;
use std::path::PathBuf;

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
    /// Draw Fig. 12 when done (needs --traces).
    #[arg(long)]
    pub plot: bool,
    #[arg(long)]
    pub quiet: bool,
    /// Print the batch summary as JSON.
    #[arg(long)]
    pub json: bool,
    /// Keep the runs already in DIR/runs.csv (same scenario, seed and run count) and run
    /// only the missing ones.
    #[arg(long)]
    pub resume: bool,
}

pub fn run(a: MonteCarloArgs) -> anyhow::Result<()> {
    if a.runs == 0 {
        return Err(Error::Input("--runs 0: a Monte Carlo needs at least one run".into()).into());
    }
    let sc = scenario::load(&a.scenario, &a.sets, None, a.contact.map(Into::into))?;
    let shard = a
        .shard
        .as_deref()
        .map(batch::parse_shard)
        .transpose()?
        .unwrap_or((0, 1));
    let seed = a.seed.unwrap_or(sc.seed);
    let urdf = sim::setup::resolve_urdf(&sc, &a.scenario);
    // validate once before spending cores
    sim::build(&sc, &urdf)?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(format!("{}-montecarlo", sc.name)));
    std::fs::create_dir_all(&out)?;
    let indices = batch::shard_indices(a.runs, shard);
    let jobs = super::jobs(a.jobs);
    let bar = super::progress_bar(
        a.quiet,
        indices.len() as u64,
        "{msg} [{bar:40}] {pos}/{len} runs {elapsed}",
        format!("{} Monte Carlo", sc.name),
    );
    let done = || {
        if let Some(b) = &bar {
            b.inc(1);
        }
    };
    let traces = a.traces.then(|| out.join("runs"));
    let meta = serde_json::json!({
        "scenario": sc.name, "scenario_hash": crate::scenario::scenario_hash(&sc),
        "seed": seed, "runs": a.runs, "shard": shard.0, "of": shard.1,
    });
    // --resume: the rows already written by an earlier (interrupted) run of the same batch
    let kept = if a.resume {
        resumed_rows(&out, &meta)?
    } else {
        Vec::new()
    };
    let todo: Vec<usize> = indices
        .iter()
        .copied()
        .filter(|i| !kept.iter().any(|(k, _)| k == i))
        .collect();
    crate::sim::install_interrupt_handler();
    let rows = batch::run_jobs(
        &batch::montecarlo_jobs(&sc, seed, &todo),
        &urdf,
        jobs,
        traces.as_deref(),
        &done,
    )?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    // interrupted runs are dropped: runs.csv holds only runs that finished
    let finished: Vec<batch::RunRow> = rows.into_iter().filter(|r| r.summary.complete).collect();
    let fresh = batch::runs_csv(&finished, &[]);
    let mut lines: Vec<(usize, String)> = fresh
        .lines()
        .skip(1)
        .map(|l| (l.split(',').next().unwrap().parse().unwrap(), l.to_string()))
        .collect();
    lines.extend(kept);
    lines.sort_by_key(|(i, _)| *i);
    let mut csv = fresh.lines().next().unwrap_or_default().to_string() + "\n";
    for (_, l) in &lines {
        csv.push_str(l);
        csv.push('\n');
    }
    let complete = lines.len() == indices.len();
    let summary = batch::write_batch(&out, &csv, complete)?;
    write_json(&out.join("batch.json"), &meta)?;
    if a.plot {
        crate::report::figures::batch_figures(&out)?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else if !a.quiet {
        println!(
            "{} Monte Carlo: {} runs (shard {}/{}), {} stable, {} passed; wrote {}/runs.csv and summary.json",
            sc.name,
            lines.len(),
            shard.0,
            shard.1,
            summary["stable"],
            summary["passed"],
            out.display()
        );
    }
    if !complete {
        return Err(Error::Interrupted(format!(
            "interrupted: {} of {} runs finished and are in {}/runs.csv; rerun with --resume to finish",
            lines.len(),
            indices.len(),
            out.display()
        ))
        .into());
    }
    if summary["passed"] != summary["runs"] {
        return Err(Error::RunFailed(format!(
            "{} of {} runs failed",
            lines.len() - summary["passed"].as_u64().unwrap_or(0) as usize,
            lines.len()
        ))
        .into());
    }
    Ok(())
}

/// The rows of `out/runs.csv` of an earlier run of the same batch (its `batch.json` must
/// match `meta` on scenario, seed, run count and shard), by run index.
fn resumed_rows(
    out: &std::path::Path,
    meta: &serde_json::Value,
) -> anyhow::Result<Vec<(usize, String)>> {
    if !out.join("runs.csv").exists() {
        return Ok(Vec::new());
    }
    let old: serde_json::Value = std::fs::read_to_string(out.join("batch.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .ok_or_else(|| Error::Input(format!("{}: --resume: no batch.json", out.display())))?;
    for k in ["scenario_hash", "seed", "runs", "shard", "of"] {
        if old[k] != meta[k] {
            return Err(Error::Input(format!(
                "{}: --resume: {k} {} differs from this batch's {}",
                out.display(),
                old[k],
                meta[k]
            ))
            .into());
        }
    }
    let text = std::fs::read_to_string(out.join("runs.csv"))?;
    Ok(text
        .lines()
        .skip(1)
        .filter_map(|l| {
            l.split(',')
                .next()
                .and_then(|s| s.parse().ok())
                .map(|i| (i, l.to_string()))
        })
        .collect())
}
