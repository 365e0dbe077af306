//! Overlap model: each cell gets the part of the particle's volume that lies inside it, from
//! the sphere's marginal distributions over the cell's box, so that eps_f is a continuously
//! differentiable function of the positions and nothing is spread beyond the particle.

use super::flood_fill::ImageFill;
use super::{Around, CellLocator, CellWeight, MeshTopology, Particle, Spread, VoidFractionModel};

/// The fraction of a sphere's volume (radius 1, centre 0) below the plane `x = u`: 0 below
/// -1, 1 above 1, `(u + 1)^2 (2 - u) / 4` between (the integral of the marginal density
/// `3 (1 - u^2) / 4`). Continuously differentiable: the density is 0 at +-1.
pub fn sphere_cdf(u: f64) -> f64 {
    let u = u.clamp(-1.0, 1.0);
    (u + 1.0) * (u + 1.0) * (2.0 - u) / 4.0
}

/// The weight of the box `[lo, hi]` for a sphere of radius `r` at `p`: the product over the
/// axes of the sphere's volume fraction between the box's planes.
pub fn box_weight(lo: [f64; 3], hi: [f64; 3], p: [f64; 3], r: f64) -> f64 {
    (0..3)
        .map(|a| sphere_cdf((hi[a] - p[a]) / r) - sphere_cdf((lo[a] - p[a]) / r))
        .product()
}

/// Overlap mapping (CFDEMcoupling has no counterpart; its `divided` model approximates the
/// same overlap with 29 sample points).
///
/// Cell c, an axis-aligned box `[lo, hi]` (blockMesh meshes, graded or not), gets
/// `prod_a (F((hi_a - x_a) / r) - F((lo_a - x_a) / r))`, F the fraction of a sphere's volume
/// below a plane ([`sphere_cdf`]). These weights sum to 1 over any mesh of boxes that covers
/// the sphere (the product of three partitions of unity), so no normalisation is needed away
/// from walls; near a wall the part beyond it goes to the cells inside (the weights are
/// divided by their sum). The weight of a cell cut by one plane (a sphere across a face) is
/// the exact overlap volume; across an edge or a corner it is the product of the marginals,
/// which differs from the exact overlap across an edge by at most 0.94 % of the particle's
/// volume (with both planes r/2 from the centre; unit test): a sphere's volume is not a
/// product of its marginals.
///
/// Why: eps_f is then C^1 in time (F has zero slope at +-1), like the `kernel` model's, but
/// the particle's volume stays within its own sphere's bounding box: a packed bed's edge is
/// as sharp as the grains make it, where the kernel blurs it over 2-3 cells. Compared with
/// `divided`, whose sample points jump from cell to cell, the volume crosses a face
/// gradually, over the time the particle takes to move one diameter.
///
/// Requires a mesh of axis-aligned boxes ([`MeshTopology::boxes`]; refused otherwise when the
/// couplingProperties are read). Periodic images are summed as in the kernel model.
#[derive(Debug, Clone)]
pub struct Overlap {
    /// The flood fill over the cells, with the periodic images and the cell cap.
    fill: ImageFill,
}

impl Overlap {
    /// The model with at most `max_cells` cells per particle.
    pub fn new(max_cells: usize) -> Self {
        Overlap {
            fill: ImageFill::new(max_cells),
        }
    }
}

impl VoidFractionModel for Overlap {
    fn name(&self) -> &'static str {
        "overlap"
    }

    fn spread(&self) -> Option<Spread<'_>> {
        Some(Spread::Cells {
            rule: &Boxes,
            max_cells: self.fill.max_cells(),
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
        if topo.boxes.is_none() {
            // refused when the couplingProperties are read; a mesh without boxes (a unit
            // test's) keeps the particle in its cell
            weights.push((cell, 1.0));
            return false;
        }
        let at = Around::serial(topo, particle, &Boxes, cell);
        self.fill.fill(topo, cell, weights, |c, shifts| {
            Boxes.weight(&Around { shifts, ..at }, c, topo.centres[c])
        })
    }
}

/// The overlap model's rule: a cell's box weighs the sphere's part inside it (summed over
/// its periodic images); nothing on a mesh without boxes.
#[derive(Debug, Clone, Copy)]
struct Boxes;

impl CellWeight for Boxes {
    /// The radius.
    fn scale(&self, radius: f64, _centre_size: f64) -> f64 {
        radius
    }

    fn weight(&self, at: &Around<'_>, c: usize, _x: [f64; 3]) -> Option<f64> {
        let [lo, hi] = at.topo.boxes.as_deref()?[c];
        let w: f64 = at
            .shifts
            .iter()
            .map(|s| {
                box_weight(
                    [0, 1, 2].map(|a| lo[a] + s[a]),
                    [0, 1, 2].map(|a| hi[a] + s[a]),
                    at.p,
                    at.scale,
                )
            })
            .sum();
        (w > 0.0).then_some(w)
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_mesh::{unit_cells, BoxMesh, Rng};
    use super::super::{Mapping, VoidFractionModel};
    use super::*;

    /// F by hand: 0, 1/2, 1 at -1, 0, 1; 5/32 above 1/2 ((1.5^2 x 1.5) / 4 = 0.84375 below);
    /// clamped outside; slope 3/4 (1 - u^2) by central differences and 0 at the ends.
    #[test]
    fn sphere_cdf_by_hand() {
        assert_eq!(sphere_cdf(-1.0), 0.0);
        assert_eq!(sphere_cdf(0.0), 0.5);
        assert_eq!(sphere_cdf(1.0), 1.0);
        assert_eq!(sphere_cdf(0.5), 0.84375);
        assert_eq!(sphere_cdf(-3.0), 0.0);
        assert_eq!(sphere_cdf(7.0), 1.0);
        for u in [-0.9, -0.3, 0.2, 0.8] {
            let h = 1e-6;
            let slope = (sphere_cdf(u + h) - sphere_cdf(u - h)) / (2.0 * h);
            assert!((slope - 0.75 * (1.0 - u * u)).abs() < 1e-8, "{u}: {slope}");
        }
        let h = 1e-6;
        assert!((sphere_cdf(1.0) - sphere_cdf(1.0 - h)) / h < 1e-5);
    }

    /// The exact volume of a unit sphere in the quadrant x > a, y > b (midpoint rule on a
    /// 2000^2 grid of the disk sections), against the product of the marginals: they agree
    /// to 0.95 % of the sphere's volume at every edge position tried, the worst at a = b =
    /// -1/2 (0.94 % on a 21^2 grid of (a, b) with scipy's dblquad; exact at the centre).
    #[test]
    fn product_is_close_to_the_exact_overlap() {
        let n = 2000;
        let vol = 4.0 / 3.0 * std::f64::consts::PI;
        let mut worst: f64 = 0.0;
        for (a, b) in [
            (0.0, 0.0),
            (0.3, 0.3),
            (0.5, 0.5),
            (-0.4, 0.6),
            (0.7, 0.1),
            (-0.5, -0.5),
        ] {
            let mut exact = 0.0;
            let h = 2.0 / n as f64;
            for i in 0..n {
                let x = -1.0 + (i as f64 + 0.5) * h;
                if x <= a {
                    continue;
                }
                for j in 0..n {
                    let y = -1.0 + (j as f64 + 0.5) * h;
                    let s = 1.0 - x * x - y * y;
                    if y > b && s > 0.0 {
                        exact += 2.0 * s.sqrt() * h * h;
                    }
                }
            }
            let product = (1.0 - sphere_cdf(a)) * (1.0 - sphere_cdf(b));
            worst = worst.max((product - exact / vol).abs());
        }
        assert!(worst < 0.0095 && worst > 0.009, "{worst}");
    }

    /// Random spheres inside a graded box mesh: the weights sum to 1 before the normalisation
    /// (1e-14), each cell's weight is the product by hand, and only cells that overlap the
    /// sphere's bounding box are taken.
    #[test]
    fn weights_partition_the_sphere_on_a_graded_mesh() {
        let mesh = BoxMesh::graded([7, 6, 5], [0.0; 3], [1.0, 1.2, 0.9], [3.0, 0.5, 1.0]);
        let topo = mesh.topology().with_boxes(mesh.boxes());
        let mut model = Overlap::new(1000);
        let mut out = Mapping::new();
        let mut rng = Rng::new(11);
        for _ in 0..200 {
            let r = rng.uniform(0.02, 0.3);
            let p = [
                rng.uniform(r, 1.0 - r),
                rng.uniform(r, 1.2 - r),
                rng.uniform(r, 0.9 - r),
            ];
            model.map(&topo, &mesh, &[mesh.particle(p, r)], &mut out);
            let mut raw = 0.0;
            for &(c, w) in &out.weights[0] {
                let [lo, hi] = topo.boxes.as_ref().unwrap()[c];
                let by_hand = box_weight(lo, hi, p, r);
                raw += by_hand;
                assert!((w - by_hand).abs() < 1e-14, "{w} vs {by_hand}");
                assert!((0..3).all(|a| lo[a] < p[a] + r && hi[a] > p[a] - r));
            }
            assert!((raw - 1.0).abs() < 1e-14, "{raw}");
        }
    }

    /// A sphere moving across a face: its weight in the cell it leaves is continuous with a
    /// continuous slope (second differences of order step^2), unlike the divided model's jumps.
    #[test]
    fn weights_are_smooth_in_time() {
        let (mesh, topo0) = unit_cells(6);
        let topo = topo0.with_boxes(mesh.boxes());
        let mut model = Overlap::new(1000);
        let mut out = Mapping::new();
        let step = 1e-3;
        let share = |model: &mut Overlap, out: &mut Mapping, x: f64| -> f64 {
            let p = mesh.particle([x, 2.5, 2.5], 0.4);
            model.map(&topo, &mesh, &[p], out);
            let c = mesh.find_cell([2.5, 2.5, 2.5], None).unwrap();
            out.weights[0]
                .iter()
                .filter(|w| w.0 == c)
                .map(|w| w.1)
                .sum()
        };
        let mut worst: f64 = 0.0;
        let mut x = 2.5;
        while x < 3.5 {
            let (a, b, c) = (
                share(&mut model, &mut out, x - step),
                share(&mut model, &mut out, x),
                share(&mut model, &mut out, x + step),
            );
            worst = worst.max((a - 2.0 * b + c).abs());
            x += 0.0173;
        }
        // |F''| <= 1.5 / r^2 over a sphere of radius 0.4: second differences <= 1e-5
        assert!(worst < 1e-5, "{worst}");
    }

    /// Two cells across a periodic x: the share of each follows the marginals with the image
    /// counted, and the shares are continuous across the periodic plane.
    #[test]
    fn periodic_images_are_summed() {
        let mesh = BoxMesh::uniform([2, 5, 5], [0.0; 3], [2.0, 5.0, 5.0]);
        let topo = mesh
            .topology()
            .with_periodic(&mesh.periodic_faces(&[0]))
            .with_boxes(mesh.boxes());
        let mut model = Overlap::new(1000);
        let mut out = Mapping::new();
        let share = |out: &Mapping, i: usize| -> f64 {
            out.weights[0]
                .iter()
                .filter(|&&(c, _)| c % 2 == i)
                .map(|&(_, f)| f)
                .sum()
        };
        model.map(
            &topo,
            &mesh,
            &[mesh.particle([1e-9, 2.5, 2.5], 0.4)],
            &mut out,
        );
        let a = share(&out, 0);
        model.map(
            &topo,
            &mesh,
            &[mesh.particle([2.0 - 1e-9, 2.5, 2.5], 0.4)],
            &mut out,
        );
        let b = share(&out, 0);
        assert!((a - 0.5).abs() < 1e-8 && (a - b).abs() < 1e-8, "{a} {b}");
    }
}
