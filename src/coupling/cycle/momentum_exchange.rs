//! The momentum exchange fields of the fluid from the particles' drag (the fluid side of
//! the coupling's momentum balance; interFoam's UEqn reads them).

use super::super::forces::ParticleForce;
use super::super::properties::MomCouple;
use crate::foam::CouplingFields;

/// Fill the fluid's momentum exchange fields from the particles' drag. Implicit:
/// Ksl = sum_i w_ic K_i / V_c and Us = sum_i w_ic K_i u_i / sum_i w_ic K_i, so that
/// sum_c V_c Ksl_c (U_c - Us_c) = sum_i K_i (u_f,i - u_i) with u_f,i = sum_c w_ic U_c: the
/// fluid loses exactly the drag the particles gain. Explicit: f_c = -sum_i w_ic F_i / V_c.
pub fn momentum_exchange(
    mode: MomCouple,
    weights: &[Vec<(usize, f64)>],
    forces: &[ParticleForce],
    velocities: &[[f64; 3]],
    volumes: &[f64],
    cf: CouplingFields<'_>,
) {
    cf.ksl.iter_mut().for_each(|x| *x = 0.0);
    cf.us.iter_mut().for_each(|x| *x = [0.0; 3]);
    cf.f_explicit.iter_mut().for_each(|x| *x = [0.0; 3]);
    match mode {
        MomCouple::Off => {}
        MomCouple::Implicit => {
            for ((w, f), vp) in weights.iter().zip(forces).zip(velocities) {
                for &(c, wc) in w {
                    let k = wc * f.k;
                    cf.ksl[c] += k;
                    for d in 0..3 {
                        cf.us[c][d] += k * vp[d];
                    }
                }
            }
            for ((ksl, us), v) in cf.ksl.iter_mut().zip(cf.us.iter_mut()).zip(volumes) {
                if *ksl > 0.0 {
                    for u in us.iter_mut() {
                        *u /= *ksl;
                    }
                    *ksl /= v;
                }
            }
        }
        MomCouple::Explicit => {
            for (w, f) in weights.iter().zip(forces) {
                for &(c, wc) in w {
                    for d in 0..3 {
                        cf.f_explicit[c][d] -= wc * f.drag[d] / volumes[c];
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three particles over four cells (overlapping weights): the fluid-side source equals
    /// minus the sum of the particles' drag, for the implicit and the explicit coupling.
    #[test]
    fn momentum_exchange_is_conservative() {
        let volumes = [1e-6, 2e-6, 1.5e-6, 0.5e-6];
        let u = [
            [0.01, -0.02, 0.03],
            [0.0, 0.01, -0.01],
            [0.02, 0.0, 0.0],
            [-0.01, 0.005, 0.02],
        ];
        let weights = vec![
            vec![(0, 0.5), (1, 0.5)],
            vec![(1, 0.25), (2, 0.75)],
            vec![(3, 1.0)],
        ];
        let vp = [[0.0, 0.0, -0.03], [0.01, 0.0, -0.02], [0.0, 0.02, 0.0]];
        let ks = [2e-5, 5e-5, 1e-5];
        let mut forces = Vec::new();
        let mut drag_sum = [0.0; 3];
        for i in 0..3 {
            let mut uf = [0.0; 3];
            for &(c, w) in &weights[i] {
                for d in 0..3 {
                    uf[d] += w * u[c][d];
                }
            }
            let drag: [f64; 3] = std::array::from_fn(|d| ks[i] * (uf[d] - vp[i][d]));
            for d in 0..3 {
                drag_sum[d] += drag[d];
            }
            forces.push(ParticleForce {
                drag,
                k: ks[i],
                other: [0.0; 3],
            });
        }
        for mode in [MomCouple::Implicit, MomCouple::Explicit] {
            let (mut ksl, mut us, mut fe) = ([0.0; 4], [[0.0; 3]; 4], [[0.0; 3]; 4]);
            momentum_exchange(
                mode,
                &weights,
                &forces,
                &vp,
                &volumes,
                CouplingFields {
                    ksl: &mut ksl,
                    us: &mut us,
                    f_explicit: &mut fe,
                },
            );
            for d in 0..3 {
                let fluid: f64 = (0..4)
                    .map(|c| volumes[c] * (ksl[c] * (us[c][d] - u[c][d]) + fe[c][d]))
                    .sum();
                assert!(
                    (fluid + drag_sum[d]).abs() <= 1e-12 * drag_sum[d].abs().max(1e-12),
                    "{mode:?} component {d}: fluid {fluid:e}, particles {:e}",
                    drag_sum[d]
                );
            }
        }
    }
}
