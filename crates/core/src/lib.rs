//! erector's core: the scenario's typed configuration, the scene's geometry, the sensors,
//! the rapier3d-f64 plant (the truth), and the loop: the [`sim::Controller`] seam and the
//! owning [`sim::Simulation`] that any controller, front end or procedure drives.
#![allow(non_snake_case)] // frame letters carry meaning: X_WT, p_WT_W, J_WT_W

// the lower crate's modules under this crate's root, so that `crate::model` reads the same
// in every crate of the workspace
pub use erector_model::{dynamics, error, model, report, trace, Real};

pub mod plant;
pub mod scenario;
pub mod scene;
pub mod sensor;
pub mod sim;
