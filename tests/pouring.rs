//! Water level rise by particle pouring, reduced for CI (tests/cases/pouringSmall: the
//! tutorial pouring1 scaled down): a 0.04 x 0.04 x 0.2 m container open at the top, cells of
//! 0.01 m, water up to 0.15 m; LIGGGHTS inserts 200 grains of d = 0.004 m (rho_p 2600) at rest
//! under water (z 0.05 - 0.10 m), 10 every 0.01 s for 0.2 s; 0.5 s in all (about 2 s of wall
//! time). The grains push their own volume of water up: the free surface must rise by
//! N(t) Vp / A (4.19 mm in the end), and the liquid volume sum(eps_f alpha V) must not change.
//!
//! # Tolerances of the level
//! The elevation probe (system/surfaceElevation) interpolates alpha = 0.5 linearly between the
//! centres of the cells of its column. The interface of the VOF is sharp (alpha 1 below and 0
//! above the cell that holds it; pouring1 at t = 0.2 s: 1, 0.1965, 0), so with the fill
//! fraction f of that cell the true level is `base + f h` and the probe reads
//! `base - h/2 + h / (2 (1 - f))` for f < 0.5 (symmetric above): off by
//! `h (1/(2 (1 - f)) - 1/2 - f)`, at most `(3/2 - sqrt 2) h = 0.0858 h` = 0.86 mm here at
//! f = 1 - 1/sqrt 2. The final level is read 0.58 mm low by this alone, while the fill of
//! the interface cell, f = 0.4189, puts the surface at 0.15 + 0.4189 h, the theory to 1 um.
//! Tolerances:
//! - final level (mean over the last 0.2 s): the probe bound + 0.02 h for the flow = 1.06 mm
//!   (a quarter of the rise: no volume exchange, or twice the volume, fails);
//! - during pouring: the same + one insertion (10 grains, 0.21 mm: the theory is the staircase
//!   of the particle count) = 1.27 mm;
//! - liquid volume: 1e-6 relative (the figure);
//! - solid volume sum((1 - eps_f) V) at the end: N Vp to 1e-9 (the void fraction keeps every
//!   grain's volume: no clipping at alphaMin).
//!
//! A one-way run (momCoupleModel off: the fluid does not see eps_f) must not raise the level:
//! the checks tell volume exchange from its absence.

mod common;

use std::path::{Path, PathBuf};

use cfdem_vof::post::pouring::{self, Analysis, Nominal, Settings};
use common::*;

/// Coupled runs start LIGGGHTS and OpenMPI; they are run one at a time.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

/// Cell size, m.
const H: f64 = 0.01;
/// Cross-section of the container, m2.
const AREA: f64 = 0.04 * 0.04;
/// Initial level, m.
const Z0: f64 = 0.15;
/// Grain diameter, m.
const D: f64 = 0.004;
/// Grains in all, and per insertion.
const N_TOTAL: f64 = 200.0;
const N_PER_INSERTION: f64 = 10.0;

fn grain_volume() -> f64 {
    std::f64::consts::PI / 6.0 * D * D * D
}

/// Worst error of the probe's interpolation for a sharp interface, m.
fn probe_bound() -> f64 {
    (1.5 - 2f64.sqrt()) * H
}

fn tol_final() -> f64 {
    probe_bound() + 0.02 * H
}

fn tol_during() -> f64 {
    tol_final() + N_PER_INSERTION * grain_volume() / AREA
}

/// Copy the case with `momCoupleModel` set to `coupling`, mesh it, run it; returns the CFD
/// folder.
fn run_case(dir: &Path, coupling: &str) -> PathBuf {
    copy_dir(&repo("tests/cases/pouringSmall"), dir);
    let cfd = dir.join("CFD");
    set_entry(
        &cfd.join("constant/couplingProperties"),
        "momCoupleModel",
        coupling,
    );
    mesh_and_set_fields(&cfd);
    let start = std::time::Instant::now();
    run_ok(&cfd, solver().to_str().unwrap(), &[]);
    println!(
        "run of {}: {:.1} s",
        cfd.display(),
        start.elapsed().as_secs_f64()
    );
    cfd
}

fn series_path(cfd: &Path) -> PathBuf {
    cfd.join("postProcessing/surfaceElevation/0/surfaceElevation.dat")
}

fn analyse(cfd: &Path) -> (pouring::Series, Analysis) {
    let (_, ins) = pouring::read_case_insertion(cfd).unwrap();
    assert_eq!(ins.diameter, Some(D));
    assert_eq!(ins.total, Some(N_TOTAL));
    let series = pouring::read_series(&series_path(cfd), Some("centre")).unwrap();
    let st = Settings {
        initial_level: Some(Z0),
        area: AREA,
        particle_volume: grain_volume(),
        pour_end: None,
        final_window: 0.2,
        delay: 0.0,
        nominal: Some(Nominal {
            rate: ins.rate.unwrap(),
            total: N_TOTAL,
            start: 0.0,
        }),
        settle_band: 0.25 * tol_final(),
        solid_volume_theory: false,
    };
    let a = pouring::analyse(&series, &st).unwrap();
    (series, a)
}

#[test]
fn level_rises_by_the_inserted_volume() {
    let _serial = serial();
    let tmp = tempfile::tempdir().unwrap();
    let cfd = run_case(tmp.path(), "implicit");
    let (series, a) = analyse(&cfd);
    let s = &series.samples;
    let vp = grain_volume();

    // All grains inserted, 10 every 0.01 s, none lost.
    assert_eq!(s.len(), 500);
    assert_eq!(a.n_end, (N_TOTAL, N_TOTAL));
    assert!((a.pour_end.0 - 0.191).abs() < 1e-9, "{:?}", a.pour_end);
    let last = s[s.len() - 1];
    let solid_rel = (last.solid - N_TOTAL * vp) / (N_TOTAL * vp);

    let (t_worst, during) = a.worst_during.unwrap();
    let (mean, lo, hi) = a.final_stats.unwrap();
    let rise = mean - Z0;
    let rise_theory = N_TOTAL * vp / AREA;
    let (t_v, volume) = a.worst_volume;
    println!(
        "during pouring: worst z - theory {:+.4} mm at t = {t_worst} s (tol {:.3} mm), mean {:+.4} mm",
        1e3 * during,
        1e3 * tol_during(),
        1e3 * a.mean_during.unwrap()
    );
    println!(
        "final level {mean:.6} m (min {lo:.6}, max {hi:.6}) vs {:.6} m: {:+.4} mm (tol {:.3} mm); \
         rise {:.4} mm vs {:.4} mm",
        a.theory_final,
        1e3 * (mean - a.theory_final),
        1e3 * tol_final(),
        1e3 * rise,
        1e3 * rise_theory
    );
    println!(
        "liquid volume: worst (V - V0)/V0 = {volume:+.3e} at t = {t_v} s; solid volume vs N Vp: {solid_rel:+.3e}"
    );
    assert!(during.abs() <= tol_during());
    assert!((mean - a.theory_final).abs() <= tol_final());
    assert!((a.theory_final - (Z0 + rise_theory)).abs() < 1e-12);
    assert!(volume.abs() <= 1e-6);
    assert!(solid_rel.abs() <= 1e-9);

    // The same checks by foamCompare pouring (exit status 0, all CHECK lines PASS), plus
    // alpha1 within 1e-6 of [0, 1] at every step (as tests/closed_tank_pouring.rs), with the
    // plot.
    let png = tmp.path().join("level.png");
    let args = [
        "pouring".to_string(),
        "--series".into(),
        series_path(&cfd).display().to_string(),
        "--case".into(),
        cfd.display().to_string(),
        "--probe".into(),
        "centre".into(),
        "--initial-level".into(),
        Z0.to_string(),
        "--area".into(),
        AREA.to_string(),
        "--final-window".into(),
        "0.2".into(),
        "--tol-during".into(),
        tol_during().to_string(),
        "--tol-final".into(),
        tol_final().to_string(),
        "--tol-alpha-bound".into(),
        "1e-6".into(),
        "--png".into(),
        png.display().to_string(),
    ];
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = run_in(tmp.path(), &foam_compare(), &args);
    let stdout = String::from_utf8_lossy(&out.stdout);
    println!("{stdout}");
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let checks: Vec<&str> = stdout.lines().filter(|l| l.starts_with("CHECK ")).collect();
    assert_eq!(checks.len(), 4, "{stdout}");
    assert!(checks.iter().all(|l| l.ends_with(" PASS")), "{stdout}");
    // The set-up installs the plot's font (fonts-dejavu-core): a missing plot is a failure.
    let size = std::fs::metadata(&png).map(|m| m.len()).unwrap_or(0);
    assert!(size > 1000, "{}: {size} bytes", png.display());
}

/// Without volume exchange (momCoupleModel off: the fluid sees eps_f = 1) the grains sink
/// without displacing water: the level stays at z0 and the final check fails by the whole
/// rise.
#[test]
fn one_way_coupling_does_not_raise_the_level() {
    let _serial = serial();
    let tmp = tempfile::tempdir().unwrap();
    let cfd = run_case(tmp.path(), "off");
    let (_, a) = analyse(&cfd);
    let (mean, _, _) = a.final_stats.unwrap();
    let rise_theory = N_TOTAL * grain_volume() / AREA;
    println!(
        "one-way: final level {mean:.6} m, rise {:.4} mm vs {:.4} mm",
        1e3 * (mean - Z0),
        1e3 * rise_theory
    );
    assert_eq!(a.n_end.0, N_TOTAL);
    assert!((mean - Z0).abs() < 0.05 * rise_theory);
    assert!((mean - a.theory_final).abs() > tol_final());
}
