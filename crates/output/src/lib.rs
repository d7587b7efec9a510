//! Run directories: atomic writes, the lock, the scenario copy, the trace and the summary
//! written last, and the check every reader makes of a finished one.
#![allow(non_snake_case)] // frame letters carry meaning: X_WT, p_WT_W, J_WT_W

pub use erector_core::{
    dynamics, error, model, plant, report, scenario, scene, sensor, sim, trace, Real,
};

pub mod output;
