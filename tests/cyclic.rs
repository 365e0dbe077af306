//! Cyclic (periodic) patches in the VOF, against interFoam on the same case: a water drop
//! in air carried by a uniform diagonal flow across both cyclic pairs of a fully periodic
//! box (tests/cases/periodicBlob; it crosses the right/left pair, the top/bottom pair and
//! the corner), with the MULES variants, and a sloshing water layer carried along a channel
//! with walls at the bottom and the top and a cyclic pair in x (tests/cases/periodicChannel,
//! gravity; the wall patch comes first in the boundary list). 800 cells, 0.3 s each.
//!
//! Tolerance: the same solver on the periodicBlob case with the four cyclic patches
//! turned into slip walls (code paths that existed before cyclic support) differs from
//! interFoam by a mean |d alpha| of 2.6e-10 at 0.3 s (round-off amplified by the
//! iterative solvers), so 1e-9 is the bar; leaving out the cyclic synchronisation of the
//! MULES limiter (one face pair limited differently on its two sides) gives 9e-4 at 0.05 s.
//! Measured here (writePrecision 17): periodicBlob 2.6e-13, periodicChannel 7.8e-13, worst
//! over 0 ... 0.3 s. The dam break's 1e-12 would leave these 1.3x of margin over round-off;
//! 1e-9 is still five orders below the smallest algorithmic change (nLimiterIter 3 instead
//! of 5: 7e-5) and six below a missing limiter synchronisation.

mod common;

use cfdem_vof::post::check::TolSpec;
use common::*;
use std::path::Path;

/// Copies tests/cases/`name` to `dir`/ours and `dir`/interFoam with `edits`, runs both
/// solvers and checks alpha.water at every write time (0, 0.05, ..., 0.3 s): mean |d alpha|
/// <= 1e-9, liquid volume within 1e-12 of interFoam's, and the excursion out of [0, 1]
/// equal to interFoam's within 1e-9.
fn check_against_interfoam(dir: &Path, name: &str, label: &str, edits: &[Edit]) {
    let ours = dir.join("ours");
    let reference = dir.join("interFoam");
    copy_dir(&repo(&format!("tests/cases/{name}")), &ours);
    for (file, from, to) in edits {
        edit(&ours, file, from, to);
    }
    mesh_and_set_fields(&ours);
    let cmp = run_against_interfoam(&ours, &reference);
    println!("{label}:\n{}", cmp.table());
    assert_eq!(cmp.rows.len(), 7, "{label}: write times 0, 0.05, ..., 0.3");
    let all = TolSpec {
        tol: 1e-9,
        t_max: None,
    };
    let checks = [
        cmp.check_mean(all),
        cmp.check_volume(TolSpec { tol: 1e-12, ..all }),
        cmp.check_bounds_vs_ref(all),
    ];
    for c in &checks {
        println!("  {c}");
    }
    assert!(checks.iter().all(|c| c.passed()), "{label}: a check failed");
}

#[test]
fn periodic_drop_matches_interfoam() {
    let variants: &[(&str, &[Edit])] = &[
        ("MULESCorr, 2 correctors", &[]),
        ("explicit MULES, 2 sub-cycles", EXPLICIT_MULES_2_SUBCYCLES),
        (
            "nLimiterIter 3, div(phirb,alpha) Gauss vanLeer",
            LIMITER_3_VANLEER,
        ),
    ];
    let tmp = tempfile::tempdir().unwrap();
    for (i, (label, edits)) in variants.iter().enumerate() {
        let dir = tmp.path().join(format!("v{i}"));
        check_against_interfoam(&dir, "periodicBlob", label, edits);
    }
}

#[test]
fn periodic_channel_with_walls_matches_interfoam() {
    let tmp = tempfile::tempdir().unwrap();
    check_against_interfoam(
        tmp.path(),
        "periodicChannel",
        "walls and a cyclic pair",
        &[],
    );
}

/// A quarter annulus whose two cyclic sides are related by a 90 degree rotation: refused
/// before the first step, naming the patch, with a fix, and nothing written.
#[test]
fn rotational_cyclic_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let case = tmp.path().join("sector");
    copy_dir(&repo("tests/cases/periodicBlob"), &case);
    std::fs::write(
        case.join("system/blockMeshDict"),
        r#"FoamFile { version 2.0; format ascii; class dictionary; object blockMeshDict; }
vertices
(
    (0.05 0 0) (0.1 0 0) (0 0.1 0) (0 0.05 0)
    (0.05 0 0.0025) (0.1 0 0.0025) (0 0.1 0.0025) (0 0.05 0.0025)
);
blocks ( hex (0 1 2 3 4 5 6 7) (8 8 1) simpleGrading (1 1 1) );
edges
(
    arc 1 2 (0.0707107 0.0707107 0)
    arc 5 6 (0.0707107 0.0707107 0.0025)
    arc 0 3 (0.0353553 0.0353553 0)
    arc 4 7 (0.0353553 0.0353553 0.0025)
);
boundary
(
    left
    {
        type cyclic; neighbourPatch right; faces ((0 4 5 1));
        transform rotational; rotationAxis (0 0 1); rotationCentre (0 0 0);
    }
    right
    {
        type cyclic; neighbourPatch left; faces ((3 2 6 7));
        transform rotational; rotationAxis (0 0 1); rotationCentre (0 0 0);
    }
    top { type wall; faces ((0 3 7 4) (1 5 6 2)); }
    frontAndBack { type empty; faces ((0 1 2 3) (4 7 6 5)); }
);
"#,
    )
    .unwrap();
    let cyclic = r#""(left|right|top|bottom)" { type cyclic; }"#;
    for (file, wall) in [
        ("0/U", "noSlip"),
        ("0/p_rgh", "zeroGradient"),
        ("0/alpha.water.orig", "zeroGradient"),
    ] {
        let to = format!(r#""(left|right)" {{ type cyclic; }} top {{ type {wall}; }}"#);
        let p = case.join(file);
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(text.contains(cyclic));
        std::fs::write(&p, text.replace(cyclic, &to)).unwrap();
    }
    edit(&case, "0/U", "uniform (0.5 0.25 0)", "uniform (0 0 0)");
    mesh_and_set_fields(&case);
    let out = run_in(&case, &solver(), &[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{stderr}");
    assert_eq!(out.status.code(), Some(1), "exit status");
    for e in [
        "0/alpha.water",
        "boundaryField/left/type",
        "rotational",
        "fix:",
    ] {
        assert!(stderr.contains(e), "the error names `{e}`");
    }
    assert!(!case.join("0.001").exists(), "no time directory written");
}
