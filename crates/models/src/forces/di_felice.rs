//! Di Felice (1994) drag with the voidage function (model.md eqs 15-18), CFDEMcoupling's
//! `DiFeliceDrag`.

use super::{DiFeliceModel, DragLaw, FluidAtParticle};
use std::f64::consts::PI;

/// Di Felice drag: `F = K (u_f - u_p)` with
/// `K = (1/8) C_d rho_f pi d^2 |u_f - u_p| eps^(2 - chi)` (model A) or `eps^(1 - chi)` (model B),
/// `C_d = (0.63 + 4.8 / sqrt(Re))^2`, `Re = eps rho_f d |u_f - u_p| / mu_f`,
/// `chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2)`.
///
/// `C_d |u_f - u_p|` is evaluated as `(0.63 sqrt|du| + 4.8 sqrt(mu / (eps rho d)))^2`, so `K`
/// is finite and continuous at zero slip: as `|du| -> 0`, `chi -> 3.7` and
/// `K -> 2.88 pi mu d eps^(-2.7)` (model A) or `2.88 pi mu d eps^(-3.7)` (model B).
/// Needs `eps > 0`, `rho > 0`, `d > 0`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DiFeliceDrag {
    /// The voidage exponent variant.
    pub model: DiFeliceModel,
}

impl DragLaw for DiFeliceDrag {
    const NAME: &'static str = "DiFeliceDrag";

    fn k(&self, fluid: &FluidAtParticle, d: f64, mag_du: f64) -> f64 {
        let FluidAtParticle { eps, rho, mu, .. } = *fluid;
        debug_assert!(
            eps > 0.0 && rho > 0.0 && d > 0.0,
            "eps, rho and d must be > 0"
        );
        let re = eps * rho * d * mag_du / mu;
        let sqrt_cd_du = 0.63 * mag_du.sqrt() + 4.8 * (mu / (eps * rho * d)).sqrt();
        let exponent = match self.model {
            DiFeliceModel::A => 2.0 - chi(re),
            DiFeliceModel::B => 1.0 - chi(re),
        };
        0.125 * rho * PI * d * d * sqrt_cd_du * sqrt_cd_du * eps.powf(exponent)
    }
}

/// The Di Felice exponent `chi(Re)`; its limit 3.7 for `Re <= 0`.
fn chi(re: f64) -> f64 {
    if re > 0.0 {
        3.7 - 0.65 * (-(1.5 - re.log10()).powi(2) / 2.0).exp()
    } else {
        3.7
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::close;
    use super::super::{ForceModel, ParticleForce, ParticleState};
    use super::*;

    /// u_f = (0.03, 0, 0), u_p = (0, -0.04, 0): du = (0.03, 0.04, 0), |du| = 0.05;
    /// eps = 0.6, rho = 1000, mu = 1e-3, d = 0.002.
    fn case() -> (FluidAtParticle, ParticleState) {
        let fluid = FluidAtParticle {
            u: [0.03, 0.0, 0.0],
            eps: 0.6,
            rho: 1000.0,
            mu: 1e-3,
            grad_p: [1e3, 2e3, 3e3],
            ..FluidAtParticle::default()
        };
        let p = ParticleState {
            v: [0.0, -0.04, 0.0],
            diameter: 0.002,
        };
        (fluid, p)
    }

    /// Re = 0.6 * 1000 * 0.002 * 0.05 / 1e-3 = 60
    /// Cd = (0.63 + 4.8 / sqrt(60))^2 = (0.63 + 4.8 / 7.745966692)^2 = 1.249677... ^2 = 1.561693443
    /// log10(60) = 1.778151250; chi = 3.7 - 0.65 exp(-(1.5 - 1.778151250)^2 / 2) = 3.074664501
    /// K_A = 0.125 * 1.561693443 * 1000 * pi * 0.002^2 * 0.05 * 0.6^(2 - 3.074664501)
    ///     = 0.125 * 1.561693443 * 1000 * pi * 4e-6 * 0.05 * 1.731462045 = 2.123726782e-4 kg/s
    /// K_B = the same with 0.6^(1 - 3.074664501) = 2.885770075: 3.539544637e-4 kg/s
    #[test]
    fn di_felice_hand_computed() {
        let (fluid, p) = case();
        let re: f64 = 0.6 * 1000.0 * 0.002 * 0.05 / 1e-3;
        assert!(close(re, 60.0, 1e-12));
        let cd = (0.63 + 4.8 / 60f64.sqrt()).powi(2);
        assert!(close(cd, 1.561693443, 1e-9));
        assert!(close(chi(60.0), 3.074664501, 1e-9));
        let base = 0.125 * 1.561693443 * 1000.0 * PI * 4e-6 * 0.05;
        for (model, eps_factor, k) in [
            (DiFeliceModel::A, 1.731462045, 2.123726782e-4),
            (DiFeliceModel::B, 2.885770075, 3.539544637e-4),
        ] {
            assert!(close(base * eps_factor, k, 1e-9));
            let mut out = ParticleForce::default();
            DiFeliceDrag { model }.add(&fluid, &p, &mut out);
            assert!(close(out.k, k, 1e-8), "{model:?}: K = {}", out.k);
            assert!(close(out.drag[0], k * 0.03, 1e-8));
            assert!(close(out.drag[1], k * 0.04, 1e-8));
            assert_eq!(out.drag[2], 0.0);
            assert_eq!(out.other, [0.0; 3], "drag must not add to other");
        }
    }

    /// At zero slip chi = 3.7 and K_A = 0.125 rho pi d^2 (4.8^2 mu / (eps rho d)) eps^(-1.7)
    /// = 2.88 pi mu d eps^(-2.7); K_B = 2.88 pi mu d eps^(-3.7); K is continuous there.
    #[test]
    fn di_felice_finite_and_continuous_at_zero_slip() {
        let (mut fluid, p) = case();
        fluid.u = p.v;
        let mu_d = 1e-3 * 0.002;
        for (model, k0) in [
            (DiFeliceModel::A, 2.88 * PI * mu_d * 0.6f64.powf(-2.7)),
            (DiFeliceModel::B, 2.88 * PI * mu_d * 0.6f64.powf(-3.7)),
        ] {
            let drag = DiFeliceDrag { model };
            let mut out = ParticleForce::default();
            drag.add(&fluid, &p, &mut out);
            assert!(close(out.k, k0, 1e-12), "{model:?}: K(0) = {}", out.k);
            assert_eq!(out.drag, [0.0; 3]);
            for du in [1e-14, 1e-12, 1e-10] {
                let k = drag.k(&fluid, p.diameter, du);
                assert!(close(k, k0, 20.0 * du.sqrt()), "{model:?}: K({du}) = {k}");
            }
        }
    }
}
