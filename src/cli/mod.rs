//! Command-line interface: one small module a command, each `pub fn run(args, package_dirs)
//! -> Result<()>` (`package_dirs`: the global `--package-path`, checked, passed down to what
//! loads a robot); the options several commands share are declared once in [`args`]. Only
//! `main` turns errors into exit codes ([`crate::error`]). Standard output is written
//! through `outln!` ([`out`]), never `println!`: a closed pipe stops quietly.

/// `println!` through [`out::line`]: a closed stdout is a quiet stop (exit 141), not a panic.
macro_rules! outln {
    ($($t:tt)*) => {
        $crate::cli::out::line(format_args!($($t)*))
    };
}

pub mod args;
pub mod batch_run;
pub mod bench;
pub mod check;
pub mod compare;
pub mod merge;
pub mod model;
pub mod montecarlo;
pub mod out;
pub mod replay;
pub mod ring;
pub mod run;
pub mod signals;
pub mod sweep;

use crate::error::Error;
use crate::scenario::ContactMode;
use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(
    name = "erector",
    version,
    about = "Co-simulation of a shield-TBM segment erector under hybrid position/force/impedance control"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
    /// A directory holding the URDF's `package://NAME/...` packages (NAME a directory in
    /// it), searched after a scenario's `robot.package_paths` and before ROS_PACKAGE_PATH
    /// (repeatable; any command that loads a robot).
    #[arg(long = "package-path", global = true, value_name = "DIR")]
    pub package_path: Vec<PathBuf>,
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
    /// Example: erector montecarlo scenarios/paper.toml --runs 50 --jobs 2 --out runs/mc
    Montecarlo(montecarlo::MonteCarloArgs),
    /// Merge shard outputs (montecarlo --shard I/K) into one result, identical to the unsharded run.
    ///
    /// Example: erector merge out/s0 out/s1 out/s2 --out out/all
    Merge(merge::MergeArgs),
    /// The same scenario and seed in engine and analytic contact, side by side.
    ///
    /// Example: erector compare scenarios/paper.toml --out runs/compare
    Compare(compare::CompareArgs),
    /// Sweep scenario keys (lists, grids, Latin hypercube), optionally Monte Carlo per point.
    ///
    /// Example: erector sweep scenarios/sweep_misalignment_slot.toml --jobs 2
    Sweep(sweep::SweepArgs),
    /// Measure the costs: model terms, controller update, plant step, full loop, Monte Carlo.
    ///
    /// Example: erector bench --json
    Bench(bench::BenchArgs),
    /// Draw the paper's figures (SVG and PNG) from a run, a Monte Carlo batch or a comparison.
    ///
    /// Example: erector plot runs/paper (after `erector run scenarios/paper.toml`)
    Plot {
        /// A finished run, Monte Carlo (with --traces), comparison or sweep directory.
        dir: PathBuf,
    },
    /// A Rerun recording (.rrd) of a finished run or compare: the 3D scene, forces and curves
    /// on one timeline (needs the `rerun` feature); `--stills OUTDIR`: PNG stills instead.
    ///
    /// Example: erector replay runs/paper -o paper.rrd
    Replay(replay::ReplayArgs),
    /// Build a whole ring: every segment from the feeder to its slot, the key last, with its
    /// quality and cycle time; `--runs N`: a Monte Carlo of rings.
    ///
    /// Example: erector ring scenarios/ring.toml --out runs/ring
    Ring(ring::RingArgs),
    /// Validate a scenario and its URDF without running (exit 0 or 2).
    ///
    /// Example: erector check scenarios/paper.toml
    Check(check::CheckArgs),
}

pub fn run(cli: Cli) -> anyhow::Result<()> {
    let dirs = package_dirs(&cli.package_path)?;
    let dirs = dirs.as_slice();
    match cli.command {
        Command::Model(c) => model::run(c, dirs),
        Command::Run(a) => run::run(a, dirs),
        Command::Montecarlo(a) => montecarlo::run(a, dirs),
        Command::Merge(a) => merge::run(a),
        Command::Compare(a) => compare::run(a, dirs),
        Command::Sweep(a) => sweep::run(a, dirs),
        Command::Bench(a) => bench::run(a, dirs),
        Command::Replay(a) => replay::run(a, dirs),
        Command::Check(a) => check::run(a, dirs),
        Command::Ring(a) => ring::run(a, dirs),
        Command::Plot { dir } => {
            // what the figures read is input (exit 2); a figure that cannot be written is I/O
            let figs = crate::figures::plot_dir(&dir, dirs).map_err(|e| {
                let input = |e: anyhow::Error| Error::Input(format!("{e:#}"));
                e.downcast::<Error>().unwrap_or_else(input)
            })?;
            outln!(
                "wrote {} in {} (.svg and .png)",
                figs.join(", "),
                dir.display()
            );
            Ok(())
        }
    }
}

/// The `--package-path` directories, made absolute (so that a run's scenario copy names
/// them from its own directory): every command that loads a robot is given them.
fn package_dirs(given: &[PathBuf]) -> crate::error::Result<Vec<PathBuf>> {
    let mut dirs = Vec::new();
    for d in given {
        let abs = std::fs::canonicalize(d).ok().filter(|p| p.is_dir());
        dirs.push(abs.ok_or_else(|| {
            Error::Input(format!("--package-path {}: not a directory", d.display()))
        })?);
    }
    Ok(dirs)
}

/// Every job's scenario searching `package_dirs` after its own package paths (the jobs of a
/// sweep file, which loads its scenarios itself).
pub fn search_also(jobs: &mut [crate::batch::Job], package_dirs: &[PathBuf]) {
    for j in jobs {
        j.scenario.robot.extra_package_dirs = package_dirs.to_vec();
    }
}

/// The `--contact` choice.
#[derive(clap::ValueEnum, Debug, Clone, Copy)]
pub enum ContactArg {
    Engine,
    Analytic,
}

impl From<ContactArg> for ContactMode {
    fn from(c: ContactArg) -> ContactMode {
        match c {
            ContactArg::Engine => ContactMode::Engine,
            ContactArg::Analytic => ContactMode::Analytic,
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

/// A progress bar on stderr when it is a terminal and not `quiet`.
pub fn progress_bar(
    quiet: bool,
    len: u64,
    template: &str,
    msg: String,
) -> Option<indicatif::ProgressBar> {
    (!quiet && std::io::IsTerminal::is_terminal(&std::io::stderr())).then(|| {
        let b = indicatif::ProgressBar::new(len);
        // `{bar}` becomes the terminal-wide bar, on stderr: coloured unless NO_COLOR
        let bar = if color(true) {
            "{wide_bar:.cyan/blue}"
        } else {
            "{wide_bar}"
        };
        let t = template.replace("{bar}", bar);
        b.set_style(
            indicatif::ProgressStyle::with_template(&t)
                .unwrap()
                .progress_chars("=> "),
        );
        b.set_message(msg);
        b
    })
}

/// Whether to colour output: stdout (or stderr, `err`) is a terminal and `NO_COLOR` is
/// unset or empty (no-color.org).
pub fn color(err: bool) -> bool {
    let tty = if err {
        std::io::IsTerminal::is_terminal(&std::io::stderr())
    } else {
        std::io::IsTerminal::is_terminal(&std::io::stdout())
    };
    tty && std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty())
}

/// `PASS` in green or `FAIL` in red (plain without colour).
pub fn verdict_word(pass: bool) -> String {
    let (w, code) = if pass { ("PASS", "32") } else { ("FAIL", "31") };
    if color(false) {
        format!("\x1b[1;{code}m{w}\x1b[0m")
    } else {
        w.into()
    }
}

/// The most worker threads `--jobs` takes (issue 31): far above any machine's useful
/// parallelism for CPU-bound runs, and quick to spawn (thousands of threads take
/// minutes). Checked before anything is read or any thread is spawned.
pub const MAX_JOBS: usize = 1024;

/// The most runs `--runs` takes (a Monte Carlo's runs, a ring Monte Carlo's rings): each
/// job holds its scenario, so a count must fit in memory; larger studies are sharded
/// batches merged (`--shard`, `merge`).
pub const MAX_RUNS: usize = 100_000;

/// `--jobs` within 1..=[`MAX_JOBS`] (0, as before, means one thread); exit 2 naming the flag.
pub fn check_jobs(j: Option<usize>) -> Result<(), Error> {
    match j {
        Some(n) if n > MAX_JOBS => Err(Error::Input(format!(
            "--jobs {n}: must be at most {MAX_JOBS} worker threads"
        ))),
        _ => Ok(()),
    }
}

/// Refuses a run whose trace would exceed `scenario::bounds::MAX_TRACE_BYTES` (issue 31):
/// exit 2 naming `sim.t_end_s` and `controller.rate_hz`, before any directory is touched.
pub fn check_trace_size(sim: &crate::sim::Simulation) -> Result<(), Error> {
    let sc = &sim.built().scenario;
    let columns = sim.trace_schema().header().len();
    crate::scenario::bounds::check_trace_size(sc, columns, &sc.file)?;
    Ok(())
}

/// `--runs` within 1..=[`MAX_RUNS`] (0 is refused by each command in its own words).
pub fn check_runs(n: usize) -> Result<(), Error> {
    if n > MAX_RUNS {
        return Err(Error::Input(format!(
            "--runs {n}: must be in 1..={MAX_RUNS} (shard a larger study: --shard I/K, then merge)"
        )));
    }
    Ok(())
}

/// Worker threads: `--jobs`, else every core.
pub fn jobs(j: Option<usize>) -> usize {
    j.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    })
}
