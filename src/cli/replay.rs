//! `erector replay DIR`: a Rerun recording (`.rrd`) of a finished run or compare, and/or
//! plotters stills of it (`--stills OUTDIR`, no `rerun` feature needed).
use crate::error::Error;
use crate::replay::{self, Replay};
use clap::Args;
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct ReplayArgs {
    /// A run directory (trace.csv, scenario.toml) or a compare directory (engine/, analytic/).
    pub dir: PathBuf,
    /// The recording to write (default DIR/replay.rrd; needs the `rerun` feature).
    #[arg(short = 'o', long = "out")]
    pub out: Option<PathBuf>,
    /// Write PNG stills of the free, tips and ring phases into OUTDIR instead (or, with -o,
    /// as well).
    #[arg(long, value_name = "OUTDIR")]
    pub stills: Option<PathBuf>,
    /// Log the 3D scene at every N-th controller sample (the curves keep every sample).
    #[arg(long, default_value_t = 1, value_name = "N")]
    pub every: usize,
}

/// Fails (exit 2) when a recording is asked for in a build without the `rerun` feature.
pub fn require_rerun(dir: &Path) -> anyhow::Result<()> {
    if replay::HAS_RERUN {
        Ok(())
    } else {
        Err(Error::Input(replay::feature_missing(dir)).into())
    }
}

/// Loads every run in `dir` (one, or a compare's two), each trace thinned to about
/// `max_rows` rows; `package_dirs` searched after the runs' own package paths.
pub fn load_runs(
    dir: &Path,
    max_rows: usize,
    package_dirs: &[PathBuf],
) -> anyhow::Result<Vec<Replay>> {
    let runs: Vec<Replay> = replay::run_dirs(dir)?
        .iter()
        .map(|(label, d)| Replay::load_with(label, d, max_rows, package_dirs))
        .collect::<anyhow::Result<_>>()?;
    // a compare's two runs share the URDF: its notes once
    if let Some(r) = runs.first() {
        for n in &r.scene.notes {
            eprintln!("{}: {n}", r.scene.urdf.display());
        }
    }
    Ok(runs)
}

/// Rows a still's curves and phases are drawn from: 20 000 (under 30 MB of trace; the curves
/// are 1000 px wide).
const STILL_ROWS: usize = 20_000;

/// Writes the recording of `dir` to `out` and, unless `quiet`, prints one line about it.
pub fn write_recording(
    dir: &Path,
    out: &Path,
    every: usize,
    quiet: bool,
    package_dirs: &[PathBuf],
) -> anyhow::Result<()> {
    require_rerun(dir)?;
    if every == 0 {
        return Err(Error::Input("--every: must be at least 1".into()).into());
    }
    let runs = load_runs(dir, usize::MAX, package_dirs)?;
    #[cfg(feature = "rerun")]
    {
        let bytes = replay::rerun::write(&runs, out, every)?;
        let n = runs.iter().map(|r| r.trace.len()).max().unwrap_or(0);
        if !quiet {
            outln!(
                "wrote {} ({:.1} MB: {}, {} samples; open it with `rerun {}`)",
                out.display(),
                bytes as f64 / 1e6,
                runs.iter()
                    .map(|r| r.scene.label.as_str())
                    .collect::<Vec<_>>()
                    .join(" + "),
                n,
                out.display()
            );
        }
    }
    #[cfg(not(feature = "rerun"))]
    let _ = (runs, out, quiet);
    Ok(())
}

/// `package_dirs`: the command line's `--package-path` roots.
pub fn run(a: ReplayArgs, package_dirs: &[PathBuf]) -> anyhow::Result<()> {
    let want_rrd = a.out.is_some() || a.stills.is_none();
    if want_rrd {
        require_rerun(&a.dir)?;
    }
    if let Some(outdir) = &a.stills {
        let runs = load_runs(&a.dir, STILL_ROWS, package_dirs)?;
        let many = runs.len() > 1;
        for r in &runs {
            let files = crate::replay::stills::write_stills(r, outdir, many)?;
            let names: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
            outln!("wrote {}", names.join(", "));
        }
    }
    if want_rrd {
        let out = a.out.clone().unwrap_or_else(|| a.dir.join("replay.rrd"));
        write_recording(&a.dir, &out, a.every, false, package_dirs)?;
    }
    Ok(())
}
