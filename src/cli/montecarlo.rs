//! `erector montecarlo SCENARIO --runs N`: a batch over the controller-model error.
use super::args::{help_text, OutArgs, ScenarioArgs};
use super::ContactArg;
use crate::batch;
use crate::error::Error;
use crate::sim;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug)]
#[command(
    mut_arg(
        "scenario",
        help_text("The scenario file (TOML); every run is it with its own seed")
    ),
    mut_arg(
        "out",
        help_text("Output directory (default runs/<scenario name>-montecarlo/)")
    ),
    mut_arg(
        "sets",
        help_text(
            "Override a scenario value for every run: --set ring.rot_x_rad=0.08 (repeatable)"
        )
    )
)]
pub struct MonteCarloArgs {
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
    #[command(flatten)]
    pub out: OutArgs,
    #[command(flatten)]
    pub input: ScenarioArgs,
    /// Contact model (default: the scenario's).
    #[arg(long, value_enum)]
    pub contact: Option<ContactArg>,
    /// Also write every run's trace (DIR/runs/runNNNN/trace.csv).
    #[arg(long)]
    pub traces: bool,
    /// Draw Fig. 12 when done (needs --traces).
    #[arg(long)]
    pub plot: bool,
    /// No progress bar or human summary.
    #[arg(long)]
    pub quiet: bool,
    /// Print the batch summary as JSON.
    #[arg(long)]
    pub json: bool,
    /// Keep the runs that finished in an earlier, stopped run of the same batch (same
    /// scenario, seed, run count and shard) and run only the others.
    #[arg(long)]
    pub resume: bool,
    /// Replace what DIR holds (another batch or a run's result); without it that is refused.
    #[arg(long)]
    pub force: bool,
}

/// `package_dirs`: the command line's `--package-path` roots.
pub fn run(a: MonteCarloArgs, package_dirs: &[PathBuf]) -> anyhow::Result<()> {
    super::check_runs(a.runs)?;
    super::check_jobs(a.jobs)?;
    if a.runs == 0 {
        return Err(Error::Input("--runs 0: a Monte Carlo needs at least one run".into()).into());
    }
    if a.plot && !a.traces {
        return Err(Error::Input(
            "--plot draws Fig. 12 from the runs' traces: add --traces".into(),
        )
        .into());
    }
    let (sc, urdf) = a
        .input
        .load(None, a.contact.map(Into::into), package_dirs)?;
    let shard = a
        .shard
        .as_deref()
        .map(batch::parse_shard)
        .transpose()?
        .unwrap_or((0, 1));
    let seed = a.seed.unwrap_or(sc.seed);
    // validate once before spending cores
    let built = sim::build(&sc, &urdf)?;
    if a.traces {
        super::check_trace_size(&crate::control::simulation(built))?;
    }
    let out = a.out.dir(&format!("{}-montecarlo", sc.name));
    let indices = batch::shard_indices(a.runs, shard);
    let meta = serde_json::json!({
        "kind": "montecarlo", "scenario": sc.name,
        "scenario_hash": crate::scenario::scenario_hash(&sc),
        "seed": seed, "runs": a.runs, "shard": shard.0, "of": shard.1, "traces": a.traces,
    });
    let done = super::batch_run::run(super::batch_run::BatchRun {
        out: &out,
        meta,
        header: batch::runs_header(&[]),
        list: batch::montecarlo_jobs(&sc, seed, &indices),
        urdf: &urdf,
        jobs: super::jobs(a.jobs),
        traces: a.traces,
        resume: a.resume,
        force: a.force,
        quiet: a.quiet,
        label: format!("{} Monte Carlo", sc.name),
    })?;
    let summary = &done.summary;
    if a.plot && done.present == done.expected {
        crate::figures::batch_figures(&out)?;
    }
    if a.json {
        outln!("{}", serde_json::to_string_pretty(summary)?);
    } else if !a.quiet {
        outln!(
            "{} Monte Carlo: {} runs (shard {}/{}), {} stable, {} passed; wrote {}/runs.csv and summary.json",
            sc.name,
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
    done.status(&out)
}
