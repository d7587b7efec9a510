//! The simulation: building a run from a scenario ([`setup`]) and the loop (plant step,
//! sensor sample, controller update, apply command, trace push).
mod checks;
pub mod controller;
pub mod fixtures;
mod joints;
pub mod run;
pub mod run_start;
pub mod setup;
mod stages;

pub use controller::{Controller, Diagnostics, Estimate, Measurements};
pub use run::Simulation;
pub use run_start::RunStart;
pub use setup::{build, Built, SetupError};

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

/// A stop request shared by whoever may ask a run to stop (a signal handler, a batch, a
/// Python caller) and the runs that honour it (issue 29: passed in, not a process global).
/// It holds the signal's number (0: none): runs stop at their next controller sample and
/// report themselves incomplete; batches start no further run and keep what finished.
#[derive(Debug, Clone, Default)]
pub struct StopFlag(Arc<AtomicUsize>);

impl StopFlag {
    /// The number a signal handler stores into (`signal_hook::flag::register_usize`).
    pub fn cell(&self) -> Arc<AtomicUsize> {
        self.0.clone()
    }

    /// Asks for a stop, as signal `sig` would.
    pub fn raise(&self, sig: usize) {
        self.0.store(sig, Ordering::Relaxed);
    }

    pub fn raised(&self) -> bool {
        self.0.load(Ordering::Relaxed) != 0
    }

    /// The stop signal's name and number, if one arrived.
    pub fn signal(&self) -> Option<(&'static str, i32)> {
        // POSIX numbers (signal-hook's consts are these on Linux)
        match self.0.load(Ordering::Relaxed) as i32 {
            0 => None,
            2 => Some(("SIGINT", 2)),
            15 => Some(("SIGTERM", 15)),
            1 => Some(("SIGHUP", 1)),
            s => Some(("signal", s)),
        }
    }
}
