//! erector: co-simulation of a shield-TBM segment erector under hybrid
//! position/force/impedance control (paper `000_9b82d8dfd12a1f67`; design notes in `docs/DESIGN.md`).
//!
//! Data flow, one direction: URDF + scenario -> [`model`] (what the controller believes) and
//! [`plant`] (the rapier3d-f64 truth) -> [`sim`] loop (sense, control, record, step) ->
//! [`trace`] -> [`report`]. The modules are layered ([`LAYERS`]): each uses only modules of
//! its own layer or below (tested by `tests/layers.rs`). The layers are crates of the
//! workspace (`crates/`, [`CRATES`]), so Cargo itself refuses an upward use between crates;
//! this crate is the CLI and re-exports every module under one name.
#![allow(non_snake_case)] // frame letters carry meaning: X_WT, p_WT_W, J_WT_W

pub use erector_figures::{
    batch, control, dynamics, error, figures, model, output, plant, replay, report, ring, scenario,
    scene, sensor, sim, trace, Real,
};

pub mod cli;

/// The layers of `src/`, bottom first: a module may use its own layer and those below.
pub const LAYERS: &[&[&str]] = &[
    &["error"],
    &["model", "trace", "report"],
    &["dynamics", "scenario"],
    &["scene", "sensor", "output"],
    &["plant"],
    &["sim"],
    &["control"],
    &["batch", "replay", "figures", "ring"],
    &["cli", "python"],
];

/// The workspace's crates, bottom first, and the modules each holds.
pub const CRATES: &[(&str, &[&str])] = &[
    (
        "erector-model",
        &["error", "model", "dynamics", "trace", "report"],
    ),
    (
        "erector-core",
        &["scenario", "scene", "sensor", "plant", "sim"],
    ),
    ("erector-control", &["control"]),
    ("erector-output", &["output"]),
    ("erector-batch", &["batch"]),
    ("erector-ring", &["ring"]),
    ("erector-figures", &["figures", "replay"]),
    ("erector", &["cli"]),
    // the Python package's extension (a workspace member outside the default members)
    ("erector-python", &["python"]),
];
