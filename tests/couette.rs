//! Couette flow without particles (model.md "Couette flow"): the template of the Couette
//! study (tutorials/studies/couette/CFD; periodic in x through a cyclic pair, walls 0.01 m
//! apart moving at -+0.0005 m/s, mu_f = 0.01 Pa s) run without its coupling, from rest (0/U
//! as it is, no setExprFields) to 5 s, at SR = 5 (40 x 20 cells) and SR = 2.5 (80 x 40
//! cells).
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
        "postProcessing/profile/{t}/gap_UColumn:columnAverage(U)_UColumn:columnAverage(UMean).xy"
    ));
    let t = cfdem_vof::post::table::Table::read(&file).unwrap();
    t.rows
        .iter()
        .map(|v| {
            assert_eq!(v.len(), 7, "{}: y, U, UMean", file.display());
            // y, then U and UMean (3 components each): the mean
            [v[0], v[4], v[5], v[6]]
        })
        .collect()
}

fn couette_at(sr: &str, nx: usize, ny: usize) {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("CFD");
    copy_dir(&repo("tutorials/studies/couette/CFD"), &dir);
    // The template is coupled: without its couplingProperties it runs pure fluid.
    std::fs::remove_file(dir.join("constant/couplingProperties")).unwrap();
    let control = dir.join("system/controlDict");
    for (key, value) in [
        ("endTime", "5"),
        ("deltaT", "0.01"),
        ("writeInterval", "1"),
        ("profileStart", "4"),
    ] {
        set_entry(&control, key, value);
    }
    let mesh = dir.join("system/blockMeshDict");
    set_entry(&mesh, "nx", &nx.to_string());
    set_entry(&mesh, "ny", &ny.to_string());
    run_ok(&dir, "blockMesh", &[]);
    run_ok(&dir, solver().to_str().unwrap(), &[]);
    write_cell_geometry(&dir);
    let case = Case::open(&dir).unwrap();
    assert_eq!(case.geometry().unwrap().len(), nx * ny, "SR {sr}: cells");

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
    couette_at("5", 40, 20);
}

#[test]
fn couette_profile_is_linear_sr2_5() {
    couette_at("2.5", 80, 40);
}

/// The coupled case (SR 5, divided void fraction, 0.2 s from the linear profile) with one
/// more particle placed just before the periodic plane, at x = 0.01995 m, y = 0.009 m where
/// the flow carries it across at 4e-4 m/s: the run goes on (`lostParticles stop` in the
/// template ends it if a centre is not located, e.g. beyond the plane before LIGGGHTS wraps
/// it), the particle comes back at the other end, and the solid volume sum((1 - eps_f) V) of
/// every write time is that of all 201 particles (at 0.15 s the particle straddles x = 0).
/// How the volume is shared across the plane is checked by the unit test
/// `periodic_plane_is_invisible_to_every_model` (crates/models/src/void_fraction).
#[test]
fn coupled_particles_cross_the_periodic_plane() {
    let tmp = tempfile::tempdir().unwrap();
    let study = tmp.path().join("couette");
    copy_dir(&repo("tutorials/studies/couette"), &study);
    let dir = study.join("CFD");
    let control = dir.join("system/controlDict");
    for (key, value) in [
        ("endTime", "0.2"),
        ("writeInterval", "0.05"),
        ("profileStart", "0.1"),
    ] {
        set_entry(&control, key, value);
    }
    let mesh = dir.join("system/blockMeshDict");
    set_entry(&mesh, "nx", "40");
    set_entry(&mesh, "ny", "20");
    set_entry(
        &dir.join("constant/couplingProperties"),
        "voidFractionModel",
        "divided",
    );
    let script = study.join("DEM/in.liggghts_run");
    let text = std::fs::read_to_string(&script).unwrap();
    let anchor = "set             group all diameter";
    assert!(text.contains(anchor));
    let text = text.replacen(
        anchor,
        &format!("create_atoms    1 single 0.01995 0.009 5e-5 units box\n{anchor}"),
        1,
    );
    std::fs::write(&script, text).unwrap();
    run_ok(&dir, "blockMesh", &[]);
    run_ok(&dir, "setExprFields", &[]);
    run_ok(&dir, solver().to_str().unwrap(), &[]);
    write_cell_geometry(&dir);

    let (names, rows) = table(&dir.join("postProcessing/particles/0/particleTrack.dat"));
    let col = |n: &str| names.iter().position(|c| c == n).unwrap();
    let (id, x) = (col("id"), col("x"));
    let xs: Vec<f64> = rows
        .iter()
        .filter(|r| r[id] == 201.0)
        .map(|r| r[x])
        .collect();
    let back = xs
        .iter()
        .position(|&x| x < 0.01)
        .expect("comes back at x = 0");
    println!(
        "particle 201: x = {:.6} at the first step, {:.6} {} steps later, {:.6} at the end",
        xs[0],
        xs[back],
        back,
        xs.last().unwrap()
    );
    assert!(xs[0] > 0.0199, "starts before the plane");
    assert!(
        xs[..back].iter().all(|&x| x > 0.0199),
        "moves across, not back"
    );

    let case = Case::open(&dir).unwrap();
    let geometry = case.geometry().unwrap();
    let vp = std::f64::consts::PI / 6.0 * 1e-12;
    let times = case.times().unwrap();
    assert_eq!(times.len(), 5, "write times 0, 0.05, ..., 0.2");
    for t in times.iter().skip(1) {
        let eps = case
            .scalar_field(t, "voidfraction", geometry.len())
            .unwrap();
        let solid: f64 = eps
            .iter()
            .zip(&geometry.volumes)
            .map(|(e, v)| (1.0 - e) * v)
            .sum();
        let rel = solid / (201.0 * vp) - 1.0;
        println!("t = {}: solid volume / (201 Vp) - 1 = {rel:.3e}", t.value);
        assert!(
            rel.abs() <= 1e-9,
            "t = {}: solid volume off by {rel:e}",
            t.value
        );
    }
}
