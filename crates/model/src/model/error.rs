//! Loading errors: each names the file and the URDF element at fault.
use std::path::PathBuf;

/// What is wrong with a URDF, naming the element.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UrdfIssue {
    #[error("cannot read the file: {0}")]
    Unreadable(String),
    /// The read failed for an environment reason (the OS error: too many open files, an I/O
    /// error): an I/O failure (exit 74), not bad input.
    #[error("reading the file: {}", std::io::Error::from_raw_os_error(*.0))]
    ReadFailed(i32),
    #[error("invalid URDF/XML: {0}")]
    Parse(String),
    #[error("the robot has no links")]
    NoLinks,
    #[error("link '{0}' is defined twice")]
    DuplicateLink(String),
    #[error("joint '{0}' is defined twice")]
    DuplicateJoint(String),
    #[error("joint '{joint}': {role} link '{link}' does not exist")]
    MissingLink {
        joint: String,
        role: &'static str,
        link: String,
    },
    #[error("link '{link}' is the child of two joints ('{first}' and '{second}')")]
    TwoParents {
        link: String,
        first: String,
        second: String,
    },
    #[error("the joints form a cycle through link '{0}'")]
    Cycle(String),
    #[error("the robot has several root links: {0}")]
    SeveralRoots(String),
    #[error("link '{link}': mass {mass} must be finite and positive")]
    BadMass { link: String, mass: f64 },
    #[error("link '{link}': inertia has a non-finite entry")]
    NonFiniteInertia { link: String },
    #[error(
        "link '{link}': inertia tensor is not positive definite (principal moments {moments:?})"
    )]
    InertiaNotPositive { link: String, moments: [f64; 3] },
    #[error("link '{link}': inertia breaks the triangle inequality (principal moments {moments:?}: each must be <= the sum of the other two)")]
    InertiaTriangle { link: String, moments: [f64; 3] },
    #[error("joint '{joint}': type '{kind}' is not supported (use revolute, continuous, prismatic or fixed)")]
    UnsupportedJoint { joint: String, kind: String },
    #[error("joint '{joint}': axis {axis:?} has zero or non-finite length")]
    ZeroAxis { joint: String, axis: [f64; 3] },
    #[error("joint '{joint}': lower limit {lower} is above upper limit {upper}")]
    LimitOrder {
        joint: String,
        lower: f64,
        upper: f64,
    },
    #[error("joint '{joint}': {what} limit {value} must be >= 0 (0 or absent = unlimited)")]
    NegativeLimit {
        joint: String,
        what: &'static str,
        value: f64,
    },
    #[error("joint '{joint}': {what} {value} is not finite")]
    NonFinite {
        joint: String,
        what: &'static str,
        value: f64,
    },
    #[error("link '{link}': {what} is not finite")]
    NonFiniteLink { link: String, what: &'static str },
    #[error("link '{link}' (moved by joint '{joint}') has no mass: a moving body needs mass > 0")]
    MasslessBody { link: String, joint: String },
    #[error("link '{link}': mesh '{filename}': {issue}")]
    Mesh {
        link: String,
        filename: String,
        /// Boxed: keeps every model error small (clippy's `result_large_err`).
        issue: Box<super::MeshIssue>,
    },
    #[error("frame '{0}' is not a link of this robot")]
    MissingFrame(String),
}

/// A URDF error with the file it came from.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}: {issue}", file.as_ref().map(|f| f.display().to_string()).unwrap_or_else(|| "<urdf>".into()))]
pub struct ModelError {
    pub file: Option<PathBuf>,
    pub issue: UrdfIssue,
}

impl ModelError {
    pub fn new(issue: UrdfIssue) -> Self {
        ModelError { file: None, issue }
    }
    pub fn in_file(mut self, file: impl Into<PathBuf>) -> Self {
        self.file = Some(file.into());
        self
    }
}

/// Bad input of kind `Model`, the error kept (no scenario key: a URDF names elements); a
/// URDF or mesh the OS failed to read (too many open files, an I/O error) is an I/O
/// failure (exit 74) naming the file.
impl From<ModelError> for crate::error::Error {
    fn from(e: ModelError) -> Self {
        match (&e.issue, &e.file) {
            (UrdfIssue::ReadFailed(os), Some(f)) => crate::error::read_failed(f, *os),
            (UrdfIssue::Mesh { issue, .. }, _) => match **issue {
                super::MeshIssue::ReadFailed { ref path, os } => {
                    crate::error::read_failed(path, os)
                }
                _ => crate::error::Error::invalid(crate::error::InputKind::Model, None, e),
            },
            _ => crate::error::Error::invalid(crate::error::InputKind::Model, None, e),
        }
    }
}
