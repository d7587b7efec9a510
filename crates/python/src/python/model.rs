//! `Simulation.model`: the controller's own rigid-body model of the erector (the URDF as
//! the controller believes it: mismatched from the truth as the scenario's model error
//! says, seeded by the run's seed). Gravity, mass matrix, bias, frame Jacobians and poses,
//! for a controller written in Python. It is not the truth.
use super::arrays::{mat, read_vector, v3, vec1};
use crate::dynamics::{self, jacobian::frame_jacobian, kinematics, DynData};
use crate::model::RobotModel;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The controller's model (its own scratch: calls do not touch the run).
#[pyclass(module = "erector")]
pub struct Model {
    model: RobotModel,
    data: DynData,
    names: Vec<String>,
    segment: usize,
    sensor: usize,
    q: Vec<f64>,
    qd: Vec<f64>,
    out: Vec<f64>,
}

impl Model {
    pub fn new(b: &crate::sim::Built) -> Model {
        let m = &b.controller_model;
        Model {
            data: DynData::new(m),
            names: m.joints.iter().map(|j| j.name.clone()).collect(),
            segment: b.segment_frame,
            sensor: b.sensor_frame,
            q: Vec::new(),
            qd: Vec::new(),
            out: vec![0.0; m.nq()],
            model: m.clone(),
        }
    }

    /// A frame by name: "segment" (T), "sensor" (S) or any URDF link.
    fn frame(&self, name: &str) -> PyResult<usize> {
        match name {
            "segment" => Ok(self.segment),
            "sensor" => Ok(self.sensor),
            n => self.model.frame_id(n).map_err(|_| {
                let all: Vec<&str> = self.model.frames.iter().map(|f| f.name.as_str()).collect();
                PyValueError::new_err(format!(
                    "no frame {n:?}: \"segment\", \"sensor\" or one of the URDF's links {all:?}"
                ))
            }),
        }
    }

    fn read_q(&mut self, q: &Bound<'_, PyAny>) -> PyResult<()> {
        read_vector(q, self.names.len(), "q", &self.names, &mut self.q)
    }
}

#[pymethods]
impl Model {
    /// The gravity vector φ(q) (N m or N per joint; paper eq. 1).
    fn gravity<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'_, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.read_q(q)?;
        dynamics::gravity(&self.model, &mut self.data, &self.q, &mut self.out);
        Ok(vec1(py, &self.out))
    }

    /// C(q, q̇)q̇ + φ(q), the bias of the equations of motion.
    fn bias<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.read_q(q)?;
        read_vector(qd, self.names.len(), "qd", &self.names, &mut self.qd)?;
        dynamics::bias(
            &self.model,
            &mut self.data,
            &self.q,
            &self.qd,
            &mut self.out,
        );
        Ok(vec1(py, &self.out))
    }

    /// The joint-space mass matrix D(q) (nq x nq; CRBA).
    fn mass_matrix<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'_, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.read_q(q)?;
        Ok(mat(
            py,
            dynamics::crba::crba(&self.model, &mut self.data, &self.q),
        ))
    }

    /// The frame Jacobian (6 x nq): rows [v; ω] in W, v of the frame's origin.
    #[pyo3(signature = (q, frame="segment"))]
    fn jacobian<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'_, PyAny>,
        frame: &str,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let f = self.frame(frame)?;
        self.read_q(q)?;
        Ok(mat(
            py,
            frame_jacobian(&self.model, &mut self.data, &self.q, f),
        ))
    }

    /// The frame's pose in W: (position (3,), rotation matrix (3, 3)).
    #[pyo3(signature = (q, frame="segment"))]
    fn frame_pose<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'_, PyAny>,
        frame: &str,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>)> {
        let f = self.frame(frame)?;
        self.read_q(q)?;
        kinematics::forward_kinematics(&self.model, &mut self.data, &self.q);
        let x = kinematics::frame_pose(&self.model, &self.data, f);
        Ok((v3(py, &x.pos), mat(py, &x.rot)))
    }

    #[getter]
    fn nq(&self) -> usize {
        self.names.len()
    }
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.names.clone()
    }
    /// Viscous damping per joint (N m s/rad or N s/m), as the model has it.
    #[getter]
    fn damping<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let d: Vec<f64> = self.model.joints.iter().map(|j| j.damping).collect();
        vec1(py, &d)
    }
    /// The URDF's effort limits (N m or N).
    #[getter]
    fn effort_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let d: Vec<f64> = self.model.joints.iter().map(|j| j.effort).collect();
        vec1(py, &d)
    }
    /// The URDF's speed limits (rad/s or m/s).
    #[getter]
    fn velocity_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let d: Vec<f64> = self.model.joints.iter().map(|j| j.velocity).collect();
        vec1(py, &d)
    }
    /// The frames' names (the URDF's links).
    #[getter]
    fn frames(&self) -> Vec<String> {
        self.model.frames.iter().map(|f| f.name.clone()).collect()
    }
}
