//! Sweeps: a TOML file naming a base scenario and the scenario keys to vary (any `--set`
//! path), each as a list of values, a range with steps (grid), or a seeded random range
//! (Latin hypercube over all random parameters), with an optional Monte Carlo count per
//! point.
//!
//! ```toml
//! name = "misalignment_slot"
//! base = "paper.toml"          # relative to this file
//! seed = 1
//! runs_per_point = 1
//! samples = 0                  # Latin hypercube samples (needed by `random` parameters)
//! common_seeds = false         # true: repetition k of every point has the same seed
//! [[param]]
//! key = "ring.rot_x_rad"
//! values = [0.0, 0.05, 0.1]
//! [[param]]
//! key = "robot.q0_rad"
//! range = [0.0, 3.14159]
//! steps = 5
//! ```
use crate::error::Error;
use crate::Real;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    pub name: String,
    pub base: String,
    #[serde(default = "one")]
    pub seed: u64,
    #[serde(default = "one_usize")]
    pub runs_per_point: usize,
    #[serde(default)]
    pub samples: usize,
    #[serde(default)]
    pub set: Vec<String>,
    /// Common random numbers: repetition k of every point gets the same seed (the model
    /// draw and the noise), so that points differ only by their parameters. Default: each
    /// run its own seed.
    #[serde(default)]
    pub common_seeds: bool,
    pub param: Vec<Param>,
}

fn one() -> u64 {
    1
}
fn one_usize() -> usize {
    1
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Param {
    pub key: String,
    pub values: Option<Vec<Real>>,
    pub range: Option<[Real; 2]>,
    pub steps: Option<usize>,
    pub random: Option<[Real; 2]>,
}

/// A bad sweep file: one line naming the file and the key.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{}: {message}", file.display())]
pub struct SweepError {
    pub file: PathBuf,
    pub message: String,
    /// The OS error when reading the file failed for an environment reason
    /// (`error::environment_failure`): an I/O failure, exit 74.
    pub read_failed: Option<i32>,
}

/// Bad input of kind `Sweep`, the error kept; a file the OS failed to read (too many open
/// files) is an I/O failure naming it.
impl From<SweepError> for Error {
    fn from(e: SweepError) -> Self {
        match e.read_failed {
            Some(os) => crate::error::read_failed(e.file, os),
            None => Error::invalid(crate::error::InputKind::Sweep, None, e),
        }
    }
}

/// The expanded sweep: parameter names and one value vector per point.
#[derive(Debug, Clone, PartialEq)]
pub struct Points {
    pub keys: Vec<String>,
    pub points: Vec<Vec<Real>>,
}

pub fn load_sweep(path: &Path) -> Result<SweepFile, SweepError> {
    let e = |m: String| SweepError {
        file: path.into(),
        message: m,
        read_failed: None,
    };
    let text =
        crate::error::input::read_text(path, crate::error::input::TOML_MAX).map_err(|x| {
            SweepError {
                read_failed: crate::error::environment_failure(&x),
                ..e(format!("cannot read the file: {x}"))
            }
        })?;
    if !text
        .parse::<toml::Table>()
        .is_ok_and(|t| t.contains_key("param"))
    {
        return Err(e(
            "no [[param]]: this is not a sweep file (a scenario runs with `erector run FILE`; \
             a sweep's format is in the README, section Sweeps)"
                .into(),
        ));
    }
    let s: SweepFile = toml::from_str(&text).map_err(|x| {
        e(crate::scenario::suggest_unknown(
            &x.message().split_whitespace().collect::<Vec<_>>().join(" "),
        ))
    })?;
    expand(&s).map_err(e)?;
    Ok(s)
}

/// Whether a TOML text is a sweep file: it parses and has a top-level `param` (in any TOML
/// spelling: `[[param]]`, `[[ param ]]`, an inline array) or a key only sweeps have. A text
/// that does not parse is not one (the scenario loader then names the syntax error).
pub fn is_sweep_text(text: &str) -> bool {
    text.parse::<toml::Table>()
        .is_ok_and(|t| crate::scenario::is_sweep_table(&t))
}

/// Grid (cartesian product of lists and ranges) times a Latin hypercube over the random
/// parameters; deterministic from the sweep's seed.
pub fn expand(s: &SweepFile) -> Result<Points, String> {
    if s.param.is_empty() {
        return Err("param: a sweep needs at least one [[param]]".into());
    }
    if s.runs_per_point == 0 {
        return Err("runs_per_point = 0: must be >= 1".into());
    }
    let mut grid_keys = Vec::new();
    let mut grid_vals: Vec<Vec<Real>> = Vec::new();
    let mut rand_keys = Vec::new();
    let mut rand_ranges = Vec::new();
    for p in &s.param {
        let kinds = p.values.is_some() as u8 + p.range.is_some() as u8 + p.random.is_some() as u8;
        if kinds != 1 {
            return Err(format!(
                "param '{}': give exactly one of values, range (with steps) or random",
                p.key
            ));
        }
        if let Some(v) = &p.values {
            if v.is_empty() || v.iter().any(|x| !x.is_finite()) {
                return Err(format!(
                    "param '{}': values must be a non-empty list of finite numbers",
                    p.key
                ));
            }
            grid_keys.push(p.key.clone());
            grid_vals.push(v.clone());
        } else if let Some([lo, hi]) = p.range {
            let n = p
                .steps
                .ok_or_else(|| format!("param '{}': range needs steps", p.key))?;
            if n < 2 || !lo.is_finite() || !hi.is_finite() {
                return Err(format!(
                    "param '{}': range needs finite bounds and steps >= 2",
                    p.key
                ));
            }
            grid_keys.push(p.key.clone());
            grid_vals.push(
                (0..n)
                    .map(|i| lo + (hi - lo) * i as Real / (n - 1) as Real)
                    .collect(),
            );
        } else if let Some([lo, hi]) = p.random {
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(format!(
                    "param '{}': random needs finite bounds lo < hi",
                    p.key
                ));
            }
            rand_keys.push(p.key.clone());
            rand_ranges.push((lo, hi));
        }
    }
    if !rand_keys.is_empty() && s.samples == 0 {
        return Err("samples = 0: random parameters need samples >= 1 (Latin hypercube)".into());
    }
    // grid, first parameter slowest
    let mut grid: Vec<Vec<Real>> = vec![vec![]];
    for vals in &grid_vals {
        grid = grid
            .into_iter()
            .flat_map(|g| vals.iter().map(move |v| [g.clone(), vec![*v]].concat()))
            .collect();
    }
    // Latin hypercube: per random parameter a shuffled stratum per sample
    let lhs: Vec<Vec<Real>> = if rand_keys.is_empty() {
        vec![vec![]]
    } else {
        let mut rng = ChaCha8Rng::seed_from_u64(s.seed ^ 0x4c48_5321);
        let n = s.samples;
        let cols: Vec<Vec<Real>> = rand_ranges
            .iter()
            .map(|&(lo, hi)| {
                let mut strata: Vec<usize> = (0..n).collect();
                for i in (1..n).rev() {
                    let j = rng.random_range(0..=i);
                    strata.swap(i, j);
                }
                strata
                    .iter()
                    .map(|&k| lo + (hi - lo) * (k as Real + rng.random_range(0.0..1.0)) / n as Real)
                    .collect()
            })
            .collect();
        (0..n)
            .map(|i| cols.iter().map(|c| c[i]).collect())
            .collect()
    };
    let mut keys = grid_keys;
    keys.extend(rand_keys);
    let points = grid
        .iter()
        .flat_map(|g| lhs.iter().map(move |l| [g.clone(), l.clone()].concat()))
        .collect();
    Ok(Points { keys, points })
}

/// The jobs of a sweep (also used by `check`): point i, repetition k is run i·R + k.
/// `sets`: the command line's `--set`, after the file's own `set`.
pub fn jobs(
    path: &Path,
    sets: &[String],
) -> anyhow::Result<(SweepFile, Points, PathBuf, Vec<super::Job>)> {
    let mut sw = load_sweep(path).map_err(Error::from)?;
    sw.set.extend(sets.iter().cloned());
    let pts = expand(&sw).map_err(|e| Error::Input(format!("{}: {e}", path.display())))?;
    let base_path = path.parent().unwrap_or(Path::new(".")).join(&sw.base);
    let base = crate::scenario::load_scenario(&base_path, &sw.set).map_err(|e| {
        Error::Input(format!(
            "{} (base = {:?}, set and --set): {e}",
            path.display(),
            sw.base
        ))
    })?;
    let urdf = crate::sim::setup::resolve_urdf(&base, &base_path);
    let mut jobs = Vec::new();
    for (i, p) in pts.points.iter().enumerate() {
        let sets: Vec<String> = pts
            .keys
            .iter()
            .zip(p)
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        let sc =
            crate::scenario::apply_sets_as(&base, &sets, path, "param").map_err(Error::from)?;
        for k in 0..sw.runs_per_point {
            let index = i * sw.runs_per_point + k;
            let mut s = sc.clone();
            s.seed = super::run_seed(sw.seed, if sw.common_seeds { k } else { index });
            jobs.push(super::Job {
                index,
                scenario: s,
                params: p.clone(),
            });
        }
    }
    Ok((sw, pts, urdf, jobs))
}
