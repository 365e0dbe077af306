//! The outputs of a pouring validation: the CSV of the series with the theory and the plot.

use super::analysis::{Analysis, Point};
use super::series::Series;
use crate::error::{Error, Result};
use crate::plot::{self, draw_line, key, legend_box, panel, thin, Area, Pen, COLOURS, FAMILY};
use cfdem_text::dict::fmt_g;
use plotters::prelude::*;
use std::path::Path;

/// Writes one row per sample:
/// `t,level,theory,nominal,deviation,nParticles,liquidVolume,liquidVolume_rel,solidVolume`
/// (empty where a value is missing).
pub fn write_csv(path: &Path, series: &Series, a: &Analysis) -> Result<()> {
    use std::fmt::Write as _;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# pouring: probe {} of {}; theory = z0 + N(t - delay) Vp/A, z0 = {} m, Vp/A = {:.9e} m",
        series.probe,
        series.path.display(),
        a.z0,
        a.rise_per_grain
    );
    out.push_str(
        "t,level,theory,nominal,deviation,nParticles,liquidVolume,liquidVolume_rel,solidVolume\n",
    );
    let num = |x: f64| {
        if x.is_finite() {
            format!("{x:.9e}")
        } else {
            String::new()
        }
    };
    for (i, p) in a.samples.iter().enumerate() {
        let th = a.theory[i].1;
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{}",
            num(p.t),
            num(p.level),
            num(th),
            a.nominal.as_ref().map_or(String::new(), |v| num(v[i].1)),
            num(p.level - th),
            p.n,
            num(p.liquid),
            num(a.volume_rel[i].1),
            num(p.solid)
        );
    }
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    }
    std::fs::write(path, out).map_err(|e| Error::io(path, e))
}

/// What [`plot_pouring`] draws besides the analysis.
#[derive(Debug, Clone)]
pub struct PouringPlot<'a> {
    /// Title.
    pub title: String,
    /// Legend label of the run.
    pub label: &'a str,
    /// Tolerance of the level during pouring, m (band of the deviation panel).
    pub tol_during: Option<f64>,
    /// Tolerance of the final level, m, and its reference.
    pub final_check: Option<(f64, f64)>,
    /// Tolerance of the liquid volume (relative).
    pub tol_volume: f64,
    /// Legend label of the nominal line.
    pub nominal_label: Option<String>,
}

/// Draws three panels into the PNG `path`: the elevation with the theoretical lines, its
/// deviation from the theory, and the relative change of the liquid volume.
///
/// Call [`plot::load_font`] first.
pub fn plot_pouring(path: &Path, a: &Analysis, p: &PouringPlot) -> Result<()> {
    let root = BitMapBackend::new(path, (1000, 1400)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot::plot_err(path, e))?;
    let root = root
        .titled(&p.title, (FAMILY, 22))
        .map_err(|e| plot::plot_err(path, e))?;
    let areas = root.split_by_breakpoints::<i32, i32, _, _>([], [620, 1000]);
    draw_level(&areas[0], a, p).map_err(|e| plot::plot_err(path, e))?;
    draw_deviation(&areas[1], a, p).map_err(|e| plot::plot_err(path, e))?;
    draw_volume(&areas[2], a, p).map_err(|e| plot::plot_err(path, e))?;
    root.present().map_err(|e| plot::plot_err(path, e))?;
    Ok(())
}

/// Range of the finite values of `pts`, padded by `pad` of its span (at least `min_span`).
fn y_range<'a>(pts: impl Iterator<Item = &'a Point>, pad: f64, min_span: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &(_, v) in pts {
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if lo > hi {
        return (0.0, 1.0);
    }
    let span = (hi - lo).max(min_span);
    let mid = 0.5 * (lo + hi);
    (mid - (0.5 + pad) * span, mid + (0.5 + pad) * span)
}

/// The time axis of the panels.
fn t_range(a: &Analysis) -> std::ops::Range<f64> {
    let t1 = a.samples.last().map_or(1.0, |q| q.t);
    0.0..(t1 * 1.02).max(1e-12)
}

const GREY: RGBColor = RGBColor(120, 120, 120);

/// A vertical dashed grey line at `t` labelled `label` (the end of pouring).
fn pour_end_line(
    chart: &mut plot::Chart,
    t: f64,
    y: (f64, f64),
    label: Option<String>,
) -> Result<()> {
    let anno = draw_line(chart, [(t, y.0), (t, y.1)], Pen::dashed(GREY, 1, 4, 4))?;
    if let Some(l) = label {
        anno.label(l).legend(key(GREY, 1));
    }
    Ok(())
}

fn draw_level(area: &Area, a: &Analysis, p: &PouringPlot) -> Result<()> {
    let mut refs: Vec<Point> = vec![(0.0, a.z0), (0.0, a.theory_final)];
    if let Some((_, r)) = p.final_check {
        refs.push((0.0, r));
    }
    let (y0, y1) = y_range(a.measured.iter().chain(&a.theory).chain(&refs), 0.08, 1e-3);
    let tr = t_range(a);
    let mut chart = panel(
        area,
        "Free-surface elevation at the probe and the level of the inserted grain volume",
        tr.clone(),
        y0..y1,
        "elevation z [m]",
    )?;
    let (c_run, c_th, c_nom, c_fin) = (COLOURS[0], COLOURS[1], COLOURS[2], COLOURS[3]);
    if let Some((tol, r)) = p.final_check {
        let (f0, f1) = a.final_window;
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(f0, r - tol), (f1, r + tol)],
                c_fin.mix(0.15).filled(),
            )))
            .map_err(plot::erase)?
            .label(format!(
                "final reference {} m ± {} mm (last {} s)",
                fmt_g(r),
                fmt_g(1e3 * tol),
                fmt_g(f1 - f0)
            ))
            .legend(move |(x, y)| {
                Rectangle::new([(x, y - 5), (x + 20, y + 5)], c_fin.mix(0.25).filled())
            });
        draw_line(
            &mut chart,
            [(tr.start, r), (tr.end, r)],
            Pen::dashed(c_fin, 1, 6, 4),
        )?;
    }
    if let (Some(nom), Some(label)) = (&a.nominal, &p.nominal_label) {
        draw_line(&mut chart, thin(nom, 4000), Pen::dashed(c_nom, 2, 3, 4))?
            .label(label.clone())
            .legend(key(c_nom, 2));
    }
    draw_line(&mut chart, thin(&a.measured, 20000), Pen::solid(c_run, 2))?
        .label(p.label.to_string())
        .legend(key(c_run, 2));
    draw_line(
        &mut chart,
        thin(&a.theory, 20000),
        Pen::dashed(c_th, 2, 8, 5),
    )?
    .label(if a.solid_volume_theory {
        "z0 + V_s(t) / A (V_s: solid volume, from the series)"
    } else {
        "z0 + N(t) Vp / A (N: grains inserted, from the series)"
    })
    .legend(key(c_th, 2));
    pour_end_line(
        &mut chart,
        a.pour_window.1,
        (y0, y1),
        Some(format!(
            "end of the pouring window (t = {:.3} s)",
            a.pour_window.1
        )),
    )?;
    legend_box(&mut chart, SeriesLabelPosition::LowerRight)
}

fn draw_deviation(area: &Area, a: &Analysis, p: &PouringPlot) -> Result<()> {
    let mm: Vec<Point> = a.deviation.iter().map(|q| (q.0, 1e3 * q.1)).collect();
    let band = p.tol_during.map(|t| 1e3 * t);
    let lims = band.map_or(vec![], |b| vec![(0.0, -b), (0.0, b)]);
    let (y0, y1) = y_range(mm.iter().chain(&lims), 0.1, 0.1);
    let caption = match a.worst_during {
        Some((t, d)) => format!(
            "Elevation − theory: worst {:+.3} mm (t = {:.3} s) while pouring",
            1e3 * d,
            t
        ),
        None => "Elevation − theory".to_string(),
    };
    let mut chart = panel(area, &caption, t_range(a), y0..y1, "z − theory [mm]")?;
    let (c_run, c_th) = (COLOURS[0], COLOURS[1]);
    if let Some(b) = band {
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(a.pour_window.0, -b), (a.pour_window.1, b)],
                c_th.mix(0.12).filled(),
            )))
            .map_err(plot::erase)?
            .label(format!("± {} mm while pouring", fmt_g(b)))
            .legend(move |(x, y)| {
                Rectangle::new([(x, y - 5), (x + 20, y + 5)], c_th.mix(0.2).filled())
            });
    }
    draw_line(&mut chart, thin(&mm, 20000), Pen::solid(c_run, 1))?
        .label(p.label.to_string())
        .legend(key(c_run, 2));
    let tr = t_range(a);
    draw_line(
        &mut chart,
        [(tr.start, 0.0), (tr.end, 0.0)],
        Pen::solid(c_th, 1),
    )?;
    pour_end_line(&mut chart, a.pour_window.1, (y0, y1), None)?;
    legend_box(&mut chart, SeriesLabelPosition::LowerRight)
}

fn draw_volume(area: &Area, a: &Analysis, p: &PouringPlot) -> Result<()> {
    // In units of 1e-6.
    let ppm: Vec<Point> = a.volume_rel.iter().map(|q| (q.0, 1e6 * q.1)).collect();
    let tol = 1e6 * p.tol_volume;
    let lims = [(0.0, -tol), (0.0, tol)];
    let (y0, y1) = y_range(ppm.iter().chain(&lims), 0.1, 1e-3);
    let caption = format!(
        "Liquid volume Σ eps_f α V: (V − V0)/V0, worst {:+.3e} (V0 = {:.6e} m³)",
        a.worst_volume.1, a.v0
    );
    let mut chart = panel(area, &caption, t_range(a), y0..y1, "(V − V0)/V0 [10⁻⁶]")?;
    let c = COLOURS[0];
    draw_line(&mut chart, thin(&ppm, 20000), Pen::solid(c, 2))?
        .label(p.label.to_string())
        .legend(key(c, 2));
    let tr = t_range(a);
    for (k, v) in [-tol, tol].into_iter().enumerate() {
        let pen = Pen::dashed(COLOURS[1], 1, 6, 4);
        let anno = draw_line(&mut chart, [(tr.start, v), (tr.end, v)], pen)?;
        if k == 0 {
            anno.label(format!("± {} (tolerance)", fmt_g(p.tol_volume)))
                .legend(key(COLOURS[1], 1));
        }
    }
    pour_end_line(&mut chart, a.pour_window.1, (y0, y1), None)?;
    legend_box(&mut chart, SeriesLabelPosition::UpperLeft)
}
