//! The fluid's force densities at the cells for the force models viscForce and
//! surfaceTensionForce (`foam_cell_force_densities` of foam-lib/foam_shim.C).

use super::{check, sh, Case, Result};

impl Case {
    /// Into the buffers given (n_cells values each): `div_tau`, the divergence of the viscous
    /// stress `laplacian(mu, U) + div(mu dev(grad(U)^T))` (Pa/m), and `surface_tension`,
    /// interFoam's surface-tension force density reconstructed at the cells (N/m3; zero in a
    /// single-phase case). A buffer not given is not computed.
    pub fn cell_force_densities(
        &mut self,
        div_tau: Option<&mut [[f64; 3]]>,
        surface_tension: Option<&mut [[f64; 3]]>,
    ) -> Result<()> {
        let n = self.mesh.n_cells;
        let ptr = |b: Option<&mut [[f64; 3]]>| match b {
            Some(b) => {
                assert_eq!(b.len(), n, "buffers of n_cells");
                b.as_mut_ptr() as *mut f64
            }
            None => std::ptr::null_mut(),
        };
        let (t, s) = (ptr(div_tau), ptr(surface_tension));
        // SAFETY: each pointer is null or a buffer of 3 * n_cells values that outlives the call.
        check(unsafe { sh().foam_cell_force_densities(self.ptr(), t, s) })
    }
}

impl crate::coupling::forces::CellFieldSource for Case {
    type Error = super::FoamError;

    fn n_cells(&self) -> usize {
        self.mesh().n_cells
    }

    fn cell_force_densities(
        &mut self,
        div_tau: Option<&mut [[f64; 3]]>,
        surface_tension: Option<&mut [[f64; 3]]>,
    ) -> Result<()> {
        Case::cell_force_densities(self, div_tau, surface_tension)
    }
}
