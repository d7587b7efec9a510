//! The extension module `erector._erector`: its exceptions, how the crates' errors become
//! them, and the module's contents ([`scenario`], [`simulation`], [`runs`], [`model`]).
use crate::error::{Error, InputKind};
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pub mod arrays;
pub mod model;
pub mod runs;
pub mod scenario;
pub mod simulation;
pub mod truth;

pyo3::create_exception!(
    erector,
    ScenarioError,
    PyValueError,
    "Bad input: a scenario, an override, a URDF or a scene that cannot start. The message is \
     the CLI's one line (what `erector run` prints after `error: `); `.key` is the scenario \
     key at fault when the loader names one (else None), `.kind` which loader refused it \
     ('scenario', 'model', 'setup', 'sweep', or None)."
);
pyo3::create_exception!(
    erector,
    SimulationDone,
    PyRuntimeError,
    "A Simulation that has ended (its end time, a divergence or a stop) was asked to go on."
);
pyo3::create_exception!(
    erector,
    SimulationError,
    PyRuntimeError,
    "A run failed inside the simulation (not bad input): the message says what."
);

/// The name of a loader in `ScenarioError.kind`.
fn kind_name(k: Option<InputKind>) -> Option<&'static str> {
    match k? {
        InputKind::Model => Some("model"),
        InputKind::Scenario => Some("scenario"),
        InputKind::Setup => Some("setup"),
        InputKind::Sweep => Some("sweep"),
        _ => None,
    }
}

/// The Python exception of a crate's error: bad input is a [`ScenarioError`] (with `.key`
/// and `.kind`), I/O an `OSError`, anything else a [`SimulationError`].
pub fn py_err(py: Python<'_>, e: &Error) -> PyErr {
    let msg = e.to_string();
    match e {
        Error::Input(_) | Error::Invalid { .. } => {
            let err = ScenarioError::new_err(msg);
            let v = err.value(py);
            let set = v
                .setattr("key", e.key())
                .and_then(|_| v.setattr("kind", kind_name(e.input_kind())));
            match set {
                Ok(()) => err,
                Err(other) => other,
            }
        }
        Error::Io { .. } => PyOSError::new_err(msg),
        _ => SimulationError::new_err(msg),
    }
}

/// As [`py_err`], for an `anyhow` error (a batch's): one of ours by kind, else a
/// [`SimulationError`] with the whole chain.
pub fn py_anyhow(py: Python<'_>, e: &anyhow::Error) -> PyErr {
    match e.downcast_ref::<Error>() {
        Some(x) => py_err(py, x),
        None => SimulationError::new_err(format!("{e:#}")),
    }
}

#[pymodule]
fn _erector(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("SimulationDone", py.get_type::<SimulationDone>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<simulation::Simulation>()?;
    m.add_class::<model::Model>()?;
    m.add_function(wrap_pyfunction!(scenario::load, m)?)?;
    m.add_function(wrap_pyfunction!(runs::run_table, m)?)?;
    m.add_function(wrap_pyfunction!(runs::montecarlo_table, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
