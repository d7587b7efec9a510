//! Batches of runs: Monte Carlo, sweeps, shards, the batch directory and its journal.
#![allow(non_snake_case)] // frame letters carry meaning: X_WT, p_WT_W, J_WT_W

pub use erector_control::control;
pub use erector_core::{
    dynamics, error, model, plant, report, scenario, scene, sensor, sim, trace, Real,
};
pub use erector_output::output;

pub mod batch;
