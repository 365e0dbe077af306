//! Porous sphere model (CFDEMcoupling's bigParticle; model.md eqs 11-13): a particle's volume
//! spread uniformly over the cells whose centres lie in a sphere of diameter a d_p.

use super::{
    Around, CellLocator, CellWeight, FloodFill, MeshTopology, Particle, Spread, VoidFractionModel,
};

/// The porous sphere: particle volume Vp spread over the cells whose centres lie inside the
/// sphere of diameter d_ps = a d_p around the particle centre (eq 11), in proportion to
/// their volumes: solid volume Vp V_c / V_ps in cell c, V_ps the total volume of those cells
/// (eq 12), so that each holds the same solid fraction Vp / V_ps; the spheres of different
/// particles may overlap and their solid volumes add (eq 13).
///
/// The cells are found by a flood fill from the particle's cell over face neighbours whose
/// centres are inside (|x_c - x_p| <= a d_p / 2); the particle's cell is always searched
/// from, and if no centre is inside (a small particle, a close to 1) the whole volume goes
/// to the particle's cell, as in the centre model. No locator calls: the cost per particle is
/// the cells inside plus the ring around them that is tested and rejected, times their faces
/// (about 33 + 55 cells at a = 4, SR = 1). On a periodic mesh the fill also crosses the
/// cyclic faces ([`MeshTopology::periodic_neighbours`]); a cell reached that way is tested
/// with the image of its centre next to the particle (each cell is taken once, by the
/// shortest path in face hops).
///
/// Cap: once `max_cells_per_particle` cells are taken the fill stops; the cells kept are the
/// first in breadth-first order (fewest face hops from the particle's cell, so roughly the
/// nearest), the volume is spread over them alone (still conserved) and the particle counts
/// as capped.
#[derive(Debug, Clone)]
pub struct PorousSphere {
    /// The cells inside the sphere.
    rule: Sphere,
    /// Cell cap per particle.
    max_cells: usize,
    /// The flood fill over the cells.
    fill: FloodFill,
}

impl PorousSphere {
    /// The model with scale factor `a` (>= 1) and at most `max_cells` cells per particle.
    pub fn new(a: f64, max_cells: usize) -> Self {
        PorousSphere {
            rule: Sphere { a },
            max_cells: max_cells.max(1),
            fill: FloodFill::default(),
        }
    }
}

impl VoidFractionModel for PorousSphere {
    fn name(&self) -> &'static str {
        "porousSphere"
    }

    fn spread(&self) -> Option<Spread<'_>> {
        Some(Spread::Cells {
            rule: &self.rule,
            max_cells: self.max_cells,
        })
    }

    fn weigh(
        &mut self,
        topo: &MeshTopology,
        _locator: &dyn CellLocator,
        particle: &Particle,
        cell: usize,
        weights: &mut Vec<(usize, f64)>,
    ) -> bool {
        let rule = self.rule;
        let at = Around::serial(topo, particle, &rule, cell);
        self.fill.fill(topo, cell, self.max_cells, weights, |c, x| {
            rule.weight(&at, c, x)
        })
    }
}

/// The porous sphere's rule: a cell whose centre is within a d_p / 2 of the particle's
/// centre weighs its volume.
#[derive(Debug, Clone, Copy)]
struct Sphere {
    /// Sphere diameter in particle diameters.
    a: f64,
}

impl CellWeight for Sphere {
    /// The square of the reach a r.
    fn scale(&self, radius: f64, _centre_size: f64) -> f64 {
        (self.a * radius).powi(2)
    }

    fn weight(&self, at: &Around<'_>, c: usize, x: [f64; 3]) -> Option<f64> {
        let p = at.p;
        let inside = (0..3).map(|i| (x[i] - p[i]).powi(2)).sum::<f64>() <= at.scale;
        inside.then_some(at.topo.volumes[c])
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_mesh::{unit_cells, Rng};
    use super::super::{Centre, Divided, Mapping, VoidFractionModel};
    use super::PorousSphere;

    /// Relative L1 distance of two solid-volume fields, sum |a - b| / vp.
    fn l1(a: &[f64], b: &[f64], vp: f64) -> f64 {
        a.iter().zip(b).map(|(x, y)| (x - y).abs()).sum::<f64>() / vp
    }

    /// SR = 1 (unit cells, d_p = 1), a = 4: the sphere has radius 2 cells. Centred on a cell
    /// centre it takes exactly the 33 cells with |i|^2 + |j|^2 + |k|^2 <= 4 (1 + 6 + 12 + 8 +
    /// 6), each with 1/33 of the volume. At 500 random positions the cells taken are exactly
    /// those whose centres are within 2 d_p (brute force over the mesh), and their mean
    /// count is the sphere volume in cells, 4/3 pi 2^3 = 33.51 (the expectation of the
    /// lattice-point count of a randomly placed ball is its volume; the count spreads with a
    /// standard deviation of 2.2, from 28 to 40, so the mean of 500 has a standard error of
    /// 0.1 and is asserted within 0.5; measured 33.70).
    #[test]
    fn porous_sphere_a4_at_sr1_spreads_over_33_cells() {
        let (mesh, topo) = unit_cells(12);
        let mut model = PorousSphere::new(4.0, 1000);
        let mut out = Mapping::new();
        let centred = mesh.particle([6.5, 5.5, 6.5], 0.5);
        model.map(&topo, &mesh, &[centred], &mut out);
        assert_eq!(out.weights[0].len(), 33);
        assert!(out.weights[0]
            .iter()
            .all(|&(_, w)| (w - 1.0 / 33.0).abs() < 1e-15));
        let within = |p: [f64; 3]| -> Vec<usize> {
            let near = |x: [f64; 3]| (0..3).map(|i| (x[i] - p[i]).powi(2)).sum::<f64>() <= 4.0;
            (0..topo.n_cells())
                .filter(|&c| near(topo.centres[c]))
                .collect()
        };
        let mut rng = Rng::new(33);
        let mut counts = 0;
        let tries = 500;
        for _ in 0..tries {
            let p = mesh.particle([0, 1, 2].map(|_| rng.uniform(3.0, 9.0)), 0.5);
            model.map(&topo, &mesh, &[p], &mut out);
            let mut cells: Vec<usize> = out.weights[0].iter().map(|&(c, _)| c).collect();
            cells.sort_unstable();
            assert_eq!(cells, within(p.position));
            counts += cells.len();
        }
        let mean = counts as f64 / tries as f64;
        let expected = 4.0 / 3.0 * std::f64::consts::PI * 8.0;
        assert!(
            (mean - expected).abs() < 0.5,
            "mean count {mean}, expected {expected}"
        );
    }

    /// Porous sphere with a = 1 against divided, for particles spanning several cells (radius
    /// 2.5 and 4 cells; 8 random centres each), both against the exact overlap volumes.
    ///
    /// The two do not agree to the sampling error alone: a = 1 puts a full, equal share in
    /// every cell whose centre is inside and nothing in the others, so it misassigns the
    /// surface layer of cut cells. For a locally flat surface crossing a cell layer at a
    /// random offset, the cut fraction f is uniform and the all-or-nothing error |f - [f >
    /// 1/2]| averages 1/4 of a cell volume per unit area h^2, so L1(porous, exact) ~
    /// (4 pi r^2 h / 4) / (4/3 pi r^3) = 3h / (4r) (0.30 at r = 2.5h, 0.19 at r = 4h).
    /// Divided with 32 samples per diameter (17 256 samples) is within its lattice error of
    /// the exact volumes (measured 0.12 and 0.05, asserted < 0.15 and < 0.08). Measured
    /// L1(porous, exact) = 0.298 and 0.185, L1(porous, divided) = 0.347 and 0.189. The test
    /// asserts, on the mean over the centres:
    /// L1(porous, divided) <= 1.3 (3h / (4r) + L1(divided, exact)) (triangle inequality
    /// with 30 % for the estimate), L1(porous, exact) within 30 % of 3h / (4r), and that
    /// every cell the porous sphere fills does overlap the particle (divided puts solid
    /// there too).
    #[test]
    fn porous_sphere_a1_agrees_with_divided() {
        let (mesh, topo) = unit_cells(16);
        let mut rng = Rng::new(2024);
        let (mut porous, mut divided) =
            (PorousSphere::new(1.0, 100_000), Divided::new(32, 100_000));
        let (mut a, mut b) = (Mapping::new(), Mapping::new());
        for (r, divided_error) in [(2.5, 0.15), (4.0, 0.08)] {
            let k = 8;
            let (mut pe, mut de, mut pd) = (0.0, 0.0, 0.0);
            for _ in 0..k {
                let p = mesh.particle([0, 1, 2].map(|_| rng.uniform(7.0, 9.0)), r);
                let exact = mesh.overlaps(p.position, r, 96);
                porous.map(&topo, &mesh, &[p], &mut a);
                divided.map(&topo, &mesh, &[p], &mut b);
                for &(c, _) in &a.weights[0] {
                    assert!(
                        b.solid_volume[c] > 0.0,
                        "cell {c} filled by the porous sphere only"
                    );
                }
                let vp = p.volume();
                pe += l1(&a.solid_volume, &exact, vp) / k as f64;
                de += l1(&b.solid_volume, &exact, vp) / k as f64;
                pd += l1(&a.solid_volume, &b.solid_volume, vp) / k as f64;
            }
            let estimate = 0.75 / r;
            assert!(de < divided_error, "r = {r}: L1(divided, exact) = {de}");
            assert!(
                (pe / estimate - 1.0).abs() < 0.3,
                "r = {r}: L1(porous, exact) = {pe}, estimate {estimate}"
            );
            assert!(
                pd <= 1.3 * (estimate + de),
                "r = {r}: L1(porous, divided) = {pd}, estimate {estimate} + {de}"
            );
        }
    }

    /// A particle much smaller than its cell (SR = 4, a = 1): no cell centre is inside, the
    /// whole volume stays in the particle's cell, exactly as the centre model puts it, even
    /// with the particle close to a face.
    #[test]
    fn porous_sphere_small_particle_stays_in_its_cell() {
        let (mesh, topo) = unit_cells(4);
        let particles = [
            mesh.particle([1.5, 2.5, 0.5], 0.125),
            mesh.particle([1.99, 2.01, 0.9], 0.125),
        ];
        let (mut a, mut b) = (Mapping::new(), Mapping::new());
        PorousSphere::new(1.0, 1000).map(&topo, &mesh, &particles, &mut a);
        Centre.map(&topo, &mesh, &particles, &mut b);
        assert_eq!(a, b);
    }

    /// The cap: a = 4 at SR = 1 wants 33 cells; with a cap of 10 the particle keeps 10 — its
    /// own cell and its 6 face neighbours first (breadth-first) — with equal shares summing
    /// to 1, and counts as capped. Two particles at the same place add their solid volumes.
    #[test]
    fn porous_sphere_cap_and_overlap() {
        let (mesh, topo) = unit_cells(8);
        let p = mesh.particle([4.5, 4.5, 4.5], 0.5);
        let own = p.cell.unwrap();
        let mut out = Mapping::new();
        PorousSphere::new(4.0, 10).map(&topo, &mesh, &[p, p], &mut out);
        assert_eq!(out.capped, 2);
        let w = &out.weights[0];
        assert_eq!(w.len(), 10);
        assert_eq!(w[0].0, own);
        let first: Vec<usize> = w[1..7].iter().map(|&(c, _)| c).collect();
        assert_eq!(first, topo.neighbours(own));
        assert!(w.iter().all(|&(_, f)| (f - 0.1).abs() < 1e-15));
        assert!((out.solid_volume[own] - 0.2 * p.volume()).abs() < 1e-15);
        assert!((out.total_solid_volume() - 2.0 * p.volume()).abs() < 1e-14);
    }
}
