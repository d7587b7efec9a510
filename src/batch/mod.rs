//! Batches: Monte Carlo over the controller-model error (paper §3.7, Fig. 12), sharding and
//! merging. Every run's seed derives from the batch seed and the run index only, so the
//! results do not depend on `--jobs`, on the order runs finish in, or on sharding.
use crate::error::Error;
use crate::output::{write_atomic, write_json, RunDir};
use crate::report::Summary;
use crate::scenario::Scenario;
use crate::sim::{self, run::trace_schema};
use crate::Real;
use rayon::prelude::*;
use std::path::Path;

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

/// The metric columns of `runs.csv` (wall time left out: it is not reproducible).
pub const METRICS: &[&str] = &[
    "t_cylinder_contact_s",
    "t_ring_contact_s",
    "force_y_mean_n",
    "force_y_std_n",
    "force_y_final_n",
    "torque_x_peak_nm",
    "torque_x_align_mean_nm",
    "t_aligned_s",
    "face_angle_final_rad",
    "face_gap_final_m",
    "inplane_error_final_m",
    "inplane_radial_final_m",
    "inplane_tangential_final_m",
    "inplane_error_estimate_final_m",
    "selection_max_jump",
    "cond_max",
    "tip_impact_peak_n",
    "tip_impact_settle_s",
    "tip_impact_impulse_n_s",
    "force_y_final_std_n",
    "ring_force_final_std_n",
    "face_angle_max_after_flush_rad",
    "t_ring_lost_s",
    "speed_ratio_max",
    "steps",
];

/// The metric values of a summary, in [`METRICS`] order (NaN for a missing one).
pub fn metric_values(s: &Summary) -> Vec<Real> {
    let o = |v: Option<Real>| v.unwrap_or(Real::NAN);
    vec![
        o(s.t_cylinder_contact_s),
        o(s.t_ring_contact_s),
        o(s.force_y_mean_n),
        o(s.force_y_std_n),
        o(s.force_y_final_n),
        o(s.torque_x_peak_nm),
        o(s.torque_x_align_mean_nm),
        o(s.t_aligned_s),
        s.face_angle_final_rad,
        s.face_gap_final_m,
        s.inplane_error_final_m,
        s.inplane_radial_final_m,
        s.inplane_tangential_final_m,
        s.inplane_error_estimate_final_m,
        s.selection_max_jump,
        s.cond_max,
        o(s.tip_impact_peak_n),
        o(s.tip_impact_settle_s),
        o(s.tip_impact_impulse_n_s),
        o(s.force_y_final_std_n),
        o(s.ring_force_final_std_n),
        o(s.face_angle_max_after_flush_rad),
        o(s.t_ring_lost_s),
        s.speed_ratio_max,
        s.steps as Real,
    ]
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
/// worker threads). Rows come back in index order.
pub fn run_jobs(
    list: &[Job],
    urdf: &Path,
    jobs: usize,
    traces: Option<&Path>,
    done: &(dyn Fn() + Sync),
) -> anyhow::Result<Vec<RunRow>> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()?;
    let mut rows: Vec<RunRow> = pool.install(|| {
        list.par_iter()
            .map(|job| {
                let index = job.index;
                let sc = &job.scenario;
                let mut b = sim::build(sc, urdf)?;
                let dir = match traces {
                    Some(dir) => Some(RunDir::create(&dir.join(format!("run{index:04}")))?),
                    None => None,
                };
                let mut writer = match &dir {
                    Some(d) => Some(d.trace_writer(&trace_schema(&b))?),
                    None => None,
                };
                let r = sim::run::run(&mut b, writer.as_mut(), |_| {})?;
                if let (Some(d), Some(w)) = (&dir, writer) {
                    let tmp = w.path().to_path_buf();
                    w.finish()?;
                    std::fs::rename(&tmp, d.trace_path())?;
                }
                done();
                Ok(RunRow {
                    index,
                    seed: sc.seed,
                    params: job.params.clone(),
                    summary: r.summary,
                })
            })
            .collect::<anyhow::Result<Vec<_>>>()
    })?;
    rows.sort_by_key(|r| r.index);
    Ok(rows)
}

/// `runs.csv` text: index, seed, parameter columns, metrics, stable, pass.
pub fn runs_csv(rows: &[RunRow], param_keys: &[String]) -> String {
    let mut s = String::from("index,seed");
    for k in param_keys {
        s.push(',');
        s.push_str(k);
    }
    for m in METRICS {
        s.push(',');
        s.push_str(m);
    }
    s.push_str(",stable,pass\n");
    for r in rows {
        s.push_str(&format!("{},{}", r.index, r.seed));
        for v in &r.params {
            s.push_str(&format!(",{v}"));
        }
        for v in metric_values(&r.summary) {
            s.push_str(&format!(",{v}"));
        }
        s.push_str(&format!(",{},{}\n", r.summary.stable, r.summary.pass));
    }
    s
}

/// Parses a `runs.csv` back into (index, seed, metrics, stable, pass) records (parameter
/// columns, if any, are skipped: metrics are found by name).
pub fn parse_runs_csv(text: &str) -> anyhow::Result<Vec<(usize, u64, Vec<Real>, bool, bool)>> {
    let mut out = Vec::new();
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| anyhow::anyhow!("empty runs.csv"))?
        .split(',')
        .collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| anyhow::anyhow!("runs.csv has no column {name}"))
    };
    let mcols = METRICS
        .iter()
        .map(|m| col(m))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let (cs, cp) = (col("stable")?, col("pass")?);
    for (k, l) in lines.enumerate() {
        let f: Vec<&str> = l.split(',').collect();
        if f.len() != header.len() {
            anyhow::bail!(
                "runs.csv line {}: {} fields, expected {}",
                k + 2,
                f.len(),
                header.len()
            );
        }
        let num = |s: &str| {
            s.parse::<Real>()
                .map_err(|_| anyhow::anyhow!("runs.csv line {}: '{s}' is not a number", k + 2))
        };
        let metrics = mcols
            .iter()
            .map(|&i| num(f[i]))
            .collect::<anyhow::Result<Vec<_>>>()?;
        out.push((
            f[0].parse()?,
            f[1].parse()?,
            metrics,
            f[cs] == "true",
            f[cp] == "true",
        ));
    }
    Ok(out)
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

/// Writes `runs.csv` and `summary.json` of the given rows (shard or whole batch);
/// `complete`: every run of the batch (or shard) is in it.
pub fn write_batch(out: &Path, csv: &str, complete: bool) -> anyhow::Result<serde_json::Value> {
    let records = parse_runs_csv(csv)?;
    let mut summary = batch_summary(&records);
    summary["complete"] = complete.into();
    write_atomic(&out.join("runs.csv"), csv)?;
    write_json(&out.join("summary.json"), &summary)?;
    Ok(summary)
}
