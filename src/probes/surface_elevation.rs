//! The free-surface elevation probe (system/surfaceElevation): the height where the liquid
//! fraction crosses 0.5 along vertical lines, and the liquid volume sum(eps_f*alpha1*V), the
//! solid volume sum((1 - eps_f)*V) and the number of particles, every CFD step, in
//! `postProcessing/surfaceElevation/<startTime>/surfaceElevation.dat`.
//!
//! ```text
//! probes
//! {
//!     centre { point (0.05 0.05 0); }
//!     corner { point (0.01 0.01 0); }
//! }
//! field alpha.water;      // optional: the liquid's phase fraction (default: phase 1)
//! ```
//!
//! The file needs OpenFOAM's `FoamFile` header (without it OpenFOAM does not read it, and
//! the run stops with an error rather than running without the probes).
//!
//! Method. "Vertical" is -g (constant/g); heights are coordinates along -g (y for
//! g = (0 -9.81 0)). The line through each point is sampled once, at start-up (the mesh is
//! static), with OpenFOAM's findCell at points spaced by 1/8 of the local cell height (the
//! cell's extent along -g, from its face centres), from the bottom to the top of the mesh;
//! the cells met, ordered by the height of their centres, are the probe's column. On a 2D
//! mesh (one cell layer) the point's coordinate across the layer is replaced by the layer's
//! centre, so `z = 0` on an x-y mesh is fine. Each step the liquid fraction of the column is
//! read bottom-up and the elevation is the first crossing from liquid (>= 0.5) to gas
//! (< 0.5) above the bottom cell, interpolated linearly between the two cell centres: the
//! top of the connected liquid column standing on the bottom, so drops and splashes above
//! it are ignored. Limits: an air bubble on the line cuts the column (the elevation is then
//! the bubble's lower edge); if the bottom cell is gas the elevation is `nan`; if the whole
//! column is liquid it is the top of the top cell. A line through an obstacle skips the
//! cells outside the mesh (the column continues above the obstacle). A cell that the line
//! only clips over less than 1/8 of its height can be missed.
//!
//! In a parallel run (`-parallel`) each rank samples the line in its own subdomain (the
//! sample points spaced from the bottom to the top of the whole mesh, as in a serial run),
//! and the columns of the ranks are merged once, at start-up, by the heights of their cells;
//! a line along a processor face meets the cells on both sides at the same heights, and the
//! lower rank's are kept (the serial search keeps the cell of lower index, the lower rank's
//! for simple or hierarchical decompositions of blockMesh meshes). Each step every rank
//! sends the liquid fractions of its cells of the columns, the volumes and the extrema are
//! reduced over the ranks, and the master writes the file, in the undecomposed case's
//! `postProcessing/` as OpenFOAM's function objects do.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;

use crate::dict::fmt_g;
use crate::error::{Error, Result};
use crate::foam::parallel::{allgather, n_ranks, par_run, rank, Op};
use crate::foam::{Case, Mesh};

/// The file, relative to the case.
pub const FILE: &str = "system/surfaceElevation";

/// Samples per cell height along the line.
const SAMPLES_PER_CELL: f64 = 8.0;

/// One vertical line.
struct Probe {
    name: String,
    /// The point as given.
    point: [f64; 3],
    /// This rank's cells of the line, ordered by the height of their centres: the order of
    /// their values in what this rank sends each step.
    cells: Vec<usize>,
    /// The column (the cells of all ranks, ordered by height): where each cell's value is
    /// in the values gathered from all ranks each step.
    order: Vec<usize>,
    /// Heights of the cell centres of the column.
    heights: Vec<f64>,
    /// Height of the top of the top cell.
    top: f64,
}

/// The surface elevation probes of a case and their output file.
pub struct SurfaceElevation {
    probes: Vec<Probe>,
    /// The liquid is phase 1 (else phase 2: liquid fraction 1 - alpha1).
    liquid_is_alpha1: bool,
    file: PathBuf,
    out: Option<BufWriter<File>>,
    liquid: Vec<f64>,
    /// This rank's values of the columns, sent each step.
    local: Vec<f64>,
}

/// Limits of "full" and "empty" cells of the interface band.
const BAND: f64 = 1e-3;

/// Height of the free surface on a column of cells (centres `heights`, ascending, with
/// liquid fractions `alpha`; `top` = top of the column).
///
/// Going up from the bottom cell, the first pair where alpha drops from >= 0.5 to < 0.5
/// marks the surface. Its height is then found from the liquid in the interface band
/// around that crossing (the cells between the last full cell below, alpha >= 1 - 1e-3,
/// and the first empty cell above, alpha <= 1e-3): the face below the band plus the sum of
/// alpha times the cell heights of the band, i.e. the level of a horizontal surface holding
/// the same liquid. On a sharp surface on a cell face this is the face; in a partly filled
/// cell it is the filled height, exact for the VOF's cell-average alpha (a linear
/// interpolation between cell centres is off by up to 0.09 cell heights there). Cell faces
/// are taken half-way between the centres. Liquid above the first empty cell (drops,
/// splashes) is not counted. NaN if the bottom cell is gas; `top` if the column is full.
pub fn surface_height(heights: &[f64], alpha: &[f64], top: f64) -> f64 {
    let n = alpha.len().min(heights.len());
    if n == 0 || alpha[0] < 0.5 {
        return f64::NAN;
    }
    let Some(i) = (1..n).find(|&i| alpha[i] < 0.5) else {
        return top;
    };
    // faces of cell m: half-way to the neighbouring centres (the end cells mirror theirs)
    let face_below = |m: usize| {
        if m == 0 {
            let h = if n > 1 { heights[1] - heights[0] } else { 0.0 };
            heights[0] - 0.5 * h
        } else {
            0.5 * (heights[m - 1] + heights[m])
        }
    };
    let face_above = |m: usize| {
        if m + 1 < n {
            0.5 * (heights[m] + heights[m + 1])
        } else {
            top
        }
    };
    let mut lo = i;
    while lo > 0 && alpha[lo - 1] < 1.0 - BAND {
        lo -= 1;
    }
    let mut hi = i;
    while hi < n && alpha[hi] > BAND {
        hi += 1;
    }
    let mut level = face_below(lo);
    for (m, a) in alpha.iter().enumerate().take(hi).skip(lo) {
        level += a.clamp(0.0, 1.0) * (face_above(m) - face_below(m));
    }
    level
}

/// Parse an OpenFOAM vector `(x y z)` (tokens as the shim prints them), with the reader
/// of OpenFOAM text ([`crate::foam_text::number_or_vector`]).
pub fn parse_vector(text: &str) -> Option<[f64; 3]> {
    match crate::foam_text::number_or_vector(text)? {
        crate::foam_text::NumberOrVector::Vector(v) => Some(v),
        crate::foam_text::NumberOrVector::Number(_) => None,
    }
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn at_line(file: &str, line: i32) -> String {
    if line >= 0 {
        format!("{file} (line {line})")
    } else {
        file.to_string()
    }
}

/// The gravity vector of constant/g ([`crate::foam_text::gravity`]).
pub fn gravity(case: &Case) -> Result<[f64; 3]> {
    // the undecomposed case's file in a parallel run (Case::file)
    crate::foam_text::gravity(&case.file(crate::foam_text::G_FILE))
}

/// The upward unit vector -g/|g| from constant/g.
fn up_direction(case: &Case) -> Result<[f64; 3]> {
    let g = gravity(case)?;
    let mag = dot(g, g).sqrt();
    if mag == 0.0 {
        return Err(Error::input(
            crate::foam_text::G_FILE,
            "value",
            "zero gravity: the surface elevation probes of system/surfaceElevation measure along -g",
            "set a non-zero gravity, or remove system/surfaceElevation",
        ));
    }
    // + 0.0: no -0 components in the log.
    Ok([-g[0] / mag + 0.0, -g[1] / mag + 0.0, -g[2] / mag + 0.0])
}

/// Lowest and highest face-centre height of each cell (its extent along `up`).
fn cell_extents(mesh: &Mesh, up: [f64; 3]) -> Vec<(f64, f64)> {
    let mut ext = vec![(f64::INFINITY, f64::NEG_INFINITY); mesh.n_cells];
    let mut add = |c: usize, f: usize| {
        let h = dot(mesh.face_centres[f], up);
        let e = &mut ext[c];
        e.0 = e.0.min(h);
        e.1 = e.1.max(h);
    };
    for f in 0..mesh.n_internal_faces {
        add(mesh.owner[f] as usize, f);
        add(mesh.neighbour[f] as usize, f);
    }
    for p in &mesh.patches {
        for (i, &c) in p.face_cells.iter().enumerate() {
            add(c as usize, p.start + i);
        }
    }
    // A cell without faces seen (not expected): its centre.
    for (c, e) in ext.iter_mut().enumerate() {
        if e.0 > e.1 {
            let h = dot(mesh.cell_centres[c], up);
            *e = (h, h);
        }
    }
    ext
}

/// The point with its coordinate across a one-cell layer (2D mesh) moved to the layer's
/// centre (the layer of all ranks' cells). Collective.
fn into_layer(mesh: &Mesh, mut p: [f64; 3]) -> Result<[f64; 3]> {
    let Some(first) = mesh.cell_centres.first() else {
        return Ok(p);
    };
    let mut lo = *first;
    let mut hi = *first;
    for c in mesh.cell_centres {
        for k in 0..3 {
            lo[k] = lo[k].min(c[k]);
            hi[k] = hi[k].max(c[k]);
        }
    }
    mesh.comms.reduce(&mut lo, Op::Min)?;
    mesh.comms.reduce(&mut hi, Op::Max)?;
    let size = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    for k in 0..3 {
        if hi[k] - lo[k] <= 1e-9 * size {
            p[k] = first[k];
        }
    }
    Ok(p)
}

/// The extent of the mesh along -g (all ranks): the lowest and highest face heights and
/// the smallest cell height. Collective.
#[derive(Debug, Clone, Copy)]
struct Extent {
    lo: f64,
    hi: f64,
    min_height: f64,
}

impl Extent {
    fn of(mesh: &Mesh, ext: &[(f64, f64)]) -> Result<Extent> {
        let (lo, hi) = ext
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), e| {
                (lo.min(e.0), hi.max(e.1))
            });
        let min_height = ext
            .iter()
            .map(|e| e.1 - e.0)
            .filter(|h| *h > 0.0)
            .fold(f64::INFINITY, f64::min);
        let mut low = [lo, min_height];
        mesh.comms.reduce(&mut low, Op::Min)?;
        Ok(Extent {
            lo: low[0],
            hi: mesh.comms.reduced(hi, Op::Max)?,
            min_height: low[1],
        })
    }

    /// A height difference below the rounding of the sample points.
    fn tiny(&self) -> f64 {
        1e-9 * (self.hi - self.lo)
    }
}

/// This rank's cells of the vertical line through `point`, ordered by height. Collective.
fn line_cells(
    case: &Case,
    ext: &[(f64, f64)],
    extent: Extent,
    up: [f64; 3],
    point: [f64; 3],
) -> Result<Vec<usize>> {
    let mesh = case.mesh();
    let p = into_layer(mesh, point)?;
    let hp = dot(p, up);
    let base = [p[0] - hp * up[0], p[1] - hp * up[1], p[2] - hp * up[2]];
    let Extent { lo, hi, min_height } = extent;
    let mut cells = Vec::new();
    if hi <= lo || !min_height.is_finite() {
        return Ok(cells);
    }
    let tiny = extent.tiny();
    let mut seen = vec![false; mesh.n_cells];
    let mut hint = None;
    let mut s = lo + tiny;
    loop {
        let x = [
            base[0] + s * up[0],
            base[1] + s * up[1],
            base[2] + s * up[2],
        ];
        let step = match case.find_cell(x, hint)? {
            Some(c) => {
                if !seen[c] {
                    seen[c] = true;
                    cells.push(c);
                }
                hint = Some(c);
                ((ext[c].1 - ext[c].0) / SAMPLES_PER_CELL).max(tiny)
            }
            None => 0.5 * min_height,
        };
        if s >= hi - tiny {
            break;
        }
        s = (s + step).min(hi - tiny);
    }
    let height = |c: &usize| dot(mesh.cell_centres[*c], up);
    cells.sort_by(|a, b| height(a).total_cmp(&height(b)));
    Ok(cells)
}

/// A probe's column over all ranks: where each cell's value is in the gathered values of a
/// step, the heights of the cell centres, the top of the top cell.
struct Column {
    order: Vec<usize>,
    heights: Vec<f64>,
    top: f64,
}

/// The columns of the probes over all ranks, from this rank's cells of each line
/// (`lines`, each ordered by height): the cells of all ranks ordered by height, the lower
/// rank first where two ranks have cells at the same height (within the rounding of the
/// sample points), and of such a group the lowest rank's cells only (a line along a
/// processor face). In a serial run: the cells as they are. Collective.
fn columns(
    mesh: &Mesh,
    ext: &[(f64, f64)],
    extent: Extent,
    up: [f64; 3],
    lines: &[Vec<usize>],
) -> Result<Vec<Column>> {
    // per probe: the number of cells, then (height, top) of each
    let mut packed = Vec::new();
    for cells in lines {
        packed.push(cells.len() as f64);
        for &c in cells {
            packed.push(dot(mesh.cell_centres[c], up));
            packed.push(ext[c].1);
        }
    }
    let all = allgather(&packed)?;
    // per probe: (height, rank, top, index of the value), from the ranks' packs in turn
    let mut entries: Vec<Vec<(f64, usize, f64, usize)>> = vec![Vec::new(); lines.len()];
    let (mut at, mut value) = (0, 0);
    for r in 0..n_ranks().max(1) as usize {
        for e in entries.iter_mut() {
            let n = all.get(at).map_or(0, |n| *n as usize);
            at += 1;
            for pair in all[at..at + 2 * n].chunks_exact(2) {
                e.push((pair[0], r, pair[1], value));
                value += 1;
            }
            at += 2 * n;
        }
    }
    let tiny = extent.tiny();
    Ok(entries
        .into_iter()
        .map(|mut e| {
            // stable: a rank's cells of equal heights stay in its order
            e.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let mut kept: Vec<(f64, usize, f64, usize)> = Vec::with_capacity(e.len());
            let mut group = 0;
            while group < e.len() {
                let mut end = group + 1;
                while end < e.len() && e[end].0 - e[end - 1].0 <= tiny {
                    end += 1;
                }
                let lowest = e[group..end].iter().map(|x| x.1).min().unwrap_or(0);
                kept.extend(e[group..end].iter().filter(|x| x.1 == lowest));
                group = end;
            }
            Column {
                order: kept.iter().map(|x| x.3).collect(),
                heights: kept.iter().map(|x| x.0).collect(),
                top: kept.iter().map(|x| x.2).fold(f64::NEG_INFINITY, f64::max),
            }
        })
        .collect())
}

/// A number of the output: 12 significant digits, shortest form.
fn num(x: f64) -> String {
    if !x.is_finite() {
        return "nan".into();
    }
    let r: f64 = format!("{x:.11e}").parse().unwrap_or(x);
    if r == 0.0 || (1e-4..1e6).contains(&r.abs()) {
        format!("{r}")
    } else {
        format!("{r:e}")
    }
}

fn io_err(file: &std::path::Path, e: std::io::Error) -> Error {
    Error::Usage(format!("cannot write {}: {e}", file.display()))
}

impl SurfaceElevation {
    /// Read system/surfaceElevation and find the cells of each probe's line; `Ok(None)` if
    /// the case has no such file.
    pub fn new(case: &mut Case) -> Result<Option<SurfaceElevation>> {
        if case.single_phase() && case.file(FILE).exists() {
            return Err(Error::input(
                FILE,
                "probes",
                "a single-phase case (constant/transportProperties without `phases`) has no \
                 free surface to measure",
                "remove system/surfaceElevation, or make the case two-phase (`phases (water \
                 air);` in constant/transportProperties and a 0/alpha.water field)",
            ));
        }
        if !case.read_dict(FILE)? {
            if case.file(FILE).exists() {
                return Err(Error::input(
                    FILE,
                    "FoamFile",
                    "the file has no FoamFile header, so OpenFOAM does not read it",
                    "start it with `FoamFile { version 2.0; format ascii; class dictionary; object surfaceElevation; }`",
                ));
            }
            return Ok(None);
        }
        const VALID: &[&str] = &["probes", "field"];
        for k in case.dict_keys(FILE, "")? {
            let k = k.trim_end_matches('/');
            if k != "FoamFile" && !VALID.contains(&k) {
                return Err(Error::input(
                    FILE,
                    k,
                    format!("unknown key `{k}`"),
                    format!("valid keys: {}", VALID.join(", ")),
                ));
            }
        }
        let (a1, a2) = (case.alpha1_name(), case.alpha2_name());
        let liquid_is_alpha1 = match case.dict_entry(FILE, "field")? {
            None => true,
            Some((text, line)) => {
                let w = text.trim().trim_matches('"');
                if w == a1 {
                    true
                } else if w == a2 {
                    false
                } else {
                    return Err(Error::input(
                        &at_line(FILE, line),
                        "field",
                        format!("unknown field `{w}` (the liquid's phase fraction)"),
                        format!("use one of: {a1} (phase 1, the default), {a2} (phase 2)"),
                    ));
                }
            }
        };

        let mut points = Vec::new();
        match case.dict_entry(FILE, "probes")? {
            None => {}
            Some((t, line)) if t != "{dictionary}" => {
                return Err(Error::input(
                    &at_line(FILE, line),
                    "probes",
                    "expected a dictionary of probes",
                    "write `probes { centre { point (0.05 0.05 0); } }`",
                ))
            }
            Some(_) => {
                for k in case.dict_keys(FILE, "probes")? {
                    let Some(name) = k.strip_suffix('/') else {
                        return Err(Error::input(
                            FILE,
                            &format!("probes/{k}"),
                            "expected a probe dictionary",
                            format!("write `{k} {{ point (x y z); }}`"),
                        ));
                    };
                    let dict = format!("probes/{name}");
                    for key in case.dict_keys(FILE, &dict)? {
                        let key = key.trim_end_matches('/');
                        if key != "point" {
                            return Err(Error::input(
                                FILE,
                                &format!("{dict}/{key}"),
                                format!("unknown key `{key}`"),
                                format!("valid keys of {dict}: point"),
                            ));
                        }
                    }
                    let key = format!("{dict}/point");
                    let (text, line) = case.dict_entry(FILE, &key)?.ok_or_else(|| {
                        Error::input(
                            FILE,
                            &key,
                            "required entry is missing",
                            format!("add `point (x y z);` to the `{dict}` dictionary"),
                        )
                    })?;
                    let p = parse_vector(&text).ok_or_else(|| {
                        Error::input(
                            &at_line(FILE, line),
                            &key,
                            format!("expected a point `(x y z)`, found `{}`", text.trim()),
                            "write e.g. `point (0.05 0.05 0);`",
                        )
                    })?;
                    points.push((name.to_string(), p));
                }
            }
        }

        let up = up_direction(case)?;
        let ext = cell_extents(case.mesh(), up);
        let extent = Extent::of(case.mesh(), &ext)?;
        let mut lines = Vec::new();
        for (_, point) in &points {
            lines.push(line_cells(case, &ext, extent, up, *point)?);
        }
        let columns = columns(case.mesh(), &ext, extent, up, &lines)?;
        let mut probes = Vec::new();
        for (((name, point), cells), column) in points.into_iter().zip(lines).zip(columns) {
            if column.order.is_empty() {
                return Err(Error::input(
                    FILE,
                    &format!("probes/{name}/point"),
                    format!(
                        "the vertical line through ({} {} {}) (along -g) does not cross the mesh",
                        point[0], point[1], point[2]
                    ),
                    "place the point within the horizontal extent of the mesh",
                ));
            }
            probes.push(Probe {
                name,
                point,
                cells,
                order: column.order,
                heights: column.heights,
                top: column.top,
            });
        }

        let start = case.time_name();
        // a parallel run: the undecomposed case's folder (the parent of processor<N>)
        let mut root = PathBuf::from(case.path());
        if par_run() {
            root.pop();
        }
        let file = root
            .join("postProcessing/surfaceElevation")
            .join(&start)
            .join("surfaceElevation.dat");
        println!(
            "surfaceElevation: field {}, vertical ({} {} {}), writing {}",
            if liquid_is_alpha1 { &a1 } else { &a2 },
            fmt_g(up[0]),
            fmt_g(up[1]),
            fmt_g(up[2]),
            file.display()
        );
        for p in &probes {
            println!(
                "    {}: point ({} {} {}), {} cells from {} to {}",
                p.name,
                fmt_g(p.point[0]),
                fmt_g(p.point[1]),
                fmt_g(p.point[2]),
                p.heights.len(),
                fmt_g(p.heights[0]),
                fmt_g(*p.heights.last().expect("non-empty line"))
            );
        }
        Ok(Some(SurfaceElevation {
            probes,
            liquid_is_alpha1,
            file,
            out: None,
            liquid: Vec::new(),
            local: Vec::new(),
        }))
    }

    /// The probe names, in the order of the columns.
    pub fn names(&self) -> Vec<&str> {
        self.probes.iter().map(|p| p.name.as_str()).collect()
    }

    /// The output file.
    pub fn file(&self) -> &std::path::Path {
        &self.file
    }

    /// Append the current time's line: the elevations, sum(eps*alpha*V), sum((1-eps)*V),
    /// `n_particles` and the smallest and largest alpha1 of the cells; `eps` is eps_f per
    /// cell. Flushed at once. In a parallel run: collective, the sums and extrema over all
    /// ranks (`n_particles`: this rank's), written by the master.
    pub fn sample(&mut self, case: &mut Case, eps: &[f64], n_particles: usize) -> Result<()> {
        let n = case.mesh().n_cells;
        if eps.len() != n {
            return Err(Error::Usage(format!(
                "surfaceElevation: eps_f has {} values for {n} cells",
                eps.len()
            )));
        }
        let comms = case.mesh().comms;
        let t = case.time()?.value;
        let volumes = case.mesh().cell_volumes;
        let alpha1 = case.alpha1_mut();
        self.liquid.clear();
        if self.liquid_is_alpha1 {
            self.liquid.extend_from_slice(alpha1);
        } else {
            self.liquid.extend(alpha1.iter().map(|a| 1.0 - a));
        }
        self.local.clear();
        for p in &self.probes {
            self.local.extend(p.cells.iter().map(|&c| self.liquid[c]));
        }
        let all = allgather(&self.local)?;
        let mut line = num(t);
        let mut column = Vec::new();
        for p in &self.probes {
            column.clear();
            column.extend(p.order.iter().map(|&i| all[i]));
            line.push(' ');
            line.push_str(&num(surface_height(&p.heights, &column, p.top)));
        }
        let mut sums = [0.0, 0.0, n_particles as f64];
        for ((a, e), v) in self.liquid.iter().zip(eps).zip(volumes) {
            sums[0] += e * a * v;
            sums[1] += (1.0 - e) * v;
        }
        comms.reduce(&mut sums, Op::Sum)?;
        let [liquid, solid, n_particles] = sums;
        let (lo, hi) = alpha1
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), a| {
                (lo.min(*a), hi.max(*a))
            });
        let (lo, hi) = (comms.reduced(lo, Op::Min)?, comms.reduced(hi, Op::Max)?);
        line.push_str(&format!(
            " {} {} {} {} {}",
            num(liquid),
            num(solid),
            n_particles as usize,
            num(lo),
            num(hi)
        ));
        if rank() != 0 {
            return Ok(());
        }
        if self.out.is_none() {
            let dir = self.file.parent().expect("file in a folder").to_path_buf();
            std::fs::create_dir_all(&dir).map_err(|e| io_err(&dir, e))?;
            let f = File::create(&self.file).map_err(|e| io_err(&self.file, e))?;
            let mut w = BufWriter::new(f);
            let mut header = String::from("# Time");
            for p in &self.probes {
                header.push(' ');
                header.push_str(&p.name);
            }
            header.push_str(" liquidVolume solidVolume nParticles alphaMin alphaMax");
            writeln!(w, "{header}").map_err(|e| io_err(&self.file, e))?;
            self.out = Some(w);
        }
        let w = self.out.as_mut().expect("opened above");
        writeln!(w, "{line}")
            .and_then(|_| w.flush())
            .map_err(|e| io_err(&self.file, e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn surface_from_the_liquid_of_the_interface_band() {
        let h = [0.0125, 0.0375, 0.0625, 0.0875];
        // Sharp surface on the face at 0.05.
        assert!((surface_height(&h, &[1.0, 1.0, 0.0, 0.0], 0.1) - 0.05).abs() < 1e-15);
        // A partly filled cell: the face at 0.025 plus 0.2 of the 0.025 cell.
        assert!((surface_height(&h, &[1.0, 0.2, 0.0, 0.0], 0.1) - 0.03).abs() < 1e-15);
        // A smeared band 0.8, 0.2 holds one cell of liquid: surface on the face at 0.05.
        assert!((surface_height(&h, &[1.0, 0.8, 0.2, 0.0], 0.1) - 0.05).abs() < 1e-15);
        // 0.75, 0.25 at the top: face 0.05 + 1.0 cell of 0.025.
        assert!((surface_height(&h, &[1.0, 1.0, 0.75, 0.25], 0.1) - 0.075).abs() < 1e-15);
        // 0.9 -> 0.1 from the bottom: (0.9 + 0.1) cells from the bottom face 0.
        assert!((surface_height(&h, &[0.9, 0.1, 0.0, 0.0], 0.1) - 0.025).abs() < 1e-15);
        // Unequal spacing: faces at 0.15 and 0.35; 0.6 of [0.15, 0.35] + 0.4 of [0.35, 1].
        let hu = [0.1, 0.2, 0.5];
        assert!(
            (surface_height(&hu, &[1.0, 0.6, 0.4], 1.0) - (0.15 + 0.6 * 0.2 + 0.4 * 0.65)).abs()
                < 1e-15
        );
    }

    #[test]
    fn splashes_above_the_column_are_ignored() {
        let h = [0.5, 1.5, 2.5, 3.5, 4.5, 5.5];
        // Liquid column to the face at 2, a drop at 4.5.
        assert_eq!(
            surface_height(&h, &[1.0, 1.0, 0.0, 0.0, 1.0, 0.0], 6.0),
            2.0
        );
    }

    #[test]
    fn dry_and_full_columns() {
        let h = [0.5, 1.5, 2.5];
        assert!(surface_height(&h, &[0.0, 0.0, 0.0], 3.0).is_nan());
        assert!(surface_height(&h, &[0.4, 1.0, 0.0], 3.0).is_nan());
        assert!(surface_height(&[], &[], 3.0).is_nan());
        assert_eq!(surface_height(&h, &[1.0, 1.0, 0.9], 3.0), 3.0);
    }

    #[test]
    fn vectors_and_numbers() {
        assert_eq!(parse_vector("( 0 -9.81 0 )"), Some([0.0, -9.81, 0.0]));
        assert_eq!(parse_vector("(0.05 0.05 0)"), Some([0.05, 0.05, 0.0]));
        assert_eq!(parse_vector("(1 2)"), None);
        assert_eq!(parse_vector("1 2 3"), None);
        assert_eq!(num(0.30000000000000004), "0.3");
        assert_eq!(num(0.2), "0.2");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(6.544984694978735e-8), "6.54498469498e-8");
        assert_eq!(num(f64::NAN), "nan");
    }
}
