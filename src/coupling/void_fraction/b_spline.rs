//! B-spline model: a particle's volume spread over the cells around it with the weights of
//! a tensor-product B-spline kernel, so that eps_f is a continuous function of the particle
//! positions (and, with order 2, continuously differentiable).

use super::{CellLocator, FloodFill, MeshTopology, Particle, VoidFractionModel};

/// The cardinal B-spline of `order` 1 (tent, support |t| < 1) or 2 (quadratic, support
/// |t| < 3/2), integral 1; its integer translates sum to 1 (a partition of unity).
fn b_spline(order: usize, t: f64) -> f64 {
    let t = t.abs();
    match order {
        1 => (1.0 - t).max(0.0),
        _ => {
            if t <= 0.5 {
                0.75 - t * t
            } else if t < 1.5 {
                0.5 * (1.5 - t) * (1.5 - t)
            } else {
                0.0
            }
        }
    }
}

/// Kernel mapping with a B-spline (no CFDEMcoupling counterpart of order 2; of order 1 on a
/// uniform Cartesian mesh it is CFDEMcoupling-PFM's trilinearVoidFraction).
///
/// Cell c gets the raw weight V_c prod_i B((x_c,i - x_p,i) / w), B the cardinal B-spline of
/// the order (1: tent, 8 cells on a Cartesian mesh; 2: quadratic, 27 cells), and the weights
/// are divided by their sum, so the volume is conserved on any mesh. The width w is the
/// larger of the particle's cell size V^(1/3) and the particle radius (the kernel's second
/// moment, w^2/4 for order 2, is then about the sphere's r^2/5 when the particle is larger
/// than a cell).
///
/// Why: the divided, centre and porous sphere models give each cell all or nothing of a
/// sample point or particle, so eps_f jumps when a point crosses a face (or a centre enters
/// a sphere) and d(eps_f)/dt, a source of the pressure equation, is a train of impulses. On
/// a uniform mesh the B-spline translates sum to 1 exactly, the sum of the raw weights is
/// V w^-3 h^3 whatever the position, and the weights are B-splines of the position: eps_f is
/// continuous in time (order 1, a piecewise-constant d(eps_f)/dt) or C^1 (order 2, a
/// continuous d(eps_f)/dt). On a graded mesh the normalisation varies with the position but
/// stays continuous inside a region of equal cell size; w jumps where the particle's cell
/// changes size. Near a wall the cells beyond it are missing and their share goes to the
/// cells inside (normalisation), which is still continuous.
///
/// The cells are found by the flood fill of [`FloodFill`] (face neighbours and cyclic faces)
/// over the centres inside the kernel's support; capped at `max_cells_per_particle` as the
/// porous sphere is. On a periodic mesh a cell's weight is the sum over all its periodic
/// images (the centre moved by sums of up to three of the mesh's translations), so a
/// periodic length of fewer than three kernel widths still gives a partition of unity and
/// the weights stay continuous when the particle crosses the periodic plane.
#[derive(Debug, Clone)]
pub struct BSpline {
    /// 1 or 2.
    order: usize,
    /// Cell cap per particle.
    max_cells: usize,
    /// The flood fill over the cells.
    fill: FloodFill,
    /// The periodic image shifts (zero first) and the translations they were built from.
    images: (Vec<[f64; 3]>, Vec<[f64; 3]>),
}

/// The shifts of a cell centre's periodic images: 0 and the distinct sums of up to three of
/// `translations` (both directions of each cyclic pair are in the list).
fn image_shifts(translations: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let scale: f64 = translations
        .iter()
        .map(|t| t.iter().map(|x| x * x).sum::<f64>())
        .fold(0.0, f64::max);
    let mut shifts = vec![[0.0; 3]];
    for _ in 0..3 {
        let mut next = shifts.clone();
        for s in &shifts {
            for t in translations {
                let u = [0, 1, 2].map(|i| s[i] + t[i]);
                let known = next
                    .iter()
                    .any(|v| (0..3).map(|i| (v[i] - u[i]).powi(2)).sum::<f64>() <= 1e-18 * scale);
                if !known {
                    next.push(u);
                }
            }
        }
        shifts = next;
    }
    shifts
}

impl BSpline {
    /// The model of `order` (1 or 2; other values are refused by [`super::new_model`]) with
    /// at most `max_cells` cells per particle.
    pub fn new(order: usize, max_cells: usize) -> Self {
        BSpline {
            order,
            max_cells: max_cells.max(1),
            fill: FloodFill::default(),
            images: (vec![[0.0; 3]], Vec::new()),
        }
    }
}

impl VoidFractionModel for BSpline {
    fn name(&self) -> &'static str {
        "bSpline"
    }

    fn weigh(
        &mut self,
        topo: &MeshTopology,
        _locator: &dyn CellLocator,
        particle: &Particle,
        cell: usize,
        weights: &mut Vec<(usize, f64)>,
    ) -> bool {
        if self.images.1 != topo.translations {
            self.images = (image_shifts(&topo.translations), topo.translations.clone());
        }
        let w = topo.volumes[cell].cbrt().max(particle.radius);
        let p = particle.position;
        let (order, shifts) = (self.order, &self.images.0);
        self.fill.fill(topo, cell, self.max_cells, weights, |c, _| {
            // every image, measured from the unshifted centre (the fill's image is one of them)
            let x = topo.centres[c];
            let k: f64 = shifts
                .iter()
                .map(|s| {
                    (0..3)
                        .map(|i| b_spline(order, (x[i] + s[i] - p[i]) / w))
                        .product::<f64>()
                })
                .sum();
            (k > 0.0).then_some(topo.volumes[c] * k)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_mesh::{unit_cells, BoxMesh, Rng};
    use super::super::{Mapping, VoidFractionModel};
    use super::{b_spline, BSpline};

    /// The kernels: integral 1 (midpoint sum with 1e5 points, to 1e-9), integer translates
    /// summing to 1 at any offset (1e-15), values by hand: tent 0.75 at 0.25; quadratic
    /// 3/4 at 0, 1/2 at 1/2, 1/8 at 1 (0.5 * 0.5^2), 0 at 3/2.
    #[test]
    fn kernels_are_partitions_of_unity() {
        for order in [1, 2] {
            let n = 100_000;
            let integral: f64 = (0..n)
                .map(|k| b_spline(order, -2.0 + 4.0 * (k as f64 + 0.5) / n as f64) * 4.0 / n as f64)
                .sum();
            assert!((integral - 1.0).abs() < 1e-9, "order {order}: {integral}");
            for t in [0.0, 0.13, 0.5, 0.77, 0.999] {
                let sum: f64 = (-3..=3).map(|m| b_spline(order, t - m as f64)).sum();
                assert!((sum - 1.0).abs() < 1e-15, "order {order} at {t}: {sum}");
            }
        }
        assert_eq!(b_spline(1, 0.25), 0.75);
        assert_eq!(b_spline(2, 0.0), 0.75);
        assert_eq!(b_spline(2, 0.5), 0.5);
        assert_eq!(b_spline(2, -1.0), 0.125);
        assert_eq!(b_spline(2, 1.5), 0.0);
    }

    /// On unit cells, a particle smaller than a cell at (4.5 + t, 4.5, 4.5): the weights are
    /// the products of the 1-D kernel values, 8 cells (order 1, t off the centre) or 27
    /// (order 2), without normalisation effects (the translates sum to 1).
    #[test]
    fn weights_are_kernel_products_on_a_uniform_mesh() {
        let (mesh, topo) = unit_cells(9);
        let mut out = Mapping::new();
        for order in [1, 2] {
            let mut model = BSpline::new(order, 1000);
            let p = mesh.particle([4.8, 4.4, 4.5], 0.2);
            model.map(&topo, &mesh, &[p], &mut out);
            let expected = if order == 1 { 4 } else { 27 };
            assert_eq!(out.weights[0].len(), expected, "order {order}");
            for &(c, f) in &out.weights[0] {
                let x = topo.centres[c];
                let k: f64 = (0..3)
                    .map(|i| b_spline(order, x[i] - p.position[i]))
                    .product();
                assert!((f - k).abs() < 1e-15, "order {order}: cell {c} {f} vs {k}");
            }
        }
    }

    /// A mesh of two cells across its periodic x: the other cell's two images (at -1 and +1
    /// cell from a particle at a cell centre) both count, 1/8 + 1/8, so the shares are the
    /// partition of unity's 3/4 and 1/4 (1e-15); and the shares are continuous across the
    /// periodic plane (a particle at x = 1e-9 and at its image 2 - 1e-9 agree to 1e-8).
    #[test]
    fn short_periodic_direction_sums_the_images() {
        let mesh = BoxMesh::uniform([2, 5, 5], [0.0; 3], [2.0, 5.0, 5.0]);
        let topo = mesh.topology().with_periodic(&mesh.periodic_faces(&[0]));
        let mut model = BSpline::new(2, 1000);
        let mut out = Mapping::new();
        let p = mesh.particle([0.5, 2.5, 2.5], 0.2);
        model.map(&topo, &mesh, &[p], &mut out);
        let share = |out: &Mapping, i: usize| -> f64 {
            out.weights[0]
                .iter()
                .filter(|&&(c, _)| c % 2 == i)
                .map(|&(_, f)| f)
                .sum()
        };
        assert!(
            (share(&out, 0) - 0.75).abs() < 1e-15,
            "{:?}",
            out.weights[0]
        );
        assert!((share(&out, 1) - 0.25).abs() < 1e-15);
        let mut other = Mapping::new();
        model.map(
            &topo,
            &mesh,
            &[mesh.particle([1e-9, 2.3, 2.6], 0.2)],
            &mut out,
        );
        model.map(
            &topo,
            &mesh,
            &[mesh.particle([2.0 - 1e-9, 2.3, 2.6], 0.2)],
            &mut other,
        );
        for c in 0..topo.n_cells() {
            let (a, b) = (out.solid_volume[c], other.solid_volume[c]);
            assert!((a - b).abs() < 1e-8 * p.volume(), "cell {c}: {a} vs {b}");
        }
    }

    /// Continuity in time: a particle moved in steps of 1e-4 cell across faces and cell
    /// centres of a graded mesh region of equal cells, and next to a wall: the solid
    /// volume of every cell changes by at most C 1e-4 Vp per step (order 1: the tent's
    /// slope 1 per cell, times 2 for the normalisation near the wall; asserted 4e-4), where
    /// the divided model jumps by a sample's share (1/8 of Vp with 2 samples per diameter).
    /// Order 2: the second difference is also small (C^1: at most 3e-7 per step^2, the
    /// quadratic's curvature 2 per cell^2 times 1e-8, with the same factor).
    #[test]
    fn solid_volume_is_continuous_in_the_position() {
        let mesh = BoxMesh::uniform([6, 6, 6], [0.0; 3], [6.0; 3]);
        let topo = mesh.topology();
        let mut rng = Rng::new(11);
        for order in [1, 2] {
            let mut model = BSpline::new(order, 1000);
            let mut out = Mapping::new();
            for _ in 0..4 {
                let start = [
                    rng.uniform(0.1, 1.0),
                    rng.uniform(2.0, 4.0),
                    rng.uniform(2.0, 4.0),
                ];
                let dir = [1.0, rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)];
                let step = 1e-4;
                let mut prev: Option<Vec<f64>> = None;
                let mut prev_d: Option<Vec<f64>> = None;
                for k in 0..30_000 {
                    let x = [0, 1, 2].map(|i| start[i] + dir[i] * step * k as f64);
                    let p = mesh.particle(x, 0.3);
                    model.map(&topo, &mesh, &[p], &mut out);
                    let vp = p.volume();
                    let s: Vec<f64> = out.solid_volume.iter().map(|v| v / vp).collect();
                    if let Some(q) = &prev {
                        let d: Vec<f64> = s.iter().zip(q).map(|(a, b)| a - b).collect();
                        let worst = d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                        assert!(worst < 4e-4, "order {order} step {k}: jump {worst}");
                        if order == 2 {
                            if let Some(dq) = &prev_d {
                                let dd = d
                                    .iter()
                                    .zip(dq)
                                    .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                                assert!(dd < 3e-7, "order 2 step {k}: second difference {dd}");
                            }
                        }
                        prev_d = Some(d);
                    }
                    prev = Some(s);
                }
            }
        }
    }
}
