//! What a parallel run (`mpirun -np N cfdemSolverVOF -parallel` on a case decomposed by
//! decomposePar) does besides the serial one: the log from the master alone, the checks of
//! what is serial for now, the processor directory of this rank for the restart checks.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::foam::parallel::{launcher_rank, parallel_requested, rank, silence_stdout};
use crate::input;

/// Before anything is printed: in a parallel run only the master (rank 0 of the launcher)
/// writes the log; the other ranks' standard output goes to /dev/null.
pub fn quiet_other_ranks(args: &[String]) {
    if parallel_requested(args) && launcher_rank().is_some_and(|r| r != 0) {
        silence_stdout();
    }
}

/// Once OpenFOAM has initialised MPI: the same with OpenFOAM's own rank.
pub fn quiet_other_ranks_now() {
    if rank() != 0 {
        silence_stdout();
    }
}

/// Refuse, before OpenFOAM opens the case, a case that is not decomposed or decomposed for
/// another number of ranks (what a coupled run cannot do in parallel yet: see
/// `coupling::exchange`). Nothing to check in a serial run.
pub fn check_serial_only(args: &[String]) -> Result<()> {
    if !parallel_requested(args) || input::info_only(args) {
        return Ok(());
    }
    let case = input::case_dir(args);
    if case.is_dir() && !case.join("processor0").is_dir() {
        return Err(Error::input(
            "processor0",
            "-parallel",
            "the case is not decomposed: it has no processor directories",
            "run decomposePar first (system/decomposeParDict: numberOfSubdomains N, method \
             simple or hierarchical), then mpirun -np N cfdemSolverVOF -parallel",
        ));
    }
    check_rank_count(&case)
}

/// The number of ranks the launcher started (Open MPI's OMPI_COMM_WORLD_SIZE, or PMIx's
/// PMIX_SIZE); `None` outside mpirun.
fn launcher_size() -> Option<usize> {
    ["OMPI_COMM_WORLD_SIZE", "PMIX_SIZE"]
        .iter()
        .find_map(|v| std::env::var(v).ok()?.parse().ok())
}

/// A case decomposed for N ranks run on M != N: refused before OpenFOAM sees it (on 1
/// rank OpenFOAM itself would end the run silently, with status 0).
fn check_rank_count(case: &Path) -> Result<()> {
    let (Some(m), Ok(entries)) = (launcher_size(), std::fs::read_dir(case)) else {
        return Ok(());
    };
    let n = entries
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|name| {
            name.strip_prefix("processor")
                .is_some_and(|k| !k.is_empty() && k.bytes().all(|b| b.is_ascii_digit()))
        })
        .count();
    if n == 0 || n == m {
        return Ok(());
    }
    Err(Error::input(
        "system/decomposeParDict",
        "numberOfSubdomains",
        format!(
            "the case is decomposed for {n} ranks (processor0 .. processor{}), and mpirun started {m}",
            n - 1
        ),
        format!(
            "run `mpirun -np {n} cfdemSolverVOF -parallel`, or set `numberOfSubdomains {m};` (and its coeffs n) and run decomposePar -force"
        ),
    ))
}

/// The folder whose time directories this process reads and writes: the case, or in a
/// parallel run `processor<rank>` of it (`None` when the launcher gave no rank).
pub fn time_root(args: &[String]) -> Option<PathBuf> {
    let case = input::case_dir(args);
    if !parallel_requested(args) {
        return Some(case);
    }
    let r = launcher_rank()?;
    Some(Path::new(&case).join(format!("processor{r}")))
}

/// ` (rank N)` for the messages of a rank other than the master, else empty.
pub fn rank_label(args: &[String]) -> String {
    let r = if crate::foam::parallel::par_run() {
        rank()
    } else if parallel_requested(args) {
        launcher_rank().unwrap_or(0)
    } else {
        0
    };
    if r == 0 {
        String::new()
    } else {
        format!(" (rank {r})")
    }
}
