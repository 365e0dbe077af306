//! Test support: a structured box mesh with OpenFOAM's cell and face ordering, its cell
//! locator, exact sphere-cell overlap volumes and a small deterministic random generator.

use super::{CellLocator, MeshTopology, Particle, PeriodicFace};

/// An nx * ny * nz box mesh with cells numbered x fastest, then y, then z (as blockMesh
/// numbers them).
pub struct BoxMesh {
    /// Node coordinates per axis, ascending (n + 1 per axis).
    pub nodes: [Vec<f64>; 3],
}

impl BoxMesh {
    /// Uniform cells between `lo` and `hi`.
    pub fn uniform(n: [usize; 3], lo: [f64; 3], hi: [f64; 3]) -> Self {
        Self::graded(n, lo, hi, [1.0; 3])
    }

    /// Cells growing geometrically along each axis so that the last cell is `ratio` times the
    /// first (blockMesh's simpleGrading).
    pub fn graded(n: [usize; 3], lo: [f64; 3], hi: [f64; 3], ratio: [f64; 3]) -> Self {
        let axis = |i: usize| -> Vec<f64> {
            let m = n[i];
            let growth = if m > 1 {
                ratio[i].powf(1.0 / (m - 1) as f64)
            } else {
                1.0
            };
            let sizes: Vec<f64> = (0..m).map(|k| growth.powi(k as i32)).collect();
            let total: f64 = sizes.iter().sum();
            let mut x = vec![lo[i]];
            let mut at = 0.0;
            for s in &sizes {
                at += s;
                x.push(lo[i] + (hi[i] - lo[i]) * at / total);
            }
            x[m] = hi[i];
            x
        };
        BoxMesh {
            nodes: [axis(0), axis(1), axis(2)],
        }
    }

    /// Cells per axis.
    pub fn n(&self) -> [usize; 3] {
        [0, 1, 2].map(|i| self.nodes[i].len() - 1)
    }

    /// Upper corner.
    pub fn hi(&self) -> [f64; 3] {
        [0, 1, 2].map(|i| *self.nodes[i].last().unwrap())
    }

    /// Cell index of (i, j, k).
    pub fn index(&self, i: usize, j: usize, k: usize) -> usize {
        let [nx, ny, _] = self.n();
        i + nx * (j + ny * k)
    }

    /// Lower and upper corners of cell `c`.
    pub fn cell_box(&self, c: usize) -> ([f64; 3], [f64; 3]) {
        let [nx, ny, _] = self.n();
        let ijk = [c % nx, (c / nx) % ny, c / (nx * ny)];
        (
            [0, 1, 2].map(|a| self.nodes[a][ijk[a]]),
            [0, 1, 2].map(|a| self.nodes[a][ijk[a] + 1]),
        )
    }

    /// Number of cells.
    pub fn n_cells(&self) -> usize {
        self.n().iter().product()
    }

    /// Centres, volumes and the internal faces in OpenFOAM's order (by owner, then by
    /// neighbour, owner < neighbour).
    /// The cells' boxes, as [`super::MeshTopology::with_boxes`] takes them.
    pub fn boxes(&self) -> Option<Vec<[[f64; 3]; 2]>> {
        Some(
            (0..self.n_cells())
                .map(|c| {
                    let (lo, hi) = self.cell_box(c);
                    [lo, hi]
                })
                .collect(),
        )
    }

    pub fn topology(&self) -> MeshTopology {
        let [nx, ny, nz] = self.n();
        let (mut centres, mut volumes) = (Vec::new(), Vec::new());
        for c in 0..self.n_cells() {
            let (lo, hi) = self.cell_box(c);
            centres.push([0, 1, 2].map(|a| 0.5 * (lo[a] + hi[a])));
            volumes.push((0..3).map(|a| hi[a] - lo[a]).product());
        }
        let (mut owner, mut neighbour) = (Vec::new(), Vec::new());
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    let c = self.index(i, j, k);
                    let ups = [(i + 1 < nx, 1), (j + 1 < ny, nx), (k + 1 < nz, nx * ny)];
                    for (inside, step) in ups {
                        if inside {
                            owner.push(c as i32);
                            neighbour.push((c + step) as i32);
                        }
                    }
                }
            }
        }
        MeshTopology::new(centres, volumes, &owner, &neighbour)
    }

    /// The faces of cyclic pairs joining the two ends of the mesh along each of `axes`,
    /// each seen from both sides (as the coupling builds them from the cyclic patches).
    pub fn periodic_faces(&self, axes: &[usize]) -> Vec<PeriodicFace> {
        let n = self.n();
        let mut faces = Vec::new();
        for &a in axes {
            let length = self.nodes[a][n[a]] - self.nodes[a][0];
            let (b, c) = ((a + 1) % 3, (a + 2) % 3);
            for u in 0..n[b] {
                for v in 0..n[c] {
                    let cell_at = |m: usize| {
                        let mut ijk = [0; 3];
                        (ijk[a], ijk[b], ijk[c]) = (m, u, v);
                        self.index(ijk[0], ijk[1], ijk[2])
                    };
                    let (lo, hi) = (cell_at(0), cell_at(n[a] - 1));
                    let mut t = [0.0; 3];
                    t[a] = length;
                    // leaving through the low end re-enters at the high end, and back
                    faces.push(PeriodicFace {
                        cell: lo,
                        across: hi,
                        t,
                    });
                    faces.push(PeriodicFace {
                        cell: hi,
                        across: lo,
                        t: t.map(|x| -x),
                    });
                }
            }
        }
        faces
    }

    /// A particle at `position` with its located cell.
    pub fn particle(&self, position: [f64; 3], radius: f64) -> Particle {
        Particle {
            position,
            radius,
            cell: self.find_cell(position, None),
            key: 0,
        }
    }

    /// Exact volume of the overlap of the sphere (`centre`, `r`) with every cell, by a
    /// midpoint rule of `m` x `m` points over each cell's x-y extent of the analytic
    /// z-chord. The chord has a square-root edge at the rim of the sphere, so the error falls
    /// as m^-1.5; `every_cell_overlap_sums_to_the_sphere` measures it.
    pub fn overlaps(&self, centre: [f64; 3], r: f64, m: usize) -> Vec<f64> {
        (0..self.n_cells())
            .map(|c| {
                let (lo, hi) = self.cell_box(c);
                let a = [0, 1].map(|i| lo[i].max(centre[i] - r));
                let b = [0, 1].map(|i| hi[i].min(centre[i] + r));
                if (0..3).any(|i| lo[i] >= centre[i] + r || hi[i] <= centre[i] - r)
                    || a[0] >= b[0]
                    || a[1] >= b[1]
                {
                    return 0.0;
                }
                let d = [0, 1].map(|i| (b[i] - a[i]) / m as f64);
                let mut sum = 0.0;
                for p in 0..m {
                    let x = a[0] + (p as f64 + 0.5) * d[0] - centre[0];
                    for q in 0..m {
                        let y = a[1] + (q as f64 + 0.5) * d[1] - centre[1];
                        let rho2 = r * r - x * x - y * y;
                        if rho2 > 0.0 {
                            let half = rho2.sqrt();
                            let chord = hi[2].min(centre[2] + half) - lo[2].max(centre[2] - half);
                            sum += chord.max(0.0);
                        }
                    }
                }
                sum * d[0] * d[1]
            })
            .collect()
    }
}

/// A mesh of n^3 unit cells on [0, n]^3 and its topology.
pub fn unit_cells(n: usize) -> (BoxMesh, MeshTopology) {
    let mesh = BoxMesh::uniform([n; 3], [0.0; 3], [n as f64; 3]);
    let topo = mesh.topology();
    (mesh, topo)
}

impl CellLocator for BoxMesh {
    fn find_cell(&self, p: [f64; 3], _hint: Option<usize>) -> Option<usize> {
        let mut ijk = [0usize; 3];
        for a in 0..3 {
            let x = &self.nodes[a];
            let n = x.len() - 1;
            if !(p[a] >= x[0] && p[a] <= x[n]) {
                return None;
            }
            ijk[a] = x
                .partition_point(|&node| node <= p[a])
                .saturating_sub(1)
                .min(n - 1);
        }
        Some(self.index(ijk[0], ijk[1], ijk[2]))
    }
}

pub use crate::rng::Rng;

#[test]
fn box_mesh_locates_and_orders_faces() {
    let mesh = BoxMesh::graded([4, 3, 2], [0.0; 3], [1.0, 1.0, 1.0], [2.0, 0.5, 1.0]);
    for c in 0..mesh.n_cells() {
        let (lo, hi) = mesh.cell_box(c);
        let mid = [0, 1, 2].map(|a| 0.5 * (lo[a] + hi[a]));
        assert_eq!(mesh.find_cell(mid, None), Some(c));
    }
    assert_eq!(
        mesh.find_cell([1.0, 1.0, 1.0], None),
        Some(mesh.n_cells() - 1)
    );
    assert_eq!(mesh.find_cell([-1e-9, 0.5, 0.5], None), None);
    let x = &mesh.nodes[0];
    assert!(((x[4] - x[3]) / (x[1] - x[0]) - 2.0).abs() < 1e-12);
}

#[test]
fn every_cell_overlap_sums_to_the_sphere() {
    let mesh = BoxMesh::uniform([6, 6, 6], [0.0; 3], [1.0; 3]);
    let (centre, r) = ([0.47, 0.52, 0.55], 0.31);
    let total: f64 = mesh.overlaps(centre, r, 100).iter().sum();
    let exact = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    assert!((total - exact).abs() < 1e-4 * exact, "{total} vs {exact}");
}

/// A located particle's weights: positive, each cell once, summing to 1 (1e-12).
pub fn assert_sound_weights(what: &str, w: &[(usize, f64)]) {
    let sum: f64 = w.iter().map(|&(_, f)| f).sum();
    assert!((sum - 1.0).abs() <= 1e-12, "{what}: weights sum to {sum}");
    assert!(w.iter().all(|&(_, f)| f > 0.0), "{what}: a weight <= 0");
    let mut cells: Vec<usize> = w.iter().map(|&(c, _)| c).collect();
    cells.sort_unstable();
    cells.dedup();
    assert_eq!(cells.len(), w.len(), "{what}: a cell listed twice");
}
