//! The process's stop signals (SIGINT, SIGTERM, SIGHUP: Ctrl-C, and what Slurm, Kubernetes
//! and a closed terminal send), raised into the one [`StopFlag`] the CLI hands every run and
//! batch. The only process global of the stop path, at the front end where it belongs.
use crate::sim::StopFlag;
use std::sync::OnceLock;

static STOP: OnceLock<StopFlag> = OnceLock::new();

/// The CLI's stop flag, with the signal handlers installed at the first call.
pub fn stop() -> &'static StopFlag {
    STOP.get_or_init(|| {
        let flag = StopFlag::default();
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        for s in [SIGINT, SIGTERM, SIGHUP] {
            let _ = signal_hook::flag::register_usize(s, flag.cell(), s as usize);
        }
        flag
    })
}
