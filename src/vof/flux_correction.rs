//! The VOF flux made consistent with this step's change of eps_f.
//!
//! The VOF (model eq. 8) runs before PISO with the flux phi of the previous step's pressure
//! solve, which satisfied div(phi) = -(eps_f - eps_f,old)/dt of the previous step. In a cell
//! full of liquid the discrete update is eps_new alpha = eps_old - dt div(phi) (alpha 1 on
//! every face), so alpha = 1 is kept only if div(phi) = -(eps_new - eps_old)/dt of this step:
//! with the lagging flux a cell that grains enter gets alpha = 1 + (d eps_prev - d eps)/eps_new
//! (a few per cent in docs/pouring.md). Conservation and boundedness together require the
//! flux to be consistent; a source term alpha (div phi + d eps/dt) would bound alpha but
//! create or destroy liquid.
//!
//! The correction is a potential flow, phi' = phi - a_f (psi_N - psi_P) on each face (a_f =
//! |Sf| / |d|, d the vector between the two cell centres), with psi from
//!
//! ```text
//! sum_f a_f (psi_N - psi_P) = sum_f phi_f + V (eps_new - eps_old)/dt
//! ```
//!
//! so that sum_f phi'_f = -V (eps_new - eps_old)/dt in every cell: the least-squares
//! (irrotational) change of the face fluxes that removes the mismatch. psi = 0 on the patches
//! where p_rgh is imposed (the flux there is free, as for pcorr in OpenFOAM's CorrectPhi),
//! zero gradient elsewhere (walls, inlets with a fixed velocity, symmetry planes: their flux
//! is kept); the two sides of a cyclic patch are coupled like internal faces, and so are
//! the two sides of a processor patch in a parallel run (the values across from OpenFOAM's
//! processor-patch evaluation, the sums and extrema of the conjugate gradients reduced over
//! the ranks: the same iteration as on the undecomposed mesh, up to the order of the sums). Without a patch
//! of imposed pressure the problem is singular and solvable only if the box's total flux and
//! solid volume change add up to zero; the part that does not (grains inserted into a closed
//! box) is spread uniformly and stays in the reported residual.
//!
//! The system is solved with Jacobi-preconditioned conjugate gradients to a residual of
//! [`TOLERANCE`] in alpha units, |r_P| dt / (eps_new V_P): the largest error of alpha that
//! the remaining mismatch can cause in one step. The liquid volume does not depend on it
//! (the transport is in flux form whatever the flux is).

use crate::dict::fmt_g;
use crate::foam::parallel::Op;
use crate::foam::{Mesh, Result};

/// Largest remaining mismatch, in alpha units (see the module documentation).
pub const TOLERANCE: f64 = 1e-12;

/// Iteration cap of the conjugate gradients.
const MAX_ITER: usize = 5000;

/// What the correction does on a boundary patch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PatchKind {
    /// The pressure is imposed: psi = 0, the flux through the patch is corrected.
    Open,
    /// The flux is kept (walls, fixed-velocity inlets, symmetry, wedge, empty).
    Closed,
    /// A cyclic patch: coupled to the cells across.
    Cyclic,
    /// A processor patch of a parallel run: coupled to the cells across on the neighbour
    /// rank.
    Processor,
}

/// The correction's matrix and work arrays.
pub struct FluxCorrection {
    patches: Vec<PatchKind>,
    /// a_f on every face (0 on closed patches).
    coeff: Vec<f64>,
    /// Jacobi preconditioner: 1 / sum_f a_f.
    rdiag: Vec<f64>,
    /// At least one open patch: the matrix is definite.
    definite: bool,
    psi: Vec<f64>,
    res: Vec<f64>,
    dir: Vec<f64>,
    a_dir: Vec<f64>,
    z: Vec<f64>,
    /// Face-indexed values across the processor patches.
    across: Vec<f64>,
}

/// Statistics of one correction, in alpha units.
#[derive(Debug, Clone, Copy)]
pub struct CorrectionPerf {
    /// The mismatch of the incoming flux.
    pub initial: f64,
    /// The mismatch of the corrected flux.
    pub fin: f64,
    /// Conjugate-gradient iterations.
    pub iterations: usize,
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl FluxCorrection {
    /// The matrix of `mesh` with the kind of each of its patches.
    pub fn new(mesh: &Mesh, patches: Vec<PatchKind>) -> FluxCorrection {
        let (nc, nf) = (mesh.n_cells, mesh.n_faces);
        let mut coeff = vec![0.0; nf];
        let mut sum = vec![0.0; nc];
        for f in 0..mesh.n_internal_faces {
            let (o, n) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
            coeff[f] = mesh.mag_face_areas[f] / dist(mesh.cell_centres[n], mesh.cell_centres[o]);
            sum[o] += coeff[f];
            sum[n] += coeff[f];
        }
        for (p, kind) in mesh.patches.iter().zip(&patches) {
            for (i, f) in p.faces().enumerate() {
                let cell = p.face_cells[i] as usize;
                let d = match kind {
                    PatchKind::Closed => continue,
                    PatchKind::Open => dist(mesh.face_centres[f], mesh.cell_centres[cell]),
                    PatchKind::Cyclic | PatchKind::Processor => dist(p.delta[i], [0.0; 3]),
                };
                coeff[f] = mesh.mag_face_areas[f] / d;
                sum[cell] += coeff[f];
            }
        }
        let rdiag = sum
            .iter()
            .map(|s| if *s > 0.0 { 1.0 / s } else { 0.0 })
            .collect();
        let cells = || vec![0.0; nc];
        FluxCorrection {
            across: if patches.contains(&PatchKind::Processor) {
                vec![0.0; nf]
            } else {
                Vec::new()
            },
            definite: patches.contains(&PatchKind::Open),
            patches,
            coeff,
            rdiag,
            psi: cells(),
            res: cells(),
            dir: cells(),
            a_dir: cells(),
            z: cells(),
        }
    }

    /// out = L x: the net outflow of the flux a_f (x_P - x_N) of each cell (positive
    /// semi-definite; psi = 0 beyond the open patches).
    fn apply(&mut self, mesh: &Mesh, x: &[f64], out: &mut [f64]) -> Result<()> {
        self.fetch_across(mesh, x)?;
        out.iter_mut().for_each(|o| *o = 0.0);
        for f in 0..mesh.n_internal_faces {
            let (o, n) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
            let q = self.coeff[f] * (x[o] - x[n]);
            out[o] += q;
            out[n] -= q;
        }
        for (p, kind) in mesh.patches.iter().zip(&self.patches) {
            for (i, f) in p.faces().enumerate() {
                let cell = p.face_cells[i] as usize;
                match kind {
                    PatchKind::Closed => {}
                    PatchKind::Open => out[cell] += self.coeff[f] * x[cell],
                    PatchKind::Cyclic => {
                        let across = p.cyclic.as_ref().expect("a cyclic patch").neighbour_cells[i];
                        out[cell] += self.coeff[f] * (x[cell] - x[across as usize]);
                    }
                    PatchKind::Processor => out[cell] += self.coeff[f] * (x[cell] - self.across[f]),
                }
            }
        }
        Ok(())
    }

    /// The values of `x` across the processor patches into `self.across`.
    fn fetch_across(&mut self, mesh: &Mesh, x: &[f64]) -> Result<()> {
        if self.across.is_empty() {
            return Ok(());
        }
        mesh.comms.processor_neighbour(mesh, x, &mut self.across)
    }

    /// The mismatch sum_f phi_f + V (eps_new - eps_old)/dt of each cell into `out`.
    fn mismatch(
        mesh: &Mesh,
        phi: &[f64],
        eps_old: &[f64],
        eps_new: &[f64],
        dt: f64,
        out: &mut [f64],
    ) {
        super::mules::face_sum(mesh, phi, out);
        for c in 0..mesh.n_cells {
            out[c] += mesh.cell_volumes[c] * (eps_new[c] - eps_old[c]) / dt;
        }
    }

    /// The largest |r_P| dt / (eps_new V_P), over all ranks.
    fn alpha_units(mesh: &Mesh, r: &[f64], eps_new: &[f64], dt: f64) -> Result<f64> {
        let local = r
            .iter()
            .zip(eps_new)
            .zip(mesh.cell_volumes)
            .map(|((r, e), v)| (r * dt / (e * v)).abs())
            .fold(0.0, f64::max);
        mesh.comms.reduced(local, Op::Max)
    }

    /// Correct `phi` (face-indexed, all faces) so that its divergence is
    /// -(eps_new - eps_old)/dt.
    pub fn correct(
        &mut self,
        mesh: &Mesh,
        phi: &mut [f64],
        eps_old: &[f64],
        eps_new: &[f64],
        dt: f64,
    ) -> Result<CorrectionPerf> {
        let nc = mesh.n_cells;
        let comms = mesh.comms;
        let definite = comms.reduced(f64::from(u8::from(self.definite)), Op::Max)? > 0.0;
        // L psi = -mismatch: res = b - L psi with psi = 0
        let mut res = std::mem::take(&mut self.res);
        Self::mismatch(mesh, phi, eps_old, eps_new, dt, &mut res);
        let initial = Self::alpha_units(mesh, &res, eps_new, dt)?;
        res.iter_mut().for_each(|r| *r = -*r);
        if !definite {
            // Only the part with zero sum can be removed
            let mut sums = [mesh.cell_volumes.iter().sum(), res.iter().sum::<f64>()];
            comms.reduce(&mut sums, Op::Sum)?;
            let mean = sums[1] / sums[0];
            for (r, v) in res.iter_mut().zip(mesh.cell_volumes) {
                *r -= mean * v;
            }
        }
        self.psi.iter_mut().for_each(|x| *x = 0.0);
        let mut iterations = 0;
        let mut rz = 0.0;
        while iterations < MAX_ITER && Self::alpha_units(mesh, &res, eps_new, dt)? > TOLERANCE {
            for c in 0..nc {
                self.z[c] = self.rdiag[c] * res[c];
            }
            let rz_new = comms.reduced(dot(&res, &self.z), Op::Sum)?;
            if iterations == 0 {
                self.dir.copy_from_slice(&self.z);
            } else {
                let beta = rz_new / rz;
                for c in 0..nc {
                    self.dir[c] = self.z[c] + beta * self.dir[c];
                }
            }
            rz = rz_new;
            let (mut a_dir, dir) = (
                std::mem::take(&mut self.a_dir),
                std::mem::take(&mut self.dir),
            );
            self.apply(mesh, &dir, &mut a_dir)?;
            self.dir = dir;
            let d_ad = comms.reduced(dot(&self.dir, &a_dir), Op::Sum)?;
            if d_ad <= 0.0 {
                self.a_dir = a_dir;
                break;
            }
            let step = rz / d_ad;
            for c in 0..nc {
                self.psi[c] += step * self.dir[c];
                res[c] -= step * a_dir[c];
            }
            self.a_dir = a_dir;
            iterations += 1;
        }

        // phi' = phi + (flux of a_f grad psi): outward flux of each face cell a_f (psi_P - psi_N)
        let psi = std::mem::take(&mut self.psi);
        self.fetch_across(mesh, &psi)?;
        self.psi = psi;
        for f in 0..mesh.n_internal_faces {
            let (o, n) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
            phi[f] += self.coeff[f] * (self.psi[o] - self.psi[n]);
        }
        for (p, kind) in mesh.patches.iter().zip(&self.patches) {
            for (i, f) in p.faces().enumerate() {
                let cell = p.face_cells[i] as usize;
                match kind {
                    PatchKind::Closed => {}
                    PatchKind::Open => phi[f] += self.coeff[f] * self.psi[cell],
                    PatchKind::Cyclic => {
                        let across = p.cyclic.as_ref().expect("a cyclic patch").neighbour_cells[i];
                        phi[f] += self.coeff[f] * (self.psi[cell] - self.psi[across as usize]);
                    }
                    PatchKind::Processor => {
                        phi[f] += self.coeff[f] * (self.psi[cell] - self.across[f]);
                    }
                }
            }
        }
        Self::mismatch(mesh, phi, eps_old, eps_new, dt, &mut res);
        let fin = Self::alpha_units(mesh, &res, eps_new, dt)?;
        self.res = res;
        println!(
            "VOF flux correction (d(eps_f)/dt of this step): mismatch in alpha units: initial {}, final {}, {} iterations",
            fmt_g(initial),
            fmt_g(fin),
            iterations
        );
        Ok(CorrectionPerf {
            initial,
            fin,
            iterations,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vof::mules_explicit::tests::row;

    /// A closed row of 6 unit cells, no flux, grains moving from cells 1-2 to cells 3-4 in a
    /// step of 0.1: the corrected flux carries exactly the displaced fluid, (eps_new -
    /// eps_old) V / dt out of the cells the grains enter.
    #[test]
    fn flux_matches_the_change_of_eps() {
        let mesh = row(6);
        let eps_old = [1.0, 0.6, 0.7, 1.0, 1.0, 1.0];
        let eps_new = [1.0, 1.0, 1.0, 0.6, 0.7, 1.0];
        let mut phi = vec![0.0; mesh.n_faces];
        let mut fc = FluxCorrection::new(&mesh, Vec::new());
        let perf = fc
            .correct(&mesh, &mut phi, &eps_old, &eps_new, 0.1)
            .unwrap();
        assert!((perf.initial - 0.4 / 0.6).abs() < 1e-12, "{perf:?}");
        assert!(perf.fin <= TOLERANCE, "{perf:?}");
        // face i|i+1 carries the fluid volume that left cells 0..=i: 0, -4, -7, -3, 0 per s
        let expect = [0.0, -4.0, -7.0, -3.0, 0.0];
        for (f, e) in phi.iter().zip(expect) {
            assert!((f - e).abs() < 1e-9, "{phi:?}");
        }
    }

    /// Grains appearing in a closed row cannot be made room for: the part with a non-zero
    /// sum stays in the residual, spread over the volume.
    #[test]
    fn incompatible_change_is_left_uniform() {
        let mesh = row(4);
        let eps_old = [1.0; 4];
        let eps_new = [1.0, 0.6, 1.0, 1.0];
        let mut phi = vec![0.0; mesh.n_faces];
        let perf = FluxCorrection::new(&mesh, Vec::new())
            .correct(&mesh, &mut phi, &eps_old, &eps_new, 1.0)
            .unwrap();
        // mean mismatch -0.4/4 = -0.1 per unit volume, at eps_new = 0.6 in alpha units 1/6
        assert!((perf.fin - 0.1 / 0.6).abs() < 1e-12, "{perf:?}");
    }
}
