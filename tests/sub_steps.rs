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

/// settlingSmall with N CFD steps per coupling, run to 0.05 s in `dir`.
fn run_sub_steps(dir: &Path, n: usize) -> PathBuf {
    let dt = format!("deltaT          {};", COUPLING_TIME / n as f64);
    let cfd = prepare_settling_small(
        dir,
        &[("CFD/system/controlDict", "deltaT          0.0002;", &dt)],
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

/// N = 1, 2, 4 CFD steps per coupling. Each run couples 250 times: LIGGGHTS runs 250 x 100
/// DEM steps (0.05 s, the CFD's end time: the DEM is not run at the sub-steps), and the track
/// has one row per coupling, at the end of each interval, where the fluid is at the DEM's
/// time (2e-4 s, 4e-4 s, ... for every N).
///
/// The terminal velocity (mean vz over the last 20 % of the track) of N = 2 and 4 agrees with
/// N = 1 to 2 % of the fluid velocity the grain drags along at its position (Ufz, about 0.9 %
/// of v_t here). The grain's own drag and weight are integrated by LIGGGHTS over the same DEM
/// steps with the same fluid state at each coupling in all three runs; what changes with N is
/// the fluid's time step, and with it the fluid velocity the grain sets up in its cell (the
/// implicit Euler step of the fluid momentum, relaxation time of the fluid in the grain's cell
/// rho_f / Ksl, about 0.1 s here against steps of 0.05 ... 0.2 ms: a first-order error of
/// dt / (rho_f / Ksl) < 0.2 % of Ufz), and the blend of Ksl, Us and eps_f over the interval
/// instead of a jump at the coupling. A run whose DEM did not keep to the CFD time (all
/// couplingInterval DEM steps at each CFD step) settles N times as far in the same time, and
/// fails the position check far outside this bar.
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
        assert_eq!(dem_steps(&cfd), 25_000, "N = {n}: DEM steps for 0.05 s");
        let rows = track(&cfd);
        assert_eq!(rows.len(), 250, "N = {n}: one track row per coupling");
        for (k, r) in rows.iter().enumerate() {
            let t = (k + 1) as f64 * COUPLING_TIME;
            assert!((r[0] - t).abs() < 1e-9, "N = {n}: row {k} at {} s", r[0]);
        }
        tracks.push(rows);
    }
    let terminal = |rows: &[[f64; 4]]| {
        let w = &rows[rows.len() * 4 / 5..];
        let mean = |i: usize| w.iter().map(|r| r[i]).sum::<f64>() / w.len() as f64;
        (-mean(2), -mean(3))
    };
    let (v1, uf1) = terminal(&tracks[0]);
    assert!(uf1 > 0.0, "the grain drags the fluid down: Ufz {uf1:e}");
    for (n, rows) in [(2, &tracks[1]), (4, &tracks[2])] {
        let (v, uf) = terminal(rows);
        println!(
            "N = {n}: v_t {v:.9} m/s (N = 1: {v1:.9}, {:+.3e} m/s = {:+.2} % of Ufz {uf1:.4e}); Ufz {uf:.4e}",
            v - v1,
            100.0 * (v - v1) / uf1
        );
        assert!((v - v1).abs() <= 0.02 * uf1, "N = {n}: v_t {v} vs {v1}");
        // the grain is where N = 1 has it at every coupling: same DEM time
        let dz = rows
            .iter()
            .zip(&tracks[0])
            .map(|(a, b)| (a[1] - b[1]).abs())
            .fold(0.0, f64::max);
        println!("N = {n}: largest |z - z(N = 1)| over the track {dz:.3e} m");
        assert!(dz <= 1e-6, "N = {n}: position off by {dz:e} m");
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
