//! Cell-by-cell comparison of a scalar field between two cases on the same mesh.

use super::case::{match_times, Case, CellGeometry, TimeDir};
use super::check::{Check, TolSpec};
use super::error::{Error, Result};
use super::report::out;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Comparison of one write time.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldStats {
    /// The write time (of the case compared).
    pub time: TimeDir,
    /// Volume-weighted mean of `|a - b|`: `sum(V |a - b|) / sum(V)`.
    pub mean_abs_diff: f64,
    /// Largest `|a - b|` over the cells.
    pub max_abs_diff: f64,
    /// `sum(a V)` of the case (the liquid volume for a phase fraction).
    pub volume_case: f64,
    /// `sum(b V)` of the reference.
    pub volume_ref: f64,
    /// `(volume_case - volume_ref) / |volume_ref|` (0 if both are 0).
    pub volume_rel_diff: f64,
    /// Smallest cell value of the case.
    pub min_case: f64,
    /// Largest cell value of the case.
    pub max_case: f64,
    /// Smallest cell value of the reference.
    pub min_ref: f64,
    /// Largest cell value of the reference.
    pub max_ref: f64,
}

/// Statistics of `a` (case) against `b` (reference) for cell volumes `v`.
///
/// The three slices must have the same length, which is not zero.
pub fn field_stats(time: TimeDir, a: &[f64], b: &[f64], v: &[f64]) -> FieldStats {
    debug_assert!(a.len() == b.len() && a.len() == v.len());
    let (mut sum_v, mut sum_d, mut max_d) = (0.0, 0.0, 0.0f64);
    let (mut vol_a, mut vol_b) = (0.0, 0.0);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut lo_b, mut hi_b) = (f64::INFINITY, f64::NEG_INFINITY);
    for ((&x, &y), &w) in a.iter().zip(b).zip(v) {
        let d = (x - y).abs();
        sum_v += w;
        sum_d += w * d;
        max_d = max_d.max(d);
        vol_a += w * x;
        vol_b += w * y;
        lo = lo.min(x);
        hi = hi.max(x);
        lo_b = lo_b.min(y);
        hi_b = hi_b.max(y);
    }
    FieldStats {
        time,
        mean_abs_diff: sum_d / sum_v,
        max_abs_diff: max_d,
        volume_case: vol_a,
        volume_ref: vol_b,
        volume_rel_diff: rel_diff(vol_a, vol_b),
        min_case: lo,
        max_case: hi,
        min_ref: lo_b,
        max_ref: hi_b,
    }
}

/// `(a - b) / |b|`, 0 if `a == b`, infinite if only `b` is 0.
fn rel_diff(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else if b == 0.0 {
        f64::INFINITY
    } else {
        (a - b) / b.abs()
    }
}

/// Comparison of a field over all write times common to two cases.
#[derive(Debug, Clone)]
pub struct FieldComparison {
    /// The field compared.
    pub field: String,
    /// Number of cells.
    pub n_cells: usize,
    /// One row per common write time, sorted by time.
    pub rows: Vec<FieldStats>,
    /// Write times of the case that the reference does not have.
    pub only_case: Vec<TimeDir>,
    /// Write times of the reference that the case does not have.
    pub only_ref: Vec<TimeDir>,
}

/// Compares `field` of `case` with that of `reference` at every common write time, using
/// the cell volumes of `geometry` (the mesh of `case`).
pub fn compare_cases(
    case: &Case,
    reference: &Case,
    field: &str,
    geometry: &CellGeometry,
) -> Result<FieldComparison> {
    let m = match_times(&case.times()?, &reference.times()?);
    if m.common.is_empty() {
        return Err(Error::Invalid(format!(
            "{} and {} have no write time in common",
            case.root.display(),
            reference.root.display()
        )));
    }
    let n = geometry.len();
    let mut rows = Vec::with_capacity(m.common.len());
    for (ta, tb) in &m.common {
        let a = case.scalar_field(ta, field, n)?;
        let b = reference.scalar_field(tb, field, n)?;
        rows.push(field_stats(ta.clone(), &a, &b, &geometry.volumes));
    }
    Ok(FieldComparison {
        field: field.to_string(),
        n_cells: n,
        rows,
        only_case: m.only_a,
        only_ref: m.only_b,
    })
}

impl FieldComparison {
    /// Times present in one case only.
    fn unmatched(&self) -> Vec<f64> {
        let mut t: Vec<f64> = self
            .only_case
            .iter()
            .chain(&self.only_ref)
            .map(|t| t.value)
            .collect();
        t.sort_by(f64::total_cmp);
        t
    }

    fn worst(&self, name: &str, spec: TolSpec, f: impl Fn(&FieldStats) -> f64) -> Check {
        Check::worst_of(
            format!("{}.{name}{}", self.field, spec.range_label()),
            spec,
            self.rows.iter().map(|r| (r.time.value, Some(f(r)))),
            &self.unmatched(),
        )
    }

    /// Worst volume-weighted mean `|a - b|` over the times of `spec`.
    pub fn check_mean(&self, spec: TolSpec) -> Check {
        self.worst("mean_abs_diff", spec, |r| r.mean_abs_diff)
    }

    /// Worst `|sum(a V) - sum(b V)| / |sum(b V)|` over the times of `spec`.
    pub fn check_volume(&self, spec: TolSpec) -> Check {
        self.worst("volume_rel_diff", spec, |r| r.volume_rel_diff.abs())
    }

    /// Worst excursion of the case's values out of [0, 1]: `max(-min, max - 1, 0)`.
    pub fn check_bounds(&self, spec: TolSpec) -> Check {
        self.worst("bounds", spec, |r| {
            (-r.min_case).max(r.max_case - 1.0).max(0.0)
        })
    }

    /// Worst excursion of the case's values beyond the range of the reference's values at
    /// the same time: `max(min_ref - min_case, max_case - max_ref, 0)`.
    pub fn check_bounds_vs_ref(&self, spec: TolSpec) -> Check {
        self.worst("bounds_excess_over_ref", spec, |r| {
            (r.min_ref - r.min_case)
                .max(r.max_case - r.max_ref)
                .max(0.0)
        })
    }

    /// Worst relative change of the case's `sum(a V)` from the first common write time.
    pub fn check_conservation(&self, spec: TolSpec) -> Check {
        let v0 = self.rows[0].volume_case;
        self.worst("conservation", spec, |r| rel_diff(r.volume_case, v0).abs())
    }

    /// The comparison as a text table, one line per write time.
    pub fn table(&self) -> String {
        let mut s = format!("{:>10}", "time");
        for c in &COLUMNS {
            let _ = write!(s, " {:>w$}", c.header, w = c.width);
        }
        s.push('\n');
        for r in &self.rows {
            let _ = write!(s, "{:>10}", r.time.name);
            for (c, v) in COLUMNS.iter().zip(r.values()) {
                let (w, p) = (c.width, c.precision);
                let _ = if c.exp {
                    write!(s, " {v:>w$.p$e}")
                } else {
                    write!(s, " {v:>w$.p$}")
                };
            }
            s.push('\n');
        }
        s
    }

    /// Writes the comparison as CSV, one row per write time.
    pub fn write_csv(&self, path: &Path) -> Result<()> {
        let mut s = String::from("time");
        for c in &COLUMNS {
            let _ = write!(s, ",{}", c.name);
        }
        s.push('\n');
        for r in &self.rows {
            s.push_str(&r.time.name);
            for v in r.values() {
                let _ = write!(s, ",{v}");
            }
            s.push('\n');
        }
        std::fs::write(path, s).map_err(|e| Error::io(path, e))
    }
}

/// A column of [`FieldComparison::table`] and [`FieldComparison::write_csv`] after the time.
struct Column {
    /// CSV header: the name of the [`FieldStats`] field.
    name: &'static str,
    /// Table header.
    header: &'static str,
    /// Table width.
    width: usize,
    /// Table digits: after the point, of the mantissa when `exp`.
    precision: usize,
    /// Table in exponent notation.
    exp: bool,
}

const fn column(
    name: &'static str,
    header: &'static str,
    width: usize,
    precision: usize,
    exp: bool,
) -> Column {
    Column {
        name,
        header,
        width,
        precision,
        exp,
    }
}

/// The columns, in the order of [`FieldStats::values`].
const COLUMNS: [Column; 9] = [
    column("mean_abs_diff", "mean|diff|", 12, 4, true),
    column("max_abs_diff", "max|diff|", 12, 4, true),
    column("volume_case", "volume(case)", 14, 7, true),
    column("volume_ref", "volume(ref)", 14, 7, true),
    column("volume_rel_diff", "rel.vol.diff", 12, 4, true),
    column("min_case", "min(case)", 12, 4, true),
    column("max_case", "max(case)", 12, 8, false),
    column("min_ref", "min(ref)", 12, 4, true),
    column("max_ref", "max(ref)", 12, 8, false),
];

impl FieldStats {
    /// The values of [`COLUMNS`].
    fn values(&self) -> [f64; 9] {
        [
            self.mean_abs_diff,
            self.max_abs_diff,
            self.volume_case,
            self.volume_ref,
            self.volume_rel_diff,
            self.min_case,
            self.max_case,
            self.min_ref,
            self.max_ref,
        ]
    }
}

// ---------------------------------------------------------------------------------------
// The report of `foamCompare fields`
// ---------------------------------------------------------------------------------------

/// The settings of `foamCompare fields` (its `--help` describes each).
#[derive(Debug, Clone)]
pub struct Options {
    /// The case checked (its 0/V and 0/C give the mesh).
    pub case: PathBuf,
    /// The reference case, run on the same mesh.
    pub reference: PathBuf,
    /// The scalar field compared.
    pub field: String,
    /// Write the per-time table to this CSV file.
    pub csv: Option<PathBuf>,
    /// Check the worst volume-weighted mean |a-b| over write times t <= TMAX (all times if
    /// no TMAX) against TOL. Repeatable.
    pub check_mean: Vec<TolSpec>,
    /// Check the worst relative difference of sum(a V) between the runs.
    pub check_volume: Vec<TolSpec>,
    /// Check how far the case's values leave [0, 1]: max(-min, max-1, 0).
    pub check_bounds: Vec<TolSpec>,
    /// Check how far the case's values leave the reference's [min, max] at the same time:
    /// max(min_ref - min_case, max_case - max_ref, 0).
    pub check_bounds_vs_ref: Vec<TolSpec>,
    /// Check the relative change of the case's sum(a V) from its first write time.
    pub check_conservation: Vec<TolSpec>,
}

/// Compares the field of the two cases of `a`, the report written to `w`.
pub fn run(a: &Options, wr: &mut dyn std::io::Write) -> Result<Vec<Check>> {
    let case = Case::open(&a.case)?;
    let reference = Case::open(&a.reference)?;
    let geometry = case.geometry()?;
    let cmp = compare_cases(&case, &reference, &a.field, &geometry)?;
    out!(
        wr,
        "foamCompare fields: {} vs reference {}, field {}, {} cells, {} common write times",
        a.case.display(),
        a.reference.display(),
        a.field,
        cmp.n_cells,
        cmp.rows.len()
    );
    for (what, times) in [("case", &cmp.only_case), ("reference", &cmp.only_ref)] {
        if !times.is_empty() {
            let names: Vec<&str> = times.iter().map(|t| t.name.as_str()).collect();
            eprintln!(
                "warning: write times of the {what} only: {}",
                names.join(" ")
            );
        }
    }
    out!(wr, "{}", cmp.table().trim_end());
    let excursion = |mn: f64, mx: f64| (-mn).max(mx - 1.0).max(0.0);
    let worst = |f: &dyn Fn(&FieldStats) -> f64| cmp.rows.iter().map(f).fold(0.0, f64::max);
    out!(
        wr,
        "INFO {}.excursion_out_of_[0,1] case={:.6e} reference={:.6e} (worst over the write times)",
        a.field,
        worst(&|r| excursion(r.min_case, r.max_case)),
        worst(&|r| excursion(r.min_ref, r.max_ref))
    );
    if let Some(csv) = &a.csv {
        cmp.write_csv(csv)?;
        out!(wr, "wrote {}", csv.display());
    }
    let mut checks = Vec::new();
    checks.extend(a.check_mean.iter().map(|&s| cmp.check_mean(s)));
    checks.extend(a.check_volume.iter().map(|&s| cmp.check_volume(s)));
    checks.extend(a.check_bounds.iter().map(|&s| cmp.check_bounds(s)));
    checks.extend(
        a.check_bounds_vs_ref
            .iter()
            .map(|&s| cmp.check_bounds_vs_ref(s)),
    );
    checks.extend(
        a.check_conservation
            .iter()
            .map(|&s| cmp.check_conservation(s)),
    );
    Ok(checks)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t0() -> TimeDir {
        TimeDir {
            name: "0".into(),
            value: 0.0,
        }
    }

    #[test]
    fn volume_weighted_mean() {
        let v = [1.0, 3.0];
        let s = field_stats(t0(), &[1.0, 0.5], &[0.0, 0.5], &v);
        assert_eq!(s.mean_abs_diff, 0.25);
        assert_eq!(s.max_abs_diff, 1.0);
        assert_eq!(s.volume_case, 2.5);
        assert_eq!(s.volume_ref, 1.5);
        assert!((s.volume_rel_diff - 2.0 / 3.0).abs() < 1e-15);
        assert_eq!((s.min_case, s.max_case), (0.5, 1.0));
        let s = field_stats(t0(), &[0.0, 0.0], &[0.0, 0.0], &v);
        assert_eq!((s.mean_abs_diff, s.volume_rel_diff), (0.0, 0.0));
    }

    #[test]
    fn checks_over_rows() {
        let mut rows = vec![field_stats(t0(), &[1.0, 0.0], &[1.0, 0.0], &[1.0, 1.0])];
        let t1 = TimeDir {
            name: "0.5".into(),
            value: 0.5,
        };
        rows.push(field_stats(
            t1,
            &[1.0 + 1e-7, -2e-6],
            &[1.0, 0.0],
            &[1.0, 1.0],
        ));
        let c = FieldComparison {
            field: "alpha.water".into(),
            n_cells: 2,
            rows,
            only_case: vec![],
            only_ref: vec![],
        };
        let b = c.check_bounds("1e-6".parse().unwrap());
        assert_eq!(b.name, "alpha.water.bounds[all]");
        assert!((b.measured - 2e-6).abs() < 1e-18 && !b.passed());
        assert!(c.check_mean("1e-4:0.2".parse().unwrap()).passed());
        assert!(!c.check_mean("1e-7".parse().unwrap()).passed());
        assert!(c.check_volume("1e-3".parse().unwrap()).passed());
        let k = c.check_conservation("1e-9".parse().unwrap());
        assert!((k.measured - 1.9e-6).abs() < 1e-12, "{k}");
        let r = c.check_bounds_vs_ref("0".parse().unwrap());
        assert!((r.measured - 2e-6).abs() < 1e-18, "{r}");
        assert!(c.table().lines().count() == 3);
    }
}
