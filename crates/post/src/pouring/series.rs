//! The series of the surface elevation probe (`surfaceElevation.dat`), columns taken by
//! their header names.

use crate::error::{Error, Result};
use crate::table::{self, Line};
use std::path::{Path, PathBuf};

/// One line of the series.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Elevation of the probe, m (NaN where the probe found no liquid column).
    pub level: f64,
    /// Liquid volume sum(eps_f alpha V), m3.
    pub liquid: f64,
    /// Solid volume sum((1 - eps_f) V), m3 (NaN without the column).
    pub solid: f64,
    /// Particles in the mesh.
    pub n: f64,
    /// Smallest and largest alpha1 of the cells (NaN without the alphaMin/alphaMax
    /// columns).
    pub alpha_min: f64,
    /// See `alpha_min`.
    pub alpha_max: f64,
}

/// The series of one probe.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The file read.
    pub path: PathBuf,
    /// The probe's name.
    pub probe: String,
    /// All probe names of the file.
    pub probes: Vec<String>,
    /// The samples by increasing time (a time written twice: the last line counts).
    pub samples: Vec<Sample>,
}

/// The columns after the probes.
const VOLUME_COLUMNS: [&str; 3] = ["liquidVolume", "solidVolume", "nParticles"];

/// Reads the series of probe `probe` (the only probe if `None`) from `path`.
pub fn read_series(path: &Path, probe: Option<&str>) -> Result<Series> {
    let text = std::fs::read_to_string(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => Error::Missing {
            path: path.to_path_buf(),
            msg: "no surface elevation series: run the case with a system/surfaceElevation \
                  (cfdemSolverVOF writes postProcessing/surfaceElevation/<startTime>/\
                  surfaceElevation.dat)"
                .into(),
        },
        _ => Error::io(path, e),
    })?;
    parse_series(&text, path, probe)
}

/// Parses the text of a series file (`path` names it in errors), see [`read_series`].
pub fn parse_series(text: &str, path: &Path, probe: Option<&str>) -> Result<Series> {
    let perr = |line: usize, msg: String| Error::Parse {
        path: path.to_path_buf(),
        line,
        msg,
    };
    let mut names: Option<Vec<String>> = None;
    let mut cols: Option<[Option<usize>; 7]> = None;
    let mut chosen = String::new();
    let mut samples: Vec<Sample> = Vec::new();
    for (line_no, line) in table::lines(text) {
        let w = match line {
            Line::Data(w) => w,
            Line::Header(h) => {
                let n: Vec<String> = h.split_whitespace().map(String::from).collect();
                if n.first().map(String::as_str) != Some("Time") {
                    continue;
                }
                let find = |c: &str| n.iter().position(|x| x == c);
                let need = |c: &str| {
                    find(c).ok_or_else(|| {
                        perr(
                            line_no,
                            format!(
                                "the header has no column `{c}` (expected: # Time <probes...> {})",
                                VOLUME_COLUMNS.join(" ")
                            ),
                        )
                    })
                };
                let first_volume = need("liquidVolume")?;
                let probes: Vec<String> = n[1..first_volume].to_vec();
                let name = match probe {
                    Some(p) => p.to_string(),
                    None => match probes.as_slice() {
                        [one] => one.clone(),
                        _ => {
                            return Err(perr(
                                line_no,
                                format!(
                                    "{} probes ({}): choose one with --probe",
                                    probes.len(),
                                    probes.join(" ")
                                ),
                            ))
                        }
                    },
                };
                let Some(p) = probes.iter().position(|x| *x == name).map(|i| i + 1) else {
                    return Err(perr(
                        line_no,
                        format!(
                            "no probe `{name}` in the header: the probes are {}",
                            if probes.is_empty() {
                                "none".to_string()
                            } else {
                                probes.join(" ")
                            }
                        ),
                    ));
                };
                cols = Some([
                    Some(0),
                    Some(p),
                    Some(first_volume),
                    find("solidVolume"),
                    Some(need("nParticles")?),
                    find("alphaMin"),
                    find("alphaMax"),
                ]);
                chosen = name;
                names = Some(probes);
                continue;
            }
        };
        let c = cols.ok_or_else(|| {
            perr(
                line_no,
                "data before the `# Time <probes...> liquidVolume solidVolume nParticles` \
                 header line"
                    .into(),
            )
        })?;
        let value = |i: Option<usize>| -> Result<f64> {
            let Some(i) = i else { return Ok(f64::NAN) };
            let word = w.get(i).ok_or_else(|| {
                perr(
                    line_no,
                    format!("{} values, the header names more", w.len()),
                )
            })?;
            table::number(word, path, line_no)
        };
        let sample = Sample {
            t: value(c[0])?,
            level: value(c[1])?,
            liquid: value(c[2])?,
            solid: value(c[3])?,
            n: value(c[4])?,
            alpha_min: value(c[5])?,
            alpha_max: value(c[6])?,
        };
        if !sample.t.is_finite() {
            return Err(perr(line_no, "the time is not a finite number".into()));
        }
        samples.push(sample);
    }
    let probes = names.ok_or_else(|| Error::Missing {
        path: path.to_path_buf(),
        msg: "no `# Time <probes...> liquidVolume solidVolume nParticles` header line".into(),
    })?;
    // Sort by time; of equal times (a restart in the same file) the last line counts.
    samples.reverse();
    samples.sort_by(|a, b| a.t.total_cmp(&b.t));
    samples.dedup_by(|later, earlier| later.t == earlier.t);
    if samples.len() < 2 {
        return Err(Error::Missing {
            path: path.to_path_buf(),
            msg: format!(
                "{} sample(s): run the case longer (one line per CFD step)",
                samples.len()
            ),
        });
    }
    Ok(Series {
        path: path.to_path_buf(),
        probe: chosen,
        probes,
        samples,
    })
}
