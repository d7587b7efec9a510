//! Every numeric scenario key's stated range (issue 31, class 6): one table, name, range and
//! why, checked on every numeric value of the scenario as written (arrays element-wise), and
//! the bounds on the work a run projects (steps; the trace's size where one is written).
use super::load::err;
use super::{Scenario, ScenarioError};
use std::path::Path;

/// A key's range: `[lo, hi]`, or `(lo, hi]` when `open` (a value that must be > lo).
pub struct Bound {
    pub key: &'static str,
    pub lo: f64,
    pub hi: f64,
    pub open: bool,
    pub why: &'static str,
}

const fn b(key: &'static str, lo: f64, hi: f64, why: &'static str) -> Bound {
    Bound {
        key,
        lo,
        hi,
        open: false,
        why,
    }
}
/// `(lo, hi]`: a value that must be above `lo`.
const fn p(key: &'static str, lo: f64, hi: f64, why: &'static str) -> Bound {
    Bound {
        key,
        lo,
        hi,
        open: true,
        why,
    }
}

/// At most this many plant steps in a run (`sim.t_end_s / sim.dt_s`): the paper's placement
/// takes 3e4 (0.7 s here), so 1e8 is about 40 min of one core.
pub const MAX_STEPS: f64 = 1e8;
/// At most this projected size of one run's trace (bytes): rows × columns × 20 bytes.
pub const MAX_TRACE_BYTES: f64 = 2e9;
/// Bytes a trace cell takes, at most about (a shortest round-trip f64 and its comma).
const CELL_BYTES: f64 = 20.0;

const T: f64 = 3600.0; // a time within the run: an hour (a placement takes 30 s)
const SHORT: &str = "a time within an hour of simulated time";

mod table;
pub use table::{AT_BUILD, BOUNDS};

/// The bound of `key` (array elements and the tables of an array share their key).
pub fn bound(key: &str) -> Option<&'static Bound> {
    BOUNDS.iter().find(|b| b.key == key)
}

/// Every numeric value of the scenario with its dotted key (no index): the sections `--set`
/// finds (also those the written scenario leaves out at their defaults), arrays element-wise.
pub fn numeric_values(sc: &Scenario) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    if let Ok(t) = super::load::full_table(sc) {
        walk("", &toml::Value::Table(t), &mut out);
    }
    out
}

fn walk(key: &str, v: &toml::Value, out: &mut Vec<(String, f64)>) {
    match v {
        toml::Value::Float(x) => out.push((key.to_string(), *x)),
        toml::Value::Integer(i) => out.push((key.to_string(), *i as f64)),
        toml::Value::Array(a) => a.iter().for_each(|x| walk(key, x, out)),
        toml::Value::Table(t) => {
            for (k, x) in t {
                let full = if key.is_empty() {
                    k.clone()
                } else {
                    format!("{key}.{k}")
                };
                walk(&full, x, out);
            }
        }
        _ => {}
    }
}

/// Checks every numeric value against its key's range, then the projected step count.
pub fn check(sc: &Scenario, file: &Path) -> Result<(), ScenarioError> {
    for (key, v) in numeric_values(sc) {
        if key == "seed" || AT_BUILD.iter().any(|(k, _)| *k == key) {
            continue; // any u64: a seed has no physical range; the joints' are the URDF's
        }
        let Some(r) = bound(&key) else {
            // a key without its row (tests/issue31_values.rs checks there is none): finite
            if !v.is_finite() {
                return Err(err(file, format!("{key} = {v}: must be finite")));
            }
            continue;
        };
        let inside = v.is_finite() && (if r.open { v > r.lo } else { v >= r.lo }) && v <= r.hi;
        if !inside {
            let open = if r.open { "(" } else { "[" };
            return Err(err(
                file,
                format!(
                    "{key} = {}: must be finite and in {open}{}, {}] ({})",
                    num(v),
                    num(r.lo),
                    num(r.hi),
                    r.why
                ),
            ));
        }
    }
    let steps = sc.sim.t_end_s / sc.sim.dt_s;
    if !(steps <= MAX_STEPS) {
        return Err(err(
            file,
            format!(
                "sim.t_end_s = {}: with sim.dt_s = {} that is {steps:.3e} plant steps, more than the {MAX_STEPS:e} a run may take (a longer study: shorter runs, or a larger sim.dt_s)",
                sc.sim.t_end_s, sc.sim.dt_s
            ),
        ));
    }
    Ok(())
}

/// A bound as a reader takes it in: `1e12`, `0.01`, `3600`.
fn num(x: f64) -> String {
    if x != 0.0 && (x.abs() >= 1e5 || x.abs() < 1e-3) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// Refuses a run whose trace (one row per controller period, `columns` wide) would exceed
/// [`MAX_TRACE_BYTES`] (what `run`, `compare` and `montecarlo --traces` write).
pub fn check_trace_size(sc: &Scenario, columns: usize, file: &Path) -> Result<(), ScenarioError> {
    let rows = sc.sim.t_end_s * sc.controller.rate_hz;
    let bytes = rows * columns as f64 * CELL_BYTES;
    if bytes > MAX_TRACE_BYTES {
        return Err(err(
            file,
            format!(
                "sim.t_end_s = {}: at controller.rate_hz = {} the trace would hold {rows:.3e} rows of {columns} columns, about {:.1} GB, more than the {:.0} GB a run's trace may take (shorten sim.t_end_s, lower controller.rate_hz, or run a batch without --traces)",
                sc.sim.t_end_s,
                sc.controller.rate_hz,
                bytes / 1e9,
                MAX_TRACE_BYTES / 1e9
            ),
        ));
    }
    Ok(())
}
