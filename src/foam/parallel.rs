//! Parallel runs of a decomposed case (`mpirun -np N cfdemSolverVOF -parallel`) through
//! OpenFOAM's Pstream: argList initialises MPI (Debian's libPstream for Open MPI) when the
//! case is opened. The values of the cells across processor patches come from OpenFOAM's
//! evaluation of processor patches, the face synchronisation from syncTools, the global
//! sums and extrema from OpenFOAM's reduce: no transport of the solver's own.
//!
//! Every exchange is collective: all ranks make the same calls in the same order (the VOF
//! is the same code on every rank, and its branches depend on global values only).

use std::ptr::NonNull;

use super::{check, ffi, sh, Mesh, Result, SHIM};

/// How the values of the ranks are combined (OpenFOAM's sumOp, minOp, maxOp).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Op {
    /// The sum, master first (gSum).
    Sum,
    /// The smallest value (gMin).
    Min,
    /// The largest value (gMax).
    Max,
}

/// The other ranks of a parallel run, as the mesh sees them: none in a serial run (every
/// operation is then the identity), else the open case whose processor patches connect
/// this rank's subdomain with its neighbours'.
#[derive(Debug, Clone, Copy, Default)]
pub struct Comms {
    case: Option<NonNull<ffi::FoamCase>>,
}

impl Comms {
    /// A serial run (also: meshes made without OpenFOAM, in unit tests).
    pub fn serial() -> Comms {
        Comms { case: None }
    }

    /// The communication of an open case: parallel when OpenFOAM runs in parallel.
    pub(super) fn of(case: NonNull<ffi::FoamCase>) -> Comms {
        Comms {
            case: par_run().then_some(case),
        }
    }

    /// Whether this is a parallel run.
    pub fn parallel(&self) -> bool {
        self.case.is_some()
    }

    /// Combine `values` of all ranks element by element (in place, on every rank).
    pub fn reduce(&self, values: &mut [f64], op: Op) -> Result<()> {
        if self.case.is_none() || values.is_empty() {
            return Ok(());
        }
        let op = match op {
            Op::Sum => 0,
            Op::Min => 1,
            Op::Max => 2,
        };
        let n = i32::try_from(values.len()).expect("a handful of values");
        // SAFETY: n values; a collective call made by every rank.
        check(unsafe { sh().foam_reduce(values.as_mut_ptr(), n, op) })
    }

    /// One value combined over the ranks.
    pub fn reduced(&self, value: f64, op: Op) -> Result<f64> {
        let mut v = [value];
        self.reduce(&mut v, op)?;
        Ok(v[0])
    }

    /// The values of the cells across the processor patches of the cell field `cells`,
    /// written into `out` (face-indexed) at the processor patches' faces.
    pub fn processor_neighbour(&self, mesh: &Mesh, cells: &[f64], out: &mut [f64]) -> Result<()> {
        let Some(case) = self.case else { return Ok(()) };
        assert!(cells.len() == mesh.n_cells && out.len() == mesh.n_faces);
        // SAFETY: arrays of the mesh's sizes; the shim writes only processor-patch faces
        // and touches its own work field, not the case's fields Rust borrows.
        check(unsafe {
            sh().foam_processor_neighbour(case.as_ptr(), cells.as_ptr(), 1, out.as_mut_ptr())
        })
    }

    /// [`Comms::processor_neighbour`] for a vector field.
    pub fn processor_neighbour_vector(
        &self,
        mesh: &Mesh,
        cells: &[[f64; 3]],
        out: &mut [[f64; 3]],
    ) -> Result<()> {
        let Some(case) = self.case else { return Ok(()) };
        assert!(cells.len() == mesh.n_cells && out.len() == mesh.n_faces);
        // SAFETY: as processor_neighbour, 3 doubles a value.
        check(unsafe {
            sh().foam_processor_neighbour(
                case.as_ptr(),
                cells.as_ptr() as *const f64,
                3,
                out.as_mut_ptr() as *mut f64,
            )
        })
    }

    /// Both sides of every coupled face take the smaller of their two values (syncTools::
    /// syncFaceList with minEqOp; `faces` face-indexed, all faces).
    pub fn sync_face_min(&self, mesh: &Mesh, faces: &mut [f64]) -> Result<()> {
        let Some(case) = self.case else { return Ok(()) };
        assert!(faces.len() == mesh.n_faces);
        // SAFETY: n_faces values.
        check(unsafe { sh().foam_sync_face_min(case.as_ptr(), faces.as_mut_ptr()) })
    }
}

/// Every rank's `local` values concatenated in rank order, on every rank (Pstream's
/// gatherList and scatterList through the shim); `local` itself in a serial run. Collective.
pub fn allgather(local: &[f64]) -> Result<Vec<f64>> {
    if !par_run() {
        return Ok(local.to_vec());
    }
    let mut n = [local.len() as f64];
    // SAFETY: one value; collective.
    check(unsafe { sh().foam_reduce(n.as_mut_ptr(), 1, 0) })?;
    let total = n[0] as usize;
    let mut out = vec![0.0; total];
    let (n_local, n_total) = (i32::try_from(local.len()), i32::try_from(total));
    let (Ok(n_local), Ok(n_total)) = (n_local, n_total) else {
        return Err(super::FoamError {
            message: format!("allgather of {total} values: more than 2^31"),
        });
    };
    // SAFETY: `local` has n_local values, `out` n_total; collective.
    check(unsafe { sh().foam_allgather(local.as_ptr(), n_local, out.as_mut_ptr(), n_total) })?;
    Ok(out)
}

/// Sum `values` (the same length on every rank) over the ranks element by element, the same
/// bits on every rank (Pstream's listCombineGather and listCombineScatter); nothing in a
/// serial run. Collective.
pub fn sum_list(values: &mut [f64]) -> Result<()> {
    if !par_run() || values.is_empty() {
        return Ok(());
    }
    let Ok(n) = i32::try_from(values.len()) else {
        return Err(super::FoamError {
            message: format!("sum of {} values: more than 2^31", values.len()),
        });
    };
    // SAFETY: n values; collective.
    check(unsafe { sh().foam_sum_list(values.as_mut_ptr(), n) })
}

/// The file `rel_path` of the case at `path` ([`super::Case::file`]); in a parallel run,
/// where `processor<N>/` has no such file, the undecomposed case's (as OpenFOAM reads its
/// constant/ and system/ dictionaries).
pub fn case_file(path: &str, rel_path: &str) -> std::path::PathBuf {
    let own = std::path::Path::new(path).join(rel_path);
    if own.exists() || !par_run() {
        return own;
    }
    match std::path::Path::new(path).parent() {
        Some(root) if root.join(rel_path).exists() => root.join(rel_path),
        _ => own,
    }
}

impl super::Case {
    /// Set eps_f of the cells and, in a parallel run, evaluate voidfraction's processor
    /// patches (the values across that interpolation to the faces reads).
    pub fn set_voidfraction(&mut self, eps: &[f64]) -> Result<()> {
        self.voidfraction_mut().copy_from_slice(eps);
        // SAFETY: the open case; collective in a parallel run.
        check(unsafe { sh().foam_voidfraction_sync(self.ptr()) })
    }
}

/// Whether OpenFOAM runs in parallel (false before a case is opened or without the shim).
pub fn par_run() -> bool {
    // SAFETY: reads Pstream's state.
    matches!(SHIM.get(), Some(Ok(lib)) if unsafe { lib.foam_par_run() } != 0)
}

/// This rank in a parallel run (0, the master, in a serial run).
pub fn rank() -> i32 {
    if !par_run() {
        return 0;
    }
    // SAFETY: reads Pstream's state.
    unsafe { sh().foam_my_proc_no() }
}

/// The number of ranks (1 in a serial run).
pub fn n_ranks() -> i32 {
    if !par_run() {
        return 1;
    }
    // SAFETY: reads Pstream's state.
    unsafe { sh().foam_n_procs() }
}

/// Whether `-parallel` is among OpenFOAM-style arguments.
pub fn parallel_requested(args: &[String]) -> bool {
    args.iter().skip(1).any(|a| a == "-parallel")
}

/// This process's rank as the MPI launcher gave it (Open MPI's OMPI_COMM_WORLD_RANK, or
/// PMIx's PMIX_RANK), for what runs before OpenFOAM initialises MPI; `None` outside mpirun.
pub fn launcher_rank() -> Option<i32> {
    ["OMPI_COMM_WORLD_RANK", "PMIX_RANK"]
        .iter()
        .find_map(|v| std::env::var(v).ok()?.parse().ok())
}

/// Send this process's standard output to /dev/null: the log of a parallel run comes from
/// the master alone, as OpenFOAM's Info does (errors still go to standard error).
pub fn silence_stdout() {
    use std::io::Write;
    let _ = std::io::stdout().flush();
    let Ok(null) = std::fs::OpenOptions::new().write(true).open("/dev/null") else {
        return;
    };
    use std::os::unix::io::AsRawFd;
    // SAFETY: dup2 of two valid descriptors; fd 1 then refers to /dev/null.
    unsafe {
        libc::dup2(null.as_raw_fd(), libc::STDOUT_FILENO);
    }
}

/// End a parallel run as OpenFOAM does (MPI_Finalize for status 0, MPI_Abort otherwise,
/// which ends the other ranks too); returns without doing anything in a serial run.
pub fn exit_if_parallel(code: i32) {
    if !par_run() {
        return;
    }
    use std::io::Write;
    let _ = std::io::stdout().flush();
    let _ = std::io::stderr().flush();
    // SAFETY: ends the process; nothing of Rust's is used afterwards.
    unsafe { sh().foam_exit(code) };
}
