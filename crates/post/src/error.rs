//! Error type of the post-processing tools.

use std::path::PathBuf;

/// Everything that can go wrong while reading cases and comparing them.
///
/// Every variant names the file or folder concerned, so that the message printed by
/// `foamCompare` tells the user what to fix.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file or folder could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The file is an OpenFOAM binary file.
    #[error(
        "{path}: the file is in binary format, only ascii is read: set `writeFormat ascii;` \
         in system/controlDict and re-run the case (or convert it with `foamFormatConvert`)"
    )]
    Binary {
        /// The file.
        path: PathBuf,
    },
    /// The file is gzip-compressed.
    #[error(
        "{path}: the file is compressed: set `writeFormat ascii;` and `writeCompression off;` \
         in system/controlDict and re-run the case (or gunzip the files)"
    )]
    Compressed {
        /// The file.
        path: PathBuf,
    },
    /// The file's contents do not follow the expected syntax.
    #[error("{path}:{line}: {msg}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// 1-based line number where the problem was seen.
        line: usize,
        /// What is wrong.
        msg: String,
    },
    /// A file or folder that is needed does not exist, or holds nothing usable.
    #[error("{path}: {msg}")]
    Missing {
        /// The file or folder.
        path: PathBuf,
        /// What is missing and how to make it.
        msg: String,
    },
    /// The data read are inconsistent (sizes differ, no common times, ...).
    #[error("{0}")]
    Invalid(String),
    /// Drawing into a plot failed (reported as an [`Error::Plot`] naming the file).
    #[error("{0}")]
    Draw(String),
    /// Drawing or writing a plot failed.
    #[error("plot {path}: {msg}")]
    Plot {
        /// The image file.
        path: PathBuf,
        /// What went wrong.
        msg: String,
    },
}

/// Result type of the post-processing tools.
pub type Result<T> = std::result::Result<T, Error>;

/// The errors of the crate's readers (crates/text/src/foam_text): a syntax error keeps its file and line.
impl From<cfdem_text::error::Error> for Error {
    fn from(e: cfdem_text::error::Error) -> Self {
        match e {
            cfdem_text::error::Error::Syntax { path, line: 0, msg } => Error::Missing { path, msg },
            cfdem_text::error::Error::Syntax { path, line, msg } => {
                Error::Parse { path, line, msg }
            }
            e => Error::Invalid(e.to_string()),
        }
    }
}

/// An [`Error::Parse`] at `line` of `path`.
pub(crate) fn parse_error(path: &std::path::Path, line: usize, msg: impl Into<String>) -> Error {
    Error::Parse {
        path: path.to_path_buf(),
        line,
        msg: msg.into(),
    }
}

impl Error {
    /// An [`Error::Io`] for `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}
