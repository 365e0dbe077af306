//! Kernel model: a particle's volume spread over the cells around it with the weights of a
//! tensor-product kernel of the cell centres, so that eps_f is a continuous function of the
//! particle positions (with the `smoothStep` and `quadratic` shapes, continuously
//! differentiable).

use super::flood_fill::ImageFill;
use super::{Around, CellLocator, CellWeight, MeshTopology, Particle, Spread, VoidFractionModel};

/// The 1-D shape of the kernel, in units of the width w.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KernelShape {
    /// max(1 - |t|, 0): support 2 cells per direction (8 on a Cartesian mesh); C^0. On a
    /// uniform Cartesian mesh CFDEMcoupling-PFM's trilinearVoidFraction.
    Tent,
    /// 1 - (3 t^2 - 2 |t|^3) for |t| < 1: the same support, C^1 (zero slope at the cell
    /// centres and at the support's ends).
    SmoothStep,
    /// The quadratic cardinal B-spline: support 3 cells per direction (27 cells), C^1.
    Quadratic,
}

impl KernelShape {
    /// The names of `kernelProps/shape`.
    pub const NAMES: &'static [&'static str] = &["tent", "smoothStep", "quadratic"];

    /// The shape called `name` (one of [`Self::NAMES`]).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "tent" => Some(KernelShape::Tent),
            "smoothStep" => Some(KernelShape::SmoothStep),
            "quadratic" => Some(KernelShape::Quadratic),
            _ => None,
        }
    }

    /// The half-width of the support, in widths: the kernel is positive for |t| below it and
    /// 0 beyond.
    fn support(self) -> f64 {
        match self {
            KernelShape::Tent | KernelShape::SmoothStep => 1.0,
            KernelShape::Quadratic => 1.5,
        }
    }

    /// How far the particle's centre may move along any axis with cell `c` sure to keep
    /// weighing something, or nothing (the flood fill's memo, [`ImageFill`]): every periodic
    /// image keeps each coordinate's offset |t| on its side of the support's end, so the
    /// distance to that end in the axis that decides the image, less 1e-9 widths for the
    /// rounding of t (negative: no reuse).
    fn reach(self, at: &Around<'_>, c: usize) -> f64 {
        // in lengths, not widths (no division per cell): the offsets d = |x - p| against the
        // support's end H = h w
        let (x, p, w) = (at.topo.centres[c], at.p, at.scale);
        let end = self.support() * w;
        let mut reach = f64::INFINITY;
        for s in at.shifts {
            let d = [0, 1, 2].map(|i| (x[i] + s[i] - p[i]).abs());
            let image = if d.iter().all(|&d| d < end) {
                // inside: until the nearest end
                d.iter().map(|&d| end - d).fold(f64::INFINITY, f64::min)
            } else {
                // outside: until the farthest coordinate beyond the end comes back
                d.iter()
                    .filter(|&&d| d >= end)
                    .map(|&d| d - end)
                    .fold(0.0, f64::max)
            };
            reach = reach.min(image);
        }
        reach - 1e-9 * w
    }

    /// The kernel at `t` (in widths): integral 1, and its integer translates sum to 1 (a
    /// partition of unity).
    pub fn at(self, t: f64) -> f64 {
        match self {
            KernelShape::Tent => tent(t),
            KernelShape::SmoothStep => smooth_step(t),
            KernelShape::Quadratic => quadratic(t),
        }
    }

    /// The raw weight of cell `c` with the 1-D shape `k`: V_c times the sum over the periodic
    /// images of the product of the three factors.
    fn weigh(at: &Around<'_>, c: usize, k: impl Fn(f64) -> f64) -> Option<f64> {
        // every image, measured from the unshifted centre (the fill's image is one of them)
        let (x, p, w) = (at.topo.centres[c], at.p, at.scale);
        let mut sum = 0.0;
        for s in at.shifts {
            // the product of the three factors in axis order, ended at the first zero: most
            // cells the fill tries lie outside the support (a 5^3 block around the 27 cells
            // of the quadratic), and 0 times the rest is 0 (the weights are those of the full
            // product bit for bit)
            let mut product = 1.0;
            for i in 0..3 {
                product *= k((x[i] + s[i] - p[i]) / w);
                if product == 0.0 {
                    break;
                }
            }
            sum += product;
        }
        (sum > 0.0).then_some(at.topo.volumes[c] * sum)
    }
}

// The shapes, each without a branch on t (both pieces computed, one selected): a grain's
// factors fall on either piece at random, and a mispredicted branch per factor cost more
// than the piece not taken.

/// max(1 - |t|, 0).
fn tent(t: f64) -> f64 {
    (1.0 - t.abs()).max(0.0)
}

/// 1 - (3 t^2 - 2 |t|^3) for |t| < 1, else 0.
fn smooth_step(t: f64) -> f64 {
    let t = t.abs();
    let inside = 1.0 - t * t * (3.0 - 2.0 * t);
    if t < 1.0 {
        inside
    } else {
        0.0
    }
}

/// 3/4 - t^2 for |t| <= 1/2, (3/2 - |t|)^2 / 2 below 3/2, else 0 (NaN: 0, as the ends).
fn quadratic(t: f64) -> f64 {
    let t = t.abs();
    let inner = 0.75 - t * t;
    let u = (1.5 - t).max(0.0);
    let outer = 0.5 * u * u;
    if t <= 0.5 {
        inner
    } else {
        outer
    }
}

/// Kernel mapping (no CFDEMcoupling counterpart except the tent, see [`KernelShape`]).
///
/// Cell c gets the raw weight V_c prod_i K((x_c,i - x_p,i) / w), K the shape, and the
/// weights are divided by their sum, so the volume is conserved on any mesh. The width w is
/// the larger of the particle's cell size V^(1/3) and the particle radius (for a particle
/// larger than a cell the kernel then has about the sphere's second moment: r^2/5 per
/// direction against w^2/4 for the quadratic, w^2/6 for the tent, 2 w^2/15 for the smooth
/// step).
///
/// Why: the divided, centre and porous sphere models give each cell all or nothing of a
/// sample point or particle, so eps_f jumps when a point crosses a face (or a centre enters
/// a sphere) and d(eps_f)/dt, a source of the pressure equation, is a train of impulses. On
/// a uniform mesh the kernel's translates sum to 1 exactly, the sum of the raw weights is
/// V w^-3 h^3 whatever the position, and the weights are the kernel of the position: eps_f
/// is continuous in time (tent: a piecewise-constant d(eps_f)/dt that jumps when a particle
/// crosses a plane of cell centres) or C^1 (smooth step, quadratic: a continuous
/// d(eps_f)/dt). On a graded mesh the normalisation varies with the position but stays
/// continuous inside a region of equal cell size; w jumps where the particle's cell changes
/// size. Near a wall the cells beyond it are missing and their share goes to the cells
/// inside (normalisation), which is still continuous. The price is blur: the quadratic
/// spreads a sharp edge of eps_f (a packed bed's top) over 3 cells, the tent and the smooth
/// step over 2.
///
/// The cells are found by the flood fill of [`FloodFill`] (face neighbours and cyclic faces)
/// over the centres inside the kernel's support; capped at `max_cells_per_particle` as the
/// porous sphere is. On a periodic mesh a cell's weight is the sum over all its periodic
/// images (the centre moved by sums of up to three of the mesh's translations), so a
/// periodic length of fewer than three kernel widths still gives a partition of unity and
/// the weights stay continuous when the particle crosses the periodic plane.
#[derive(Debug, Clone)]
pub struct Kernel {
    /// The 1-D shape.
    shape: KernelShape,
    /// The flood fill over the cells, with the periodic images and the cell cap.
    fill: ImageFill,
}

impl Kernel {
    /// The model of `shape` with at most `max_cells` cells per particle.
    pub fn new(shape: KernelShape, max_cells: usize) -> Self {
        Kernel {
            shape,
            fill: ImageFill::new(max_cells),
        }
    }
}

impl VoidFractionModel for Kernel {
    fn name(&self) -> &'static str {
        "kernel"
    }

    fn start_mapping(&mut self) {
        self.fill.begin();
    }

    fn spread(&self) -> Option<Spread<'_>> {
        Some(Spread::Cells {
            rule: &self.shape,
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
        let shape = self.shape;
        let at = Around::serial(topo, particle, &shape, cell);
        self.fill.fill_again(
            topo,
            particle.key,
            cell,
            (at.p, at.scale),
            weights,
            |c, shifts| shape.weight(&Around { shifts, ..at }, c, topo.centres[c]),
            |c, shifts| shape.reach(&Around { shifts, ..at }, c),
        )
    }
}

impl CellWeight for KernelShape {
    /// The width w: the larger of the cell size V^(1/3) and the radius.
    fn scale(&self, radius: f64, centre_size: f64) -> f64 {
        centre_size.max(radius)
    }

    fn weight(&self, at: &Around<'_>, c: usize, _x: [f64; 3]) -> Option<f64> {
        // the shape chosen once per cell, not once per factor
        match self {
            KernelShape::Tent => Self::weigh(at, c, tent),
            KernelShape::SmoothStep => Self::weigh(at, c, smooth_step),
            KernelShape::Quadratic => Self::weigh(at, c, quadratic),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::flood_fill::image_shifts;
    use super::super::test_mesh::{unit_cells, BoxMesh, Rng};
    use super::super::{Around, CellWeight, Mapping, Particle, VoidFractionModel};
    use super::{Kernel, KernelShape};

    const SHAPES: [KernelShape; 3] = [
        KernelShape::Tent,
        KernelShape::SmoothStep,
        KernelShape::Quadratic,
    ];

    /// The shapes: integral 1 (midpoint sum with 1e5 points, to 1e-9), integer translates
    /// summing to 1 at any offset (1e-15), values by hand: tent 0.75 at 0.25; smooth step
    /// 1 - (3/16 - 2/64) = 0.84375 at 0.25, 1/2 at 1/2; quadratic 3/4 at 0, 1/2 at 1/2, 1/8
    /// at 1 (0.5 * 0.5^2), 0 at 3/2.
    #[test]
    fn shapes_are_partitions_of_unity() {
        for shape in SHAPES {
            let n = 100_000;
            let integral: f64 = (0..n)
                .map(|k| shape.at(-2.0 + 4.0 * (k as f64 + 0.5) / n as f64) * 4.0 / n as f64)
                .sum();
            assert!((integral - 1.0).abs() < 1e-9, "{shape:?}: {integral}");
            for t in [0.0, 0.13, 0.5, 0.77, 0.999] {
                let sum: f64 = (-3..=3).map(|m| shape.at(t - m as f64)).sum();
                assert!((sum - 1.0).abs() < 1e-15, "{shape:?} at {t}: {sum}");
            }
        }
        assert_eq!(KernelShape::Tent.at(0.25), 0.75);
        assert_eq!(KernelShape::SmoothStep.at(0.25), 0.84375);
        assert_eq!(KernelShape::SmoothStep.at(-0.5), 0.5);
        assert_eq!(KernelShape::Quadratic.at(0.0), 0.75);
        assert_eq!(KernelShape::Quadratic.at(0.5), 0.5);
        assert_eq!(KernelShape::Quadratic.at(-1.0), 0.125);
        assert_eq!(KernelShape::Quadratic.at(1.5), 0.0);
        for name in KernelShape::NAMES {
            assert!(KernelShape::from_name(name).is_some(), "{name}");
        }
        assert_eq!(KernelShape::from_name("cubic"), None);
    }

    /// On unit cells, a particle smaller than a cell at (4.8, 4.4, 4.5): the weights are the
    /// products of the 1-D kernel values without normalisation effects (the translates sum
    /// to 1): 4 cells for the tent and the smooth step (z at a cell centre: weight 1 there,
    /// 0 at the neighbours), 27 for the quadratic.
    #[test]
    fn weights_are_kernel_products_on_a_uniform_mesh() {
        let (mesh, topo) = unit_cells(9);
        let mut out = Mapping::new();
        for (shape, cells) in SHAPES.into_iter().zip([4, 4, 27]) {
            let mut model = Kernel::new(shape, 1000);
            let p = mesh.particle([4.8, 4.4, 4.5], 0.2);
            model.map(&topo, &mesh, &[p], &mut out);
            assert_eq!(out.weights[0].len(), cells, "{shape:?}");
            for &(c, f) in &out.weights[0] {
                let x = topo.centres[c];
                let k: f64 = (0..3).map(|i| shape.at(x[i] - p.position[i])).product();
                assert!((f - k).abs() < 1e-15, "{shape:?}: cell {c} {f} vs {k}");
            }
        }
    }

    /// A mesh of two cells across its periodic x, the quadratic: the other cell's two images
    /// (at -1 and +1 cell from a particle at a cell centre) both count, 1/8 + 1/8, so the
    /// shares are the partition of unity's 3/4 and 1/4 (1e-15); and the shares are
    /// continuous across the periodic plane (a particle at x = 1e-9 and at its image
    /// 2 - 1e-9 agree to 1e-8).
    #[test]
    fn short_periodic_direction_sums_the_images() {
        let mesh = BoxMesh::uniform([2, 5, 5], [0.0; 3], [2.0, 5.0, 5.0]);
        let topo = mesh.topology().with_periodic(&mesh.periodic_faces(&[0]));
        let mut model = Kernel::new(KernelShape::Quadratic, 1000);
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
    /// centres, next to a wall and in the middle: the solid volume of every cell changes by
    /// at most C 1e-4 Vp per step (the shapes' slopes are at most 1.5 per cell, times about
    /// 2 for the normalisation near the wall; asserted 4e-4), where the divided model jumps
    /// by a sample's share (1/8 of Vp with 2 samples per diameter). For the C^1 shapes the
    /// second difference is also small (curvature at most 6 per cell^2, times 1e-8 and the
    /// same factors: asserted 3e-7); the tent's kinks give second differences of 2e-4, so
    /// that bound tells C^1 from C^0.
    #[test]
    fn solid_volume_is_continuous_in_the_position() {
        let mesh = BoxMesh::uniform([6, 6, 6], [0.0; 3], [6.0; 3]);
        let topo = mesh.topology();
        let mut rng = Rng::new(11);
        for shape in SHAPES {
            let mut model = Kernel::new(shape, 1000);
            let mut out = Mapping::new();
            let mut kinked = 0.0f64;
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
                        assert!(worst < 4e-4, "{shape:?} step {k}: jump {worst}");
                        if let Some(dq) = &prev_d {
                            let dd = d
                                .iter()
                                .zip(dq)
                                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                            kinked = kinked.max(dd);
                        }
                        prev_d = Some(d);
                    }
                    prev = Some(s);
                }
            }
            if shape == KernelShape::Tent {
                assert!(kinked > 1e-4, "the tent's kinks: {kinked}");
            } else {
                assert!(kinked < 3e-7, "{shape:?}: second difference {kinked}");
            }
        }
    }

    /// The memo of the fills ([`super::super::flood_fill::ImageFill::fill_again`]) changes
    /// nothing: 40 particles random-walking (steps of 0.003 to 0.3 cells, so that some stay
    /// within their reach and some leave it or their cell), their list shuffled and shortened
    /// now and then and their keys large or all alike now and then, on a graded mesh with walls and on a mesh periodic in x and y, mapped by
    /// one model through 300 mappings, give the weights and solid volumes of a fresh model
    /// (no memo) bit for bit; and most fills were reused (the memo works).
    #[test]
    fn remembered_fills_change_nothing() {
        let graded = BoxMesh::graded([7, 6, 5], [0.0; 3], [7.0, 6.0, 5.0], [1.0, 2.0, 0.5]);
        let periodic = BoxMesh::uniform([6, 5, 4], [0.0; 3], [6.0, 5.0, 4.0]);
        let cases = [
            (&graded, graded.topology()),
            (
                &periodic,
                periodic
                    .topology()
                    .with_periodic(&periodic.periodic_faces(&[0, 1])),
            ),
        ];
        let mut rng = Rng::new(5);
        for (mesh, topo) in &cases {
            let hi = mesh.hi();
            for shape in SHAPES {
                let mut model = Kernel::new(shape, 1000);
                let (mut out, mut fresh) = (Mapping::new(), Mapping::new());
                let mut x: Vec<[f64; 3]> = (0..40)
                    .map(|_| [0, 1, 2].map(|i| rng.uniform(0.0, hi[i])))
                    .collect();
                let radii: Vec<f64> = (0..40)
                    .map(|k| if k % 7 == 0 { 0.9 } else { 0.2 })
                    .collect();
                for step in 0..300 {
                    let size = [0.003, 0.03, 0.3][step % 3];
                    for p in x.iter_mut() {
                        for i in 0..3 {
                            p[i] = (p[i] + rng.uniform(-size, size)).clamp(1e-6, hi[i] - 1e-6);
                        }
                    }
                    if step % 50 == 49 {
                        x.swap(0, 17);
                        x.swap(3, 30);
                    }
                    let n = if step % 70 > 60 { 33 } else { 40 };
                    // keys: small and unique (DEM ids: the memo's table), or (now and then)
                    // large (its hash map) or all alike; none changes the result
                    let key = |k: usize| match step % 90 {
                        81.. => 0,
                        71..=80 => (k as u64) << 40,
                        _ => k as u64,
                    };
                    let particles: Vec<_> = (0..n)
                        .map(|k| Particle {
                            key: key(k),
                            ..mesh.particle(x[k], radii[k])
                        })
                        .collect();
                    model.map(topo, *mesh, &particles, &mut out);
                    Kernel::new(shape, 1000).map(topo, *mesh, &particles, &mut fresh);
                    assert_eq!(out, fresh, "{shape:?} step {step}");
                    // and the weights are CellWeight::weight's (no memo, no factor cache),
                    // normalised in the fill's order, bit for bit
                    let shifts = image_shifts(&topo.translations);
                    for (p, w) in particles.iter().zip(&out.weights) {
                        let Some(cell) = p.cell else { continue };
                        let at = Around {
                            shifts: &shifts,
                            ..Around::serial(topo, p, &shape, cell)
                        };
                        let raw: Vec<f64> = w
                            .iter()
                            .map(|&(c, _)| shape.weight(&at, c, topo.centres[c]).unwrap())
                            .collect();
                        let total: f64 = raw.iter().sum();
                        for (&(_, f), r) in w.iter().zip(&raw) {
                            assert_eq!(f.to_bits(), (r / total).to_bits(), "{shape:?} step {step}");
                        }
                    }
                }
                let reused = model.fill.reused();
                assert!(reused > 300 * 40 / 4, "{shape:?}: {reused} fills reused");
            }
        }
    }
}
