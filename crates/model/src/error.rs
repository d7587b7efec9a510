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
//! | 141 | standard output closed (128 + SIGPIPE): a quiet stop (`cli::out`) |
//!
//! Loading returns these as values (Drake's user-input tier); invariants are `assert!`.
use std::path::{Path, PathBuf};

pub mod input;

/// What a command can fail with.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input (scenario, URDF, sweep, trace, command line): exit 2.
    #[error("{0}")]
    Input(String),
    /// Bad input a loader refused with its own error, kept whole: exit 2, as `Input`; the
    /// message is that error's.
    ///
    /// This layer cannot name the loaders' error types (`ModelError` is in `model`,
    /// `ScenarioError` in `scenario`, `SetupError` in `sim`, all above it in
    /// [`crate::LAYERS`]), and moving them here would pull every layer's vocabulary into
    /// layer 0. So the error travels boxed as `dyn Error + Send + Sync`, with the two
    /// things a caller matches on without knowing the type: which loader refused it
    /// ([`InputKind`]) and the scenario key at fault where the error has one. Each loader's
    /// own `From` impl (next to its type) fills them in; a caller above that layer gets the
    /// type back with [`Error::downcast_ref`] (a Python exception class or an FMI status by
    /// kind, its message from the key). It is not the error's `source()`: the message
    /// already is the inner error's, and `{:#}` would print it twice.
    #[error("{err}")]
    Invalid {
        kind: InputKind,
        /// The scenario key at fault (`robot.q_start`), when the error names one as data.
        key: Option<String>,
        err: Box<dyn std::error::Error + Send + Sync>,
    },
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

/// Which loader refused an input ([`Error::Invalid`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum InputKind {
    /// The URDF and its meshes (`model::ModelError`).
    Model,
    /// The scenario file or an override (`scenario::ScenarioError`).
    Scenario,
    /// A scenario that loads but cannot start a run (`sim::SetupError`).
    Setup,
    /// A sweep file (`batch::sweep::SweepError`).
    Sweep,
}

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

    /// A loader's error, its kind and key: see [`Error::Invalid`].
    pub fn invalid(
        kind: InputKind,
        key: Option<String>,
        err: impl std::error::Error + Send + Sync + 'static,
    ) -> Error {
        Error::Invalid {
            kind,
            key,
            err: Box::new(err),
        }
    }

    /// Bad input (exit 2), as a string or as a loader's error.
    pub fn is_input(&self) -> bool {
        matches!(self, Error::Input(_) | Error::Invalid { .. })
    }

    /// The loader that refused the input, for an [`Error::Invalid`].
    pub fn input_kind(&self) -> Option<InputKind> {
        match self {
            Error::Invalid { kind, .. } => Some(*kind),
            _ => None,
        }
    }

    /// The scenario key at fault, when the loader's error names one.
    pub fn key(&self) -> Option<&str> {
        match self {
            Error::Invalid { key, .. } => key.as_deref(),
            _ => None,
        }
    }

    /// The loader's own error, if it is a `T`: `e.downcast_ref::<SetupError>()`.
    pub fn downcast_ref<T: std::error::Error + 'static>(&self) -> Option<&T> {
        match self {
            Error::Invalid { err, .. } => err.downcast_ref::<T>(),
            _ => None,
        }
    }

    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Input(_) | Error::Invalid { .. } => exit::BAD_INPUT,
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

/// The OS error of a failed read of an input file when it is the environment's failure,
/// not the input's (issue 31): too many open files, an I/O error, no memory (exit 74, with
/// the path and the action); `None` when it is the input's (the file is missing, not
/// readable by this user, a directory, not UTF-8: exit 2, as the loader words it).
pub fn environment_failure(e: &std::io::Error) -> Option<i32> {
    use std::io::ErrorKind as K;
    let input = matches!(
        e.kind(),
        K::NotFound
            | K::PermissionDenied
            | K::InvalidData
            | K::InvalidInput
            | K::UnexpectedEof
            | K::IsADirectory
            | K::NotADirectory
    );
    e.raw_os_error().filter(|_| !input)
}

/// A read of `path` that failed with the OS error `os` for an environment reason
/// ([`environment_failure`]): exit 74, `PATH: reading the file: Too many open files (os
/// error 24)`.
pub fn read_failed(path: impl Into<PathBuf>, os: i32) -> Error {
    Error::io(
        path,
        "reading the file",
        std::io::Error::from_raw_os_error(os),
    )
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
