//! The simulation: building a run from a scenario ([`setup`]) and the loop (plant step,
//! sensor sample, controller update, apply command, trace push).
pub mod fixtures;
mod joints;
pub mod run;
pub mod run_start;
pub mod setup;
mod stages;

pub use run_start::RunStart;
pub use setup::{build, Built, SetupError};

use std::sync::atomic::{AtomicUsize, Ordering};

/// The number of the stop signal received (SIGINT, SIGTERM or SIGHUP: Ctrl-C, and what Slurm,
/// Kubernetes and a closed terminal send), 0 if none: runs stop at their next controller
/// sample and report themselves incomplete; batches start no further run and keep what
/// finished.
pub static STOP_SIGNAL: AtomicUsize = AtomicUsize::new(0);

/// Installs the handlers of the stop signals (once; later calls do nothing).
pub fn install_interrupt_handler() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        for s in [SIGINT, SIGTERM, SIGHUP] {
            let _ = signal_hook::flag::register_usize(s, &STOP_SIGNAL, s as usize);
        }
    });
}

pub fn interrupted() -> bool {
    STOP_SIGNAL.load(Ordering::Relaxed) != 0
}

/// The stop signal's name and number, if one arrived.
pub fn stop_signal() -> Option<(&'static str, i32)> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    match STOP_SIGNAL.load(Ordering::Relaxed) as i32 {
        0 => None,
        s if s == SIGINT => Some(("SIGINT", s)),
        s if s == SIGTERM => Some(("SIGTERM", s)),
        s if s == SIGHUP => Some(("SIGHUP", s)),
        s => Some(("signal", s)),
    }
}
