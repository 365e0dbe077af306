//! The class of a finished variant, for stability maps (docs/stability.md): exactly one of
//!
//! - **ran**: the run ended normally and kept the bounds: alpha in [-1e-6, 1 + 1e-6] and the
//!   liquid volume sum(eps_f alpha V) constant to 1e-8 relative at every step (from the
//!   case's surfaceElevation series, when it has one). No NaN/Inf, every grain below its
//!   physical speed bound and no grain dropped are checked by the solver itself, which stops
//!   the run otherwise (src/coupling/health.rs), and a run OpenFOAM's FPE trap stops fails;
//! - **refused**: stopped before the first step by the preflight check, which names the
//!   limit and the fix;
//! - **failed**: any other stop (a crash, a guard, bad input), or a bound broken.

use super::metrics::{glob, read_table};
use super::runner::Status;
use std::path::Path;

/// Alpha may leave [0, 1] by this much (absolute).
pub const ALPHA_TOL: f64 = 1e-6;
/// The liquid volume may change by this much (relative).
pub const VOLUME_TOL: f64 = 1e-8;

/// The classes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Class {
    /// Ran and kept the bounds.
    Ran,
    /// Refused before the first step.
    Refused,
    /// Crashed, stopped, or broke a bound.
    Failed,
    /// Not run (yet).
    Pending,
}

impl Class {
    /// The name in the CSV files.
    pub fn name(self) -> &'static str {
        match self {
            Class::Ran => "ran",
            Class::Refused => "refused",
            Class::Failed => "failed",
            Class::Pending => "pending",
        }
    }
}

/// The marker of a refusal in the solver's error.
const REFUSED: &str = "refused by the preflight check: ";

/// The class of the variant with `status` whose case folder is `case`, and the reason.
pub fn classify(status: Option<&Status>, case: &Path) -> (Class, String) {
    let Some(st) = status else {
        return (Class::Pending, String::new());
    };
    match st.state.as_str() {
        "done" => bounds(case),
        "failed" => {
            if let Some(i) = st.error.find(REFUSED) {
                let rest = &st.error[i + REFUSED.len()..];
                (
                    Class::Refused,
                    rest.lines().next().unwrap_or("").to_string(),
                )
            } else {
                (Class::Failed, solver_error(&st.error))
            }
        }
        _ => (Class::Pending, String::new()),
    }
}

/// The solver's own message in a failed command's error (the line after `error:`), else
/// the error's first line.
fn solver_error(error: &str) -> String {
    let lines: Vec<&str> = error.lines().collect();
    if let Some(i) = lines.iter().position(|l| l.trim_end().ends_with("error:")) {
        if let Some(next) = lines.get(i + 1) {
            return next.trim().to_string();
        }
    }
    lines.first().map_or(String::new(), |l| l.to_string())
}

/// Ran, or failed with the bound it broke.
fn bounds(case: &Path) -> (Class, String) {
    let Some(file) = glob(
        case,
        "postProcessing/surfaceElevation/*/surfaceElevation.dat",
    )
    .into_iter()
    .next_back() else {
        return (
            Class::Ran,
            "no surfaceElevation series: bounds not checked".into(),
        );
    };
    let table = match read_table(&file) {
        Ok(t) => t,
        Err(e) => return (Class::Failed, format!("unreadable series: {e}")),
    };
    let col = |n: &str| table.names.iter().position(|x| x == n);
    let (Some(lo), Some(hi), Some(vol)) = (col("alphaMin"), col("alphaMax"), col("liquidVolume"))
    else {
        return (
            Class::Failed,
            "the series has no alphaMin, alphaMax or liquidVolume column".into(),
        );
    };
    let (mut a_lo, mut a_hi, mut drift) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    let v0 = table.rows.first().map_or(0.0, |r| r[vol]);
    for r in &table.rows {
        if !(r[lo].is_finite() && r[hi].is_finite() && r[vol].is_finite()) {
            return (
                Class::Failed,
                "NaN or Inf in the surfaceElevation series".into(),
            );
        }
        a_lo = a_lo.min(r[lo]);
        a_hi = a_hi.max(r[hi]);
        if v0 != 0.0 {
            drift = drift.max(((r[vol] - v0) / v0).abs());
        }
    }
    if a_lo < -ALPHA_TOL || a_hi > 1.0 + ALPHA_TOL {
        return (
            Class::Failed,
            format!("alpha in [{a_lo:e}, {a_hi:e}], outside [0, 1] by more than {ALPHA_TOL:e}"),
        );
    }
    if drift > VOLUME_TOL {
        return (
            Class::Failed,
            format!("liquid volume changed by {drift:e} (relative), more than {VOLUME_TOL:e}"),
        );
    }
    (
        Class::Ran,
        format!(
            "alpha in [{a_lo:.3e}, 1 + {:.3e}], liquid volume within {drift:.3e}",
            a_hi - 1.0
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    fn status(state: &str, error: &str) -> Status {
        Status {
            state: state.into(),
            wall_time: 1.0,
            cpu_time: 1.0,
            error: error.into(),
            parameters: BTreeMap::new(),
        }
    }

    #[test]
    fn classes_from_status_and_series() {
        let dir = tempfile::tempdir().unwrap();
        let case = dir.path();
        assert_eq!(classify(None, case).0, Class::Pending);
        let refused = status(
            "failed",
            "`cfdemSolverVOF` failed (exit status: 1); last lines of log.cfdemSolverVOF:\n--> cfdemSolverVOF: error:\n    ../DEM/in.liggghts_run: `fix couple/cfd/force`: refused by the preflight check: grain type 1 ...: deltaT = 2.8 tau_p\n        fix: use ...",
        );
        let (c, why) = classify(Some(&refused), case);
        assert_eq!(c, Class::Refused);
        assert!(why.starts_with("grain type 1"), "{why}");
        let crashed = status(
            "failed",
            "`cfdemSolverVOF` failed (exit status: 1); last lines of log.cfdemSolverVOF:\n--> cfdemSolverVOF: error:\n    constant/couplingProperties: `forceModels`: particle 1 moves at 2 m/s",
        );
        let (c, why) = classify(Some(&crashed), case);
        assert_eq!(c, Class::Failed);
        assert!(why.contains("particle 1 moves"), "{why}");
        let done = status("done", "");
        assert_eq!(classify(Some(&done), case).0, Class::Ran, "no series");
        let series = case.join("postProcessing/surfaceElevation/0");
        std::fs::create_dir_all(&series).unwrap();
        let write = |rows: &str| {
            std::fs::write(
                series.join("surfaceElevation.dat"),
                format!("# Time centre liquidVolume alphaMin alphaMax\n{rows}"),
            )
            .unwrap()
        };
        write("0 0.1 1.0 0 1\n0.1 0.1 1.000000001 -1e-9 1.0000001\n");
        assert_eq!(classify(Some(&done), case).0, Class::Ran);
        write("0 0.1 1.0 0 1\n0.1 0.1 1.0 0 1.00001\n");
        let (c, why) = classify(Some(&done), case);
        assert_eq!(c, Class::Failed);
        assert!(why.contains("alpha in"), "{why}");
        write("0 0.1 1.0 0 1\n0.1 0.1 1.0001 0 1\n");
        let (c, why) = classify(Some(&done), case);
        assert_eq!(c, Class::Failed);
        assert!(why.contains("liquid volume"), "{why}");
    }
}
