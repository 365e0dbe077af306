//! viscForce against a flow whose div(tau) is known: two grains held in place (fix move,
//! v = 0) in the channel of the Couette study (tutorials/studies/couette: walls 0.01 m
//! apart, periodic in x, 40 x 20 cells of 0.5 mm), one-way (`momCoupleModel off`: the fluid
//! feels neither the grains nor their void fraction), `forceModels (SchillerNaumannDrag
//! viscForce)`, mu_f = 0.1 Pa s, 2 s (the slowest transient decays as exp(-pi^2 nu t / H^2)
//! = exp(-10 t) or faster, 2e-9 at 2 s). Grains of 0.5 mm at the centre of a wall cell
//! (y = 0.25 mm) and of an inner cell (y = 2.75 mm).
//!
//! - Plane Poiseuille flow, driven by a uniform body force S = 100 N/m3 along x (fvOptions
//!   vectorSemiImplicitSource; p_rgh stays uniform): the steady state has div(tau) = -S =
//!   dp/dx of the equivalent pressure-driven flow, in every cell, walls included (the
//!   discrete momentum equation is that balance). viscForce = Vp div(tau) = -Vp S =
//!   -6.544984695e-9 N (Vp = pi/6 (5e-4)^3 = 6.544984695e-11 m3), against the flow.
//! - Couette flow (walls at -+0.0005 m/s, no source): div(tau) = 0, viscForce = 0.
//!
//! viscForce is the track's force minus the drag law evaluated at the track's fluid velocity
//! and void fraction (the same code the solver ran). The track has 10 significant digits
//! (rounding 5e-10 relative of the force and of the fluid velocity), and the drag is up to
//! 730 times viscForce here (the inner grain: 4.8e-6 N against 6.5e-9 N), so the difference
//! is known to 730 * 2 * 5e-10 = 7.3e-7 of viscForce; the steady state is reached to 2e-9.
//! The bars: 2e-6 of Vp S for Poiseuille (relative), and 2e-6 Vp S for Couette (absolute;
//! its drag is smaller). A viscForce of the wrong sign, a missing wall or cyclic face in the
//! shim's sums, or the stress without mu misses by 1 and more (relative).
//! Measured: see docs/cfdem.md ("viscForce and surfaceTensionForce").

mod common;

use cfdem_vof::coupling::forces::{
    FluidAtParticle, ForceModel, ParticleForce, ParticleState, SchillerNaumannDrag,
};
use common::*;
use std::path::{Path, PathBuf};

const S: f64 = 100.0;
const D: f64 = 5e-4;
const RHO: f64 = 980.0;
const MU: f64 = 0.1;

const COUPLING: &str = r#"FoamFile { version 2.0; format ascii; class dictionary; object couplingProperties; }
couplingInterval    100;
voidFractionModel   centre;
centreProps { alphaMin 0.3; }
forceModels         (SchillerNaumannDrag viscForce);
viscForceProps { velocityFieldName "U"; interpolation false; treatForceExplicit true; }
momCoupleModel      off;
liggghtsScript      "../DEM/in.liggghts_run";
lostParticles       stop;
"#;

/// The Couette study's case in `dir` with mu_f = 0.1 Pa s, 1 mm thick, 40 x 20 cells, the
/// two held grains, 2 s; `poiseuille`: walls at rest and the body force S.
fn prepare(dir: &Path, poiseuille: bool) -> PathBuf {
    let cfd = dir.join("CFD");
    copy_dir(&repo("tutorials/studies/couette/CFD"), &cfd);
    std::fs::create_dir_all(dir.join("DEM")).unwrap();
    let script = held_grains_script(
        "p f f",
        "0 0.02 0 0.01 0 0.001",
        "5e-5",
        &["0.01025 0.00025 0.0005", "0.01025 0.00275 0.0005"],
        "5e-4",
    );
    std::fs::write(dir.join("DEM/in.liggghts_run"), script).unwrap();
    std::fs::write(cfd.join("constant/couplingProperties"), COUPLING).unwrap();
    for _ in 0..2 {
        edit(
            &cfd,
            "constant/transportProperties",
            "nu              1.0204081632653061e-05;",
            "nu              1.0204081632653061e-04;",
        );
    }
    let mesh = "system/blockMeshDict";
    edit(&cfd, mesh, "thickness   1;", "thickness   10;");
    edit(&cfd, mesh, "nx          80;", "nx          40;");
    edit(&cfd, mesh, "ny          40;", "ny          20;");
    edit(
        &cfd,
        "system/controlDict",
        "endTime         4;",
        "endTime         2;",
    );
    if poiseuille {
        for wall in ["(-0.0005 0 0)", "(0.0005 0 0)"] {
            edit(&cfd, "0/U", &format!("uniform {wall};"), "uniform (0 0 0);");
        }
        std::fs::write(
            cfd.join("constant/fvOptions"),
            format!(
                "FoamFile {{ version 2.0; format ascii; class dictionary; object fvOptions; }}
bodyForce {{ type vectorSemiImplicitSource; selectionMode all; volumeMode specific;
  injectionRateSuSp {{ U (({S} 0 0) 0); }} }}\n"
            ),
        )
        .unwrap();
    }
    run_ok(&cfd, "blockMesh", &[]);
    cfd
}

/// Per grain (by y) at the last coupling step: (y, viscForce), the track's force less the
/// drag at the track's fluid state.
fn visc_forces(cfd: &Path) -> Vec<(f64, [f64; 3])> {
    let (_log, track) = run_coupled_track(cfd);
    let rows: Vec<Vec<f64>> = track
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect())
        .collect();
    let t_end = rows.last().expect("a track")[0];
    assert!((t_end - 2.0).abs() < 0.01, "ran to 2 s: {t_end}");
    rows.iter()
        .filter(|r| r[0] == t_end)
        .map(|r| {
            assert_eq!(&r[5..8], &[0.0; 3], "held");
            let fluid = FluidAtParticle {
                u: [r[12], r[13], r[14]],
                eps: r[11],
                rho: RHO,
                mu: MU,
                ..FluidAtParticle::default()
            };
            let p = ParticleState {
                v: [0.0; 3],
                diameter: D,
            };
            let mut drag = ParticleForce::default();
            SchillerNaumannDrag.add(&fluid, &p, &mut drag);
            (r[3], std::array::from_fn(|i| r[8 + i] - drag.drag[i]))
        })
        .collect()
}

#[test]
fn visc_force_in_poiseuille_and_couette_flow() {
    let vp_s = std::f64::consts::PI / 6.0 * D.powi(3) * S;
    assert!((vp_s - 6.544984695e-9).abs() < 1e-17);

    let tmp = tempfile::tempdir().unwrap();
    let poiseuille = visc_forces(&prepare(&tmp.path().join("poiseuille"), true));
    assert_eq!(poiseuille.len(), 2, "{poiseuille:?}");
    for (y, f) in &poiseuille {
        let err = (f[0] + vp_s).abs() / vp_s;
        println!(
            "Poiseuille y = {y}: viscForce {f:?}, -Vp S = {:e}, rel. err {err:e}",
            -vp_s
        );
        assert!(err <= 2e-6, "y = {y}: {f:?} against -Vp S = {:e}", -vp_s);
        assert!(f[1].abs() <= 2e-6 * vp_s && f[2] == 0.0, "{f:?}");
    }

    let couette = visc_forces(&prepare(&tmp.path().join("couette"), false));
    assert_eq!(couette.len(), 2, "{couette:?}");
    for (y, f) in &couette {
        let rel = f.iter().map(|c| c.abs()).fold(0.0, f64::max) / vp_s;
        println!("Couette y = {y}: viscForce {f:?}, |F| / (Vp S) = {rel:e}");
        assert!(rel <= 2e-6, "y = {y}: {f:?}");
    }
}
