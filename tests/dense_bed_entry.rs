//! A dense block of grains entering water (tests/cases/denseBedSmall: tutorials/denseBedEntry
//! in a quarter of its cross-section): 1134 grains of d = 2 mm (rho_p 2500, simple cubic
//! lattice of 2.05 mm, 9 x 9 x 14, solid fraction 0.486, H_bed = 0.0287 m) released at rest
//! 5 mm above the water (z = 0.04 m) of a 0.02 x 0.02 x 0.1 m tank, 4 x 4 x 20 cells of 5 mm
//! (SR 2.5), implicit Di Felice drag; CFD step 1e-4 s, 0.08 s (the block reaches the water at
//! 0.032 s). p_rgh is probed every step in the bottom cell layer (the liquid under the bed).
//!
//! The step-to-step noise of that pressure: over every window of 10 steps, the standard
//! deviation of the 9 step-to-step changes (a smooth ramp gives 0), against the issue's
//! limit 5 % of rho_w g H_bed = 14.05 Pa.
//! - `voidFractionModel kernel` (its default shape, the quadratic B-spline): eps_f is C^1 in
//!   the grains' positions, so the source d(eps_f)/dt of the pressure equation is continuous
//!   in time. On the tutorial (5054 grains) the noise is 9.5 Pa; asserted below the limit.
//! - `divided` (the tutorial's model): each of a grain's 8 sample points moves its share from
//!   one cell to the next in one step, and a lattice layer does so at once: the source is a
//!   train of impulses and the noise is kPa (tutorial: 44 kPa). Asserted above 10 x the
//!   limit, so the check can fail: it tells the two models apart.
//! - Both raise the free surface, by the water the grains under it displace (measured at
//!   0.08 s: 4.9 mm with the kernel, 5.9 mm with divided, whose kPa forces change how fast the
//!   block sinks); asserted above 2 mm each. Without the source (`useDDTvoidfraction off`)
//!   the surface stays at 0.0400 m (docs/coupling.md), so this shows the source is on.

mod common;

use std::path::Path;

use common::*;

/// Coupled runs start LIGGGHTS and OpenMPI; they are run one at a time.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// 5 % of rho_w g H_bed (rho_w 998.2 of transportProperties, H_bed 0.0287 m).
const LIMIT: f64 = 0.05 * 998.2 * 9.81 * 0.0287;

/// The worst step-to-step noise of p_rgh over the probes and windows of 10 steps, and the
/// last level of the free surface.
fn run(dir: &Path, model: &str) -> (f64, f64) {
    copy_dir(&repo("tests/cases/denseBedSmall"), dir);
    let cfd = dir.join("CFD");
    set_entry(
        &cfd.join("constant/couplingProperties"),
        "voidFractionModel",
        model,
    );
    mesh_and_set_fields(&cfd);
    run_ok(&cfd, solver().to_str().unwrap(), &[]);
    let text = std::fs::read_to_string(cfd.join("postProcessing/probes/0/p_rgh")).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 800, "{model}: one probe line per step");
    let mut worst = 0.0_f64;
    for p in 1..rows[0].len() {
        let x: Vec<f64> = rows.iter().map(|r| r[p]).collect();
        for w in x.windows(10) {
            let d: Vec<f64> = w.windows(2).map(|s| s[1] - s[0]).collect();
            let mean = d.iter().sum::<f64>() / d.len() as f64;
            let var = d.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / d.len() as f64;
            worst = worst.max(var.sqrt());
        }
    }
    let (names, steps) = table(&cfd.join("postProcessing/surfaceElevation/0/surfaceElevation.dat"));
    let centre = names.iter().position(|n| n == "centre").unwrap();
    (worst, steps[steps.len() - 1][centre])
}

#[test]
fn kernel_keeps_the_pressure_under_an_entering_bed_steady() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = tempfile::tempdir().unwrap();
    let (smooth, level_smooth) = run(&tmp.path().join("kernel"), "kernel");
    let (divided, level_divided) = run(&tmp.path().join("divided"), "divided");
    println!(
        "p_rgh step-to-step noise under the bed: kernel {smooth:.3} Pa, divided {divided:.1} Pa \
         (limit {LIMIT:.3} Pa); level at 0.08 s: {level_smooth:.5} and {level_divided:.5} m"
    );
    assert!(smooth < LIMIT, "kernel: noise {smooth} Pa");
    assert!(divided > 10.0 * LIMIT, "divided: noise {divided} Pa");
    for (model, level) in [("kernel", level_smooth), ("divided", level_divided)] {
        assert!(level > 0.042, "{model}: level {level} at 0.08 s");
    }
}
