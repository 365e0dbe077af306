//! cfdemSolverPiso cases run as they are (issue 13, item 4): the kinematic pressure `0/p`
//! (p/rho, no gravity in the fluid), the `PISO` dictionary with the solvers `p`, `pFinal`,
//! `U`, and CFDEM's model types A and B with Archimedes (docs/cfdem.md, "Single-phase cases").
//!
//! The case is tests/cases/settlingSmall (one 0.5 mm grain of 1500 kg/m3 settling in water,
//! 5 x 5 x 30 cells of 2 mm, two-way implicit coupling, DiFeliceDrag), made single-phase, in
//! three forms:
//!
//! - `p_rgh`: this solver's interFoam form (0/p_rgh in Pa, gravity in the fluid, PIMPLE),
//!   model type A with gradPForce, which holds the buoyancy there;
//! - `B`: cfdemSolverPiso's form (0/p kinematic, PISO with the same correctors, the pressure
//!   tolerance over rho = 1000), model type B with Archimedes;
//! - `A`: the same form, model type A with gradPForce and Archimedes.
//!
//! The bars of the terminal velocity v_t (mean vz over 0.030 ... 0.039 s; the grain starts at
//! rest and is within 0.1 % of v_t from 0.025 s):
//!
//! - `A` against `p_rgh`: the same equations (p_rgh = rho p with the hydrostatic part moved
//!   into Archimedes), discretised differently where cfdemSolverPiso differs from interFoam:
//!   the cell gradient `fvc::grad(p)` against `reconstruct(snGrad(p_rgh))` in the momentum,
//!   the non-conservative convection, the Laplacian's coefficient interpolated as one cell
//!   field. These act on the fluid velocity the grain drags along (Ufz, about 2.4 % of v_t
//!   here), so the bar is 10 % of the mean |Ufz| (7e-5 m/s, 0.24 % of v_t), the bar
//!   docs/cfdem.md argues for a changed fluid step (CFD sub-steps).
//! - `B` against `A`: different models (Zhou et al. 2010, sets I and II), which differ by the
//!   share of the pressure gradient the grain's own drag raises in its cell that acts on the
//!   grain (gradPForce in A) rather than on the fluid (B). That gradient balances at most the
//!   drag reaction in the cell, K (Us - U) / V_cell, so the difference is at most Vp / V_cell
//!   = 0.82 % of the drag: v_t differs by less than that (DiFelice's drag grows faster than
//!   linearly with the slip). Bar: 0.82 % of v_t.
//!
//! A test that left out Archimedes (B's buoyancy) would settle 3 times the net weight, and
//! one that took gradPForce of the kinematic p without rho would miss the force
//! `gradp_force_is_rho_grad_kinematic_p` measures.

mod common;

use std::path::{Path, PathBuf};

use common::*;

/// Coupled runs start LIGGGHTS and OpenMPI; they are run one at a time.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

/// cfdemSolverPiso's fvSolution (its tutorials' layout: `p`, `pFinal`, `"(U|k|...)"`, PISO)
/// with settlingSmall's solver settings; the pressure tolerance is settlingSmall's 1e-7 Pa
/// over rho.
const FV_SOLUTION: &str = "FoamFile { version 2.0; format ascii; class dictionary; \
     object fvSolution; }\n\
     solvers\n{\n\
         p { solver PCG; preconditioner DIC; tolerance 1e-10; relTol 0.05; }\n\
         pFinal { solver PCG; preconditioner DIC; tolerance 1e-10; relTol 0; }\n\
         \"(U|k|epsilon|R|nuTilda)\" { solver smoothSolver; smoother symGaussSeidel; \
     tolerance 1e-06; relTol 0; }\n}\n\
     PISO\n{\n    momentumPredictor no;\n    nCorrectors 3;\n    \
     nNonOrthogonalCorrectors 0;\n    pRefCell 0;\n    pRefValue 0;\n}\n";

/// The kinematic 0/p, zeroGradient walls as CFDEM's tutorials; `internal` its internalField.
fn kinematic_p(internal: &str) -> String {
    format!(
        "FoamFile {{ version 2.0; format ascii; class volScalarField; object p; }}\n\
         dimensions [0 2 -2 0 0 0 0];\ninternalField {internal};\n\
         boundaryField {{ walls {{ type zeroGradient; }} }}\n"
    )
}

/// The forms of the case.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Form {
    /// interFoam's p_rgh, model type A, gradPForce.
    PRgh,
    /// cfdemSolverPiso's kinematic p, model type A, gradPForce and Archimedes.
    A,
    /// cfdemSolverPiso's kinematic p, model type B, Archimedes.
    B,
}

/// settlingSmall to `end` in `form`, under `root`; `p` the kinematic internalField.
fn prepare(root: &Path, form: Form, end: &str, p: &str) -> PathBuf {
    let cfd = prepare_settling_until(root, end);
    make_single_phase(root);
    let cp = cfd.join("constant/couplingProperties");
    let text = std::fs::read_to_string(&cp).unwrap();
    let forces = "forceModels         (DiFeliceDrag gradPForce);";
    assert!(text.contains(forces), "settlingSmall's forces");
    let (models, model_type) = match form {
        Form::PRgh => return cfd,
        Form::A => ("(DiFeliceDrag gradPForce Archimedes)", "A"),
        Form::B => ("(DiFeliceDrag Archimedes)", "B"),
    };
    let text = text.replace(
        forces,
        &format!("forceModels         {models};\nmodelType           {model_type};"),
    );
    std::fs::write(&cp, text).unwrap();
    std::fs::remove_file(cfd.join("0/p_rgh")).unwrap();
    std::fs::write(cfd.join("0/p"), kinematic_p(p)).unwrap();
    std::fs::write(cfd.join("system/fvSolution"), FV_SOLUTION).unwrap();
    // cfdemSolverPiso's scheme names: div(phi,U) and the stress of eps_f nuEff (CFDEM's
    // tutorials give them by `default`)
    let schemes = cfd.join("system/fvSchemes");
    let text = std::fs::read_to_string(&schemes).unwrap();
    let rho_form = "div(rhoPhi,U)  Gauss linearUpwind grad(U);";
    assert!(text.contains(rho_form), "settlingSmall's fvSchemes");
    let text = text.replace(
        rho_form,
        "div(phi,U)  Gauss linearUpwind grad(U);\n    \
         div(((voidfraction*nuEff)*dev2(T(grad(U))))) Gauss linear;",
    );
    std::fs::write(&schemes, text).unwrap();
    cfd
}

/// Run the solver in `cfd`, which must succeed: the log and the track.
fn solve(cfd: &Path) -> (String, Vec<String>, Vec<Vec<f64>>) {
    let (log, _) = run_coupled_track(cfd);
    let (names, track) = table(&cfd.join("postProcessing/particles/0/particleTrack.dat"));
    (log, names, track)
}

/// Means of the columns `cols` over the rows with time in [0.030, 0.039] s.
fn terminal(names: &[String], track: &[Vec<f64>], cols: &[&str]) -> Vec<f64> {
    let col = |c: &str| names.iter().position(|n| n == c).unwrap();
    let t = col("time");
    let rows: Vec<&Vec<f64>> = track
        .iter()
        .filter(|r| (0.030 - 1e-9..=0.039 + 1e-9).contains(&r[t]))
        .collect();
    assert!(rows.len() >= 40, "{} rows in the window", rows.len());
    cols.iter()
        .map(|c| rows.iter().map(|r| r[col(c)]).sum::<f64>() / rows.len() as f64)
        .collect()
}

/// The three forms settle the grain at the same terminal velocity within the bars of the
/// header; the cfdemSolverPiso forms log their treatments, write p as they read it, and no
/// p_rgh.
#[test]
fn kinematic_forms_settle_as_the_p_rgh_form() {
    let _serial = serial();
    let mut v = Vec::new();
    for form in [Form::PRgh, Form::B, Form::A] {
        let tmp = tempfile::tempdir().unwrap();
        let cfd = prepare(tmp.path(), form, "0.04", "uniform 0");
        let (log, names, track) = solve(&cfd);
        let m = terminal(&names, &track, &["vz", "Ufz"]);
        println!("{form:?}: v_t {:.9} m/s, Ufz {:.6e} m/s", m[0], m[1]);
        v.push((m[0], m[1]));
        if form == Form::PRgh {
            assert!(!log.contains("cfdemSolverPiso case:"), "{log}");
            continue;
        }
        for part in [
            "cfdemSolverPiso case: `0/p`: the kinematic pressure p/rho",
            "cfdemSolverPiso case: `system/fvSolution: PISO`: the loop's dictionary",
            "nCorrectors 3",
            "U with `\"(U|k|epsilon|R|nuTilda)\"` (no UFinal",
            "Reading field p (the kinematic pressure p/rho, as cfdemSolverPiso)",
            "PISO: Operating solver in PISO mode",
            if form == Form::B {
                "couplingProperties: `modelType`: B: mapped"
            } else {
                "couplingProperties: `modelType`: A: mapped"
            },
            "couplingProperties: `Archimedes`: -rho_f Vp g: the buoyancy",
            "Solving for p,",
        ] {
            assert!(log.contains(part), "{form:?} {part}:\n{log}");
        }
        assert!(!log.contains("p_rgh"), "{form:?}: no p_rgh in the log");
        let written = std::fs::read_to_string(cfd.join("0.04/p")).unwrap();
        assert!(written.contains("[0 2 -2 0 0 0 0]"), "{written}");
        assert!(!cfd.join("0.04/p_rgh").exists());
    }
    let (p_rgh, b, a) = (v[0], v[1], v[2]);
    assert!(p_rgh.0 < -0.02, "settles: {p_rgh:?}");
    let bar_a = 0.1 * p_rgh.1.abs().max(a.1.abs());
    assert!(
        (a.0 - p_rgh.0).abs() < bar_a,
        "A {} against p_rgh {}: bar {bar_a}",
        a.0,
        p_rgh.0
    );
    let bar_b = 0.0082 * a.0.abs();
    assert!(
        (b.0 - a.0).abs() < bar_b,
        "B {} against A {}: bar {bar_b}",
        b.0,
        a.0
    );
}

/// gradPForce of the kinematic p is `-Vp rho grad p` (CFDEM multiplies a kinematic p by
/// rho): a grain starting at rest in a fluid at rest with p = c (0.06 m - z), c = 9.81 m/s2,
/// gets at the first coupling `rho Vp c` from gradPForce (model type A) on top of what model
/// type B gives it, Archimedes' `rho Vp g` and the drag of its first DEM steps; the two runs
/// are the same but for gradPForce (the same DEM, the fluid at rest in both at the coupling).
/// Vp = pi (0.5 mm)^3 / 6 = 6.5450e-11 m3, rho 1000: `rho Vp g` = 6.4206e-7 N. Bars: the
/// difference A - B to 1e-6 relative (the track's digits; the cell gradient of a linear
/// field is exact in the grain's cell, which has neighbours on both sides); B against
/// Archimedes alone 2 % (the drag after 0.2 ms of free fall, v = g 2e-4 s: Stokes 3 pi mu d v
/// = 9.2e-9 N, 1.4 %). Without rho, gradPForce would add 6.4e-10 N.
#[test]
fn gradp_force_is_rho_grad_kinematic_p() {
    let _serial = serial();
    let one = 1000.0 * std::f64::consts::PI * 0.0005f64.powi(3) / 6.0 * 9.81;
    let mut f = Vec::new();
    for form in [Form::A, Form::B] {
        let tmp = tempfile::tempdir().unwrap();
        let cfd = prepare(tmp.path(), form, "0.0002", "uniform 0");
        // 5 x 5 x 30 cells of 2 mm, x fastest: the cell centre z of cell i
        let values: Vec<String> = (0..750)
            .map(|i| {
                let z = 0.001 + 0.002 * (i / 25) as f64;
                format!("{:.17e}", 9.81 * (0.06 - z))
            })
            .collect();
        let p = format!("nonuniform List<scalar> 750({})", values.join(" "));
        std::fs::write(cfd.join("0/p"), kinematic_p(&p)).unwrap();
        let (_, names, track) = solve(&cfd);
        let fz = names.iter().position(|n| n == "Fz").unwrap();
        println!("{form:?}: Fz {:e} N", track[0][fz]);
        f.push(track[0][fz]);
    }
    let (a, b) = (f[0], f[1]);
    assert!(
        ((a - b) - one).abs() < 1e-6 * one,
        "gradPForce: A - B = {} N, expected {one} N",
        a - b
    );
    assert!((b - one).abs() < 0.02 * one, "B: {b} N, Archimedes {one} N");
}

/// A cfdemSolverPiso case restarted from a write time (`startFrom latestTime`) continues as
/// the uninterrupted run, bit for bit: the kinematic p, U, phi and the coupling fields of the
/// last write time byte for byte, and every row of the particle track after the restart
/// equal. The restart must bring back what the coupled VOF restart brings back (the DEM state
/// from `liggghts.restart`, the old-time fields and the time-step history), here without an
/// alpha field and with p read and written in m2/s2: a restart that read p as p_rgh (Pa) or
/// dropped the old-time U would differ from the first step on.
#[test]
fn kinematic_restart_is_the_uninterrupted_run() {
    let _serial = serial();
    let tmp = tempfile::tempdir().unwrap();
    let full = prepare(&tmp.path().join("full"), Form::B, "0.03", "uniform 0");
    let (log, names, track) = solve(&full);
    assert!(full.join("0.02/liggghts.restart").is_file(), "{log}");
    copy_dir(&tmp.path().join("full"), &tmp.path().join("restarted"));
    let restarted = tmp.path().join("restarted/CFD");
    std::fs::remove_dir_all(restarted.join("0.03")).unwrap();
    std::fs::remove_dir_all(restarted.join("postProcessing")).unwrap();
    set_entry(
        &restarted.join("system/controlDict"),
        "startFrom",
        "latestTime",
    );
    let out = run_in(&restarted, &solver(), &[]);
    let log = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "{log}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(log.contains("-> `read_restart "), "{log}");
    let tracks: Vec<_> = std::fs::read_dir(restarted.join("postProcessing/particles"))
        .unwrap()
        .map(|e| e.unwrap().path().join("particleTrack.dat"))
        .filter(|p| p.is_file())
        .collect();
    assert_eq!(tracks.len(), 1, "one track after the restart: {tracks:?}");
    let (names_again, track_again) = table(&tracks[0]);
    assert_eq!(names, names_again);
    let t = names.iter().position(|n| n == "time").unwrap();
    assert!(
        track_again.len() >= 40,
        "{} rows after the restart",
        track_again.len()
    );
    for row in &track_again {
        let same = track
            .iter()
            .find(|r| (r[t] - row[t]).abs() < 1e-9)
            .unwrap_or_else(|| panic!("no row at t = {} in the uninterrupted run", row[t]));
        assert_eq!(same, row, "the particle at t = {}", row[t]);
    }
    for f in ["p", "U", "phi", "voidfraction", "Ksl", "Us"] {
        let a = std::fs::read(full.join("0.03").join(f)).unwrap();
        let b = std::fs::read(restarted.join("0.03").join(f))
            .unwrap_or_else(|e| panic!("0.03/{f} after the restart: {e}"));
        assert!(a == b, "0.03/{f} differs from the uninterrupted run");
    }
}
