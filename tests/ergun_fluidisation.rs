//! Fluidisation of a free bed against Wen & Yu (tutorials/ergun, its default fluidisation
//! run `CFD-fluidiseOverlapFine/`, run as the tutorial runs it): 740 free glass grains of
//! 2 mm poured onto the distributor (a bed of 37 mm), water raised from 0 to 0.045 m/s over
//! 2 s after 0.3 s at rest, `voidFractionModel overlap` on 4 x 4 x 32 cells of 3 mm (SR 1.5),
//! GidaspowDrag + gradPForce, implicit coupling.
//!
//! The check is the tutorial's own (`./validate fluidiseOverlapFine`, `foamCompare
//! fluidisation`): U_mf, where the fit dp = a U + b U^2 of the fixed-bed branch reaches the
//! bed's buoyant weight per area, within 10 % of Wen & Yu's correlation (measured +7.70 %,
//! docs/coupling.md "Results (fluidisation)"; a drag 10 % too low moves it by +8 %, a dropped
//! inertial term by +83 %). The validate script prints FAIL, and exits non-zero, when the
//! pressure drop never reaches the weight (U_mf = inf) or its data are missing. 94 s on a
//! free core (measured +7.70 %, as the tutorial); the only test that fluidises a bed.

mod common;

use std::path::Path;
use std::process::Command;

use common::*;

/// `./NAME ARGS` in `dir` with the solver and foamCompare first on PATH; returns (success,
/// stdout + stderr).
fn script(dir: &Path, name: &str, args: &[&str]) -> (bool, String) {
    let bin = solver().parent().unwrap().to_path_buf();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let out = Command::new(dir.join(name))
        .args(args)
        .current_dir(dir)
        .env("PATH", path)
        .env("WM_PROJECT_DIR", "/usr/share/openfoam")
        .output()
        .unwrap_or_else(|e| panic!("cannot run {name} in {}: {e}", dir.display()));
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status.success(), text)
}

#[test]
fn ergun_fluidisation_reaches_wen_and_yu() {
    let _foam_compare = foam_compare();
    let tmp = tempfile::tempdir().unwrap();
    for d in ["tutorials/ergun", "tutorials/scripts"] {
        copy_dir(&repo(d), &tmp.path().join(d));
    }
    let case = tmp.path().join("tutorials/ergun");
    let (ok, text) = script(&case, "Allclean", &[]);
    assert!(ok, "Allclean: {text}");
    let (ok, text) = script(&case, "Allrun", &["fluidiseOverlapFine"]);
    assert!(ok, "Allrun fluidiseOverlapFine: {text}");
    let (ok, text) = script(&case, "validate", &["fluidiseOverlapFine"]);
    println!("{text}");
    let check = text
        .lines()
        .find(|l| l.trim_start().starts_with("CHECK U_mf"))
        .unwrap_or_else(|| panic!("no CHECK U_mf line: {text}"));
    assert!(ok && check.ends_with("PASS"), "{check}\n{text}");
}
