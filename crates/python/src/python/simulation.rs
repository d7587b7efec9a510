//! `erector.Simulation`: one run owned by Python, stepped one controller period at a time,
//! with efforts from Python or from the built-in controller.
use super::arrays::{read_vector, v3, vec1};
use super::model::Model;
use super::scenario::Scenario;
use super::{py_err, SimulationDone};
use crate::sim;
use crate::trace::{MemoryTrace, NoTrace, Sink};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::{Mutex, MutexGuard};

/// What a step needs besides the run: the trace kept so far (None: not traced), whether the
/// run has a controller, the joint names, and a scratch vector for the efforts.
struct Inner {
    sim: sim::Simulation,
    trace: Option<MemoryTrace>,
    has_controller: bool,
    names: Vec<String>,
    buf: Vec<f64>,
}

/// One placement run of a scenario, stepped from Python (see the stubs, `__init__.pyi`).
#[pyclass(module = "erector", subclass)]
pub struct Simulation {
    inner: Mutex<Inner>,
    model: Py<Model>,
    setup: Py<PyDict>,
}

impl Simulation {
    fn lock(&self) -> MutexGuard<'_, Inner> {
        self.inner.lock().unwrap_or_else(|e| e.into_inner())
    }
}

fn done_error(s: &Inner) -> PyErr {
    let sum = s.sim.summary();
    let why = sum
        .stop_reason
        .unwrap_or_else(|| "it reached its end time".into());
    SimulationDone::new_err(format!(
        "the simulation has ended at t = {:.3} s ({why}): step() cannot go on; read \
         sim.summary() and sim.trace(), or make a new Simulation",
        s.sim.t()
    ))
}

#[pymethods]
impl Simulation {
    /// `controller`: "builtin" (the scenario's hybrid controller: `step()` without efforts
    /// uses it) or None (no controller: the efforts are the ones given to `step`, held from
    /// period to period, zero at the start). `trace`: keep every row for `trace()`.
    #[new]
    #[pyo3(signature = (scenario, controller=Some("builtin".to_string()), trace=true))]
    fn new(
        py: Python<'_>,
        scenario: &Scenario,
        controller: Option<String>,
        trace: bool,
    ) -> PyResult<Simulation> {
        let builtin = match controller.as_deref() {
            Some("builtin") => true,
            None => false,
            Some(other) => {
                return Err(PyValueError::new_err(format!(
                    "controller must be \"builtin\" or None, got {other:?}"
                )))
            }
        };
        let (sc, urdf) = (scenario.sc.clone(), scenario.urdf.clone());
        let b = py
            .detach(move || sim::build(&sc, &urdf))
            .map_err(|e| py_err(py, &e))?;
        let model = Model::new(&b);
        let setup = setup_dict(py, &b)?;
        let names = b.nominal.joints.iter().map(|j| j.name.clone()).collect();
        let ctrl = builtin.then(|| crate::control::builtin(&b));
        let s = sim::Simulation::new(b, ctrl);
        let trace = trace.then(|| MemoryTrace::new(&s.trace_schema()));
        Ok(Simulation {
            inner: Mutex::new(Inner {
                sim: s,
                trace,
                has_controller: builtin,
                names,
                buf: Vec::new(),
            }),
            model: Py::new(py, model)?,
            setup: setup.unbind(),
        })
    }

    /// One controller period: the sample at `t` (sensed, recorded) with the efforts `tau`
    /// (float64, one per joint), or the built-in controller's without them; then the plant
    /// to the next sample. Returns whether the run goes on (False: it has just ended).
    #[pyo3(signature = (tau=None))]
    fn step(&self, py: Python<'_>, tau: Option<&Bound<'_, PyAny>>) -> PyResult<bool> {
        let mut guard = self.lock();
        let s = &mut *guard;
        if s.sim.done() {
            return Err(done_error(s));
        }
        let nq = s.names.len();
        if let Some(a) = tau {
            read_vector(a, nq, "tau", &s.names, &mut s.buf)?;
        }
        let mut none = NoTrace;
        let sink: &mut dyn Sink = match s.trace.as_mut() {
            Some(t) => t,
            None => &mut none,
        };
        let tau = tau.map(|_| s.buf.as_slice());
        s.sim.advance_period(tau, sink).map_err(|e| py_err(py, &e))
    }

    /// The built-in controller's efforts at this sample (it updates now, once a sample:
    /// `step(sim.builtin_efforts())` runs exactly as `step()` does).
    fn builtin_efforts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let mut guard = self.lock();
        let s = &mut *guard;
        if s.sim.done() {
            return Err(done_error(s));
        }
        if !s.has_controller {
            return Err(PyRuntimeError::new_err(
                "this Simulation has no controller (controller=None): builtin_efforts() needs \
                 Simulation(scenario, controller=\"builtin\")",
            ));
        }
        match s.sim.controller_efforts() {
            Some(t) => Ok(vec1(py, t)),
            None => Err(PyRuntimeError::new_err("not at a controller sample")),
        }
    }

    /// What the sensors deliver at this sample (see the stubs for the keys).
    fn measurements<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let mut guard = self.lock();
        let m = guard.sim.measurements();
        let d = PyDict::new(py);
        d.set_item("t", m.t)?;
        d.set_item("q", vec1(py, &m.q))?;
        d.set_item("qd", vec1(py, &m.qd))?;
        d.set_item("ft_force", v3(py, &m.ft.force_S))?;
        d.set_item("ft_torque", v3(py, &m.ft.torque_S))?;
        d.set_item("ft_valid", m.ft.valid)?;
        d.set_item("ft_saturated", m.ft.saturated)?;
        d.set_item("ft_seq", m.ft.seq)?;
        d.set_item("strokes", vec1(py, &m.strokes))?;
        d.set_item("efforts", vec1(py, &m.efforts))?;
        d.set_item("step_radial_m", m.step_radial_m)?;
        d.set_item("step_roll_rad", m.step_roll_rad)?;
        Ok(d)
    }

    /// The efforts commanded at the last sample (every joint).
    fn efforts<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        vec1(py, self.lock().sim.efforts())
    }

    /// The truth at this sample, for evaluation only (a controller must not read it).
    fn truth<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        super::truth::truth(py, &self.lock().sim)
    }

    /// The summary so far (the final one once `done`), as `summary.json` has it.
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let g = self.lock();
        let mut s = g.sim.summary();
        s.trace_rows = g.trace.as_ref().map(|t| t.rows());
        super::runs::summary_dict(py, &s)
    }

    /// The rows recorded so far: (column names, a rows x columns float64 array; `mode` as
    /// 0 free, 1 tips, 2 ring). `Simulation.trace()` makes the structured array of it.
    fn trace_table<'py>(&self, py: Python<'py>) -> PyResult<(Vec<String>, Bound<'py, PyAny>)> {
        let s = self.lock();
        let Some(t) = s.trace.as_ref() else {
            return Err(PyRuntimeError::new_err(
                "this Simulation keeps no trace (trace=False)",
            ));
        };
        let a = super::arrays::table(py, t.data(), t.header().len())?;
        Ok((t.header().to_vec(), a.into_any()))
    }

    /// Time of this sample (s).
    #[getter]
    fn t(&self) -> f64 {
        self.lock().sim.t()
    }
    /// Whether the run has ended (its end time, a divergence or a stop).
    #[getter]
    fn done(&self) -> bool {
        self.lock().sim.done()
    }
    /// The controller period (s).
    #[getter]
    fn period(&self) -> f64 {
        self.lock().sim.period()
    }
    #[getter]
    fn nq(&self) -> usize {
        self.lock().names.len()
    }
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.lock().names.clone()
    }
    /// The controller's model (mismatched from the truth as the scenario says): gravity,
    /// Jacobians, poses. Not the truth.
    #[getter]
    fn model(&self, py: Python<'_>) -> Py<Model> {
        self.model.clone_ref(py)
    }
    /// What a controller is told at build time (frames, locked joints, f_d, the leading
    /// face's centre in T, the acting cylinders' stroke-0 tips).
    fn setup<'py>(&self, py: Python<'py>) -> Bound<'py, PyDict> {
        self.setup.bind(py).clone()
    }
}

/// [`Simulation::setup`]'s dict.
fn setup_dict<'py>(py: Python<'py>, b: &sim::Built) -> PyResult<Bound<'py, PyDict>> {
    let sc = &b.scenario;
    let sector = crate::scene::Sector::from_segment(&sc.segment);
    let d = PyDict::new(py);
    d.set_item(
        "period_s",
        sc.sim.dt_s
            * (1.0 / (sc.controller.rate_hz * sc.sim.dt_s))
                .round()
                .max(1.0),
    )?;
    d.set_item("dt_s", sc.sim.dt_s)?;
    d.set_item("t_end_s", sc.sim.t_end_s)?;
    d.set_item("f_d_n", sc.controller.f_d_n)?;
    d.set_item("locked", b.locked.clone())?;
    d.set_item(
        "segment_frame",
        b.controller_model.frames[b.segment_frame].name.clone(),
    )?;
    d.set_item(
        "sensor_frame",
        b.controller_model.frames[b.sensor_frame].name.clone(),
    )?;
    d.set_item(
        "leading_face_centre_T",
        v3(py, &sector.face_centre(sector.w / 2.0)),
    )?;
    let tips: Vec<Vec<f64>> = (b.plant.truth().layout().acting())
        .map(|c| c.p0_W.as_slice().to_vec())
        .collect();
    d.set_item("cylinder_tips0_W", tips)?;
    Ok(d)
}
