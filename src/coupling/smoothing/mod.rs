//! Smoothing of the exchange fields (smoothingModel), as CFDEMcoupling's: the void
//! fraction, the implicit drag coefficient Ksl with its momentum Ksl*Us and the explicit force
//! density are diffused over the fluid mesh before the fluid sees them, so that a particle
//! entering a cell does not change that one cell's fields in one step. Selected at run time
//! by name with [`new_model`]:
//!
//! | name | file | smoothing |
//! |---|---|---|
//! | `off` | `off.rs` | none (the default) |
//! | `constDiffSmoothing` | `const_diff.rs` | one implicit diffusion step, D = smoothingLength^2 / deltaT |
//!
//! The diffusion runs on the mesh graph ([`DiffusionMesh`]): cells, their volumes and the
//! internal and cyclic faces with the two-point coefficient |S_f| / |d_f| (d_f from centre to
//! centre, across a cyclic face to the image of the neighbour). Boundary faces carry no flux.
//! Every face term appears in its two cells with opposite signs, so the integral
//! sum_c V_c x_c of each field is kept (to the solver tolerance, 1e-14 relative).
//!
//! In a parallel run (`-parallel`) the faces of the processor patches couple the two sides
//! like internal faces: d_f is the patch's `fvPatch::delta()` (face cell to the cell across,
//! the same vector with the opposite sign on the two ranks), the values across come from
//! OpenFOAM's processor-patch evaluation ([`crate::foam::parallel::Comms`], as the VOF's flux
//! correction gets them), and the sums of the conjugate gradients, the integrals and the
//! reported numbers are reduced over the ranks: the iteration of the undecomposed mesh, up
//! to the order of the sums, and the integrals kept over all ranks.

mod const_diff;
mod off;

pub use const_diff::{ConstDiffSmoothing, ConstDiffSmoothingProps};
pub use off::Off;

use crate::foam::parallel::{exit_if_parallel, rank, Comms, Op};
use crate::foam::{CouplingFields, FoamError, Mesh};

/// The names [`new_model`] accepts.
pub const MODEL_NAMES: &[&str] = &["off", "constDiffSmoothing"];

/// The cells of the fluid mesh and the faces between them that the diffusion uses.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DiffusionMesh {
    /// Cell volumes.
    pub volumes: Vec<f64>,
    /// Faces between two cells: (cell a, cell b, |S_f| / |d_f|), each face once.
    pub faces: Vec<(usize, usize, f64)>,
    /// A parallel run: the faces to the cells of the other ranks (`None` in a serial run).
    pub processor: Option<ProcessorFaces>,
}

/// The faces of a rank's processor patches, whose cells across are on the neighbour ranks.
#[derive(Debug, Clone)]
pub struct ProcessorFaces {
    /// The rank's mesh, for the exchange of the values across (OpenFOAM's processor-patch
    /// evaluation) and the reductions.
    mesh: Mesh,
    /// (cell, face, |S_f| / |d_f|): the face cell, the face's index in the mesh (where the
    /// value across is), the coefficient.
    pub faces: Vec<(usize, usize, f64)>,
}

impl PartialEq for ProcessorFaces {
    fn eq(&self, other: &Self) -> bool {
        self.faces == other.faces
    }
}

impl DiffusionMesh {
    /// The graph of OpenFOAM's mesh: its internal faces and its translational cyclic faces
    /// (each pair once, from the patch of lower index). Other boundary faces (walls,
    /// inlets, outlets, empty) carry no flux.
    pub fn from_mesh(mesh: &Mesh) -> Self {
        let c = mesh.cell_centres;
        let dist = |a: [f64; 3], b: [f64; 3]| -> f64 {
            (0..3).map(|d| (a[d] - b[d]).powi(2)).sum::<f64>().sqrt()
        };
        let mut faces = Vec::with_capacity(mesh.n_internal_faces);
        for f in 0..mesh.n_internal_faces {
            let (o, n) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
            faces.push((o, n, mesh.mag_face_areas[f] / dist(c[o], c[n])));
        }
        for (pi, p) in mesh.patches.iter().enumerate() {
            let Some(cyclic) = p.cyclic.filter(|cy| cy.parallel && pi < cy.neighbour_patch) else {
                continue;
            };
            let other = &mesh.patches[cyclic.neighbour_patch];
            for i in 0..p.size {
                let (o, n) = (p.face_cells[i] as usize, cyclic.neighbour_cells[i] as usize);
                // the neighbour's image next to this side: shifted by this face centre minus
                // the partner's
                let (fa, fb) = (
                    mesh.face_centres[p.start + i],
                    mesh.face_centres[other.start + i],
                );
                let image = std::array::from_fn(|d| c[n][d] + fa[d] - fb[d]);
                faces.push((o, n, mesh.mag_face_areas[p.start + i] / dist(c[o], image)));
            }
        }
        DiffusionMesh {
            volumes: mesh.cell_volumes.to_vec(),
            faces,
            processor: mesh
                .comms
                .parallel()
                .then(|| ProcessorFaces::from_mesh(mesh)),
        }
    }

    /// Number of cells.
    pub fn n_cells(&self) -> usize {
        self.volumes.len()
    }

    /// sum_c V_c x_c of this rank's cells.
    pub fn integral(&self, x: &[f64]) -> f64 {
        self.volumes.iter().zip(x).map(|(v, x)| v * x).sum()
    }

    /// The number of faces of the mesh (the length of the face-indexed values across the
    /// processor patches); 0 in a serial run.
    pub fn n_faces(&self) -> usize {
        self.processor.as_ref().map_or(0, |p| p.mesh.n_faces)
    }

    /// The ranks of a parallel run (serial: every reduction is the identity).
    fn comms(&self) -> Comms {
        self.processor
            .as_ref()
            .map_or_else(Comms::serial, |p| p.mesh.comms)
    }

    /// `values` combined over the ranks element by element, in place (nothing in a serial
    /// run). Collective.
    pub fn reduce(&self, values: &mut [f64], op: Op) {
        or_abort(self.comms().reduce(values, op));
    }

    /// The values of `x` in the cells across the processor patches, into the face-indexed
    /// `across` (nothing in a serial run). Collective.
    pub fn fetch_across(&self, x: &[f64], across: &mut [f64]) {
        if let Some(p) = &self.processor {
            or_abort(p.mesh.comms.processor_neighbour(&p.mesh, x, across));
        }
    }
}

impl ProcessorFaces {
    /// The translational processor patches of `mesh` (processor, and processorCyclic of a
    /// translational cyclic pair; a rotational one carries no flux, as a rotational cyclic
    /// patch in a serial run).
    fn from_mesh(mesh: &Mesh) -> ProcessorFaces {
        let mut faces = Vec::new();
        for p in &mesh.patches {
            if !p.processor.is_some_and(|pr| pr.parallel) {
                continue;
            }
            for (i, f) in p.faces().enumerate() {
                let d = p.delta[i];
                let dist = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                if dist > 0.0 {
                    faces.push((p.face_cells[i] as usize, f, mesh.mag_face_areas[f] / dist));
                }
            }
        }
        ProcessorFaces {
            mesh: mesh.clone(),
            faces,
        }
    }
}

/// The result of a collective exchange of a parallel run. Its failure (an OpenFOAM error
/// in the shim, not expected) leaves the ranks out of step, the others waiting in the
/// exchange: the run is ended as after any error of a parallel run (MPI_Abort, which ends
/// the other ranks too), with the error on standard error. A serial run never gets here
/// (its exchanges do nothing).
fn or_abort<T>(r: Result<T, FoamError>) -> T {
    match r {
        Ok(v) => v,
        Err(e) => {
            eprintln!(
                "\n--> cfdemSolverVOF: error (rank {}):\n    smoothingModel: an exchange with the other ranks failed: {e}\n",
                rank()
            );
            exit_if_parallel(1);
            std::process::exit(1)
        }
    }
}

/// A smoothing model: diffuses per-volume fields over the mesh, keeping their integrals.
pub trait SmoothingModel {
    /// Whether the model changes the fields (`off`: no, the caller skips the work).
    fn is_active(&self) -> bool;

    /// Smooth the per-volume field `x` (one value per cell) in place, keeping sum_c V_c x_c. Returns the solver iterations taken.
    fn smoothen(&mut self, mesh: &DiffusionMesh, x: &mut [f64]) -> usize;

    /// The bounds (lowerLimit, upperLimit) of the smoothed void fraction.
    fn limits(&self) -> (f64, f64);
}

/// Why a smoothing model cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SmoothingError {
    /// No model of that name.
    #[error("unknown smoothing model `{name}`; valid models: {}", MODEL_NAMES.join(", "))]
    UnknownModel {
        /// The name asked for.
        name: String,
    },
    /// A setting out of its range.
    #[error("`{setting}` = {value}: must be {requirement}")]
    BadSetting {
        /// The key of constDiffSmoothingProps.
        setting: &'static str,
        /// Its value.
        value: f64,
        /// The valid range.
        requirement: &'static str,
    },
}

/// The model called `name` (one of [`MODEL_NAMES`]) with its settings (used by
/// `constDiffSmoothing` only).
pub fn new_model(
    name: &str,
    props: &ConstDiffSmoothingProps,
) -> Result<Box<dyn SmoothingModel>, SmoothingError> {
    match name {
        "off" => Ok(Box::new(Off)),
        "constDiffSmoothing" => Ok(Box::new(ConstDiffSmoothing::new(*props)?)),
        _ => Err(SmoothingError::UnknownModel {
            name: name.to_string(),
        }),
    }
}

/// What one smoothing of the exchange fields did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SmoothingReport {
    /// Cells whose smoothed void fraction was clipped at lowerLimit or upperLimit.
    pub clipped: usize,
    /// The solid volume sum (1 - eps_f) V added by that clipping (negative: removed), m3.
    pub clipped_solid_volume: f64,
    /// Solver iterations, summed over the fields.
    pub iterations: usize,
    /// The largest change of an integral by the smoothing (before any clipping), relative:
    /// |sum V x_after - sum V x_before| / sum V |x_before| over the fields smoothed.
    pub integral_error: f64,
}

impl SmoothingReport {
    /// Smooth one field and add its iterations and integral change to the report.
    /// The integrals and the error are those of all ranks of a parallel run.
    fn smoothen(&mut self, model: &mut dyn SmoothingModel, mesh: &DiffusionMesh, x: &mut [f64]) {
        let scale: f64 = mesh
            .volumes
            .iter()
            .zip(x.iter())
            .map(|(v, x)| v * x.abs())
            .sum();
        let mut before = [mesh.integral(x), scale];
        mesh.reduce(&mut before, Op::Sum);
        let [before, scale] = before;
        self.iterations += model.smoothen(mesh, x);
        if scale > 0.0 {
            let mut after = [mesh.integral(x)];
            mesh.reduce(&mut after, Op::Sum);
            let error = (after[0] - before).abs() / scale;
            self.integral_error = self.integral_error.max(error);
        }
    }
}

/// Smooth the void fraction `eps` (as the solid fraction 1 - eps_f, whose integral is the
/// particles' volume) and bound it by the model's limits. Without clipping the solid volume
/// is kept; [`SmoothingReport`] says how much the clipping changed it.
pub fn smoothen_void_fraction(
    model: &mut dyn SmoothingModel,
    mesh: &DiffusionMesh,
    eps: &mut [f64],
    work: &mut Vec<f64>,
) -> SmoothingReport {
    let mut report = SmoothingReport::default();
    if !model.is_active() {
        return report;
    }
    work.clear();
    work.extend(eps.iter().map(|e| 1.0 - e));
    report.smoothen(model, mesh, work);
    let (lo, hi) = model.limits();
    for ((e, s), v) in eps.iter_mut().zip(work.iter()).zip(&mesh.volumes) {
        let smoothed = 1.0 - s;
        let bounded = smoothed.clamp(lo, hi);
        if bounded != smoothed {
            report.clipped += 1;
            report.clipped_solid_volume += (smoothed - bounded) * v;
        }
        *e = bounded;
    }
    let mut clipped = [report.clipped as f64, report.clipped_solid_volume];
    mesh.reduce(&mut clipped, Op::Sum);
    report.clipped = clipped[0] as usize;
    report.clipped_solid_volume = clipped[1];
    report
}

/// Smooth the momentum exchange fields: Ksl, the implicit momentum Ksl*Us (per component)
/// and the explicit force density, each keeping its integral; Us is then the smoothed
/// momentum over the smoothed Ksl (a weighted mean of the particles' velocities), so that
/// Ksl*Us keeps its integral too (up to the rounding noise where the smoothed Ksl is tiny or
/// negative, which is set to the bound of the mean or to zero).
pub fn smoothen_exchange(
    model: &mut dyn SmoothingModel,
    mesh: &DiffusionMesh,
    cf: CouplingFields<'_>,
    work: &mut Vec<f64>,
) -> SmoothingReport {
    let mut report = SmoothingReport::default();
    if !model.is_active() {
        return report;
    }
    let mut u_max = [cf
        .us
        .iter()
        .zip(cf.ksl.iter())
        .filter(|(_, k)| **k > 0.0)
        .flat_map(|(u, _)| u.iter().map(|x| x.abs()))
        .fold(0.0, f64::max)];
    mesh.reduce(&mut u_max, Op::Max);
    let [u_max] = u_max;
    let mut momentum: Vec<[f64; 3]> = cf
        .ksl
        .iter()
        .zip(cf.us.iter())
        .map(|(k, u)| u.map(|u| k * u))
        .collect();
    report.smoothen(model, mesh, cf.ksl);
    for d in 0..3 {
        work.clear();
        work.extend(momentum.iter().map(|m| m[d]));
        report.smoothen(model, mesh, work);
        for (m, w) in momentum.iter_mut().zip(work.iter()) {
            m[d] = *w;
        }
        work.clear();
        work.extend(cf.f_explicit.iter().map(|f| f[d]));
        report.smoothen(model, mesh, work);
        for (f, w) in cf.f_explicit.iter_mut().zip(work.iter()) {
            f[d] = *w;
        }
    }
    // |Us| is a weighted mean of the particles' velocities: at most u_max; a larger ratio is
    // rounding noise where the smoothed Ksl is tiny (dividing there could overflow)
    for ((u, k), m) in cf.us.iter_mut().zip(cf.ksl.iter()).zip(&momentum) {
        *u = m.map(|m| {
            if *k > 0.0 && m.abs() <= u_max * k {
                m / k
            } else if *k > 0.0 {
                u_max.copysign(m)
            } else {
                0.0
            }
        });
    }
    report
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chain of `n` unit-area cells of width h (no flux at the two ends).
    fn chain(n: usize, h: f64) -> DiffusionMesh {
        DiffusionMesh {
            volumes: vec![h; n],
            faces: (0..n - 1).map(|i| (i, i + 1, 1.0 / h)).collect(),
            processor: None,
        }
    }

    /// One implicit step from a spike on a long chain: the exact discrete solution decays as
    /// r^|i| with r + 1/r = 2 + h^2 / L^2 and keeps the integral. A time step in D (D dt
    /// != L^2) or L for L^2 changes r.
    #[test]
    fn spike_decays_geometrically() {
        let (n, h, l) = (201, 1e-3, 2.5e-3);
        let mesh = chain(n, h);
        let props = ConstDiffSmoothingProps {
            lower_limit: 0.1,
            upper_limit: 1e10,
            smoothing_length: l,
        };
        let mut model = ConstDiffSmoothing::new(props).unwrap();
        let mut x = vec![0.0; n];
        x[n / 2] = 1.0;
        model.smoothen(&mesh, &mut x);
        let b = 2.0 + h * h / (l * l);
        let r = 0.5 * (b - (b * b - 4.0).sqrt());
        // infinite chain: x_0 = (1 - r) / (1 + r) (sum of x = 1)
        let x0 = (1.0 - r) / (1.0 + r);
        for k in 0..20 {
            let exact = x0 * r.powi(k as i32);
            assert!(
                (x[n / 2 + k] - exact).abs() <= 1e-12 && (x[n / 2 - k] - exact).abs() <= 1e-12,
                "cell {k}: {} vs {exact}",
                x[n / 2 + k]
            );
        }
        assert!((mesh.integral(&x) - h).abs() <= 1e-15 * h);
    }

    /// A smoothing length of 40 cells (condition number ~ 6400) and a field that is zero but
    /// in one cell: the iterations stop without a division by zero (the solver runs with
    /// OpenFOAM's floating-point traps), every value is finite and the integral is kept.
    #[test]
    fn long_smoothing_length_stays_finite() {
        let mesh = chain(400, 1.0);
        let props = ConstDiffSmoothingProps {
            lower_limit: 0.1,
            upper_limit: 1e10,
            smoothing_length: 40.0,
        };
        let mut model = ConstDiffSmoothing::new(props).unwrap();
        let mut x = vec![0.0; 400];
        x[3] = 1e4;
        let it = model.smoothen(&mesh, &mut x);
        assert!(it < 2000, "{it} iterations");
        assert!(x.iter().all(|v| v.is_finite()));
        assert!((mesh.integral(&x) - 1e4).abs() <= 1e-12 * 1e4);
    }

    #[test]
    fn off_changes_nothing() {
        let mesh = chain(5, 1.0);
        let mut model = new_model("off", &ConstDiffSmoothingProps::default()).unwrap();
        let mut eps = vec![0.5, 1.0, 0.4, 1.0, 0.9];
        let before = eps.clone();
        let report = smoothen_void_fraction(model.as_mut(), &mesh, &mut eps, &mut Vec::new());
        assert_eq!(eps, before);
        assert_eq!(report, SmoothingReport::default());
    }

    /// Clipping at lowerLimit (above the smallest eps_f) changes the solid volume by exactly
    /// what the report says.
    #[test]
    fn clipping_is_reported() {
        let mesh = chain(9, 1.0);
        let props = ConstDiffSmoothingProps {
            lower_limit: 0.6,
            upper_limit: 1e10,
            smoothing_length: 0.5,
        };
        let mut model = new_model("constDiffSmoothing", &props).unwrap();
        let mut eps = vec![1.0, 1.0, 1.0, 0.3, 0.3, 0.3, 1.0, 1.0, 1.0];
        let solid = |e: &[f64]| -> f64 { e.iter().map(|e| 1.0 - e).sum() };
        let before = solid(&eps);
        let report = smoothen_void_fraction(model.as_mut(), &mesh, &mut eps, &mut Vec::new());
        assert!(report.clipped > 0);
        assert!(eps.iter().all(|&e| e >= 0.6));
        let change = solid(&eps) - before;
        assert!(
            (change - report.clipped_solid_volume).abs() <= 1e-14,
            "{change} vs {report:?}"
        );
    }

    #[test]
    fn bad_settings() {
        for (l, lo, hi) in [
            (-1e-3, 0.1, 1e10),
            (0.0, 0.1, 1e10),
            (f64::NAN, 0.1, 1e10),
            (1e-3, 1.0, 1.0),
        ] {
            let props = ConstDiffSmoothingProps {
                lower_limit: lo,
                upper_limit: hi,
                smoothing_length: l,
            };
            assert!(matches!(
                new_model("constDiffSmoothing", &props),
                Err(SmoothingError::BadSetting { .. })
            ));
        }
        assert!(matches!(
            new_model("gauss", &ConstDiffSmoothingProps::default()),
            Err(SmoothingError::UnknownModel { .. })
        ));
    }
}
