//! Schiller-Naumann single-particle drag, CFDEMcoupling's `SchillerNaumannDrag`.

use super::{DragLaw, FluidAtParticle};
use std::f64::consts::PI;

/// Schiller-Naumann drag of an isolated sphere: `F = K (u_f - u_p)` with
/// `K = (1/8) C_d rho_f pi d^2 |u_f - u_p|`,
/// `C_d = 24/Re (1 + 0.15 Re^0.687)` for `Re <= 1000` and `0.44` above,
/// `Re = rho_f d |u_f - u_p| / mu_f`.
///
/// This is the single-particle law the paper validates against (model.md), as in
/// CFDEMcoupling: there is no void fraction in `Re` and no voidage correction, so `eps` is
/// ignored; use [`DiFeliceDrag`](super::DiFeliceDrag) for particles in a packing. The switch
/// is at `Re = 1000` as model.md states (CFDEM takes `max(0.44, ...)`, which switches at
/// `Re ~ 990`; `C_d` jumps from 0.4383 to 0.44 at the switch).
///
/// `K` is evaluated as `3 pi mu d (1 + 0.15 Re^0.687)` below the switch, so it is finite at
/// zero slip, where it is the Stokes value `3 pi mu d`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SchillerNaumannDrag;

impl DragLaw for SchillerNaumannDrag {
    const NAME: &'static str = "SchillerNaumannDrag";

    fn k(&self, fluid: &FluidAtParticle, d: f64, mag_du: f64) -> f64 {
        let re = fluid.rho * d * mag_du / fluid.mu;
        if re <= 1000.0 {
            3.0 * PI * fluid.mu * d * (1.0 + 0.15 * re.powf(0.687))
        } else {
            0.125 * 0.44 * fluid.rho * PI * d * d * mag_du
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{close, water};
    use super::super::{ForceModel, ParticleForce, ParticleState};
    use super::*;

    fn force(fluid: &FluidAtParticle, p: &ParticleState) -> ParticleForce {
        let mut out = ParticleForce::default();
        SchillerNaumannDrag.add(fluid, p, &mut out);
        out
    }

    /// Water (rho 1000, mu 1e-3), d = 0.001, u_f = (0, 0, 0.1), u_p = (0, 0, -0.1): |du| = 0.2
    /// Re = 1000 * 0.001 * 0.2 / 1e-3 = 200; Re^0.687 = 38.08970482
    /// Cd = 24 / 200 * (1 + 0.15 * 38.08970482) = 0.12 * 6.713455723 = 0.8056146867
    /// K = 0.125 * 0.8056146867 * 1000 * pi * 0.001^2 * 0.2 = 6.327282953e-5 kg/s
    #[test]
    fn schiller_naumann_hand_computed_below_1000() {
        let (mut fluid, mut p) = water([0.0; 3]);
        fluid.u = [0.0, 0.0, 0.1];
        p.v = [0.0, 0.0, -0.1];
        assert!(close(200f64.powf(0.687), 38.08970482, 1e-9));
        let cd = 24.0 / 200.0 * (1.0 + 0.15 * 38.08970482);
        assert!(close(cd, 0.8056146867, 1e-9));
        let k = 0.125 * 0.8056146867 * 1000.0 * PI * 1e-6 * 0.2;
        assert!(close(k, 6.327282953e-5, 1e-9));
        let out = force(&fluid, &p);
        assert!(close(out.k, 6.327282953e-5, 1e-8), "K = {}", out.k);
        assert_eq!(out.drag[..2], [0.0, 0.0]);
        assert!(close(out.drag[2], 6.327282953e-5 * 0.2, 1e-8));
        assert_eq!(out.other, [0.0; 3]);
    }

    /// d = 0.01, u_f = (0.3, 0, 0), u_p = (0, 0.4, 0): du = (0.3, -0.4, 0), |du| = 0.5
    /// Re = 1000 * 0.01 * 0.5 / 1e-3 = 5000 > 1000, Cd = 0.44
    /// K = 0.125 * 0.44 * 1000 * pi * 0.01^2 * 0.5 = 8.639379797e-3 kg/s
    #[test]
    fn schiller_naumann_hand_computed_above_1000() {
        let (mut fluid, mut p) = water([0.0; 3]);
        fluid.u = [0.3, 0.0, 0.0];
        p.v = [0.0, 0.4, 0.0];
        p.diameter = 0.01;
        let out = force(&fluid, &p);
        assert!(close(out.k, 8.639379797e-3, 1e-8), "K = {}", out.k);
        assert!(close(out.drag[0], 8.639379797e-3 * 0.3, 1e-8));
        assert!(close(out.drag[1], -8.639379797e-3 * 0.4, 1e-8));
        // eps does not enter the single-particle law.
        fluid.eps = 0.5;
        assert_eq!(force(&fluid, &p), out);
    }

    /// At zero slip K is the Stokes value 3 pi mu d, and K is continuous there:
    /// K / (3 pi mu d) - 1 = 0.15 Re^0.687 with Re = 1e6 |du| here.
    #[test]
    fn schiller_naumann_finite_and_continuous_at_zero_slip() {
        let (fluid, p) = water([0.0; 3]);
        let stokes = 3.0 * PI * 1e-3 * 1e-3;
        let out = force(&fluid, &p);
        assert_eq!(out.k, stokes);
        assert_eq!(out.drag, [0.0; 3]);
        for du in [1e-14, 1e-12, 1e-10] {
            let k = SchillerNaumannDrag.k(&fluid, p.diameter, du);
            let re = 1e6 * du;
            assert!(close(k, stokes, 0.151 * re.powf(0.687)), "K({du}) = {k}");
        }
    }
}
