//! Errors of the solver: OpenFOAM's own, and input errors that name the file, the key and
//! the fix.

use crate::foam::FoamError;

/// Everything that stops a run.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// OpenFOAM stopped with a FatalError/FatalIOError.
    #[error("OpenFOAM: {0}")]
    Foam(#[from] FoamError),
    /// A setting of the case that cannot be used.
    #[error("{file}: `{key}`: {problem}\n    fix: {fix}")]
    Input {
        /// The file (relative to the case) holding the setting.
        file: String,
        /// The dictionary key (path) of the setting.
        key: String,
        /// What is wrong.
        problem: String,
        /// How to fix it.
        fix: String,
    },
    /// The command line cannot be used.
    #[error("{0}")]
    Usage(String),
}

impl Error {
    /// An input error.
    pub fn input(file: &str, key: &str, problem: impl Into<String>, fix: impl Into<String>) -> Self {
        Error::Input {
            file: file.to_string(),
            key: key.to_string(),
            problem: problem.into(),
            fix: fix.into(),
        }
    }
}

/// Result of the solver's functions.
pub type Result<T> = std::result::Result<T, Error>;
