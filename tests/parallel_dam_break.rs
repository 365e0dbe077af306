//! Parallel runs (`mpirun -np 2 cfdemSolverVOF -parallel` on a case decomposed by
//! decomposePar, simple (2 1 1)) against interFoam run the same way, both reconstructed by
//! reconstructPar and compared at every write time like the serial parity tests.
//!
//! - damBreak (upstream, to 0.2 s, writePrecision 17): mean |d alpha| <= 1e-12 at every
//!   write time. Measured: 0 (bit for bit) at 0.05 ... 0.2 s. For scale: leaving out the
//!   synchronisation of the MULES limiter across the processor patch gives 1.5e-9 at
//!   0.05 s and 9.6e-4 at 0.2 s (the liquid volume off by 2.3e-3); a last-digit difference
//!   anywhere (deltaN with pow instead of cbrt) grew to 6.4e-10 by 0.2 s, above the bar.
//! - periodicBlob (tests/cases: a drop carried across both cyclic pairs of a periodic box,
//!   0.3 s): split in x, each rank has a processor patch beside the y cyclic pair and a
//!   processorCyclic patch for the x pair. Bar 1e-11: measured 2.6e-13 at 0.3 s, the
//!   round-off level the serial cyclic test measures against serial interFoam (2.6e-13);
//!   a missing synchronisation of the limiter gives 9e-4 there.
//! - an undecomposed case under -parallel is refused before the first step (coupled runs
//!   on 2 ranks: tests/parallel_coupled.rs).
//!
//! mpirun (Debian's openmpi-bin, installed by scripts/setup.sh) is required: without it
//! the tests fail, naming the fix.

mod common;

use cfdem_vof::post::check::TolSpec;
use common::*;
use std::path::Path;
use std::process::Output;

/// `mpirun -np 2 PROGRAM -parallel` in `dir`.
fn mpirun(dir: &Path, program: &str) -> Output {
    mpirun_np(dir, 2, Path::new(program))
}

/// Run `program` on 2 ranks, require success, keep its log.
fn mpirun_ok(dir: &Path, program: &str) -> Output {
    let out = mpirun(dir, program);
    std::fs::write(dir.join("log.mpirun"), &out.stdout).unwrap();
    assert!(
        out.status.success(),
        "mpirun {program} failed in {}:\n{}\n{}",
        dir.display(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Decompose a prepared case in 2 (simple, 2 1 1), results written at 17 digits.
fn decompose(case: &Path) {
    set_entry(&case.join("system/controlDict"), "writePrecision", "17");
    decompose_in_two(case);
}

/// Runs the decomposed case `ours` with cfdemSolverVOF and a copy with interFoam, both on
/// 2 ranks, reconstructs both and checks alpha.water: `n_rows` write times, the same in
/// both, mean |d alpha| <= `tol` at every one.
fn check_parallel_parity(ours: &Path, n_rows: usize, tol: f64) {
    let reference = ours.with_file_name("interFoam");
    copy_dir(ours, &reference);
    set_application(&reference, "interFoam");
    set_application(ours, "cfdemSolverVOF");
    mpirun_ok(&reference, "interFoam");
    let out = mpirun_ok(ours, solver().to_str().unwrap());
    // The log comes from the master alone: one banner, one End
    let log = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        log.matches("(Rust three-phase VOF)").count(),
        1,
        "one banner:\n{log}"
    );
    assert_eq!(log.matches("\nEnd\n").count(), 1, "one End:\n{log}");
    run_ok(&reference, "reconstructPar", &[]);
    run_ok(ours, "reconstructPar", &[]);
    let cmp = compare_alpha(ours, &reference);
    println!("{}", cmp.table());
    assert_eq!(cmp.rows.len(), n_rows, "write times 0, 0.05, ...");
    assert!(
        cmp.only_case.is_empty() && cmp.only_ref.is_empty(),
        "same write times"
    );
    let mean = cmp.check_mean(TolSpec { tol, t_max: None });
    println!("{mean}");
    assert!(mean.passed(), "parity with interFoam -parallel broken");
}

#[test]
fn parallel_dam_break_matches_interfoam_parallel() {
    let _cores = require_mpirun();
    let tmp = tempfile::tempdir().unwrap();
    let ours = tmp.path().join("ours");
    upstream_dam_break(&ours);
    set_entry(&ours.join("system/controlDict"), "endTime", "0.2");
    decompose(&ours);
    check_parallel_parity(&ours, 5, 1e-12);
}

#[test]
fn parallel_processor_beside_cyclic_matches_interfoam_parallel() {
    let _cores = require_mpirun();
    let tmp = tempfile::tempdir().unwrap();
    let ours = tmp.path().join("ours");
    copy_dir(&repo("tests/cases/periodicBlob"), &ours);
    mesh_and_set_fields(&ours);
    decompose(&ours);
    let boundary =
        std::fs::read_to_string(ours.join("processor0/constant/polyMesh/boundary")).unwrap();
    for kind in [
        "type            processor;",
        "type            processorCyclic;",
    ] {
        assert!(boundary.contains(kind), "processor0 has a `{kind}` patch");
    }
    check_parallel_parity(&ours, 7, 1e-11);
}

#[test]
fn parallel_undecomposed_case_is_refused() {
    let _cores = require_mpirun();
    let tmp = tempfile::tempdir().unwrap();
    let case = tmp.path().join("undecomposed");
    upstream_dam_break(&case);
    set_application(&case, "cfdemSolverVOF");
    let out = mpirun(&case, solver().to_str().unwrap());
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{stderr}");
    assert!(
        !out.status.success(),
        "-parallel without processor directories must fail"
    );
    for e in ["processor0", "not decomposed", "fix: run decomposePar"] {
        assert!(stderr.contains(e), "the error names `{e}`");
    }
    assert!(!case.join("0.001").exists(), "no time directory written");
}
