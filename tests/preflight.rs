//! The preflight check (`cfdemSolverVOF check`, and at the start of every coupled run) and the
//! run-time guard of the particles (src/coupling/preflight.rs, src/coupling/health.rs).
//!
//! - Every shipped coupled tutorial and study template passes the check (no false refusal).
//! - The new user's 50 um sand grain in water (issue 10: tau_p = 0.35 deltaT with the
//!   explicit DEM drag `couple/cfd/force`, which went unstable and still ended "done") is
//!   refused before the first step, naming `couple/cfd/force/implicit`; with that fix it
//!   runs and settles at the check's terminal velocity (within 2 %: the check solves the
//!   isolated grain's balance with the run's drag law; the grain at SR 40 hardly disturbs
//!   its cell).
//! - With `preflightCheck warn` the refused run goes on, and the run-time guard stops it
//!   (exit 1) once the grain moves faster than any physical bound, instead of ending "done".
//! - A grain much larger than its cell (SR 0.3, centre model: one grain fills 19 cells) is
//!   refused as outside the map (the largest fill measured, SR 0.5 with centre, 4.19, ran).
//! - The centre model in a closed box is not refused below SR 2 any more (the dense pouring
//!   ran at every SR from 2.5 to 0.5 once MULES' limiter converged): SR 1.67 passes, and
//!   SR 0.5 (fill 4.19) passes with the fill warning.
//! - With CFD sub-steps the explicit drag is judged on the coupling time, not deltaT.
//! - The Couette study's centre model at SR 1 (neutrally buoyant grains that fill half a
//!   cell: the fluid a grain displaces when it crosses a face kicks it back at 5e-3 m/s, ten
//!   times the wall speed, a failed run) is refused naming useDDTvoidfraction, with the porous
//!   sphere as the fix; the porous sphere (measured 1.5e-4 m/s) passes. With `auto`, a
//!   model the check would refuse for that reason (divided at SR 4.6 and deltaT 2e-5 s) is
//!   replaced by the kernel before the run.

mod common;

use std::path::{Path, PathBuf};

use common::*;

/// The time directories other than 0 in `case`.
fn written_times(case: &Path) -> Vec<String> {
    std::fs::read_dir(case)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.parse::<f64>().is_ok() && n != "0")
        .collect()
}

/// settlingSmall with a 50 um sand grain (rho_p 2650) and deltaT 1e-3 s (couplingInterval
/// 500 x 2e-6 s), `lostParticles stop`, the DEM force fix `force_fix`.
fn sand_grain(dir: &Path, force_fix: &str) -> PathBuf {
    prepare_settling_small(
        dir,
        &[
            (
                "DEM/in.liggghts_run",
                "set             atom 1 diameter 0.0005 density 1500",
                "set             atom 1 diameter 0.00005 density 2650",
            ),
            (
                "DEM/in.liggghts_run",
                "couple_every 100",
                "couple_every 500",
            ),
            (
                "DEM/in.liggghts_run",
                "fix cfd2 all couple/cfd/force",
                &format!("fix cfd2 all {force_fix}"),
            ),
            (
                "CFD/system/controlDict",
                "deltaT          0.0002;",
                "deltaT          0.001;",
            ),
            (
                "CFD/constant/couplingProperties",
                "couplingInterval    100;",
                "couplingInterval    500;\nlostParticles stop;",
            ),
        ],
    )
}

/// With CFD sub-steps (deltaT a quarter of couplingInterval x the DEM step), the explicit
/// DEM drag is held for the whole coupling, not one CFD step: the same grain is refused on
/// the coupling time (2.8 tau_p), though deltaT alone is 0.7 tau_p.
#[test]
fn explicit_dem_drag_is_judged_on_the_coupling_time_with_sub_steps() {
    let tmp = tempfile::tempdir().unwrap();
    let cfd = sand_grain(tmp.path(), "couple/cfd/force");
    edit(
        &cfd,
        "system/controlDict",
        "deltaT          0.001;",
        "deltaT          0.00025;",
    );
    let check = run_in(&cfd, &solver(), &["check"]);
    let text = String::from_utf8_lossy(&check.stdout);
    println!("{text}");
    assert_eq!(check.status.code(), Some(2), "check refuses: exit 2");
    assert!(text.contains("REFUSED (drag)"), "{text}");
    assert!(
        text.contains("the coupling time (4 CFD steps of deltaT)"),
        "{text}"
    );
}

#[test]
fn explicit_dem_drag_of_a_fast_grain_is_refused_before_the_first_step() {
    let tmp = tempfile::tempdir().unwrap();
    let cfd = sand_grain(tmp.path(), "couple/cfd/force");
    let check = run_in(&cfd, &solver(), &["check"]);
    let text = String::from_utf8_lossy(&check.stdout);
    println!("{text}");
    assert_eq!(check.status.code(), Some(2), "check refuses: exit 2");
    assert!(text.contains("REFUSED (drag)"), "{text}");
    let out = run_in(&cfd, &solver(), &[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{stderr}");
    assert_eq!(out.status.code(), Some(1));
    assert!(!stderr.contains("panicked"));
    for e in [
        "refused by the preflight check",
        "in.liggghts_run",
        "fix couple/cfd/force",
        "couple/cfd/force/implicit",
        "unstable from deltaT = 2 tau_p",
    ] {
        assert!(stderr.contains(e), "names `{e}`: {stderr}");
    }
    assert!(written_times(&cfd).is_empty(), "no time directory written");

    // Run anyway: the guard stops it when the grain outruns every physical bound.
    edit(
        &cfd,
        "constant/couplingProperties",
        "lostParticles stop;",
        "lostParticles stop;\npreflightCheck warn;",
    );
    let out = run_in(&cfd, &solver(), &[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{stderr}");
    assert_eq!(
        out.status.code(),
        Some(1),
        "the unstable run does not end done"
    );
    assert!(stderr.contains("above the physical bound"), "{stderr}");
    assert!(!stderr.contains("panicked"));
}

#[test]
fn implicit_dem_drag_settles_at_the_checks_terminal_velocity() {
    let tmp = tempfile::tempdir().unwrap();
    let cfd = sand_grain(tmp.path(), "couple/cfd/force/implicit");
    let check = run_in(&cfd, &solver(), &["check"]);
    let text = String::from_utf8_lossy(&check.stdout);
    assert_eq!(check.status.code(), Some(0), "{text}");
    // the water row: type, d, rho_p, phase, SR, v_t
    let v_t: f64 = text
        .lines()
        .find(|l| l.contains(" water "))
        .and_then(|l| l.split_whitespace().nth(5))
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no water row in {text}"));
    run_ok(&cfd, solver().to_str().unwrap(), &[]);
    let (names, rows) = table(&cfd.join("postProcessing/particles/0/particleTrack.dat"));
    let vz = names.iter().position(|n| n == "vz").unwrap();
    let last = -rows[rows.len() - 1][vz];
    println!("v_t: check {v_t:e}, run {last:e}");
    assert!((last / v_t - 1.0).abs() < 0.02, "{last} vs {v_t}");
}

#[test]
fn a_grain_larger_than_its_cell_is_refused_with_the_centre_model() {
    let tmp = tempfile::tempdir().unwrap();
    // cells of 2 mm, a grain of 6.7 mm: SR 0.3
    let cfd = prepare_settling_small(
        tmp.path(),
        &[(
            "DEM/in.liggghts_run",
            "set             atom 1 diameter 0.0005 density 1500",
            "set             atom 1 diameter 0.0067 density 1500",
        )],
    );
    let text = check_refused(&cfd, "REFUSED (mapping)");
    assert!(text.contains("voidFractionModel"), "{text}");
}

/// `cfdemSolverVOF check` on `cfd`: exit status 2, the report holds `refusal` and names the
/// porous sphere as the fix; the report.
fn check_refused(cfd: &std::path::Path, refusal: &str) -> String {
    let out = run_in(cfd, &solver(), &["check"]);
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    println!("{text}");
    assert_eq!(out.status.code(), Some(2));
    assert!(text.contains(refusal), "{text}");
    assert!(text.contains("porousSphere"), "names the fix: {text}");
    text
}

/// A copy of the Couette template in `dir` on `nx` x `ny` cells with `voidFractionModel
/// model`, and with deltaT and couplingInterval (= couple_every) set to `steps` when given;
/// meshed and set to the linear profile. Returns its CFD folder.
fn couette_case(
    dir: &Path,
    (nx, ny): (u32, u32),
    model: &str,
    steps: Option<(&str, u32)>,
) -> PathBuf {
    copy_dir(&repo("tutorials/studies/couette"), dir);
    let set = |file: &str, from: &str, to: &str| edit(dir, file, from, to);
    set(
        "CFD/system/blockMeshDict",
        "nx          80;",
        &format!("nx          {nx};"),
    );
    set(
        "CFD/system/blockMeshDict",
        "ny          40;",
        &format!("ny          {ny};"),
    );
    set(
        "CFD/constant/couplingProperties",
        "voidFractionModel   porousSphere;",
        &format!("voidFractionModel   {model};"),
    );
    if let Some((delta_t, interval)) = steps {
        set(
            "CFD/system/controlDict",
            "deltaT          0.005;",
            &format!("deltaT          {delta_t};"),
        );
        set(
            "CFD/constant/couplingProperties",
            "couplingInterval    2500;",
            &format!("couplingInterval    {interval};"),
        );
        set(
            "DEM/in.liggghts_run",
            "couple_every 2500",
            &format!("couple_every {interval}"),
        );
    }
    let cfd = dir.join("CFD");
    run_ok(&cfd, "blockMesh", &[]);
    run_ok(&cfd, "setExprFields", &[]);
    cfd
}

/// `cfdemSolverVOF check` on `cfd`: exit status 0 and no refusal; the report.
fn check_passes(cfd: &Path) -> String {
    let out = run_in(cfd, &solver(), &["check"]);
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    println!("{text}");
    assert_eq!(out.status.code(), Some(0), "{text}");
    assert!(!text.contains("REFUSED"), "{text}");
    text
}

/// The Couette template at SR 1 (200 x 100 cells of d_p, as couette.toml's variants 000-003),
/// from the linear profile: the centre model refused by the displaced fluid's kick, the
/// porous sphere not.
#[test]
fn the_couette_centre_model_at_sr_1_is_refused_by_the_displaced_fluid() {
    let tmp = tempfile::tempdir().unwrap();
    let cfd = couette_case(&tmp.path().join("centre"), (200, 100), "centre", None);
    let text = check_refused(&cfd, "REFUSED (displacement)");
    assert!(text.contains("`useDDTvoidfraction`"), "{text}");
    let cfd = couette_case(&tmp.path().join("porous"), (200, 100), "porousSphere", None);
    check_passes(&cfd);
}

/// The Couette template on 20 x 10 cells (SR 4.6) at deltaT 2e-5 s with one grain created
/// on its own (not a packing): `centre` is refused by the displaced fluid's kick (about 40
/// times the bound); `auto` would choose it (SR >= 3, grains not packed), sees the refusal
/// and takes the kernel instead, which passes (the porous sphere of a = 4 would not: at SR
/// 4.6 it holds one cell centre and is the centre model).
#[test]
fn auto_replaces_a_model_the_displacement_check_refuses() {
    let tmp = tempfile::tempdir().unwrap();
    let small = Some(("2e-5", 10));
    for model in ["centre", "auto"] {
        let dir = tmp.path().join(model);
        let cfd = couette_case(&dir, (20, 10), model, small);
        edit(
            &dir,
            "DEM/in.liggghts_run",
            "create_atoms    1 box",
            "create_atoms    1 single 0.0025 0.0025 0.00005 units box",
        );
        if model == "centre" {
            check_refused(&cfd, "REFUSED (displacement)");
        } else {
            let text = check_passes(&cfd);
            assert!(
                text.contains("auto: voidFractionModel kernel instead of centre"),
                "{text}"
            );
        }
    }
}

/// The centre model for moving grains in a closed box (the pouring template): grains of 6 mm
/// on cells of 10 mm (SR 1.67, refused below SR 2 until MULES' limiter converged) and grains
/// of 5 mm on cells of 2.5 mm (SR 0.5, one grain fills 4.19 of a cell: the largest fill
/// measured) pass the check, the second with the fill warning; both ran
/// (stabilityPourSRLimit).
#[test]
fn centre_at_sr_0_5_to_2_in_a_closed_box_is_not_refused() {
    let tmp = tempfile::tempdir().unwrap();
    for (dp, n, fill_warning) in [("0.006", (4, 10), false), ("0.005", (16, 40), true)] {
        let dir = tmp.path().join(format!("pour{dp}"));
        copy_dir(&repo("tutorials/studies/stabilityPour"), &dir);
        edit(
            &dir,
            "DEM/in.liggghts_run",
            "variable        dp equal 0.004",
            &format!("variable        dp equal {dp}"),
        );
        edit(
            &dir,
            "CFD/system/blockMeshDict",
            "nx          4;",
            &format!("nx          {};", n.0),
        );
        edit(
            &dir,
            "CFD/system/blockMeshDict",
            "nz          10;",
            &format!("nz          {};", n.1),
        );
        let cfd = dir.join("CFD");
        run_ok(&cfd, "blockMesh", &[]);
        std::fs::copy(cfd.join("0/alpha.water.orig"), cfd.join("0/alpha.water")).unwrap();
        let out = run_in(&cfd, &solver(), &["check"]);
        let text = String::from_utf8_lossy(&out.stdout);
        println!("{text}");
        assert_eq!(
            out.status.code(),
            Some(0),
            "d_p {dp} is not refused:\n{text}"
        );
        assert_eq!(
            text.contains("one grain fills 4.189 of the smallest cell"),
            fill_warning,
            "{text}"
        );
    }
}

/// Every shipped coupled case: copied, meshed, checked; none refused.
#[test]
fn no_shipped_tutorial_is_refused() {
    let cases = [
        "settling1",
        "settling2",
        "settling3",
        "pouring1",
        "pouring2",
        "pouringMultiSize",
        "pouringRefined",
        "heldParticle",
        "ergun",
        "denseBedEntry",
        "studies/settlingSR",
        "studies/couette",
        "studies/staticPacking",
        "studies/stability",
        "studies/stabilityPour",
    ];
    let tmp = tempfile::tempdir().unwrap();
    for name in cases {
        let dir = tmp.path().join(name.replace('/', "_"));
        copy_dir(&repo(&format!("tutorials/{name}")), &dir);
        let cfd = dir.join("CFD");
        for entry in std::fs::read_dir(&cfd).unwrap().flatten() {
            let n = entry.file_name().into_string().unwrap();
            if n.parse::<f64>().is_ok() && n != "0" {
                std::fs::remove_dir_all(entry.path()).unwrap();
            }
        }
        run_ok(&cfd, "blockMesh", &[]);
        let orig = cfd.join("0/alpha.water.orig");
        if orig.exists() {
            std::fs::copy(&orig, cfd.join("0/alpha.water")).unwrap();
        }
        let out = run_in(&cfd, &solver(), &["check"]);
        let text = String::from_utf8_lossy(&out.stdout);
        let stderr = String::from_utf8_lossy(&out.stderr);
        println!(
            "{name}:\n{}",
            text.lines()
                .filter(|l| !l.starts_with("DIC") && !l.starts_with("time step"))
                .collect::<Vec<_>>()
                .join("\n")
        );
        assert_eq!(out.status.code(), Some(0), "{name}: {text}\n{stderr}");
        assert!(!text.contains("REFUSED"), "{name}");
        assert!(text.contains("Preflight check"), "{name}");
    }
}
