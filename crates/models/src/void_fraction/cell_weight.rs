//! The rule of the models that weigh the cells around a particle one by one (porous
//! sphere, kernel, overlap), shared by their serial flood fill and the mapping across
//! subdomains of a parallel run (spread.rs).

use super::{MeshTopology, Particle};

/// A particle as a [`CellWeight`] sees it, with the mesh.
#[derive(Debug, Clone, Copy)]
pub struct Around<'a> {
    /// The mesh.
    pub topo: &'a MeshTopology,
    /// All periodic image shifts of the cell centres (zero first; empty for the porous
    /// sphere, which measures from the image the fill reached).
    pub shifts: &'a [[f64; 3]],
    /// Centre.
    pub p: [f64; 3],
    /// Radius.
    pub r: f64,
    /// The model's scale ([`CellWeight::scale`]).
    pub scale: f64,
}

impl<'a> Around<'a> {
    /// `particle` in the serial fill of `rule`, its centre in `cell`.
    pub fn serial(
        topo: &'a MeshTopology,
        particle: &Particle,
        rule: &dyn CellWeight,
        cell: usize,
    ) -> Self {
        Around {
            topo,
            shifts: &[],
            p: particle.position,
            r: particle.radius,
            scale: rule.scale(particle.radius, topo.sizes[cell]),
        }
    }
}

/// The rule of a model that weighs the cells around a particle one by one (porous sphere,
/// kernel, overlap): used by its serial flood fill and by the mapping across subdomains
/// ([`SpreadMapper`]) alike.
pub trait CellWeight: std::fmt::Debug {
    /// The particle's scale from its radius and the size V^(1/3) of the cell of its centre
    /// ([`MeshTopology::sizes`]).
    fn scale(&self, radius: f64, centre_size: f64) -> f64;

    /// The raw weight of cell `c` for the particle `at`, `None` outside the model's reach:
    /// `x` is c's centre or its image next to the particle as the fill reached it.
    fn weight(&self, at: &Around<'_>, c: usize, x: [f64; 3]) -> Option<f64>;
}
