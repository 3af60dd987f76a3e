//! What the app could not do, typed to the end; the UI shows them in words through
//! [`h4_core::ErrorChain`].

use h4_core::{AssemblySide, ReferenceError, SimError};

/// Why the target cannot be reached or moved to.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TargetError {
    #[error("the target is out of reach")]
    Unreachable(#[from] ReferenceError),
    /// IK has an answer, but the robot could not get there from where it is built.
    #[error("the target is {}", .0.describe())]
    Assembly(AssemblySide),
    #[error("the move cannot start")]
    Move(#[from] SimError),
    #[error("no simulation is running")]
    NoSimulation,
}

/// Why an export did not happen.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error("the data cannot be written as JSON")]
    Json(#[from] serde_json::Error),
    #[error("could not write {path}")]
    Write {
        path: String,
        #[source]
        source: std::io::Error,
    },
    /// The browser refused (its own words).
    #[error("the browser refused: {0}")]
    Browser(String),
}

/// The error with its causes, as one line for a notice.
pub fn describe(e: &dyn std::error::Error) -> String {
    h4_core::ErrorChain(e).to_string()
}
