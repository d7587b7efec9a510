//! erector's bottom layers (docs/DESIGN.md §1): the error kinds and exit codes, the robot
//! model (URDF with its meshes, compiled), rigid-body dynamics on it (Pinocchio's Model/Data
//! split), the trace schema with its writer and reader, and the run report. Nothing here
//! knows the plant, a scenario file or a controller.
#![allow(non_snake_case)] // frame letters carry meaning: X_WT, p_WT_W, J_WT_W

pub mod dynamics;
pub mod error;
pub mod model;
pub mod report;
pub mod trace;

/// The one scalar type of the project.
pub type Real = f64;
