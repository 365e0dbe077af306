//! The fluid a moving particle displaces: part of its own disturbance that is not a force.
//!
//! With `useDDTvoidfraction on` the pressure equation has the source d(eps_f)/dt: a grain
//! that moves from one set of cells to another pushes their fluid out ahead of it and draws
//! it in behind. With the mapped solid volume `s_c = V_p w_c` of the particle's kernel the
//! source of a step is `S = (s^n - s^(n-1)) / dt` (Euler, as the VOF step requires). The
//! face fluxes of that step are its potential flow through the compact face Laplacian
//! (symbol `lambda(k) = sum_d (2 - 2 cos k_d)`), but the cell velocities that the drag sees
//! are not: PISO corrects them with the reconstructed face correction, and each next step's
//! predictor starts from them, interpolated back to the faces. In Fourier space (h = 1,
//! ddtCorr's coupling coefficient c < 1) the cell velocity's potential `P` then obeys
//! `P^n = P^(n-1) + (S^n - (1 - c) mu P^(n-1) - c S^(n-1)) / lambda`, with
//! `mu(k) = sum_d sin^2 k_d` the central divergence of the central gradient. For a source
//! that changes slowly over the steps (a grain crossing a cell in many steps), and for the
//! time integral of any source history, this settles at `P = S / mu`, whatever c: the cell
//! velocity carries the potential of the *wide* Laplacian, `U = -sum_c' R(c - c') S_c' / h^2`,
//! `R` the central gradient of its Green's function (`G_w(d) = 4 G(d / 2)` on the even
//! sublattice, G the 7-point Laplacian's, [`super::lattice_potential`]). A centre-mapped
//! grain that moves up one cell sees `-V_p / (3 h^2 dt)`, exactly the continuum's `-s v / 3`
//! inside a uniformly dense ball of solid fraction `s` moving at `v`: the fluid moves back
//! through the particle at a third of its solid fraction times its speed. The drag law must
//! not see this return flow (the particle's own), so the model removes it.
//!
//! The drag of step n sees the velocity solved in step n-1, which holds the displacement of
//! the mapping change of step n-1, in its kernel cells: `Σ_c w_c^n U_c[s^(n-1) - s^(n-2)] /
//! eps_f`. (The compact Laplacian's potential, the flux's own, accounts for 0.25-0.4 of the
//! measured effect in srSweep's water; the wide one for all of it: docs/coupling.md, step 7.)

use std::collections::HashMap;

use super::lattice_potential::{GREEN, NMAX};
use super::{Kernel, PAIRWISE_CELLS};

/// One recorded mapping of a particle: its kernel cells (positions, weights) and centre, its
/// volume, and the step over which the fluid then saw it enter its cells.
#[derive(Debug, Clone)]
struct Mapped {
    cells: Vec<([f64; 3], f64)>,
    centre: [f64; 3],
    solid: f64,
    dt: f64,
}

/// The last two mappings of each particle.
#[derive(Debug, Default)]
pub struct Displacement {
    last: HashMap<i32, (Mapped, Option<Mapped>)>,
}

impl Displacement {
    /// The displacement flow in the kernel `k` of particle `id` (interstitial, m/s, for a
    /// kernel-averaged eps_f `eps`): zero before two of its mappings were recorded.
    pub fn velocity(&self, id: i32, k: &Kernel, eps: f64) -> [f64; 3] {
        let Some((new, Some(old))) = self.last.get(&id) else {
            return [0.0; 3];
        };
        let scale = 1.0 / (new.dt * eps.max(1e-3));
        if k.cells.len() > PAIRWISE_CELLS {
            // a large kernel (volume: its participation volume) as a uniform ball of its
            // mean solid fraction: -s v / 3
            let s = new.solid / k.volume;
            return std::array::from_fn(|d| -s / 3.0 * (new.centre[d] - old.centre[d]) * scale);
        }
        let h = k.length2.sqrt();
        let mut u = [0.0; 3];
        for (xc, wc) in &k.cells {
            for (m, sign) in [(new, 1.0), (old, -1.0)] {
                for (xs, ws) in &m.cells {
                    let d: [f64; 3] = std::array::from_fn(|i| (xc[i] - xs[i]) / h);
                    let r = gradient(d);
                    let w = wc * ws * sign * m.solid;
                    for i in 0..3 {
                        u[i] += w * r[i];
                    }
                }
            }
        }
        u.map(|c| -c * scale / (h * h))
    }

    /// Records the mapping `k` of particle `id` (volume `solid`, m3) that the fluid sees in
    /// the step `dt` about to be solved.
    pub fn record(&mut self, id: i32, k: &Kernel, solid: f64, dt: f64) {
        let fill = |m: &mut Mapped| {
            m.cells.clear();
            m.cells.extend_from_slice(&k.cells);
            (m.centre, m.solid, m.dt) = (k.centre, solid, dt);
        };
        match self.last.get_mut(&id) {
            Some((new, old)) => {
                // the oldest mapping's storage takes the newest (no allocation per step)
                let mut m = old.take().unwrap_or_else(|| new.clone());
                fill(&mut m);
                *old = Some(std::mem::replace(new, m));
            }
            None => {
                let mut m = Mapped {
                    cells: Vec::new(),
                    centre: k.centre,
                    solid,
                    dt,
                };
                fill(&mut m);
                self.last.insert(id, (m, None));
            }
        }
    }

    /// Drops the mappings of particles that left.
    pub fn forget(&mut self, ids: &[i32]) {
        for id in ids {
            self.last.remove(id);
        }
    }
}

/// The table's index of the sorted offsets `a <= b <= c`.
fn index(a: usize, b: usize, c: usize) -> usize {
    c * (c + 1) * (c + 2) / 6 + b * (b + 1) / 2 + a
}

/// G at the integer offset `d` (cells): the table, or beyond it the continuum's
/// `1 / (4 pi |d|)` (at 9 cells the two differ by 4e-3 of G).
fn green(d: [i64; 3]) -> f64 {
    let mut s = d.map(|c| c.unsigned_abs() as usize);
    s.sort_unstable();
    if s[2] <= NMAX {
        GREEN[index(s[0], s[1], s[2])]
    } else {
        let r = (s.iter().map(|&c| (c * c) as f64).sum::<f64>()).sqrt();
        1.0 / (4.0 * std::f64::consts::PI * r)
    }
}

/// `R(d)` at an integer offset: the central gradient `(G_w(d + e_i) - G_w(d - e_i)) / 2` of
/// the Green's function of the wide Laplacian (the central divergence of the central
/// gradient, symbol `sum_d sin^2 k_d = lambda(2k) / 4`), `G_w(d) = 4 G(d / 2)` where every
/// component of d is even and 0 elsewhere: `2 (G((d + e_i) / 2) - G((d - e_i) / 2))` where
/// `d + e_i` is even, else 0.
fn gradient_at(d: [i64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| {
        let mut p = d;
        let mut m = d;
        p[i] += 1;
        m[i] -= 1;
        if p.iter().all(|c| c % 2 == 0) {
            2.0 * (green(p.map(|c| c / 2)) - green(m.map(|c| c / 2)))
        } else {
            0.0
        }
    })
}

/// `R` at any offset `d` (cells): trilinear between the integer offsets (exact on a uniform
/// mesh, where the offsets are integers), beyond 8 cells the continuum's `-d / (4 pi |d|^3)`.
pub(super) fn gradient(d: [f64; 3]) -> [f64; 3] {
    let reach = (NMAX - 1) as f64;
    if d.iter().any(|c| c.abs() >= reach) {
        let r2: f64 = d.iter().map(|c| c * c).sum();
        let r3 = r2 * r2.sqrt();
        return d.map(|c| -c / (4.0 * std::f64::consts::PI * r3));
    }
    let round = d.map(|c| c.round());
    if (0..3).all(|i| (d[i] - round[i]).abs() < 1e-9) {
        // a uniform mesh: an offset of whole cells
        return gradient_at(round.map(|c| c as i64));
    }
    let lo = d.map(|c| c.floor());
    let f: [f64; 3] = std::array::from_fn(|i| d[i] - lo[i]);
    let mut out = [0.0; 3];
    for corner in 0..8 {
        let bit = |i: usize| (corner >> i) & 1;
        let w: f64 = (0..3)
            .map(|i| if bit(i) == 1 { f[i] } else { 1.0 - f[i] })
            .product();
        if w == 0.0 {
            continue;
        }
        let p: [i64; 3] = std::array::from_fn(|i| lo[i] as i64 + bit(i) as i64);
        let r = gradient_at(p);
        for i in 0..3 {
            out[i] += w * r[i];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::tests::lattice;
    use super::*;

    /// The table is the 7-point Laplacian's Green's function: -lap G = delta at every offset
    /// whose neighbours are in the table, to the integration's 1e-7.
    #[test]
    fn the_table_inverts_the_laplacian() {
        for a in 0..NMAX as i64 {
            for b in 0..NMAX as i64 {
                for c in 0..NMAX as i64 {
                    let d = [a, b, c];
                    let mut lap = -6.0 * green(d);
                    for i in 0..3 {
                        for s in [-1, 1] {
                            let mut n = d;
                            n[i] += s;
                            lap += green(n);
                        }
                    }
                    let delta = if d == [0, 0, 0] { 1.0 } else { 0.0 };
                    assert!((-lap - delta).abs() < 1e-7, "{d:?}: {}", -lap);
                }
            }
        }
        // far away, the continuum's 1 / (4 pi r)
        let g = green([0, 0, 9]);
        let c = 1.0 / (4.0 * std::f64::consts::PI * 9.0);
        assert!((g / c - 1.0).abs() < 5e-3, "{g} {c}");
    }

    fn kernel_at(topo: &super::super::MeshTopology, cells: &[(usize, f64)]) -> Kernel {
        let mut x = [0.0; 3];
        for &(c, w) in cells {
            for d in 0..3 {
                x[d] += w * topo.centres[c][d];
            }
        }
        Kernel::new(topo, x, cells)
    }

    /// The centre model: a grain that moved up by one cell sees the fluid it displaced flow
    /// down through its new cell at `V_p / (3 h^2 dt)` (the continuum's `s v / 3`); nothing
    /// across.
    #[test]
    fn a_grain_that_changes_cell_sees_its_return_flow() {
        let h = 0.01;
        let n = 12;
        let topo = lattice(n, h);
        let cell = |i: usize, j: usize, k: usize| i + n * (j + n * k);
        let (vp, dt) = (1e-7, 1e-3);
        let mut m = Displacement::default();
        let below = kernel_at(&topo, &[(cell(5, 5, 5), 1.0)]);
        let above = kernel_at(&topo, &[(cell(5, 5, 6), 1.0)]);
        m.record(1, &below, vp, dt);
        assert_eq!(m.velocity(1, &above, 1.0), [0.0; 3]);
        m.record(1, &above, vp, dt);
        let u = m.velocity(1, &above, 1.0);
        let expect = -vp / (3.0 * h * h * dt);
        // (the table's G(0, 0, 1) - G(0, 0, 0) is -1/6 to its integration's 2e-8)
        assert!((u[2] / expect - 1.0).abs() < 1e-6, "{u:?} {expect}");
        assert!(u[0].abs() < 1e-12 * expect.abs() && u[1].abs() < 1e-12 * expect.abs());
        // at half the eps_f, twice the interstitial speed
        let u2 = m.velocity(1, &above, 0.5);
        assert!((u2[2] / u[2] - 2.0).abs() < 1e-12);
        // a particle at rest displaces nothing
        m.record(2, &above, vp, dt);
        m.record(2, &above, vp, dt);
        assert_eq!(m.velocity(2, &above, 1.0), [0.0; 3]);
        m.forget(&[1]);
        assert_eq!(m.velocity(1, &above, 1.0), [0.0; 3]);
    }

    /// A ball (radius 1.9 cells, cell weights by the share of 5^3 sample points inside it,
    /// as the divided model weighs), solid fraction 0.1, moved by 0.2 cells: the return flow
    /// in it is 0.8500 of the continuum's `-s v / 3` (the lattice value, from an independent
    /// FFT of the same source with the symbol `sum_d sin^2 k_d` on a 96^3 periodic lattice:
    /// the central gradient attenuates the ball's sharp edge), within 0.5 %.
    #[test]
    fn a_moving_ball_sees_a_third_of_its_solid_fraction() {
        let h = 1.0;
        let n = 16;
        let topo = lattice(n, h);
        // the share of cell c's 5^3 sample points inside the ball centred at height z0
        let covered = |c: usize, z0: f64| -> f64 {
            let x = topo.centres[c];
            let inside = (0..125usize).filter(|p| {
                let o = [p % 5, (p / 5) % 5, p / 25].map(|i| (i as f64 + 0.5) / 5.0 - 0.5);
                let r2 = (x[0] + o[0] - 8.0).powi(2)
                    + (x[1] + o[1] - 8.0).powi(2)
                    + (x[2] + o[2] - z0).powi(2);
                r2 <= 1.9f64.powi(2)
            });
            inside.count() as f64 / 125.0
        };
        let ball = |z0: f64| -> (Vec<(usize, f64)>, f64) {
            let cells: Vec<(usize, f64)> = (0..topo.centres.len())
                .map(|c| (c, covered(c, z0)))
                .filter(|&(_, f)| f > 0.0)
                .collect();
            let total: f64 = cells.iter().map(|c| c.1).sum();
            (
                cells.into_iter().map(|(c, f)| (c, f / total)).collect(),
                total,
            )
        };
        let ((old, _), (new, total)) = (ball(8.0), ball(8.2));
        assert!(new.len() <= PAIRWISE_CELLS, "{}", new.len());
        // solid fraction 0.1 in the covered part of each cell
        let (solid, dt) = (0.1 * total, 1.0);
        let mut m = Displacement::default();
        m.record(1, &kernel_at(&topo, &old), solid, dt);
        let k = kernel_at(&topo, &new);
        m.record(1, &k, solid, dt);
        let u = m.velocity(1, &k, 1.0);
        let lattice = 0.8500 * (-0.1 / 3.0 * 0.2);
        assert!((u[2] / lattice - 1.0).abs() < 5e-3, "{u:?} {lattice}");
        assert!(u[0].abs() < 1e-12 && u[1].abs() < 1e-12, "{u:?}");
    }
}
