//! Couette flow without particles (model.md "Couette flow"): the template of the Couette
//! study (tutorials/studies/couette/CFD; periodic in x through a cyclic pair, walls 0.01 m
//! apart moving at -+0.0005 m/s, mu_f = 0.01 Pa s) run without its coupling, from rest to
//! 5 s, at SR = 5 (40 x 20 cells) and SR = 2.5 (80 x 40 cells).
//!
//! The slowest transient decays as exp(-4 pi^2 nu t / gap^2) = exp(-4.03 t) (below 1e-6 of
//! the wall velocity after 3.4 s), and a linear profile is an exact steady solution of the
//! discretised equations, so at 5 s every cell's velocity must be the linear profile
//! u = U_wall (2 y / gap - 1) within 1e-6 U_wall (the linear solvers' tolerance is 1e-12),
//! and so must the profile the study samples (`sets` of U averaged over 4 ... 5 s and over
//! x). At 1 s the flow is still developing (off by more than 1e-3 U_wall): the steady state
//! is reached, not imposed.

mod common;

use cfdem_vof::post::case::Case;
use cfdem_vof::post::foamfile::read_field;
use common::*;
use std::path::Path;

const U_WALL: f64 = 0.0005;
const GAP: f64 = 0.01;

/// The linear steady profile at height y.
fn linear(y: f64) -> f64 {
    U_WALL * (2.0 * y / GAP - 1.0)
}

/// Worst |Ux - linear(y)| and |Uy| over the cells at time `t`, relative to U_wall.
fn cell_errors(case: &Case, t: &str) -> (f64, f64) {
    let geometry = case.geometry().unwrap();
    let u = read_field(&case.root.join(t).join("U"))
        .unwrap()
        .vectors(geometry.len())
        .unwrap();
    let mut worst = (0.0_f64, 0.0_f64);
    for (u, c) in u.iter().zip(&geometry.centres) {
        worst.0 = worst.0.max((u[0] - linear(c[1])).abs() / U_WALL);
        worst.1 = worst.1.max(u[1].abs() / U_WALL);
    }
    worst
}

/// The sampled profile at time `t`: rows (y, Ux, Uy, Uz).
fn sampled_profile(dir: &Path, t: &str) -> Vec<[f64; 4]> {
    let file = dir.join(format!(
        "postProcessing/profile/{t}/gap_UColumn:columnAverage(UMean).xy"
    ));
    std::fs::read_to_string(&file)
        .unwrap_or_else(|e| panic!("{}: {e}", file.display()))
        .lines()
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3]]
        })
        .collect()
}

fn couette_at(sr: &str, ny: usize) {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("CFD");
    copy_dir(&repo("tutorials/studies/couette/CFD"), &dir);
    let coupling = dir.join("constant/couplingProperties");
    if coupling.exists() {
        std::fs::remove_file(coupling).unwrap();
    }
    let control = dir.join("system/controlDict");
    for (key, value) in [
        ("endTime", "5"),
        ("deltaT", "0.01"),
        ("writeInterval", "1"),
        ("profileStart", "4"),
    ] {
        set_entry(&control, key, value);
    }
    set_entry(&dir.join("system/blockMeshDict"), "SR", sr);
    run_ok(&dir, "blockMesh", &[]);
    run_ok(&dir, solver().to_str().unwrap(), &[]);
    write_cell_geometry(&dir);
    let case = Case::open(&dir).unwrap();
    assert_eq!(
        case.geometry().unwrap().len(),
        2 * ny * ny,
        "SR {sr}: cells"
    );

    let (early, _) = cell_errors(&case, "1");
    let (ux, uy) = cell_errors(&case, "5");
    let profile = sampled_profile(&dir, "5");
    assert_eq!(
        profile.len(),
        ny,
        "SR {sr}: one sample per cell across the gap"
    );
    let sampled = profile
        .iter()
        .map(|r| (r[1] - linear(r[0])).abs() / U_WALL)
        .fold(0.0, f64::max);
    println!(
        "SR {sr}: max |Ux - linear| / U_wall: {early:.3e} at 1 s, {ux:.3e} at 5 s (cells), \
         {sampled:.3e} (sampled mean profile 4 ... 5 s); max |Uy| / U_wall {uy:.3e}"
    );
    assert!(early > 1e-3, "SR {sr}: still developing at 1 s");
    assert!(
        ux <= 1e-6,
        "SR {sr}: cells off the linear profile by {ux:e}"
    );
    assert!(uy <= 1e-6, "SR {sr}: |Uy| = {uy:e}");
    assert!(
        sampled <= 1e-6,
        "SR {sr}: sampled profile off by {sampled:e}"
    );
}

#[test]
fn couette_profile_is_linear_sr5() {
    couette_at("5", 20);
}

#[test]
fn couette_profile_is_linear_sr2_5() {
    couette_at("2.5", 40);
}
