//! fvc::ddtCorr with eps_f (foam-lib/pEqn.C): water flowing uniformly at
//! U = 0.2 m/s through a uniform porous medium, eps_f = 0.8 from a voidfraction file, in the
//! periodic channel of tests/cases/periodicChannel (cyclic in x, slip walls, 40 x 20 cells
//! of 2.5 mm, alpha1 = 1 everywhere), 0.3 s. Nothing acts on the flow: the exact solution
//! keeps U and the superficial face flux phi = eps_f U.Sf = 1e-6 m3/s on every x face.
//!
//! The old form of the term, ddtCorr(U, phi) with the superficial phi beside the interstitial
//! U, took phi0 - U0.Sf = (eps_f - 1) U0.Sf for a velocity mismatch and kept a flux 16 % low
//! (8.396e-7 at 0.1 s: U stays uniform, so the pressure cannot remove the error; the
//! ddtCouplingCoeff 1 - |phiCorr|/|phi0| = 0.75 lets it through). The interstitial form,
//! ddtCorr(U, phi0/eps_f,0), is zero for this flow. What remains is the start-up from the
//! initial flux (OpenFOAM's createPhi makes flux(U), the interstitial flux, at t = 0), which
//! the coupling coefficient removes step by step: 2.4e-3 at 0.05 s, 7.0e-5 at 0.1 s. The
//! tolerance at 0.3 s, 1e-6 relative, lies far below the old form's error and above that
//! decay.

mod common;

use cfdem_vof::post::foamfile::read_field;
use common::*;

#[test]
fn uniform_flow_through_a_porous_medium_keeps_its_superficial_flux() {
    let tmp = tempfile::tempdir().unwrap();
    let case = tmp.path().join("porousChannel");
    copy_dir(&repo("tests/cases/periodicChannel"), &case);
    run_ok(&case, "blockMesh", &[]);
    let alpha = std::fs::read_to_string(case.join("0/alpha.water.orig")).unwrap();
    std::fs::write(
        case.join("0/alpha.water"),
        alpha.replace("internalField   uniform 0;", "internalField   uniform 1;"),
    )
    .unwrap();
    std::fs::write(
        case.join("0/voidfraction"),
        alpha
            .replace("internalField   uniform 0;", "internalField   uniform 0.8;")
            .replace("alpha.water", "voidfraction"),
    )
    .unwrap();
    run_ok(&case, solver().to_str().unwrap(), &[]);

    let (eps, u, sf) = (0.8, 0.2, 0.0025 * 0.0025);
    let expect = eps * u * sf;
    // 40 x 20 cells: 39 x 20 internal x faces and 40 x 19 y faces (zero flux)
    let phi = read_field(&case.join("0.3/phi"))
        .unwrap()
        .scalars(39 * 20 + 40 * 19)
        .unwrap();
    let x_faces: Vec<f64> = phi
        .iter()
        .copied()
        .filter(|f| f.abs() > 0.1 * expect)
        .collect();
    assert_eq!(x_faces.len(), 39 * 20);
    let worst = x_faces
        .iter()
        .map(|f| ((f - expect) / expect).abs())
        .fold(0.0, f64::max);
    println!("superficial flux at 0.3 s: worst |phi - eps U Sf| / (eps U Sf) = {worst:e}");
    assert!(worst <= 1e-6, "{worst:e}");
}
