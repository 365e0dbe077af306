//! Surface-tension force, CFDEMcoupling-PFM's `surfaceTensionForce`.

use super::{CellFields, FluidAtParticle, ForceModel, ParticleForce, ParticleState};

/// Surface-tension force `F = Vp f_sigma`, `Vp = pi d^3 / 6`, added to `other`: the
/// particle's volume times the fluid's surface-tension force density at its cell,
/// [`FluidAtParticle::surface_tension`] (N/m3).
///
/// As CFDEMcoupling-PFM defines it (`src/lagrangian/cfdemParticle/subModels/forceModel/
/// surfaceTensionForce/surfaceTensionForce.C`): `F = Vp reconstruct(stf |Sf|)`, where `stf`
/// is the solver's face field `surfaceTensionForce` (cfdemSolverMultiphase:
/// `mixture.surfaceTensionForce()`). Here the shim (`foam_cell_force_densities`) takes
/// interFoam's own, `interpolate(sigma kappa) snGrad(alpha1)` (interfaceProperties), the face
/// force of the momentum equation, and reconstructs it to the cells the same way:
/// `f_sigma = reconstruct(interpolate(sigma kappa) snGrad(alpha1) |Sf|)`, about
/// `sigma kappa grad(alpha1)` (continuum surface force, Brackbill, Kothe & Zemach, J. Comput.
/// Phys. 100 (1992) 335). Zero away from the interface and in single-phase cases.
///
/// Why it goes with gradPForce: across a curved interface at rest the pressure jumps by
/// `sigma kappa`, and `-grad p` there is balanced by `f_sigma`; gradPForce alone would give a
/// grain in the interface cells the capillary pressure gradient without the force that
/// balances it in the fluid. Unlike CFDEM-PFM's default switches (`treatForceDEM false`,
/// which also adds the force to the implicit momentum exchange Ksl through implicitCouple's
/// `|impForces| / |Us - U|`), the force acts on the particles only, as every non-drag force here.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SurfaceTensionForce;

impl ForceModel for SurfaceTensionForce {
    fn name(&self) -> &'static str {
        "surfaceTensionForce"
    }

    fn is_drag(&self) -> bool {
        false
    }

    fn cell_fields(&self) -> CellFields {
        CellFields {
            div_tau: false,
            surface_tension: true,
        }
    }

    fn add(&self, fluid: &FluidAtParticle, p: &ParticleState, out: &mut ParticleForce) {
        super::add_scaled(&mut out.other, p.volume(), fluid.surface_tension);
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{close, water};
    use super::*;

    /// A flat water surface (kappa = 0) gives no force. A drop of radius R = 1 mm (kappa =
    /// 2 / R = 2000 1/m, sigma = 0.07 N/m) whose alpha1 rises from 0 to 1 over one cell of h
    /// = 0.5 mm, pointing along -x: f_sigma = sigma kappa grad(alpha1) = 0.07 * 2000 * (-1 /
    /// 5e-4) = -2.8e5 N/m3. A grain of d = 0.2 mm (Vp = 4.188790205e-12 m3) in that cell:
    /// F_x = -1.1728612574e-6 N.
    #[test]
    fn surface_tension_hand_computed() {
        let (mut fluid, mut p) = water([0.0; 3]);
        p.diameter = 2e-4;
        let mut out = ParticleForce::default();
        SurfaceTensionForce.add(&fluid, &p, &mut out);
        assert_eq!(out.other, [0.0; 3], "no interface, no force");
        let (sigma, kappa, grad_alpha) = (0.07, 2.0 / 1e-3, -1.0 / 5e-4);
        fluid.surface_tension = [sigma * kappa * grad_alpha, 0.0, 0.0];
        assert!(close(fluid.surface_tension[0], -2.8e5, 1e-12));
        SurfaceTensionForce.add(&fluid, &p, &mut out);
        assert!(
            close(out.other[0], -1.1728612574e-6, 1e-9),
            "{:?}",
            out.other
        );
        assert_eq!(out.other[1..], [0.0, 0.0]);
        assert_eq!((out.drag, out.k), ([0.0; 3], 0.0), "not a drag");
    }
}
