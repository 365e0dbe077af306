//! tutorials/studies/validate on the shipped results (docs/tradeoffs/<study>/study.csv, read
//! with `--from`): the checks that pass there pass, and each fails, rather than being
//! skipped, when the data are missing (no study.csv, a failed variant without rows) or a
//! value moves out of the printed tolerance. Python only: well under a second.

mod common;

use common::*;
use std::path::Path;
use std::process::Command;

/// Runs `validate --from dir studies...`: (exit code, stdout).
fn validate(dir: &Path, studies: &[&str]) -> (i32, String) {
    let out = Command::new(repo("tutorials/studies/validate"))
        .arg("--from")
        .arg(dir)
        .args(studies)
        .output()
        .expect("python3 runs tutorials/studies/validate");
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    println!("{stdout}");
    (out.status.code().unwrap_or(-1), stdout)
}

/// The CHECK line named `name`.
fn line<'a>(stdout: &'a str, name: &str) -> &'a str {
    stdout
        .lines()
        .find(|l| l.starts_with(&format!("CHECK {name} ")))
        .unwrap_or_else(|| panic!("no CHECK {name}"))
}

/// A copy of docs/tradeoffs/<study>/study.csv under `dir`, its rows filtered by `keep` and
/// edited by `map`.
fn copy_study(dir: &Path, study: &str, keep: impl Fn(&str) -> bool, map: impl Fn(&str) -> String) {
    let text = std::fs::read_to_string(repo(&format!("docs/tradeoffs/{study}/study.csv")))
        .expect("shipped study.csv");
    let out: Vec<String> = text.lines().filter(|l| keep(l)).map(map).collect();
    std::fs::create_dir_all(dir.join(study)).unwrap();
    std::fs::write(dir.join(study).join("study.csv"), out.join("\n") + "\n").unwrap();
}

/// `line` (a study.csv row) with its field `idx` (the `value` column) set to `v`. The
/// fields up to `value` hold no comma; the quoted reason after it may.
fn with_value(line: &str, idx: usize, v: &str) -> String {
    let mut f: Vec<&str> = line.splitn(idx + 2, ',').collect();
    f[idx] = v;
    f.join(",")
}

/// The `value` column of couette's study.csv (variant, 7 parameters, metric, x, value).
const COUETTE_VALUE: usize = 10;
/// ... and of porousSphereSweep's (variant, 9 parameters, metric, x, value).
const SPHERE_VALUE: usize = 12;

/// The shipped couette results pass every check (the centre model at SR 1 refused by the
/// preflight check) but one: the centre model at SR 2.5 bends the profile by 2.05 %, over
/// the 2 % of the README (its grains lock into the return flow of the fluid they displace:
/// docs/stability.md, "The displaced fluid's kick"). The shipped porousSphereSweep passes the a = 4 check and fails the
/// paper's improvement over a = 1 (23.2 points against 45 +- 10: the current code's a = 1
/// baseline at SR 1 is -23.8 %, docs/tradeoffs.md "Porous-sphere factor a"): the check
/// reports what the data say.
#[test]
fn shipped_couette_and_porous_sphere_results() {
    let tmp = tempfile::tempdir().unwrap();
    for s in ["couette", "porousSphereSweep"] {
        copy_study(tmp.path(), s, |_| true, str::to_string);
    }
    let (code, out) = validate(tmp.path(), &["couette"]);
    assert_eq!(code, 1, "one FAIL");
    // 12 variants: the refusal of the one refused; particles of the 11 others, linearity of
    // the 3 pure fluids, maxDev of the 8 coupled ones
    assert_eq!(out.lines().filter(|l| l.starts_with("CHECK ")).count(), 23);
    let centre = "CHECK couette_SR2.5_centre_maxDev measured=0.0205141 ";
    assert!(out
        .lines()
        .all(|l| !l.starts_with("CHECK ") || l.ends_with(" PASS") || l.starts_with(centre)));
    assert!(line(&out, "couette_SR2.5_centre_maxDev").ends_with(" FAIL"));
    assert!(line(&out, "couette_SR5_divided_maxDev").contains("tol=0.005"));
    assert!(line(&out, "couette_SR1_centre_refused").contains("measured=1 "));
    assert!(out.contains("validation FAILED"));
    let (code, out) = validate(tmp.path(), &["porousSphereSweep"]);
    assert_eq!(code, 1, "{out}");
    assert!(line(&out, "porousSphere_SR1_a4_vs_SR4").ends_with(" PASS"));
    let l = line(&out, "porousSphere_SR1_improvement_a1_to_a4");
    assert!(l.contains("measured=0.2315") && l.ends_with(" FAIL"), "{l}");
}

#[test]
fn missing_data_and_moved_values_fail() {
    let tmp = tempfile::tempdir().unwrap();
    // No study.csv at all.
    let (code, out) = validate(tmp.path(), &["couette"]);
    assert_eq!(code, 1);
    assert!(line(&out, "couette_ran").contains(" FAIL "));

    // Variant 010 (SR 5, divided) failed: no rows.
    copy_study(
        tmp.path(),
        "couette",
        |l| !l.starts_with("010,"),
        str::to_string,
    );
    let (code, out) = validate(tmp.path(), &["couette"]);
    assert_eq!(code, 1);
    let l = line(&out, "couette_SR5_divided_maxDev");
    assert!(l.contains("measured=nan") && l.contains("FAIL"), "{l}");
    assert!(line(&out, "couette_SR5_divided_particles").contains(" FAIL "));
    assert!(line(&out, "couette_SR5_centre_maxDev").ends_with("PASS"));
    assert!(out.contains("validation FAILED"));

    // The porous sphere at SR 1 bent like the divided model; a particle lost at SR 2.5; the
    // centre model at SR 1 failed instead of being refused.
    copy_study(
        tmp.path(),
        "couette",
        |_| true,
        |l| {
            if l.starts_with("003,") && l.contains(",maxDev,") {
                with_value(l, COUETTE_VALUE, "0.06")
            } else if l.starts_with("006,") && l.contains(",particles,") {
                with_value(l, COUETTE_VALUE, "199")
            } else if l.starts_with("001,") {
                l.replace(",refused,", ",failed,")
            } else {
                l.to_string()
            }
        },
    );
    let (code, out) = validate(tmp.path(), &["couette"]);
    assert_eq!(code, 1);
    let l = line(&out, "couette_SR1_porousSphere_maxDev");
    assert!(l.contains("measured=0.06 ") && l.ends_with("FAIL"), "{l}");
    let l = line(&out, "couette_SR2.5_divided_particles");
    assert!(l.contains("measured=199 ") && l.ends_with("FAIL"), "{l}");
    let l = line(&out, "couette_SR1_centre_refused");
    assert!(l.contains("measured=0 ") && l.ends_with("FAIL"), "{l}");

    // Fig. 15: the a = 1 error at SR 1 set to +12.5 % (a porous sphere nearly ignoring `a`:
    // an improvement of about 12 points) fails the printed 0.45 within 0.1; set to -46 %
    // (the paper's improvement) it passes.
    for (a1_error, passes) in [("0.125", false), ("-0.46", true)] {
        copy_study(
            tmp.path(),
            "porousSphereSweep",
            |_| true,
            |l| {
                let f: Vec<&str> = l.split(',').collect();
                if f.len() > 10 && f[6] == "1" && f[9] == "1" && f[10] == "vt_error" {
                    with_value(l, SPHERE_VALUE, a1_error)
                } else {
                    l.to_string()
                }
            },
        );
        let (_, out) = validate(tmp.path(), &["porousSphereSweep"]);
        let l = line(&out, "porousSphere_SR1_improvement_a1_to_a4");
        assert!(l.contains("reference=0.45 tol=0.1"), "{l}");
        assert_eq!(l.ends_with(" PASS"), passes, "{a1_error}: {l}");
        let gain: f64 = l
            .split_whitespace()
            .find_map(|w| w.strip_prefix("measured="))
            .unwrap()
            .parse()
            .unwrap();
        // the gain is |a = 1 error| - |a = 4 error|, the a = 4 error under 1 %
        let e1: f64 = a1_error.parse::<f64>().unwrap().abs();
        assert!((gain - e1).abs() < 0.01, "{a1_error}: gain {gain}");
    }
}
