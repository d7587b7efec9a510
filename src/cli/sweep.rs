//! `erector sweep SWEEPFILE`: scenario keys varied over lists, grids or a Latin hypercube.
use super::args::{help_text, OutArgs, SetArgs};
use crate::batch;
use crate::error::Error;
use crate::sim;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug)]
#[command(
    mut_arg("out", help_text("Output directory (default runs/<sweep name>/)")),
    mut_arg(
        "sets",
        help_text(concat!(
            "Override a base-scenario value for every point: --set sim.t_end_s=20 (repeatable; ",
            "applied after the file's own `set`, before the parameters)"
        ))
    )
)]
pub struct SweepArgs {
    /// The sweep file (TOML: base scenario, parameters; format in the README, Sweeps).
    pub sweep: PathBuf,
    #[command(flatten)]
    pub set: SetArgs,
    /// Worker threads (default: the machine's cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Run only shard I of K (runs with index % K == I).
    #[arg(long)]
    pub shard: Option<String>,
    #[command(flatten)]
    pub out: OutArgs,
    /// No progress bar or human summary.
    #[arg(long)]
    pub quiet: bool,
    /// Print the batch summary as JSON.
    #[arg(long)]
    pub json: bool,
    /// Draw the pass/fail map when done.
    #[arg(long)]
    pub plot: bool,
    /// Keep the runs that finished in an earlier, stopped run of the same sweep and run only
    /// the others.
    #[arg(long)]
    pub resume: bool,
    /// Replace what DIR holds (another batch or a run's result); without it that is refused.
    #[arg(long)]
    pub force: bool,
}

/// `package_dirs`: the command line's `--package-path` roots.
pub fn run(a: SweepArgs, package_dirs: &[PathBuf]) -> anyhow::Result<()> {
    super::check_jobs(a.jobs)?;
    let (sw, pts, urdf, mut all) = batch::sweep::jobs(&a.sweep, &a.set.sets)?;
    super::search_also(&mut all, package_dirs);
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
    let out = a.out.dir(&sw.name);
    // the batch is its points' scenarios: a change to the base file or a --set is a new batch
    let mut hashes = String::new();
    for j in &all {
        hashes.push_str(&crate::scenario::scenario_hash(&j.scenario));
    }
    let meta = serde_json::json!({
        "kind": "sweep", "sweep": sw.name,
        "scenario_hash": format!("{:016x}", crate::scenario::fnv64(&hashes)),
        "seed": sw.seed, "runs": all.len(), "points": pts.points.len(), "runs_per_point": sw.runs_per_point,
        "params": pts.keys, "shard": shard.0, "of": shard.1, "traces": false,
    });
    let done = super::batch_run::run(super::batch_run::BatchRun {
        out: &out,
        meta,
        header: batch::runs_header(&pts.keys),
        list,
        urdf: &urdf,
        jobs: super::jobs(a.jobs),
        traces: false,
        resume: a.resume,
        force: a.force,
        quiet: a.quiet,
        label: format!("{} sweep", sw.name),
    })?;
    let summary = &done.summary;
    if a.plot && done.present == done.expected {
        crate::figures::sweep_figures(&out)?;
    }
    if a.json {
        outln!("{}", serde_json::to_string_pretty(summary)?);
    } else if !a.quiet {
        outln!(
            "{} sweep: {} points x {} runs ({} in shard {}/{}), {} stable, {} passed; wrote {}/runs.csv and summary.json",
            sw.name,
            pts.points.len(),
            sw.runs_per_point,
            done.present,
            shard.0,
            shard.1,
            summary["stable"],
            summary["passed"],
            out.display()
        );
        for f in super::batch_run::failing_counts(summary) {
            outln!("  failed: {f} runs");
        }
    }
    // exit 1 when a point failed, as every command: the runs are all written, and a script
    // that maps failures accepts 1 (results/regenerate_all.sh)
    done.status(&out)
}
