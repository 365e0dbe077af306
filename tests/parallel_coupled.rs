//! Coupled CFD-DEM runs on 2 ranks (`mpirun -np 2 cfdemSolverVOF -parallel`, LIGGGHTS on
//! the same ranks, the all-to-all exchange of src/coupling/exchange.rs) against the same
//! case run serially.
//!
//! The case is tests/cases/pouringSmall (a 0.04 x 0.04 x 0.2 m box of 4 x 4 x 20 cells,
//! water to 0.15 m, centre model, implicit coupling, the porous VOF with its flux
//! correction) with its grains created at fixed places instead of inserted: LIGGGHTS'
//! insertion draws its random positions per subdomain, so 2 ranks insert other grains
//! than 1 (measured: 28 mm apart at the first step). 108 grains of 4 mm (a 6 x 6 x 3
//! lattice, one `create_atoms single` each, so the ids are those of the serial run) start
//! under water at 0.1 m/s in +x, fall and spread, to 0.1 s. Decomposed by `simple (2 1 1)`:
//! the plane x = 0.02 m runs between the lattice's columns, and grains cross it while they
//! are coupled (checked from the track: 18 crossings). Written at writePrecision 17,
//! reconstructed by reconstructPar.
//!
//! The same case runs with each void fraction model (centre, divided, porousSphere with
//! a = 4, kernel, overlap; divided with virtualMassForce): their grains of 4 mm in cells of
//! 10 mm spread over the cells of both subdomains when they are near the plane.
//!
//! # Tolerances
//! The exchange adds next to no round-off. Centre: a particle's fluid state is summed by
//! the one rank that holds its centre, the others add zeros. Divided: every rank applies
//! the serial rule to the gathered sample cells, so the weights are the serial ones bit for
//! bit. Porous sphere, kernel, overlap: a particle's raw weights are summed per rank and
//! then over the ranks before the division, and a fluid state seen over cells of both
//! ranks is summed in another order: last-bit differences. What differs is
//! OpenFOAM's decomposed linear solvers (DIC per subdomain, the global sums in another
//! order), which stop at another iterate within their tolerances. With the case's own
//! tolerances (p_rgh 1e-7 and relTol 0.05 in the first correctors) the grains are 3.6e-9 m
//! apart at 0.011 s, 1.5e-7 m at 0.081 s and 2.9e-6 m at 0.091 s (collisions amplify it).
//! So the linear solvers are converged to round-off here (1e-14 to 1e-15, relTol 0):
//! then the tracks (10 significant digits, 1e-11 m at 1e-2 m) are equal at every step,
//! and the bars are at the round-off of the print and of 17 digits:
//! - particle positions: max |dx| over all grains and steps <= 1e-10 m (10 units of the
//!   print's last digit); a wrong exchange (a force counted twice or not at all, a grain
//!   missing from a cell) is off by 1e-5 m within a few steps;
//! - voidfraction: volume-weighted mean |d| <= 1e-14 at every write time (the solid
//!   volumes of a cell are summed in id order on 2 ranks and in LIGGGHTS' order on 1: a
//!   last-bit difference in a few cells; measured mean 7e-19, max 1.1e-16; divided and
//!   porous sphere the same, up to 1.0e-18). Kernel and overlap: <= 1e-13. Their eps_f is
//!   a continuous function of the positions (slope about solid fraction / h = 0.6 / 0.01 m
//!   near a grain), so it carries the trajectories' round-off (the grains' last bits, below
//!   the track's 1e-11 m) where the piecewise-constant models do not: measured mean 8.6e-16
//!   to 2.8e-15 up to 0.075 s, 2.4e-14 (kernel) and 3.5e-14 (overlap) at 0.1 s, where the
//!   grains' round-off has grown (still below the track's print), max 4.1e-12;
//! - alpha.water: mean |d| <= 1e-10. The VOF's flux correction (src/vof/flux_correction.rs)
//!   stops its conjugate gradients at a mismatch of 1e-12 in alpha units, and the
//!   decomposed iteration (sums in another order) stops at another iterate within it: up
//!   to 1e-12 per step, 1e-10 over the 100 steps. Measured 2.3e-12 (0.025 s) to 8.0e-12
//!   (0.1 s), max 3.8e-10;
//! - the same particle count and write times, grains crossing the plane.

mod common;

use common::*;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Output;

/// `mpirun -np N cfdemSolverVOF -parallel` in `dir`.
fn mpirun(dir: &Path, np: usize) -> Output {
    mpirun_np(dir, np, &solver())
}

/// pouringSmall in `dir` with 108 grains created on a lattice (see the module
/// documentation), to `end` s, written every 0.025 s at 17 digits, the linear solvers
/// converged to round-off, with its surface elevation probe (the line x = y = 0.025 m, on
/// rank 1 of the decomposition); meshed. Returns the CFD folder.
fn prepare(dir: &Path, end: &str) -> PathBuf {
    copy_dir(&repo("tests/cases/pouringSmall"), dir);
    let script = dir.join("DEM/in.liggghts_run");
    let text = std::fs::read_to_string(&script).unwrap();
    let (from, to) = (
        text.find("fix             pts1").unwrap(),
        text.find("fix             integr").unwrap(),
    );
    let grid = [0.005, 0.0105, 0.016, 0.0215, 0.027, 0.0325];
    let mut grains = String::new();
    for z in [0.05, 0.0555, 0.061] {
        for y in grid {
            for x in grid {
                grains += &format!("create_atoms    1 single {x} {y} {z} units box\n");
            }
        }
    }
    grains += "set             group all diameter 0.004 density 2600\n\
               velocity        all set 0.1 0 0 units box\n";
    std::fs::write(&script, format!("{}{grains}{}", &text[..from], &text[to..])).unwrap();
    let cfd = dir.join("CFD");
    let control = cfd.join("system/controlDict");
    set_entry(&control, "endTime", end);
    set_entry(&control, "writeInterval", "0.025");
    set_entry(&control, "writePrecision", "17");
    for (from, to) in [
        (
            "tolerance       1e-07;\n        relTol          0.05;",
            "tolerance       1e-14;\n        relTol          0;",
        ),
        ("tolerance       1e-8;", "tolerance       1e-15;"),
        ("tolerance       1e-06;", "tolerance       1e-15;"),
        ("tolerance       1e-5;", "tolerance       1e-14;"),
    ] {
        edit(&cfd, "system/fvSolution", from, to);
    }
    mesh_and_set_fields(&cfd);
    cfd
}

/// The particle track: per (time, id) the position.
fn positions(track: &Path) -> HashMap<(String, i64), [f64; 3]> {
    let text =
        std::fs::read_to_string(track).unwrap_or_else(|e| panic!("{}: {e}", track.display()));
    let mut out = HashMap::new();
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
    {
        let w: Vec<&str> = line.split_whitespace().collect();
        let x: Vec<f64> = w[2..5].iter().map(|s| s.parse().unwrap()).collect();
        out.insert(
            (w[0].to_string(), w[1].parse().unwrap()),
            [x[0], x[1], x[2]],
        );
    }
    out
}

/// Volume-weighted mean |d field| of two reconstructed cases at each write time after 0
/// (voidfraction is written from the first step on); the write times must be the same.
fn mean_diff(a: &Path, b: &Path, field: &str) -> Vec<(f64, f64)> {
    use cfdem_vof::post::case::Case;
    write_cell_geometry(a);
    let (ca, cb) = (Case::open(a).unwrap(), Case::open(b).unwrap());
    let geometry = ca.geometry().unwrap();
    let (ta, tb) = (ca.times().unwrap(), cb.times().unwrap());
    let names =
        |t: &[cfdem_vof::post::case::TimeDir]| t.iter().map(|t| t.name.clone()).collect::<Vec<_>>();
    assert_eq!(names(&ta), names(&tb), "{field}: the same write times");
    let n = geometry.len();
    let mut rows = Vec::new();
    for t in ta.iter().filter(|t| t.value > 0.0) {
        let (x, y) = (
            ca.scalar_field(t, field, n).unwrap(),
            cb.scalar_field(t, field, n).unwrap(),
        );
        let s = cfdem_vof::post::fields::field_stats(t.clone(), &x, &y, &geometry.volumes);
        println!(
            "{field} at {}: mean |d| {:e}, max |d| {:e}",
            t.name, s.mean_abs_diff, s.max_abs_diff
        );
        rows.push((t.value, s.mean_abs_diff));
    }
    rows
}

/// The liquid volume sum(eps_f alpha V) of a reconstructed case at each write time after 0.
fn liquid_volumes(case: &Path) -> Vec<f64> {
    use cfdem_vof::post::case::Case;
    write_cell_geometry(case);
    let c = Case::open(case).unwrap();
    let v = c.geometry().unwrap().volumes;
    let times = c.times().unwrap();
    times
        .iter()
        .filter(|t| t.value > 0.0)
        .map(|t| {
            let eps = c.scalar_field(t, "voidfraction", v.len()).unwrap();
            let alpha = c.scalar_field(t, "alpha.water", v.len()).unwrap();
            (0..v.len()).map(|i| eps[i] * alpha[i] * v[i]).sum()
        })
        .collect()
}

#[test]
fn parallel_pouring_matches_serial() {
    np2_matches_np1("centre", &[], 1e-14, &[]);
}

/// smoothingModel constDiffSmoothing (smoothing length 15 mm, 1.5 cells) on the centre
/// model: the diffusion of eps_f, Ksl, Ksl Us and the explicit force crosses the plane
/// x = 0.02 m through the processor faces. Bars: voidfraction's 1e-14 as unsmoothed (the
/// module documentation), and the integrals kept to 1e-12 over all ranks in every
/// smoothing (the log's figures; [`smoothing_integrals`]).
#[test]
fn parallel_smoothing_matches_serial() {
    let on = (
        "momCoupleModel      implicit;",
        "momCoupleModel      implicit;\nsmoothingModel constDiffSmoothing;\n\
         constDiffSmoothingProps { lowerLimit 0.1; upperLimit 1e10; smoothingLength 0.015; }",
    );
    np2_matches_np1("centre", &[], 1e-14, &[on]);
}

/// The divided model (4 sample points per diameter, 32 samples: a grain of 4 mm in cells
/// of 10 mm has samples in the cells across the plane x = 0.02 m when its centre is within
/// 2 mm of it), with virtualMassForce (a slip history per particle, kept alike on every
/// rank): the same bars as the centre model's.
#[test]
fn parallel_divided_matches_serial() {
    np2_matches_np1("divided", &["virtualMassForce"], 1e-14, &[]);
}

/// The porous sphere with a = 4 (a sphere of radius 8 mm: 2 to 4 cells of 10 mm, across the
/// plane for a grain within 8 mm of it): the same bars.
#[test]
fn parallel_porous_sphere_matches_serial() {
    np2_matches_np1("porousSphere", &[], 1e-14, &[]);
}

/// The kernel model (the quadratic shape: 3 cells per direction, always across the plane
/// for a grain in a cell next to it; its width from the volume of the grain's cell, agreed
/// over the ranks): the same bars, but voidfraction's at 1e-13 (module documentation).
#[test]
fn parallel_kernel_matches_serial() {
    np2_matches_np1("kernel", &[], 1e-13, &[]);
}

/// The overlap model (a grain's volume in the boxes it overlaps: across the plane for a
/// grain within 2 mm of it): the same bars, but voidfraction's at 1e-13 (module
/// documentation).
#[test]
fn parallel_overlap_matches_serial() {
    np2_matches_np1("overlap", &[], 1e-13, &[]);
}

/// fluidVelocityModel undisturbed on the divided model: every rank gathers each grain's
/// whole kernel (its cells on every rank: `exchange::gather_kernel_cells`) and keeps every
/// grain's disturbance history alike, so the drag is the serial one but for the order of
/// the kernel's cells in its sums: the same bars as the centre model's.
#[test]
fn parallel_undisturbed_matches_serial() {
    let on = (
        "momCoupleModel      implicit;",
        "momCoupleModel      implicit;\nfluidVelocityModel undisturbed;",
    );
    np2_matches_np1("divided", &[], 1e-14, &[on]);
}

/// pouringSmall prepared to 0.1 s with `model`, the `extra` force models and the `edits`
/// (text, replacement) of constant/couplingProperties, run on 1 and 2 ranks and compared
/// with the bars of the module documentation (`eps_bar`: voidfraction's).
fn np2_matches_np1(model: &str, extra: &[&str], eps_bar: f64, edits: &[(&str, &str)]) {
    let _cores = require_mpirun();
    let tmp = tempfile::tempdir().unwrap();
    let serial = prepare(&tmp.path().join("serial"), "0.1");
    let par = prepare(&tmp.path().join("parallel"), "0.1");
    for cfd in [&serial, &par] {
        let file = cfd.join("constant/couplingProperties");
        set_entry(&file, "voidFractionModel", model);
        let forces = ["DiFeliceDrag", "gradPForce"].iter().chain(extra);
        let forces: Vec<&str> = forces.copied().collect();
        set_entry(&file, "forceModels", &format!("({})", forces.join(" ")));
        for (from, to) in edits {
            edit(cfd, "constant/couplingProperties", from, to);
        }
    }
    decompose_in_two(&par);

    let t = std::time::Instant::now();
    run_ok(&serial, solver().to_str().unwrap(), &[]);
    let t_serial = t.elapsed().as_secs_f64();
    let t = std::time::Instant::now();
    let out = mpirun(&par, 2);
    let t_par = t.elapsed().as_secs_f64();
    let log = String::from_utf8_lossy(&out.stdout);
    std::fs::write(par.join("log.mpirun"), log.as_bytes()).unwrap();
    assert!(
        out.status.success(),
        "{log}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    println!("{model}: wall time: serial {t_serial:.1} s, 2 ranks {t_par:.1} s");
    // the log from the master alone
    assert_eq!(
        log.matches("(Rust three-phase VOF)").count(),
        1,
        "one banner"
    );
    assert_eq!(log.matches("\nEnd\n").count(), 1, "one End");
    run_ok(&par, "reconstructPar", &[]);

    // particles: the same grains at the same places
    let a = positions(&serial.join("postProcessing/particles/0/particleTrack.dat"));
    let b = positions(&par.join("processor0/postProcessing/particles/0/particleTrack.dat"));
    assert_eq!(a.len(), b.len(), "the same (time, particle) rows");
    let mut worst = 0.0f64;
    for (k, x) in &a {
        let y = b
            .get(k)
            .unwrap_or_else(|| panic!("row {k:?} missing in the parallel track"));
        for d in 0..3 {
            worst = worst.max((x[d] - y[d]).abs());
        }
    }
    println!(
        "particle positions: max |dx| = {worst:e} m over {} rows",
        a.len()
    );
    // grains on both sides of the decomposition plane x = 0.02, and crossing it
    let mut side: HashMap<i64, Vec<(f64, bool)>> = HashMap::new();
    for ((t, id), x) in &b {
        side.entry(*id)
            .or_default()
            .push((t.parse().unwrap(), x[0] > 0.02));
    }
    let crossings = side
        .values_mut()
        .map(|v| {
            v.sort_by(|p, q| p.0.total_cmp(&q.0));
            v.windows(2).filter(|w| w[0].1 != w[1].1).count()
        })
        .sum::<usize>();
    let last_t = b
        .keys()
        .map(|k| k.0.parse::<f64>().unwrap())
        .fold(0.0, f64::max);
    let n_last = b
        .keys()
        .filter(|k| k.0.parse::<f64>().unwrap() == last_t)
        .count();
    println!("{n_last} grains at {last_t} s; {crossings} crossings of the plane x = 0.02 m");
    assert!(crossings > 0, "grains cross the decomposition plane");
    assert_eq!(n_last, 108, "all grains in the mesh to the end");
    assert!(worst <= 1e-10, "particle positions differ by {worst:e} m");

    // the liquid volume: constant in the parallel run, and the serial run's
    let (vp, vs) = (liquid_volumes(&par), liquid_volumes(&serial));
    println!("liquid volume: 2 ranks {vp:?}, 1 rank {vs:?}");
    for (p, s) in vp.iter().zip(&vs) {
        assert!(
            ((p - vp[0]) / vp[0]).abs() <= 1e-8,
            "liquid volume {p} from {}",
            vp[0]
        );
        assert!(
            ((p - s) / s).abs() <= 1e-10,
            "liquid volume {p} against serial {s}"
        );
    }
    for (field, tol) in [("voidfraction", eps_bar), ("alpha.water", 1e-10)] {
        let rows = mean_diff(&par, &serial, field);
        assert_eq!(rows.len(), 4, "write times 0.025, ..., 0.1");
        for (t, d) in rows {
            assert!(d <= tol, "{field} at {t}: mean |d| = {d:e}");
        }
    }
    compare_surface_elevation(&serial, &par);
    if edits.iter().any(|e| e.1.contains("constDiffSmoothing")) {
        let (s, p) = (
            smoothing_integrals(&serial.join("log.cfdemSolverVOF")),
            smoothing_integrals(&par.join("log.mpirun")),
        );
        println!("smoothing, 1 rank: {s:?}; 2 ranks: {p:?}");
        assert_eq!(s.0, p.0, "the same number of smoothings");
        assert!(s.0 >= 200, "two smoothings a coupling step: {}", s.0);
        for (n, e) in [s, p] {
            assert!(n > 0 && e <= 1e-12, "integrals kept to {e:e}");
        }
    }
}

/// The smoothings of a run's log ("smoothing eps_f: N iterations, solid volume kept to E
/// relative", "smoothing Ksl, Ksl Us, f: N iterations, integrals kept to E relative"): their
/// number and the largest E.
fn smoothing_integrals(log: &Path) -> (usize, f64) {
    let text = std::fs::read_to_string(log).unwrap();
    let mut out = (0, 0.0f64);
    for line in text.lines().filter(|l| l.starts_with("smoothing ")) {
        let e: f64 = line
            .split(" kept to ")
            .nth(1)
            .and_then(|r| r.split_whitespace().next())
            .unwrap_or_else(|| panic!("{line}"))
            .parse()
            .unwrap();
        out = (out.0 + 1, out.1.max(e));
    }
    out
}

/// The surface elevation probe of the serial run and of the parallel run (written by the
/// master into the undecomposed case's postProcessing/): the same steps; the particle count
/// equal; the elevation, the liquid and solid volumes and the extrema of alpha to the
/// round-off of the fields (alpha's 1e-10 bar, 12 digits printed: 1e-9 relative).
fn compare_surface_elevation(serial: &Path, par: &Path) {
    let file = "postProcessing/surfaceElevation/0/surfaceElevation.dat";
    let (names_s, s) = table(&serial.join(file));
    let (names_p, p) = table(&par.join(file));
    assert_eq!(names_s, names_p);
    assert_eq!(s.len(), p.len(), "the same steps");
    let count = names_s.iter().position(|n| n == "nParticles").unwrap();
    let mut worst = vec![0.0f64; names_s.len()];
    for (a, b) in s.iter().zip(&p) {
        assert_eq!(a[0], b[0], "the same times");
        for (k, (x, y)) in a.iter().zip(b).enumerate() {
            worst[k] = worst[k].max((x - y).abs() / x.abs().max(1e-3));
        }
        assert_eq!(a[count], b[count], "the same particle count");
    }
    println!(
        "surfaceElevation.dat, max |d| (relative above 1e-3) per column {names_s:?}: {worst:?}"
    );
    assert!(worst.iter().all(|w| *w <= 1e-9), "{worst:?}");
}

/// A bad parallel coupled case: refused before the first step, on stderr with the file,
/// the key and the fix; no time directory written.
fn check_refused(par: &Path, np: usize, expect: &[&str]) {
    let out = mpirun(par, np);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    println!("{stdout}\n{stderr}");
    assert!(!out.status.success(), "the run must fail");
    let all = format!("{stdout}\n{stderr}");
    for e in expect {
        assert!(all.contains(e), "the error names `{e}`");
    }
    assert!(
        !stdout.contains("Time = 0.001"),
        "refused before the first step"
    );
    assert!(
        !par.join("processor0/0.05").exists(),
        "no time directory written"
    );
}

/// pouringSmall prepared to 0.05 s, broken by `edit` (given the case root and the CFD
/// folder), decomposed in 2, run on `np` ranks: refused with `expect`.
fn refused(np: usize, edit: impl FnOnce(&Path, &Path), expect: &[&str]) {
    let _cores = require_mpirun();
    let tmp = tempfile::tempdir().unwrap();
    let par = prepare(tmp.path(), "0.05");
    edit(tmp.path(), &par);
    decompose_in_two(&par);
    check_refused(&par, np, expect);
}

/// An edit of the DEM script for [`refused`].
fn in_dem_script(from: &'static str, to: &'static str) -> impl FnOnce(&Path, &Path) {
    move |root, _| edit(root, "DEM/in.liggghts_run", from, to)
}

#[test]
fn parallel_liggghts_processors_grid_must_fit_the_ranks() {
    let grid = in_dem_script(
        "units           si\n",
        "units           si\nprocessors      3 1 1\n",
    );
    refused(
        2,
        grid,
        &[
            "DEM/in.liggghts_run",
            "processors",
            "needs 3 ranks for LIGGGHTS, which runs on 2",
            "fix: write `processors * * *`",
        ],
    );
}

#[test]
fn parallel_case_decomposed_for_other_rank_count_is_refused() {
    refused(
        1,
        |_, _| {},
        &[
            "system/decomposeParDict",
            "numberOfSubdomains",
            "decomposed for 2 ranks (processor0 .. processor1), and mpirun started 1",
            "fix: run `mpirun -np 2 cfdemSolverVOF -parallel`",
        ],
    );
}

#[test]
fn parallel_liggghts_script_error_names_the_line() {
    // checked by the master in a serial child process (its `processors` line left out)
    let (from, to) = ("integr all nve/sphere", "integr all nve/spheer");
    let typo = in_dem_script(from, to);
    refused(
        2,
        typo,
        &[
            "DEM/in.liggghts_run",
            "LIGGGHTS stopped at line",
            "nve/spheer",
        ],
    );
}
