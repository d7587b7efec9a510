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

/// Writes `runs.csv` and `summary.json` of the given rows (shard or whole batch);
/// `complete`: every run of the batch (or shard) is in it.
fn write_batch(out: &Path, csv: &str, complete: bool) -> anyhow::Result<serde_json::Value> {
    let records = batch::parse_runs_csv(csv)?;
    let mut summary = batch::batch_summary(&records);
    summary["complete"] = complete.into();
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
    let meta = serde_json::json!({
        "scenario": sc.name, "scenario_hash": crate::scenario::scenario_hash(&sc),
        "seed": seed, "runs": a.runs, "shard": shard.0, "of": shard.1,
    });
    // --resume: the rows already written by an earlier (interrupted) run of the same batch
    let mut kept: Vec<(usize, String)> = Vec::new();
    if a.resume && out.join("runs.csv").exists() {
        let old: serde_json::Value = std::fs::read_to_string(out.join("batch.json"))
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .ok_or_else(|| InputError(format!("{}: --resume: no batch.json", out.display())))?;
        for k in ["scenario_hash", "seed", "runs", "shard", "of"] {
            if old[k] != meta[k] {
                return Err(InputError(format!(
                    "{}: --resume: {k} {} differs from this batch's {}",
                    out.display(),
                    old[k],
                    meta[k]
                ))
                .into());
            }
        }
        let text = std::fs::read_to_string(out.join("runs.csv"))?;
        kept = text
            .lines()
            .skip(1)
            .filter_map(|l| {
                l.split(',')
                    .next()
                    .and_then(|s| s.parse().ok())
                    .map(|i| (i, l.to_string()))
            })
            .collect();
    }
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
    let summary = write_batch(&out, &csv, complete)?;
    write_atomic(
        &out.join("batch.json"),
        &(serde_json::to_string_pretty(&meta)? + "\n"),
    )?;
    if a.plot {
        crate::report::plot::batch_figures(&out)?;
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
        return Err(super::RunFailed(format!(
            "interrupted: {} of {} runs finished and are in {}/runs.csv; rerun with --resume to finish",
            lines.len(),
            indices.len(),
            out.display()
        ))
        .into());
    }
    if summary["passed"] != summary["runs"] {
        return Err(super::RunFailed(format!(
            "{} of {} runs failed",
            lines.len() - summary["passed"].as_u64().unwrap_or(0) as usize,
            lines.len()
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
    let mut m = meta.unwrap_or_default();
    let expected_runs = m["runs"].as_u64().unwrap_or(0) as usize;
    let summary = write_batch(&a.out, &csv, lines.len() == expected_runs)?;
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

/// The jobs of a sweep (also used by `check`): point i, repetition k is run i·R + k.
pub fn sweep_jobs(
    path: &Path,
) -> anyhow::Result<(
    batch::sweep::SweepFile,
    batch::sweep::Points,
    PathBuf,
    Vec<batch::Job>,
)> {
    let sw = batch::sweep::load_sweep(path).map_err(|e| InputError(e.to_string()))?;
    let pts =
        batch::sweep::expand(&sw).map_err(|e| InputError(format!("{}: {e}", path.display())))?;
    let base_path = path.parent().unwrap_or(Path::new(".")).join(&sw.base);
    let base = crate::scenario::load_scenario(&base_path, &sw.set)
        .map_err(|e| InputError(e.to_string()))?;
    let urdf = sim::setup::resolve_urdf(&base, &base_path);
    let mut jobs = Vec::new();
    for (i, p) in pts.points.iter().enumerate() {
        let sets: Vec<String> = pts
            .keys
            .iter()
            .zip(p)
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        let sc = crate::scenario::apply_sets(&base, &sets, path)
            .map_err(|e| InputError(e.to_string()))?;
        for k in 0..sw.runs_per_point {
            let index = i * sw.runs_per_point + k;
            let mut s = sc.clone();
            s.seed = batch::run_seed(sw.seed, index);
            jobs.push(batch::Job {
                index,
                scenario: s,
                params: p.clone(),
            });
        }
    }
    Ok((sw, pts, urdf, jobs))
}

pub fn sweep(a: SweepArgs) -> anyhow::Result<()> {
    let (sw, pts, urdf, all) = sweep_jobs(&a.sweep)?;
    // validate the geometry of every point before spending cores
    for j in &all {
        sim::build(&j.scenario, &urdf)
            .map_err(|e| InputError(format!("{}: point {}: {e}", a.sweep.display(), j.index)))?;
    }
    let shard = a
        .shard
        .as_deref()
        .map(parse_shard)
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
    let jobs = a.jobs.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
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
    let summary = write_batch(
        &out,
        &batch::runs_csv(&rows, &pts.keys),
        rows.iter().all(|r| r.summary.complete),
    )?;
    let meta = serde_json::json!({
        "kind": "sweep", "sweep": sw.name, "scenario_hash": format!("{:016x}", crate::scenario::fnv64(&std::fs::read_to_string(&a.sweep)?)),
        "seed": sw.seed, "runs": all.len(), "points": pts.points.len(), "runs_per_point": sw.runs_per_point,
        "params": pts.keys, "shard": shard.0, "of": shard.1,
    });
    write_atomic(
        &out.join("batch.json"),
        &(serde_json::to_string_pretty(&meta)? + "\n"),
    )?;
    if a.plot {
        crate::report::plot::sweep_figures(&out)?;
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
