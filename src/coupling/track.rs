//! The particle track, postProcessing/particles/<startTime>/particleTrack.dat: one line per
//! coupling step and tracked particle. Without settings every particle is tracked while
//! there are at most [`TRACK_MAX_PARTICLES`] (the log says when the track stops for more);
//! the optional `particleTrack` dictionary of constant/couplingProperties tracks a subset of
//! any run:
//!
//! ```text
//! particleTrack
//! {
//!     ids     (1 5 9);    // these LIGGGHTS atom ids
//!     every   100;        // and every 100th particle by id: ids 1, 101, 201, ...
//! }
//! ```
//!
//! Either key or both (the union); a subset is written whatever the particle count.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use super::forces::FluidAtParticle;
use super::properties::FILE;
use crate::error::{Error, Issue, Result};
use crate::foam::Case;

/// The columns of the particle track (in cfdem-text: the studies read them).
pub use cfdem_text::particle_track::TRACK_COLUMNS;

/// Largest particle count for which the track of all particles is written (without a
/// `particleTrack` dictionary).
pub const TRACK_MAX_PARTICLES: usize = 1000;

/// The dictionary of constant/couplingProperties.
pub const KEY: &str = "particleTrack";

/// The keys of the dictionary.
const KEYS: &[&str] = &["ids", "every"];

/// Which particles are tracked.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct TrackSelection {
    /// LIGGGHTS atom ids, ascending (`ids`).
    pub ids: Vec<i32>,
    /// Every n-th particle by id, ids 1, 1 + n, 1 + 2n, ... (`every`).
    pub every: Option<u32>,
}

impl TrackSelection {
    /// Whether particle `id` is tracked.
    pub fn contains(&self, id: i32) -> bool {
        self.ids.binary_search(&id).is_ok()
            || self
                .every
                .is_some_and(|n| id >= 1 && (id as i64 - 1) % n as i64 == 0)
    }

    /// The selection from the texts of the dictionary's entries (`(key, text, line)`, as
    /// OpenFOAM's parser gives them); all bad entries in one error.
    pub fn parse(entries: &[(String, String, i32)]) -> Result<TrackSelection> {
        let mut issues = Vec::new();
        let mut sel = TrackSelection::default();
        let at = |key: &str| format!("{KEY}/{key}");
        for (key, text, _) in entries {
            let t = text.trim();
            match key.as_str() {
                "ids" => match parse_ids(t) {
                    Some(ids) if !ids.is_empty() => sel.ids = ids,
                    _ => issues.push(Issue {
                        key: at(key),
                        problem: format!("expected a list of positive particle ids, found `{t}`"),
                        fix: "write `ids (1 5 9);` (LIGGGHTS atom ids)".into(),
                    }),
                },
                "every" => match t.parse::<u32>() {
                    Ok(n) if n >= 1 => sel.every = Some(n),
                    _ => issues.push(Issue {
                        key: at(key),
                        problem: format!("expected a positive integer, found `{t}`"),
                        fix: "write `every 100;` (ids 1, 101, 201, ...)".into(),
                    }),
                },
                _ => issues.push(Issue {
                    key: at(key),
                    problem: format!("unknown key `{key}`"),
                    fix: format!("valid keys of {KEY}: {}", KEYS.join(", ")),
                }),
            }
        }
        if entries.is_empty() {
            issues.push(Issue {
                key: KEY.into(),
                problem: "the dictionary selects no particle".into(),
                fix: format!(
                    "write `{KEY} {{ ids (1 5 9); }}` or `{KEY} {{ every 100; }}`, or remove it to \
                     track all particles of runs with up to {TRACK_MAX_PARTICLES}"
                ),
            });
        }
        match issues.len() {
            0 => Ok(sel),
            1 => {
                // one bad entry: named with its line, as the other keys of the file are
                let i = issues.remove(0);
                let line = entries
                    .iter()
                    .find(|(k, _, _)| at(k) == i.key)
                    .map_or(-1, |e| e.2);
                let file = if line >= 0 {
                    format!("{FILE} (line {line})")
                } else {
                    FILE.to_string()
                };
                Err(Error::input(&file, &i.key, i.problem, i.fix))
            }
            _ => Err(Error::Inputs {
                file: FILE.into(),
                issues,
            }),
        }
    }

    /// The `particleTrack` dictionary of constant/couplingProperties (read by
    /// [`super::properties::CouplingProperties::read`]), `None` if absent.
    pub fn read(case: &Case) -> Result<Option<TrackSelection>> {
        let Some((text, line)) = case.dict_entry(FILE, KEY)? else {
            return Ok(None);
        };
        if text != "{dictionary}" {
            return Err(Error::input(
                &if line >= 0 {
                    format!("{FILE} (line {line})")
                } else {
                    FILE.into()
                },
                KEY,
                format!("expected a dictionary, found `{}`", text.trim()),
                format!("write `{KEY} {{ ids (1 5 9); }}` or `{KEY} {{ every 100; }}`"),
            ));
        }
        let mut entries = Vec::new();
        for key in case.dict_keys(FILE, KEY)? {
            let key = key.trim_end_matches('/').to_string();
            let (t, line) = case
                .dict_entry(FILE, &format!("{KEY}/{key}"))?
                .unwrap_or_default();
            entries.push((key, t, line));
        }
        Self::parse(&entries).map(Some)
    }
}

/// `(1 5 9)` (OpenFOAM's list, optionally with its size in front: `3(1 5 9)`), ascending
/// without repeats; `None` unless every entry is a positive integer.
fn parse_ids(text: &str) -> Option<Vec<i32>> {
    let inner = text
        .trim_start_matches(|c: char| c.is_ascii_digit())
        .trim()
        .strip_prefix('(')?
        .strip_suffix(')')?;
    let mut ids = inner
        .split_whitespace()
        .map(|w| w.parse::<i32>().ok().filter(|&i| i >= 1))
        .collect::<Option<Vec<i32>>>()?;
    ids.sort_unstable();
    ids.dedup();
    Some(ids)
}

/// One coupling step's particles as the track writes them.
pub struct TrackRows<'a> {
    /// LIGGGHTS ids.
    pub id: &'a [i32],
    /// Positions.
    pub x: &'a [[f64; 3]],
    /// Velocities.
    pub v: &'a [[f64; 3]],
    /// Total fluid forces.
    pub force: &'a [[f64; 3]],
    /// The fluid at each particle.
    pub fluid: &'a [FluidAtParticle],
    /// The self-induced disturbance of each particle.
    pub self_velocity: &'a [[f64; 3]],
}

/// The track file and what goes into it.
#[derive(Debug, Default)]
pub struct ParticleTrack {
    /// The subset of `particleTrack`; `None`: all particles up to [`TRACK_MAX_PARTICLES`].
    selection: Option<TrackSelection>,
    writer: Option<BufWriter<File>>,
    /// The log said that the track is not written for so many particles.
    said_too_many: bool,
}

fn to_err(file: &Path, e: std::io::Error) -> Error {
    Error::Usage(format!("cannot write {}: {e}", file.display()))
}

impl ParticleTrack {
    /// The track of `selection` (`None`: all particles up to [`TRACK_MAX_PARTICLES`]).
    pub fn new(selection: Option<TrackSelection>) -> Self {
        if let Some(s) = &selection {
            let mut what = Vec::new();
            if !s.ids.is_empty() {
                what.push(format!("ids {:?}", s.ids));
            }
            if let Some(n) = s.every {
                what.push(format!(
                    "every {n}th particle by id (1, {}, ...)",
                    1 + n as i64
                ));
            }
            println!(
                "{KEY}: tracking {} in particleTrack.dat",
                what.join(" and ")
            );
        }
        ParticleTrack {
            selection,
            ..Self::default()
        }
    }

    /// The rows of `rows` to write this step, or `None` when the track is not written (more
    /// than [`TRACK_MAX_PARTICLES`] particles and no `particleTrack`: said in the log once).
    fn chosen(&mut self, rows: &TrackRows<'_>, time: f64) -> Option<Vec<usize>> {
        let n = rows.fluid.len();
        match &self.selection {
            Some(s) => Some((0..n).filter(|&i| s.contains(rows.id[i])).collect()),
            None if rows.id.len() > TRACK_MAX_PARTICLES => {
                if !self.said_too_many {
                    self.said_too_many = true;
                    println!(
                        "{KEY}: {} particles at time {time}, more than {TRACK_MAX_PARTICLES}: \
                         particleTrack.dat is not written from now on (the fields and \
                         VTK/particles are); to track a subset, add `{KEY} {{ ids (1 5 9); }}` \
                         or `{KEY} {{ every 100; }}` to {FILE}",
                        rows.id.len()
                    );
                }
                None
            }
            None => Some((0..n).collect()),
        }
    }

    /// Append this step's rows to postProcessing/particles/<start_time>/particleTrack.dat
    /// of `case_dir` (created with its header at the first call).
    pub fn write(
        &mut self,
        case_dir: &Path,
        start_time: &str,
        time: f64,
        rows: &TrackRows<'_>,
    ) -> Result<()> {
        let Some(chosen) = self.chosen(rows, time) else {
            return Ok(());
        };
        let file = PathBuf::from(case_dir)
            .join("postProcessing/particles")
            .join(start_time)
            .join("particleTrack.dat");
        if self.writer.is_none() {
            let dir = file.parent().expect("a file in a folder");
            std::fs::create_dir_all(dir).map_err(|e| to_err(dir, e))?;
            let f = File::create(&file).map_err(|e| to_err(&file, e))?;
            let mut w = BufWriter::new(f);
            writeln!(w, "# {}", TRACK_COLUMNS.join(" ")).map_err(|e| to_err(&file, e))?;
            self.writer = Some(w);
        }
        let w = self.writer.as_mut().expect("track opened above");
        let t = time;
        for i in chosen {
            let (x, v, f, pf, us) = (
                rows.x[i],
                rows.v[i],
                rows.force[i],
                &rows.fluid[i],
                rows.self_velocity[i],
            );
            writeln!(
                w,
                "{t:.9e} {} {:.9e} {:.9e} {:.9e} {:.9e} {:.9e} {:.9e} {:.9e} {:.9e} {:.9e} {:.9e} {:.9e} {:.9e} {:.9e} {:.9e} {:.9e} {:.9e}",
                rows.id[i], x[0], x[1], x[2], v[0], v[1], v[2], f[0], f[1], f[2], pf.eps, pf.u[0], pf.u[1], pf.u[2], us[0], us[1], us[2]
            )
            .map_err(|e| to_err(&file, e))?;
        }
        w.flush().map_err(|e| to_err(&file, e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(kv: &[(&str, &str)]) -> Vec<(String, String, i32)> {
        kv.iter()
            .map(|(k, v)| (k.to_string(), v.to_string(), 7))
            .collect()
    }

    #[test]
    fn selection_by_ids_and_every() {
        let s = TrackSelection::parse(&entries(&[("ids", "3(9 1 5)"), ("every", "100")])).unwrap();
        assert_eq!(s.ids, vec![1, 5, 9]);
        assert_eq!(s.every, Some(100));
        let tracked: Vec<i32> = (0..=305).filter(|&i| s.contains(i)).collect();
        assert_eq!(tracked, vec![1, 5, 9, 101, 201, 301]);
        let only = TrackSelection::parse(&entries(&[("ids", "(2)")])).unwrap();
        assert!(only.contains(2) && !only.contains(1) && !only.contains(3));
        let all = TrackSelection::parse(&entries(&[("every", "1")])).unwrap();
        assert!((1..50).all(|i| all.contains(i)));
    }

    /// Every bad entry is reported in one error naming the file, the key with its line, and
    /// the fix.
    #[test]
    fn bad_entries_name_file_key_and_fix() {
        let err = TrackSelection::parse(&entries(&[
            ("ids", "(1 -5 x)"),
            ("every", "0"),
            ("evry", "3"),
        ]))
        .unwrap_err()
        .to_string();
        for part in [
            "constant/couplingProperties",
            "particleTrack/ids",
            "`(1 -5 x)`",
            "write `ids (1 5 9);`",
            "particleTrack/every",
            "write `every 100;`",
            "unknown key `evry`",
            "valid keys of particleTrack: ids, every",
        ] {
            assert!(err.contains(part), "`{part}` missing in:\n{err}");
        }
        let one = TrackSelection::parse(&entries(&[("ids", "(x)")]))
            .unwrap_err()
            .to_string();
        assert!(
            one.starts_with("constant/couplingProperties (line 7): `particleTrack/ids`: "),
            "{one}"
        );
        let empty = TrackSelection::parse(&[]).unwrap_err().to_string();
        assert!(empty.contains("selects no particle"), "{empty}");
        for bad in ["()", "1 2", "(1.5)", "(0)"] {
            assert!(
                TrackSelection::parse(&entries(&[("ids", bad)])).is_err(),
                "{bad}"
            );
        }
    }

    fn fluid() -> FluidAtParticle {
        FluidAtParticle {
            u: [0.0; 3],
            eps: 1.0,
            rho: 0.0,
            mu: 0.0,
            ..FluidAtParticle::default()
        }
    }

    /// Without a selection the track stops above 1000 particles (the log says so once);
    /// with one, only the chosen rows are written, whatever the count.
    #[test]
    fn rows_written_by_count_and_selection() {
        let n = TRACK_MAX_PARTICLES + 1;
        let id: Vec<i32> = (1..=n as i32).collect();
        let (x, f) = (vec![[0.0; 3]; n], vec![fluid(); n]);
        let rows = TrackRows {
            id: &id,
            x: &x,
            v: &x,
            force: &x,
            fluid: &f,
            self_velocity: &x,
        };
        let mut all = ParticleTrack::new(None);
        assert_eq!(all.chosen(&rows, 0.1), None);
        assert!(all.said_too_many);
        let few = TrackRows {
            id: &id[..3],
            fluid: &f[..3],
            ..rows
        };
        assert_eq!(all.chosen(&few, 0.2), Some(vec![0, 1, 2]));
        let sel = TrackSelection {
            ids: vec![2, 1001],
            every: Some(500),
        };
        let mut some = ParticleTrack::new(Some(sel));
        assert_eq!(some.chosen(&rows, 0.1), Some(vec![0, 1, 500, 1000]));
        let dir = std::env::temp_dir().join(format!("track-test-{}", std::process::id()));
        some.write(&dir, "0", 0.1, &rows).unwrap();
        let text =
            std::fs::read_to_string(dir.join("postProcessing/particles/0/particleTrack.dat"))
                .unwrap();
        let ids: Vec<&str> = text
            .lines()
            .skip(1)
            .map(|l| l.split_whitespace().nth(1).unwrap())
            .collect();
        assert_eq!(ids, vec!["1", "2", "501", "1001"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
