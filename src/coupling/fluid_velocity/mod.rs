//! The fluid velocity a drag law sees (fluidVelocityModel).
//!
//! A drag law is written for the *undisturbed* fluid velocity at the particle: the velocity
//! the fluid would have there without the particle's own disturbance. A two-way coupled
//! point-particle run only has the disturbed field: the particle's drag, fed back into its
//! kernel cells, drags that fluid along, so the cell value underestimates the slip (settling1
//! in glycerol at SR 4: the cell fluid reaches 28 % of the settling speed). The models, one
//! file each, selected by name with [`new_model`]:
//!
//! | name | file | velocity at the particle |
//! |---|---|---|
//! | `cellAverage` | `cell_average.rs` | the kernel-weighted cell velocity (CFDEMcoupling's behaviour) |
//! | `undisturbed` | `undisturbed.rs` | the cell velocity plus the particle's own self-induced disturbance, estimated from its force history, and minus the return flow of the fluid it displaced (`displacement.rs`) (docs/coupling.md, "The undisturbed fluid velocity") |
//!
//! A model sees each particle through its [`Kernel`] (where and how its force enters the
//! fluid) and returns the self-induced disturbance `u_s` of the kernel-weighted cell velocity;
//! the drag law then sees `u_cell + u_s`, and the fluid's implicit exchange term is taken
//! against `v_p - u_s`, so that the fluid loses exactly the drag the particle gains.

mod cell_average;
mod displacement;
mod lattice;
mod lattice_potential;
mod undisturbed;

pub use cell_average::CellAverage;
pub use undisturbed::Undisturbed;

use super::void_fraction::MeshTopology;

/// The names [`new_model`] accepts.
pub const MODEL_NAMES: [&str; 2] = ["cellAverage", "undisturbed"];

/// How one particle's force enters the fluid, reduced to its response: the velocity that an
/// impulse `I` fed in with the particle's weights causes, after a time `s`, in the
/// kernel-weighted velocity of the same kernel displaced by `D` is `I / (rho volume) sum_k
/// A_k(D) exp(-nu s / (beta_k length2))` ([`lattice::BETA`], [`Kernel::amplitudes`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Kernel {
    /// The squared length that scales the response's time, m2.
    pub length2: f64,
    /// The volume that scales its amplitude, m3.
    pub volume: f64,
    /// The weighted centre `sum_c w_c x_c` of the kernel cells, m (periodic images taken
    /// next to the particle).
    pub centre: [f64; 3],
    /// The kernel's pair offsets `x_c - x_c'` with their summed weights `w_c w_c'` (pairs
    /// with the same offset to 1e-9 of the cell size merged: 27 offsets for the 64 pairs of
    /// a 2^3 block); empty for a kernel of more than [`PAIRWISE_CELLS`] cells, which responds
    /// as one cell.
    pairs: Vec<([f64; 3], f64)>,
    /// The kernel cells: centres (periodic images next to the particle) and weights.
    cells: Vec<([f64; 3], f64)>,
}

/// Modes whose centres lie within this many kernel sizes of each other are seen through one
/// evaluation of the response ([`Kernel::amplitudes_per_mode`]); the response changes by
/// about this fraction of a pair's over such a distance.
pub const SAME_CENTRE: f64 = 0.01;

/// Largest kernel (cells) whose response is summed pair by pair; larger kernels respond as
/// one cell of their participation volume (see [`Kernel::new`]).
pub const PAIRWISE_CELLS: usize = 64;

/// The lattice's amplitudes `(a_k, b_k)` of the isotropic and the longitudinal part at
/// distance `rho` (cells): linear in rho^2 between the table's distances (they are the
/// lattice's, at integer rho^2: smooth, with zero slope at rho = 0 as the response of a
/// displaced smooth blob), and beyond its last distance (8 cells) that row scaled as the
/// steady 1 / rho of both parts of the Stokeslet.
fn pair_amplitudes(rho: f64) -> ([f64; 13], [f64; 13]) {
    let (lo, hi, f, scale) = interval(rho);
    (
        std::array::from_fn(|k| scale * (lo.2[k] + f * (hi.2[k] - lo.2[k]))),
        std::array::from_fn(|k| scale * (lo.4[k] + f * (hi.4[k] - lo.4[k]))),
    )
}

/// Mode `k` of [`pair_amplitudes`] (the same arithmetic).
fn pair_amplitudes_mode(rho: f64, k: usize) -> (f64, f64) {
    let (lo, hi, f, scale) = interval(rho);
    (
        scale * (lo.2[k] + f * (hi.2[k] - lo.2[k])),
        scale * (lo.4[k] + f * (hi.4[k] - lo.4[k])),
    )
}

/// The table rows around `rho`, the fraction between them (in rho^2) and a scale: within the
/// table the value is `lo + f (hi - lo)`, beyond it the last row times `last / rho`.
fn interval(rho: f64) -> (lattice::Row, lattice::Row, f64, f64) {
    let rows = &lattice::RESPONSE;
    let last = rows[rows.len() - 1];
    if rho >= last.0 {
        return (last, last, 0.0, last.0 / rho);
    }
    let i = rows.partition_point(|r| r.0 <= rho).max(1);
    let (lo, hi) = (rows[i - 1], rows[i]);
    (
        lo,
        hi,
        (rho * rho - lo.0 * lo.0) / (hi.0 * hi.0 - lo.0 * lo.0),
        1.0,
    )
}

/// A mode's response tensor, symmetric: `[xx, yy, zz, xy, xz, yz]`.
pub type Tensor = [f64; 6];

/// `t` applied to `q`.
pub fn apply(t: &Tensor, q: [f64; 3]) -> [f64; 3] {
    [
        t[0] * q[0] + t[3] * q[1] + t[4] * q[2],
        t[3] * q[0] + t[1] * q[1] + t[5] * q[2],
        t[4] * q[0] + t[5] * q[1] + t[2] * q[2],
    ]
}

/// Adds `w (a delta + b e e)` for each mode to `out`, `e` the unit vector of `d` (no
/// longitudinal part at `d = 0`, where b is 0).
fn add_pair(out: &mut [Tensor; 13], w: f64, d: [f64; 3], h: f64) {
    let r = norm(d);
    let (a, b) = pair_amplitudes(r / h);
    let ee = outer(unit(d, r, h));
    for k in 0..13 {
        let (wa, wb) = (w * a[k], w * b[k]);
        let t = &mut out[k];
        for (i, eei) in ee.iter().enumerate() {
            t[i] += wb * eei;
        }
        t[0] += wa;
        t[1] += wa;
        t[2] += wa;
    }
}

/// Mode `k` of [`add_pair`]: adds `w (a_k delta + b_k e e)` to `t`.
fn add_pair_mode(t: &mut Tensor, k: usize, w: f64, d: [f64; 3], h: f64) {
    let r = norm(d);
    let (a, b) = pair_amplitudes_mode(r / h, k);
    let e = unit(d, r, h);
    let (wa, wb) = (w * a, w * b);
    for (i, eei) in outer(e).iter().enumerate() {
        t[i] += wb * eei;
    }
    t[0] += wa;
    t[1] += wa;
    t[2] += wa;
}

/// The unit vector of `d` (length `r`), 0 at `d = 0`. Branch-free (the optimiser may
/// evaluate both arms of a branch, and OpenFOAM traps a division by zero).
fn unit(d: [f64; 3], r: f64, h: f64) -> [f64; 3] {
    let floor = 1e-12 * h;
    d.map(|c| c / r.max(floor))
}

/// `e e` as `[xx, yy, zz, xy, xz, yz]`.
fn outer(e: [f64; 3]) -> [f64; 6] {
    [
        e[0] * e[0],
        e[1] * e[1],
        e[2] * e[2],
        e[0] * e[1],
        e[0] * e[2],
        e[1] * e[2],
    ]
}

/// The steady self-response of one cell, `kappa = 0.168487`: a steady force F raises its
/// cell's velocity by `kappa F / (mu h)`.
pub fn kappa() -> f64 {
    lattice::RESPONSE[0].1
}

impl Kernel {
    /// The kernel of a particle at `x` mapped with `weights` (cell, weight; weights sum to 1)
    /// on `topo`.
    ///
    /// Up to [`PAIRWISE_CELLS`] cells, the lattice response of every pair of kernel cells at
    /// its distance in units of the kernel's mean cell size `h = (sum_c w_c V_c)^(1/3)`,
    /// weighted `w_c w_c'` (exact on a uniform hexahedral mesh). Larger kernels respond as one
    /// cell of their participation volume `V0 = 1 / sum_c (w_c^2 / V_c)` (the first-instant
    /// response `(2/3) I / (rho V0)`) whose time scale gives the steady value of a uniformly
    /// forced ball of that volume (radius R), `F / (5 pi mu R)`: the ball-averaged Stokeslet
    /// (6/5 of a uniformly charged ball's mean potential times the 2/3 of the projection).
    pub fn new(topo: &MeshTopology, x: [f64; 3], weights: &[(usize, f64)]) -> Kernel {
        Kernel::from_cells(&kernel_cells(topo, x, weights))
    }

    /// [`Kernel::new`] from the kernel's cells as [`kernel_cells`] lists them (a parallel
    /// run gathers them from every rank that holds some).
    pub fn from_cells(cells: &[KernelCell]) -> Kernel {
        let mut centre = [0.0; 3];
        for c in cells {
            for d in 0..3 {
                centre[d] += c.weight * c.centre[d];
            }
        }
        let positions: Vec<([f64; 3], f64)> = cells.iter().map(|c| (c.centre, c.weight)).collect();
        if cells.len() > PAIRWISE_CELLS {
            let inv: f64 = cells.iter().map(|c| c.weight * c.weight / c.volume).sum();
            let volume = 1.0 / inv;
            let r = (3.0 * volume / (4.0 * std::f64::consts::PI)).cbrt();
            let steady = 1.0 / (5.0 * std::f64::consts::PI * r);
            return Kernel {
                length2: steady * volume / kappa(),
                volume,
                centre,
                pairs: Vec::new(),
                cells: positions,
            };
        }
        let volume: f64 = cells.iter().map(|c| c.weight * c.volume).sum();
        let length2 = volume.powf(2.0 / 3.0);
        Kernel {
            length2,
            volume,
            centre,
            pairs: pair_offsets(&positions, 1e-9 * length2.sqrt()),
            cells: positions,
        }
    }

    /// The mode tensors `A_k(D)` of this kernel's response at itself displaced by `shift`
    /// (m): `sum_c sum_c' w_c w_c' (a_k delta + b_k e e)(x_c - x_c' + shift)` of the lattice
    /// table (`e` the unit offset, distances in units of h), or for a kernel responding as
    /// one cell, the table at `shift / sqrt(length2)`.
    pub fn amplitudes(&self, shift: [f64; 3]) -> [Tensor; 13] {
        let h = self.length2.sqrt();
        let mut out = [[0.0; 6]; 13];
        if self.pairs.is_empty() {
            add_pair(&mut out, 1.0, shift, h);
            return out;
        }
        for (d, w) in &self.pairs {
            add_pair(&mut out, *w, [0, 1, 2].map(|i| d[i] + shift[i]), h);
        }
        out
    }

    /// [`Kernel::amplitudes`] with a shift of its own for each mode: mode k's tensor at
    /// `shifts[k]`. Consecutive modes whose shifts lie within [`SAME_CENTRE`] kernel sizes of
    /// the first of them share its evaluation (a packet opened over a short time, relative
    /// to the modes' time constants, has all its modes' centres within a small fraction of a
    /// cell: every mode in water at a cell Reynolds number of 100, the slow ten in a viscous
    /// oil); the others are evaluated mode by mode.
    pub fn amplitudes_per_mode(&self, shifts: &[[f64; 3]; 13]) -> [Tensor; 13] {
        let h = self.length2.sqrt();
        let tol = SAME_CENTRE * h;
        let mut out = [[0.0; 6]; 13];
        let mut k = 0;
        while k < 13 {
            let end = (k + 1..13)
                .find(|&j| dist(shifts[j], shifts[k]) > tol)
                .unwrap_or(13);
            if end - k > 1 {
                let all = self.amplitudes(shifts[k]);
                out[k..end].copy_from_slice(&all[k..end]);
            } else {
                let t = &mut out[k];
                if self.pairs.is_empty() {
                    add_pair_mode(t, k, 1.0, shifts[k], h);
                }
                for (d, w) in &self.pairs {
                    add_pair_mode(t, k, *w, [0, 1, 2].map(|i| d[i] + shifts[k][i]), h);
                }
            }
            k = end;
        }
        out
    }

    /// The steady response, 1/m, averaged over the directions of the force: a steady force
    /// F raises the kernel velocity along it by this times `F / mu` (the exact value along
    /// a given direction is [`Kernel::steady_tensor`]'s).
    pub fn steady_coefficient(&self) -> f64 {
        let t = self.steady_tensor([0.0; 3]);
        (t[0] + t[1] + t[2]) / 3.0
    }

    /// The steady response tensor at itself displaced by `shift`, 1/m (see
    /// [`Kernel::steady_coefficient`]).
    pub fn steady_tensor(&self, shift: [f64; 3]) -> Tensor {
        let mut s = [0.0; 6];
        for (t, b) in self.amplitudes(shift).iter().zip(&lattice::BETA) {
            for i in 0..6 {
                s[i] += t[i] * b;
            }
        }
        s.map(|c| c * self.length2 / self.volume)
    }
}

/// The offsets `x_a - x_b` of all pairs of `cells` with their weights `w_a w_b`, pairs
/// whose offsets agree to `tol` in every component merged (their weights summed).
fn pair_offsets(cells: &[([f64; 3], f64)], tol: f64) -> Vec<([f64; 3], f64)> {
    let mut pairs: Vec<([i64; 3], [f64; 3], f64)> = Vec::with_capacity(cells.len() * cells.len());
    for (xa, wa) in cells {
        for (xb, wb) in cells {
            let d = [0, 1, 2].map(|i| xa[i] - xb[i]);
            pairs.push((d.map(|c| (c / tol).round() as i64), d, wa * wb));
        }
    }
    pairs.sort_by_key(|a| a.0);
    let mut out: Vec<([i64; 3], [f64; 3], f64)> = Vec::new();
    for p in pairs {
        match out.last_mut() {
            Some(last) if last.0 == p.0 => last.2 += p.2,
            _ => out.push(p),
        }
    }
    out.into_iter().map(|(_, d, w)| (d, w)).collect()
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// One cell of a particle's kernel: its centre (the periodic image next to the particle),
/// the particle's weight in it and its volume.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KernelCell {
    /// Cell centre, m.
    pub centre: [f64; 3],
    /// The particle's weight in the cell.
    pub weight: f64,
    /// Cell volume, m3.
    pub volume: f64,
}

/// The kernel cells of a particle at `x` mapped with `weights` (cell, weight) on `topo`.
pub fn kernel_cells(topo: &MeshTopology, x: [f64; 3], weights: &[(usize, f64)]) -> Vec<KernelCell> {
    weights
        .iter()
        .map(|&(c, w)| KernelCell {
            centre: nearest_image(topo.centres[c], x, &topo.translations),
            weight: w,
            volume: topo.volumes[c],
        })
        .collect()
}

/// `p`, or its image under one of `translations`, whichever is nearest to `x`.
fn nearest_image(p: [f64; 3], x: [f64; 3], translations: &[[f64; 3]]) -> [f64; 3] {
    let mut best = p;
    let mut best_d = dist(p, x);
    for t in translations {
        let q = [p[0] + t[0], p[1] + t[1], p[2] + t[2]];
        let d = dist(q, x);
        if d < best_d {
            best = q;
            best_d = d;
        }
    }
    best
}

/// The fluid at one particle as a disturbance model needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Particle id (the key of its history).
    pub id: i32,
    /// The kernel-weighted cell velocity, m/s.
    pub u_cell: [f64; 3],
    /// The particle's velocity, m/s.
    pub v: [f64; 3],
    /// Fluid density and dynamic viscosity at the particle.
    pub rho: f64,
    /// Dynamic viscosity, Pa s.
    pub mu: f64,
    /// The kernel-averaged eps_f.
    pub eps: f64,
    /// The particle's volume whose change of cells the fluid's continuity sees (`V_p` with
    /// `useDDTvoidfraction on`, 0 with it off), m3.
    pub displaced_volume: f64,
}

/// A fluidVelocityModel: the self-induced disturbance `u_s` of each particle's kernel
/// velocity, from what the particle did to the fluid before.
pub trait FluidVelocityModel: std::fmt::Debug + Send {
    /// The model's name in couplingProperties.
    fn name(&self) -> &'static str;
    /// Whether the model changes the cell velocity (the kernels are then built).
    fn corrects(&self) -> bool {
        true
    }
    /// The self-induced disturbance of particle `s` with kernel `k` at the start of a step,
    /// m/s: the drag law sees `s.u_cell + u_s`.
    fn disturbance(&mut self, s: &Sample, k: &Kernel) -> [f64; 3];
    /// Records the drag `drag` (N, on the particle) that particle `s` exchanges with the
    /// fluid over the step of length `dt`, with `u_s` the disturbance returned for it.
    fn record(&mut self, s: &Sample, k: &Kernel, u_s: [f64; 3], drag: [f64; 3], dt: f64);
    /// Forgets the particles `ids` (removed from the run).
    fn forget(&mut self, ids: &[i32]);
    /// The number of particles whose disturbance was limited since the last call (see the
    /// model), and a restart of that count.
    fn take_limited(&mut self) -> usize {
        0
    }
}

/// A fluidVelocityModel name that [`new_model`] does not know.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown fluidVelocityModel `{name}`; valid models: {}", MODEL_NAMES.join(", "))]
pub struct UnknownModel {
    /// The name asked for.
    pub name: String,
}

/// The model called `name` (see [`MODEL_NAMES`]).
pub fn new_model(name: &str) -> Result<Box<dyn FluidVelocityModel>, UnknownModel> {
    match name {
        "cellAverage" => Ok(Box::new(CellAverage)),
        "undisturbed" => Ok(Box::new(Undisturbed::default())),
        _ => Err(UnknownModel {
            name: name.to_string(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A uniform n^3 lattice of cells of size h.
    pub(super) fn lattice(n: usize, h: f64) -> MeshTopology {
        let mut centres = Vec::new();
        for k in 0..n {
            for j in 0..n {
                for i in 0..n {
                    centres.push([
                        (i as f64 + 0.5) * h,
                        (j as f64 + 0.5) * h,
                        (k as f64 + 0.5) * h,
                    ]);
                }
            }
        }
        let volumes = vec![h * h * h; centres.len()];
        MeshTopology::new(centres, volumes, &[], &[])
    }

    #[test]
    fn names_select_models() {
        for name in MODEL_NAMES {
            assert_eq!(new_model(name).unwrap().name(), name);
        }
        let e = new_model("interpolated").unwrap_err().to_string();
        assert!(
            e.contains("`interpolated`") && e.contains("undisturbed"),
            "{e}"
        );
    }

    /// One cell: the lattice self-response, kappa F / (mu h); two cells side by side with
    /// equal weights: (kappa + the neighbour's 0.057376) / 2 in units of their mean size.
    #[test]
    fn kernel_steady_response() {
        let h = 0.01;
        let topo = lattice(4, h);
        let one = Kernel::new(&topo, [0.015, 0.015, 0.015], &[(21, 1.0)]);
        assert!(
            (one.steady_coefficient() * h / 0.168487 - 1.0).abs() < 1e-5,
            "{}",
            one.steady_coefficient() * h
        );
        assert_eq!(one.centre, topo.centres[21]);
        let two = Kernel::new(&topo, [0.02, 0.015, 0.015], &[(21, 0.5), (22, 0.5)]);
        let expect = 0.5 * (0.168487 + 0.057376) / h;
        assert!(
            (two.steady_coefficient() / expect - 1.0).abs() < 1e-5,
            "{} {expect}",
            two.steady_coefficient()
        );
        assert!((two.centre[0] - 0.02).abs() < 1e-15);
    }

    /// A 4^3 block of cells, equal weights: the pairwise lattice sum and the ball of the same
    /// volume agree to 10 % in the steady response (they differ in shape: cube against ball,
    /// lattice against continuum), so switching at PAIRWISE_CELLS is no jump of more than that.
    #[test]
    fn pairwise_and_ball_agree_for_large_kernels() {
        let h = 1.0;
        let topo = lattice(5, h);
        let cells: Vec<(usize, f64)> = (0..125)
            .filter(|c| c % 5 < 4 && (c / 5) % 5 < 4 && c / 25 < 4)
            .map(|c| (c, 1.0 / 64.0))
            .collect();
        let pair = Kernel::new(&topo, [2.0, 2.0, 2.0], &cells).steady_coefficient();
        let mut more = cells.clone();
        more.push((124, 0.0));
        let ball = Kernel::new(&topo, [2.0, 2.0, 2.0], &more).steady_coefficient();
        assert!(
            (pair / ball - 1.0).abs() < 0.1,
            "pairwise {pair} ball {ball}"
        );
    }

    /// The table's amplitudes are linear in rho^2 between its rows and fall as 1 / rho beyond it.
    #[test]
    fn pair_amplitudes_interpolate() {
        let (a1, b1) = pair_amplitudes(1.0);
        assert_eq!(a1, lattice::RESPONSE[1].2);
        assert_eq!(b1, lattice::RESPONSE[1].4);
        let (mid, _) = pair_amplitudes(1.2);
        for k in 0..13 {
            let (lo, hi) = (lattice::RESPONSE[1].2[k], lattice::RESPONSE[2].2[k]);
            let r2 = lattice::RESPONSE[2].0.powi(2);
            assert!((mid[k] - (lo + (hi - lo) * 0.44 / (r2 - 1.0))).abs() <= 1e-12);
        }
        let (far, farb) = pair_amplitudes(16.0);
        let last = lattice::RESPONSE[lattice::RESPONSE.len() - 1];
        assert!((far[5] - last.2[5] / 2.0).abs() <= 1e-15);
        assert!((farb[5] - last.4[5] / 2.0).abs() <= 1e-15);
    }

    /// A 2^3 block with unequal weights: 27 merged offsets, and the merged sum equals the
    /// pair-by-pair sum to rounding at any displacement.
    #[test]
    fn merged_pairs_equal_the_pair_sum() {
        let h = 0.01;
        let topo = lattice(3, h);
        let block = [0, 1, 3, 4, 9, 10, 12, 13];
        let w: Vec<(usize, f64)> = block
            .iter()
            .enumerate()
            .map(|(i, &c)| (c, (1.0 + i as f64) / 36.0))
            .collect();
        let k = Kernel::new(&topo, [0.01, 0.01, 0.01], &w);
        assert_eq!(k.pairs.len(), 27);
        for shift in [[0.0; 3], [0.003, -0.02, 0.041]] {
            let mut direct = [[0.0; 6]; 13];
            for &(a, wa) in &w {
                for &(b, wb) in &w {
                    let (xa, xb) = (topo.centres[a], topo.centres[b]);
                    add_pair(
                        &mut direct,
                        wa * wb,
                        [0, 1, 2].map(|i| xa[i] - xb[i] + shift[i]),
                        h,
                    );
                }
            }
            let merged = k.amplitudes(shift);
            let scale = direct.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
            for (a, b) in merged.iter().flatten().zip(direct.iter().flatten()) {
                assert!((a - b).abs() <= 1e-14 * scale, "{a} {b} {scale}");
            }
        }
    }

    /// Modes whose centres lie within SAME_CENTRE kernel sizes share one evaluation: against
    /// the mode-by-mode evaluation, a packet whose modes' centres spread over half a cell
    /// (13 distinct, none shared) is the same to rounding, and one whose centres spread over 0.05 cell
    /// (shared in groups) differs by at most 1 % of the largest mode amplitude.
    #[test]
    fn modes_with_one_centre_share_an_evaluation() {
        let h = 0.01;
        let topo = lattice(3, h);
        let w: Vec<(usize, f64)> = [0, 1, 3, 4, 9, 10, 12, 13]
            .iter()
            .map(|&c| (c, 0.125))
            .collect();
        let k = Kernel::new(&topo, [0.01, 0.01, 0.01], &w);
        for (spread, tol) in [(0.5, 1e-14), (0.05, 1e-2)] {
            let shifts: [[f64; 3]; 13] =
                std::array::from_fn(|m| [0.002, 0.0, -spread * h * m as f64 / 12.0]);
            let grouped = k.amplitudes_per_mode(&shifts);
            let scale = grouped.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
            for (m, t) in grouped.iter().enumerate() {
                let mut exact = [0.0; 6];
                for (d, wd) in &k.pairs {
                    add_pair_mode(
                        &mut exact,
                        m,
                        *wd,
                        [0, 1, 2].map(|i| d[i] + shifts[m][i]),
                        h,
                    );
                }
                for (a, b) in t.iter().zip(&exact) {
                    assert!((a - b).abs() <= tol * scale, "mode {m}: {a} {b} {scale}");
                }
            }
        }
    }

    /// Far from a kernel the steady response is the Stokeslet's: along the offset
    /// (A + B) 1.5 times the shell average (A + B / 3), across it (A) 0.75 times, and no
    /// cross term along the axes; the mean over directions stays the shell average.
    #[test]
    fn steady_response_is_the_stokeslet_tensor() {
        let h = 0.01;
        let topo = lattice(1, h);
        let one = Kernel::new(&topo, topo.centres[0], &[(0, 1.0)]);
        let rho = 12.0;
        let along = one.steady_tensor([0.0, 0.0, rho * h]);
        let stokes = 1.0 / (8.0 * std::f64::consts::PI * rho * h);
        assert!((along[2] / (2.0 * stokes) - 1.0).abs() < 0.06, "{along:?}");
        assert!((along[0] / stokes - 1.0).abs() < 0.06, "{along:?}");
        assert!(along[3].abs() + along[4].abs() + along[5].abs() < 1e-12 * along[2]);
        let mean = (along[0] + along[1] + along[2]) / 3.0;
        assert!(
            (mean / (4.0 / 3.0 * stokes) - 1.0).abs() < 0.03,
            "{mean} {stokes}"
        );
        // a diagonal offset: the cross term is B / 2
        let diag = one.steady_tensor([rho * h / 2f64.sqrt(), rho * h / 2f64.sqrt(), 0.0]);
        assert!((diag[3] / (0.5 * stokes) - 1.0).abs() < 0.1, "{diag:?}");
    }
}
