//! `erector.load`: a scenario read and validated exactly as the CLI reads it (`erector run
//! SCENARIO --set k=v --seed N`: the overrides, then the seed), its scene built once so that
//! a scenario that cannot start is refused here, with the CLI's one-line message.
use super::py_err;
use crate::scenario;
use crate::sim;
use pyo3::prelude::*;
use std::path::PathBuf;

/// A validated scenario: the typed configuration, the scenario file and its URDF. Immutable;
/// `erector.load(path, set=...)` again for another.
#[pyclass(frozen, module = "erector")]
pub struct Scenario {
    pub sc: scenario::Scenario,
    pub urdf: PathBuf,
    pub path: PathBuf,
    /// Joints of the URDF, acting cylinders, joint names (read at validation).
    pub nq: usize,
    pub n_tips: usize,
    pub joint_names: Vec<String>,
}

#[pymethods]
impl Scenario {
    #[getter]
    fn name(&self) -> &str {
        &self.sc.name
    }
    #[getter]
    fn seed(&self) -> u64 {
        self.sc.seed
    }
    /// The scenario file.
    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }
    /// The URDF it resolved to.
    #[getter]
    fn urdf(&self) -> PathBuf {
        self.urdf.clone()
    }
    /// The hash `summary.json` carries (FNV-1a 64 over the canonical TOML).
    #[getter]
    fn hash(&self) -> String {
        scenario::scenario_hash(&self.sc)
    }
    #[getter]
    fn nq(&self) -> usize {
        self.nq
    }
    #[getter]
    fn n_tips(&self) -> usize {
        self.n_tips
    }
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.joint_names.clone()
    }
    #[getter]
    fn t_end_s(&self) -> f64 {
        self.sc.sim.t_end_s
    }
    #[getter]
    fn dt_s(&self) -> f64 {
        self.sc.sim.dt_s
    }
    #[getter]
    fn rate_hz(&self) -> f64 {
        self.sc.controller.rate_hz
    }
    #[getter]
    fn contact(&self) -> &str {
        self.sc.contact.as_str()
    }
    /// The whole scenario as canonical TOML (every key, the defaults filled in).
    fn toml(&self) -> PyResult<String> {
        toml::to_string(&self.sc)
            .map_err(|e| super::SimulationError::new_err(format!("scenario as TOML: {e}")))
    }
    fn __repr__(&self) -> String {
        format!(
            "erector.Scenario(name={:?}, seed={}, contact={:?}, path={:?})",
            self.sc.name,
            self.sc.seed,
            self.sc.contact.as_str(),
            self.path.display().to_string()
        )
    }
}

/// Reads the scenario at `path` with the overrides `set` (`key.path=TOML value` strings, in
/// order, as `--set`), then `seed`, as `erector run` does; `package_paths` as
/// `--package-path`. Builds its scene once to validate it (as `erector check`); bad input is
/// a `ScenarioError` with the CLI's message.
#[pyfunction]
#[pyo3(signature = (path, set=Vec::new(), seed=None, package_paths=Vec::new()))]
pub fn load(
    py: Python<'_>,
    path: PathBuf,
    set: Vec<String>,
    seed: Option<u64>,
    package_paths: Vec<PathBuf>,
) -> PyResult<Scenario> {
    let checked = py.detach(|| -> crate::error::Result<_> {
        let mut sc = scenario::load(&path, &set, seed, None)?;
        sc.robot.extra_package_dirs = package_paths;
        let urdf = sim::setup::resolve_urdf(&sc, &path);
        let b = sim::build(&sc, &urdf)?;
        let names = b.nominal.joints.iter().map(|j| j.name.clone()).collect();
        Ok((sc, urdf, b.nominal.nq(), b.plant.truth().n_tips(), names))
    });
    let (sc, urdf, nq, n_tips, joint_names) = checked.map_err(|e| py_err(py, &e))?;
    Ok(Scenario {
        sc,
        urdf,
        path,
        nq,
        n_tips,
        joint_names,
    })
}
