//! The paper's hybrid position/force/impedance controller (§3), behind erector-core's
//! [`sim::Controller`] seam: one controller among any a user plugs in.
#![allow(non_snake_case)] // frame letters carry meaning: X_WT, p_WT_W, J_WT_W

pub use erector_core::{
    dynamics, error, model, plant, report, scenario, scene, sensor, sim, trace, Real,
};

pub mod control;
