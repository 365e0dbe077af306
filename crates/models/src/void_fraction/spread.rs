//! The mapping of the models that spread a particle over several cells (divided, porous
//! sphere, kernel, overlap) in a parallel run, where those cells may lie in several
//! subdomains (docs/parallel.md, "Coupled runs").
//!
//! Every rank holds every particle (the all-to-all exchange), so every rank maps every
//! particle onto its own cells only, and the few numbers that tie a particle's cells
//! together are agreed over the ranks (first of all the particle's position, the size of
//! its cell and the rank holding it, from that rank):
//!
//! - **divided**: each rank locates every sample point in its subdomain (from the
//!   particle's cell on the rank that holds it, as the serial run does; by the octree on
//!   the others); the cells found are gathered from all ranks. A sample found by several
//!   ranks (on a processor face) is taken as the serial locate takes it: in the particle's
//!   cell if that holds it (the serial hint), else in the cell of the lowest rank (the
//!   serial octree returns the lowest cell index that holds it, which is the lowest rank's
//!   for decomposePar's simple and hierarchical methods on a mesh numbered along the
//!   decomposed direction first, as blockMesh's). Every rank then runs the serial rule over
//!   all samples in their order — the cell cap, the count of the samples inside, the share
//!   1 / inside — and keeps the weights of its own cells: the serial weights, bit for bit.
//! - **porous sphere, kernel, overlap** ([`CellWeight`]): each rank fills its cells from
//!   the particle's cell (on the rank that holds it) and from its cells next to the
//!   processor patches that the rule takes (any cell the serial fill reaches across a
//!   processor face is one of them); the raw weights of the cells taken are summed over the
//!   ranks before each rank divides by that total, so the weights differ from the serial
//!   ones by the order of that sum alone (round-off). The serial fill goes on only from
//!   cells taken; the parallel one also takes a piece of the support that reaches a
//!   processor patch without a path of taken cells to the particle's cell (a strongly
//!   non-convex mesh), which a convex support on a valid mesh does not have. The cell cap
//!   is the serial one when no particle reaches it; one that would is refused (the serial
//!   run keeps the first cells in breadth-first order over the whole mesh, which no rank
//!   knows).

use super::flood_fill::{image_shifts, FloodFill};
use super::{
    add_weight, locate_periodic, Around, CellLocator, CellWeight, Mapping, MeshTopology, Particle,
};
use cfdem_text::error::{Error, Result};

/// The file whose keys the refusals name.
const FILE: &str = "constant/couplingProperties";

/// What the mapping needs of the other ranks.
pub trait Ranks {
    /// This rank's number.
    fn rank(&self) -> usize;
    /// Every rank's `local` (the same length on every rank) concatenated in rank order, on
    /// every rank. Collective.
    fn allgather(&self, local: &[f64]) -> Result<Vec<f64>>;
    /// `values` summed element by element over the ranks, the same bits on every rank.
    /// Collective.
    fn sum(&self, values: &mut [f64]) -> Result<()>;
}

/// How a model spreads a particle, as the parallel mapping needs to know it.
#[derive(Debug, Clone, Copy)]
pub enum Spread<'a> {
    /// The divided model: sample points in units of the radius, and the cell cap.
    Samples {
        /// The sample points.
        samples: &'a [[f64; 3]],
        /// Cell cap per particle.
        max_cells: usize,
    },
    /// The models that weigh cells one by one (porous sphere, kernel, overlap): the rule,
    /// and the cell cap.
    Cells {
        /// The weight of a cell.
        rule: &'a dyn CellWeight,
        /// Cell cap per particle.
        max_cells: usize,
    },
}

/// The parallel mapping of one rank, built once.
#[derive(Debug, Clone, Default)]
pub struct SpreadMapper {
    /// The cells next to a processor patch, each once.
    boundary: Vec<usize>,
    /// The box around this rank's cells, if every cell is an axis-aligned box.
    bounds: Option<[[f64; 3]; 2]>,
    /// The periodic image shifts of the cell centres (zero first).
    shifts: Vec<[f64; 3]>,
    /// The flood fill of the cell models.
    fill: FloodFill,
}

impl SpreadMapper {
    /// The mapper of a rank whose subdomain has the cells `boundary` next to its processor
    /// patches.
    pub fn new(topo: &MeshTopology, mut boundary: Vec<usize>) -> Self {
        boundary.sort_unstable();
        boundary.dedup();
        let bounds = topo.boxes.as_ref().map(|b| {
            b.iter().fold(
                [[f64::INFINITY; 3], [f64::NEG_INFINITY; 3]],
                |[lo, hi], [l, h]| {
                    [
                        [0, 1, 2].map(|a| lo[a].min(l[a])),
                        [0, 1, 2].map(|a| hi[a].max(h[a])),
                    ]
                },
            )
        });
        SpreadMapper {
            boundary,
            bounds,
            shifts: image_shifts(&topo.translations),
            fill: FloodFill::default(),
        }
    }

    /// Maps all particles onto this rank's cells into `out` (reset first). `particles` have
    /// their cell on the rank that holds their centre only (`None` elsewhere); `found` says
    /// which particles some rank holds (the others are skipped). Collective.
    #[allow(clippy::too_many_arguments)]
    pub fn map(
        &mut self,
        spread: Spread<'_>,
        topo: &MeshTopology,
        locator: &dyn CellLocator,
        ranks: &dyn Ranks,
        particles: &[Particle],
        found: &[bool],
        out: &mut Mapping,
    ) -> Result<()> {
        out.reset(topo.n_cells(), particles.len());
        out.set_neighbours(topo);
        out.skipped = found.iter().filter(|f| !**f).count();
        let (positions, centre_sizes, owners) = agreed(topo, ranks, particles)?;
        let at = Placed {
            particles,
            positions: &positions,
            centre_sizes: &centre_sizes,
            owners: &owners,
            found,
        };
        match spread {
            Spread::Samples { samples, max_cells } => {
                self.samples(samples, max_cells, topo, locator, ranks, &at, out)?;
            }
            Spread::Cells { rule, max_cells } => {
                self.cells(rule, max_cells, topo, ranks, &at, out)?;
            }
        }
        for (p, w) in particles.iter().zip(&out.weights) {
            let vp = p.volume();
            for &(c, f) in w {
                out.solid_volume[c] += vp * f;
            }
        }
        Ok(())
    }

    /// Whether the box of the sphere at `p` of radius `r` may touch this rank's cells.
    fn may_touch(&self, topo: &MeshTopology, p: [f64; 3], r: f64) -> bool {
        match self.bounds {
            Some([lo, hi]) if topo.translations.is_empty() => {
                (0..3).all(|a| p[a] + r >= lo[a] && p[a] - r <= hi[a])
            }
            _ => true,
        }
    }

    /// The divided model (see the module documentation).
    #[allow(clippy::too_many_arguments)]
    fn samples(
        &mut self,
        samples: &[[f64; 3]],
        max_cells: usize,
        topo: &MeshTopology,
        locator: &dyn CellLocator,
        ranks: &dyn Ranks,
        at: &Placed<'_>,
        out: &mut Mapping,
    ) -> Result<()> {
        let (n, ns) = (at.particles.len(), samples.len());
        let mut local = vec![-1.0; n * ns];
        for (i, cells) in local.chunks_exact_mut(ns.max(1)).enumerate().take(n) {
            let (p, r) = (at.positions[i], at.particles[i].radius);
            if !at.found[i] || !self.may_touch(topo, p, r) {
                continue;
            }
            // the serial run's hint: the particle's cell, on the rank that holds it (a
            // hint decides a point on one of its faces)
            let hint = at.particles[i].cell;
            for (s, cell) in samples.iter().zip(cells.iter_mut()) {
                let q = [0, 1, 2].map(|a| p[a] + r * s[a]);
                if let Some((c, _)) = locate_periodic(locator, &topo.translations, q, hint) {
                    *cell = c as f64;
                }
            }
        }
        let all = ranks.allgather(&local)?;
        let n_ranks = if local.is_empty() {
            1
        } else {
            all.len() / local.len()
        };
        let me = ranks.rank() as u64;
        let mut keys: Vec<(u64, f64)> = Vec::new();
        for i in (0..n).filter(|&i| at.found[i]) {
            keys.clear();
            let mut inside = 0usize;
            let mut capped = false;
            let (owner, own_cell) = at.owners[i];
            for k in 0..ns {
                let found_by = |r: usize| (r, all[r * n * ns + i * ns + k]);
                // a sample found by several ranks (on a processor face) is the serial
                // locate's: the particle's cell (its hint) if that holds it, else the first
                // cell in the octree's order, the lowest index: taken as the lowest rank's
                let in_own = (owner < n_ranks && found_by(owner).1 == own_cell as f64)
                    .then_some((owner, own_cell as f64));
                let Some((r, c)) =
                    in_own.or_else(|| (0..n_ranks).map(found_by).find(|&(_, c)| c >= 0.0))
                else {
                    continue;
                };
                let key = ((r as u64) << 32) | c as u64;
                if keys.len() == max_cells && !keys.iter().any(|&(w, _)| w == key) {
                    capped = true;
                    continue;
                }
                add_weight(&mut keys, key, 1.0);
                inside += 1;
            }
            out.capped += usize::from(capped);
            let weights = &mut out.weights[i];
            if inside == 0 {
                weights.extend(at.particles[i].cell.map(|c| (c, 1.0)));
            } else {
                let share = 1.0 / inside as f64;
                weights.extend(
                    keys.iter()
                        .filter(|&&(key, _)| key >> 32 == me)
                        .map(|&(key, w)| ((key & 0xffff_ffff) as usize, w * share)),
                );
            }
        }
        Ok(())
    }

    /// The porous sphere, kernel and overlap (see the module documentation).
    fn cells(
        &mut self,
        rule: &dyn CellWeight,
        max_cells: usize,
        topo: &MeshTopology,
        ranks: &dyn Ranks,
        at: &Placed<'_>,
        out: &mut Mapping,
    ) -> Result<()> {
        let n = at.particles.len();
        // per particle: the raw weights of the cells taken on this rank, and their count
        let mut sums = vec![0.0; 2 * n];
        let mut seeds = Vec::new();
        let shifts = &self.shifts;
        for i in (0..n).filter(|&i| at.found[i]) {
            let r = at.particles[i].radius;
            let around = Around {
                topo,
                shifts,
                p: at.positions[i],
                r,
                scale: rule.scale(r, at.centre_sizes[i]),
            };
            let weight = |c: usize, x: [f64; 3]| rule.weight(&around, c, x);
            seeds.clear();
            seeds.extend(at.particles[i].cell.map(|c| (c, [0.0; 3])));
            for &b in &self.boundary {
                let x = topo.centres[b];
                let image = |s: &[f64; 3]| [0, 1, 2].map(|d| x[d] + s[d]);
                if let Some(s) = shifts.iter().find(|s| weight(b, image(s)).is_some()) {
                    seeds.push((b, *s));
                }
            }
            if seeds.is_empty() {
                continue;
            }
            let weights = &mut out.weights[i];
            let (_, total) = self.fill.collect(topo, &seeds, usize::MAX, weights, weight);
            sums[2 * i] = total;
            sums[2 * i + 1] = weights.len() as f64;
        }
        ranks.sum(&mut sums)?;
        for i in (0..n).filter(|&i| at.found[i]) {
            let (total, count) = (sums[2 * i], sums[2 * i + 1]);
            let weights = &mut out.weights[i];
            if count > max_cells as f64 {
                return Err(Error::input(
                    FILE,
                    "maxCellsPerParticle",
                    format!(
                        "`-parallel`: a particle spreads over {count} cells, more than \
                         maxCellsPerParticle {max_cells}, and the cap of a parallel run would not \
                         keep the serial run's cells"
                    ),
                    format!(
                        "raise maxCellsPerParticle to at least {count}, or run without -parallel"
                    ),
                ));
            }
            if count == 0.0 {
                weights.clear();
                weights.extend(at.particles[i].cell.map(|c| (c, 1.0)));
            } else {
                weights.iter_mut().for_each(|(_, w)| *w /= total);
            }
        }
        Ok(())
    }
}

/// The particles with their agreed positions and centre-cell sizes, and whether some
/// rank holds them.
struct Placed<'a> {
    particles: &'a [Particle],
    positions: &'a [[f64; 3]],
    centre_sizes: &'a [f64],
    /// The rank holding the particle's centre, and its cell there.
    owners: &'a [(usize, usize)],
    found: &'a [bool],
}

/// Per particle, as the rank holding its centre has them: the position (at its periodic
/// image inside the mesh if it was beyond a cyclic patch; without cyclic patches every
/// rank's own), the size V^(1/3) of its cell (the kernel's width), that rank and the cell's index
/// there. Collective.
#[allow(clippy::type_complexity)]
fn agreed(
    topo: &MeshTopology,
    ranks: &dyn Ranks,
    particles: &[Particle],
) -> Result<(Vec<[f64; 3]>, Vec<f64>, Vec<(usize, usize)>)> {
    let me = ranks.rank() as f64;
    let mut x: Vec<f64> = particles
        .iter()
        .flat_map(|p| match p.cell {
            Some(c) => {
                let x = p.position;
                [x[0], x[1], x[2], topo.sizes[c], me, c as f64]
            }
            None => [0.0; 6],
        })
        .collect();
    ranks.sum(&mut x)?;
    let rows = x.chunks_exact(6);
    let positions = if topo.translations.is_empty() {
        particles.iter().map(|p| p.position).collect()
    } else {
        rows.clone().map(|c| [c[0], c[1], c[2]]).collect()
    };
    let owners = rows
        .clone()
        .map(|c| (c[4] as usize, c[5] as usize))
        .collect();
    Ok((positions, rows.map(|c| c[3]).collect(), owners))
}
