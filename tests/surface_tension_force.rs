//! surfaceTensionForce at a curved interface: the water drop of tests/cases/periodicBlob
//! (radius 12 mm, centre (0.08, 0.035), a staircase of 2.5 mm cells, sigma 0.07 N/m) at rest,
//! without gravity, and three grains of 0.5 mm held (fix move) in the cells at y = 36.25 mm:
//! the drop's centre cell, and the water cells at its right and left edges (x = 80 -+
//! 11.25 mm; their neighbours at -+13.75 mm are air). One-way, `forceModels
//! (SchillerNaumannDrag surfaceTensionForce)`, one step: the force of the first coupling is
//! computed from the initial fluid (at rest: no drag), so the track's force is
//! `Vp f_sigma` alone, f_sigma = interFoam's reconstruct(interpolate(sigma K) snGrad(alpha)
//! |Sf|).
//!
//! What must hold, and why:
//! - the centre cell has water all around: snGrad(alpha) = 0 on its faces, F = 0 (measured
//!   6e-46 N: round-off; the bar is 1e-12 of the edge force, as for F_z in this 2D case);
//! - the edge cells: the force points into the drop (the continuum surface force of a convex
//!   liquid, K > 0 and grad(alpha) inward), along x to within 10 % (they sit 1.25 mm off the
//!   drop's horizontal axis; a wrong sign of K or of grad(alpha) flips it);
//! - the staircase is mirror-symmetric about x = 0.08: the two edge forces are mirror images
//!   (x opposite, y equal) to 1e-9 relative (round-off of the sums, far below the 1e-2 a
//!   shifted cell would give);
//! - the magnitude is of the order of `Vp sigma (1 / R) |grad alpha|`, with |grad alpha| of
//!   one cell, 1 / h = 400 1/m: 0.07 / 0.012 * 400 * 6.545e-11 = 1.53e-7 N; the staircase's
//!   discrete curvature is not 1 / R, so the bar is a factor of 5 either way (a missing
//!   sigma, a missing |Sf| or an unscaled reconstruct miss by more than 10). Measured: F_x =
//!   -+8.196e-8 N, 0.54 of that scale, y components 5e-22 N.

mod common;

use common::*;
use std::path::Path;

const COUPLING: &str = r#"FoamFile { version 2.0; format ascii; class dictionary; object couplingProperties; }
couplingInterval    100;
voidFractionModel   centre;
centreProps { alphaMin 0.3; }
forceModels         (SchillerNaumannDrag surfaceTensionForce);
surfaceTensionForceProps { stfFieldName "surfaceTensionForce"; }
momCoupleModel      off;
liggghtsScript      "../DEM/in.liggghts_run";
lostParticles       stop;
"#;

/// periodicBlob at rest, one coupled step, the three grains.
fn prepare(dir: &Path) -> std::path::PathBuf {
    let cfd = dir.join("CFD");
    copy_dir(&repo("tests/cases/periodicBlob"), &cfd);
    std::fs::create_dir_all(dir.join("DEM")).unwrap();
    let script = held_grains_script(
        "f f f",
        "0 0.1 0 0.05 0 0.0025",
        "1e-5",
        &[
            "0.08125 0.03625 0.00125",
            "0.09125 0.03625 0.00125",
            "0.06875 0.03625 0.00125",
        ],
        "5e-4",
    );
    std::fs::write(dir.join("DEM/in.liggghts_run"), script).unwrap();
    std::fs::write(cfd.join("constant/couplingProperties"), COUPLING).unwrap();
    edit(&cfd, "0/U", "uniform (0.5 0.25 0)", "uniform (0 0 0)");
    let control = "system/controlDict";
    edit(
        &cfd,
        control,
        "endTime         0.3;",
        "endTime         0.001;",
    );
    edit(&cfd, control, "adjustTimeStep  yes;", "adjustTimeStep  no;");
    mesh_and_set_fields(&cfd);
    cfd
}

#[test]
fn surface_tension_force_points_into_the_drop() {
    let tmp = tempfile::tempdir().unwrap();
    let (_log, track) = run_coupled_track(&prepare(tmp.path()));
    let rows: Vec<Vec<f64>> = track
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect())
        .collect();
    let first = rows[0][0];
    let force = |x: f64| -> [f64; 3] {
        let r = rows
            .iter()
            .find(|r| r[0] == first && (r[2] - x).abs() < 1e-9)
            .unwrap_or_else(|| panic!("a grain at x = {x}: {track}"));
        assert_eq!(&r[12..15], &[0.0; 3], "fluid at rest: no drag");
        [r[8], r[9], r[10]]
    };
    let (centre, right, left) = (force(0.08125), force(0.09125), force(0.06875));
    println!("centre {centre:?}\nright {right:?}\nleft {left:?}");
    let tiny = |f: f64| f.abs() <= 1e-12 * right[0].abs();
    assert!(
        centre.iter().all(|c| tiny(*c)),
        "no interface in the centre cell"
    );
    let scale = 0.07 / 0.012 * 400.0 * std::f64::consts::PI / 6.0 * 5e-4_f64.powi(3);
    assert!((scale - 1.527e-7).abs() < 1e-10);
    assert!(right[0] < 0.0 && left[0] > 0.0, "into the drop");
    for f in [right, left] {
        assert!(
            f[1].abs() <= 0.1 * f[0].abs() && tiny(f[2]),
            "along x: {f:?}"
        );
        let ratio = f[0].abs() / scale;
        println!("|F_x| / (Vp sigma / R / h) = {ratio}");
        assert!((0.2..=5.0).contains(&ratio), "{f:?}");
    }
    assert!(
        (right[0] + left[0]).abs() <= 1e-9 * right[0].abs(),
        "mirror x"
    );
    assert!(
        (right[1] - left[1]).abs() <= 1e-9 * right[0].abs(),
        "mirror y"
    );
}
