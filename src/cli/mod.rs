//! Command-line interface: one small module a command, each `pub fn run(args) -> Result<()>`;
//! only `main` turns errors into exit codes (0 ok, 1 a run failed or diverged, 2 bad input).
pub mod batch;
pub mod bench;
pub mod compare;
pub mod model;
pub mod replay;
pub mod run;

use clap::{Parser, Subcommand};

/// A bad-input error: exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct InputError(pub String);

#[derive(Parser, Debug)]
#[command(
    name = "erector",
    version,
    about = "Co-simulation of a shield-TBM segment erector under hybrid position/force/impedance control"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Inspect or validate a robot URDF (the controller's model of it).
    #[command(subcommand)]
    Model(model::ModelCmd),
    /// Run one placement: writes DIR/trace.csv and DIR/summary.json.
    ///
    /// Example: erector run scenarios/paper.toml --contact analytic --set ring.rot_x_rad=0.08
    Run(run::RunArgs),
    /// Monte Carlo over the controller-model error (paper Fig. 12): DIR/runs.csv, summary.json.
    ///
    /// Example: erector montecarlo scenarios/paper.toml --runs 50 --jobs 2 --out results/montecarlo
    Montecarlo(batch::MonteCarloArgs),
    /// Merge shard outputs (montecarlo --shard I/K) into one result, identical to the unsharded run.
    ///
    /// Example: erector merge out/s0 out/s1 out/s2 --out out/all
    Merge(batch::MergeArgs),
    /// The same scenario and seed in engine and analytic contact, side by side.
    ///
    /// Example: erector compare scenarios/paper.toml --out results/compare
    Compare(compare::CompareArgs),
    /// Sweep scenario keys (lists, grids, Latin hypercube), optionally Monte Carlo per point.
    ///
    /// Example: erector sweep scenarios/sweep_misalignment_slot.toml --jobs 2
    Sweep(batch::SweepArgs),
    /// Measure the costs: model terms, controller update, plant step, full loop, Monte Carlo.
    ///
    /// Example: erector bench --json
    Bench(bench::BenchArgs),
    /// Draw the paper's figures (SVG and PNG) from a run, a Monte Carlo batch or a comparison.
    ///
    /// Example: erector plot results/paper
    Plot { dir: std::path::PathBuf },
    /// A Rerun recording (.rrd) of a finished run or compare: the 3D scene, forces and curves
    /// on one timeline (needs the `rerun` feature); `--stills OUTDIR`: PNG stills instead.
    ///
    /// Example: erector replay results/paper -o paper.rrd
    Replay(replay::ReplayArgs),
    /// Validate a scenario and its URDF without running (exit 0 or 2).
    ///
    /// Example: erector check scenarios/paper.toml
    Check {
        scenario: std::path::PathBuf,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
    },
}

pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Model(c) => model::run(c),
        Command::Run(a) => run::run(a),
        Command::Montecarlo(a) => batch::montecarlo(a),
        Command::Merge(a) => batch::merge(a),
        Command::Compare(a) => compare::run(a),
        Command::Sweep(a) => batch::sweep(a),
        Command::Bench(a) => bench::run(a),
        Command::Replay(a) => replay::run(a),
        Command::Check { scenario, sets } => {
            let text = std::fs::read_to_string(&scenario).map_err(|e| {
                InputError(format!("{}: cannot read the file: {e}", scenario.display()))
            })?;
            if text
                .lines()
                .any(|l| l.trim_start().starts_with("[[param]]"))
            {
                let (sw, pts, urdf, jobs) = batch::sweep_jobs(&scenario)?;
                for j in &jobs {
                    crate::sim::build(&j.scenario, &urdf).map_err(|e| {
                        InputError(format!("{}: point {}: {e}", scenario.display(), j.index))
                    })?;
                }
                println!(
                    "{}: ok, sweep '{}', {} points x {} runs over {}",
                    scenario.display(),
                    sw.name,
                    pts.points.len(),
                    sw.runs_per_point,
                    pts.keys.join(", ")
                );
                return Ok(());
            }
            let sc = run::load(&scenario, &sets, None, None)?;
            let urdf = crate::sim::setup::resolve_urdf(&sc, &scenario);
            let b = crate::sim::build(&sc, &urdf).map_err(|e| InputError(e.to_string()))?;
            println!(
                "{}: ok, scenario '{}', {} contact, {} acting cylinders of {}, URDF {}",
                scenario.display(),
                sc.name,
                if sc.contact == crate::scenario::ContactMode::Engine {
                    "engine"
                } else {
                    "analytic"
                },
                b.env.acting.len(),
                b.env.tips.len(),
                urdf.display()
            );
            Ok(())
        }
        Command::Plot { dir } => {
            let figs =
                crate::report::plot::plot_dir(&dir).map_err(|e| InputError(format!("{e:#}")))?;
            println!(
                "wrote {} in {} (.svg and .png)",
                figs.join(", "),
                dir.display()
            );
            Ok(())
        }
    }
}

/// Parses `v,v,...` into numbers.
pub fn parse_list(s: &str) -> Result<Vec<f64>, String> {
    s.split(',')
        .map(|t| {
            t.trim()
                .parse::<f64>()
                .map_err(|_| format!("'{t}' is not a number"))
        })
        .collect()
}

/// A run that completed but failed its criteria or diverged: exit code 1.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct RunFailed(pub String);
