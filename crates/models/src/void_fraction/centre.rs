//! Centre model: a particle's whole volume goes to the cell holding its centre.

use super::{CellLocator, MeshTopology, Particle, VoidFractionModel};

/// The whole particle volume in the cell holding the centre (CFDEMcoupling's
/// centreVoidFraction). One cell per particle, no locator calls.
#[derive(Debug, Clone, Copy, Default)]
pub struct Centre;

impl VoidFractionModel for Centre {
    fn name(&self) -> &'static str {
        "centre"
    }

    fn weigh(
        &mut self,
        _topo: &MeshTopology,
        _locator: &dyn CellLocator,
        _particle: &Particle,
        cell: usize,
        weights: &mut Vec<(usize, f64)>,
    ) -> bool {
        weights.push((cell, 1.0));
        false
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_mesh::unit_cells;
    use super::super::{Mapping, VoidFractionModel};
    use super::Centre;

    /// Three particles larger than their cell, all centred in cell (1, 1, 1) of a 4^3 mesh of
    /// unit cells, plus one in cell (2, 1, 1): every volume lands in the centre's cell,
    /// nothing in the neighbours; eps_f falls below eps_min in exactly those 2 cells.
    #[test]
    fn centre_puts_everything_in_one_cell() {
        let (mesh, topo) = unit_cells(4);
        let particles = [
            mesh.particle([1.5, 1.5, 1.5], 0.7),
            mesh.particle([1.01, 1.99, 1.2], 0.6),
            mesh.particle([1.9, 1.1, 1.8], 0.5),
            mesh.particle([2.5, 1.5, 1.5], 0.6),
        ];
        let mut out = Mapping::new();
        Centre.map(&topo, &mesh, &particles, &mut out);
        let (c, d) = (mesh.index(1, 1, 1), mesh.index(2, 1, 1));
        let first: f64 = particles[..3].iter().map(|p| p.volume()).sum();
        assert!((out.solid_volume[c] - first).abs() < 1e-15 * first);
        assert_eq!(out.solid_volume[d], particles[3].volume());
        let elsewhere: f64 = out
            .solid_volume
            .iter()
            .enumerate()
            .filter(|&(i, _)| i != c && i != d)
            .map(|(_, s)| s)
            .sum();
        assert_eq!(elsewhere, 0.0);
        for (i, w) in out.weights.iter().enumerate() {
            assert_eq!(w, &vec![(if i < 3 { c } else { d }, 1.0)]);
        }
        // 0.6^3 * 4/3 pi = 0.905 > 1 - 0.3 in cell d; cell c holds 2.87 cell volumes: both
        // end at eps_min, their excess passed to the cells around (keep.rs), none lost.
        let mut eps = vec![0.0; topo.n_cells()];
        assert_eq!(out.void_fraction(&topo.volumes, 0.3, &mut eps), 2);
        assert!((eps[c] - 0.3).abs() < 1e-12 && (eps[d] - 0.3).abs() < 1e-12);
        assert!(eps.iter().all(|&e| e >= 0.3));
        let all: f64 = particles.iter().map(|p| p.volume()).sum();
        let kept: f64 = eps.iter().map(|e| 1.0 - e).sum();
        assert!((kept - all).abs() < 1e-12 * all, "{kept} vs {all}");
    }
}
