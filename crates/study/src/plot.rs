//! The PNG plots of a study: metrics against a parameter (one line per combination of the
//! `lines` parameters), profiles (`x = "x"`, one line per variant), or the class map
//! (`y = ["class"]`: each variant a marker at its x and its row of `lines` values, coloured
//! ran / refused / failed).

use super::metrics::Row;
use super::spec::{value_label, Plot, Spec};
use super::variants::Variant;
use cfdem_post::plot::{draw_line, erase, key, legend_box, load_font, plot_err, Pen, FAMILY};
use cfdem_post::{Error, Result};
use plotters::prelude::*;

const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// The lines of plot `p`: (label, points sorted by x).
fn lines(
    spec: &Spec,
    p: &Plot,
    variants: &[Variant],
    rows: &[Row],
) -> Vec<(String, Vec<(f64, f64)>)> {
    let index = |name: &str| spec.parameters.iter().position(|(q, _)| q.name == name);
    let selected = |v: &Variant| {
        p.only.as_ref().is_none_or(|sel| {
            sel.iter()
                .all(|(k, want)| index(k).is_some_and(|i| v.values[i].label() == value_label(want)))
        })
    };
    let label_of = |v: &Variant, names: &[String]| {
        names
            .iter()
            .filter_map(|n| index(n).map(|i| format!("{n} = {}", v.values[i].label())))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut out: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    let mut push = |label: String, pt: (f64, f64)| match out.iter_mut().find(|(l, _)| *l == label) {
        Some((_, pts)) => pts.push(pt),
        None => out.push((label, vec![pt])),
    };
    for y in &p.y {
        let suffix = if p.y.len() > 1 {
            format!(" {y}")
        } else {
            String::new()
        };
        for r in rows.iter().filter(|r| r.metric == *y) {
            let v = &variants[r.variant];
            if !selected(v) {
                continue;
            }
            if p.x == "x" {
                let Some(x) = r.x else { continue };
                // one line per variant: named by the lines parameters, else by all
                let names: Vec<String> = if p.lines.is_empty() {
                    spec.parameters
                        .iter()
                        .map(|(q, _)| q.name.clone())
                        .collect()
                } else {
                    p.lines.clone()
                };
                push(format!("{}{suffix}", label_of(v, &names)), (x, r.value));
            } else if let Some(x) = index(&p.x).and_then(|i| v.values[i].as_f64()) {
                if r.x.is_none() {
                    push(format!("{}{suffix}", label_of(v, &p.lines)), (x, r.value));
                }
            }
        }
    }
    for (_, pts) in &mut out {
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    out
}

/// The class map: x the parameter, one row per combination of the `lines` parameters.
fn draw_classes(spec: &Spec, p: &Plot, variants: &[Variant]) -> Result<()> {
    use super::class::Class;
    let index = |name: &str| spec.parameters.iter().position(|(q, _)| q.name == name);
    let xi =
        index(&p.x).ok_or_else(|| Error::Invalid(format!("{}: no parameter {}", p.file, p.x)))?;
    let mut row_names: Vec<String> = Vec::new();
    let mut points = Vec::new();
    for v in variants {
        let Some(x) = v.values[xi].as_f64() else {
            continue;
        };
        let name = p
            .lines
            .iter()
            .filter_map(|n| index(n).map(|i| v.values[i].label()))
            .collect::<Vec<_>>()
            .join(", ");
        let row = match row_names.iter().position(|r| *r == name) {
            Some(r) => r,
            None => {
                row_names.push(name);
                row_names.len() - 1
            }
        };
        let (class, _) = super::metrics::variant_class(spec, v);
        points.push((if p.logx { x.log10() } else { x }, row, class));
    }
    if points.is_empty() {
        return Err(Error::Invalid(format!(
            "{}: no variant with a numeric {}",
            p.file, p.x
        )));
    }
    let (lo, hi) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
            (a.min(q.0), b.max(q.0))
        });
    let pad = if hi > lo { 0.06 * (hi - lo) } else { 0.5 };
    let path = spec.output.join(&p.file);
    let root =
        BitMapBackend::new(&path, (1000, 160 + 60 * row_names.len() as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(erase)?;
    let n = row_names.len();
    let mut chart = ChartBuilder::on(&root)
        .caption(
            p.title
                .clone()
                .unwrap_or_else(|| format!("ran / refused / failed against {}", p.x)),
            (FAMILY, 22),
        )
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(260)
        .build_cartesian_2d(lo - pad..hi + pad, -0.5..n as f64 - 0.5)
        .map_err(erase)?;
    let names = row_names.clone();
    chart
        .configure_mesh()
        .x_desc(if p.logx {
            format!("log10 {}", p.x)
        } else {
            p.x.clone()
        })
        .y_desc(p.lines.join(", "))
        .y_labels(n)
        .y_label_formatter(&|y| {
            let r = y.round();
            if (y - r).abs() < 1e-6 && r >= 0.0 {
                names.get(r as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .label_style((FAMILY, 15))
        .axis_desc_style((FAMILY, 17))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(erase)?;
    for (class, colour) in [
        (Class::Ran, RGBColor(44, 160, 44)),
        (Class::Refused, RGBColor(255, 127, 14)),
        (Class::Failed, RGBColor(214, 39, 40)),
        (Class::Pending, RGBColor(170, 170, 170)),
    ] {
        let pts: Vec<(f64, f64)> = points
            .iter()
            .filter(|q| q.2 == class)
            .map(|q| (q.0, q.1 as f64))
            .collect();
        if pts.is_empty() {
            continue;
        }
        chart
            .draw_series(
                pts.iter()
                    .map(|&(x, y)| Circle::new((x, y), 9, colour.filled())),
            )
            .map_err(erase)?
            .label(class.name())
            .legend(key(colour, 6));
    }
    legend_box(&mut chart, SeriesLabelPosition::UpperRight)?;
    root.present().map_err(|e| plot_err(&path, e))
}

/// Draws plot `p` into the study folder.
pub fn draw(spec: &Spec, p: &Plot, variants: &[Variant], rows: &[Row]) -> Result<()> {
    load_font(None)?;
    if p.y.len() == 1 && p.y[0] == "class" {
        return draw_classes(spec, p, variants);
    }
    let path = spec.output.join(&p.file);
    let tx = |x: f64| if p.logx { x.log10() } else { x };
    let ty = |y: f64| {
        if p.logy {
            y.abs().max(1e-300).log10()
        } else {
            y
        }
    };
    let data: Vec<(String, Vec<(f64, f64)>)> = lines(spec, p, variants, rows)
        .into_iter()
        .map(|(l, pts)| {
            (
                l,
                pts.into_iter()
                    .map(|(x, y)| (tx(x), ty(y)))
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                    .collect::<Vec<_>>(),
            )
        })
        .filter(|(_, pts)| !pts.is_empty())
        .collect();
    if data.is_empty() {
        return Err(Error::Invalid(format!(
            "{}: no data to plot (no finished variant has {})",
            p.file,
            p.y.join(", ")
        )));
    }
    let range = |f: fn(&(f64, f64)) -> f64| {
        let (lo, hi) = data
            .iter()
            .flat_map(|(_, pts)| pts.iter().map(f))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        let pad = if hi > lo {
            0.05 * (hi - lo)
        } else {
            lo.abs().max(1e-12) * 0.05
        };
        lo - pad..hi + pad
    };
    let (xr, mut yr) = (range(|p| p.0), range(|p| p.1));
    for &h in &p.hline {
        let h = ty(h);
        yr = yr.start.min(h)..yr.end.max(h);
    }
    let (xr_start, xr_end) = (xr.start, xr.end);
    let root = BitMapBackend::new(&path, (1000, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(erase)?;
    let axis = |name: &str, log: bool| {
        if log {
            format!("log10 {name}")
        } else {
            name.to_string()
        }
    };
    let mut chart = ChartBuilder::on(&root)
        .caption(
            p.title
                .clone()
                .unwrap_or_else(|| format!("{} against {}", p.y.join(", "), p.x)),
            (FAMILY, 22),
        )
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(85)
        .build_cartesian_2d(xr, yr)
        .map_err(erase)?;
    chart
        .configure_mesh()
        .x_desc(axis(&p.x, p.logx))
        .y_desc(axis(&p.y.join(", "), p.logy))
        .label_style((FAMILY, 15))
        .axis_desc_style((FAMILY, 17))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(erase)?;
    let profile = p.x == "x";
    for (k, (label, pts)) in data.iter().enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        let pen = if k < PALETTE.len() {
            Pen::solid(colour, 2)
        } else {
            Pen::dashed(colour, 2, 8, 5)
        };
        let anno = draw_line(&mut chart, pts.iter().copied(), pen)?;
        if !label.is_empty() {
            anno.label(label.clone()).legend(key(colour, 3));
        }
        if !profile || pts.len() <= 60 {
            chart
                .draw_series(
                    pts.iter()
                        .map(|&(x, y)| Circle::new((x, y), 3, colour.filled())),
                )
                .map_err(erase)?;
        }
    }
    for &h in &p.hline {
        let (x0, x1, y) = (xr_start, xr_end, ty(h));
        draw_line(&mut chart, [(x0, y), (x1, y)], Pen::dashed(BLACK, 1, 6, 4))?
            .label(format!("{h}"))
            .legend(key(BLACK, 1));
    }
    if data.iter().any(|(l, _)| !l.is_empty()) {
        legend_box(&mut chart, SeriesLabelPosition::UpperRight)?;
    }
    root.present().map_err(|e| plot_err(&path, e))
}
