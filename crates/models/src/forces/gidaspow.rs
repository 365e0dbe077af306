//! Gidaspow drag (Ergun in a dense packing, Wen & Yu in a dilute one), CFDEMcoupling's
//! `GidaspowDrag`.

use super::{DragLaw, FluidAtParticle};
use std::f64::consts::PI;

/// The void fraction at which [`GidaspowDrag`] switches from Ergun to Wen & Yu (CFDEM's
/// fixed value).
pub const SWITCH_EPS: f64 = 0.8;

/// Gidaspow drag (D. Gidaspow, *Multiphase Flow and Fluidization*, Academic Press 1994,
/// eqs 5.57-5.58; the form of CFDEMcoupling-PUBLIC's `GidaspowDrag.C`): `F = phi K (u_f - u_p)`
/// with, for a particle of volume `Vp = pi d^3 / 6` and the interstitial slip `|u_f - u_p|`,
/// - `eps < 0.8` (Ergun 1952): `K = Vp (150 (1 - eps) mu / (eps d^2) + 1.75 rho |u_f - u_p| / d)`;
/// - `eps >= 0.8` (Wen & Yu 1966): `K = 3 pi mu d (1 + 0.15 Re^0.687) eps^(-2.65)`,
///   `Re = eps rho d |u_f - u_p| / mu` (this is CFDEM's `0.75 C_d rho eps |du| Vp / d
///   eps^(-2.65)` with `C_d = 24/Re (1 + 0.15 Re^0.687)`, no switch to 0.44).
///
/// Why it gives Ergun's pressure drop: in a fixed bed of `n = (1 - eps) / Vp` particles per
/// unit volume, the fluid equation (`-eps grad p - Ksl (u - u_p)`, `Ksl = n K`) balances
/// `-dp/dz = n K u / eps` with the interstitial `u = U_s / eps`, which is
/// `150 mu (1 - eps)^2 U_s / (eps^3 d^2) + 1.75 rho (1 - eps) U_s^2 / (eps^3 d)`: Ergun's
/// equation at the superficial velocity `U_s`. The law jumps at `eps = 0.8` (as in CFDEM);
/// `K` is finite at zero slip. Needs `eps > 0`, `d > 0`, `mu > 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GidaspowDrag {
    /// CFDEM's `phi`: a factor on the drag (1 unless a correction is wanted), > 0.
    pub phi: f64,
}

impl Default for GidaspowDrag {
    fn default() -> Self {
        Self { phi: 1.0 }
    }
}

impl DragLaw for GidaspowDrag {
    const NAME: &'static str = "GidaspowDrag";
    // Ergun's bed law and Wen & Yu's hindered settling are correlations of the averaged
    // (superficial) fluid velocity of a suspension: no undisturbed-velocity correction.
    const FILTERED_VELOCITY: bool = true;

    fn k(&self, fluid: &FluidAtParticle, d: f64, mag_du: f64) -> f64 {
        let FluidAtParticle { eps, rho, mu, .. } = *fluid;
        debug_assert!(
            eps > 0.0 && d > 0.0 && mu > 0.0,
            "eps, d and mu must be > 0"
        );
        let k = if eps < SWITCH_EPS {
            let vp = PI * d.powi(3) / 6.0;
            vp * (150.0 * (1.0 - eps) * mu / (eps * d * d) + 1.75 * rho * mag_du / d)
        } else {
            let re = eps * rho * d * mag_du / mu;
            3.0 * PI * mu * d * (1.0 + 0.15 * re.powf(0.687)) * eps.powf(-2.65)
        };
        self.phi * k
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::close;
    use super::super::{ForceModel, ParticleForce, ParticleState};
    use super::*;

    fn fluid(eps: f64) -> FluidAtParticle {
        FluidAtParticle {
            u: [0.0, 0.0, 0.05],
            eps,
            rho: 1000.0,
            mu: 1e-3,
            ..FluidAtParticle::default()
        }
    }

    /// d = 0.002 m, slip 0.05 m/s (fluid up, particle at rest):
    /// eps = 0.4 (Ergun): Vp = pi 8e-9 / 6 = 4.188790205e-9 m3,
    ///   150 * 0.6 * 1e-3 / (0.4 * 4e-6) = 56250, 1.75 * 1000 * 0.05 / 0.002 = 43750,
    ///   K = 4.188790205e-9 * 100000 = 4.188790205e-4 kg/s;
    /// eps = 0.9 (Wen & Yu): Re = 0.9 * 1000 * 0.002 * 0.05 / 1e-3 = 90, 90^0.687 = 22.007191,
    ///   1 + 0.15 * 22.007191 = 4.301079, 0.9^-2.65 = 1.322079, 3 pi 1e-3 0.002 = 1.884956e-5,
    ///   K = 1.884956e-5 * 4.301079 * 1.322079 = 1.071855e-4 kg/s.
    #[test]
    fn gidaspow_hand_computed() {
        let p = ParticleState {
            v: [0.0; 3],
            diameter: 0.002,
        };
        let re_pow = 90f64.powf(0.687);
        assert!(close(re_pow, 22.007191, 1e-7), "{re_pow}");
        assert!(close(0.9f64.powf(-2.65), 1.322079, 1e-6));
        for (eps, k) in [(0.4, 4.188790205e-4), (0.9, 1.071855e-4)] {
            let mut out = ParticleForce::default();
            GidaspowDrag::default().add(&fluid(eps), &p, &mut out);
            assert!(close(out.k, k, 1e-6), "eps {eps}: K = {}", out.k);
            assert_eq!(out.drag[0], 0.0);
            assert!(close(out.drag[2], k * 0.05, 1e-6));
            assert_eq!(out.other, [0.0; 3]);
            let mut scaled = ParticleForce::default();
            GidaspowDrag { phi: 0.5 }.add(&fluid(eps), &p, &mut scaled);
            assert!(close(scaled.k, 0.5 * out.k, 1e-14));
        }
    }

    /// In a fixed bed n K u / eps with n = (1 - eps) / Vp and u = U_s / eps is Ergun's
    /// pressure gradient: eps = 0.4, U_s = 0.02 m/s:
    /// 150 1e-3 0.36 0.02 / (0.064 4e-6) = 4218.75 Pa/m,
    /// 1.75 1000 0.6 4e-4 / (0.064 0.002) = 3281.25 Pa/m, total 7500 Pa/m.
    #[test]
    fn gidaspow_gives_ergun_in_a_fixed_bed() {
        let (eps, us, d) = (0.4, 0.02, 0.002);
        let vp = PI * d * d * d / 6.0;
        let k = GidaspowDrag::default().k(&fluid(eps), d, us / eps);
        let grad = (1.0 - eps) / vp * k * (us / eps) / eps;
        assert!(close(grad, 7500.0, 1e-12), "{grad}");
    }

    /// Zero slip: Ergun's viscous term alone, and Stokes times eps^-2.65 above the switch.
    #[test]
    fn gidaspow_finite_at_zero_slip() {
        let d = 0.002;
        let vp = PI * d * d * d / 6.0;
        let dense = GidaspowDrag::default().k(&fluid(0.5), d, 0.0);
        assert!(close(dense, vp * 150.0 * 0.5 * 1e-3 / (0.5 * d * d), 1e-14));
        let dilute = GidaspowDrag::default().k(&fluid(1.0), d, 0.0);
        assert!(close(dilute, 3.0 * PI * 1e-3 * d, 1e-14));
    }
}
