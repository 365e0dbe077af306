//! `smoothingModel constDiffSmoothing;` (CFDEMcoupling's constDiffSmoothing): one implicit
//! Euler step of the diffusion equation dx/dt = D laplacian(x) with D = smoothingLength^2 /
//! deltaT, i.e. for each cell c
//!
//! ```text
//! V_c x_c + L^2 sum_f a_f (x_c - x_nb(f)) = V_c x0_c,     a_f = |S_f| / |d_f|
//! ```
//!
//! (L the smoothing length; zero flux through boundary faces). The matrix is symmetric
//! positive definite and an M-matrix: the smoothed field is a weighted mean of the original
//! one with non-negative weights, so a field in [m, M] stays in [m, M] (a void fraction in
//! [alphaMin, 1] needs no bounding) and the sum of the rows gives sum V x = sum V x0.
//! Solved with Jacobi-preconditioned conjugate gradients from x0, until the residual is
//! below 1e-14 of the right-hand side and the integral is kept to 1e-14 relative. The time
//! step cancels: D deltaT = L^2. In a parallel run the faces of the processor patches are
//! terms of the sum like internal faces (x_nb from the rank across, exchanged once per
//! product A p), and the dot products, the norms and the integral are summed over the
//! ranks, so every rank takes the same decisions and the same number of iterations.
//!
//! `constDiffSmoothingProps { lowerLimit 0.1; upperLimit 1e10; smoothingLength 0.006; }`:
//! the smoothed void fraction is clipped to [lowerLimit, upperLimit] (CFDEMcoupling's
//! meaning); clipping changes the solid volume, and
//! [`super::smoothen_void_fraction`] reports by how much.

use super::{DiffusionMesh, SmoothingError, SmoothingModel};
use crate::foam::parallel::Op;

/// The settings (constDiffSmoothingProps).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstDiffSmoothingProps {
    /// Lower bound of the smoothed void fraction.
    pub lower_limit: f64,
    /// Upper bound of the smoothed void fraction.
    pub upper_limit: f64,
    /// The diffusion length L (m): D = L^2 / deltaT.
    pub smoothing_length: f64,
}

impl Default for ConstDiffSmoothingProps {
    /// CFDEMcoupling's tutorial values (lowerLimit 0.1, upperLimit 1e10); the smoothing
    /// length has no default there and must be given.
    fn default() -> Self {
        ConstDiffSmoothingProps {
            lower_limit: 0.1,
            upper_limit: 1e10,
            smoothing_length: f64::NAN,
        }
    }
}

/// Relative tolerance of the conjugate gradients (residual and integral).
const TOLERANCE: f64 = 1e-14;
/// Relative residual at which the iterations stop whatever the integral: the recursive
/// residual is then far below the rounding of the solution.
const ROUNDING: f64 = 1e-18;
/// Iteration cap (the condition number is about 1 + 4 d L^2 / h^2 in d dimensions: a few
/// tens of iterations for L of a few cells).
const MAX_ITERATIONS: usize = 5000;

/// constDiffSmoothing with its work arrays.
#[derive(Debug, Clone)]
pub struct ConstDiffSmoothing {
    props: ConstDiffSmoothingProps,
    diag: Vec<f64>,
    r: Vec<f64>,
    z: Vec<f64>,
    p: Vec<f64>,
    q: Vec<f64>,
    /// Face-indexed values across the processor patches (parallel runs).
    across: Vec<f64>,
}

impl ConstDiffSmoothing {
    /// The model; the smoothing length must be positive and lowerLimit < upperLimit.
    pub fn new(props: ConstDiffSmoothingProps) -> Result<Self, SmoothingError> {
        // written so that NaN fails too
        if !(props.smoothing_length > 0.0 && props.smoothing_length.is_finite()) {
            return Err(SmoothingError::BadSetting {
                setting: "smoothingLength",
                value: props.smoothing_length,
                requirement: "a positive length in m (e.g. 2 to 3 cell sizes)",
            });
        }
        if props.lower_limit.partial_cmp(&props.upper_limit) != Some(std::cmp::Ordering::Less) {
            return Err(SmoothingError::BadSetting {
                setting: "lowerLimit",
                value: props.lower_limit,
                requirement: "below upperLimit",
            });
        }
        Ok(ConstDiffSmoothing {
            props,
            diag: Vec::new(),
            r: Vec::new(),
            z: Vec::new(),
            p: Vec::new(),
            q: Vec::new(),
            across: Vec::new(),
        })
    }

    /// q = A p with A = V + L^2 (graph Laplacian); `across` receives the values of p across
    /// the processor patches (collective in a parallel run).
    fn apply(mesh: &DiffusionMesh, l2: f64, p: &[f64], q: &mut [f64], across: &mut [f64]) {
        for ((q, v), p) in q.iter_mut().zip(&mesh.volumes).zip(p) {
            *q = v * p;
        }
        for &(a, b, k) in &mesh.faces {
            let flux = l2 * k * (p[a] - p[b]);
            q[a] += flux;
            q[b] -= flux;
        }
        if let Some(proc) = &mesh.processor {
            mesh.fetch_across(p, across);
            for &(c, f, k) in &proc.faces {
                q[c] += l2 * k * (p[c] - across[f]);
            }
        }
    }

    /// (r.z, r.r, sum V x) over all ranks.
    fn sums(&self, mesh: &DiffusionMesh, x: &[f64]) -> [f64; 3] {
        let mut s = [
            dot(&self.r, &self.z),
            dot(&self.r, &self.r),
            mesh.integral(x),
        ];
        mesh.reduce(&mut s, Op::Sum);
        s
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a * b).sum()
}

impl SmoothingModel for ConstDiffSmoothing {
    fn is_active(&self) -> bool {
        true
    }

    fn smoothen(&mut self, mesh: &DiffusionMesh, x: &mut [f64]) -> usize {
        let n = mesh.n_cells();
        let l2 = self.props.smoothing_length * self.props.smoothing_length;
        self.diag.clear();
        self.diag.extend_from_slice(&mesh.volumes);
        for &(a, b, k) in &mesh.faces {
            self.diag[a] += l2 * k;
            self.diag[b] += l2 * k;
        }
        if let Some(proc) = &mesh.processor {
            for &(c, _, k) in &proc.faces {
                self.diag[c] += l2 * k;
            }
        }
        let scale: f64 = mesh
            .volumes
            .iter()
            .zip(x.iter())
            .map(|(v, x)| (v * x).abs())
            .sum();
        let mut global = [mesh.integral(x), scale];
        mesh.reduce(&mut global, Op::Sum);
        let [target, scale] = global;
        if scale == 0.0 {
            return 0;
        }
        let b_norm = scale; // >= the 2-norm of b = V x0
        for w in [&mut self.r, &mut self.z, &mut self.p, &mut self.q] {
            w.resize(n, 0.0);
        }
        self.across.resize(mesh.n_faces(), 0.0);
        // r = b - A x0 = -L^2 (Laplacian x0)
        Self::apply(mesh, l2, x, &mut self.q, &mut self.across);
        for c in 0..n {
            self.r[c] = mesh.volumes[c] * x[c] - self.q[c];
            self.z[c] = self.r[c] / self.diag[c];
        }
        self.p.copy_from_slice(&self.z);
        let [mut rz, mut rr, mut integral] = self.sums(mesh, x);
        let mut it = 0;
        while it < MAX_ITERATIONS {
            let residual = rr.sqrt();
            let converged =
                residual <= TOLERANCE * b_norm && (integral - target).abs() <= TOLERANCE * scale;
            // below ROUNDING the iterations only chase rounding errors (and rz and p.q
            // would underflow towards a division by zero)
            if converged || residual <= ROUNDING * b_norm || rz <= 0.0 {
                break;
            }
            Self::apply(mesh, l2, &self.p, &mut self.q, &mut self.across);
            let mut pq = [dot(&self.p, &self.q)];
            mesh.reduce(&mut pq, Op::Sum);
            let [pq] = pq;
            if pq <= 0.0 {
                break;
            }
            let alpha = rz / pq;
            for c in 0..n {
                x[c] += alpha * self.p[c];
                self.r[c] -= alpha * self.q[c];
                self.z[c] = self.r[c] / self.diag[c];
            }
            let rz_new;
            [rz_new, rr, integral] = self.sums(mesh, x);
            let beta = rz_new / rz;
            rz = rz_new;
            for c in 0..n {
                self.p[c] = self.z[c] + beta * self.p[c];
            }
            it += 1;
        }
        it
    }

    fn limits(&self) -> (f64, f64) {
        (self.props.lower_limit, self.props.upper_limit)
    }
}
