//! Readers of finished outputs: the paper's figures, pass maps and ring figures, stills and
//! Rerun recordings of runs.
#![allow(non_snake_case)] // frame letters carry meaning: X_WT, p_WT_W, J_WT_W

pub use erector_batch::batch;
pub use erector_control::control;
pub use erector_core::{
    dynamics, error, model, plant, report, scenario, scene, sensor, sim, trace, Real,
};
pub use erector_output::output;
pub use erector_ring::ring;

pub mod figures;
pub mod replay;
