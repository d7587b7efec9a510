//! The simulation: building a run from a scenario ([`setup`]) and the loop (plant step,
//! sensor sample, controller update, apply command, trace push).
pub mod fixtures;
pub mod run;
pub mod setup;
mod stages;

pub use setup::{build, Built, SetupError};

use std::sync::atomic::{AtomicBool, Ordering};

/// Set by Ctrl-C (SIGINT): runs stop at their next controller sample and report themselves
/// incomplete; batches keep what finished.
pub static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Installs the Ctrl-C handler (once; later calls do nothing).
pub fn install_interrupt_handler() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::SeqCst));
    });
}

pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::Relaxed)
}
