//! The cell fields of the fluid solver that some force models need beyond the velocity,
//! the density, the viscosity and the pressure gradient: the divergence of the viscous
//! stress (viscForce) and the surface-tension force density (surfaceTensionForce). They are
//! computed by the OpenFOAM shim (`foam_cell_force_densities` in foam-lib/foam_shim.C) only
//! when a selected model asks for them.

use super::FluidAtParticle;

/// The fluid solver's side of [`CellForceDensities::fill`] (implemented by the solver's
/// `foam::Case`, over the OpenFOAM shim).
pub trait CellFieldSource {
    /// The error of the fluid solver.
    type Error;
    /// The number of cells.
    fn n_cells(&self) -> usize;
    /// Into the buffers given (n_cells values each): `div tau` and the surface-tension force
    /// density at the cells; a buffer not given is not computed.
    fn cell_force_densities(
        &mut self,
        div_tau: Option<&mut [[f64; 3]]>,
        surface_tension: Option<&mut [[f64; 3]]>,
    ) -> Result<(), Self::Error>;
}

/// Which cell fields the selected models need.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CellFields {
    /// `div tau`, [`FluidAtParticle::div_tau`].
    pub div_tau: bool,
    /// The surface-tension force density, [`FluidAtParticle::surface_tension`].
    pub surface_tension: bool,
}

impl CellFields {
    /// The fields either needs.
    pub fn or(self, other: CellFields) -> CellFields {
        CellFields {
            div_tau: self.div_tau || other.div_tau,
            surface_tension: self.surface_tension || other.surface_tension,
        }
    }

    /// Whether any field is needed.
    pub fn any(self) -> bool {
        self.div_tau || self.surface_tension
    }
}

/// The cell values of the fields in [`CellFields`] (empty when not needed).
#[derive(Debug, Default)]
pub struct CellForceDensities {
    need: CellFields,
    div_tau: Vec<[f64; 3]>,
    surface_tension: Vec<[f64; 3]>,
}

impl CellForceDensities {
    /// Fetch the fields `need` asks for from the fluid solver's current state.
    pub fn fill<S: CellFieldSource>(
        &mut self,
        case: &mut S,
        need: CellFields,
    ) -> Result<(), S::Error> {
        self.need = need;
        if !need.any() {
            return Ok(());
        }
        let n = case.n_cells();
        for (wanted, v) in [
            (need.div_tau, &mut self.div_tau),
            (need.surface_tension, &mut self.surface_tension),
        ] {
            v.resize(if wanted { n } else { 0 }, [0.0; 3]);
        }
        case.cell_force_densities(
            need.div_tau.then_some(self.div_tau.as_mut_slice()),
            need.surface_tension
                .then_some(self.surface_tension.as_mut_slice()),
        )
    }

    /// Add the weight `w` of cell `c`'s values to the particle's fluid state `f`.
    pub fn add_weighted(&self, c: usize, w: f64, f: &mut FluidAtParticle) {
        for (on, cells, to) in [
            (self.need.div_tau, &self.div_tau, &mut f.div_tau),
            (
                self.need.surface_tension,
                &self.surface_tension,
                &mut f.surface_tension,
            ),
        ] {
            if on {
                for (t, v) in to.iter_mut().zip(cells[c]) {
                    *t += w * v;
                }
            }
        }
    }
}
