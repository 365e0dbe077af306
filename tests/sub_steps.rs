//! CFD sub-steps per coupling, as CFDEMcoupling runs them (docs/cfdem.md, `couplingInterval`):
//! tests/cases/settlingSmall (one 0.5 mm grain settling in water, two-way implicit coupling,
//! couplingInterval 100 x DEM step 2e-6 s = 2e-4 s) with deltaT = 2e-4 s / N for N = 1, 2, 4.

mod common;

use std::path::{Path, PathBuf};

use common::*;

/// deltaT of settlingSmall's controlDict, and the time between couplings.
const COUPLING_TIME: f64 = 2e-4;

/// Coupled runs start LIGGGHTS and OpenMPI; they are run one at a time.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// settlingSmall with N CFD steps per coupling, run to 0.04 s in `dir`.
fn run_sub_steps(dir: &Path, n: usize) -> PathBuf {
    let dt = format!("deltaT          {};", COUPLING_TIME / n as f64);
    let cfd = prepare_settling_small(
        dir,
        &[
            ("CFD/system/controlDict", "deltaT          0.0002;", &dt),
            (
                "CFD/system/controlDict",
                "endTime         0.05;",
                "endTime         0.04;",
            ),
        ],
    );
    run_ok(&cfd, solver().to_str().unwrap(), &[]);
    cfd
}

/// The particle track: (time, z, vz, Ufz) per row.
fn track(cfd: &Path) -> Vec<[f64; 4]> {
    let (names, rows) = table(&cfd.join("postProcessing/particles/0/particleTrack.dat"));
    let col = |n: &str| names.iter().position(|x| x == n).unwrap();
    let (t, z, vz, uf) = (col("time"), col("z"), col("vz"), col("Ufz"));
    rows.iter().map(|r| [r[t], r[z], r[vz], r[uf]]).collect()
}

/// DEM steps LIGGGHTS ran (the `run` chunks of log.liggghts).
fn dem_steps(cfd: &Path) -> usize {
    let log = std::fs::read_to_string(cfd.join("log.liggghts")).unwrap();
    log.lines()
        .filter_map(|l| {
            let rest = l.strip_prefix("Loop time of ")?;
            let steps = rest.split(" for ").nth(1)?.split_whitespace().next()?;
            steps.parse::<usize>().ok()
        })
        .sum()
}

/// N = 1, 2, 4 CFD steps per coupling. Each run couples 200 times: LIGGGHTS runs 200 x 100
/// DEM steps (0.04 s, the CFD's end time: the DEM is not run at the sub-steps), and the track
/// has one row per coupling, at the end of each interval, where the fluid is at the DEM's
/// time (2e-4 s, 4e-4 s, ... for every N).
///
/// Terminal velocity: the mean vz over 0.030 ... 0.039 s (3.2 ... 4.1 relaxation times
/// v_t / g'; the run ends before the grain crosses the cell face z = 0.044 m at 0.040 s, where
/// the centre model's eps_f jumps and that jump's transient is spread over the sub-steps). Bar: N = 2 and 4
/// within 10 % of the fluid velocity the grain drags along at its position (mean |Ufz| of
/// N = 1 there, 7.2e-4 m/s, 2.4 % of v_t) from N = 1. The grain's own drag and weight are
/// integrated by LIGGGHTS over the same DEM steps in all three runs; what changes with N is
/// the fluid's time step (and the blend of Ksl, Us, eps_f over the interval in place of a
/// jump), and with it the fluid velocity the grain sets up in its cell; at terminal velocity
/// the slip is fixed by the drag balance, so the grain's velocity changes by what its fluid
/// does (measured: dv = dUfz to 6 %). That difference is first order in deltaT (measured:
/// 2.1 % of Ufz for N = 2, 3.7 % for N = 4, a ratio of 1.7 for the 1.5 of the steps'
/// differences T/2, 3T/4); the bar leaves a factor 2.7 over N = 4.
///
/// Position: every track row within 1e-5 m of N = 1's at the same time (measured 3.4e-7 m
/// and 5.9e-7 m): 1e-5 m is the distance the grain falls in 0.33 ms, less than
/// two couplings, so a DEM that drifted from the CFD time by more than that (e.g. all
/// couplingInterval DEM steps at each CFD step: N times as far) fails.
#[test]
fn sub_steps_keep_dem_and_cfd_time_and_the_terminal_velocity() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = tempfile::tempdir().unwrap();
    let mut tracks = Vec::new();
    for n in [1, 2, 4] {
        let cfd = run_sub_steps(&tmp.path().join(format!("n{n}")), n);
        let log = std::fs::read_to_string(cfd.join("log.cfdemSolverVOF")).unwrap();
        assert_eq!(
            log.contains(&format!("{n} CFD steps per coupling")),
            n > 1,
            "N = {n}: the log names the sub-steps"
        );
        assert_eq!(dem_steps(&cfd), 20_000, "N = {n}: DEM steps for 0.04 s");
        let rows = track(&cfd);
        assert_eq!(rows.len(), 200, "N = {n}: one track row per coupling");
        for (k, r) in rows.iter().enumerate() {
            let t = (k + 1) as f64 * COUPLING_TIME;
            assert!((r[0] - t).abs() < 1e-9, "N = {n}: row {k} at {} s", r[0]);
        }
        tracks.push(rows);
    }
    let terminal = |rows: &[[f64; 4]]| {
        let w: Vec<_> = rows
            .iter()
            .filter(|r| r[0] >= 0.030 - 1e-9 && r[0] <= 0.039 + 1e-9)
            .collect();
        assert_eq!(w.len(), 46);
        let mean = |i: usize| w.iter().map(|r| r[i]).sum::<f64>() / w.len() as f64;
        let abs_uf = w.iter().map(|r| r[3].abs()).sum::<f64>() / w.len() as f64;
        (-mean(2), abs_uf)
    };
    let (v1, uf1) = terminal(&tracks[0]);
    assert!(uf1 > 0.0, "the grain drags the fluid: |Ufz| {uf1:e}");
    for (n, rows) in [(2, &tracks[1]), (4, &tracks[2])] {
        let (v, uf) = terminal(rows);
        println!(
            "N = {n}: v_t {v:.9} m/s (N = 1: {v1:.9}, {:+.3e} m/s = {:+.2} % of Ufz {uf1:.4e}); Ufz {uf:.4e}",
            v - v1,
            100.0 * (v - v1) / uf1
        );
        let dz = rows
            .iter()
            .zip(&tracks[0])
            .map(|(a, b)| (a[1] - b[1]).abs())
            .fold(0.0, f64::max);
        println!("N = {n}: largest |z - z(N = 1)| over the track {dz:.3e} m");
        assert!((v - v1).abs() <= 0.1 * uf1, "N = {n}: v_t {v} vs {v1}");
        // the grain is where N = 1 has it at every coupling: same DEM time
        assert!(dz <= 1e-5, "N = {n}: position off by {dz:e} m");
    }
}

/// A write schedule that writes inside a coupling interval (where LIGGGHTS is ahead of the
/// fluid) is refused with the file, the key and a writeInterval that fits.
#[test]
fn write_times_inside_a_coupling_interval_are_refused() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = tempfile::tempdir().unwrap();
    let cfd = prepare_settling_small(
        tmp.path(),
        &[
            (
                "CFD/system/controlDict",
                "deltaT          0.0002;",
                "deltaT          5e-05;",
            ),
            (
                "CFD/system/controlDict",
                "writeInterval   0.01;",
                "writeInterval   0.01005;",
            ),
        ],
    );
    let out = run_in(&cfd, &solver(), &[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    for part in [
        "system/controlDict",
        "writeInterval",
        "4 steps of 5e-05 s per coupling",
        "`writeInterval 0.01;`",
    ] {
        assert!(stderr.contains(part), "`{part}` in:\n{stderr}");
    }
}

/// N = 2: a run restarted from a write time (0.02 s, the end of a coupling interval) writes
/// 0.03 s byte for byte as the uninterrupted run: the particles from LIGGGHTS' restart file,
/// and Ksl, Us, f of the coupling at 0.02 s from uniform/couplingFieldsHeld, which the first
/// interval after the restart blends from.
#[test]
fn sub_step_restart_is_bit_for_bit() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = tempfile::tempdir().unwrap();
    let full = tmp.path().join("full");
    let cfd = prepare_settling_small(
        &full,
        &[
            (
                "CFD/system/controlDict",
                "deltaT          0.0002;",
                "deltaT          0.0001;",
            ),
            (
                "CFD/system/controlDict",
                "endTime         0.05;",
                "endTime         0.03;",
            ),
        ],
    );
    run_ok(&cfd, solver().to_str().unwrap(), &[]);
    assert!(cfd.join("0.02/uniform/couplingFieldsHeld").is_file());
    let dir = full.join("restarted");
    copy_dir(&cfd, &dir);
    std::fs::remove_dir_all(dir.join("0.03")).unwrap();
    set_entry(&dir.join("system/controlDict"), "startFrom", "latestTime");
    run_ok(&dir, solver().to_str().unwrap(), &[]);
    let log = std::fs::read_to_string(dir.join("log.cfdemSolverVOF")).unwrap();
    assert!(log.contains("Ksl, Us and f of the restart time"), "{log}");
    for f in [
        "U",
        "p_rgh",
        "alpha.water",
        "voidfraction",
        "Ksl",
        "Us",
        "phi",
    ] {
        let a = std::fs::read(cfd.join("0.03").join(f)).unwrap();
        let b = std::fs::read(dir.join("0.03").join(f)).unwrap();
        assert!(a == b, "0.03/{f} differs from the uninterrupted run");
    }
}
