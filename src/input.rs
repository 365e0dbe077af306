//! Checks of a case's input before the first time step, each failing with one error that
//! names the file, the key and the fix.
//!
//! [`check_dictionaries`] runs before OpenFOAM opens the case: OpenFOAM itself accepts
//! values it cannot run with (a zero `writeInterval` or density ends the process with a
//! floating-point exception, a negative `deltaT` runs backwards in time), so the
//! dictionaries are read first with OpenFOAM's own parser ([`DictFile`]) and checked here.
//! [`check_fields`] checks the initial field values once OpenFOAM has read them, and
//! [`check_writable`] that the results can be written.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::foam::{Case, DictFile};

/// How far a phase fraction may lie outside [0, 1] in the initial fields: interFoam's own
/// MULES leaves excursions of ~1e-5 in the fields it writes, which a restart reads back.
pub const ALPHA_TOLERANCE: f64 = 1e-3;

/// The case folder named by OpenFOAM-style arguments (`-case DIR`, else the current one).
pub(crate) fn case_dir(args: &[String]) -> PathBuf {
    args.iter()
        .position(|a| a == "-case")
        .and_then(|i| args.get(i + 1))
        .map_or_else(|| PathBuf::from("."), PathBuf::from)
}

/// Whether the arguments only ask OpenFOAM for information (`-help`, ...): the case is not
/// read.
pub(crate) fn info_only(args: &[String]) -> bool {
    args.iter().skip(1).any(|a| is_info_option(a))
}

/// Options with which OpenFOAM prints information and exits without reading the case.
fn is_info_option(arg: &str) -> bool {
    ["-help", "-doc", "-srcDoc", "-list"]
        .iter()
        .any(|p| arg.starts_with(p))
}

/// A dictionary of the case being checked.
struct Checked {
    /// The file relative to the case, for messages.
    rel: String,
    dict: DictFile,
}

impl Checked {
    /// Read `rel` of `case` (`None` if there is no such file: OpenFOAM names the missing
    /// file itself); the file must have a FoamFile header.
    fn read(case: &Path, rel: &str, class: &str) -> Result<Option<Checked>> {
        let path = if case == Path::new(".") {
            PathBuf::from(rel)
        } else {
            case.join(rel)
        };
        let Some(dict) = DictFile::read(&path)? else {
            return Ok(None);
        };
        if !dict.has_header() {
            let object = rel.rsplit('/').next().unwrap_or(rel);
            return Err(Error::input(
                rel,
                "FoamFile",
                "the file has no FoamFile header, so OpenFOAM cannot read it",
                format!(
                    "start it with `FoamFile {{ version 2.0; format ascii; class {class}; object {object}; }}`"
                ),
            ));
        }
        Ok(Some(Checked {
            rel: rel.to_string(),
            dict,
        }))
    }

    fn entry(&self, key: &str) -> Result<Option<(String, i32)>> {
        Ok(self.dict.entry(key)?)
    }

    /// The file with the entry's line, for messages.
    fn at(&self, line: i32) -> String {
        if line >= 0 {
            format!("{} (line {line})", self.rel)
        } else {
            self.rel.clone()
        }
    }

    /// An error about the entry `key` (found at `line`).
    fn bad(&self, key: &str, line: i32, problem: String, fix: String) -> Error {
        Error::input(&self.at(line), key, problem, fix)
    }

    /// A word entry, `None` if absent.
    fn word(&self, key: &str) -> Result<Option<(String, i32)>> {
        Ok(self
            .entry(key)?
            .map(|(t, line)| (t.trim().trim_matches('"').to_string(), line)))
    }

    /// A word entry that must be one of `valid` (`default` if absent).
    fn one_of(&self, key: &str, valid: &[&str], default: &str) -> Result<String> {
        match self.word(key)? {
            None => Ok(default.to_string()),
            Some((w, _)) if valid.contains(&w.as_str()) => Ok(w),
            Some((w, line)) => Err(self.bad(
                key,
                line,
                format!("unknown {key} `{w}`"),
                format!("use one of: {}", valid.join(", ")),
            )),
        }
    }

    /// A number entry (a plain number, or OpenFOAM's dimensioned form
    /// `[0 2 -1 0 0 0 0] 1e-06`), `None` if absent; `what` describes the valid values and
    /// `valid` tests them.
    fn number(
        &self,
        key: &str,
        what: &str,
        example: &str,
        valid: impl Fn(f64) -> bool,
    ) -> Result<Option<f64>> {
        let Some((text, line)) = self.entry(key)? else {
            return Ok(None);
        };
        match parse_dimensioned(&text) {
            Some(v) if valid(v) => Ok(Some(v)),
            _ => {
                let leaf = key.rsplit('/').next().unwrap_or(key);
                Err(self.bad(
                    key,
                    line,
                    format!("expected {what}, found `{}`", text.trim()),
                    format!("write e.g. `{leaf} {example};`"),
                ))
            }
        }
    }

    /// A required entry that must be a positive, finite number.
    fn positive(&self, key: &str, example: &str) -> Result<f64> {
        let v = self.number(key, "a positive number", example, |v| v > 0.0)?;
        v.ok_or_else(|| self.missing(key, example))
    }

    fn missing(&self, key: &str, example: &str) -> Error {
        let (dict, leaf) = key.rsplit_once('/').unwrap_or(("", key));
        let place = if dict.is_empty() {
            self.rel.clone()
        } else {
            format!("the `{dict}` dictionary of {}", self.rel)
        };
        Error::input(
            &self.rel,
            key,
            "required entry is missing",
            format!("add `{leaf} {example};` to {place}"),
        )
    }
}

/// A number with optional OpenFOAM dimensions before it: `1e-06`, `[0 2 -1 0 0 0 0] 1e-06`
/// or `nu [0 2 -1 0 0 0 0] 1e-06`; finite numbers only ([`crate::foam_text::dimensioned`]).
pub fn parse_dimensioned(text: &str) -> Option<f64> {
    crate::foam_text::dimensioned(text)
}

/// Check the case's dictionaries (`args` as given to the solver) before OpenFOAM reads
/// them: the FoamFile headers, and the values of system/controlDict,
/// constant/transportProperties and constant/g OpenFOAM would fail on (crash, or run
/// with) without a clear message.
pub fn check_dictionaries(args: &[String]) -> Result<()> {
    if info_only(args) {
        return Ok(());
    }
    let case = case_dir(args);
    if !case.is_dir() {
        return Ok(()); // OpenFOAM's own message names the missing folder
    }
    for (rel, class) in [
        ("system/fvSchemes", "dictionary"),
        ("system/fvSolution", "dictionary"),
        ("constant/turbulenceProperties", "dictionary"),
    ] {
        Checked::read(&case, rel, class)?;
    }
    if let Some(c) = Checked::read(&case, "system/controlDict", "dictionary")? {
        check_control_dict(&case, &c)?;
    }
    // CFDEM-PFM's multiphase transportProperties: refused with interFoam's form, before
    // OpenFOAM's reader trips over its `phases` list
    let tp = "constant/transportProperties";
    crate::coupling::cfdem_transport::check(&case.join(tp), tp)?;
    if let Some(t) = Checked::read(&case, tp, "dictionary")? {
        check_transport_properties(&t)?;
    }
    crate::coupling::cfdem_piso::check(&case)?;
    if let Some(g) = Checked::read(&case, "constant/g", "uniformDimensionedVectorField")? {
        check_gravity(&g)?;
    }
    Ok(())
}

/// The time directories of a case (folders named by a number), sorted.
pub(crate) fn time_dirs(case: &Path) -> Vec<f64> {
    let mut t: Vec<f64> = std::fs::read_dir(case)
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .filter(|e| e.path().is_dir())
                .filter_map(|e| e.file_name().to_str()?.parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .collect()
        })
        .unwrap_or_default();
    t.sort_by(f64::total_cmp);
    t
}

fn check_control_dict(case: &Path, c: &Checked) -> Result<()> {
    c.positive("deltaT", "0.001")?;
    let write_control = c.one_of(
        "writeControl",
        &[
            "timeStep",
            "runTime",
            "adjustable",
            "adjustableRunTime",
            "clockTime",
            "cpuTime",
            "none",
        ],
        "timeStep",
    )?;
    if write_control == "timeStep" {
        let v = c.number("writeInterval", "a number of time steps >= 1", "20", |v| {
            v >= 1.0
        })?;
        v.ok_or_else(|| c.missing("writeInterval", "20"))?;
    } else {
        c.positive("writeInterval", "0.05")?;
    }
    let start_time = c.number("startTime", "a number", "0", |_| true)?;
    let end_time = c.number("endTime", "a number", "1", |_| true)?;
    let start_from = c.one_of(
        "startFrom",
        &["startTime", "firstTime", "latestTime"],
        "latestTime",
    )?;
    let times = time_dirs(case);
    let start = match start_from.as_str() {
        "startTime" => start_time,
        "firstTime" => times.first().copied(),
        _ => times.last().copied(),
    };
    let stop_at = c.one_of(
        "stopAt",
        &["endTime", "writeNow", "noWriteNow", "nextWrite"],
        "endTime",
    )?;
    if let (Some(start), Some(end), "endTime") = (start, end_time, stop_at.as_str()) {
        if end < start {
            let (_, line) = c.entry("endTime")?.unwrap_or_default();
            return Err(c.bad(
                "endTime",
                line,
                format!("endTime {end} is before the start time {start} (startFrom {start_from})"),
                format!("set `endTime` to a time after {start}, or start from an earlier time"),
            ));
        }
    }
    Ok(())
}

fn check_transport_properties(t: &Checked) -> Result<()> {
    let Some((phases, line)) = t.entry("phases")? else {
        return check_single_phase_transport(t);
    };
    let names: Vec<&str> = phases
        .trim()
        .strip_prefix('(')
        .and_then(|p| p.strip_suffix(')'))
        .map(|p| p.split_whitespace().collect())
        .unwrap_or_default();
    if names.len() != 2 {
        return Err(t.bad(
            "phases",
            line,
            format!(
                "expected a list of two phase names, found `{}`",
                phases.trim()
            ),
            "write e.g. `phases (water air);`".into(),
        ));
    }
    for phase in names {
        match t.entry(phase)? {
            Some((text, _)) if text == "{dictionary}" => {}
            _ => {
                return Err(Error::input(
                    &t.rel,
                    phase,
                    format!(
                        "no `{phase}` dictionary for the phase of `phases` (a syntax error \
                         before it, such as a missing `;`, can hide it)"
                    ),
                    format!("add `{phase} {{ transportModel Newtonian; nu 1e-06; rho 1000; }}`"),
                ))
            }
        }
        t.positive(&format!("{phase}/rho"), "1000")?;
        let model = t.word(&format!("{phase}/transportModel"))?;
        if model.is_some_and(|(m, _)| m == "Newtonian") {
            t.positive(&format!("{phase}/nu"), "1e-06")?;
        }
    }
    // sigma may also be a dictionary (a surface tension model); a number must be >= 0
    if t.entry("sigma")?.is_some_and(|(s, _)| s != "{dictionary}") {
        t.number("sigma", "a number >= 0", "0.07", |v| v >= 0.0)?;
    }
    Ok(())
}

/// transportProperties without `phases`: a single-phase case as CFDEM's cfdemSolverPiso
/// writes it (`transportModel Newtonian; nu ...;`; the density is the field <time>/rho,
/// checked by the shim when it reads it).
fn check_single_phase_transport(t: &Checked) -> Result<()> {
    const SINGLE: &str = "a transportProperties without `phases` is a single-phase case \
                          (CFDEM's cfdemSolverPiso: `transportModel` and `nu`, the density in \
                          the field 0/rho)";
    let Some((model, _)) = t.word("transportModel")? else {
        return Err(Error::input(
            &t.rel,
            "phases",
            "required entry is missing (and there is no `transportModel` for a single-phase case)",
            "add `phases (water air);` with a dictionary per phase for a two-phase case, or \
             `transportModel Newtonian; nu 1e-06;` for a single-phase case (the density in 0/rho)",
        ));
    };
    if model == "Newtonian" {
        let nu = t.number("nu", "a positive number", "1e-06", |v| v > 0.0)?;
        if nu.is_none() {
            return Err(Error::input(
                &t.rel,
                "nu",
                format!("required entry is missing: {SINGLE} with `transportModel Newtonian`"),
                format!(
                    "add `nu 1e-06;` (the kinematic viscosity, m2/s) to {}, or \
                     `phases (water air);` with a dictionary per phase for a two-phase case",
                    t.rel
                ),
            ));
        }
    }
    Ok(())
}

fn check_gravity(g: &Checked) -> Result<()> {
    let Some((text, line)) = g.entry("value")? else {
        return Err(g.missing("value", "(0 -9.81 0)"));
    };
    let ok = matches!(
        crate::foam_text::number_or_vector(&text),
        Some(crate::foam_text::NumberOrVector::Vector(_))
    );
    if ok {
        Ok(())
    } else {
        Err(g.bad(
            "value",
            line,
            format!(
                "expected a vector of three numbers, found `{}`",
                text.trim()
            ),
            "write e.g. `value (0 -9.81 0);`".into(),
        ))
    }
}

/// The first value of `values` (with its index) that fails `valid`.
fn first_bad(values: &[f64], valid: impl Fn(f64) -> bool) -> Option<(usize, f64)> {
    values.iter().copied().enumerate().find(|(_, v)| !valid(*v))
}

/// Check the initial fields as OpenFOAM read them (`time`: the start time's folder name):
/// the phase fraction in [0, 1] (within [`ALPHA_TOLERANCE`]; a single-phase case must have
/// none), a finite velocity, the void fraction in (0, 1].
pub fn check_fields(case: &mut Case, time: &str) -> Result<()> {
    if case.single_phase() {
        check_no_alpha(case, time)?;
    } else {
        check_alpha(case, time)?;
    }
    check_velocity_and_voidfraction(case, time)
}

/// A single-phase case must not have a phase fraction field (it would be ignored).
fn check_no_alpha(case: &Case, time: &str) -> Result<()> {
    let dir = PathBuf::from(case.path()).join(time);
    let mut alphas: Vec<String> = std::fs::read_dir(&dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok()?.file_name().into_string().ok())
                .filter(|n| n.strip_prefix("alpha.").is_some_and(|p| !p.contains('.')))
                .collect()
        })
        .unwrap_or_default();
    alphas.sort();
    match alphas.first() {
        None => Ok(()),
        Some(a) => Err(Error::input(
            &format!("{time}/{a}"),
            "internalField",
            "a single-phase case (constant/transportProperties without `phases`) has no phase \
             fraction: this field would be ignored",
            format!(
                "remove {time}/{a} for a single-phase case, or give \
                 constant/transportProperties `phases (...)` with a dictionary per phase"
            ),
        )),
    }
}

/// The phase fraction in [0, 1] (within [`ALPHA_TOLERANCE`]).
fn check_alpha(case: &mut Case, time: &str) -> Result<()> {
    let alpha = case.alpha1_name();
    let fix_alpha = "a phase fraction lies in [0, 1]: correct the field (setFields writes 0 and 1)";
    let alpha_ok = |v: f64| (-ALPHA_TOLERANCE..=1.0 + ALPHA_TOLERANCE).contains(&v);
    let file = format!("{time}/{alpha}");
    if let Some((i, v)) = first_bad(case.alpha1_mut(), alpha_ok) {
        return Err(Error::input(
            &file,
            "internalField",
            format!("cell {i} has {alpha} = {v}, outside [0, 1]"),
            fix_alpha,
        ));
    }
    for p in 0..case.mesh().patches.len() {
        let name = case.mesh().patches[p].name.clone();
        if let Some((i, v)) = first_bad(case.alpha1_patch(p)?.values, alpha_ok) {
            return Err(Error::input(
                &file,
                &format!("boundaryField/{name}"),
                format!("face {i} of patch {name} has {alpha} = {v}, outside [0, 1]"),
                fix_alpha,
            ));
        }
    }
    Ok(())
}

/// A finite velocity, the void fraction in (0, 1].
fn check_velocity_and_voidfraction(case: &mut Case, time: &str) -> Result<()> {
    if let Some((i, u)) = case
        .u()
        .iter()
        .enumerate()
        .find(|(_, u)| !u.iter().all(|c| c.is_finite()))
    {
        return Err(Error::input(
            &format!("{time}/U"),
            "internalField",
            format!("cell {i} has U = ({} {} {})", u[0], u[1], u[2]),
            "write finite velocities",
        ));
    }
    if case.has_voidfraction_file() {
        if let Some((i, v)) = first_bad(case.voidfraction_mut(), |v| v > 0.0 && v <= 1.0) {
            return Err(Error::input(
                &format!("{time}/voidfraction"),
                "internalField",
                format!("cell {i} has voidfraction = {v}, outside (0, 1]"),
                "the void fraction (fluid volume fraction) lies in (0, 1]: correct the field, or remove it (1 everywhere)",
            ));
        }
    }
    Ok(())
}

/// Check that the case folder can be written (the time directories go there), before
/// the first time step rather than at the first write time.
pub fn check_writable(case: &Path) -> Result<()> {
    let probe = case.join(format!(".cfdemSolverVOF-write-test-{}", std::process::id()));
    std::fs::File::create(&probe)
        .and_then(|_| std::fs::remove_file(&probe))
        .map_err(|e| {
            Error::input(
                &case.display().to_string(),
                "case folder",
                format!("the case folder cannot be written, so no time directory could be: {e}"),
                "run in a writable copy of the case (cp -r), or make it writable (chmod -R u+w)",
            )
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dimensioned_numbers() {
        assert_eq!(parse_dimensioned("1e-06"), Some(1e-6));
        assert_eq!(parse_dimensioned("[0 2 -1 0 0 0 0] 1e-06"), Some(1e-6));
        assert_eq!(parse_dimensioned("nu [0 2 -1 0 0 0 0] 1e-06"), Some(1e-6));
        assert_eq!(parse_dimensioned("nan"), None);
        assert_eq!(parse_dimensioned("inf"), None);
        assert_eq!(parse_dimensioned("[0 2 -1 0 0 0 0]"), None);
        assert_eq!(parse_dimensioned("a b [0] 1"), None);
    }

    #[test]
    fn case_folder_from_arguments() {
        let args: Vec<String> = ["x", "-case", "dam"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        assert_eq!(case_dir(&args), PathBuf::from("dam"));
        assert_eq!(case_dir(&args[..1]), PathBuf::from("."));
    }
}
