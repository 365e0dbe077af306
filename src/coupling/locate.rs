//! The locate step: the cell of each particle (and of the divided model's sample points),
//! found by walking from the particle's cell of the previous step to the neighbours towards
//! the point, as CFDEMcoupling's engine search and OpenFOAM's meshSearch with a seed cell do,
//! instead of OpenFOAM's octree search (`fvMesh::findCell`) for every point of every step.
//!
//! The result is the cell the old locate gives, for every point (`tests/locate.rs` compares
//! both on random points, face and cell centres of a graded mesh with warped faces and of a
//! mesh with a cyclic pair). The old locate (`foam_find_cell` of the shim) is: the hint
//! cell if its tets hold the point (`polyMesh::pointInCell`, tet decomposition, tolerance
//! 1e-15 m), else `polyMesh::findCell`, the first cell of the point's octree leaf whose tets
//! hold it. The walk decides only where that answer is certain, with a margin
//! delta = 1e-9 cell sizes + 1e-12 m, three orders above the tets' tolerance:
//!
//! 1. **Safely inside the hint**: farther inside every face plane of the hint (plane through
//!    the face centre, normal to its area vector) than the face's warp (the largest distance
//!    of its points from that plane; 0 for a planar face) plus delta. The face triangles of
//!    the tet decomposition lie within the warp of their plane, so such a point is farther
//!    than delta from the cell's boundary; the set of such points is convex and does not
//!    touch the boundary, so it lies inside the cell if one of its points does, which is
//!    checked once per cell for the cell centre, the apex of all its tets (a cell whose
//!    centre is not safe, a very flat or warped one, never takes this path). The hint's
//!    tets hold the point: the old locate's answer is the hint.
//! 2. **Clearly outside the hint**: farther beyond one face plane than any point of the
//!    cell reaches (from the shim, per face and side) plus delta: the cell's tets, inside
//!    the convex hull of its points, do not hold it, and the old locate asks the octree.
//!    The walk then moves across the face the point is farthest beyond, until a cell holds
//!    the point safely (as in 1): no other cell's tets come within delta of it, so that cell
//!    is `findCell`'s answer. A walk that leaves through a boundary face (a wall; a cyclic
//!    patch, the point is across the periodic plane; outside; a non-convex boundary) or
//!    takes more than [`MAX_STEPS`] steps (circling in a non-convex region) ends in
//!    `findCell` itself.
//! 3. **Anything else** (within delta of the hint's boundary, no hint: the first step of a
//!    particle) is the old locate itself.
//!
//! This assumes a valid mesh (checkMesh: cells that do not overlap, positive tets), as
//! `findCell` does, and tets no more than a thousand times sharper than a cube's (the
//! tolerance of the tets' inside test, 1e-15 m, reaches at most 1e3 times as far from a
//! sharp corner). Why in Rust rather than through OpenFOAM's `meshSearch::findCell(p, seed)`:
//! the seed search stops at the first cell whose face planes hold the point, which is not
//! always `findCell`'s answer near faces (results would change), and every point would
//! cross the FFI boundary; the walk here reads the face centres and area vectors the solver
//! holds and two arrays of the shim (the owner of every face, the faces' warp and reach),
//! each cell's faces stored together. Measured: docs/parallel.md, "Mapping and locate".

use std::cell::Cell;

use super::void_fraction::{locate_periodic, CellLocator, Particle};
use crate::foam::locate::FacePlanes;
use crate::foam::{Case, Mesh};

/// The most cells a walk visits before it gives up and falls back to the octree search.
pub const MAX_STEPS: usize = 64;

/// No cell across a face (a boundary face).
const NONE: u32 = u32::MAX;

/// One face of a cell as the walk sees it, stored with the cell (the walk reads a cell's
/// faces from one run of memory).
#[derive(Debug, Clone, Copy)]
struct Side {
    /// The unit normal, outwards from the cell (0 for a face of zero area).
    n: [f64; 3],
    /// The face centre.
    c: [f64; 3],
    /// The face's warp: the largest distance of its points from its plane.
    warp: f64,
    /// How far the cell's points reach beyond the face plane, outwards.
    out: f64,
    /// The cell across, [`NONE`] for a boundary face.
    across: u32,
}

/// The mesh as the walk sees it, built once: the faces of every cell with the cell across,
/// their orientation and the cell's reach beyond them, and the per-cell margins.
#[derive(Debug, Clone)]
pub struct MeshWalk {
    /// CSR offsets into `sides`.
    offsets: Vec<u32>,
    /// The faces of the cells.
    sides: Vec<Side>,
    /// Per cell: the margin delta.
    delta: Vec<f64>,
    /// Per cell: its centre is safely inside (the walk may end there).
    safe: Vec<bool>,
}

/// Counts of a locator's paths, for the log and the benchmark.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LocateStats {
    /// Points safely inside their hint cell (no walk).
    pub in_hint: u64,
    /// Points found by a walk.
    pub walked: u64,
    /// Cells visited by the walks (beyond the hint).
    pub steps: u64,
    /// Points left to OpenFOAM (the old locate).
    pub fallback: u64,
}

impl MeshWalk {
    /// The walk of `case`'s mesh (two arrays from the shim: the owner of every face and
    /// the cells' shape about their face planes).
    pub fn new(case: &Case) -> crate::error::Result<Self> {
        let planes = case.face_planes()?;
        Ok(Self::from_parts(
            case.mesh(),
            case.face_owner_all(),
            &planes,
        ))
    }

    /// The walk from the mesh arrays: `owner` of every face, the face `planes`.
    ///
    /// # Panics
    /// If `owner` or `planes` do not have one entry per face, or a face names a cell
    /// outside the mesh (programming errors: the arrays come from the mesh).
    pub fn from_parts(mesh: &Mesh, owner: &[i32], planes: &FacePlanes) -> Self {
        let (nc, nf, ni) = (mesh.n_cells, mesh.n_faces, mesh.n_internal_faces);
        assert!(
            owner.len() == nf
                && planes.warp.len() == nf
                && planes.own_out.len() == nf
                && planes.nei_out.len() == nf,
            "one entry per face"
        );
        let cell = |c: i32| {
            let c = usize::try_from(c).expect("negative cell of a face");
            assert!(c < nc, "face names cell {c} of {nc}");
            c
        };
        let mut offsets = vec![0u32; nc + 1];
        for f in 0..nf {
            offsets[cell(owner[f]) + 1] += 1;
            if f < ni {
                offsets[cell(mesh.neighbour[f]) + 1] += 1;
            }
        }
        for c in 0..nc {
            offsets[c + 1] += offsets[c];
        }
        let mut fill: Vec<u32> = offsets[..nc].to_vec();
        let side = |f: usize, sign: f64, out: f64, across: u32| {
            let a = mesh.face_areas[f];
            let m = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
            let k = if m > 0.0 { sign / m } else { 0.0 };
            Side {
                n: a.map(|x| k * x),
                c: mesh.face_centres[f],
                warp: planes.warp[f],
                out,
                across,
            }
        };
        let mut sides = vec![side(0, 1.0, 0.0, NONE); offsets[nc] as usize];
        for f in 0..nf {
            let o = owner[f] as usize;
            let nb = if f < ni {
                mesh.neighbour[f] as u32
            } else {
                NONE
            };
            sides[fill[o] as usize] = side(f, 1.0, planes.own_out[f], nb);
            fill[o] += 1;
            if f < ni {
                let n = nb as usize;
                sides[fill[n] as usize] = side(f, -1.0, planes.nei_out[f], o as u32);
                fill[n] += 1;
            }
        }
        let delta = mesh
            .cell_volumes
            .iter()
            .map(|v| 1e-9 * v.max(0.0).cbrt() + 1e-12)
            .collect();
        let mut walk = MeshWalk {
            offsets,
            sides,
            delta,
            safe: Vec::new(),
        };
        walk.safe = (0..nc)
            .map(|c| walk.safely_inside(mesh.cell_centres[c], c))
            .collect();
        walk
    }

    /// Number of cells.
    pub fn n_cells(&self) -> usize {
        self.offsets.len() - 1
    }

    /// The faces of cell `c`.
    fn sides(&self, c: usize) -> &[Side] {
        &self.sides[self.offsets[c] as usize..self.offsets[c + 1] as usize]
    }

    /// The signed distance of `p` from the plane of `side`, positive outwards.
    #[inline]
    fn beyond(p: [f64; 3], s: &Side) -> f64 {
        s.n[0] * (p[0] - s.c[0]) + s.n[1] * (p[1] - s.c[1]) + s.n[2] * (p[2] - s.c[2])
    }

    /// `p` is farther inside every face plane of `c` than the face's warp plus the cell's
    /// margin (see the module documentation).
    fn safely_inside(&self, p: [f64; 3], c: usize) -> bool {
        let delta = self.delta[c];
        self.sides(c)
            .iter()
            .all(|s| -Self::beyond(p, s) > s.warp + delta)
    }

    /// `p` against the faces of cell `c`, in one pass over them.
    #[inline]
    fn scan(&self, p: [f64; 3], c: usize) -> Scan {
        let delta = self.delta[c];
        let mut scan = Scan {
            inside: self.safe[c],
            outside: false,
            farthest: 0.0,
            towards: NONE,
        };
        for s in self.sides(c) {
            let d = Self::beyond(p, s);
            scan.inside &= -d > s.warp + delta;
            scan.outside |= d > s.out + delta;
            if d > scan.farthest {
                scan.farthest = d;
                scan.towards = s.across;
            }
        }
        scan
    }

    /// The walk from the cell after `start` towards `p`: `Some(c)` for a cell that holds
    /// `p` safely (`findCell`'s answer), `None` where the octree search must decide.
    /// Counts its steps.
    fn walk(&self, p: [f64; 3], start: &Scan, steps: &mut u64) -> Option<usize> {
        let mut next = start.towards;
        for _ in 0..MAX_STEPS {
            if next == NONE {
                // leaving through a boundary face: outside, across a cyclic patch, or a
                // non-convex boundary
                return None;
            }
            let cur = next as usize;
            *steps += 1;
            let scan = self.scan(p, cur);
            if scan.farthest <= 0.0 {
                return scan.inside.then_some(cur);
            }
            next = scan.towards;
        }
        None
    }
}

/// A point against the faces of a cell.
struct Scan {
    /// Safely inside: farther inside every face plane than the face's warp plus the
    /// cell's margin, in a cell whose centre is safe (see the module documentation).
    inside: bool,
    /// Clearly outside: farther beyond one face plane than the cell's points reach, plus
    /// the margin: farther than delta from the cell (its tets do not hold it).
    outside: bool,
    /// The largest distance beyond a face plane (0 if inside all).
    farthest: f64,
    /// The cell across that face ([`NONE`] for a boundary face or none).
    towards: u32,
}

/// The locator of the coupling: [`MeshWalk`] from the hint, OpenFOAM (the old locate)
/// where the walk cannot decide. The same cells as [`super::cycle::FoamLocator`].
pub struct WalkLocator<'a> {
    walk: &'a MeshWalk,
    fallback: &'a dyn CellLocator,
    stats: Cell<LocateStats>,
}

impl<'a> WalkLocator<'a> {
    /// The locator walking over `walk`, asking `fallback` (the old locate: OpenFOAM's
    /// pointInCell of the hint, then findCell) where the walk cannot decide.
    pub fn new(walk: &'a MeshWalk, fallback: &'a dyn CellLocator) -> Self {
        WalkLocator {
            walk,
            fallback,
            stats: Cell::new(LocateStats::default()),
        }
    }

    /// The counts of the paths taken so far.
    pub fn stats(&self) -> LocateStats {
        self.stats.get()
    }
}

impl CellLocator for WalkLocator<'_> {
    fn find_cell(&self, p: [f64; 3], hint: Option<usize>) -> Option<usize> {
        let mut s = self.stats.get();
        let hint = hint.filter(|&h| h < self.walk.n_cells());
        let at_hint = hint.map(|h| (h, self.walk.scan(p, h)));
        let cell = match at_hint {
            Some((h, scan)) if scan.inside => {
                s.in_hint += 1;
                Some(h)
            }
            // the old locate asks the octree: the walk gives its answer or cannot tell
            Some((_, scan)) if scan.outside => match self.walk.walk(p, &scan, &mut s.steps) {
                Some(c) => {
                    s.walked += 1;
                    Some(c)
                }
                None => {
                    s.fallback += 1;
                    self.fallback.find_cell(p, None)
                }
            },
            // near the hint's faces or no hint: only the old locate can tell
            _ => {
                s.fallback += 1;
                self.fallback.find_cell(p, hint)
            }
        };
        self.stats.set(s);
        cell
    }
}

/// The cell of each particle centre `x[i]` (searched from `hint(i)`) into `out` (cleared),
/// with its radius and its place `i` as its key (a caller with particle ids sets them); on a periodic mesh (`translations` not empty) a centre beyond a cyclic
/// patch is taken at its periodic image inside the mesh ([`locate_periodic`]).
pub fn locate_particles(
    locator: &dyn CellLocator,
    translations: &[[f64; 3]],
    x: &[[f64; 3]],
    radius: &[f64],
    hint: impl Fn(usize) -> Option<usize>,
    out: &mut Vec<Particle>,
) {
    out.clear();
    for (i, (&p, &r)) in x.iter().zip(radius).enumerate() {
        let found = if translations.is_empty() {
            locator.find_cell(p, hint(i)).map(|c| (c, p))
        } else {
            locate_periodic(locator, translations, p, hint(i))
        };
        out.push(Particle {
            position: found.map_or(p, |(_, q)| q),
            radius: r,
            cell: found.map(|(c, _)| c),
            key: i as u64,
        });
    }
}
