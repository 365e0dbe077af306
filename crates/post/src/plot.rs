//! PNG plot of front position and column height against time.
//!
//! Text is drawn with plotters' pure-Rust `ab_glyph` backend from a TrueType font file read
//! at run time (Debian package `fonts-dejavu-core`, or `--font`).

use super::error::{Error, Result};
use super::front::{Axis, FrontSample, Scaling, XyData};
use plotters::chart::SeriesAnno;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Font files tried in turn when none is given.
pub const FONT_CANDIDATES: &[&str] = &[
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/usr/share/fonts/truetype/freefont/FreeSans.ttf",
];

/// Name the font is registered under.
pub const FAMILY: &str = "sans-serif";

/// Loads a TrueType font for the plot text: `path`, else the environment variable
/// `FOAMCOMPARE_FONT`, else the first of [`FONT_CANDIDATES`] that exists.
pub fn load_font(path: Option<&Path>) -> Result<PathBuf> {
    let chosen = match path {
        Some(p) => p.to_path_buf(),
        None => match std::env::var_os("FOAMCOMPARE_FONT") {
            Some(p) => PathBuf::from(p),
            None => FONT_CANDIDATES
                .iter()
                .map(PathBuf::from)
                .find(|p| p.is_file())
                .ok_or_else(|| Error::Missing {
                    path: PathBuf::from(FONT_CANDIDATES[0]),
                    msg: "no TrueType font found for the plot text: install the Debian \
                          package fonts-dejavu-core, or pass --font FILE.ttf"
                        .into(),
                })?,
        },
    };
    let bytes = std::fs::read(&chosen).map_err(|e| Error::io(&chosen, e))?;
    // plotters keeps fonts for the life of the program.
    let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
    plotters::style::register_font(FAMILY, FontStyle::Normal, bytes)
        .map_err(|_| Error::Invalid(format!("{}: not a usable TrueType font", chosen.display())))?;
    Ok(chosen)
}

/// Captions of the front and height panels stating how they are measured (see
/// [`super::front`]): rows are lines of cells along `horizontal` at a fixed `vertical`
/// coordinate, and at a fixed `transverse` coordinate too in 3D.
pub fn front_captions(
    horizontal: Axis,
    vertical: Axis,
    transverse: Option<Axis>,
) -> (String, String) {
    let (h, v) = (horizontal.name(), vertical.name());
    let fixed = match transverse {
        Some(t) => format!("{v}, {}", t.name()),
        None => v.to_string(),
    };
    (
        format!(
            "Front x_f: last α = 0.5 crossing from the wall along a row of cells \
             (along {h}, fixed {fixed}), max over all rows"
        ),
        match transverse {
            Some(_) => format!(
                "Column height η: first α = 0.5 crossing going up a wall column (along {v}), \
                 max over the columns"
            ),
            None => {
                format!("Column height η: first α = 0.5 crossing going up the wall (along {v})")
            }
        },
    )
}

/// One solver's results.
#[derive(Debug, Clone, Copy)]
pub struct PlotSeries<'a> {
    /// Legend label.
    pub label: &'a str,
    /// The samples.
    pub samples: &'a [FrontSample],
}

/// What to draw.
#[derive(Debug, Clone)]
pub struct FrontPlot<'a> {
    /// Title above the plots.
    pub title: String,
    /// Caption of the front panel: the definition of the front (see [`front_captions`]).
    pub front_caption: String,
    /// Caption of the height panel: the definition of the height.
    pub height_caption: String,
    /// Solvers, drawn in this order.
    pub series: Vec<PlotSeries<'a>>,
    /// Scales of the column; plots are dimensionless when `dimensionless` is set.
    pub scaling: Scaling,
    /// Dimensionless axes (`Z` vs `T`, `H` vs `tau`) instead of metres and seconds.
    pub dimensionless: bool,
    /// Experimental front `Z(T)`, drawn as points when dimensionless.
    pub mm_front: Option<&'a XyData>,
    /// Experimental height `H(tau)`, drawn as points when dimensionless.
    pub mm_height: Option<&'a XyData>,
}

pub(crate) const COLOURS: [RGBColor; 4] = [
    RGBColor(0, 90, 200),
    RGBColor(220, 50, 30),
    RGBColor(0, 150, 60),
    RGBColor(150, 0, 150),
];

struct Panel<'a> {
    caption: String,
    legend: SeriesLabelPosition,
    x_label: String,
    y_label: String,
    lines: Vec<(&'a str, Vec<(f64, f64)>)>,
    points: Option<(String, Vec<(f64, f64)>)>,
}

pub fn plot_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Plot {
        path: path.to_path_buf(),
        msg: e.to_string(),
    }
}

/// Draws front (top) and height (bottom) against time into the PNG `path`.
///
/// Call [`load_font`] first.
pub fn plot_front(path: &Path, plot: &FrontPlot) -> Result<()> {
    let s = plot.scaling;
    let nd = plot.dimensionless;
    // "Martin & Moyce (1952) Phil. Trans. ..." -> "Martin & Moyce (1952)"
    let mm_label = |d: &XyData| {
        d.comments
            .first()
            .map(|c| match c.find(')') {
                Some(k) => c[..=k].to_string(),
                None => c.split(',').next().unwrap_or(c).trim().to_string(),
            })
            .filter(|c| !c.is_empty())
            .unwrap_or_else(|| "experiment".to_string())
    };
    // The axes label of the dimensionless plot or of the plot in metres and seconds.
    let desc = |dimensionless: String, dimensional: &str| {
        if nd {
            dimensionless
        } else {
            dimensional.to_string()
        }
    };
    // One line per solver: `value` of each sample against time, scaled by `scale` when
    // dimensionless.
    let lines = |value: fn(&FrontSample) -> Option<f64>,
                 scale: fn(&Scaling, f64, f64) -> (f64, f64)| {
        plot.series
            .iter()
            .map(|ser| {
                let pts = ser
                    .samples
                    .iter()
                    .filter_map(|p| {
                        let t = p.time.value;
                        value(p).map(|x| if nd { scale(&s, t, x) } else { (t, x) })
                    })
                    .collect();
                (ser.label, pts)
            })
            .collect()
    };
    // The experiment's points, drawn when dimensionless.
    let points = |d: Option<&XyData>| d.filter(|_| nd).map(|d| (mm_label(d), d.points.clone()));
    let front_panel = Panel {
        caption: plot.front_caption.clone(),
        legend: SeriesLabelPosition::LowerRight,
        x_label: desc(
            format!("T = n t √(g/a),  n² = h₀/a = {:.3}", s.n2()),
            "t [s]",
        ),
        y_label: desc(
            format!("Z = x_f/a (x_f: max over rows),  a = {:.4} m", s.a),
            "front x_f (max over rows) from the wall [m]",
        ),
        lines: lines(|p| p.front, |s, t, x| (s.big_t(t), s.z(x))),
        points: points(plot.mm_front),
    };
    let height_panel = Panel {
        caption: plot.height_caption.clone(),
        legend: SeriesLabelPosition::UpperRight,
        x_label: desc("τ = t √(g/a)".into(), "t [s]"),
        y_label: desc(format!("H = η/h₀,  h₀ = {:.4} m", s.h0), "height η [m]"),
        lines: lines(|p| p.height, |s, t, h| (s.tau(t), s.big_h(h))),
        points: points(plot.mm_height),
    };

    let root = BitMapBackend::new(path, (1000, 1200)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_err(path, e))?;
    let root = root
        .titled(&plot.title, (FAMILY, 26))
        .map_err(|e| plot_err(path, e))?;
    let areas = root.split_evenly((2, 1));
    for (area, panel) in areas.iter().zip([front_panel, height_panel]) {
        draw_panel(area, &panel).map_err(|e| plot_err(path, e))?;
    }
    root.present().map_err(|e| plot_err(path, e))?;
    Ok(())
}

/// Draws one panel; errors as text.
fn draw_panel(
    area: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    p: &Panel,
) -> Result<()> {
    let all = p
        .lines
        .iter()
        .flat_map(|l| l.1.iter())
        .chain(p.points.iter().flat_map(|d| d.1.iter()));
    let (mut x_max, mut y_max) = (0.0f64, 0.0f64);
    for &(x, y) in all {
        if x.is_finite() && y.is_finite() {
            x_max = x_max.max(x);
            y_max = y_max.max(y);
        }
    }
    let x_max = if x_max > 0.0 { x_max * 1.05 } else { 1.0 };
    let y_max = if y_max > 0.0 { y_max * 1.1 } else { 1.0 };
    let mut chart = ChartBuilder::on(area)
        .caption(&p.caption, (FAMILY, 19))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..x_max, 0.0..y_max)
        .map_err(erase)?;
    chart
        .configure_mesh()
        .x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .label_style((FAMILY, 16))
        .axis_desc_style((FAMILY, 18))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(erase)?;
    // The first series wide and hollow-marked underneath, the next ones narrower on top,
    // so that identical results of two solvers both stay visible.
    for (k, (label, pts)) in p.lines.iter().enumerate() {
        let c = COLOURS[k % COLOURS.len()];
        let width = if k == 0 { 6 } else { 2 };
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(width)))
            .map_err(erase)?
            .label(*label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(width))
            });
        if k % 2 == 0 {
            chart
                .draw_series(pts.iter().map(|&q| Circle::new(q, 7, c.stroke_width(2))))
                .map_err(erase)?;
        } else {
            chart
                .draw_series(pts.iter().map(|&q| Cross::new(q, 5, c.stroke_width(2))))
                .map_err(erase)?;
        }
    }
    if let Some((label, pts)) = &p.points {
        chart
            .draw_series(
                pts.iter()
                    .map(|&q| TriangleMarker::new(q, 6, BLACK.filled())),
            )
            .map_err(erase)?
            .label(label.as_str())
            .legend(|(x, y)| TriangleMarker::new((x + 10, y), 6, BLACK.filled()));
    }
    chart
        .configure_series_labels()
        .position(p.legend.clone())
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FAMILY, 16))
        .draw()
        .map_err(erase)?;
    Ok(())
}

/// A drawing error as text.
pub fn erase(e: impl std::fmt::Display) -> Error {
    Error::Draw(e.to_string())
}

// ---------------------------------------------------------------------------------------
// Time-series panels (settling, pouring)
// ---------------------------------------------------------------------------------------

/// At most `n` evenly picked points of `v` (plots of long series).
pub fn thin(v: &[(f64, f64)], n: usize) -> Vec<(f64, f64)> {
    if v.len() <= n || n < 2 {
        return v.to_vec();
    }
    let step = (v.len() - 1) as f64 / (n - 1) as f64;
    (0..n)
        .map(|k| v[((k as f64 * step).round() as usize).min(v.len() - 1)])
        .collect()
}

/// A drawing area of a PNG plot.
pub type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

/// A chart of f64 against f64 on a PNG plot.
pub type Chart<'a, 'b> = ChartContext<
    'a,
    BitMapBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// A panel: `caption` above, the time `t` along x and `y_desc` along y, with its grid.
pub fn panel<'a, 'b>(
    area: &'a Area<'b>,
    caption: &str,
    t: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    y_desc: &str,
) -> Result<Chart<'a, 'b>> {
    panel_xy(area, caption, t, "t [s]", y, y_desc)
}

/// A panel: `caption` above, `x` (described by `x_desc`) along x and `y_desc` along y.
pub fn panel_xy<'a, 'b>(
    area: &'a Area<'b>,
    caption: &str,
    x: std::ops::Range<f64>,
    x_desc: &str,
    y: std::ops::Range<f64>,
    y_desc: &str,
) -> Result<Chart<'a, 'b>> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FAMILY, 19))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(75)
        .build_cartesian_2d(x, y)
        .map_err(erase)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style((FAMILY, 15))
        .axis_desc_style((FAMILY, 17))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(erase)?;
    Ok(chart)
}

/// How a line is drawn: colour, width and, for a dashed line, (dash, gap) lengths in pixels.
#[derive(Debug, Clone, Copy)]
pub struct Pen {
    /// Line colour.
    pub colour: RGBColor,
    /// Line width, pixels.
    pub width: u32,
    /// (dash, gap) lengths in pixels of a dashed line.
    pub dash: Option<(i32, i32)>,
}

impl Pen {
    /// A solid line.
    pub fn solid(colour: RGBColor, width: u32) -> Pen {
        Pen {
            colour,
            width,
            dash: None,
        }
    }

    /// A dashed line.
    pub fn dashed(colour: RGBColor, width: u32, dash: i32, gap: i32) -> Pen {
        Pen {
            colour,
            width,
            dash: Some((dash, gap)),
        }
    }
}

/// A legend key: a short line of `colour`, `width` pixels wide.
pub fn key(colour: RGBColor, width: u32) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(width))
}

/// Draws the line through `pts` with `pen`; label it and give it a [`key`] with the result.
pub fn draw_line<'c, 'a, 'b, I>(
    chart: &'c mut Chart<'a, 'b>,
    pts: I,
    pen: Pen,
) -> Result<&'c mut SeriesAnno<'a, BitMapBackend<'b>>>
where
    I: IntoIterator<Item = (f64, f64)>,
    I::IntoIter: Clone,
{
    let style = pen.colour.stroke_width(pen.width);
    match pen.dash {
        None => chart.draw_series(LineSeries::new(pts, style)),
        Some((dash, gap)) => chart.draw_series(DashedLineSeries::new(pts, dash, gap, style)),
    }
    .map_err(erase)
}

/// Draws the legend of the labelled series at `pos`.
pub fn legend_box<'a, 'b: 'a>(chart: &mut Chart<'a, 'b>, pos: SeriesLabelPosition) -> Result<()> {
    chart
        .configure_series_labels()
        .position(pos)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FAMILY, 15))
        .draw()
        .map_err(erase)
}
