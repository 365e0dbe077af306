//! The report of `foamCompare front`: checks the settings, measures the front and the column
//! height of the case (and of the reference), prints the INFO lines and writes the CSV and the
//! plot; returns the checks.

use super::{Axis, DamBreakLines, FrontSample, Scaling};
use crate::case::Case;
use crate::check::{Check, TolSpec};
use crate::error::{Error, Result};
use crate::report::{folder_name, out, positive};
use crate::{front, plot};
use std::io::Write;
use std::path::PathBuf;

/// The settings of `foamCompare front` (its `--help` describes each).
#[derive(Debug, Clone)]
pub struct Options {
    /// The case measured (its 0/C gives the cell centres; its first write time the column).
    pub case: PathBuf,
    /// A second run of the same case, drawn alongside.
    pub reference: Option<PathBuf>,
    /// The phase-fraction field (liquid where >= 0.5).
    pub field: String,
    /// Write the plot (front on top, height below) to this PNG file.
    pub png: Option<PathBuf>,
    /// Write the series to this CSV file.
    pub csv: Option<PathBuf>,
    /// Martin & Moyce front data, columns T,Z (T = n t sqrt(g/a), Z = x/a).
    pub mm_front: Option<PathBuf>,
    /// Martin & Moyce height data, columns tau,H (tau = t sqrt(g/a), H = eta/(n^2 a)).
    pub mm_height: Option<PathBuf>,
    /// Axis the front runs along (rows of cells are lines along it).
    pub horizontal: Axis,
    /// Vertical axis [default: the direction of constant/g, else y].
    pub vertical: Option<Axis>,
    /// Column width a [m] [default: the front at the first write time, i.e. the column's
    /// widest row].
    pub column_width: Option<f64>,
    /// Column height h0 [m] [default: the height at the first write time].
    pub column_height: Option<f64>,
    /// Gravity [m/s^2] [default: |g| of constant/g, else 9.81].
    pub g: Option<f64>,
    /// Plot dimensionless (Z vs T, H vs tau) even without Martin & Moyce data.
    pub dimensionless: bool,
    /// Legend label of the case [default: its folder name].
    pub label: Option<String>,
    /// Legend label of the reference [default: its folder name].
    pub ref_label: Option<String>,
    /// TrueType font for the plot text [default: DejaVuSans from fonts-dejavu-core].
    pub font: Option<PathBuf>,
    /// Check the worst |Z_case - Z_ref| (front difference in units of a) at common times.
    pub check_front: Vec<TolSpec>,
    /// Check the worst |H_case - H_ref| (height difference in units of h0) at common times.
    pub check_height: Vec<TolSpec>,
}

/// Measures the dam break of `a`, the report written to `w`.
pub fn run(a: &Options, wr: &mut dyn Write) -> Result<Vec<Check>> {
    // Inputs of the plot first, so that a bad file is reported before the work.
    let mm_front = a.mm_front.as_deref().map(front::read_xy_csv).transpose()?;
    let mm_height = a.mm_height.as_deref().map(front::read_xy_csv).transpose()?;
    if a.png.is_some() {
        plot::load_font(a.font.as_deref())?;
    } else if a.mm_front.is_some() || a.mm_height.is_some() {
        eprintln!("warning: --mm-front/--mm-height are only drawn with --png");
    }
    let case = Case::open(&a.case)?;
    let reference = a.reference.as_ref().map(Case::open).transpose()?;
    let geometry = case.geometry()?;
    let gravity = case.gravity()?;
    let vertical = match a.vertical {
        Some(v) => v,
        None => gravity.and_then(Axis::of_gravity).unwrap_or(Axis::Y),
    };
    let g = match positive("--g", a.g)? {
        Some(g) => g,
        None => gravity
            .map(|g| (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt())
            .filter(|&g| g > 0.0)
            .unwrap_or(9.81),
    };
    let lines = DamBreakLines::new(&geometry.centres, a.horizontal, vertical)?;
    let samples = front::front_series(&case, &a.field, &geometry, &lines)?;
    let ref_samples = match &reference {
        Some(r) => Some(front::front_series(r, &a.field, &geometry, &lines)?),
        None => None,
    };

    let first = &samples[0];
    let width = match positive("--column-width", a.column_width)? {
        Some(w) => w,
        None => first.front.filter(|&w| w > 0.0).ok_or_else(|| {
            Error::Invalid(format!(
                "{}: no liquid at the first write time {}: cannot find the \
                 column width, pass --column-width",
                a.case.display(),
                first.time.name
            ))
        })?,
    };
    let h0 = match positive("--column-height", a.column_height)? {
        Some(h) => h,
        None => first.height.filter(|&h| h > 0.0).ok_or_else(|| {
            Error::Invalid(format!(
                "{}: no liquid at the wall at the first write time {}: cannot find the \
                 column height, pass --column-height",
                a.case.display(),
                first.time.name
            ))
        })?,
    };
    let scaling = Scaling { a: width, h0, g };
    let (n_rows, n_cols) = lines.counts();
    out!(
        wr,
        "foamCompare front: {}, field {}, horizontal {} vertical {}: {} horizontal row(s), {} wall \
         column(s), wall at {} = {:.6} m, floor at {} = {:.6} m",
        a.case.display(),
        a.field,
        a.horizontal.name(),
        vertical.name(),
        n_rows,
        n_cols,
        a.horizontal.name(),
        tidy(lines.wall),
        vertical.name(),
        tidy(lines.floor)
    );
    out!(
        wr,
        "column: a = {:.6} m, h0 = {:.6} m, n^2 = h0/a = {:.4}, g = {} m/s^2; \
         T = n t sqrt(g/a), Z = x/a, tau = t sqrt(g/a), H = eta/h0",
        scaling.a,
        scaling.h0,
        scaling.n2(),
        scaling.g
    );

    let label = a.label.clone().unwrap_or_else(|| folder_name(&a.case));
    let ref_label = a
        .ref_label
        .clone()
        .or_else(|| a.reference.as_deref().map(folder_name))
        .unwrap_or_default();
    print_front_table(wr, &label, &samples, &scaling);
    if let Some(rs) = &ref_samples {
        print_front_table(wr, &ref_label, rs, &scaling);
    }

    let mut series: Vec<(&str, &[FrontSample])> = vec![(&label, &samples)];
    if let Some(rs) = &ref_samples {
        series.push((&ref_label, rs));
    }
    if let Some(csv) = &a.csv {
        front::write_front_csv(csv, &series, &scaling)?;
        out!(wr, "wrote {}", csv.display());
    }
    if let Some(png) = &a.png {
        let (front_caption, height_caption) =
            plot::front_captions(a.horizontal, vertical, lines.transverse());
        let p = plot::FrontPlot {
            title: format!("Dam break: {}", folder_name(&a.case)),
            front_caption,
            height_caption,
            series: series
                .iter()
                .map(|&(label, samples)| plot::PlotSeries { label, samples })
                .collect(),
            scaling,
            dimensionless: a.dimensionless || mm_front.is_some() || mm_height.is_some(),
            mm_front: mm_front.as_ref(),
            mm_height: mm_height.as_ref(),
        };
        plot::plot_front(png, &p)?;
        out!(wr, "wrote {}", png.display());
    }

    let mut checks = Vec::new();
    if !a.check_front.is_empty() || !a.check_height.is_empty() {
        let Some(rs) = &ref_samples else {
            return Err(Error::Invalid(
                "--check-front/--check-height compare with --ref: give a reference case".into(),
            ));
        };
        let m = crate::case::match_times(
            &samples.iter().map(|s| s.time.clone()).collect::<Vec<_>>(),
            &rs.iter().map(|s| s.time.clone()).collect::<Vec<_>>(),
        );
        let missing: Vec<f64> = m.only_a.iter().chain(&m.only_b).map(|t| t.value).collect();
        let find =
            |v: &[FrontSample], t: &crate::case::TimeDir| v.iter().find(|s| s.time == *t).cloned();
        let pairs: Vec<(f64, FrontSample, FrontSample)> = m
            .common
            .iter()
            .filter_map(|(ta, tb)| Some((ta.value, find(&samples, ta)?, find(rs, tb)?)))
            .collect();
        let diff = |x: Option<f64>, y: Option<f64>| match (x, y) {
            (Some(x), Some(y)) => Some((x - y).abs()),
            (None, None) => Some(0.0),
            _ => None,
        };
        for &spec in &a.check_front {
            checks.push(Check::worst_of(
                format!("front_Z_diff{}", spec.range_label()),
                spec,
                pairs.iter().map(|(t, p, q)| {
                    (
                        *t,
                        diff(p.front.map(|x| scaling.z(x)), q.front.map(|x| scaling.z(x))),
                    )
                }),
                &missing,
            ));
        }
        for &spec in &a.check_height {
            checks.push(Check::worst_of(
                format!("height_H_diff{}", spec.range_label()),
                spec,
                pairs.iter().map(|(t, p, q)| {
                    (
                        *t,
                        diff(
                            p.height.map(|x| scaling.big_h(x)),
                            q.height.map(|x| scaling.big_h(x)),
                        ),
                    )
                }),
                &missing,
            ));
        }
    }
    Ok(checks)
}

/// `x`, with rounding noise around 0 (|x| < 1e-9) shown as 0.
fn tidy(x: f64) -> f64 {
    if x.abs() < 1e-9 {
        0.0
    } else {
        x
    }
}

fn print_front_table(wr: &mut dyn Write, label: &str, samples: &[FrontSample], s: &Scaling) {
    out!(wr, "{label}:");
    out!(
        wr,
        "{:>10} {:>11} {:>11} {:>8} {:>8} {:>8} {:>8}",
        "time",
        "front[m]",
        "height[m]",
        "T",
        "Z",
        "tau",
        "H"
    );
    let f = |v: Option<f64>, scale: &dyn Fn(f64) -> f64, w: usize, p: usize| {
        v.map_or_else(
            || format!("{:>w$}", "-"),
            |x| format!("{:>w$.p$}", scale(x)),
        )
    };
    for p in samples {
        let t = p.time.value;
        out!(
            wr,
            "{:>10} {} {} {:>8.4} {} {:>8.4} {}",
            p.time.name,
            f(p.front, &|x| x, 11, 6),
            f(p.height, &|x| x, 11, 6),
            s.big_t(t),
            f(p.front, &|x| s.z(x), 8, 4),
            s.tau(t),
            f(p.height, &|x| s.big_h(x), 8, 4),
        );
    }
}
