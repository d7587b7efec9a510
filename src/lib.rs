//! erector: co-simulation of a shield-TBM segment erector under hybrid
//! position/force/impedance control (paper `000_9b82d8dfd12a1f67`; design notes in `docs/DESIGN.md`).
//!
//! Data flow, one direction: URDF + scenario -> [`model`] (what the controller believes) and
//! [`plant`] (the rapier3d-f64 truth) -> [`sim`] loop (sense, control, record, step) ->
//! [`trace`] -> [`report`]. The modules are layered ([`LAYERS`]): each uses only modules of
//! its own layer or below (tested by `tests/layers.rs`).
#![allow(non_snake_case)] // frame letters carry meaning: X_WT, p_WT_W, J_WT_W

pub mod batch;
pub mod cli;
pub mod control;
pub mod dynamics;
pub mod error;
pub mod figures;
pub mod model;
pub mod output;
pub mod plant;
pub mod replay;
pub mod report;
pub mod ring;
pub mod scenario;
pub mod scene;
pub mod sensor;
pub mod sim;
pub mod trace;

/// The one scalar type of the project.
pub type Real = f64;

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
    &["cli"],
];
