//! The errors a command can end with, and the one place that turns them into exit codes.
//!
//! | code | meaning |
//! |---|---|
//! | 0 | ok |
//! | 1 | a run completed but failed its criteria, or diverged |
//! | 2 | bad input: one line naming the file and the key or element |
//! | 70 | an internal error (a bug: please report it) |
//! | 74 | an I/O or environment failure: the path and what was being done |
//! | 130, 143, 129 | stopped by SIGINT (Ctrl-C), SIGTERM, SIGHUP; what finished is kept |
//!
//! Loading returns these as values (Drake's user-input tier); invariants are `assert!`.
use std::path::{Path, PathBuf};

/// What a command can fail with.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input (scenario, URDF, sweep, trace, command line): exit 2.
    #[error("{0}")]
    Input(String),
    /// A run that completed but failed its criteria or diverged: exit 1.
    #[error("{0}")]
    RunFailed(String),
    /// Stopped by a signal (its number); the message says what was kept: exit 128 + signal
    /// (130 SIGINT, 143 SIGTERM, 129 SIGHUP).
    #[error("{1}")]
    Interrupted(i32, String),
    /// Reading or writing `path` failed while doing `action`: exit 74.
    #[error("{}: {action}: {err}", path.display())]
    Io {
        path: PathBuf,
        action: String,
        /// The OS error (not a `source`: the message already ends with it).
        err: std::io::Error,
    },
}

pub type Result<T> = std::result::Result<T, Error>;

/// Exit codes, as the table above.
pub mod exit {
    pub const OK: u8 = 0;
    pub const RUN_FAILED: u8 = 1;
    pub const BAD_INPUT: u8 = 2;
    pub const INTERNAL: u8 = 70;
    pub const IO: u8 = 74;
    /// 128 + the signal: SIGINT 130 (SIGTERM 143, SIGHUP 129).
    pub const INTERRUPTED: u8 = 130;
}

impl Error {
    pub fn input(msg: impl Into<String>) -> Error {
        Error::Input(msg.into())
    }

    pub fn io(
        path: impl Into<PathBuf>,
        action: impl Into<String>,
        source: std::io::Error,
    ) -> Error {
        Error::Io {
            path: path.into(),
            action: action.into(),
            err: source,
        }
    }

    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Input(_) => exit::BAD_INPUT,
            Error::RunFailed(_) => exit::RUN_FAILED,
            Error::Interrupted(s, _) => (128 + s).clamp(129, 255) as u8,
            Error::Io { .. } => exit::IO,
        }
    }
}

/// The exit code of any error a command returns: ours by kind; a bare I/O error (one that
/// escaped without its path) is still an I/O failure; anything else is internal.
pub fn exit_code(e: &anyhow::Error) -> u8 {
    if let Some(x) = e.downcast_ref::<Error>() {
        return x.exit_code();
    }
    if e.downcast_ref::<std::io::Error>().is_some() {
        return exit::IO;
    }
    exit::INTERNAL
}

/// Attaches a path and an action to an I/O result: `fs::write(p, s).at(p, "writing")?`.
pub trait IoContext<T> {
    fn at(self, path: &Path, action: &str) -> Result<T>;
}

impl<T> IoContext<T> for std::io::Result<T> {
    fn at(self, path: &Path, action: &str) -> Result<T> {
        self.map_err(|e| Error::io(path, action, e))
    }
}
