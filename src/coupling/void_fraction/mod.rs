//! Porosity (void fraction) models (voidFractionModel).
//!
//! A model maps each particle's volume onto the fluid cells: it gives every particle a list
//! of (cell, fraction of its volume) pairs summing to 1 and accumulates the solid volume per
//! cell; [`Mapping::void_fraction`] turns that into the fluid fraction eps_f = 1 - solid / V,
//! clipped at eps_min. The models (model.md, "Porosity (void fraction) models"), selected at
//! run time by name with [`new_model`]:
//!
//! | name | file | mapping |
//! |---|---|---|
//! | `centre` | `centre.rs` | the whole volume to the cell holding the centre |
//! | `divided` | `divided.rs` | split over the cells holding a lattice of sample points |
//! | `porousSphere` (`bigParticle`) | `porous_sphere.rs` | spread over the cells whose centres lie in a sphere of diameter a d_p |
//!
//! Every model conserves volume: the solid volume mapped onto the mesh is the sum of the
//! volumes of the particles located in it. Particles whose centre is outside the mesh
//! (`Particle::cell == None`) are skipped and counted in [`Mapping::skipped`].

mod centre;
mod divided;
mod porous_sphere;
#[cfg(test)]
mod test_mesh;

pub use centre::Centre;
pub use divided::Divided;
pub use porous_sphere::PorousSphere;

use std::f64::consts::PI;

/// Cell data of the static mesh that the models need, built once.
#[derive(Debug, Clone)]
pub struct MeshTopology {
    /// Cell centres.
    pub centres: Vec<[f64; 3]>,
    /// Cell volumes.
    pub volumes: Vec<f64>,
    /// CSR offsets: the face neighbours of cell `c` are `adjacency[offsets[c]..offsets[c + 1]]`.
    pub offsets: Vec<usize>,
    /// CSR cell-cell adjacency (across internal faces), ascending per cell.
    pub adjacency: Vec<usize>,
}

impl MeshTopology {
    /// The topology from the cell centres and volumes and OpenFOAM's owner/neighbour lists of
    /// the internal faces (`owner[f]`, `neighbour[f]` are the two cells of internal face `f`;
    /// boundary faces are not passed).
    ///
    /// # Panics
    /// If `centres` and `volumes` differ in length, `owner` and `neighbour` differ in length,
    /// or a face names a cell outside `0..centres.len()`: these arrays come from the mesh,
    /// so any of these is a programming error.
    pub fn new(
        centres: Vec<[f64; 3]>,
        volumes: Vec<f64>,
        owner: &[i32],
        neighbour: &[i32],
    ) -> Self {
        let n = centres.len();
        assert_eq!(volumes.len(), n, "one volume per cell centre");
        assert_eq!(
            owner.len(),
            neighbour.len(),
            "one owner and one neighbour per internal face"
        );
        let cell = |c: i32| -> usize {
            let i = usize::try_from(c).expect("cell index of a face is negative");
            assert!(i < n, "face names cell {i} of a mesh of {n} cells");
            i
        };
        let mut offsets = vec![0usize; n + 1];
        for (&o, &nb) in owner.iter().zip(neighbour) {
            offsets[cell(o) + 1] += 1;
            offsets[cell(nb) + 1] += 1;
        }
        for c in 0..n {
            offsets[c + 1] += offsets[c];
        }
        let mut fill = offsets.clone();
        let mut adjacency = vec![0usize; offsets[n]];
        for (&o, &nb) in owner.iter().zip(neighbour) {
            let (o, nb) = (o as usize, nb as usize);
            adjacency[fill[o]] = nb;
            fill[o] += 1;
            adjacency[fill[nb]] = o;
            fill[nb] += 1;
        }
        for c in 0..n {
            adjacency[offsets[c]..offsets[c + 1]].sort_unstable();
        }
        MeshTopology {
            centres,
            volumes,
            offsets,
            adjacency,
        }
    }

    /// Number of cells.
    pub fn n_cells(&self) -> usize {
        self.centres.len()
    }

    /// The cells sharing an internal face with cell `c`, ascending.
    pub fn neighbours(&self, c: usize) -> &[usize] {
        &self.adjacency[self.offsets[c]..self.offsets[c + 1]]
    }
}

/// Finds the cell holding a point.
pub trait CellLocator {
    /// The cell holding `p`, or `None` outside the mesh. `hint` is a cell at or near `p`
    /// (the particle's own cell) that a walking search may start from; it may be ignored.
    fn find_cell(&self, p: [f64; 3], hint: Option<usize>) -> Option<usize>;
}

/// A particle as the models see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Particle {
    /// Centre.
    pub position: [f64; 3],
    /// Radius.
    pub radius: f64,
    /// The cell holding the centre, `None` outside the mesh.
    pub cell: Option<usize>,
}

impl Particle {
    /// Volume of the sphere, 4/3 pi r^3.
    pub fn volume(&self) -> f64 {
        4.0 / 3.0 * PI * self.radius * self.radius * self.radius
    }
}

/// The result of a mapping: solid volume per cell and each particle's share per cell.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mapping {
    /// Solid volume per cell (the sum over particles of volume times weight).
    pub solid_volume: Vec<f64>,
    /// Per particle: the cells it is mapped to (each once) and the fraction of its volume in
    /// each, summing to 1; empty for a skipped particle.
    pub weights: Vec<Vec<(usize, f64)>>,
    /// Particles skipped because their centre is outside the mesh (`cell == None`).
    pub skipped: usize,
    /// Particles that hit `max_cells_per_particle` (see the model for what it then does).
    pub capped: usize,
}

impl Mapping {
    /// An empty mapping.
    pub fn new() -> Self {
        Self::default()
    }

    /// Clears the mapping for `n_cells` cells and `n_particles` particles, keeping the
    /// allocations.
    pub fn reset(&mut self, n_cells: usize, n_particles: usize) {
        self.solid_volume.clear();
        self.solid_volume.resize(n_cells, 0.0);
        self.weights.resize_with(n_particles, Vec::new);
        self.weights.iter_mut().for_each(Vec::clear);
        self.skipped = 0;
        self.capped = 0;
    }

    /// Total solid volume mapped onto the mesh.
    pub fn total_solid_volume(&self) -> f64 {
        self.solid_volume.iter().sum()
    }

    /// Fluid fraction per cell, eps_f = max(1 - solid / V, eps_min), into `out`; returns the
    /// number of cells clipped at `eps_min`.
    ///
    /// # Panics
    /// If `volumes` or `out` do not have one entry per cell of the mapping.
    pub fn void_fraction(&self, volumes: &[f64], eps_min: f64, out: &mut [f64]) -> usize {
        assert_eq!(
            volumes.len(),
            self.solid_volume.len(),
            "one volume per cell"
        );
        assert_eq!(out.len(), self.solid_volume.len(), "one output per cell");
        let mut clipped = 0;
        for ((e, &s), &v) in out.iter_mut().zip(&self.solid_volume).zip(volumes) {
            let eps = 1.0 - s / v;
            if eps < eps_min {
                clipped += 1;
                *e = eps_min;
            } else {
                *e = eps;
            }
        }
        clipped
    }
}

/// A porosity model: maps particle volumes onto cells.
pub trait VoidFractionModel {
    /// The model's name, as [`new_model`] accepts it.
    fn name(&self) -> &'static str;

    /// The cells of one particle (whose centre is in `cell`) and the fractions of its volume
    /// in them, appended to the empty `weights`: each cell once, fractions summing to 1.
    /// Returns whether the particle hit the model's cell cap.
    fn weigh(
        &mut self,
        topo: &MeshTopology,
        locator: &dyn CellLocator,
        particle: &Particle,
        cell: usize,
        weights: &mut Vec<(usize, f64)>,
    ) -> bool;

    /// Maps all particles into `out` (reset first): weights per particle, solid volume per
    /// cell, skipped and capped counts.
    fn map(
        &mut self,
        topo: &MeshTopology,
        locator: &dyn CellLocator,
        particles: &[Particle],
        out: &mut Mapping,
    ) {
        out.reset(topo.n_cells(), particles.len());
        for (particle, weights) in particles.iter().zip(out.weights.iter_mut()) {
            let Some(cell) = particle.cell else {
                out.skipped += 1;
                continue;
            };
            if self.weigh(topo, locator, particle, cell, weights) {
                out.capped += 1;
            }
            let vp = particle.volume();
            for &(c, w) in weights.iter() {
                out.solid_volume[c] += vp * w;
            }
        }
    }
}

/// Settings of the porosity models (typed; the dictionary is read elsewhere).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VoidFractionProps {
    /// Porous sphere: diameter of the sphere over which a particle is spread, in particle
    /// diameters (`a` of model.md eq 11); >= 1, 1 turns the spreading off.
    pub a: f64,
    /// Divided and porous sphere: the most cells one particle may be mapped to (>= 1).
    pub max_cells_per_particle: usize,
    /// Divided: sample points per particle diameter of the cubic sample lattice (>= 1);
    /// see [`Divided`] for the number of samples.
    pub sub_samples: usize,
}

impl Default for VoidFractionProps {
    /// a = 1, at most 1000 cells per particle (CFDEMcoupling's tutorials), 4 samples per
    /// diameter (32 sample points, close to the 29 of CFDEMcoupling's divided model).
    fn default() -> Self {
        VoidFractionProps {
            a: 1.0,
            max_cells_per_particle: 1000,
            sub_samples: 4,
        }
    }
}

/// The names [`new_model`] accepts.
pub const MODEL_NAMES: &[&str] = &["centre", "divided", "porousSphere", "bigParticle"];

/// Why a porosity model cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VoidFractionError {
    /// No model of that name.
    #[error("unknown void fraction model `{name}`; valid models: {}", MODEL_NAMES.join(", "))]
    UnknownModel {
        /// The name asked for.
        name: String,
    },
    /// A setting out of its range.
    #[error("`{setting}` = {value}: must be {requirement}")]
    BadSetting {
        /// The field of [`VoidFractionProps`].
        setting: &'static str,
        /// Its value.
        value: f64,
        /// The valid range.
        requirement: &'static str,
    },
}

/// The model called `name` (one of [`MODEL_NAMES`]; `bigParticle` is CFDEMcoupling's name of
/// `porousSphere`) with its settings.
pub fn new_model(
    name: &str,
    props: &VoidFractionProps,
) -> Result<Box<dyn VoidFractionModel>, VoidFractionError> {
    let at_least_one = |setting: &'static str, value: f64| {
        if value >= 1.0 {
            Ok(())
        } else {
            Err(VoidFractionError::BadSetting {
                setting,
                value,
                requirement: ">= 1",
            })
        }
    };
    at_least_one(
        "max_cells_per_particle",
        props.max_cells_per_particle as f64,
    )?;
    Ok(match name {
        "centre" => Box::new(Centre),
        "divided" => {
            at_least_one("sub_samples", props.sub_samples as f64)?;
            Box::new(Divided::new(
                props.sub_samples,
                props.max_cells_per_particle,
            ))
        }
        "porousSphere" | "bigParticle" => {
            // Also rejects NaN.
            at_least_one("a", props.a)?;
            Box::new(PorousSphere::new(props.a, props.max_cells_per_particle))
        }
        _ => {
            return Err(VoidFractionError::UnknownModel {
                name: name.to_string(),
            })
        }
    })
}

/// Adds `w` to the weight of cell `c` in `weights`, appending it if absent; returns whether
/// it was appended.
fn add_weight(weights: &mut Vec<(usize, f64)>, c: usize, w: f64) -> bool {
    match weights.iter_mut().find(|(cell, _)| *cell == c) {
        Some((_, sum)) => {
            *sum += w;
            false
        }
        None => {
            weights.push((c, w));
            true
        }
    }
}

#[cfg(test)]
mod tests {
    use super::test_mesh::{BoxMesh, Rng};
    use super::*;

    #[test]
    fn topology_lists_face_neighbours() {
        let mesh = BoxMesh::uniform([3, 4, 5], [0.0; 3], [1.0, 2.0, 3.0]);
        let topo = mesh.topology();
        assert_eq!(topo.n_cells(), 60);
        assert_eq!(topo.neighbours(0), &[1, 3, 12]);
        let inner = mesh.index(1, 1, 1);
        assert_eq!(
            topo.neighbours(inner),
            &[
                inner - 12,
                inner - 3,
                inner - 1,
                inner + 1,
                inner + 3,
                inner + 12
            ]
        );
        for c in 0..topo.n_cells() {
            for &nb in topo.neighbours(c) {
                assert!(
                    topo.neighbours(nb).contains(&c),
                    "adjacency of {c} and {nb} is symmetric"
                );
            }
        }
    }

    #[test]
    fn new_model_by_name_and_settings() {
        let props = VoidFractionProps::default();
        for (name, built) in [
            ("centre", "centre"),
            ("divided", "divided"),
            ("porousSphere", "porousSphere"),
            ("bigParticle", "porousSphere"),
        ] {
            assert_eq!(new_model(name, &props).unwrap().name(), built);
        }
        let err = new_model("centred", &props).err().unwrap();
        assert_eq!(
            err,
            VoidFractionError::UnknownModel {
                name: "centred".into()
            }
        );
        let msg = err.to_string();
        for name in MODEL_NAMES {
            assert!(msg.contains(name), "{msg} lists {name}");
        }
        let bad = |props: VoidFractionProps, name: &str| match new_model(name, &props) {
            Err(VoidFractionError::BadSetting { setting, .. }) => setting,
            _ => "accepted",
        };
        assert_eq!(
            bad(VoidFractionProps { a: 0.5, ..props }, "porousSphere"),
            "a"
        );
        assert_eq!(
            bad(
                VoidFractionProps {
                    a: f64::NAN,
                    ..props
                },
                "bigParticle"
            ),
            "a"
        );
        assert_eq!(
            bad(
                VoidFractionProps {
                    sub_samples: 0,
                    ..props
                },
                "divided"
            ),
            "sub_samples"
        );
        assert_eq!(
            bad(
                VoidFractionProps {
                    max_cells_per_particle: 0,
                    ..props
                },
                "divided"
            ),
            "max_cells_per_particle"
        );
        // A setting of another model does not matter.
        assert_eq!(
            bad(VoidFractionProps { a: 0.5, ..props }, "divided"),
            "accepted"
        );
    }

    #[test]
    fn void_fraction_clips_at_eps_min() {
        let mapping = Mapping {
            solid_volume: vec![0.0, 0.25, 0.7, 2.0],
            ..Mapping::new()
        };
        let mut eps = [0.0; 4];
        let clipped = mapping.void_fraction(&[1.0, 0.5, 1.0, 1.0], 0.35, &mut eps);
        assert_eq!(clipped, 2);
        assert_eq!(eps, [1.0, 0.5, 0.35, 0.35]);
    }

    /// Every model, many random particles (radius 0.1 to 3 cell sizes, some near or across
    /// the walls, some outside) on a graded box mesh: the mapped solid volume equals the
    /// volume of the particles located in the mesh to round-off (1e-12 relative), each
    /// particle's weights name each cell once, are positive and sum to 1 (1e-12), and the
    /// particles outside are counted as skipped.
    #[test]
    fn every_model_conserves_particle_volume() {
        let mesh = BoxMesh::graded([9, 7, 8], [0.0; 3], [1.0, 0.8, 0.9], [1.3, 0.8, 1.1]);
        let topo = mesh.topology();
        let mut rng = Rng::new(0x5eed);
        let h = 0.1;
        let particles: Vec<Particle> = (0..400)
            .map(|_| {
                let position = [0, 1, 2].map(|i| rng.uniform(-0.1, mesh.hi()[i] + 0.1));
                mesh.particle(position, h * rng.uniform(0.1, 3.0))
            })
            .collect();
        let outside = particles.iter().filter(|p| p.cell.is_none()).count();
        assert!(outside > 10 && outside < 200, "{outside} particles outside");
        let located: f64 = particles
            .iter()
            .filter(|p| p.cell.is_some())
            .map(Particle::volume)
            .sum();
        let props = VoidFractionProps {
            a: 3.0,
            ..VoidFractionProps::default()
        };
        let mut out = Mapping::new();
        for name in MODEL_NAMES {
            let mut model = new_model(name, &props).unwrap();
            model.map(&topo, &mesh, &particles, &mut out);
            assert_eq!(out.skipped, outside, "{name}");
            assert_eq!(out.capped, 0, "{name}");
            let total = out.total_solid_volume();
            assert!(
                (total - located).abs() <= 1e-12 * located,
                "{name}: {total} vs {located}"
            );
            for (p, w) in particles.iter().zip(&out.weights) {
                assert_eq!(w.is_empty(), p.cell.is_none(), "{name}");
                if w.is_empty() {
                    continue;
                }
                let sum: f64 = w.iter().map(|&(_, f)| f).sum();
                assert!((sum - 1.0).abs() <= 1e-12, "{name}: weights sum to {sum}");
                assert!(w.iter().all(|&(_, f)| f > 0.0), "{name}");
                let mut cells: Vec<usize> = w.iter().map(|&(c, _)| c).collect();
                cells.sort_unstable();
                cells.dedup();
                assert_eq!(cells.len(), w.len(), "{name}: a cell listed twice");
            }
        }
    }
}
