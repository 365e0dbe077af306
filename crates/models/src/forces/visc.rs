//! Viscous part of the generalized buoyancy, CFDEMcoupling's `viscForce`.

use super::{CellFields, FluidAtParticle, ForceModel, ParticleForce, ParticleState};

/// Viscous-stress force `F = Vp div(tau)`, `Vp = pi d^3 / 6`, added to `other`: the force the
/// surrounding fluid's viscous stress would exert on the fluid the particle displaces, the
/// companion of [`GradPForce`](super::GradPForce)'s `-Vp grad p` in the generalized buoyancy
/// `Vp (-grad p + div tau)` (Zhou et al., J. Fluid Mech. 661 (2010) 482, model type A).
///
/// `tau = mu (grad U + dev(grad U^T))` is the fluid's viscous stress (the Newtonian
/// `mu (grad U + grad U^T)` where div U = 0) with the laminar (mixture) viscosity mu; `div tau` is [`FluidAtParticle::div_tau`], computed by the shim
/// (`foam_cell_force_densities`) as CFDEMcoupling's `forceSubModel::divTauField` computes it
/// (CFDEMcoupling-PUBLIC and -PFM, `src/lagrangian/cfdemParticle/subModels/forceModel/
/// forceSubModels/forceSubModel/forceSubModel.C`), with the sign of the stress:
/// `div tau = laplacian(mu, U) + div(mu dev(grad(U)^T))`. CFDEM keeps the opposite sign in
/// its field (`divTau = -laplacian(mu, U) - div(mu dev(grad(U)^T))`, OpenFOAM's
/// `divDevRhoReff` sign) and sets `F = -Vs divTau` (`viscForce.C`), the same force. The
/// turbulent stress is not included (CFDEM takes `turbulence().nu()`, the laminar one).
///
/// In a steady, fully developed channel flow (no gravity) `div tau = grad p`, so viscForce is
/// `+Vp dp/dx`, equal and opposite to gradPForce's `-Vp dp/dx`: a neutrally buoyant sphere
/// that moves with such a flow feels no net force from the stress, as its fluid would not.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ViscForce;

impl ForceModel for ViscForce {
    fn name(&self) -> &'static str {
        "viscForce"
    }

    fn is_drag(&self) -> bool {
        false
    }

    fn cell_fields(&self) -> CellFields {
        CellFields {
            div_tau: true,
            surface_tension: false,
        }
    }

    fn add(&self, fluid: &FluidAtParticle, p: &ParticleState, out: &mut ParticleForce) {
        super::add_scaled(&mut out.other, p.volume(), fluid.div_tau);
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{close, water};
    use super::*;

    /// Plane Poiseuille flow between walls 0.01 m apart, u(y) = 4 U_max y (H - y) / H^2 with
    /// U_max = 0.0125 m/s, mu = 0.1 Pa s: mu d2u/dy2 = -8 mu U_max / H^2 = -8 * 0.1 * 0.0125
    /// / 1e-4 = -100 Pa/m = dp/dx. A grain of d = 1 mm (Vp = 5.235987756e-10 m3): F_x = Vp
    /// div(tau)_x = -5.235987756e-8 N, against the flow, equal and opposite to gradPForce's
    /// -Vp dp/dx. d = 2 mm, div tau = (3, -4, 12) Pa/m, Vp = 4.188790205e-9 m3:
    /// F = (1.2566370615e-8, -1.675516082e-8, 5.026548246e-8) N.
    #[test]
    fn visc_hand_computed() {
        let (mut fluid, mut p) = water([0.0; 3]);
        let mu = 0.1;
        let (u_max, h) = (0.0125, 0.01);
        let dpdx = -8.0 * mu * u_max / (h * h);
        assert!(close(dpdx, -100.0, 1e-12));
        fluid.div_tau = [dpdx, 0.0, 0.0];
        fluid.grad_p = [dpdx, 0.0, 0.0];
        let mut out = ParticleForce::default();
        ViscForce.add(&fluid, &p, &mut out);
        assert!(
            close(out.other[0], -5.235987756e-8, 1e-9),
            "{:?}",
            out.other
        );
        assert_eq!(out.other[1..], [0.0, 0.0]);
        assert_eq!((out.drag, out.k), ([0.0; 3], 0.0), "not a drag");
        super::super::GradPForce.add(&fluid, &p, &mut out);
        assert!(
            out.other[0].abs() < 1e-20,
            "balances gradPForce: {:?}",
            out.other
        );

        p.diameter = 0.002;
        fluid.div_tau = [3.0, -4.0, 12.0];
        let mut out = ParticleForce::default();
        ViscForce.add(&fluid, &p, &mut out);
        let expected = [1.2566370615e-8, -1.675516082e-8, 5.026548246e-8];
        for (f, e) in out.other.iter().zip(expected) {
            assert!(close(*f, e, 1e-9), "{:?}", out.other);
        }
    }
}
