//! Water-front position and residual column height of a dam break.
//!
//! From the cell centres only (no mesh topology):
//!
//! * a *row* is a horizontal line of cells: the cells with the same vertical coordinate
//!   (and, in 3D, the same third coordinate), sorted along the horizontal axis; every
//!   layer of the mesh is split into rows, not only the bottom one;
//! * the *wall layer* is the layer of cells with the smallest horizontal coordinate; it is
//!   split into *columns* along the vertical axis.
//!
//! Along a line of cells, liquid ends where the phase fraction drops from `>= 0.5` to
//! `< 0.5` between two neighbouring cells (position interpolated linearly between their
//! centres), or at a cell with `alpha >= 0.5` followed by a hole in the mesh (an obstacle)
//! or by the end of the line (position: that cell's centre plus half its width). A line
//! goes on past a hole: the cells beyond it are part of the same line.
//!
//! * **front** = the leading edge of the liquid: in every row the *last* place where
//!   liquid ends (the furthest 0.5-crossing from the wall, the row's end if its last cell
//!   is wet), measured from the wall at the smallest horizontal coordinate (half a cell
//!   before the first cell centre); the largest over all rows, i.e. over all vertical
//!   positions (and all transverse positions in 3D). Liquid that runs over an obstacle,
//!   a surge that climbs the far wall or a detached drop therefore all count;
//! * **height** = the first such position going up the wall columns, measured from the
//!   floor, 0 if the lowest cell is dry, the largest over the columns.

mod report;
pub use report::*;

use super::case::{Case, CellGeometry, TimeDir};
use super::error::{Error, Result};
use std::fmt::Write as _;
use std::path::Path;

/// A coordinate axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// x
    X,
    /// y
    Y,
    /// z
    Z,
}

impl Axis {
    /// Component index: 0, 1, 2.
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }

    /// The axis of component `i` (0, 1 or 2).
    pub fn from_index(i: usize) -> Axis {
        match i {
            0 => Axis::X,
            1 => Axis::Y,
            _ => Axis::Z,
        }
    }

    /// The axis along which `g` is largest in magnitude, `None` for a zero vector.
    pub fn of_gravity(g: [f64; 3]) -> Option<Axis> {
        let i = (0..3).max_by(|&a, &b| g[a].abs().total_cmp(&g[b].abs()))?;
        (g[i] != 0.0).then(|| Axis::from_index(i))
    }

    /// `"x"`, `"y"` or `"z"`.
    pub fn name(self) -> &'static str {
        ["x", "y", "z"][self.index()]
    }
}

impl std::str::FromStr for Axis {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "x" => Ok(Axis::X),
            "y" => Ok(Axis::Y),
            "z" => Ok(Axis::Z),
            _ => Err(Error::Invalid(format!("`{s}` is not an axis: x, y or z"))),
        }
    }
}

/// A straight line of cells, sorted by the coordinate along the line.
#[derive(Debug, Clone)]
struct Line {
    /// Cell indices.
    cells: Vec<usize>,
    /// Their coordinate along the line.
    pos: Vec<f64>,
}

impl Line {
    /// Whether there is a hole in the mesh between cells `i` and `i + 1`: their distance
    /// exceeds 1.25 times the sum of their half widths, estimated from the spacing to
    /// their other neighbours (so that a change of grading is not taken for a hole).
    fn gap_after(&self, i: usize) -> bool {
        let p = &self.pos;
        let d = p[i + 1] - p[i];
        let left = (i > 0).then(|| 0.5 * (p[i] - p[i - 1]));
        let right = (i + 2 < p.len()).then(|| 0.5 * (p[i + 2] - p[i + 1]));
        let expected = match (left, right) {
            (Some(l), Some(r)) => l + r,
            (Some(s), None) | (None, Some(s)) => 2.0 * s,
            (None, None) => return false,
        };
        d > 1.25 * expected
    }

    /// Half the width of cell `i`, from the distance to a neighbour without a hole between.
    fn half_width(&self, i: usize) -> f64 {
        let p = &self.pos;
        if i > 0 && !self.gap_after(i - 1) {
            0.5 * (p[i] - p[i - 1])
        } else if i + 1 < p.len() && !self.gap_after(i) {
            0.5 * (p[i + 1] - p[i])
        } else {
            0.0
        }
    }

    /// Positions where liquid (`alpha >= 0.5`) ends going along the line.
    fn liquid_ends(&self, alpha: &[f64]) -> Vec<f64> {
        let n = self.cells.len();
        let a = |i: usize| alpha[self.cells[i]];
        let mut ends = Vec::new();
        for i in 0..n {
            let ai = a(i);
            if ai.is_nan() || ai < 0.5 {
                continue;
            }
            if i + 1 < n && !self.gap_after(i) {
                let an = a(i + 1);
                if an < 0.5 {
                    let f = (ai - 0.5) / (ai - an);
                    ends.push(self.pos[i] + f * (self.pos[i + 1] - self.pos[i]));
                }
            } else {
                ends.push(self.pos[i] + self.half_width(i));
            }
        }
        ends
    }
}

/// Groups the items `(value, index)` into clusters of values whose consecutive gaps are at
/// most `tol`, in increasing order of value.
fn clusters(mut items: Vec<(f64, usize)>, tol: f64) -> Vec<Vec<(f64, usize)>> {
    items.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Vec<Vec<(f64, usize)>> = Vec::new();
    let mut last = f64::NEG_INFINITY;
    for it in items {
        if it.0 - last > tol || out.is_empty() {
            out.push(Vec::new());
        }
        last = it.0;
        if let Some(c) = out.last_mut() {
            c.push(it);
        }
    }
    out
}

fn mean(c: &[(f64, usize)]) -> f64 {
    c.iter().map(|x| x.0).sum::<f64>() / c.len() as f64
}

/// The horizontal rows and wall columns of a mesh, ready to measure front and height.
#[derive(Debug, Clone)]
pub struct DamBreakLines {
    /// Horizontal axis (the direction the front runs along).
    pub horizontal: Axis,
    /// Vertical axis (opposite to gravity).
    pub vertical: Axis,
    /// Horizontal coordinate of the wall behind the column.
    pub wall: f64,
    /// Vertical coordinate of the floor.
    pub floor: f64,
    rows: Vec<Line>,
    columns: Vec<Line>,
    /// Number of vertical layers of cells.
    layers: usize,
}

impl DamBreakLines {
    /// Finds the rows (every vertical layer, split by the third coordinate) and the wall
    /// columns from the cell centres.
    pub fn new(centres: &[[f64; 3]], horizontal: Axis, vertical: Axis) -> Result<DamBreakLines> {
        if horizontal == vertical {
            return Err(Error::Invalid(format!(
                "the horizontal and vertical axes are both {}",
                horizontal.name()
            )));
        }
        let (h, v) = (horizontal.index(), vertical.index());
        let t = 3 - h - v;
        let mut extent: f64 = 0.0;
        for k in 0..3 {
            let (lo, hi) = centres
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |m, c| {
                    (m.0.min(c[k]), m.1.max(c[k]))
                });
            if lo.is_finite() && hi.is_finite() {
                extent = extent.max(hi - lo);
            }
        }
        if extent.is_nan() || extent <= 0.0 {
            return Err(Error::Invalid(
                "the cell centres span no distance: cannot find floor and wall".into(),
            ));
        }
        // Coordinates are written with ~6 significant digits: same layer within 1e-4 extent.
        let tol = 1e-4 * extent;
        let layers = |axis: usize, cells: &mut dyn Iterator<Item = usize>| {
            clusters(cells.map(|i| (centres[i][axis], i)).collect(), tol)
        };
        let lines = |layer: &[(f64, usize)], along: usize| -> Vec<Line> {
            layers(t, &mut layer.iter().map(|x| x.1))
                .into_iter()
                .map(|row| {
                    let mut cells: Vec<usize> = row.into_iter().map(|x| x.1).collect();
                    cells.sort_by(|&a, &b| centres[a][along].total_cmp(&centres[b][along]));
                    let pos = cells.iter().map(|&i| centres[i][along]).collect();
                    Line { cells, pos }
                })
                .collect()
        };

        let vert = layers(v, &mut (0..centres.len()));
        let horiz = layers(h, &mut (0..centres.len()));
        if vert.len() < 2 || horiz.len() < 2 {
            return Err(Error::Invalid(format!(
                "the mesh needs at least two layers of cells along {} (vertical) and {} \
                 (horizontal); wrong --vertical/--horizontal?",
                vertical.name(),
                horizontal.name()
            )));
        }
        let floor = mean(&vert[0]) - 0.5 * (mean(&vert[1]) - mean(&vert[0]));
        let wall = mean(&horiz[0]) - 0.5 * (mean(&horiz[1]) - mean(&horiz[0]));
        Ok(DamBreakLines {
            horizontal,
            vertical,
            wall,
            floor,
            rows: vert.iter().flat_map(|layer| lines(layer, h)).collect(),
            columns: lines(&horiz[0], v),
            layers: vert.len(),
        })
    }

    /// The leading edge of the liquid: distance from the wall of the last place where
    /// liquid ends along a row, the largest over all rows; `None` if no cell is wet.
    pub fn front(&self, alpha: &[f64]) -> Option<f64> {
        self.rows
            .iter()
            .filter_map(|r| r.liquid_ends(alpha).into_iter().reduce(f64::max))
            .reduce(f64::max)
            .map(|x| x - self.wall)
    }

    /// Height above the floor of the liquid column at the wall (0 if the lowest wall cell
    /// is dry), the largest over the wall columns.
    pub fn height(&self, alpha: &[f64]) -> Option<f64> {
        self.columns
            .iter()
            .map(|c| match c.cells.first() {
                Some(&i0) if alpha[i0] >= 0.5 => c
                    .liquid_ends(alpha)
                    .first()
                    .map_or(0.0, |&y| y - self.floor),
                _ => 0.0,
            })
            .reduce(f64::max)
    }

    /// The third axis (neither horizontal nor vertical) when the mesh has more than one
    /// row per vertical layer (3D), `None` in 2D.
    pub fn transverse(&self) -> Option<Axis> {
        (self.rows.len() > self.layers)
            .then(|| Axis::from_index(3 - self.horizontal.index() - self.vertical.index()))
    }

    /// Number of horizontal rows and wall columns.
    pub fn counts(&self) -> (usize, usize) {
        (self.rows.len(), self.columns.len())
    }
}

/// Front and height at one write time.
#[derive(Debug, Clone, PartialEq)]
pub struct FrontSample {
    /// The write time.
    pub time: TimeDir,
    /// Front distance from the wall [m].
    pub front: Option<f64>,
    /// Column height at the wall [m].
    pub height: Option<f64>,
}

/// Front and height of `field` at every write time of `case`, on the mesh of `geometry`.
pub fn front_series(
    case: &Case,
    field: &str,
    geometry: &CellGeometry,
    lines: &DamBreakLines,
) -> Result<Vec<FrontSample>> {
    let mut out = Vec::new();
    for t in case.times()? {
        let alpha = case.scalar_field(&t, field, geometry.len())?;
        out.push(FrontSample {
            front: lines.front(&alpha),
            height: lines.height(&alpha),
            time: t,
        });
    }
    Ok(out)
}

/// Length and time scales of a dam break with a column of width `a` and height `h0`, as
/// in Martin & Moyce (1952), where the column height is `n^2 a`:
/// `Z = x/a`, `T = n t sqrt(g/a)`, `H = eta/h0`, `tau = t sqrt(g/a)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scaling {
    /// Column width [m].
    pub a: f64,
    /// Column height [m].
    pub h0: f64,
    /// Gravity [m/s^2].
    pub g: f64,
}

impl Scaling {
    /// `n^2 = h0 / a`.
    pub fn n2(&self) -> f64 {
        self.h0 / self.a
    }
    /// `T = n t sqrt(g/a)`.
    pub fn big_t(&self, t: f64) -> f64 {
        t * (self.n2() * self.g / self.a).sqrt()
    }
    /// `Z = x / a`.
    pub fn z(&self, x: f64) -> f64 {
        x / self.a
    }
    /// `tau = t sqrt(g/a)`.
    pub fn tau(&self, t: f64) -> f64 {
        t * (self.g / self.a).sqrt()
    }
    /// `H = eta / h0`.
    pub fn big_h(&self, eta: f64) -> f64 {
        eta / self.h0
    }
}

/// Two-column data read from a CSV file with `#` comment lines and a header line.
#[derive(Debug, Clone, PartialEq)]
pub struct XyData {
    /// Header of the first column.
    pub x_name: String,
    /// Header of the second column.
    pub y_name: String,
    /// The `#` comment lines, without `#`.
    pub comments: Vec<String>,
    /// The points.
    pub points: Vec<(f64, f64)>,
}

/// Reads a CSV of two numeric columns, like the Martin & Moyce tables
/// (`# comments`, then `T,Z`, then rows).
pub fn read_xy_csv(path: &Path) -> Result<XyData> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let parse_err = |line: usize, msg: String| Error::Parse {
        path: path.to_path_buf(),
        line,
        msg,
    };
    let mut comments = Vec::new();
    let mut header: Option<(String, String)> = None;
    let mut points = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        if let Some(c) = line.strip_prefix('#') {
            comments.push(c.trim().to_string());
            continue;
        }
        let cols: Vec<&str> = line.split(',').map(str::trim).collect();
        if cols.len() < 2 {
            return Err(parse_err(
                k + 1,
                format!("expected 2 columns, found `{line}`"),
            ));
        }
        match (cols[0].parse::<f64>(), cols[1].parse::<f64>(), &header) {
            (Ok(x), Ok(y), Some(_)) => points.push((x, y)),
            (_, _, None) => header = Some((cols[0].to_string(), cols[1].to_string())),
            _ => {
                return Err(parse_err(
                    k + 1,
                    format!("expected two numbers, found `{line}`"),
                ))
            }
        }
    }
    let Some((x_name, y_name)) = header else {
        return Err(parse_err(1, "no header line (e.g. `T,Z`)".into()));
    };
    if points.is_empty() {
        return Err(parse_err(1, "no data rows".into()));
    }
    Ok(XyData {
        x_name,
        y_name,
        comments,
        points,
    })
}

/// Writes the front and height series as CSV, long format: one row per solver and time.
pub fn write_front_csv(
    path: &Path,
    series: &[(&str, &[FrontSample])],
    scaling: &Scaling,
) -> Result<()> {
    let mut s = format!(
        "# a={} m h0={} m g={} m/s^2; T = n t sqrt(g/a), n^2 = h0/a; Z = front/a; \
         tau = t sqrt(g/a); H = height/h0\nsolver,time,front,height,T,Z,tau,H\n",
        scaling.a, scaling.h0, scaling.g
    );
    let opt = |v: Option<f64>| v.map_or(String::new(), |x| x.to_string());
    for (label, samples) in series {
        for p in *samples {
            let t = p.time.value;
            let _ = writeln!(
                s,
                "{label},{},{},{},{},{},{},{}",
                p.time.name,
                opt(p.front),
                opt(p.height),
                scaling.big_t(t),
                opt(p.front.map(|x| scaling.z(x))),
                scaling.tau(t),
                opt(p.height.map(|x| scaling.big_h(x))),
            );
        }
    }
    std::fs::write(path, s).map_err(|e| Error::io(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2D mesh of `nx` x `ny` unit cells, with cells `hole` left out (an obstacle).
    fn mesh(nx: usize, ny: usize, hole: &[(usize, usize)]) -> (Vec<[f64; 3]>, Vec<(usize, usize)>) {
        let mut c = Vec::new();
        let mut ij = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                if !hole.contains(&(i, j)) {
                    // Rounding noise as in written files.
                    let noise = if (i + j) % 2 == 0 { 1e-8 } else { -1e-8 };
                    c.push([i as f64 + 0.5 + noise, j as f64 + 0.5, 0.05]);
                    ij.push((i, j));
                }
            }
        }
        (c, ij)
    }

    #[test]
    fn sharp_column_front_and_height() {
        let (c, ij) = mesh(10, 8, &[]);
        let lines = DamBreakLines::new(&c, Axis::X, Axis::Y).unwrap();
        // One row per layer in 2D.
        assert_eq!(lines.counts(), (8, 1));
        assert_eq!(lines.transverse(), None);
        assert!(lines.wall.abs() < 1e-6 && lines.floor.abs() < 1e-6);
        let alpha: Vec<f64> = ij
            .iter()
            .map(|&(i, j)| if i < 3 && j < 5 { 1.0 } else { 0.0 })
            .collect();
        assert!((lines.front(&alpha).unwrap() - 3.0).abs() < 1e-6);
        assert!((lines.height(&alpha).unwrap() - 5.0).abs() < 1e-6);
        // Interpolated: 0.75 in cell 3 puts the crossing at 3.5 + 0.5 * 0.25 / 0.75.
        let alpha2: Vec<f64> = ij
            .iter()
            .map(|&(i, j)| match (i, j) {
                (i, _) if i < 3 => 1.0,
                (3, 0) => 0.75,
                _ => 0.0,
            })
            .collect();
        let f = lines.front(&alpha2).unwrap();
        assert!((f - (3.5 + 0.25 / 0.75)).abs() < 1e-6, "{f}");
        // Whole domain full: front and height at the far walls.
        let full = vec![1.0; c.len()];
        assert!((lines.front(&full).unwrap() - 10.0).abs() < 1e-6);
        assert!((lines.height(&full).unwrap() - 8.0).abs() < 1e-6);
        // Empty: no front, zero height.
        let empty = vec![0.0; c.len()];
        assert_eq!(lines.front(&empty), None);
        assert_eq!(lines.height(&empty), Some(0.0));
    }

    #[test]
    fn front_is_the_leading_edge_over_all_rows() {
        let (c, ij) = mesh(10, 8, &[]);
        let lines = DamBreakLines::new(&c, Axis::X, Axis::Y).unwrap();
        // A surge whose nose is above the floor (the bottom row lags behind, as in a
        // plunging front): the front is the furthest row, row 2 here.
        let alpha: Vec<f64> = ij
            .iter()
            .map(|&(i, j)| match j {
                0 => (i < 4) as u8 as f64,
                1 => (i < 5) as u8 as f64,
                2 => (i < 6) as u8 as f64,
                _ => (i < 2) as u8 as f64,
            })
            .collect();
        assert!((lines.front(&alpha).unwrap() - 6.0).abs() < 1e-6);
        // In a row the last crossing counts, not the first: dry cells 2..4 then wet 5..6.
        let alpha: Vec<f64> = ij
            .iter()
            .map(|&(i, j)| {
                if j == 3 && (i < 2 || (5..7).contains(&i)) {
                    1.0
                } else {
                    0.0
                }
            })
            .collect();
        assert!((lines.front(&alpha).unwrap() - 7.0).abs() < 1e-6);
        // A wet last cell (a surge climbing the far wall, high up) ends at the row's end.
        let alpha: Vec<f64> = ij
            .iter()
            .map(|&(i, j)| {
                if i < 2 || (j == 6 && i == 9) {
                    1.0
                } else {
                    0.0
                }
            })
            .collect();
        assert!((lines.front(&alpha).unwrap() - 10.0).abs() < 1e-6);
    }

    #[test]
    fn front_runs_over_and_past_an_obstacle() {
        // Obstacle: cells 5 and 6 of the two bottom layers are missing.
        let (c, ij) = mesh(10, 4, &[(5, 0), (6, 0), (5, 1), (6, 1)]);
        let lines = DamBreakLines::new(&c, Axis::X, Axis::Y).unwrap();
        assert_eq!(lines.counts(), (4, 1));
        // Water held up by the obstacle: it ends at the obstacle's face in the bottom rows,
        // at the same place (interpolated) in the rows above.
        let alpha: Vec<f64> = ij
            .iter()
            .map(|&(i, _)| if i < 5 { 1.0 } else { 0.0 })
            .collect();
        assert!((lines.front(&alpha).unwrap() - 5.0).abs() < 1e-6);
        // Liquid beyond the obstacle on the floor: the row goes on past the hole.
        let alpha: Vec<f64> = ij
            .iter()
            .map(|&(i, j)| {
                if j == 0 && (i < 5 || i == 7) {
                    1.0
                } else {
                    0.0
                }
            })
            .collect();
        assert!((lines.front(&alpha).unwrap() - 8.0).abs() < 1e-6);
        // Liquid running over the top of the obstacle (row 2) ahead of the floor rows.
        let alpha: Vec<f64> = ij
            .iter()
            .map(|&(i, j)| match j {
                0 | 1 => (i < 5) as u8 as f64,
                2 => (i < 8) as u8 as f64,
                _ => 0.0,
            })
            .collect();
        assert!((lines.front(&alpha).unwrap() - 8.0).abs() < 1e-6);
        // Wet up to a hole, dry after it: ends at the face of the last wet cell.
        let alpha: Vec<f64> = ij
            .iter()
            .map(|&(i, j)| if j == 1 && i < 5 { 1.0 } else { 0.0 })
            .collect();
        assert!((lines.front(&alpha).unwrap() - 5.0).abs() < 1e-6);
    }

    #[test]
    fn grading_change_is_not_a_hole() {
        // Column of 4 cells 1 high, then 3 cells 2 high (as damBreak's two blocks).
        let ys = [0.5, 1.5, 2.5, 3.5, 5.0, 7.0, 9.0];
        let mut c = Vec::new();
        for &y in &ys {
            for i in 0..3 {
                c.push([i as f64 + 0.5, y, 0.0]);
            }
        }
        let lines = DamBreakLines::new(&c, Axis::X, Axis::Y).unwrap();
        let alpha: Vec<f64> = c
            .iter()
            .map(|p| if p[1] < 6.0 { 1.0 } else { 0.0 })
            .collect();
        assert!((lines.height(&alpha).unwrap() - 6.0).abs() < 1e-9);
    }

    #[test]
    fn three_d_rows_and_gravity_axis() {
        // 2 x 4 x 3 cells; front along y, vertical z, transverse x.
        let mut c = Vec::new();
        for k in 0..3 {
            for j in 0..4 {
                for i in 0..2 {
                    c.push([i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5]);
                }
            }
        }
        let lines = DamBreakLines::new(&c, Axis::Y, Axis::Z).unwrap();
        // Rows: 3 layers x 2 transverse positions; columns: 2 transverse positions.
        assert_eq!(lines.counts(), (6, 2));
        assert_eq!(lines.transverse(), Some(Axis::X));
        let alpha: Vec<f64> = c
            .iter()
            .map(|p| if p[1] < 1.0 && p[0] < 1.0 { 1.0 } else { 0.0 })
            .collect();
        assert!((lines.front(&alpha).unwrap() - 1.0).abs() < 1e-9);
        assert!((lines.height(&alpha).unwrap() - 3.0).abs() < 1e-9);
        // The furthest line is in the top layer at the other transverse position.
        let alpha: Vec<f64> = c
            .iter()
            .map(|p| {
                let far = p[2] > 2.0 && p[0] > 1.0 && p[1] < 3.0;
                if p[1] < 1.0 || far {
                    1.0
                } else {
                    0.0
                }
            })
            .collect();
        assert!((lines.front(&alpha).unwrap() - 3.0).abs() < 1e-9);
        assert_eq!(Axis::of_gravity([0.0, 0.0, -9.81]), Some(Axis::Z));
        assert_eq!(Axis::of_gravity([0.0; 3]), None);
        assert!(DamBreakLines::new(&c, Axis::Z, Axis::Z).is_err());
    }

    #[test]
    fn scaling_matches_martin_moyce() {
        let s = Scaling {
            a: 0.05715,
            h0: 2.0 * 0.05715,
            g: 9.81,
        };
        assert!((s.n2() - 2.0).abs() < 1e-12);
        let t = 0.1;
        assert!((s.big_t(t) - t * (2.0 * 9.81 / 0.05715f64).sqrt()).abs() < 1e-12);
        assert!((s.tau(t) - t * (9.81 / 0.05715f64).sqrt()).abs() < 1e-12);
        assert!((s.big_h(0.05715) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn xy_csv() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("mm.csv");
        std::fs::write(&p, "# a comment\n# another\nT,Z\n0.00,1.00\n0.41,1.11\n").unwrap();
        let d = read_xy_csv(&p).unwrap();
        assert_eq!((d.x_name.as_str(), d.y_name.as_str()), ("T", "Z"));
        assert_eq!(d.points, vec![(0.0, 1.0), (0.41, 1.11)]);
        assert_eq!(d.comments.len(), 2);
        std::fs::write(&p, "T,Z\n0.0,x\n").unwrap();
        assert!(read_xy_csv(&p).is_err());
        std::fs::write(&p, "T,Z\n").unwrap();
        assert!(read_xy_csv(&p).is_err());
        assert!(read_xy_csv(&dir.path().join("none.csv")).is_err());
    }
}
