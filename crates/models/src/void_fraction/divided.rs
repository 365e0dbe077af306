//! Divided model: the particle volume split over the cells holding a lattice of sample
//! points that fills the sphere.

use super::{
    add_weight, locate_periodic, CellLocator, MeshTopology, Particle, Spread, VoidFractionModel,
};

/// Sub-volume sampling (CFDEMcoupling's dividedVoidFraction, with a configurable lattice).
///
/// The sphere's bounding cube is cut into n^3 equal sub-cubes (n = `sub_samples`, sample
/// points per diameter); the sub-cube centres inside the sphere (|x| <= r) are the samples,
/// each standing for an equal share of the particle volume. The count N is about
/// pi/6 n^3:
///
/// | n | 1 | 2 | 3 | 4 | 5 | 6 | 8 | 10 | 12 |
/// |---|---|---|---|---|---|---|---|---|---|
/// | N | 1 | 8 | 19 | 32 | 81 | 136 | 280 | 552 | 912 |
///
/// Each sample is located with the [`CellLocator`] (hint: the particle's cell), so a particle
/// costs N locator calls; a sample beyond a cyclic patch is located at its periodic image
/// ([`locate_periodic`]). A particle's weight in a cell is the fraction of its located
/// samples there: samples outside the mesh are dropped and the rest renormalised, so the
/// mapped volume is always the particle volume (if none is inside, the whole volume goes to
/// the particle's cell). Once a particle has `max_cells_per_particle` cells, samples in
/// further cells are dropped the same way and the particle counts as capped.
#[derive(Debug, Clone)]
pub struct Divided {
    /// Sample points in units of the particle radius.
    samples: Vec<[f64; 3]>,
    /// Cell cap per particle.
    max_cells: usize,
}

impl Divided {
    /// The model with `sub_samples` lattice points per diameter (>= 1) and at most
    /// `max_cells` cells per particle (>= 1).
    pub fn new(sub_samples: usize, max_cells: usize) -> Self {
        let n = sub_samples.max(1) as i64;
        let mut samples = Vec::new();
        for k in 0..n {
            for j in 0..n {
                for i in 0..n {
                    let ijk = [i, j, k].map(|i| 2 * i + 1 - n);
                    if ijk.iter().map(|m| m * m).sum::<i64>() <= n * n {
                        samples.push(ijk.map(|m| m as f64 / n as f64));
                    }
                }
            }
        }
        Divided {
            samples,
            max_cells: max_cells.max(1),
        }
    }

    /// Number of sample points per particle (the locator calls per particle).
    pub fn n_samples(&self) -> usize {
        self.samples.len()
    }
}

impl VoidFractionModel for Divided {
    fn name(&self) -> &'static str {
        "divided"
    }

    fn spread(&self) -> Option<Spread<'_>> {
        Some(Spread::Samples {
            samples: &self.samples,
            max_cells: self.max_cells,
        })
    }

    fn weigh(
        &mut self,
        topo: &MeshTopology,
        locator: &dyn CellLocator,
        particle: &Particle,
        cell: usize,
        weights: &mut Vec<(usize, f64)>,
    ) -> bool {
        let (p, r) = (particle.position, particle.radius);
        let mut capped = false;
        let mut inside = 0usize;
        for s in &self.samples {
            let q = [0, 1, 2].map(|a| p[a] + r * s[a]);
            let Some((c, _)) = locate_periodic(locator, &topo.translations, q, Some(cell)) else {
                continue;
            };
            if weights.len() == self.max_cells && !weights.iter().any(|&(w, _)| w == c) {
                capped = true;
                continue;
            }
            add_weight(weights, c, 1.0);
            inside += 1;
        }
        if inside == 0 {
            weights.push((cell, 1.0));
        } else {
            let share = 1.0 / inside as f64;
            weights.iter_mut().for_each(|(_, w)| *w *= share);
        }
        capped
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_mesh::unit_cells;
    use super::super::{Mapping, VoidFractionModel};
    use super::Divided;

    /// The sample counts in the doc table, and the lattice's symmetry (its centroid is the
    /// centre).
    #[test]
    fn lattice_sample_counts() {
        for (n, count) in [
            (1, 1),
            (2, 8),
            (3, 19),
            (4, 32),
            (5, 81),
            (6, 136),
            (8, 280),
            (10, 552),
            (12, 912),
        ] {
            let model = Divided::new(n, 1000);
            assert_eq!(model.n_samples(), count, "n = {n}");
            for a in 0..3 {
                let mean: f64 = model.samples.iter().map(|s| s[a]).sum::<f64>() / count as f64;
                assert!(mean.abs() < 1e-15);
            }
            assert!(model
                .samples
                .iter()
                .all(|s| s.iter().map(|x| x * x).sum::<f64>() <= 1.0));
        }
    }

    /// A particle across the lower x wall, near the y wall: the samples outside are dropped,
    /// the weights of the cells inside sum to 1 and keep their ratios (here: the y-z symmetric
    /// placement makes the two x-columns' shares exact fractions of the located samples).
    #[test]
    fn divided_drops_samples_outside_the_mesh() {
        let (mesh, topo) = unit_cells(4);
        // Centre at x = 0.25 with r = 1: the samples with x < 0 are outside; the cell faces
        // at x = 1, y = 2, z = 2 split the rest.
        let particle = mesh.particle([0.25, 2.0, 2.0], 1.0);
        let mut model = Divided::new(8, 1000);
        let mut out = Mapping::new();
        model.map(&topo, &mesh, &[particle], &mut out);
        let inside: Vec<[f64; 3]> = model
            .samples
            .iter()
            .map(|s| [0.25 + s[0], 2.0 + s[1], 2.0 + s[2]])
            .filter(|q| q[0] >= 0.0)
            .collect();
        assert!(inside.len() < model.n_samples());
        let w = &out.weights[0];
        assert_eq!(w.len(), 8, "two x-columns of the four y-z quadrants: {w:?}");
        let sum: f64 = w.iter().map(|&(_, f)| f).sum();
        assert!((sum - 1.0).abs() < 1e-14);
        for &(c, f) in w {
            let (lo, hi) = mesh.cell_box(c);
            let here = inside
                .iter()
                .filter(|q| (0..3).all(|a| q[a] >= lo[a] && (q[a] < hi[a])))
                .count();
            assert!(
                (f - here as f64 / inside.len() as f64).abs() < 1e-15,
                "cell {c}"
            );
        }
        assert!((out.total_solid_volume() - particle.volume()).abs() < 1e-14);
    }

    /// The cap: a particle over 27 cells with a cap of 5 keeps 5 cells, still maps its whole
    /// volume, and counts as capped.
    #[test]
    fn divided_cap_keeps_volume() {
        let (mesh, topo) = unit_cells(5);
        let particle = mesh.particle([2.5, 2.5, 2.5], 1.4);
        let mut out = Mapping::new();
        Divided::new(10, 5).map(&topo, &mesh, &[particle], &mut out);
        assert_eq!(out.capped, 1);
        assert_eq!(out.weights[0].len(), 5);
        assert!((out.total_solid_volume() - particle.volume()).abs() < 1e-14 * particle.volume());
        Divided::new(10, 27).map(&topo, &mesh, &[particle], &mut out);
        assert_eq!((out.capped, out.weights[0].len()), (0, 27));
    }
}
