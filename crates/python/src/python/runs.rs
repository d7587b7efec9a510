//! `erector.run` and `erector.montecarlo`: whole runs and batches, the GIL released while
//! they run (other Python threads go on).
use super::scenario::Scenario;
use super::{py_anyhow, py_err};
use crate::report::Summary;
use crate::trace::{MemoryTrace, Record, Sink};
use crate::{batch, output, sim};
use pyo3::prelude::*;
use std::path::PathBuf;

/// Runs `f` on a thread of its own without the GIL, polling Python's signals every 5 ms: a
/// Ctrl-C raises `stop` (which `f`'s runs honour at their next sample) and, once `f` has
/// returned, is raised as the `KeyboardInterrupt`. A panic in `f` is a `SimulationError`.
fn interruptible<T: Send>(
    py: Python<'_>,
    stop: &sim::StopFlag,
    f: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    std::thread::scope(|s| {
        let h = s.spawn(f);
        let mut pending: Option<PyErr> = None;
        while !h.is_finished() {
            py.detach(|| std::thread::sleep(std::time::Duration::from_millis(5)));
            if pending.is_none() {
                if let Err(e) = py.check_signals() {
                    stop.raise(2);
                    pending = Some(e);
                }
            }
        }
        let out = h
            .join()
            .map_err(|_| super::SimulationError::new_err("the run panicked (a bug)"))?;
        match pending {
            Some(e) => Err(e),
            None => Ok(out),
        }
    })
}

/// A summary as a Python dict (through its JSON, the keys of `summary.json`).
pub fn summary_dict<'py>(py: Python<'py>, s: &Summary) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(s)
        .map_err(|e| super::SimulationError::new_err(format!("summary as JSON: {e}")))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// Two sinks at once: the in-memory trace and the run directory's CSV.
struct Tee<'a>(&'a mut MemoryTrace, &'a mut dyn Sink);

impl Sink for Tee<'_> {
    fn row(&mut self, r: &Record) -> crate::error::Result<()> {
        self.0.row(r)?;
        self.1.row(r)
    }
}

/// One run of `sc` with its built-in controller, traced in memory; with `out`, also the
/// run directory `erector run --out` writes (scenario copy, trace.csv, summary.json).
fn run_one(
    sc: &crate::scenario::Scenario,
    urdf: &std::path::Path,
    out: Option<&std::path::Path>,
    force: bool,
    stop: &sim::StopFlag,
) -> crate::error::Result<(Summary, MemoryTrace)> {
    let built = sim::build(sc, urdf)?;
    let simulation = crate::control::simulation(built).with_stop(stop.clone());
    let schema = simulation.trace_schema();
    let mut mem = MemoryTrace::new(&schema);
    let Some(dir) = out else {
        let mut s = sim::run::run(simulation, &mut mem, |_| {})?.summary;
        s.trace_rows = Some(mem.rows());
        return Ok((s, mem));
    };
    let d = output::RunDir::create(dir, &crate::scenario::scenario_hash(sc), force)?;
    d.write_scenario(sc, urdf)?;
    let mut w = d.trace_writer(&schema)?;
    let r = sim::run::run(simulation, &mut Tee(&mut mem, &mut w), |_| {})?;
    d.finish(Some(w), &r.summary)?;
    let mut s = r.summary;
    s.trace_rows = Some(mem.rows());
    Ok((s, mem))
}

/// `erector.run`'s Rust half: (summary dict, column names, rows x columns float64).
#[pyfunction]
#[pyo3(signature = (scenario, out=None, force=false))]
pub fn run_table<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    out: Option<PathBuf>,
    force: bool,
) -> PyResult<(Bound<'py, PyAny>, Vec<String>, Bound<'py, PyAny>)> {
    let (sc, urdf) = (&scenario.sc, &scenario.urdf);
    let stop = sim::StopFlag::default();
    let (s, mem) = interruptible(py, &stop, || {
        run_one(sc, urdf, out.as_deref(), force, &stop)
    })?
    .map_err(|e| py_err(py, &e))?;
    let a = super::arrays::table(py, mem.data(), mem.header().len())?;
    Ok((summary_dict(py, &s)?, mem.header().to_vec(), a.into_any()))
}

/// `erector.montecarlo`'s Rust half: `runs` runs of `scenario`, run `i` with the seed
/// `run_seed(seed, i)` (as `erector montecarlo`), on `jobs` threads. Returns the metric
/// names, then per run: index, seed, metrics, stable, pass, failed criteria.
#[pyfunction]
#[pyo3(signature = (scenario, runs, jobs=None, seed=None))]
#[allow(clippy::type_complexity)]
pub fn montecarlo_table<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    runs: usize,
    jobs: Option<usize>,
    seed: Option<u64>,
) -> PyResult<(Vec<String>, Vec<(usize, u64, Vec<f64>, bool, bool, String)>)> {
    if runs == 0 {
        return Err(pyo3::exceptions::PyValueError::new_err(
            "runs = 0: a Monte Carlo needs at least one run",
        ));
    }
    let jobs = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let seed = seed.unwrap_or(scenario.sc.seed);
    let indices: Vec<usize> = (0..runs).collect();
    let list = batch::montecarlo_jobs(&scenario.sc, seed, &indices);
    let urdf = &scenario.urdf;
    let stop = sim::StopFlag::default();
    let rows = interruptible(py, &stop, || {
        batch::run_jobs(&list, urdf, jobs, None, &stop, &|_| Ok(()))
    })?
    .map_err(|e| py_anyhow(py, &e))?;
    let table = rows
        .iter()
        .map(|r| {
            let failed: Vec<&str> = (r.summary.criteria.iter())
                .filter(|c| !c.pass)
                .map(|c| c.name.as_str())
                .collect();
            (
                r.index,
                r.seed,
                batch::metric_values(&r.summary),
                r.summary.stable,
                r.summary.pass,
                failed.join(" "),
            )
        })
        .collect();
    let names = batch::METRICS.iter().map(|s| s.to_string()).collect();
    Ok((names, table))
}
