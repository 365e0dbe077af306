//! Errors of the solver: OpenFOAM's own, and input errors that name the file, the key and
//! the fix.

use crate::foam::FoamError;

/// Everything that stops a run.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// OpenFOAM stopped with a FatalError/FatalIOError.
    #[error("OpenFOAM: {}", with_hint(&.0.message))]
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
    /// Several settings of one file that cannot be used, reported together.
    #[error("{file}: {}", list_issues(.issues))]
    Inputs {
        /// The file (relative to the case) holding the settings.
        file: String,
        /// Each setting, what is wrong with it and the fix.
        issues: Vec<Issue>,
    },
    /// The command line cannot be used.
    #[error("{0}")]
    Usage(String),
}

/// One setting of [`Error::Inputs`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Issue {
    /// The dictionary key (path) of the setting.
    pub key: String,
    /// What is wrong.
    pub problem: String,
    /// How to fix it.
    pub fix: String,
}

/// "N settings cannot be used:" and one entry per issue, each with its fix.
fn list_issues(issues: &[Issue]) -> String {
    let head = match issues.len() {
        1 => "1 setting cannot be used:".to_string(),
        n => format!("{n} settings cannot be used:"),
    };
    let items: String = issues
        .iter()
        .map(|i| format!("\n    `{}`: {}\n        fix: {}", i.key, i.problem, i.fix))
        .collect();
    head + &items
}

impl Error {
    /// An input error.
    pub fn input(
        file: &str,
        key: &str,
        problem: impl Into<String>,
        fix: impl Into<String>,
    ) -> Self {
        Error::Input {
            file: file.to_string(),
            key: key.to_string(),
            problem: problem.into(),
            fix: fix.into(),
        }
    }
}

/// OpenFOAM's message with a fix, unless the message already gives one.
fn with_hint(message: &str) -> String {
    if message.contains("fix:") {
        message.to_string()
    } else {
        format!("{message}\n    fix: {}", foam_hint(message))
    }
}

/// A fix for the common OpenFOAM start-up errors.
fn foam_hint(message: &str) -> String {
    if message.contains("cannot open case directory") {
        "run cfdemSolverVOF inside an OpenFOAM case folder, or pass `-case <folder>`".into()
    } else if let Some(rest) = message.split("cannot find file \"").nth(1) {
        let path = rest.split('"').next().unwrap_or(rest);
        format!(
            "create {path}: an interFoam-type case needs 0/U, 0/p_rgh, 0/alpha.<phase> (setFields), \
             constant/transportProperties, constant/g and system/controlDict, fvSchemes, fvSolution"
        )
    } else if message.contains("directory \"polyMesh\"") {
        "create the mesh first (blockMesh, or the steps of the case's Allrun)".into()
    } else if message.contains("from objectRegistry") && message.contains("failed") {
        "a boundary condition or function object of the case needs this field, which \
         cfdemSolverVOF does not provide: replace that condition (see the OpenFOAM message)"
            .into()
    } else if message.contains("file:") {
        "correct the entry at the file and line named above".into()
    } else if message.contains("keyword") && message.contains("undefined") {
        "add the missing keyword to the dictionary named above".into()
    } else {
        "see OpenFOAM's message above".into()
    }
}

/// Result of the solver's functions.
pub type Result<T> = std::result::Result<T, Error>;
