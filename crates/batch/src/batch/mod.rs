//! Batches: Monte Carlo over the controller-model error (paper §3.7, Fig. 12), sharding and
//! merging. Every run's seed derives from the batch seed and the run index only, so the
//! results do not depend on `--jobs`, on the order runs finish in, or on sharding.
use crate::error::Error;
use crate::output::RunDir;
use crate::report::Summary;
use crate::scenario::Scenario;
use crate::sim;
use crate::Real;
use rayon::prelude::*;
use std::path::Path;

pub mod store;
pub mod sweep;

/// SplitMix64: the seed of run `index` of a batch seeded `seed`, 63 bits so that it is a
/// valid TOML integer (`erector run --seed` reproduces any run of a batch).
pub fn run_seed(seed: u64, index: usize) -> u64 {
    let mut z = seed.wrapping_add(0x9e37_79b9_7f4a_7c15u64.wrapping_mul(index as u64 + 1));
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    (z ^ (z >> 31)) >> 1
}

/// Which runs a shard `i` of `k` owns: `index % k == i`.
pub fn shard_indices(runs: usize, shard: (usize, usize)) -> Vec<usize> {
    (0..runs).filter(|r| r % shard.1 == shard.0).collect()
}

/// One row of `runs.csv`.
#[derive(Debug, Clone)]
pub struct RunRow {
    pub index: usize,
    pub seed: u64,
    /// Sweep parameter values (empty for a Monte Carlo).
    pub params: Vec<Real>,
    pub summary: Summary,
}

/// One run of a batch: its index, its scenario (seed already set) and parameter values.
#[derive(Debug, Clone)]
pub struct Job {
    pub index: usize,
    pub scenario: Scenario,
    pub params: Vec<Real>,
}

/// The metric columns of `runs.csv`, derived from [`crate::report::metrics::TABLE`].
pub const METRICS: &[&str] = crate::report::metrics::COLUMNS;

/// The metric values of a summary, in [`METRICS`] order (NaN for a missing one).
pub fn metric_values(s: &Summary) -> Vec<Real> {
    crate::report::metrics::column_values(s)
}

/// The jobs of a Monte Carlo batch: run `i` is the base scenario with the seed
/// `run_seed(seed, i)` (its controller-model draw and sensor noise).
pub fn montecarlo_jobs(base: &Scenario, seed: u64, indices: &[usize]) -> Vec<Job> {
    indices
        .iter()
        .map(|&index| {
            let mut sc = base.clone();
            sc.seed = run_seed(seed, index);
            Job {
                index,
                scenario: sc,
                params: vec![],
            }
        })
        .collect()
}

/// Runs jobs in parallel on `jobs` threads; `done` is called once per finished run (from
/// worker threads; an error there stops the batch). After a stop signal no queued run
/// starts; runs in flight stop at their next sample and come back incomplete (their traces
/// kept as `trace.csv.unfinished`). Rows come back in index order.
pub fn run_jobs(
    list: &[Job],
    urdf: &Path,
    jobs: usize,
    traces: Option<&Path>,
    stop: &sim::StopFlag,
    done: &(dyn Fn(&RunRow) -> crate::error::Result<()> + Sync),
) -> anyhow::Result<Vec<RunRow>> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()?;
    let rows: Vec<Option<RunRow>> = pool.install(|| {
        list.par_iter()
            .map(|job| {
                if stop.raised() {
                    return Ok(None);
                }
                let index = job.index;
                let sc = &job.scenario;
                let b = sim::build(sc, urdf)?;
                let simulation = crate::control::simulation(b).with_stop(stop.clone());
                let dir = match traces {
                    Some(dir) => {
                        let d = RunDir::create(
                            &dir.join(format!("run{index:04}")),
                            &crate::scenario::scenario_hash(sc),
                            true,
                        )?;
                        d.write_scenario(sc, urdf)?;
                        Some(d)
                    }
                    None => None,
                };
                let mut writer = match &dir {
                    Some(d) => Some(d.trace_writer(&simulation.trace_schema())?),
                    None => None,
                };
                let mut none = crate::trace::NoTrace;
                let sink: &mut dyn crate::trace::Sink = match writer.as_mut() {
                    Some(w) => w,
                    None => &mut none,
                };
                let r = sim::run::run(simulation, sink, |_| {})?;
                if let Some(d) = &dir {
                    d.finish(writer, &r.summary)?;
                }
                let row = RunRow {
                    index,
                    seed: sc.seed,
                    params: job.params.clone(),
                    summary: r.summary,
                };
                if row.summary.complete {
                    done(&row)?;
                }
                Ok(Some(row))
            })
            .collect::<anyhow::Result<Vec<_>>>()
    })?;
    let mut rows: Vec<RunRow> = rows.into_iter().flatten().collect();
    rows.sort_by_key(|r| r.index);
    Ok(rows)
}

/// The header of `runs.csv`: index, seed, parameter columns, metrics, stable, pass, and the
/// names of the criteria the run failed (space-separated, empty for a pass).
pub fn runs_header(param_keys: &[String]) -> String {
    let mut s = String::from("index,seed");
    for k in param_keys {
        s.push(',');
        s.push_str(k);
    }
    for m in METRICS {
        s.push(',');
        s.push_str(m);
    }
    s.push_str(",stable,pass,failed");
    s
}

/// One row of `runs.csv` (no newline).
pub fn runs_row(r: &RunRow) -> String {
    let mut s = format!("{},{}", r.index, r.seed);
    for v in &r.params {
        s.push_str(&format!(",{v}"));
    }
    for v in metric_values(&r.summary) {
        s.push_str(&format!(",{v}"));
    }
    s.push_str(&format!(",{},{},", r.summary.stable, r.summary.pass));
    let failed: Vec<&str> = r
        .summary
        .criteria
        .iter()
        .filter(|c| !c.pass)
        .map(|c| c.name.as_str())
        .collect();
    s.push_str(&failed.join(" "));
    s
}

/// `runs.csv` text of rows in index order.
pub fn runs_csv(rows: &[RunRow], param_keys: &[String]) -> String {
    let mut s = runs_header(param_keys) + "\n";
    for r in rows {
        s.push_str(&runs_row(r));
        s.push('\n');
    }
    s
}

/// Parses a `runs.csv` back into (index, seed, metrics, stable, pass) records (parameter
/// columns, if any, are skipped: metrics are found by name). Strict: every row complete,
/// every number a number, `stable` and `pass` `true` or `false`, no index twice; errors
/// name the line (the caller adds the file).
pub fn parse_runs_csv(text: &str) -> anyhow::Result<Vec<(usize, u64, Vec<Real>, bool, bool)>> {
    let mut out = Vec::new();
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| anyhow::anyhow!("empty: no header"))?
        .split(',')
        .collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| anyhow::anyhow!("line 1: no column {name}"))
    };
    let mcols = METRICS
        .iter()
        .map(|m| col(m))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let (cs, cp, cf) = (col("stable")?, col("pass")?, col("failed")?);
    let mut seen = std::collections::HashSet::new();
    for (k, l) in lines.enumerate() {
        let n = k + 2;
        let f: Vec<&str> = l.split(',').collect();
        if f.len() != header.len() {
            anyhow::bail!("line {n}: {} fields, expected {}", f.len(), header.len());
        }
        let num = |s: &str| {
            s.parse::<Real>()
                .map_err(|_| anyhow::anyhow!("line {n}: '{s}' is not a number"))
        };
        let flag = |s: &str, what: &str| match s {
            "true" => Ok(true),
            "false" => Ok(false),
            _ => Err(anyhow::anyhow!(
                "line {n}: {what} '{s}' is not true or false"
            )),
        };
        let metrics = mcols
            .iter()
            .map(|&i| num(f[i]))
            .collect::<anyhow::Result<Vec<_>>>()?;
        let index: usize = f[0]
            .parse()
            .map_err(|_| anyhow::anyhow!("line {n}: index '{}' is not a run index", f[0]))?;
        if !seen.insert(index) {
            anyhow::bail!("line {n}: run {index} appears twice");
        }
        let seed: u64 = f[1]
            .parse()
            .map_err(|_| anyhow::anyhow!("line {n}: seed '{}' is not a seed", f[1]))?;
        let failed = failed_names(f[cf]).map_err(|e| anyhow::anyhow!("line {n}: {e}"))?;
        if failed.is_empty() != flag(f[cp], "pass")? {
            anyhow::bail!("line {n}: pass is {} but failed lists '{}'", f[cp], f[cf]);
        }
        out.push((
            index,
            seed,
            metrics,
            flag(f[cs], "stable")?,
            flag(f[cp], "pass")?,
        ));
    }
    Ok(out)
}

/// The criterion names of a `failed` cell, each one a run is judged by.
fn failed_names(cell: &str) -> anyhow::Result<Vec<&str>> {
    let names = crate::report::criteria::NAMES;
    let list: Vec<&str> = cell.split(' ').filter(|s| !s.is_empty()).collect();
    match list.iter().find(|n| !names.contains(n)) {
        Some(bad) => anyhow::bail!("failed: '{bad}' is not a criterion ({})", names.join(", ")),
        None => Ok(list),
    }
}

/// How many runs failed each criterion (every criterion listed, in order), from the `failed`
/// column of a `runs.csv` that [`parse_runs_csv`] accepted.
pub fn criteria_counts(text: &str) -> serde_json::Value {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let Some(cf) = header.iter().position(|h| *h == "failed") else {
        return serde_json::Value::Null;
    };
    let mut counts = serde_json::Map::new();
    for name in crate::report::criteria::NAMES {
        let n = text
            .lines()
            .skip(1)
            .filter(|l| {
                l.split(',')
                    .nth(cf)
                    .is_some_and(|c| c.split(' ').any(|x| x == *name))
            })
            .count();
        counts.insert(name.to_string(), serde_json::json!({ "failed": n }));
    }
    serde_json::Value::Object(counts)
}

/// `summary.json` of a batch: counts and min/median/max of each metric (over the runs that
/// have it).
pub fn batch_summary(records: &[(usize, u64, Vec<Real>, bool, bool)]) -> serde_json::Value {
    let mut m = serde_json::Map::new();
    m.insert("runs".into(), records.len().into());
    m.insert(
        "stable".into(),
        records.iter().filter(|r| r.3).count().into(),
    );
    m.insert(
        "passed".into(),
        records.iter().filter(|r| r.4).count().into(),
    );
    let mut metrics = serde_json::Map::new();
    for (k, name) in METRICS.iter().enumerate() {
        let mut v: Vec<Real> = records
            .iter()
            .map(|r| r.2[k])
            .filter(|x| x.is_finite())
            .collect();
        v.sort_by(|a, b| a.total_cmp(b));
        let stat = if v.is_empty() {
            serde_json::Value::Null
        } else {
            let med = if v.len() % 2 == 1 {
                v[v.len() / 2]
            } else {
                (v[v.len() / 2 - 1] + v[v.len() / 2]) / 2.0
            };
            serde_json::json!({ "min": v[0], "median": med, "max": v[v.len() - 1], "n": v.len() })
        };
        metrics.insert(name.to_string(), stat);
    }
    m.insert("metrics".into(), serde_json::Value::Object(metrics));
    serde_json::Value::Object(m)
}

/// `--shard I/K`: this process runs the runs with `index % K == I`.
pub fn parse_shard(s: &str) -> Result<(usize, usize), Error> {
    let bad = || Error::Input(format!("--shard {s}: expected I/K with 0 <= I < K"));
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
