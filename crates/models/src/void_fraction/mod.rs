//! Porosity (void fraction) models (voidFractionModel).
//!
//! A model maps each particle's volume onto the fluid cells: it gives every particle a list
//! of (cell, fraction of its volume) pairs summing to 1 and accumulates the solid volume per
//! cell; [`Mapping::void_fraction`] turns that into the fluid fraction eps_f = 1 - solid / V,
//! at least eps_min: the solid a cell holds above (1 - eps_min) V is passed to its neighbours
//! with the particles' weights (`keep.rs`), so the solid volume is kept. The models (model.md, "Porosity (void fraction) models"), selected at
//! run time by name with [`new_model`]:
//!
//! | name | file | mapping |
//! |---|---|---|
//! | `centre` | `centre.rs` | the whole volume to the cell holding the centre |
//! | `divided` | `divided.rs` | split over the cells holding a lattice of sample points |
//! | `porousSphere` (`bigParticle`) | `porous_sphere.rs` | spread over the cells whose centres lie in a sphere of diameter a d_p |
//! | `kernel` | `kernel.rs` | spread with kernel weights of the cell centres (continuous in time) |
//!
//! Every model conserves volume: the solid volume mapped onto the mesh is the sum of the
//! volumes of the particles located in it. Particles whose centre is outside the mesh
//! (`Particle::cell == None`) are skipped and counted in [`Mapping::skipped`].
//!
//! Periodic meshes (translational cyclic patches, [`MeshTopology::with_periodic`]): a point
//! beyond a cyclic patch is looked for at its periodic image inside the mesh
//! ([`locate_periodic`]), and the porous sphere spreads across the cyclic faces onto the
//! cells at the other side, measuring distances to their images next to the particle, so a
//! particle on the periodic plane keeps all its volume.

mod boxes;
mod cell_weight;
mod centre;
mod divided;
mod flood_fill;
mod keep;
mod kernel;
mod overlap;
mod porous_sphere;
mod spread;
#[cfg(test)]
mod test_mesh;

pub use boxes::cell_boxes;
pub use cell_weight::{Around, CellWeight};
pub use centre::Centre;
pub use divided::Divided;
pub(crate) use flood_fill::FloodFill;
pub use keep::Neighbourhood;
pub use kernel::{Kernel, KernelShape};
pub use overlap::Overlap;
pub use porous_sphere::PorousSphere;
pub use spread::{Ranks, Spread, SpreadMapper};

use std::f64::consts::PI;

/// Cell data of the static mesh that the models need, built once.
#[derive(Debug, Clone)]
pub struct MeshTopology {
    /// Cell centres.
    pub centres: Vec<[f64; 3]>,
    /// Cell volumes.
    pub volumes: Vec<f64>,
    /// Cell sizes V^(1/3), from `volumes` (the kernel's width, taken once per particle and
    /// mapping: a cube root each time cost 1 % of a dense coupled run).
    pub sizes: Vec<f64>,
    /// CSR offsets: the face neighbours of cell `c` are `adjacency[offsets[c]..offsets[c + 1]]`.
    pub offsets: Vec<usize>,
    /// CSR cell-cell adjacency (across internal faces), ascending per cell.
    pub adjacency: Vec<usize>,
    /// CSR offsets of the periodic links: the links of cell `c` are
    /// `periodic[periodic_offsets[c]..periodic_offsets[c + 1]]` (all empty without cyclic
    /// patches).
    pub periodic_offsets: Vec<usize>,
    /// Periodic links (across cyclic faces): the cell at the other side and the shift that
    /// puts the image of its centre next to this cell (image = centre + shift).
    pub periodic: Vec<(usize, [f64; 3])>,
    /// The translations that map the mesh onto itself (both directions of each cyclic
    /// pair): a point that leaves through one patch of a pair is at `point + translation`
    /// inside the mesh.
    pub translations: Vec<[f64; 3]>,
    /// Each cell's axis-aligned box `[lo, hi]`, where every cell of the mesh is one (see
    /// [`cell_boxes`]); the overlap model needs them.
    pub boxes: Option<Vec<[[f64; 3]; 2]>>,
}

/// A face of a translational cyclic pair seen from one side: `cell` at this side, `across`
/// at the other, and the translation `t` that takes a point leaving the mesh through this
/// side back into it (the face centre at the other side minus the face centre here).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodicFace {
    /// The cell at this side.
    pub cell: usize,
    /// The cell at the other side.
    pub across: usize,
    /// Translation from this side of the pair to the other.
    pub t: [f64; 3],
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
            sizes: volumes.iter().map(|v| v.cbrt()).collect(),
            volumes,
            offsets,
            adjacency,
            periodic_offsets: vec![0; n + 1],
            periodic: Vec::new(),
            translations: Vec::new(),
            boxes: None,
        }
    }

    /// The topology with the cells' boxes (`None`: not a mesh of axis-aligned boxes).
    pub fn with_boxes(mut self, boxes: Option<Vec<[[f64; 3]; 2]>>) -> Self {
        if let Some(b) = &boxes {
            assert_eq!(b.len(), self.n_cells(), "one box per cell");
        }
        self.boxes = boxes;
        self
    }

    /// The topology with the faces of translational cyclic patches, each seen from both
    /// sides (one entry per side): links between the cells on either side and the mesh's
    /// translations.
    ///
    /// # Panics
    /// If a face names a cell outside the mesh.
    pub fn with_periodic(mut self, faces: &[PeriodicFace]) -> Self {
        let n = self.n_cells();
        let mut offsets = vec![0usize; n + 1];
        for f in faces {
            assert!(
                f.cell < n && f.across < n,
                "periodic face names a cell outside the mesh"
            );
            offsets[f.cell + 1] += 1;
        }
        for c in 0..n {
            offsets[c + 1] += offsets[c];
        }
        let mut fill = offsets.clone();
        let mut periodic = vec![(0, [0.0; 3]); offsets[n]];
        for f in faces {
            periodic[fill[f.cell]] = (f.across, f.t.map(|x| -x));
            fill[f.cell] += 1;
        }
        let mut translations: Vec<[f64; 3]> = Vec::new();
        for f in faces {
            let known = translations.iter().any(|t| {
                let d: f64 = (0..3).map(|i| (t[i] - f.t[i]).powi(2)).sum();
                let m: f64 = f.t.iter().map(|x| x * x).sum();
                d <= 1e-12 * m
            });
            if !known {
                translations.push(f.t);
            }
        }
        self.periodic_offsets = offsets;
        self.periodic = periodic;
        self.translations = translations;
        self
    }

    /// Number of cells.
    pub fn n_cells(&self) -> usize {
        self.centres.len()
    }

    /// The cells sharing an internal face with cell `c`, ascending.
    pub fn neighbours(&self, c: usize) -> &[usize] {
        &self.adjacency[self.offsets[c]..self.offsets[c + 1]]
    }

    /// The periodic links of cell `c`: (cell across a cyclic face, shift of its image).
    pub fn periodic_neighbours(&self, c: usize) -> &[(usize, [f64; 3])] {
        &self.periodic[self.periodic_offsets[c]..self.periodic_offsets[c + 1]]
    }
}

/// The cell holding `p`, or, if `p` is outside the mesh, holding its periodic image: `p`
/// moved by one of the mesh's `translations`, or by two of them (a corner of a mesh
/// periodic in two directions). Returns the cell and the point inside (`p` or its image);
/// `None` if neither is in the mesh.
pub fn locate_periodic(
    locator: &dyn CellLocator,
    translations: &[[f64; 3]],
    p: [f64; 3],
    hint: Option<usize>,
) -> Option<(usize, [f64; 3])> {
    let shifted = |t: [f64; 3]| [p[0] + t[0], p[1] + t[1], p[2] + t[2]];
    if let Some(c) = locator.find_cell(p, hint) {
        return Some((c, p));
    }
    for t in translations {
        let q = shifted(*t);
        if let Some(c) = locator.find_cell(q, hint) {
            return Some((c, q));
        }
    }
    for (i, a) in translations.iter().enumerate() {
        for b in &translations[i + 1..] {
            let t = [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
            if t == [0.0; 3] {
                // the two directions of one pair
                continue;
            }
            let q = shifted(t);
            if let Some(c) = locator.find_cell(q, hint) {
                return Some((c, q));
            }
        }
    }
    None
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
    /// A key that stays with the particle from one mapping to the next (the coupling's DEM
    /// id): a model may remember per key what it found, to find it again faster (the
    /// kernel); the result never depends on it.
    pub key: u64,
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
    /// The solid volume [`Mapping::void_fraction`] found no room for (every cell reachable
    /// from a full cell was full) and clipped, m3; 0 when the volume was kept.
    pub dropped_volume: f64,
    /// The mesh's cell neighbours, taken by the models' `map` ([`Mapping::set_neighbours`]):
    /// without them [`Mapping::void_fraction`] drops the excess (a cache, ignored by `==`).
    pub neighbourhood: Neighbourhood,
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
        self.dropped_volume = 0.0;
    }

    /// Takes the cell neighbours of `topo` (compared, copied only when they differ), over
    /// which [`Mapping::void_fraction`] passes on the solid a cell has no room for.
    pub fn set_neighbours(&mut self, topo: &MeshTopology) {
        self.neighbourhood.update(topo);
    }

    /// Total solid volume mapped onto the mesh.
    pub fn total_solid_volume(&self) -> f64 {
        self.solid_volume.iter().sum()
    }

    /// Fluid fraction per cell, eps_f = 1 - solid / V, into `out`; returns the number of
    /// cells whose solid left less than `eps_min` (eps_f < eps_min). Their solid above
    /// (1 - eps_min) V is passed to the neighbouring cells with room, with the particles'
    /// weights (`keep.rs`): `solid_volume` and `weights` change, their total does not, and
    /// these cells get eps_f = eps_min. What finds no room, or every excess if the mapping
    /// has no neighbours ([`Mapping::set_neighbours`]), is clipped: eps_f = eps_min drops it,
    /// [`Mapping::dropped_volume`]. Without such cells nothing changes.
    ///
    /// # Panics
    /// If `volumes` or `out` do not have one entry per cell of the mapping.
    pub fn void_fraction(&mut self, volumes: &[f64], eps_min: f64, out: &mut [f64]) -> usize {
        assert_eq!(
            volumes.len(),
            self.solid_volume.len(),
            "one volume per cell"
        );
        assert_eq!(out.len(), self.solid_volume.len(), "one output per cell");
        let clipped = keep::fluid_fraction(&self.solid_volume, volumes, eps_min, out);
        self.dropped_volume = 0.0;
        if clipped > 0 {
            let full: Vec<usize> = (0..out.len())
                .filter(|&c| 1.0 - self.solid_volume[c] / volumes[c] < eps_min)
                .collect();
            self.dropped_volume = keep::pass_on(
                &self.neighbourhood,
                volumes,
                eps_min,
                &full,
                &mut self.solid_volume,
                &mut self.weights,
            );
            keep::fluid_fraction(&self.solid_volume, volumes, eps_min, out);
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

    /// Called by [`map`](Self::map) before it weighs the particles: a model that remembers
    /// what it found for each particle (the kernel) starts a new mapping.
    fn start_mapping(&mut self) {}

    /// How the model spreads a particle over cells, for the mapping of a parallel run
    /// ([`SpreadMapper`]); `None` for a model that a parallel run cannot map exactly across
    /// subdomains yet (and for `centre`, which needs no spreading).
    fn spread(&self) -> Option<Spread<'_>> {
        None
    }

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
        out.set_neighbours(topo);
        self.start_mapping();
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
    /// Kernel: the 1-D shape.
    pub shape: KernelShape,
}

impl Default for VoidFractionProps {
    /// a = 1, at most 1000 cells per particle (CFDEMcoupling's tutorials), 4 samples per
    /// diameter (32 sample points, close to the 29 of CFDEMcoupling's divided model), the
    /// quadratic kernel (the steadiest pressure of the three shapes under an entering bed,
    /// docs/coupling.md).
    fn default() -> Self {
        VoidFractionProps {
            a: 1.0,
            max_cells_per_particle: 1000,
            sub_samples: 4,
            shape: KernelShape::Quadratic,
        }
    }
}

/// The names [`new_model`] accepts.
pub const MODEL_NAMES: &[&str] = &[
    "centre",
    "divided",
    "porousSphere",
    "bigParticle",
    "kernel",
    "overlap",
];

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
        "kernel" => Box::new(Kernel::new(props.shape, props.max_cells_per_particle)),
        "overlap" => Box::new(Overlap::new(props.max_cells_per_particle)),
        _ => {
            return Err(VoidFractionError::UnknownModel {
                name: name.to_string(),
            })
        }
    })
}

/// Adds `w` to the weight of cell `c` in `weights`, appending it if absent; returns whether
/// it was appended.
fn add_weight<K: PartialEq + Copy>(weights: &mut Vec<(K, f64)>, c: K, w: f64) -> bool {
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
    use super::test_mesh::{assert_sound_weights, BoxMesh, Rng};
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
            ("kernel", "kernel"),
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

    /// A point beyond the periodic ends is found at its image; beyond a corner of a mesh
    /// periodic in x and y, by two translations; beyond a non-periodic side, not at all.
    #[test]
    fn periodic_points_are_located_at_their_images() {
        let mesh = BoxMesh::uniform([4, 3, 2], [0.0; 3], [4.0, 3.0, 2.0]);
        let topo = mesh.topology().with_periodic(&mesh.periodic_faces(&[0, 1]));
        assert_eq!(topo.translations.len(), 4);
        let at = |p: [f64; 3]| locate_periodic(&mesh, &topo.translations, p, None);
        assert_eq!(at([0.5, 0.5, 0.5]), Some((0, [0.5, 0.5, 0.5])));
        assert_eq!(at([-0.5, 0.5, 0.5]), Some((3, [3.5, 0.5, 0.5])));
        assert_eq!(
            at([4.5, 2.5, 1.5]),
            Some((mesh.index(0, 2, 1), [0.5, 2.5, 1.5]))
        );
        assert_eq!(
            at([-0.5, 3.5, 0.5]),
            Some((mesh.index(3, 0, 0), [3.5, 0.5, 0.5]))
        );
        assert_eq!(at([0.5, 0.5, 2.5]), None);
        // links: cell 0 sees cell 3 across x and cell (0, 2, 0) across y, shifted next to it
        let links = topo.periodic_neighbours(0);
        assert!(links.contains(&(3, [-4.0, 0.0, 0.0])), "{links:?}");
        assert!(
            links.contains(&(mesh.index(0, 2, 0), [0.0, -3.0, 0.0])),
            "{links:?}"
        );
        assert!(topo.periodic_neighbours(mesh.index(1, 1, 0)).is_empty());
    }

    /// Every model on a mesh periodic in x: a particle near or across the periodic plane
    /// gets the weights of the same particle moved by whole cells into the middle, with the
    /// cells renumbered by the same move (the periodic plane is invisible), and keeps its
    /// whole volume.
    #[test]
    fn periodic_plane_is_invisible_to_every_model() {
        let (nx, h) = (10, 0.1);
        let mesh = BoxMesh::uniform([nx, 6, 6], [0.0; 3], [1.0, 0.6, 0.6]);
        let topo = mesh.topology().with_periodic(&mesh.periodic_faces(&[0]));
        let props = VoidFractionProps {
            a: 3.0,
            ..VoidFractionProps::default()
        };
        let mut rng = Rng::new(7);
        for name in MODEL_NAMES {
            let mut model = new_model(name, &props).unwrap();
            for _ in 0..40 {
                let r = h * rng.uniform(0.3, 1.2);
                let x = rng.uniform(-0.5, 0.5) * h;
                let (y, z) = (rng.uniform(0.2, 0.4), rng.uniform(0.2, 0.4));
                let (at_plane, cell) = locate_periodic(&mesh, &topo.translations, [x, y, z], None)
                    .map(|(c, p)| (p, Some(c)))
                    .unwrap();
                let near = Particle {
                    position: at_plane,
                    radius: r,
                    cell,
                    key: 0,
                };
                let shift = 5;
                let middle = mesh.particle([x + shift as f64 * h, y, z], r);
                let (mut a, mut b) = (Mapping::new(), Mapping::new());
                model.map(&topo, &mesh, &[near], &mut a);
                model.map(&topo, &mesh, &[middle], &mut b);
                let moved = |c: usize| {
                    let (i, rest) = (c % nx, c - c % nx);
                    rest + (i + shift) % nx
                };
                let mut wa: Vec<(usize, f64)> =
                    a.weights[0].iter().map(|&(c, w)| (moved(c), w)).collect();
                let mut wb = b.weights[0].clone();
                wa.sort_by_key(|&(c, _)| c);
                wb.sort_by_key(|&(c, _)| c);
                assert_eq!(wa.len(), wb.len(), "{name}: {wa:?} vs {wb:?}");
                for ((ca, fa), (cb, fb)) in wa.iter().zip(&wb) {
                    assert_eq!(ca, cb, "{name}");
                    assert!((fa - fb).abs() < 1e-12, "{name}: {fa} vs {fb}");
                }
                let vp = near.volume();
                assert!((a.total_solid_volume() - vp).abs() <= 1e-12 * vp, "{name}");
            }
        }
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
                if !w.is_empty() {
                    assert_sound_weights(name, w);
                }
            }
        }
    }
}
