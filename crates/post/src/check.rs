//! Pass/fail checks printed as `CHECK <name> measured=<x> reference=<y> tol=<t> PASS|FAIL`.

use std::fmt;
use std::str::FromStr;

/// A tolerance, optionally restricted to the write times `t <= t_max`: `TOL[:TMAX]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TolSpec {
    /// Largest accepted deviation from the reference value.
    pub tol: f64,
    /// Only write times up to this one are checked (all if `None`).
    pub t_max: Option<f64>,
}

impl TolSpec {
    /// Whether the write time `t` is within the checked range.
    pub fn covers(&self, t: f64) -> bool {
        self.t_max
            .is_none_or(|m| t <= m + super::case::TIME_MATCH_REL_TOL * m.abs())
    }

    /// Suffix naming the time range in a check name: `[t<=0.2]` or `[all]`.
    pub fn range_label(&self) -> String {
        match self.t_max {
            Some(m) => format!("[t<={m}]"),
            None => "[all]".into(),
        }
    }
}

impl FromStr for TolSpec {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let (tol, t_max) = match s.split_once(':') {
            Some((a, b)) => (a, Some(b)),
            None => (s, None),
        };
        let tol: f64 = tol
            .trim()
            .parse()
            .map_err(|_| format!("`{s}`: expected TOL or TOL:TMAX, e.g. 1e-4:0.2"))?;
        if !(tol >= 0.0 && tol.is_finite()) {
            return Err(format!("`{s}`: the tolerance must be a finite number >= 0"));
        }
        let t_max = match t_max {
            None => None,
            Some(m) => Some(
                m.trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|m| m.is_finite())
                    .ok_or_else(|| format!("`{s}`: TMAX must be a number, e.g. 1e-4:0.2"))?,
            ),
        };
        Ok(TolSpec { tol, t_max })
    }
}

/// The outcome of one check.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// Name printed after `CHECK`, without spaces.
    pub name: String,
    /// The measured value: the worst over the times checked, `inf` if data were missing.
    pub measured: f64,
    /// The value it is compared with.
    pub reference: f64,
    /// Largest accepted `|measured - reference|`.
    pub tol: f64,
    /// Why the measurement is incomplete, if it is (printed separately on stderr).
    pub note: Option<String>,
}

impl Check {
    /// Whether `|measured - reference| <= tol` (a NaN or infinite measurement fails).
    pub fn passed(&self) -> bool {
        let d = (self.measured - self.reference).abs();
        d.is_finite() && d <= self.tol
    }

    /// A check of the worst (largest) of `values` against reference 0.
    ///
    /// `values` are `(time, value)` samples, `None` where the value could not be measured;
    /// `missing` lists times that should have been measured but have no data. Only times
    /// covered by `spec` count.
    pub fn worst_of(
        name: impl Into<String>,
        spec: TolSpec,
        values: impl IntoIterator<Item = (f64, Option<f64>)>,
        missing: &[f64],
    ) -> Check {
        let mut worst: f64 = 0.0;
        let mut unmeasured = Vec::new();
        let mut n = 0usize;
        for (t, v) in values {
            if !spec.covers(t) {
                continue;
            }
            n += 1;
            match v {
                Some(v) if !v.is_nan() => worst = worst.max(v),
                _ => unmeasured.push(t),
            }
        }
        let missing: Vec<f64> = missing
            .iter()
            .copied()
            .filter(|&t| spec.covers(t))
            .collect();
        let mut notes = Vec::new();
        if !missing.is_empty() {
            notes.push(format!(
                "times present in one case only: {}",
                join(&missing)
            ));
        }
        if !unmeasured.is_empty() {
            notes.push(format!("no value at times {}", join(&unmeasured)));
        }
        if n == 0 {
            notes.push("no write time in the checked range".into());
        }
        if !notes.is_empty() {
            worst = f64::INFINITY;
        }
        let name = name.into();
        Check {
            note: (!notes.is_empty()).then(|| format!("{name}: {}", notes.join("; "))),
            name,
            measured: worst,
            reference: 0.0,
            tol: spec.tol,
        }
    }
}

fn join(times: &[f64]) -> String {
    let s: Vec<String> = times.iter().map(|t| t.to_string()).collect();
    s.join(" ")
}

impl fmt::Display for Check {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "CHECK {} measured={:.6e} reference={:e} tol={:e} {}",
            self.name,
            self.measured,
            self.reference,
            self.tol,
            if self.passed() { "PASS" } else { "FAIL" }
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_specs() {
        let s: TolSpec = "1e-4:0.2".parse().unwrap();
        assert_eq!(
            s,
            TolSpec {
                tol: 1e-4,
                t_max: Some(0.2)
            }
        );
        assert_eq!(s.range_label(), "[t<=0.2]");
        let s: TolSpec = "3e-2".parse().unwrap();
        assert_eq!(s.t_max, None);
        assert_eq!(s.range_label(), "[all]");
        for bad in ["", "x", "1e-4:", "1e-4:y", "-1", "nan", "1:inf"] {
            assert!(bad.parse::<TolSpec>().is_err(), "{bad}");
        }
    }

    #[test]
    fn worst_value_in_range() {
        let spec: TolSpec = "1e-4:0.2".parse().unwrap();
        let v = [(0.0, Some(0.0)), (0.2, Some(5e-5)), (0.25, Some(1.0))];
        let c = Check::worst_of("mean", spec, v, &[]);
        assert_eq!(c.measured, 5e-5);
        assert!(c.passed());
        assert_eq!(
            c.to_string(),
            "CHECK mean measured=5.000000e-5 reference=0e0 tol=1e-4 PASS"
        );
        let c = Check::worst_of("mean", spec, v, &[0.15]);
        assert!(!c.passed() && c.note.is_some());
        assert!(c.to_string().ends_with("FAIL"));
        let c = Check::worst_of("mean", spec, [(0.1, None)], &[]);
        assert!(!c.passed());
        let c = Check::worst_of("mean", spec, [(0.3, Some(0.0))], &[]);
        assert!(!c.passed(), "no time in range must fail");
    }
}
