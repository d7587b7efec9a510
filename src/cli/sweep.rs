//! `erector sweep SWEEPFILE`: scenario keys varied over lists, grids or a Latin hypercube.
use crate::batch;
use crate::error::Error;
use crate::output::write_json;
use crate::sim;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct SweepArgs {
    /// The sweep file (TOML: base scenario, parameters).
    pub sweep: PathBuf,
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Run only shard I of K (runs with index % K == I).
    #[arg(long)]
    pub shard: Option<String>,
    /// Output directory (default results/<sweep name>/).
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[arg(long)]
    pub quiet: bool,
    /// Print the batch summary as JSON.
    #[arg(long)]
    pub json: bool,
    /// Draw the pass/fail map when done.
    #[arg(long)]
    pub plot: bool,
}

pub fn run(a: SweepArgs) -> anyhow::Result<()> {
    let (sw, pts, urdf, all) = batch::sweep::jobs(&a.sweep)?;
    // validate the geometry of every point before spending cores
    for j in &all {
        sim::build(&j.scenario, &urdf)
            .map_err(|e| Error::Input(format!("{}: point {}: {e}", a.sweep.display(), j.index)))?;
    }
    let shard = a
        .shard
        .as_deref()
        .map(batch::parse_shard)
        .transpose()?
        .unwrap_or((0, 1));
    let list: Vec<batch::Job> = all
        .iter()
        .filter(|j| j.index % shard.1 == shard.0)
        .cloned()
        .collect();
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(&sw.name));
    std::fs::create_dir_all(&out)?;
    let jobs = super::jobs(a.jobs);
    let bar = (!a.quiet && std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .then(|| indicatif::ProgressBar::new(list.len() as u64));
    let done = || {
        if let Some(b) = &bar {
            b.inc(1);
        }
    };
    let rows = batch::run_jobs(&list, &urdf, jobs, None, &done)?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let summary = batch::write_batch(
        &out,
        &batch::runs_csv(&rows, &pts.keys),
        rows.iter().all(|r| r.summary.complete),
    )?;
    let meta = serde_json::json!({
        "kind": "sweep", "sweep": sw.name, "scenario_hash": format!("{:016x}", crate::scenario::fnv64(&std::fs::read_to_string(&a.sweep)?)),
        "seed": sw.seed, "runs": all.len(), "points": pts.points.len(), "runs_per_point": sw.runs_per_point,
        "params": pts.keys, "shard": shard.0, "of": shard.1,
    });
    write_json(&out.join("batch.json"), &meta)?;
    if a.plot {
        crate::report::figures::sweep_figures(&out)?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else if !a.quiet {
        println!(
            "{} sweep: {} points x {} runs, {} stable, {} passed; wrote {}/runs.csv and summary.json",
            sw.name,
            pts.points.len(),
            sw.runs_per_point,
            summary["stable"],
            summary["passed"],
            out.display()
        );
    }
    Ok(())
}
