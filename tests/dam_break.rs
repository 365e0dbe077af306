//! damBreak: the upstream interFoam case, copied unchanged (only `application` changed, and
//! `writePrecision 17` so that the comparison sees round-off rather than the 6 digits of
//! the upstream case), run by cfdemSolverVOF and by interFoam to 1 s; alpha.water compared
//! at every write time.
//!
//! Tolerances. Our VOF is interFoam's algorithm evaluated in another order, so up to 0.2 s
//! the fields differ by round-off only: measured 1.3e-16 (mean |d alpha|, V-weighted; the
//! alpha-control variants up to 7.7e-16). The bar up to 0.2 s is 1e-12: three orders above
//! round-off, seven below the smallest algorithmic change we know of: our run against
//! interFoam with nLimiterIter 3 instead of 5 differs by 6.9e-5 at 0.2 s
//! (`limiter_iterations_are_seen` runs exactly that and requires the check to fail). The
//! difference grows from 7.7e-13 at 0.3 s to 8.8e-9 at 0.35 s and 3.0e-5 at 1 s as the splash
//! amplifies round-off (the nLimiterIter change: 2.5e-2 at 1 s), so the bar through 1 s is
//! 1e-3. The liquid volumes agree to 6.5e-7 relative through 1 s (tol 1e-3) and to 5e-16 in
//! the variants to 0.2 s (tol 1e-12).

mod common;

use cfdem_vof::post::check::TolSpec;
use common::*;

/// The parity bar up to 0.2 s: mean |d alpha| <= 1e-12 at every write time.
const EARLY: TolSpec = TolSpec {
    tol: 1e-12,
    t_max: Some(0.2),
};

#[test]
fn dam_break_matches_interfoam() {
    let tmp = tempfile::tempdir().unwrap();
    let ours = tmp.path().join("ours");
    let reference = tmp.path().join("interFoam");
    upstream_dam_break(&ours);
    let cmp = run_against_interfoam(&ours, &reference);
    println!("{}", cmp.table());
    assert_eq!(cmp.rows.len(), 21, "write times 0, 0.05, ..., 1");
    assert!(
        cmp.only_case.is_empty() && cmp.only_ref.is_empty(),
        "same write times"
    );

    let checks = [
        cmp.check_mean(EARLY),
        cmp.check_mean(TolSpec {
            tol: 1e-3,
            t_max: None,
        }),
        cmp.check_volume(TolSpec {
            tol: 1e-3,
            t_max: None,
        }),
    ];
    for c in &checks {
        println!("{c}");
    }
    assert!(checks.iter().all(|c| c.passed()), "a check failed");

    // Boundedness. interFoam's own MULES (nLimiterIter 5) leaves alpha outside [0, 1] by up
    // to 1.4e-5 on this case (0.25-0.3 s), so the 1e-6 cannot hold for a solver
    // that is interFoam's algorithm; what must hold is that ours is as bounded as
    // interFoam's: worst excursion equal to interFoam's within 1e-6.
    let excursion = |mn: f64, mx: f64| (-mn).max(mx - 1.0).max(0.0);
    let ours_worst = cmp
        .rows
        .iter()
        .map(|r| excursion(r.min_case, r.max_case))
        .fold(0.0, f64::max);
    let ref_worst = cmp
        .rows
        .iter()
        .map(|r| excursion(r.min_ref, r.max_ref))
        .fold(0.0, f64::max);
    println!("worst excursion out of [0, 1]: ours {ours_worst:.3e}, interFoam {ref_worst:.3e}");
    assert!((ours_worst - ref_worst).abs() <= 1e-6);
}

/// The alpha controls of fvSolution and the phirb scheme, each variant against interFoam
/// with the same settings, to 0.2 s: mean |d alpha| <= 1e-12 at every write time.
#[test]
fn dam_break_alpha_controls_match_interfoam() {
    let variants: &[(&str, &[Edit])] = &[
        ("explicit MULES, 2 sub-cycles", EXPLICIT_MULES_2_SUBCYCLES),
        (
            "MULESCorr, 3 sub-cycles, 1 corrector, cAlpha 0.5",
            &[
                (
                    "system/fvSolution",
                    "nAlphaSubCycles 1;",
                    "nAlphaSubCycles 3;",
                ),
                (
                    "system/fvSolution",
                    "nAlphaCorr      2;",
                    "nAlphaCorr      1;",
                ),
                (
                    "system/fvSolution",
                    "cAlpha          1;",
                    "cAlpha          0.5;",
                ),
            ],
        ),
        (
            "nLimiterIter 3, div(phirb,alpha) Gauss vanLeer",
            LIMITER_3_VANLEER,
        ),
        (
            "fixedValue alpha on the left wall",
            &[(
                "0/alpha.water",
                "type            zeroGradient;",
                "type            fixedValue; value uniform 1;",
            )],
        ),
    ];
    let tmp = tempfile::tempdir().unwrap();
    let base = tmp.path().join("base");
    upstream_dam_break(&base);
    set_entry(&base.join("system/controlDict"), "endTime", "0.2");
    for (i, (name, edits)) in variants.iter().enumerate() {
        let ours = tmp.path().join(format!("ours{i}"));
        let reference = tmp.path().join(format!("interFoam{i}"));
        copy_dir(&base, &ours);
        for (file, from, to) in edits.iter() {
            edit(&ours, file, from, to);
        }
        let cmp = run_against_interfoam(&ours, &reference);
        assert_eq!(cmp.rows.len(), 5, "{name}: write times 0 ... 0.2");
        let mean = cmp.check_mean(EARLY);
        let vol = cmp.check_volume(TolSpec {
            tol: 1e-12,
            t_max: None,
        });
        println!("{name}:\n  {mean}\n  {vol}");
        assert!(mean.passed() && vol.passed(), "{name}");
    }
}

/// The parity check is able to fail: interFoam with nLimiterIter 3 (its limiter stopped two
/// iterations early, a 7e-5 change at 0.2 s) against our run with the case's 5 must fail the
/// 1e-12 bar up to 0.2 s, by more than 1e-6.
#[test]
fn limiter_iterations_are_seen() {
    let tmp = tempfile::tempdir().unwrap();
    let ours = tmp.path().join("ours");
    let reference = tmp.path().join("interFoam");
    upstream_dam_break(&ours);
    set_entry(&ours.join("system/controlDict"), "endTime", "0.2");
    let cmp = run_against_interfoam_with(&ours, &reference, &LIMITER_3_VANLEER[..1]);
    let mean = cmp.check_mean(EARLY);
    println!(
        "{}\nnLimiterIter 5 (ours) vs 3 (interFoam): {mean}",
        cmp.table()
    );
    assert!(
        !mean.passed(),
        "the parity check must see the limiter change"
    );
    assert!(mean.measured > 1e-6, "{mean}");
}

/// CFDEM-PFM's alpha controls (cfdemSolverMultiphase reads no nAlphaCorr): without
/// `nAlphaCorr` and with explicit MULES the VOF is `nAlphaCorr 1`, to the last digit, with a
/// log line; `nAlphaCorr 2` gives other fields (so the equality can fail).
#[test]
fn dam_break_without_n_alpha_corr_is_one_explicit_mules_solve() {
    let tmp = tempfile::tempdir().unwrap();
    let base = tmp.path().join("base");
    upstream_dam_break(&base);
    set_entry(&base.join("system/controlDict"), "endTime", "0.1");
    set_entry(&base.join("system/controlDict"), "writePrecision", "17");
    set_application(&base, "cfdemSolverVOF");
    edit(
        &base,
        "system/fvSolution",
        "MULESCorr       yes;",
        "MULESCorr       no;",
    );
    let run = |name: &str, n_alpha_corr: &str| {
        let dir = tmp.path().join(name);
        copy_dir(&base, &dir);
        edit(
            &dir,
            "system/fvSolution",
            "nAlphaCorr      2;",
            n_alpha_corr,
        );
        run_ok(&dir, solver().to_str().unwrap(), &[]);
        let alpha = std::fs::read_to_string(dir.join("0.1/alpha.water")).unwrap();
        let log = std::fs::read_to_string(dir.join("log.cfdemSolverVOF")).unwrap();
        (alpha, log)
    };
    let (absent, log) = run("absent", "");
    let (one, _) = run("one", "nAlphaCorr      1;");
    let (two, _) = run("two", "nAlphaCorr      2;");
    assert!(
        log.contains("`solvers/\"alpha.water.*\"/nAlphaCorr` absent: 1"),
        "{log}"
    );
    assert_eq!(absent, one, "no nAlphaCorr is nAlphaCorr 1");
    assert_ne!(one, two, "nAlphaCorr 2 changes the fields");
}
