//! What the reports of `foamCompare` share: the output macro, the checks of option values,
//! the legend label of a case.

use super::check::Check;
use super::error::{Error, Result};
use std::path::Path;

/// `writeln!` into a report that ignores a closed output (e.g. stdout piped into `head`).
macro_rules! out {
    ($w:expr, $($arg:tt)*) => {{
        #[allow(unused_imports)]
        use std::io::Write as _;
        let _ = writeln!($w, $($arg)*);
    }};
}
pub(crate) use out;

/// Two numbers `A:B` of the command line (heights, `RE:TOL`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pair(pub f64, pub f64);

impl std::str::FromStr for Pair {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        let (a, b) = s
            .split_once(':')
            .ok_or_else(|| Error::Invalid(format!("expected A:B (two numbers), got `{s}`")))?;
        let num = |x: &str| {
            x.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| Error::Invalid(format!("`{x}` is not a finite number")))
        };
        Ok(Pair(num(a)?, num(b)?))
    }
}

/// The last path component, for a legend label.
pub fn folder_name(p: &Path) -> String {
    std::fs::canonicalize(p)
        .ok()
        .and_then(|c| c.file_name().map(|n| n.to_string_lossy().into_owned()))
        .unwrap_or_else(|| p.display().to_string())
}

/// A positive finite number, or an error naming the option.
pub fn positive(what: &str, v: Option<f64>) -> Result<Option<f64>> {
    match v {
        Some(x) if !(x > 0.0 && x.is_finite()) => Err(Error::Invalid(format!(
            "{what} must be a positive number, got {x}"
        ))),
        _ => Ok(v),
    }
}

/// A check of `measured` against `reference` within `rel` (relative).
pub fn rel_check(name: String, measured: f64, reference: f64, rel: f64) -> Check {
    Check {
        name,
        measured,
        reference,
        tol: rel * reference.abs(),
        note: None,
    }
}

/// A number >= 0 (finite), or an error naming the option.
pub fn non_negative(what: &str, v: Option<f64>) -> Result<Option<f64>> {
    match v {
        Some(x) if !(x >= 0.0 && x.is_finite()) => Err(Error::Invalid(format!(
            "{what} must be a finite number >= 0, got {x}"
        ))),
        _ => Ok(v),
    }
}
