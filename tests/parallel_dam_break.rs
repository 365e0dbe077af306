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
//! - the surface elevation probes (system/surfaceElevation) on damBreak, np 2 against np 1
//!   (below, [`parallel_surface_elevation_matches_serial`]);
//! - an undecomposed case under -parallel is refused before the first step (coupled runs
//!   on 2 ranks: tests/parallel_coupled.rs).
//!
//! mpirun (Debian's openmpi-bin, installed by scripts/setup.sh) is required: without it
//! the tests fail, naming the fix.

mod common;

use cfdem_vof::post::check::TolSpec;
use cfdem_vof::probes::surface_elevation::FILE as PROBES_FILE;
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

/// The probes of [`parallel_surface_elevation_matches_serial`]: in the water column, along
/// the line x = 0.292 m (a column face, which the processor boundary of simple (2 1 1)
/// follows over part of the height: rank 0 and rank 1 both have cells on it there), right
/// of the obstacle, and near the right wall.
const DAM_BREAK_PROBES: &str = "FoamFile { version 2.0; format ascii; class dictionary; \
    object surfaceElevation; }\n\
    probes\n{\n    dam { point (0.1 0.3 0.0073); }\n    middle { point (0.292 0.3 0.0073); }\n\
    right { point (0.5 0.1 0); }\n    wallside { point (0.58 0.3 0); }\n}\nfield alpha.water;\n";

/// damBreak to 0.2 s with four surface elevation probes, serially and on 2 ranks (each
/// rank samples its part of each line, the master merges the columns and writes
/// postProcessing/surfaceElevation/0/surfaceElevation.dat in the undecomposed case). The
/// linear solvers are converged to round-off (tolerance 1e-14, relTol 0): with the
/// upstream tolerances the decomposed pressure solver stops at another iterate, alphaMax
/// differs by 8e-8 at the second step, and the splash amplifies it to 5e-4 m in the
/// elevations by 0.3 s. Converged, the two runs take the same time steps and print the
/// same columns (the same cells: the log's cell counts equal, 50 each), and the files
/// differ in the last of the 12 printed digits where alpha's round-off crosses a rounding
/// boundary. Measured (79 steps): the elevations by at most 6.0e-13 m (in `middle`; one
/// unit of the last printed digit at 0.1 to 1 m), alphaMin by 8.9e-15 (its values are
/// round-off of 0 themselves), every other column 0. Bars: the elevations 1e-11 m (10
/// units of the print's last digit at 0.1 to 1 m; a column missing or doubling the cells
/// of a rank, or a cell of the wrong side of the processor face, is off by up to a cell
/// height, 1e-2 m, in the splash: without the merge's rule for the cells of two ranks at
/// one height `middle` has 84 cells instead of 50), liquidVolume 1e-12 relative, the
/// extrema of alpha 1e-12.
#[test]
fn parallel_surface_elevation_matches_serial() {
    let _cores = require_mpirun();
    let tmp = tempfile::tempdir().unwrap();
    let serial = tmp.path().join("serial");
    upstream_dam_break(&serial);
    std::fs::write(serial.join(PROBES_FILE), DAM_BREAK_PROBES).unwrap();
    let control = serial.join("system/controlDict");
    set_entry(&control, "endTime", "0.2");
    set_entry(&control, "writePrecision", "17");
    set_application(&serial, "cfdemSolverVOF");
    let solution = serial.join("system/fvSolution");
    set_entry(&solution, "tolerance", "1e-14");
    set_entry(&solution, "relTol", "0");
    let par = tmp.path().join("parallel");
    copy_dir(&serial, &par);
    decompose(&par);
    run_ok(&serial, solver().to_str().unwrap(), &[]);
    let out = mpirun_ok(&par, solver().to_str().unwrap());

    // the probes' columns: the same cells in both (the log's description of each probe)
    let describe = |log: &str| -> Vec<String> {
        log.lines()
            .skip_while(|l| !l.starts_with("surfaceElevation:"))
            .skip(1)
            .take_while(|l| l.starts_with("    "))
            .map(str::to_string)
            .collect()
    };
    let log_s = std::fs::read_to_string(serial.join("log.cfdemSolverVOF")).unwrap();
    let log_p = String::from_utf8_lossy(&out.stdout).to_string();
    let (ds, dp) = (describe(&log_s), describe(&log_p));
    println!("{}", ds.join("\n"));
    assert_eq!(ds.len(), 4, "four probes described");
    assert_eq!(ds, dp, "the same columns");

    let file = "postProcessing/surfaceElevation/0/surfaceElevation.dat";
    assert!(
        !par.join("processor0").join(file).exists(),
        "written in the undecomposed case, not processor0/"
    );
    let (names, s) = table(&serial.join(file));
    let (names_p, p) = table(&par.join(file));
    assert_eq!(names, names_p);
    assert_eq!(s.len(), p.len(), "the same steps");
    assert!(s.len() > 60, "{} steps", s.len());
    let mut worst = vec![0.0f64; names.len()];
    let mut nan = 0;
    for (a, b) in s.iter().zip(&p) {
        for (k, (x, y)) in a.iter().zip(b).enumerate() {
            if x.is_nan() || y.is_nan() {
                assert!(x.is_nan() && y.is_nan(), "{}: {x} against {y}", names[k]);
                nan += 1;
                continue;
            }
            let d = if names[k] == "liquidVolume" {
                ((x - y) / x).abs()
            } else {
                (x - y).abs()
            };
            worst[k] = worst[k].max(d);
        }
    }
    println!("max |d| per column {names:?} (liquidVolume relative): {worst:?}; {nan} nan in both");
    for (k, name) in names.iter().enumerate() {
        let bar = match name.as_str() {
            "Time" | "solidVolume" | "nParticles" => 0.0,
            "liquidVolume" | "alphaMin" | "alphaMax" => 1e-12,
            _ => 1e-11,
        };
        assert!(worst[k] <= bar, "{name}: |d| {:e} above {bar:e}", worst[k]);
    }
}
