//! The particle track written by cfdemSolverVOF (`particleTrack.dat`): one particle's
//! samples, columns taken by their header names.

use crate::error::parse_error;
use crate::error::{Error, Result};
use crate::table::{self, Line};
use std::path::{Path, PathBuf};

/// One line of the track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackSample {
    /// Time, s.
    pub t: f64,
    /// Position, m.
    pub x: [f64; 3],
    /// Velocity, m/s.
    pub v: [f64; 3],
    /// Total fluid force on the particle, N (columns Fx Fy Fz).
    pub force: Option<[f64; 3]>,
    /// Void fraction at the particle (column eps).
    pub eps: Option<f64>,
    /// Fluid velocity at the particle, m/s (columns Ufx Ufy Ufz): the velocity the drag law
    /// saw.
    pub uf: Option<[f64; 3]>,
    /// The self-induced disturbance added to the cell velocity, m/s (columns Usx Usy Usz;
    /// fluidVelocityModel): the cell velocity is `uf - us`.
    pub us: Option<[f64; 3]>,
}

/// The track of one particle.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// The file read.
    pub path: PathBuf,
    /// The particle's id.
    pub id: i64,
    /// All particle ids of the file, sorted.
    pub ids: Vec<i64>,
    /// The samples of particle `id`, by increasing time (a time written twice, e.g. by a
    /// restart: the last line counts).
    pub samples: Vec<TrackSample>,
}

/// Reads the track of particle `id` (any id when the file holds a single particle).
pub fn read_track(path: &Path, id: Option<i64>) -> Result<Track> {
    let text = std::fs::read_to_string(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => Error::Missing {
            path: path.to_path_buf(),
            msg: "no particle track: run the case first (cfdemSolverVOF writes \
                  postProcessing/particles/<startTime>/particleTrack.dat)"
                .into(),
        },
        _ => Error::io(path, e),
    })?;
    parse_track(&text, path, id)
}

/// Column indices of a track header.
#[derive(Debug, Clone)]
struct Columns {
    n: usize,
    t: usize,
    id: usize,
    x: [usize; 3],
    v: [usize; 3],
    f: Option<[usize; 3]>,
    eps: Option<usize>,
    uf: Option<[usize; 3]>,
    us: Option<[usize; 3]>,
}

impl Columns {
    /// The columns of a `#` header line, `None` if it is not a header (no `time` and `vz`).
    fn of_header(line: &str, path: &Path, line_no: usize) -> Result<Option<Columns>> {
        let names: Vec<String> = line
            .trim_start_matches('#')
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|s| !s.is_empty())
            .map(str::to_ascii_lowercase)
            .collect();
        let find = |n: &str| names.iter().position(|c| c == n);
        if find("time").is_none() || find("vz").is_none() {
            return Ok(None);
        }
        let need = |n: &str| {
            find(n).ok_or_else(|| {
                parse_error(
                    path,
                    line_no,
                    format!(
                        "the header has no column `{n}` (needed: time id x y z vx vy vz; \
                         used if present: Fx Fy Fz eps Ufx Ufy Ufz Usx Usy Usz)"
                    ),
                )
            })
        };
        let three = |a: &str, b: &str, c: &str| match (find(a), find(b), find(c)) {
            (Some(a), Some(b), Some(c)) => Some([a, b, c]),
            _ => None,
        };
        Ok(Some(Columns {
            n: names.len(),
            t: need("time")?,
            id: need("id")?,
            x: [need("x")?, need("y")?, need("z")?],
            v: [need("vx")?, need("vy")?, need("vz")?],
            f: three("fx", "fy", "fz"),
            eps: find("eps"),
            uf: three("ufx", "ufy", "ufz"),
            us: three("usx", "usy", "usz"),
        }))
    }
}

/// Parses the text of a track file (`path` names it in errors), see [`read_track`].
pub fn parse_track(text: &str, path: &Path, id: Option<i64>) -> Result<Track> {
    let mut cols: Option<Columns> = None;
    let mut rows: Vec<(i64, TrackSample)> = Vec::new();
    for (line_no, line) in table::lines(text) {
        let w = match line {
            Line::Header(h) => {
                if let Some(c) = Columns::of_header(h, path, line_no)? {
                    cols = Some(c);
                }
                continue;
            }
            Line::Data(w) => w,
        };
        let c = cols.as_ref().ok_or_else(|| {
            parse_error(
                path,
                line_no,
                "data before the `#` header line naming the columns \
                 (# time id x y z vx vy vz ...)",
            )
        })?;
        if w.len() < c.n {
            return Err(parse_error(
                path,
                line_no,
                format!("{} values, the header names {} columns", w.len(), c.n),
            ));
        }
        let num = |i: usize| table::number(w[i], path, line_no);
        let vec3 =
            |ix: [usize; 3]| -> Result<[f64; 3]> { Ok([num(ix[0])?, num(ix[1])?, num(ix[2])?]) };
        let idv = num(c.id)?;
        let sample = TrackSample {
            t: num(c.t)?,
            x: vec3(c.x)?,
            v: vec3(c.v)?,
            force: c.f.map(vec3).transpose()?,
            eps: c.eps.map(num).transpose()?,
            uf: c.uf.map(vec3).transpose()?,
            us: c.us.map(vec3).transpose()?,
        };
        rows.push((idv.round() as i64, sample));
    }
    let mut ids: Vec<i64> = rows.iter().map(|r| r.0).collect();
    ids.sort_unstable();
    ids.dedup();
    let id = match id {
        Some(i) if ids.contains(&i) => i,
        Some(i) => {
            return Err(Error::Invalid(format!(
                "{}: no particle with id {i} (ids: {ids:?})",
                path.display()
            )))
        }
        None => match ids.as_slice() {
            [i] => *i,
            [] => {
                return Err(Error::Missing {
                    path: path.to_path_buf(),
                    msg: "the track holds no samples".into(),
                })
            }
            _ => {
                return Err(Error::Invalid(format!(
                    "{}: {} particles (ids {:?}): choose one with --id",
                    path.display(),
                    ids.len(),
                    ids
                )))
            }
        },
    };
    let mut samples: Vec<TrackSample> = rows
        .into_iter()
        .filter(|r| r.0 == id)
        .map(|r| r.1)
        .collect();
    // Stable sort keeps file order within equal times; keep the last of equal times.
    samples.sort_by(|a, b| a.t.total_cmp(&b.t));
    let mut dedup: Vec<TrackSample> = Vec::with_capacity(samples.len());
    for s in samples {
        match dedup.last_mut() {
            Some(last) if last.t == s.t => *last = s,
            _ => dedup.push(s),
        }
    }
    Ok(Track {
        path: path.to_path_buf(),
        id,
        ids,
        samples: dedup,
    })
}
