//! Single-particle settling (model.md, "Single particle sedimentation", Table I): measures
//! the terminal velocity of the particle of a coupled run from the particle track that
//! cfdemSolverVOF writes, and compares it with the reference solutions of the drag law of the
//! run ([`crate::coupling::forces::settling`]).
//!
//! Inputs, all read from the case:
//! - the track `postProcessing/particles/<startTime>/particleTrack.dat`: a `#` header line
//!   naming the columns, then one line per particle per CFD step; columns are taken by their
//!   header names: `time id x y z vx vy vz` are needed, `Fx Fy Fz eps Ufx Ufy Ufz` are used
//!   when present (see [`read_track`]);
//! - `constant/couplingProperties`: `forceModels` (the drag law), `DiFeliceDragProps/model`,
//!   `momCoupleModel`, `liggghtsScript` (see [`read_case`]);
//! - `constant/transportProperties`: `phases`, and `rho` and `nu` of each phase (the first
//!   phase is the liquid of `alpha.<phase>`); `constant/g`;
//! - the LIGGGHTS script: `set ... diameter D density RHO` and `create_atoms 1 single X Y Z`
//!   (see [`read_dem_script`]).
//!
//! # Measuring the terminal velocity
//! Velocities are settling speeds `s = -v_z` (positive downward, gravity along -z).
//! 1. Candidate samples: after the release (or, with a free surface, from the first sample
//!    whose centre is below the surface), while the centre stays more than
//!    `floor_clearance` above the floor (default 1.5 d), and before the first floor contact.
//! 2. The plateau speed is the median speed of the later half (in time) of the candidates.
//!    The steady window starts at the first candidate whose speed is within `window_tol`
//!    (default 1 %) of the plateau, whether the particle accelerates towards it (released at
//!    rest) or decelerates (entering water faster than its terminal velocity), and ends at
//!    the last candidate. The median makes the start insensitive to the short dips and
//!    spikes of the speed when the particle changes cell (the void fraction jumps). The
//!    transient of the reference solutions decays to 1 % within about 5 relaxation times
//!    `m v_t / W'`.
//! 3. The measured terminal velocity is the time average (trapezoid) of `s` over the window;
//!    the local void fraction `eps` and the fluid velocity at the particle are averaged the
//!    same way.
//!
//! The reference is the terminal velocity of the run's drag law for the fluid at rest
//! (`u_f = 0`) at the mean `eps` of the window, and Schiller-Naumann's for comparison. The
//! reference histories are integrated from rest at the release time, or, with a free surface,
//! in the liquid only: from the measured entry (time and speed when the centre crosses the
//! initial surface level) with the liquid's properties.

use super::error::{Error, Result};
use super::foamfile::{self, Value};
use super::plot::{self, draw_line, key, legend_box, panel, thin, Area, Pen, COLOURS, FAMILY};
use crate::coupling::forces::settling::{settling_history, terminal_velocity, SettlingCase};
use crate::coupling::forces::{new_model, DiFeliceModel, ForceModel, ForceProps};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

// ---------------------------------------------------------------------------------------
// A small reader of OpenFOAM dictionaries (couplingProperties, transportProperties)
// ---------------------------------------------------------------------------------------

/// One entry of a dictionary: a sub-dictionary or the tokens of a value (up to its `;`).
#[derive(Debug, Clone, PartialEq)]
pub enum DictEntry {
    /// `key { ... }`.
    Dict(Dict),
    /// `key tokens... ;`: words, numbers, strings (unquoted) and `( ) [ ] { }`.
    Tokens(Vec<String>),
}

/// An OpenFOAM dictionary: its entries in file order (a key given twice: the last counts).
///
/// Comments, `#include`-type directives (skipped) and `#{ #}` blocks (skipped) are handled;
/// `$macro` expansion is not.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Dict {
    /// `(key, entry)` in file order.
    pub entries: Vec<(String, DictEntry)>,
}

impl Dict {
    /// The entry `key` (the last one if repeated).
    pub fn get(&self, key: &str) -> Option<&DictEntry> {
        self.entries
            .iter()
            .rev()
            .find(|(k, _)| k == key)
            .map(|(_, e)| e)
    }

    /// The sub-dictionary `key`.
    pub fn dict(&self, key: &str) -> Option<&Dict> {
        match self.get(key)? {
            DictEntry::Dict(d) => Some(d),
            DictEntry::Tokens(_) => None,
        }
    }

    /// The tokens of the value `key`.
    pub fn tokens(&self, key: &str) -> Option<&[String]> {
        match self.get(key)? {
            DictEntry::Tokens(t) => Some(t),
            DictEntry::Dict(_) => None,
        }
    }

    /// The value `key` when it is a single word or string.
    pub fn word(&self, key: &str) -> Option<&str> {
        match self.tokens(key)? {
            [w] => Some(w),
            _ => None,
        }
    }

    /// The number of the value `key`: the last number outside `[ ]`, so that
    /// `nu 1e-06;`, `nu [0 2 -1 0 0 0 0] 1e-06;` and `nu nu [0 2 -1 0 0 0 0] 1e-06;` all give
    /// 1e-06.
    pub fn scalar(&self, key: &str) -> Option<f64> {
        let mut depth = 0i32;
        let mut last = None;
        for t in self.tokens(key)? {
            match t.as_str() {
                "[" => depth += 1,
                "]" => depth -= 1,
                _ if depth == 0 => {
                    if let Ok(v) = t.parse::<f64>() {
                        last = Some(v);
                    }
                }
                _ => {}
            }
        }
        last.filter(|v| v.is_finite())
    }

    /// The words of a list value `key`: `(a b c)` (an optional size before the `(` is
    /// skipped).
    pub fn word_list(&self, key: &str) -> Option<Vec<String>> {
        let t = self.tokens(key)?;
        let start = t.iter().position(|w| w == "(")?;
        if t.last().map(String::as_str) != Some(")") {
            return None;
        }
        Some(
            t[start + 1..t.len() - 1]
                .iter()
                .filter(|w| !matches!(w.as_str(), "(" | ")"))
                .cloned()
                .collect(),
        )
    }
}

/// A token with its 1-based line.
#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Word(String),
    Punct(char),
}

fn parse_error(path: &Path, line: usize, msg: impl Into<String>) -> Error {
    Error::Parse {
        path: path.to_path_buf(),
        line,
        msg: msg.into(),
    }
}

/// Skips a block opened by the two bytes at `*i` (`/*`, `#{`) up to and including `close`,
/// counting the lines it spans into `*line`; `None` (with `*i` and `*line` unchanged) when
/// the block is not closed.
fn skip_block(b: &[u8], i: &mut usize, line: &mut usize, close: &[u8; 2]) -> Option<()> {
    let mut j = *i + 2;
    let mut lines = 0;
    loop {
        if j + 1 >= b.len() {
            return None;
        }
        if b[j] == close[0] && b[j + 1] == close[1] {
            *i = j + 2;
            *line += lines;
            return Some(());
        }
        if b[j] == b'\n' {
            lines += 1;
        }
        j += 1;
    }
}

fn tokenize(text: &str, path: &Path) -> Result<Vec<(Tok, usize)>> {
    let b = text.as_bytes();
    let (mut i, mut line) = (0usize, 1usize);
    let mut out = Vec::new();
    let is_punct = |c: u8| matches!(c, b'(' | b')' | b'{' | b'}' | b'[' | b']' | b';');
    while i < b.len() {
        let c = b[i];
        match c {
            b'\n' => {
                line += 1;
                i += 1;
            }
            _ if c.is_ascii_whitespace() => i += 1,
            b'/' if b.get(i + 1) == Some(&b'/') => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            b'/' if b.get(i + 1) == Some(&b'*') => {
                skip_block(b, &mut i, &mut line, b"*/")
                    .ok_or_else(|| parse_error(path, line, "unterminated /* comment"))?;
            }
            b'#' if b.get(i + 1) == Some(&b'{') => {
                skip_block(b, &mut i, &mut line, b"#}")
                    .ok_or_else(|| parse_error(path, line, "unterminated #{ block"))?;
            }
            // #include, #sinclude, #inputMode ...: a directive to the end of the line.
            b'#' => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            b'"' => {
                let start = line;
                let mut s: Vec<u8> = Vec::new();
                i += 1;
                loop {
                    match b.get(i) {
                        None => return Err(parse_error(path, start, "unterminated string")),
                        Some(b'"') => {
                            i += 1;
                            break;
                        }
                        Some(b'\\') if b.get(i + 1) == Some(&b'"') => {
                            s.push(b'"');
                            i += 2;
                        }
                        Some(&ch) => {
                            if ch == b'\n' {
                                line += 1;
                            }
                            s.push(ch);
                            i += 1;
                        }
                    }
                }
                out.push((Tok::Word(String::from_utf8_lossy(&s).into_owned()), start));
            }
            _ if is_punct(c) => {
                out.push((Tok::Punct(c as char), line));
                i += 1;
            }
            _ => {
                let start = i;
                while i < b.len() && !b[i].is_ascii_whitespace() && !is_punct(b[i]) && b[i] != b'"'
                {
                    i += 1;
                }
                out.push((Tok::Word(text[start..i].to_string()), line));
            }
        }
    }
    Ok(out)
}

/// Parses the text of an OpenFOAM dictionary file (`path` names it in errors).
pub fn parse_dict(text: &str, path: &Path) -> Result<Dict> {
    let toks = tokenize(text, path)?;
    let mut pos = 0;
    let d = parse_entries(&toks, &mut pos, None, 0, path)?;
    Ok(d)
}

/// Reads the OpenFOAM dictionary file `path`.
pub fn read_dict(path: &Path) -> Result<Dict> {
    let text = std::fs::read_to_string(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => Error::Missing {
            path: path.to_path_buf(),
            msg: "no such file".into(),
        },
        _ => Error::io(path, e),
    })?;
    parse_dict(&text, path)
}

/// Entries up to the `}` closing the dictionary opened at line `open` (or the end of file),
/// `depth` dictionaries deep.
fn parse_entries(
    toks: &[(Tok, usize)],
    pos: &mut usize,
    open: Option<usize>,
    depth: usize,
    path: &Path,
) -> Result<Dict> {
    if depth > crate::dict::MAX_NESTING {
        return Err(parse_error(
            path,
            open.unwrap_or(1),
            format!(
                "dictionaries nested deeper than {} levels",
                crate::dict::MAX_NESTING
            ),
        ));
    }
    let mut d = Dict::default();
    loop {
        let Some((tok, line)) = toks.get(*pos) else {
            return match open {
                Some(l) => Err(parse_error(path, l, "`{` not closed")),
                None => Ok(d),
            };
        };
        *pos += 1;
        let key = match tok {
            Tok::Punct('}') if open.is_some() => return Ok(d),
            Tok::Punct(';') => continue,
            Tok::Word(w) => w.clone(),
            Tok::Punct(c) => {
                return Err(parse_error(path, *line, format!("unexpected `{c}`")));
            }
        };
        if let Some((Tok::Punct('{'), l)) = toks.get(*pos) {
            *pos += 1;
            let sub = parse_entries(toks, pos, Some(*l), depth + 1, path)?;
            d.entries.push((key, DictEntry::Dict(sub)));
            continue;
        }
        let mut value = Vec::new();
        let mut depth = 0i32;
        loop {
            let Some((tok, l)) = toks.get(*pos) else {
                return Err(parse_error(
                    path,
                    *line,
                    format!("entry `{key}` not ended by `;`"),
                ));
            };
            *pos += 1;
            match tok {
                Tok::Punct(';') if depth == 0 => break,
                Tok::Punct('}') if depth == 0 => {
                    return Err(parse_error(
                        path,
                        *l,
                        format!("entry `{key}` not ended by `;`"),
                    ));
                }
                Tok::Punct(c) => {
                    match c {
                        '(' | '[' | '{' => depth += 1,
                        ')' | ']' | '}' => depth -= 1,
                        _ => {}
                    }
                    value.push(c.to_string());
                }
                Tok::Word(w) => value.push(w.clone()),
            }
        }
        d.entries.push((key, DictEntry::Tokens(value)));
    }
}

// ---------------------------------------------------------------------------------------
// Case settings
// ---------------------------------------------------------------------------------------

/// One phase of `constant/transportProperties`.
#[derive(Debug, Clone, PartialEq)]
pub struct Phase {
    /// Its name in `phases (...)`.
    pub name: String,
    /// Density, kg/m3.
    pub rho: f64,
    /// Kinematic viscosity, m2/s.
    pub nu: f64,
}

impl Phase {
    /// Dynamic viscosity `rho nu`, Pa s.
    pub fn mu(&self) -> f64 {
        self.rho * self.nu
    }
}

/// What the validation needs from a case's `constant/` files.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseSettings {
    /// The drag law of `forceModels` (`DiFeliceDrag` or `SchillerNaumannDrag`).
    pub drag: String,
    /// All of `forceModels`.
    pub force_models: Vec<String>,
    /// Settings of the force models (`DiFeliceDragProps/model`).
    pub force_props: ForceProps,
    /// `momCoupleModel` (`implicit`, `explicit`, `off`), if given.
    pub mom_couple: Option<String>,
    /// `voidFractionModel`, if given.
    pub void_fraction: Option<String>,
    /// `couplingInterval`, if given.
    pub coupling_interval: Option<f64>,
    /// `liggghtsScript`, relative to the case folder as given, resolved against it.
    pub liggghts_script: Option<PathBuf>,
    /// The phases in `phases (...)` order: the first is the liquid (`alpha.<name>`).
    pub phases: Vec<Phase>,
    /// `value` of `constant/g`, if the file exists.
    pub g: Option<[f64; 3]>,
}

/// The drag laws a settling reference can be computed for.
pub const DRAG_NAMES: [&str; 3] = ["DiFeliceDrag", "SchillerNaumannDrag", "GidaspowDrag"];

/// Reads `constant/couplingProperties`, `constant/transportProperties` and `constant/g`
/// of the case `dir`.
pub fn read_case(dir: &Path) -> Result<CaseSettings> {
    let cp_path = dir.join("constant").join("couplingProperties");
    let cp = read_dict(&cp_path)?;
    let invalid = |path: &Path, msg: String| Error::Invalid(format!("{}: {msg}", path.display()));
    let force_models = cp.word_list("forceModels").ok_or_else(|| {
        invalid(
            &cp_path,
            "no list `forceModels (...)`, e.g. `forceModels (DiFeliceDrag gradPForce);`".into(),
        )
    })?;
    let drags: Vec<&String> = force_models
        .iter()
        .filter(|m| DRAG_NAMES.contains(&m.as_str()))
        .collect();
    let drag = match drags.as_slice() {
        [d] => (*d).clone(),
        _ => {
            return Err(invalid(
                &cp_path,
                format!(
                    "forceModels ({}) must hold exactly one drag law of {}",
                    force_models.join(" "),
                    DRAG_NAMES.join(", ")
                ),
            ))
        }
    };
    let mut force_props = ForceProps::default();
    if let Some(m) = cp.dict("DiFeliceDragProps").and_then(|d| d.word("model")) {
        force_props.di_felice_model = match m {
            "A" => DiFeliceModel::A,
            "B" => DiFeliceModel::B,
            other => {
                return Err(invalid(
                    &cp_path,
                    format!("DiFeliceDragProps/model `{other}`: expected A or B"),
                ))
            }
        };
    }
    if let Some(phi) = cp.dict("GidaspowDragProps").and_then(|d| d.scalar("phi")) {
        force_props.gidaspow.phi = phi;
    }
    let liggghts_script = cp.word("liggghtsScript").map(|s| dir.join(s));

    let tp_path = dir.join("constant").join("transportProperties");
    let tp = read_dict(&tp_path)?;
    let names = tp.word_list("phases").ok_or_else(|| {
        invalid(
            &tp_path,
            "no list `phases (...)`, e.g. `phases (water air);`".into(),
        )
    })?;
    let mut phases = Vec::new();
    for name in names {
        let d = tp
            .dict(&name)
            .ok_or_else(|| invalid(&tp_path, format!("no sub-dictionary for phase `{name}`")))?;
        let get = |key: &str| {
            d.scalar(key)
                .filter(|v| *v > 0.0)
                .ok_or_else(|| invalid(&tp_path, format!("`{name}/{key}`: no positive number")))
        };
        phases.push(Phase {
            rho: get("rho")?,
            nu: get("nu")?,
            name,
        });
    }
    if phases.is_empty() {
        return Err(invalid(&tp_path, "`phases` is empty".into()));
    }
    let g_path = dir.join("constant").join("g");
    let g = if g_path.is_file() {
        match foamfile::read_entry(&g_path, "value")? {
            Some(Value::Vector(g)) => Some(g),
            _ => return Err(invalid(&g_path, "no vector entry `value`".into())),
        }
    } else {
        None
    };
    Ok(CaseSettings {
        drag,
        force_models,
        force_props,
        mom_couple: cp.word("momCoupleModel").map(str::to_string),
        void_fraction: cp.word("voidFractionModel").map(str::to_string),
        coupling_interval: cp.scalar("couplingInterval"),
        liggghts_script,
        phases,
        g,
    })
}

/// What a LIGGGHTS script says about its (single) particle.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DemParticle {
    /// `diameter X` of the first `set` command giving one.
    pub diameter: Option<f64>,
    /// `density X` of the first `set` command giving one.
    pub density: Option<f64>,
    /// `X Y Z` of the first `create_atoms N single X Y Z`.
    pub position: Option<[f64; 3]>,
}

/// The words of each command of a LIGGGHTS script: its lines without comments (`#` to the
/// end of the line), empty ones left out.
pub fn script_commands(text: &str) -> impl Iterator<Item = Vec<&str>> {
    text.lines()
        .map(|l| {
            l.split('#')
                .next()
                .unwrap_or("")
                .split_whitespace()
                .collect::<Vec<_>>()
        })
        .filter(|w| !w.is_empty())
}

/// Parses a LIGGGHTS script for the particle's diameter, density and position. Values
/// that are not plain numbers (e.g. `${d}`) are left out.
pub fn parse_dem_script(text: &str) -> DemParticle {
    let mut p = DemParticle::default();
    for w in script_commands(text) {
        let num = |i: usize| w.get(i).and_then(|s| s.parse::<f64>().ok());
        match w.first() {
            Some(&"set") => {
                for (k, key) in w.iter().enumerate() {
                    if *key == "diameter" && p.diameter.is_none() {
                        p.diameter = num(k + 1);
                    }
                    if *key == "density" && p.density.is_none() {
                        p.density = num(k + 1);
                    }
                }
            }
            Some(&"create_atoms") if w.get(2) == Some(&"single") && p.position.is_none() => {
                if let (Some(x), Some(y), Some(z)) = (num(3), num(4), num(5)) {
                    p.position = Some([x, y, z]);
                }
            }
            _ => {}
        }
    }
    p
}

/// Reads a LIGGGHTS script, see [`parse_dem_script`].
pub fn read_dem_script(path: &Path) -> Result<DemParticle> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    Ok(parse_dem_script(&text))
}

// ---------------------------------------------------------------------------------------
// The particle track
// ---------------------------------------------------------------------------------------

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
    for (k, line) in text.lines().enumerate() {
        let line_no = k + 1;
        let s = line.trim();
        if s.is_empty() {
            continue;
        }
        if s.starts_with('#') {
            if let Some(c) = Columns::of_header(s, path, line_no)? {
                cols = Some(c);
            }
            continue;
        }
        let c = cols.as_ref().ok_or_else(|| {
            parse_error(
                path,
                line_no,
                "data before the `#` header line naming the columns \
                 (# time id x y z vx vy vz ...)",
            )
        })?;
        let w: Vec<&str> = s.split_whitespace().collect();
        if w.len() < c.n {
            return Err(parse_error(
                path,
                line_no,
                format!("{} values, the header names {} columns", w.len(), c.n),
            ));
        }
        let num = |i: usize| {
            w[i].parse::<f64>()
                .map_err(|_| parse_error(path, line_no, format!("`{}` is not a number", w[i])))
        };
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

// ---------------------------------------------------------------------------------------
// Analysis
// ---------------------------------------------------------------------------------------

/// The settings of one analysis.
#[derive(Debug, Clone)]
pub struct Settings {
    /// Particle diameter, m.
    pub d: f64,
    /// Particle density, kg/m3.
    pub rho_p: f64,
    /// Gravitational acceleration, m/s2 (along -z).
    pub g: f64,
    /// The fluid the particle settles in (the liquid).
    pub liquid: Phase,
    /// The gas above the free surface, with `surface`.
    pub gas: Option<Phase>,
    /// Height of the initial free surface (liquid below), m: the particle is released in
    /// the gas above it.
    pub surface: Option<f64>,
    /// Height of the floor, m.
    pub floor: f64,
    /// Samples closer than this (centre to floor) are not in the window, m.
    pub floor_clearance: f64,
    /// Relative speed band of the window start (see the module documentation).
    pub window_tol: f64,
    /// Fewest samples accepted in the window.
    pub min_window: usize,
    /// Release time (at rest), s.
    pub release_time: f64,
    /// Release height of the centre, m (default: the first sample's z).
    pub release_height: Option<f64>,
    /// The drag law of the run.
    pub drag: String,
    /// Its settings.
    pub force_props: ForceProps,
}

/// The steady window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// First and last sample index (inclusive).
    pub first: usize,
    /// Last sample index (inclusive).
    pub last: usize,
    /// Times of those samples, s.
    pub t0: f64,
    /// Time of the last sample, s.
    pub t1: f64,
}

/// The particle crossing the initial free surface.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceEntry {
    /// Time the centre crosses the surface level (interpolated), s.
    pub t: f64,
    /// Settling speed then, m/s.
    pub speed: f64,
    /// Index of the first sample below the surface.
    pub index: usize,
    /// Mean eps of the samples in the gas.
    pub eps_gas: f64,
    /// Reference entry (time, speed) for the drag law in the gas, from rest at the release.
    pub reference: Option<(f64, f64)>,
    /// The same with Schiller-Naumann.
    pub reference_sn: Option<(f64, f64)>,
    /// Free fall (no fluid): (time, speed).
    pub free_fall: (f64, f64),
    /// The reference speed history in the gas (drag law), up to its entry.
    pub history_gas: Vec<(f64, f64)>,
    /// The same with Schiller-Naumann.
    pub history_gas_sn: Vec<(f64, f64)>,
}

/// The particle reaching the floor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Landing {
    /// Time of the first sample in contact (centre within 0.55 d of the floor), s.
    pub t: f64,
    /// Index of that sample.
    pub index: usize,
    /// Settling speed of the last sample before it, m/s.
    pub impact_speed: f64,
    /// Smallest |v_z| from the contact on, m/s.
    pub min_abs_vz: f64,
    /// Number of rebounds after the first contact: v_z turning upward, faster than 1 % of
    /// the impact speed.
    pub rebounds: usize,
    /// Height of the centre above the floor at the last sample, m.
    pub z_end: f64,
    /// |v| at the last sample, m/s.
    pub speed_end: f64,
}

/// The result of [`analyse`].
#[derive(Debug, Clone)]
pub struct Analysis {
    /// (t, settling speed -v_z) of every sample.
    pub speeds: Vec<(f64, f64)>,
    /// (t, z) of every sample.
    pub heights: Vec<(f64, f64)>,
    /// (t, slip settling speed `Uf_z - v_z`) of every sample, if Uf is in the track.
    pub slips: Option<Vec<(f64, f64)>>,
    /// The steady window.
    pub window: Window,
    /// Whether the window is the plateau approached from below (accelerating).
    pub from_below: bool,
    /// The plateau speed the window start is found from (median of the later half of the
    /// candidates), m/s.
    pub plateau: f64,
    /// The measured terminal velocity: time average of the speed over the window, m/s.
    pub v_measured: f64,
    /// Speeds at the window's first and last sample, m/s.
    pub v_first_last: (f64, f64),
    /// Smallest and largest speed in the window, m/s.
    pub v_min_max: (f64, f64),
    /// Mean eps at the particle over the window (1 when the track has no eps column).
    pub eps_mean: f64,
    /// Whether the track has eps.
    pub has_eps: bool,
    /// Mean fluid velocity Uf_z at the particle over the window, if in the track.
    pub uf_z_mean: Option<f64>,
    /// Mean slip settling speed `Uf_z - v_z` over the window, if Uf is in the track.
    pub slip_mean: Option<f64>,
    /// Mean F_z over the window divided by the weight m g, if F is in the track.
    pub force_over_weight: Option<f64>,
    /// The fluid of the window.
    pub fluid: Phase,
    /// Reference terminal velocity of the drag law at `eps_mean`, fluid at rest, m/s.
    pub v_ref: f64,
    /// The same at eps = 1 (model.md's table), m/s.
    pub v_ref_eps1: f64,
    /// Schiller-Naumann terminal velocity, m/s.
    pub v_sn: f64,
    /// Particle Reynolds number `rho_f d v / mu_f` at `v_measured`.
    pub re_measured: f64,
    /// Reference speed history of the drag law (absolute times), from rest at the release or
    /// from the measured surface entry.
    pub history: Vec<(f64, f64)>,
    /// The same with Schiller-Naumann.
    pub history_sn: Vec<(f64, f64)>,
    /// The surface entry, with a free surface.
    pub entry: Option<SurfaceEntry>,
    /// The floor contact, if it happened.
    pub landing: Option<Landing>,
    /// The drag law's display name, e.g. `DiFeliceDrag-A`.
    pub drag_label: String,
}

/// The force model `name` with `props`.
fn model(name: &str, props: &ForceProps) -> Result<Box<dyn ForceModel>> {
    new_model(name, props).map_err(|e| Error::Invalid(e.to_string()))
}

/// The drag law's name with its variant, e.g. `DiFeliceDrag-A`.
pub fn drag_label(name: &str, props: &ForceProps) -> String {
    match name {
        "DiFeliceDrag" => format!("{name}-{:?}", props.di_felice_model),
        _ => name.to_string(),
    }
}

/// Time average of `f` over samples `first..=last` (trapezoid), or the value for one sample.
fn time_mean(s: &[TrackSample], first: usize, last: usize, f: impl Fn(&TrackSample) -> f64) -> f64 {
    if last <= first {
        return f(&s[first]);
    }
    let span = s[last].t - s[first].t;
    if span <= 0.0 {
        return (first..=last).map(|i| f(&s[i])).sum::<f64>() / (last - first + 1) as f64;
    }
    let mut sum = 0.0;
    for i in first..last {
        sum += 0.5 * (f(&s[i]) + f(&s[i + 1])) * (s[i + 1].t - s[i].t);
    }
    sum / span
}

/// The RK4 step and duration of a reference history over `duration` for `case`.
fn history_step(drag: &dyn ForceModel, case: &SettlingCase, v0: f64, duration: f64) -> f64 {
    let v_t = terminal_velocity(drag, case).abs();
    let m = case.rho_p * case.volume();
    let w = case.net_weight().abs().max(f64::MIN_POSITIVE);
    // Relaxation time near the terminal velocity, and at the start speed.
    let mut tau = m * v_t / w;
    let d0 = (w - case.drag_force(drag, v0)).abs();
    if v0 > 0.0 && d0 > 0.0 {
        tau = tau.min(m * v0 / d0);
    }
    let dt = if tau.is_finite() && tau > 0.0 {
        tau / 200.0
    } else {
        duration / 1e4
    };
    dt.max(duration / 4e5)
}

/// Reference history from `(t0, v0)` to `t1`, absolute times.
fn history(
    drag: &dyn ForceModel,
    case: &SettlingCase,
    t0: f64,
    v0: f64,
    t1: f64,
) -> Vec<(f64, f64)> {
    let duration = (t1 - t0).max(0.0);
    if duration <= 0.0 {
        return vec![(t0, v0)];
    }
    let dt = history_step(drag, case, v0, duration);
    settling_history(drag, case, v0, duration, dt)
        .into_iter()
        .map(|(t, v)| (t0 + t, v))
        .collect()
}

/// Linear interpolation of a time series sorted by time; `None` outside it.
pub fn interpolate(series: &[(f64, f64)], t: f64) -> Option<f64> {
    let (first, last) = (series.first()?, series.last()?);
    if t < first.0 || t > last.0 {
        return None;
    }
    let k = series.partition_point(|p| p.0 < t);
    if k == 0 {
        return Some(first.1);
    }
    let (a, b) = (series[k - 1], series[k]);
    if b.0 == a.0 {
        return Some(b.1);
    }
    Some(a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0))
}

/// A (time, speed) sample, s and m/s.
type TimeSpeed = (f64, f64);

/// Integrates the gas phase from rest at `t0`: when the fall reaches `height`, the
/// (time, speed) and the history up to then.
fn gas_entry(
    drag: &dyn ForceModel,
    case: &SettlingCase,
    t0: f64,
    height: f64,
) -> (Option<TimeSpeed>, Vec<TimeSpeed>) {
    let g_eff = case.g * (1.0 - case.rho_f / case.rho_p);
    if !(height > 0.0 && g_eff > 0.0) {
        return (None, Vec::new());
    }
    let t_free = (2.0 * height / g_eff).sqrt();
    let duration = 3.0 * t_free;
    let dt = duration / 3e4;
    let h = settling_history(drag, case, 0.0, duration, dt);
    let mut fallen = 0.0;
    let mut out = vec![(t0, 0.0)];
    for w in h.windows(2) {
        let ((ta, va), (tb, vb)) = (w[0], w[1]);
        let step = 0.5 * (va + vb) * (tb - ta);
        if fallen + step >= height {
            // Linear in time within the step (speeds nearly constant over it).
            let f = if step > 0.0 {
                (height - fallen) / step
            } else {
                0.0
            };
            let (t, v) = (ta + f * (tb - ta), va + f * (vb - va));
            out.push((t0 + t, v));
            return (Some((t0 + t, v)), out);
        }
        fallen += step;
        out.push((t0 + tb, vb));
    }
    (None, out)
}

/// Measures the settling of `track` and computes the references, see the module
/// documentation.
pub fn analyse(track: &Track, st: &Settings) -> Result<Analysis> {
    let s = &track.samples;
    let name = track.path.display();
    if s.len() < 2 {
        return Err(Error::Invalid(format!(
            "{name}: {} sample(s) of particle {}: run the case longer",
            s.len(),
            track.id
        )));
    }
    if !(st.d > 0.0 && st.rho_p > 0.0 && st.g > 0.0) {
        return Err(Error::Invalid(format!(
            "diameter {}, density {} and g {} must be > 0",
            st.d, st.rho_p, st.g
        )));
    }
    let drag = model(&st.drag, &st.force_props)?;
    let sn = model("SchillerNaumannDrag", &st.force_props)?;
    let speed = |p: &TrackSample| -p.v[2];
    let eps_of = |p: &TrackSample| p.eps.unwrap_or(1.0);
    let has_eps = s.iter().all(|p| p.eps.is_some());
    let speeds: Vec<(f64, f64)> = s.iter().map(|p| (p.t, speed(p))).collect();
    let heights: Vec<(f64, f64)> = s.iter().map(|p| (p.t, p.x[2])).collect();
    let slips: Option<Vec<(f64, f64)>> = s
        .iter()
        .map(|p| p.uf.map(|u| (p.t, u[2] - p.v[2])))
        .collect();

    // Floor contact: centre within 0.55 d of the floor.
    let contact = |p: &TrackSample| p.x[2] - st.floor <= 0.55 * st.d;
    let landing = s.iter().position(contact).map(|k| {
        let after = &s[k..];
        let impact_speed = if k > 0 {
            speed(&s[k - 1])
        } else {
            speed(&s[k])
        };
        // Rebounds: v_z turning upward faster than 1 % of the impact speed.
        let small = 0.01 * impact_speed.abs();
        let mut rebounds = 0;
        let mut down = true;
        for p in after {
            if down && p.v[2] > small {
                rebounds += 1;
                down = false;
            } else if p.v[2] < -small {
                down = true;
            }
        }
        let end = s.last().expect("2 samples or more");
        Landing {
            t: s[k].t,
            index: k,
            impact_speed,
            min_abs_vz: after
                .iter()
                .map(|p| p.v[2].abs())
                .fold(f64::INFINITY, f64::min),
            rebounds,
            z_end: end.x[2] - st.floor,
            speed_end: end.v.iter().map(|c| c * c).sum::<f64>().sqrt(),
        }
    });

    // Surface entry.
    let mut entry = None;
    let mut start = s
        .iter()
        .position(|p| p.t > st.release_time)
        .unwrap_or(s.len());
    let fluid = st.liquid.clone();
    if let Some(zs) = st.surface {
        let gas = st.gas.clone().ok_or_else(|| {
            Error::Invalid("a free surface needs the gas phase (second phase)".into())
        })?;
        let k = s.iter().position(|p| p.x[2] <= zs).ok_or_else(|| {
            Error::Invalid(format!(
                "{name}: the particle never reaches the surface z = {zs} m (lowest z = {:.6} m): \
                 run the case longer",
                s.iter().map(|p| p.x[2]).fold(f64::INFINITY, f64::min)
            ))
        })?;
        if k == 0 {
            return Err(Error::Invalid(format!(
                "{name}: the particle starts below the surface z = {zs} m (z = {:.6} m): \
                 check --surface",
                s[0].x[2]
            )));
        }
        let (a, b) = (&s[k - 1], &s[k]);
        let f = if a.x[2] != b.x[2] {
            (a.x[2] - zs) / (a.x[2] - b.x[2])
        } else {
            1.0
        };
        let t_e = a.t + f * (b.t - a.t);
        let v_e = speed(a) + f * (speed(b) - speed(a));
        let eps_gas = if has_eps {
            time_mean(s, 0, k - 1, eps_of)
        } else {
            1.0
        };
        let z_release = st.release_height.unwrap_or(s[0].x[2]);
        let gas_case = SettlingCase {
            rho_p: st.rho_p,
            rho_f: gas.rho,
            mu_f: gas.mu(),
            d: st.d,
            g: st.g,
            eps: eps_gas,
        };
        let height = z_release - zs;
        let (reference, history_gas) = gas_entry(drag.as_ref(), &gas_case, st.release_time, height);
        let (reference_sn, history_gas_sn) =
            gas_entry(sn.as_ref(), &gas_case, st.release_time, height);
        let v_ff = (2.0 * st.g * height.max(0.0)).sqrt();
        entry = Some(SurfaceEntry {
            t: t_e,
            speed: v_e,
            index: k,
            eps_gas,
            reference,
            reference_sn,
            free_fall: (st.release_time + v_ff / st.g, v_ff),
            history_gas,
            history_gas_sn,
        });
        start = start.max(k);
    }

    // Candidates: from `start`, above the floor clearance, before the first contact.
    let mut end = start;
    while end < s.len()
        && s[end].x[2] - st.floor > st.floor_clearance
        && landing.is_none_or(|l| end < l.index)
    {
        end += 1;
    }
    if end <= start {
        return Err(Error::Invalid(format!(
            "{name}: no sample between the release (or surface entry) and the floor \
             clearance {} m: nothing to measure",
            st.floor_clearance
        )));
    }
    let (c0, c1) = (start, end - 1);
    let case_at = |eps: f64| SettlingCase {
        rho_p: st.rho_p,
        rho_f: fluid.rho,
        mu_f: fluid.mu(),
        d: st.d,
        g: st.g,
        eps,
    };
    // The plateau: median speed of the later half (in time) of the candidates; robust to
    // the short dips and spikes when the particle changes cell.
    let t_mid = 0.5 * (s[c0].t + s[c1].t);
    let mut later: Vec<f64> = (c0..=c1)
        .filter(|&i| s[i].t >= t_mid)
        .map(|i| speed(&s[i]))
        .collect();
    later.sort_by(f64::total_cmp);
    let plateau = later[later.len() / 2];
    let from_below = speed(&s[c0]) <= plateau;
    let first = (c0..=c1)
        .find(|&i| (speed(&s[i]) - plateau).abs() <= st.window_tol * plateau.abs())
        .expect("the median is a candidate");
    let last = c1;
    let n = last - first + 1;
    if n < st.min_window {
        return Err(Error::Invalid(format!(
            "{name}: the steady window t = [{}, {}] s has {n} sample(s), fewer than {}: \
             run the case longer (or release the particle higher)",
            s[first].t, s[last].t, st.min_window
        )));
    }
    let window = Window {
        first,
        last,
        t0: s[first].t,
        t1: s[last].t,
    };
    let v_measured = time_mean(s, first, last, speed);
    let eps_mean = if has_eps {
        time_mean(s, first, last, eps_of)
    } else {
        1.0
    };
    let has_uf = (first..=last).all(|i| s[i].uf.is_some());
    let uf_z_mean = has_uf.then(|| time_mean(s, first, last, |p| p.uf.map_or(0.0, |u| u[2])));
    let slip_mean =
        has_uf.then(|| time_mean(s, first, last, |p| p.uf.map_or(0.0, |u| u[2]) - p.v[2]));
    let weight = st.rho_p * std::f64::consts::PI / 6.0 * st.d.powi(3) * st.g;
    let force_over_weight = (first..=last)
        .all(|i| s[i].force.is_some())
        .then(|| time_mean(s, first, last, |p| p.force.map_or(0.0, |f| f[2])) / weight);
    let v_min_max = (first..=last).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), i| {
        (lo.min(speed(&s[i])), hi.max(speed(&s[i])))
    });

    let case = case_at(eps_mean);
    let v_ref = terminal_velocity(drag.as_ref(), &case);
    let v_ref_eps1 = terminal_velocity(drag.as_ref(), &case_at(1.0));
    let v_sn = terminal_velocity(sn.as_ref(), &case);
    if !(v_ref.is_finite() && v_sn.is_finite()) {
        return Err(Error::Invalid(format!(
            "no terminal velocity for {case:?} (drag {})",
            st.drag
        )));
    }
    let t_end = s.last().expect("2 samples or more").t;
    let (t0, v0) = match &entry {
        Some(e) => (e.t, e.speed),
        None => (st.release_time, 0.0),
    };
    let history_ref = history(drag.as_ref(), &case, t0, v0, t_end);
    let history_sn = history(sn.as_ref(), &case, t0, v0, t_end);
    Ok(Analysis {
        speeds,
        heights,
        slips,
        window,
        from_below,
        plateau,
        v_measured,
        v_first_last: (speed(&s[first]), speed(&s[last])),
        v_min_max,
        eps_mean,
        has_eps,
        uf_z_mean,
        slip_mean,
        force_over_weight,
        re_measured: fluid.rho * st.d * v_measured.abs() / fluid.mu(),
        fluid,
        v_ref,
        v_ref_eps1,
        v_sn,
        history: history_ref,
        history_sn,
        entry,
        landing,
        drag_label: drag_label(&st.drag, &st.force_props),
    })
}

// ---------------------------------------------------------------------------------------
// Output: CSV and plot
// ---------------------------------------------------------------------------------------

/// Writes one row per track sample: `t,z,vz,speed,eps,Ufz,ref_speed,sn_speed` (the
/// reference speeds interpolated at t, empty outside the reference histories).
pub fn write_csv(path: &Path, track: &Track, a: &Analysis) -> Result<()> {
    use std::fmt::Write as _;
    let mut out = String::from("# settling of particle ");
    let _ = writeln!(
        out,
        "{} of {}; speed = -vz; ref = {} at eps = {:.6}, sn = SchillerNaumannDrag",
        track.id,
        track.path.display(),
        a.drag_label,
        a.eps_mean
    );
    out.push_str("t,z,vz,speed,eps,Ufz,ref_speed,sn_speed\n");
    let opt = |v: Option<f64>| v.map(|x| format!("{x:.9e}")).unwrap_or_default();
    let both = |h: &[(f64, f64)], gas: Option<&[(f64, f64)]>, t: f64| {
        interpolate(h, t).or_else(|| gas.and_then(|g| interpolate(g, t)))
    };
    for p in &track.samples {
        let _ = writeln!(
            out,
            "{:.9e},{:.9e},{:.9e},{:.9e},{},{},{},{}",
            p.t,
            p.x[2],
            p.v[2],
            -p.v[2],
            opt(p.eps),
            opt(p.uf.map(|u| u[2])),
            opt(both(
                &a.history,
                a.entry.as_ref().map(|e| e.history_gas.as_slice()),
                p.t
            )),
            opt(both(
                &a.history_sn,
                a.entry.as_ref().map(|e| e.history_gas_sn.as_slice()),
                p.t
            )),
        );
    }
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    }
    std::fs::write(path, out).map_err(|e| Error::io(path, e))
}

/// What [`plot_settling`] draws besides the analysis.
#[derive(Debug, Clone)]
pub struct SettlingPlot<'a> {
    /// Title.
    pub title: String,
    /// Legend label of the run.
    pub label: &'a str,
    /// Relative tolerance of the terminal-velocity check (band of the zoom panel).
    pub tol: f64,
    /// Height of the free surface, if any.
    pub surface: Option<f64>,
    /// Height of the floor.
    pub floor: f64,
    /// The floor clearance of the window.
    pub floor_clearance: f64,
}

/// Colour of the slip speed.
const SLIP: RGBColor = RGBColor(230, 140, 0);

/// Whether the fluid moves at the particle (the slip differs from the speed somewhere).
fn has_flow(a: &Analysis) -> bool {
    a.slips.as_ref().is_some_and(|sl| {
        sl.iter()
            .zip(&a.speeds)
            .any(|(s, v)| (s.1 - v.1).abs() > 1e-6 * a.v_ref.abs())
    })
}

/// Draws three panels into the PNG `path`: the settling speed against time (measured and
/// the two reference histories, window limits), a zoom on the window (tolerance band around
/// the reference terminal velocity) and the height of the particle.
///
/// Call [`plot::load_font`] first.
pub fn plot_settling(path: &Path, a: &Analysis, p: &SettlingPlot) -> Result<()> {
    let root = BitMapBackend::new(path, (1000, 1400)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot::plot_err(path, e))?;
    let root = root
        .titled(&p.title, (FAMILY, 22))
        .map_err(|e| plot::plot_err(path, e))?;
    let areas = root.split_evenly((3, 1));
    draw_speed(&areas[0], a, p).map_err(|e| plot::plot_err(path, e))?;
    draw_zoom(&areas[1], a, p).map_err(|e| plot::plot_err(path, e))?;
    draw_height(&areas[2], a, p).map_err(|e| plot::plot_err(path, e))?;
    root.present().map_err(|e| plot::plot_err(path, e))?;
    Ok(())
}

fn draw_speed(area: &Area, a: &Analysis, p: &SettlingPlot) -> std::result::Result<(), String> {
    let gas = a.entry.as_ref();
    let t_max = a.speeds.last().map_or(1.0, |q| q.0).max(1e-12) * 1.02;
    let all = a
        .speeds
        .iter()
        .chain(&a.history)
        .chain(&a.history_sn)
        .chain(
            gas.iter()
                .flat_map(|e| e.history_gas.iter().chain(&e.history_gas_sn)),
        );
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    for &(_, v) in all {
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    let pad = 0.08 * (hi - lo).max(1e-12);
    let y0 = lo - if lo < 0.0 { pad } else { 0.0 };
    let y1 = hi + pad;
    let mut chart = panel(
        area,
        "Settling speed −v_z of the particle and the references for the fluid at rest",
        0.0..t_max,
        y0..y1,
        "−v_z [m/s]",
    )?;
    let (c_run, c_ref, c_sn) = (COLOURS[0], COLOURS[1], COLOURS[2]);
    draw_line(&mut chart, thin(&a.speeds, 20000), Pen::solid(c_run, 1))?
        .label(p.label.to_string())
        .legend(key(c_run, 2));
    if let Some(sl) = a.slips.as_ref().filter(|_| has_flow(a)) {
        draw_line(&mut chart, thin(sl, 20000), Pen::solid(SLIP, 1))?
            .label("slip Uf_z − v_z")
            .legend(key(SLIP, 2));
    }
    let ref_label = format!(
        "{}, eps = {:.4} (v_t = {:.5} m/s)",
        a.drag_label, a.eps_mean, a.v_ref
    );
    let sn_label = format!("SchillerNaumannDrag (v_t = {:.5} m/s)", a.v_sn);
    for (h, gas_h, c, label) in [
        (&a.history, gas.map(|e| &e.history_gas), c_ref, ref_label),
        (
            &a.history_sn,
            gas.map(|e| &e.history_gas_sn),
            c_sn,
            sn_label,
        ),
    ] {
        let pen = Pen::dashed(c, 2, 8, 5);
        draw_line(&mut chart, thin(h, 4000), pen)?
            .label(label)
            .legend(key(c, 2));
        if let Some(g) = gas_h {
            draw_line(&mut chart, thin(g, 2000), pen)?;
        }
    }
    let grey = RGBColor(120, 120, 120);
    for t in [a.window.t0, a.window.t1] {
        draw_line(&mut chart, [(t, y0), (t, y1)], Pen::dashed(grey, 1, 4, 4))?;
    }
    let bar = y1 - 0.3 * pad;
    draw_line(
        &mut chart,
        [(a.window.t0, bar), (a.window.t1, bar)],
        Pen::solid(grey, 3),
    )?
    .label("steady window")
    .legend(key(grey, 3));
    if let Some(e) = gas {
        let c = COLOURS[3];
        draw_line(&mut chart, [(e.t, y0), (e.t, y1)], Pen::dashed(c, 2, 2, 3))?
            .label(format!("surface entry (t = {:.4} s)", e.t))
            .legend(key(c, 2));
    }
    legend_box(&mut chart, SeriesLabelPosition::MiddleRight)
}

fn draw_zoom(area: &Area, a: &Analysis, p: &SettlingPlot) -> std::result::Result<(), String> {
    let w = a.window;
    let in_window: Vec<(f64, f64)> = a.speeds[w.first..=w.last].to_vec();
    let dev = in_window
        .iter()
        .map(|q| (q.1 - a.v_ref).abs())
        .fold(0.0, f64::max);
    let half = (2.0 * p.tol * a.v_ref.abs()).max(1.15 * dev).max(1e-12);
    let (y0, y1) = (a.v_ref - half, a.v_ref + half);
    let (t0, t1) = (w.t0, if w.t1 > w.t0 { w.t1 } else { w.t0 + 1.0 });
    let caption = format!(
        "Steady window: mean −v_z = {:.5} m/s vs {:.5} m/s ({:+.2} %), band ±{} %",
        a.v_measured,
        a.v_ref,
        100.0 * (a.v_measured - a.v_ref) / a.v_ref,
        100.0 * p.tol
    );
    let mut chart = panel(area, &caption, t0..t1, y0..y1, "−v_z [m/s]")?;
    let (c_run, c_ref, c_sn) = (COLOURS[0], COLOURS[1], COLOURS[2]);
    let band = p.tol * a.v_ref.abs();
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(t0, a.v_ref - band), (t1, a.v_ref + band)],
            c_ref.mix(0.12).filled(),
        )))
        .map_err(plot::erase)?
        .label(format!("±{} % of the reference", 100.0 * p.tol))
        .legend(move |(x, y)| {
            Rectangle::new([(x, y - 5), (x + 20, y + 5)], c_ref.mix(0.2).filled())
        });
    draw_line(&mut chart, thin(&in_window, 20000), Pen::solid(c_run, 1))?
        .label(p.label.to_string())
        .legend(key(c_run, 2));
    if let Some(sl) = a.slips.as_ref().filter(|_| has_flow(a)) {
        draw_line(
            &mut chart,
            thin(&sl[w.first..=w.last], 20000),
            Pen::solid(SLIP, 1),
        )?
        .label("slip Uf_z − v_z")
        .legend(key(SLIP, 2));
    }
    let level = |v: f64| [(t0, v), (t1, v)];
    draw_line(&mut chart, level(a.v_measured), Pen::dashed(c_run, 2, 8, 5))?
        .label("measured mean")
        .legend(key(c_run, 2));
    draw_line(&mut chart, level(a.v_ref), Pen::solid(c_ref, 2))?
        .label(format!("{} v_t at eps = {:.4}", a.drag_label, a.eps_mean))
        .legend(key(c_ref, 2));
    if a.v_sn > y0 && a.v_sn < y1 {
        draw_line(&mut chart, level(a.v_sn), Pen::solid(c_sn, 2))?
            .label("SchillerNaumannDrag v_t")
            .legend(key(c_sn, 2));
    }
    legend_box(&mut chart, SeriesLabelPosition::LowerRight)
}

fn draw_height(area: &Area, a: &Analysis, p: &SettlingPlot) -> std::result::Result<(), String> {
    let t_max = a.heights.last().map_or(1.0, |q| q.0).max(1e-12) * 1.02;
    let mut z_hi = a.heights.iter().map(|q| q.1).fold(p.floor, f64::max);
    if let Some(zs) = p.surface {
        z_hi = z_hi.max(zs);
    }
    let z_lo = p.floor;
    let pad = 0.05 * (z_hi - z_lo).max(1e-12);
    let mut chart = panel(
        area,
        "Height z of the particle centre",
        0.0..t_max,
        z_lo..(z_hi + pad),
        "z [m]",
    )?;
    let c_run = COLOURS[0];
    draw_line(&mut chart, thin(&a.heights, 20000), Pen::solid(c_run, 1))?
        .label(p.label.to_string())
        .legend(key(c_run, 2));
    let grey = RGBColor(120, 120, 120);
    let clear = p.floor + p.floor_clearance;
    draw_line(
        &mut chart,
        [(0.0, clear), (t_max, clear)],
        Pen::dashed(grey, 1, 4, 4),
    )?
    .label("floor clearance of the window")
    .legend(key(grey, 1));
    if let Some(zs) = p.surface {
        let c = COLOURS[3];
        draw_line(&mut chart, [(0.0, zs), (t_max, zs)], Pen::solid(c, 2))?
            .label("initial free surface")
            .legend(key(c, 2));
    }
    legend_box(&mut chart, SeriesLabelPosition::UpperRight)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::coupling::forces::DiFeliceDrag;

    fn phase(name: &str, rho: f64, mu: f64) -> Phase {
        Phase {
            name: name.into(),
            rho,
            nu: mu / rho,
        }
    }

    fn settings(d: f64, rho_p: f64, liquid: Phase) -> Settings {
        Settings {
            d,
            rho_p,
            g: 9.81,
            liquid,
            gas: None,
            surface: None,
            floor: 0.0,
            floor_clearance: 1.5 * d,
            window_tol: 0.01,
            min_window: 10,
            release_time: 0.0,
            release_height: None,
            drag: "DiFeliceDrag".into(),
            force_props: ForceProps::default(),
        }
    }

    /// A track file from (t, speed) with positions integrated from z0, eps and Uf = 0.
    fn track_text(points: &[(f64, f64)], z0: f64, eps: f64) -> String {
        let mut s = String::from("# time id x y z vx vy vz Fx Fy Fz eps Ufx Ufy Ufz\n");
        let mut z = z0;
        let mut prev: Option<(f64, f64)> = None;
        for &(t, v) in points {
            if let Some((tp, vp)) = prev {
                z -= 0.5 * (v + vp) * (t - tp);
            }
            prev = Some((t, v));
            s.push_str(&format!(
                "{t} 1 0.1 0.1 {z:.12e} 0 0 {:.12e} 0 0 1e-3 {eps} 0 0 0\n",
                -v
            ));
        }
        s
    }

    #[test]
    fn dictionary_reader() {
        let text = r#"
FoamFile { version 2.0; format ascii; class dictionary; object couplingProperties; }
// comment
#include "nothing"
couplingInterval 100;   /* block
comment */
forceModels (DiFeliceDrag gradPForce);
DiFeliceDragProps { model B; }
liggghtsScript "../DEM/in.liggghts_run";
water { transportModel Newtonian; nu [0 2 -1 0 0 0 0] 1e-06; rho rho [1 -3 0 0 0 0 0] 998.2; }
nested { a { b 2; } list ( (1 2) (3 4) ); }
"#;
        let d = parse_dict(text, Path::new("cp")).unwrap();
        assert_eq!(d.scalar("couplingInterval"), Some(100.0));
        assert_eq!(
            d.word_list("forceModels").unwrap(),
            ["DiFeliceDrag", "gradPForce"]
        );
        assert_eq!(
            d.dict("DiFeliceDragProps").unwrap().word("model"),
            Some("B")
        );
        assert_eq!(d.word("liggghtsScript"), Some("../DEM/in.liggghts_run"));
        let w = d.dict("water").unwrap();
        assert_eq!(w.scalar("nu"), Some(1e-6));
        assert_eq!(w.scalar("rho"), Some(998.2));
        assert_eq!(
            d.dict("nested").unwrap().dict("a").unwrap().scalar("b"),
            Some(2.0)
        );
        assert!(parse_dict("a 1", Path::new("f")).is_err());
        assert!(parse_dict("a { b 1; ", Path::new("f")).is_err());
        let e = parse_dict("a 1;\nb }", Path::new("f")).unwrap_err();
        assert!(e.to_string().contains("f:2"), "{e}");
    }

    /// fuzz/regressions/settling_dict/deep-nesting: 50000 nested dictionaries overflowed the
    /// stack of the recursive reader.
    #[test]
    fn deeply_nested_dictionaries_are_an_error() {
        let deep = "a {".repeat(50_000);
        let e = parse_dict(&deep, Path::new("f")).unwrap_err();
        assert!(
            e.to_string().contains("nested deeper than 200 levels"),
            "{e}"
        );
        let ok = format!("{}b 1;{}", "a {".repeat(200), "}".repeat(200));
        assert!(parse_dict(&ok, Path::new("f")).is_ok());
    }

    #[test]
    fn dem_script_reader() {
        let p = parse_dem_script(
            "create_atoms    1 single 0.1 0.1 0.54 units box\n\
             # set atom 1 diameter 9\n\
             set             atom 1 diameter 0.01 density 2500\n",
        );
        assert_eq!(p.diameter, Some(0.01));
        assert_eq!(p.density, Some(2500.0));
        assert_eq!(p.position, Some([0.1, 0.1, 0.54]));
        let p = parse_dem_script("set atom 1 diameter ${d} density 2500");
        assert_eq!((p.diameter, p.density), (None, Some(2500.0)));
    }

    #[test]
    fn track_reader_by_header_names() {
        let text = "# particles\n# id time vz z y x vy vx eps\n\
                    1 0.002 -0.2 0.5 0 0 0 0 0.99\n\
                    2 0.001 -0.1 0.6 0 0 0 0 0.99\n\
                    1 0.001 -0.1 0.6 0 0 0 0 0.98\n";
        let e = parse_track(text, Path::new("t"), None).unwrap_err();
        assert!(e.to_string().contains("--id"), "{e}");
        let t = parse_track(text, Path::new("t"), Some(1)).unwrap();
        assert_eq!(t.ids, [1, 2]);
        assert_eq!(t.samples.len(), 2);
        assert_eq!(t.samples[0].t, 0.001);
        assert_eq!(t.samples[0].v[2], -0.1);
        assert_eq!(t.samples[1].x[2], 0.5);
        assert_eq!(t.samples[0].eps, Some(0.98));
        assert_eq!(t.samples[0].uf, None);
        let e = parse_track("1 2 3\n", Path::new("t"), None).unwrap_err();
        assert!(e.to_string().contains("header"), "{e}");
        let e = parse_track("# time id z vz\n0 1 0 0\n", Path::new("t"), None).unwrap_err();
        assert!(e.to_string().contains("`x`"), "{e}");
    }

    /// A synthetic track made from the reference history itself must give back the
    /// reference terminal velocity, at the eps of the track.
    #[test]
    fn synthetic_track_gives_the_reference_terminal_velocity() {
        for (liquid, d, rho_p, t_end) in [
            (phase("water", 1260.0, 1.5), 0.01, 2500.0, 3.0),
            (phase("water", 998.2, 9.98e-4), 0.0005, 1500.0, 1.0),
        ] {
            let eps = 0.992;
            let st = settings(d, rho_p, liquid.clone());
            let case = SettlingCase {
                rho_p,
                rho_f: liquid.rho,
                mu_f: liquid.mu(),
                d,
                g: 9.81,
                eps,
            };
            let drag = DiFeliceDrag::default();
            let v_t = terminal_velocity(&drag, &case);
            // Sampled like a CFD run: every 1e-3 s.
            let h = settling_history(&drag, &case, 0.0, t_end, 1e-4);
            let pts: Vec<(f64, f64)> = h.iter().step_by(10).copied().collect();
            let text = track_text(&pts, 0.5, eps);
            let track = parse_track(&text, Path::new("synthetic"), None).unwrap();
            let a = analyse(&track, &st).unwrap();
            assert!((a.eps_mean - eps).abs() < 1e-12);
            assert!((a.v_ref - v_t).abs() < 1e-12 * v_t);
            let rel = (a.v_measured - a.v_ref) / a.v_ref;
            println!(
                "d = {d}: v = {} vs {} ({rel:.2e}), window {:?}, SN {}",
                a.v_measured, a.v_ref, a.window, a.v_sn
            );
            assert!(rel.abs() < 2e-3, "rel {rel}");
            assert!(a.from_below && a.landing.is_none() && a.entry.is_none());
            // The weight m g of the total force column is 1e-3 N here.
            assert!(a.force_over_weight.is_some());
            assert_eq!(a.uf_z_mean, Some(0.0));
            // The reference history is the one the track was made from.
            for &(t, v) in pts.iter().skip(1) {
                let r = interpolate(&a.history, t).unwrap();
                assert!((r - v).abs() < 1e-5 * v_t, "t = {t}: {r} vs {v}");
            }
            // SN is faster than Di Felice at eps < 1.
            assert!(a.v_sn > a.v_ref);
        }
    }

    /// Air then water then the floor: the window is in the water, the entry is found,
    /// and the landing is measured.
    #[test]
    fn synthetic_drop_through_a_surface() {
        let water = phase("water", 998.2, 9.98e-4);
        let air = phase("air", 1.2, 1.78e-5);
        let (d, rho_p) = (0.001, 3000.0);
        let mut st = settings(d, rho_p, water.clone());
        st.gas = Some(air.clone());
        st.surface = Some(0.08);
        st.release_height = Some(0.125);
        let drag = DiFeliceDrag::default();
        let mk = |p: &Phase| SettlingCase {
            rho_p,
            rho_f: p.rho,
            mu_f: p.mu(),
            d,
            g: 9.81,
            eps: 1.0,
        };
        let dt = 1e-4;
        // In air: from rest to the surface.
        let air_h = settling_history(&drag, &mk(&air), 0.0, 0.2, dt);
        let mut pts = Vec::new();
        let mut z = 0.125;
        let mut k = 0;
        while z > 0.08 {
            pts.push((air_h[k].0, air_h[k].1, z));
            z -= 0.5 * (air_h[k].1 + air_h[k + 1].1) * dt;
            k += 1;
        }
        let (t_e, v_e) = air_h[k];
        // In water: from the entry speed to the floor, then at rest on it.
        let water_h = settling_history(&drag, &mk(&water), v_e, 1.0, dt);
        let mut j = 0;
        while z > 0.0005 {
            pts.push((t_e + water_h[j].0, water_h[j].1, z));
            z -= 0.5 * (water_h[j].1 + water_h[j + 1].1) * dt;
            j += 1;
        }
        let t_land = t_e + water_h[j].0;
        for i in 0..200 {
            pts.push((t_land + i as f64 * dt, 0.0, 0.0005));
        }
        let mut text = String::from("# time id x y z vx vy vz eps\n");
        for (t, v, z) in &pts {
            text.push_str(&format!("{t:.12e} 7 0 0 {z:.12e} 0 0 {:.12e} 1\n", -v));
        }
        let track = parse_track(&text, Path::new("drop"), None).unwrap();
        assert_eq!(track.id, 7);
        let a = analyse(&track, &st).unwrap();
        let e = a.entry.as_ref().unwrap();
        let v_t = terminal_velocity(&drag, &mk(&water));
        println!(
            "entry t = {} v = {} (ref {:?}), v = {} vs {v_t}, window {:?}, landing {:?}",
            e.t, e.speed, e.reference, a.v_measured, a.window, a.landing
        );
        assert!(!a.from_below);
        assert!((e.t - t_e).abs() < 2.0 * dt);
        let (rt, rv) = e.reference.unwrap();
        assert!((rt - t_e).abs() < 2.0 * dt && (rv - v_e).abs() < 1e-2 * v_e);
        assert!(((a.v_measured - v_t) / v_t).abs() < 2e-3);
        assert!(a.window.t0 > e.t);
        let l = a.landing.unwrap();
        assert!(l.z_end == 0.0005 && l.speed_end == 0.0 && l.min_abs_vz == 0.0);
        assert_eq!(l.rebounds, 0);
        assert!((l.impact_speed - v_t).abs() < 1e-2 * v_t);
        assert!(a.window.t1 < l.t);
        // A plot and a CSV can be written.
        let dir = tempfile::tempdir().unwrap();
        write_csv(&dir.path().join("s.csv"), &track, &a).unwrap();
        let csv = std::fs::read_to_string(dir.path().join("s.csv")).unwrap();
        assert_eq!(csv.lines().count(), pts.len() + 2);
        if plot::load_font(None).is_ok() {
            let png = dir.path().join("s.png");
            let p = SettlingPlot {
                title: "test".into(),
                label: "synthetic",
                tol: 0.05,
                surface: st.surface,
                floor: 0.0,
                floor_clearance: st.floor_clearance,
            };
            plot_settling(&png, &a, &p).unwrap();
            assert!(std::fs::metadata(&png).unwrap().len() > 1000);
        }
    }

    #[test]
    fn too_short_a_window_is_an_error() {
        let st = settings(0.01, 2500.0, phase("water", 1260.0, 1.5));
        let pts: Vec<(f64, f64)> = (0..5).map(|i| (i as f64 * 1e-3, 0.0)).collect();
        let track = parse_track(&track_text(&pts, 0.5, 1.0), Path::new("s"), None).unwrap();
        let e = analyse(&track, &st).unwrap_err();
        assert!(e.to_string().contains("run the case longer"), "{e}");
    }
}
