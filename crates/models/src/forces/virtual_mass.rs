//! Added (virtual) mass, CFDEMcoupling's `virtualMassForce`.

use super::{FluidAtParticle, ForceModel, ParticleForce, ParticleState};

/// Virtual mass `F = C_add rho_f Vp d(u_f - u_p)/dt`, `Vp = pi d^3 / 6`, added to `other`:
/// the fluid a sphere must accelerate with it (M. R. Maxey & J. J. Riley, Phys. Fluids 26
/// (1983) 883-889; T. R. Auton, J. C. R. Hunt & M. Prud'homme, J. Fluid Mech. 197 (1988)
/// 241-257: `C_add = 1/2` for a sphere).
///
/// `d(u_f - u_p)/dt` is [`FluidAtParticle::ddt_slip`]: the change of the slip seen by the
/// particle since the previous coupling step over the CFD time step, zero at a particle's
/// first step, as in CFDEMcoupling's default (`splitUrelCalculation false`, `useUs false`):
/// the fluid's acceleration is taken along the particle's path, not the fluid's
/// (`Du_f/Dt`), and the force is one coupling step behind. Held constant over the DEM
/// sub-steps, a lagged added mass is stable only while it is smaller than the particle's own
/// mass, `C_add rho_f < rho_p` (couplingProperties refuses nothing here: sand or glass in
/// water has `C_add rho_f / rho_p` of about 0.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VirtualMassForce {
    /// The added-mass coefficient (`Cadd` of virtualMassForceProps), >= 0.
    pub c_add: f64,
}

impl Default for VirtualMassForce {
    /// A sphere: `C_add = 0.5`.
    fn default() -> Self {
        Self { c_add: 0.5 }
    }
}

impl ForceModel for VirtualMassForce {
    fn name(&self) -> &'static str {
        "virtualMassForce"
    }

    fn is_drag(&self) -> bool {
        false
    }

    fn uses_slip_rate(&self) -> bool {
        true
    }

    fn add(&self, fluid: &FluidAtParticle, p: &ParticleState, out: &mut ParticleForce) {
        let m = self.c_add * fluid.rho * p.volume();
        for (f, a) in out.other.iter_mut().zip(fluid.ddt_slip) {
            *f += m * a;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{close, water};
    use super::*;

    /// d = 0.002 m in water: Vp = pi / 6 8e-9 = 4.188790205e-9 m3. A grain accelerating
    /// downward at 2 m/s2 in still water: d(u_f - u_p)/dt = (0, 0, 2), F = 0.5 * 1000 *
    /// 4.188790205e-9 * 2 = 4.188790205e-6 N upward (against the acceleration);
    /// C_add = 1, d(u_f - u_p)/dt = (-1, 0.5, 0): F = (-4.188790205e-6, 2.094395102e-6, 0) N.
    #[test]
    fn virtual_mass_hand_computed() {
        let (mut fluid, mut p) = water([0.0, 0.0, -0.3]);
        p.diameter = 0.002;
        fluid.ddt_slip = [0.0, 0.0, 2.0];
        let mut out = ParticleForce::default();
        VirtualMassForce::default().add(&fluid, &p, &mut out);
        assert_eq!(out.other[..2], [0.0, 0.0]);
        assert!(close(out.other[2], 4.188790205e-6, 1e-9), "{:?}", out.other);
        assert_eq!((out.drag, out.k), ([0.0; 3], 0.0), "not a drag");

        fluid.ddt_slip = [-1.0, 0.5, 0.0];
        let mut out = ParticleForce::default();
        VirtualMassForce { c_add: 1.0 }.add(&fluid, &p, &mut out);
        let expected = [-4.188790205e-6, 2.094395102e-6, 0.0];
        for (f, e) in out.other.iter().zip(expected) {
            assert!((f - e).abs() <= 1e-9 * 1e-5, "{:?}", out.other);
        }
    }
}
