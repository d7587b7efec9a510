//! Command-line interface: one small module a command, each `pub fn run(args) -> Result<()>`;
//! only `main` turns errors into exit codes (0 ok, 1 a run failed or diverged, 2 bad input).
pub mod batch;
pub mod model;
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
}

pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Model(c) => model::run(c),
        Command::Run(a) => run::run(a),
        Command::Montecarlo(a) => batch::montecarlo(a),
        Command::Merge(a) => batch::merge(a),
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
