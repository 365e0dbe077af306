//! Beetstra-van der Hoef-Kuipers drag for monodisperse arrays, CFDEMcoupling's
//! `BeetstraDrag`.

use super::{solid_fraction, DragLaw, FluidAtParticle};
use std::f64::consts::PI;

/// Beetstra drag (R. Beetstra, M. A. van der Hoef & J. A. M. Kuipers, *Drag force of
/// intermediate Reynolds number flow past mono- and bidisperse arrays of spheres*, AIChE J.
/// 53 (2007) 489-501, eq 15 for one particle size): `F = K (u_f - u_p)` with
/// `phi = 1 - eps`, `Re = eps rho d |u_f - u_p| / mu` and
///
/// ```text
/// F(eps, Re) = 10 phi / eps^2 + eps^2 (1 + 1.5 sqrt(phi))
///            + 0.413 Re / (24 eps^2) (1/eps + 3 eps phi + 8.4 Re^-0.343)
///                                    / (1 + 10^(3 phi) Re^(-(1 + 4 phi)/2)),
/// K = 3 pi mu d eps F(eps, Re).
/// ```
///
/// This is CFDEMcoupling-PFM's `BeetstraDrag` without its coarse-graining and filtered-drag
/// corrections (`useFilteredDragModel`, `scale`), which are refused in couplingProperties.
/// The inertial term is evaluated multiplied through by `Re^((1 + 4 phi)/2)`, so `K` is
/// finite at zero slip; at `eps = 1` and zero slip it is Stokes' `3 pi mu d`.
/// Needs `0 < eps <= 1`, `d > 0`, `mu > 0`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct BeetstraDrag;

impl DragLaw for BeetstraDrag {
    const NAME: &'static str = "BeetstraDrag";
    // A fit of lattice-Boltzmann drag in random arrays: a law of the averaged velocity.
    const FILTERED_VELOCITY: bool = true;

    fn k(&self, fluid: &FluidAtParticle, d: f64, mag_du: f64) -> f64 {
        let phi = solid_fraction(fluid, d);
        let FluidAtParticle { eps, rho, mu, .. } = *fluid;
        let re = eps * rho * d * mag_du / mu;
        let a = 0.5 * (1.0 + 4.0 * phi);
        // Re (1/eps + 3 eps phi + 8.4 Re^-0.343) / (1 + 10^(3 phi) Re^-a), times Re^a / Re^a
        let inertial = if re > 0.0 {
            (re.powf(1.0 + a) * (1.0 / eps + 3.0 * eps * phi) + 8.4 * re.powf(1.0 - 0.343 + a))
                / (re.powf(a) + 10f64.powf(3.0 * phi))
        } else {
            0.0
        };
        let f = 10.0 * phi / (eps * eps)
            + eps * eps * (1.0 + 1.5 * phi.sqrt())
            + 0.413 / (24.0 * eps * eps) * inertial;
        3.0 * PI * mu * d * eps * f
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{close, drag_on_grain, water_at};
    use super::*;

    fn fluid(eps: f64) -> FluidAtParticle {
        water_at(eps, 0.0)
    }

    /// d = 0.002 m, water (rho 1000, mu 1e-3); 3 pi mu d = 1.884955592e-5.
    /// eps = 0.6, phi = 0.4, slip 0.05 m/s: Re = 0.6 1000 0.002 0.05 / 1e-3 = 60;
    ///   10 phi / eps^2 = 11.111111; eps^2 (1 + 1.5 sqrt 0.4) = 0.36 * 1.948683 = 0.701526;
    ///   60^-0.343 = 0.245524, 10^1.2 = 15.848932, 60^-1.3 = 0.00487982;
    ///   0.413 * 60 / 8.64 * (1.666667 + 0.72 + 2.062402) / (1 + 0.0773392) = 11.844152;
    ///   F = 23.656789, K = 1.884955592e-5 * 0.6 * 23.656789 = 2.675520e-4 kg/s.
    /// eps = 1, slip 0.1 m/s: Re = 200, 200^-0.343 = 0.162460, 200^-0.5 = 0.0707107;
    ///   F = 1 + 0.413 * 200 / 24 * (1 + 1.364665) / 1.0707107 = 8.600922,
    ///   K = 1.884955592e-5 * 8.600922 = 1.621236e-4 kg/s.
    #[test]
    fn beetstra_hand_computed() {
        for (eps, du, k) in [(0.6, 0.05, 2.675520e-4), (1.0, 0.1, 1.621236e-4)] {
            let (out_k, f) = drag_on_grain(&BeetstraDrag, &water_at(eps, du));
            assert!(close(out_k, k, 1e-6), "eps {eps}: K = {out_k}");
            assert!(close(f, k * du, 1e-6));
        }
    }

    /// Zero slip: the Stokes-flow terms alone, finite (Stokes' value at eps = 1), and K is
    /// continuous there.
    #[test]
    fn beetstra_finite_at_zero_slip() {
        let stokes = 3.0 * PI * 1e-3 * 0.002;
        assert!(close(
            BeetstraDrag.k(&fluid(1.0), 0.002, 0.0),
            stokes,
            1e-14
        ));
        let k0 = BeetstraDrag.k(&fluid(0.6), 0.002, 0.0);
        assert!(
            close(k0, stokes * 0.6 * (11.111111111 + 0.701525987), 1e-9),
            "{k0}"
        );
        let k = BeetstraDrag.k(&fluid(0.6), 0.002, 1e-12);
        assert!(close(k, k0, 1e-9), "{k} vs {k0}");
    }
}
