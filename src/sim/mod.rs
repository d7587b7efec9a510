//! The simulation: building a run from a scenario ([`setup`]) and the loop (plant step,
//! sensor sample, controller update, apply command, trace push).
pub mod run;
pub mod setup;

pub use setup::{build, Built, SetupError};
