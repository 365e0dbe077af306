//! The outputs of a settling validation: the CSV of the speeds and the plot.

use super::analysis::{interpolate, Analysis};
use super::track::Track;
use crate::error::{Error, Result};
use crate::plot::{self, draw_line, key, legend_box, panel, thin, Area, Pen, COLOURS, FAMILY};
use plotters::prelude::*;
use std::path::Path;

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

fn draw_speed(area: &Area, a: &Analysis, p: &SettlingPlot) -> Result<()> {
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

fn draw_zoom(area: &Area, a: &Analysis, p: &SettlingPlot) -> Result<()> {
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

fn draw_height(area: &Area, a: &Analysis, p: &SettlingPlot) -> Result<()> {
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
