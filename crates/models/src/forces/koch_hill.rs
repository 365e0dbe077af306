//! Koch-Hill drag for dense suspensions and packings, CFDEMcoupling's `KochHillDrag`.

use super::{solid_fraction, DragLaw, FluidAtParticle};
use std::f64::consts::PI;

/// Solid fraction at which [`KochHillDrag`] switches its Stokes-flow term `F0` from the
/// dilute fit to the dense (Carman) one.
pub const SWITCH_PHI: f64 = 0.4;

/// Koch-Hill drag (D. L. Koch & R. J. Hill, *Inertial effects in suspension and porous-media
/// flows*, Annu. Rev. Fluid Mech. 33 (2001) 619-647, eqs 4.1-4.2, with the Reynolds number
/// of the particle diameter as in X. Y. van Buijtenen et al., Chem. Eng. Sci. 66 (2011)
/// 2368-2376, and the per-particle coefficient of S. Benyahia, M. Syamlal & T. J. O'Brien,
/// Powder Technol. 162 (2006) 166-174): `F = K (u_f - u_p)` with, for the solid fraction
/// `phi = 1 - eps` and `Re = eps rho d |u_f - u_p| / mu`,
///
/// - `F0 = (1 + 3 sqrt(phi/2) + (135/64) phi ln(phi) + 16.14 phi) / (1 + 0.681 phi - 8.48 phi^2
///   + 8.16 phi^3)` for `phi < 0.4`, `F0 = 10 phi / eps^3` above;
/// - `F3 = 0.0673 + 0.212 phi + 0.0232 / eps^5`;
/// - `K = 3 pi mu d eps^2 (F0 + F3 Re / 2)`.
///
/// This is the form of CFDEMcoupling's `KochHillDrag` (its `betaP Vs` with model type A).
/// `K` is finite at zero slip (`F0` alone) and Stokes' `3 pi mu d` at `eps = 1`
/// (`phi ln(phi) -> 0`). Needs `0 < eps <= 1`, `d > 0`, `mu > 0`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct KochHillDrag;

impl DragLaw for KochHillDrag {
    const NAME: &'static str = "KochHillDrag";
    // A fit of lattice-Boltzmann drag in random arrays: a law of the averaged velocity.
    const FILTERED_VELOCITY: bool = true;

    fn k(&self, fluid: &FluidAtParticle, d: f64, mag_du: f64) -> f64 {
        let phi = solid_fraction(fluid, d);
        let FluidAtParticle { eps, rho, mu, .. } = *fluid;
        let f0 = if phi < SWITCH_PHI {
            let phi_ln_phi = if phi > 0.0 { phi * phi.ln() } else { 0.0 };
            (1.0 + 3.0 * (phi / 2.0).sqrt() + 135.0 / 64.0 * phi_ln_phi + 16.14 * phi)
                / (1.0 + 0.681 * phi - 8.48 * phi * phi + 8.16 * phi.powi(3))
        } else {
            10.0 * phi / eps.powi(3)
        };
        let f3 = 0.0673 + 0.212 * phi + 0.0232 / eps.powi(5);
        let re = eps * rho * d * mag_du / mu;
        3.0 * PI * mu * d * eps * eps * (f0 + 0.5 * f3 * re)
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{close, drag_on_grain, water_at};
    use super::*;

    /// d = 0.002 m, water (rho 1000, mu 1e-3), slip 0.05 m/s; 3 pi mu d = 1.884955592e-5.
    /// eps = 0.7, phi = 0.3 (dilute F0): Re = 0.7 1000 0.002 0.05 / 1e-3 = 70;
    ///   numerator 1 + 3 sqrt(0.15) + 2.109375 * 0.3 ln 0.3 + 16.14 * 0.3
    ///   = 1 + 1.161895 - 0.761889 + 4.842 = 6.242006;
    ///   denominator 1 + 0.2043 - 0.7632 + 0.22032 = 0.66142; F0 = 9.437280;
    ///   F3 = 0.0673 + 0.0636 + 0.0232 / 0.16807 = 0.268938; F0 + F3 70 / 2 = 18.850101;
    ///   K = 1.884955592e-5 * 0.49 * 18.850101 = 1.741049e-4 kg/s.
    /// eps = 0.5, phi = 0.5 (dense F0): Re = 50, F0 = 10 * 0.5 / 0.125 = 40,
    ///   F3 = 0.0673 + 0.106 + 0.0232 * 32 = 0.9157, F0 + 0.9157 * 25 = 62.8925,
    ///   K = 1.884955592e-5 * 0.25 * 62.8925 = 2.963739e-4 kg/s.
    #[test]
    fn koch_hill_hand_computed() {
        for (eps, k) in [(0.7, 1.741049e-4), (0.5, 2.963739e-4)] {
            let (out_k, f) = drag_on_grain(&KochHillDrag, &water_at(eps, 0.05));
            assert!(close(out_k, k, 1e-6), "eps {eps}: K = {out_k}");
            assert!(close(f, k * 0.05, 1e-6));
        }
    }

    /// A single particle in Stokes flow: eps = 1, zero slip, K = 3 pi mu d.
    #[test]
    fn koch_hill_is_stokes_for_a_single_particle() {
        let k = KochHillDrag.k(&water_at(1.0, 0.0), 0.002, 0.0);
        assert!(close(k, 3.0 * PI * 1e-3 * 0.002, 1e-14), "{k}");
    }
}
