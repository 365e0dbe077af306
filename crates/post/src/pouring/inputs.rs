//! The insertion settings of the case's LIGGGHTS script.

use crate::error::{Error, Result};
use crate::settling::script_commands;
use cfdem_text::foam_text::read as read_dict;
use std::path::{Path, PathBuf};

/// What a LIGGGHTS script says about its particle insertion.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Insertion {
    /// `particlerate R` of the first `fix ... insert/rate/region`, grains per second.
    pub rate: Option<f64>,
    /// `nparticles N` of that fix.
    pub total: Option<f64>,
    /// `insert_every K` of that fix, DEM steps.
    pub every: Option<f64>,
    /// `timestep DT`, s.
    pub timestep: Option<f64>,
    /// Twice `radius constant R` of the first `fix ... particletemplate/sphere`, m.
    pub diameter: Option<f64>,
    /// `density constant RHO` of that template, kg/m3.
    pub density: Option<f64>,
}

/// Parses a LIGGGHTS script for its insertion (see [`Insertion`]). Values that are not plain
/// numbers (e.g. `${rate}`) are left out.
pub fn parse_insertion(text: &str) -> Insertion {
    let mut p = Insertion::default();
    let (mut seen_insert, mut seen_template) = (false, false);
    for words in script_commands(text) {
        let w: Vec<&str> = words.iter().map(String::as_str).collect();
        let after = |key: &str, skip: usize| {
            w.iter()
                .position(|x| *x == key)
                .and_then(|k| w.get(k + 1 + skip))
                .and_then(|s| s.parse::<f64>().ok())
        };
        match (w.first(), w.get(3)) {
            (Some(&"timestep"), _) if p.timestep.is_none() => {
                p.timestep = w.get(1).and_then(|s| s.parse().ok());
            }
            (Some(&"fix"), Some(&"insert/rate/region")) if !seen_insert => {
                seen_insert = true;
                p.rate = after("particlerate", 0);
                p.total = after("nparticles", 0);
                p.every = after("insert_every", 0);
            }
            (Some(&"fix"), Some(&"particletemplate/sphere")) if !seen_template => {
                seen_template = true;
                p.diameter = after("radius", 1).map(|r| 2.0 * r);
                p.density = after("density", 1);
            }
            _ => {}
        }
    }
    p
}

/// The LIGGGHTS script of the CFD case `dir` (`liggghtsScript` of
/// `constant/couplingProperties`, resolved against `dir`) and its insertion settings.
pub fn read_case_insertion(dir: &Path) -> Result<(PathBuf, Insertion)> {
    let cp = dir.join("constant").join("couplingProperties");
    let d = read_dict(&cp)?;
    let script = d
        .word("liggghtsScript")
        .map(|s| dir.join(s))
        .ok_or_else(|| {
            Error::Invalid(format!(
                "{}: no `liggghtsScript \"FILE\";`: a coupled case is needed for the insertion \
             settings (or pass --particle-diameter, --rate and --n-total)",
                cp.display()
            ))
        })?;
    let text = std::fs::read_to_string(&script).map_err(|e| Error::io(&script, e))?;
    Ok((script, parse_insertion(&text)))
}
