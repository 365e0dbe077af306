//! An OpenFOAM case folder: its time directories, its cell geometry and its fields.

use super::error::{Error, Result};
use super::foamfile::{self, Value};
use std::path::PathBuf;

/// One time directory of a case.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeDir {
    /// The folder name as written by OpenFOAM (`0.05`, `1`, `1e-05`).
    pub name: String,
    /// Its numeric value.
    pub value: f64,
}

/// Relative tolerance for matching two time values that are written differently.
pub const TIME_MATCH_REL_TOL: f64 = 1e-9;

/// Whether two times are the same write time: equal names, or values within
/// [`TIME_MATCH_REL_TOL`] relative.
pub fn same_time(a: &TimeDir, b: &TimeDir) -> bool {
    a.name == b.name
        || a.value == b.value
        || (a.value - b.value).abs() <= TIME_MATCH_REL_TOL * a.value.abs().max(b.value.abs())
}

/// The outcome of matching the write times of two cases.
#[derive(Debug, Clone, Default)]
pub struct TimeMatch {
    /// Pairs (time of the first case, time of the second case), sorted by time.
    pub common: Vec<(TimeDir, TimeDir)>,
    /// Times of the first case only.
    pub only_a: Vec<TimeDir>,
    /// Times of the second case only.
    pub only_b: Vec<TimeDir>,
}

/// Matches two sorted lists of times (see [`same_time`]).
pub fn match_times(a: &[TimeDir], b: &[TimeDir]) -> TimeMatch {
    let mut m = TimeMatch::default();
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        if same_time(&a[i], &b[j]) {
            m.common.push((a[i].clone(), b[j].clone()));
            i += 1;
            j += 1;
        } else if a[i].value < b[j].value {
            m.only_a.push(a[i].clone());
            i += 1;
        } else {
            m.only_b.push(b[j].clone());
            j += 1;
        }
    }
    m.only_a.extend_from_slice(&a[i..]);
    m.only_b.extend_from_slice(&b[j..]);
    m
}

/// Cell volumes and centres of a mesh.
#[derive(Debug, Clone)]
pub struct CellGeometry {
    /// Cell volumes (field `V`).
    pub volumes: Vec<f64>,
    /// Cell centres (field `C`).
    pub centres: Vec<[f64; 3]>,
}

impl CellGeometry {
    /// Number of cells.
    pub fn len(&self) -> usize {
        self.volumes.len()
    }

    /// Whether the mesh has no cells.
    pub fn is_empty(&self) -> bool {
        self.volumes.is_empty()
    }
}

/// An OpenFOAM case folder.
#[derive(Debug, Clone)]
pub struct Case {
    /// The case folder.
    pub root: PathBuf,
}

impl Case {
    /// A case at `root`; fails if it is not a folder with a `system/controlDict`.
    pub fn open(root: impl Into<PathBuf>) -> Result<Case> {
        let root = root.into();
        if !root.is_dir() {
            return Err(Error::Missing {
                path: root,
                msg: "no such case folder".into(),
            });
        }
        if !root.join("system").join("controlDict").is_file() {
            return Err(Error::Missing {
                path: root,
                msg: "not an OpenFOAM case: no system/controlDict".into(),
            });
        }
        Ok(Case { root })
    }

    /// The numeric time directories, sorted by value; fails if there are none.
    pub fn times(&self) -> Result<Vec<TimeDir>> {
        let entries = std::fs::read_dir(&self.root).map_err(|e| Error::io(&self.root, e))?;
        let mut times = Vec::new();
        for entry in entries {
            let entry = entry.map_err(|e| Error::io(&self.root, e))?;
            let Ok(name) = entry.file_name().into_string() else {
                continue;
            };
            let Ok(value) = name.parse::<f64>() else {
                continue;
            };
            if value.is_finite() && entry.path().is_dir() {
                times.push(TimeDir { name, value });
            }
        }
        if times.is_empty() {
            return Err(Error::Missing {
                path: self.root.clone(),
                msg: "no time directories (has the case been set up and run?)".into(),
            });
        }
        times.sort_by(|a, b| a.value.total_cmp(&b.value));
        Ok(times)
    }

    /// Path of `field` at time `t`.
    pub fn field_path(&self, t: &TimeDir, field: &str) -> PathBuf {
        self.root.join(&t.name).join(field)
    }

    /// The scalar cell values of `field` at time `t`, checked to have `n_cells` values.
    pub fn scalar_field(&self, t: &TimeDir, field: &str, n_cells: usize) -> Result<Vec<f64>> {
        foamfile::read_field(&self.field_path(t, field))?.into_scalars(n_cells)
    }

    /// Cell volumes `V` and centres `C` from the earliest time directory holding `V`,
    /// as written by `postProcess -func writeCellVolumes -time 0` and
    /// `postProcess -func writeCellCentres -time 0`.
    pub fn geometry(&self) -> Result<CellGeometry> {
        let times = self.times()?;
        let Some(t) = times.iter().find(|t| self.field_path(t, "V").is_file()) else {
            return Err(Error::Missing {
                path: self.root.join(&times[0].name).join("V"),
                msg: "no cell-volume field V in any time directory: run \
                      `postProcess -func writeCellVolumes -time 0` in the case"
                    .into(),
            });
        };
        let v_path = self.field_path(t, "V");
        let c_path = self.field_path(t, "C");
        if !c_path.is_file() {
            return Err(Error::Missing {
                path: c_path,
                msg: "no cell-centre field C: run `postProcess -func writeCellCentres -time 0` \
                      in the case"
                    .into(),
            });
        }
        let v = foamfile::read_field(&v_path)?;
        let c = foamfile::read_field(&c_path)?;
        // A uniform mesh has `V` written as `uniform`: the cell count comes from `C`.
        let n = c.len().or(v.len()).ok_or_else(|| {
            Error::Invalid(format!(
                "{} and {} are both uniform: no cell count",
                v_path.display(),
                c_path.display()
            ))
        })?;
        if n == 0 {
            return Err(Error::Invalid(format!(
                "{}: the mesh has no cells",
                c_path.display()
            )));
        }
        let volumes = v.into_scalars(n)?;
        let centres = c.vectors(n)?;
        Ok(CellGeometry { volumes, centres })
    }

    /// The gravity vector `value` of `constant/g`, `None` if that file does not exist.
    pub fn gravity(&self) -> Result<Option<[f64; 3]>> {
        let path = self.root.join("constant").join("g");
        if !path.is_file() {
            return Ok(None);
        }
        match foamfile::read_entry(&path, "value")? {
            Some(Value::Vector(g)) => Ok(Some(g)),
            _ => Err(Error::Invalid(format!(
                "{}: no vector entry `value`",
                path.display()
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(name: &str) -> TimeDir {
        TimeDir {
            name: name.into(),
            value: name.parse().unwrap(),
        }
    }

    #[test]
    fn matching_by_name_and_value() {
        let a = [t("0"), t("0.05"), t("0.1"), t("0.3")];
        let b = [t("0"), t("5e-02"), t("0.1000000000001"), t("0.2")];
        let m = match_times(&a, &b);
        assert_eq!(m.common.len(), 3);
        assert_eq!(m.common[1].1.name, "5e-02");
        assert_eq!(m.only_a, vec![t("0.3")]);
        assert_eq!(m.only_b, vec![t("0.2")]);
        assert!(!same_time(&t("0.1"), &t("0.1000001")));
    }

    #[test]
    fn time_dirs_sorted_numerically() {
        let dir = tempfile::tempdir().unwrap();
        for d in [
            "0", "0.orig", "10", "2", "0.5", "constant", "system", "1e-05",
        ] {
            std::fs::create_dir(dir.path().join(d)).unwrap();
        }
        std::fs::write(dir.path().join("3"), "a file, not a time").unwrap();
        std::fs::write(dir.path().join("system/controlDict"), "").unwrap();
        let case = Case::open(dir.path()).unwrap();
        let names: Vec<_> = case.times().unwrap().into_iter().map(|t| t.name).collect();
        assert_eq!(names, ["0", "1e-05", "0.5", "2", "10"]);
        let e = case.geometry().unwrap_err();
        assert!(e.to_string().contains("writeCellVolumes"), "{e}");
    }

    #[test]
    fn missing_case_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        assert!(Case::open(dir.path().join("nope")).is_err());
        let e = Case::open(dir.path()).unwrap_err();
        assert!(e.to_string().contains("controlDict"), "{e}");
    }
}
