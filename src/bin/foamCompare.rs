//! `foamCompare`: compare two OpenFOAM runs of the same case, and measure a dam break's
//! water front and column height against Martin & Moyce (1952).
//!
//! ```text
//! foamCompare fields --case A --ref B [--field alpha.water] [--csv out.csv]
//!     [--check-mean TOL[:TMAX]]... [--check-volume TOL[:TMAX]] [--check-bounds TOL[:TMAX]]
//! foamCompare front --case A [--ref B] [--png out.png] [--csv out.csv]
//!     [--mm-front CSV --mm-height CSV] [--horizontal x] [--vertical y]
//! ```
//!
//! Checks print one line each, `CHECK <name> measured=<x> reference=<y> tol=<t> PASS|FAIL`.
//! Exit status: 0 when all is well, 1 on an error (message `error: ...` on stderr),
//! 2 on a command-line usage error, 3 when a check failed.
#![allow(non_snake_case)]

use cfdem_vof::post::case::Case;
use cfdem_vof::post::check::{Check, TolSpec};
use cfdem_vof::post::front::{self, Axis, DamBreakLines, FrontSample, Scaling};
use cfdem_vof::post::{metrics, plot, Error, Result};
use clap::{Args, Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// `println!` that ignores a closed stdout (e.g. piped into `head`) instead of panicking.
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

/// Compare OpenFOAM runs of the same case and check them against tolerances.
#[derive(Parser, Debug)]
#[command(name = "foamCompare", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Compare a scalar field of two runs on the same mesh at every common write time:
    /// volume-weighted mean |a-b|, liquid volume sum(a V), min and max.
    Fields(FieldsArgs),
    /// Water front (leading edge of the liquid: the furthest alpha = 0.5 crossing from the
    /// wall along any horizontal row of cells) and column height at the wall, for every
    /// write time; plot against time, with Martin & Moyce (1952) data when given.
    Front(FrontArgs),
}

#[derive(Args, Debug)]
struct FieldsArgs {
    /// The case checked (its 0/V and 0/C give the mesh).
    #[arg(long = "case", value_name = "DIR")]
    case: PathBuf,
    /// The reference case, run on the same mesh.
    #[arg(long = "ref", value_name = "DIR")]
    reference: PathBuf,
    /// The scalar field compared.
    #[arg(long, default_value = "alpha.water")]
    field: String,
    /// Write the per-time table to this CSV file.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Check the worst volume-weighted mean |a-b| over write times t <= TMAX (all times if
    /// no TMAX) against TOL. Repeatable.
    #[arg(long, value_name = "TOL[:TMAX]")]
    check_mean: Vec<TolSpec>,
    /// Check the worst relative difference of sum(a V) between the runs.
    #[arg(long, value_name = "TOL[:TMAX]")]
    check_volume: Vec<TolSpec>,
    /// Check how far the case's values leave [0, 1]: max(-min, max-1, 0).
    #[arg(long, value_name = "TOL[:TMAX]")]
    check_bounds: Vec<TolSpec>,
    /// Check how far the case's values leave the reference's [min, max] at the same time:
    /// max(min_ref - min_case, max_case - max_ref, 0).
    #[arg(long, value_name = "TOL[:TMAX]")]
    check_bounds_vs_ref: Vec<TolSpec>,
    /// Check the relative change of the case's sum(a V) from its first write time.
    #[arg(long, value_name = "TOL[:TMAX]")]
    check_conservation: Vec<TolSpec>,
}

#[derive(Args, Debug)]
struct FrontArgs {
    /// The case measured (its 0/C gives the cell centres; its first write time the column).
    #[arg(long = "case", value_name = "DIR")]
    case: PathBuf,
    /// A second run of the same case, drawn alongside.
    #[arg(long = "ref", value_name = "DIR")]
    reference: Option<PathBuf>,
    /// The phase-fraction field (liquid where >= 0.5).
    #[arg(long, default_value = "alpha.water")]
    field: String,
    /// Write the plot (front on top, height below) to this PNG file.
    #[arg(long, value_name = "FILE")]
    png: Option<PathBuf>,
    /// Write the series to this CSV file.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Martin & Moyce front data, columns T,Z (T = n t sqrt(g/a), Z = x/a).
    #[arg(long, value_name = "CSV")]
    mm_front: Option<PathBuf>,
    /// Martin & Moyce height data, columns tau,H (tau = t sqrt(g/a), H = eta/(n^2 a)).
    #[arg(long, value_name = "CSV")]
    mm_height: Option<PathBuf>,
    /// Axis the front runs along (rows of cells are lines along it).
    #[arg(long, value_enum, default_value = "x")]
    horizontal: Axis,
    /// Vertical axis [default: the direction of constant/g, else y].
    #[arg(long, value_enum)]
    vertical: Option<Axis>,
    /// Column width a [m] [default: the front at the first write time, i.e. the column's
    /// widest row].
    #[arg(long, value_name = "M")]
    column_width: Option<f64>,
    /// Column height h0 [m] [default: the height at the first write time].
    #[arg(long, value_name = "M")]
    column_height: Option<f64>,
    /// Gravity [m/s^2] [default: |g| of constant/g, else 9.81].
    #[arg(long, value_name = "M/S2")]
    g: Option<f64>,
    /// Plot dimensionless (Z vs T, H vs tau) even without Martin & Moyce data.
    #[arg(long)]
    dimensionless: bool,
    /// Legend label of the case [default: its folder name].
    #[arg(long)]
    label: Option<String>,
    /// Legend label of the reference [default: its folder name].
    #[arg(long)]
    ref_label: Option<String>,
    /// TrueType font for the plot text [default: DejaVuSans from fonts-dejavu-core].
    #[arg(long, value_name = "FILE")]
    font: Option<PathBuf>,
    /// Check the worst |Z_case - Z_ref| (front difference in units of a) at common times.
    #[arg(long, value_name = "TOL[:TMAX]")]
    check_front: Vec<TolSpec>,
    /// Check the worst |H_case - H_ref| (height difference in units of h0) at common times.
    #[arg(long, value_name = "TOL[:TMAX]")]
    check_height: Vec<TolSpec>,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Fields(a) => run_fields(&a),
        Command::Front(a) => run_front(&a),
    };
    match result {
        Ok(checks) => report(&checks),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

/// Prints the check lines (notes on stderr); exit status 3 if any failed.
fn report(checks: &[Check]) -> ExitCode {
    for c in checks {
        if let Some(n) = &c.note {
            eprintln!("note: {n}");
        }
        out!("{c}");
    }
    if checks.iter().all(Check::passed) {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(3)
    }
}

fn run_fields(a: &FieldsArgs) -> Result<Vec<Check>> {
    let case = Case::open(&a.case)?;
    let reference = Case::open(&a.reference)?;
    let geometry = case.geometry()?;
    let cmp = metrics::compare_cases(&case, &reference, &a.field, &geometry)?;
    out!(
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
    out!("{}", cmp.table().trim_end());
    let excursion = |mn: f64, mx: f64| (-mn).max(mx - 1.0).max(0.0);
    let worst =
        |f: &dyn Fn(&metrics::FieldStats) -> f64| cmp.rows.iter().map(f).fold(0.0, f64::max);
    out!(
        "INFO {}.excursion_out_of_[0,1] case={:.6e} reference={:.6e} (worst over the write times)",
        a.field,
        worst(&|r| excursion(r.min_case, r.max_case)),
        worst(&|r| excursion(r.min_ref, r.max_ref))
    );
    if let Some(csv) = &a.csv {
        cmp.write_csv(csv)?;
        out!("wrote {}", csv.display());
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

/// The last path component, for a legend label.
fn folder_name(p: &Path) -> String {
    std::fs::canonicalize(p)
        .ok()
        .and_then(|c| c.file_name().map(|n| n.to_string_lossy().into_owned()))
        .unwrap_or_else(|| p.display().to_string())
}

fn positive(what: &str, v: Option<f64>) -> Result<Option<f64>> {
    match v {
        Some(x) if !(x > 0.0 && x.is_finite()) => Err(Error::Invalid(format!(
            "{what} must be a positive number, got {x}"
        ))),
        _ => Ok(v),
    }
}

fn run_front(a: &FrontArgs) -> Result<Vec<Check>> {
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
    print_front_table(&label, &samples, &scaling);
    if let Some(rs) = &ref_samples {
        print_front_table(&ref_label, rs, &scaling);
    }

    let mut series: Vec<(&str, &[FrontSample])> = vec![(&label, &samples)];
    if let Some(rs) = &ref_samples {
        series.push((&ref_label, rs));
    }
    if let Some(csv) = &a.csv {
        front::write_front_csv(csv, &series, &scaling)?;
        out!("wrote {}", csv.display());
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
        out!("wrote {}", png.display());
    }

    let mut checks = Vec::new();
    if !a.check_front.is_empty() || !a.check_height.is_empty() {
        let Some(rs) = &ref_samples else {
            return Err(Error::Invalid(
                "--check-front/--check-height compare with --ref: give a reference case".into(),
            ));
        };
        let m = cfdem_vof::post::case::match_times(
            &samples.iter().map(|s| s.time.clone()).collect::<Vec<_>>(),
            &rs.iter().map(|s| s.time.clone()).collect::<Vec<_>>(),
        );
        let missing: Vec<f64> = m.only_a.iter().chain(&m.only_b).map(|t| t.value).collect();
        let find = |v: &[FrontSample], t: &cfdem_vof::post::case::TimeDir| {
            v.iter().find(|s| s.time == *t).cloned()
        };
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

fn print_front_table(label: &str, samples: &[FrontSample], s: &Scaling) {
    out!("{label}:");
    out!(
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
