//! The `erector` Python package's extension module, `erector._erector` (issue 32): the
//! plant, the built-in controller, runs and batches of the workspace's crates, driven from
//! Python through PyO3, with numpy arrays. The Python side (`python/erector/`) wraps it:
//! structured trace arrays, `to_pandas`, the Gymnasium environment.
//!
//! Nothing below this crate knows Python: it uses the core's public API only (the owning
//! `Simulation`, the `Controller` seam, the in-memory trace sink).
#![allow(non_snake_case)] // frame letters carry meaning: X_WT, p_WT_W, J_WT_W

pub use erector_batch::{
    batch, control, dynamics, error, model, output, plant, report, scenario, scene, sensor, sim,
    trace, Real,
};

pub mod python;
