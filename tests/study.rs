//! `cfdemSolverVOF study` on tests/cases/studyTank (a water column collapsing in a 0.5 m
//! closed tank, 0.2 s): variants by key path, metrics from the surface-elevation probe,
//! a failed variant recorded without stopping the study, resume, Ctrl-C and a restart
//! giving the same CSV, and bad specs refused before any variant runs.

mod common;

use common::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A spec over the studyTank template with `params` (TOML `[[parameter]]` tables) and
/// the elevation metrics.
fn spec(dir: &Path, name: &str, params: &str, extra: &str) -> PathBuf {
    let template = repo("tests/cases/studyTank");
    let text = format!(
        r#"[study]
template = "{}"
{extra}
{params}
[[metric]]
name = "left"
file = "postProcessing/surfaceElevation/*/surfaceElevation.dat"
column = "left"
reduce = "last"

[[metric]]
name = "rightMax"
file = "postProcessing/surfaceElevation/*/surfaceElevation.dat"
column = "right"
reduce = "max"
window = [0.05, 10]

[[metric]]
name = "steps"
kind = "steps"

[[derived]]
name = "leftRel"
metric = "left"
op = "relativeError"
reference = {{ n = 20 }}

[[plot]]
file = "left.png"
x = "n"
y = ["left", "rightMax"]
lines = ["cAlpha"]
"#,
        template.display()
    );
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

const PARAMS: &str = r#"
[[parameter]]
name = "n"
values = [0, 10, 20]
set = ["system/blockMeshDict/blocks/2/0", "system/blockMeshDict/blocks/2/1"]

[[parameter]]
name = "cAlpha"
values = [0.5, 1]
set = ["system/fvSolution/solvers/alpha.water/cAlpha"]
"#;

fn study(spec: &Path, args: &[&str]) -> Output {
    Command::new(solver())
        .arg("study")
        .arg(spec)
        .args(args)
        .output()
        .expect("run cfdemSolverVOF study")
}

fn text_of(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// Rows of a CSV file (header first).
fn csv(path: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .lines()
        .map(|l| l.split(',').map(String::from).collect())
        .collect()
}

#[test]
fn sweep_records_failures_collects_metrics_and_resumes() {
    let tmp = tempfile::tempdir().unwrap();
    let s = spec(tmp.path(), "tank", PARAMS, "");
    let out = tmp.path().join("tank.run");

    let list = study(&s, &["--list"]);
    assert!(list.status.success(), "{}", text_of(&list));
    assert!(
        text_of(&list).contains("005      pending    20  1"),
        "{}",
        text_of(&list)
    );
    assert!(!out.exists(), "--list must not create the study folder");

    // n = 0 makes blockMesh fail: those two variants are recorded, the others run.
    let run = study(&s, &["--jobs", "2"]);
    assert_eq!(run.status.code(), Some(1), "{}", text_of(&run));
    let variants = csv(&out.join("variants.csv"));
    assert_eq!(
        variants[0],
        [
            "variant",
            "n",
            "cAlpha",
            "status",
            "wall_time",
            "error",
            "class",
            "reason"
        ]
    );
    for row in &variants[1..] {
        let expect = if row[1] == "0" { "failed" } else { "done" };
        assert_eq!(row[3], expect, "{row:?}");
    }
    assert!(variants[1][5].contains("blockMesh"), "{:?}", variants[1]);

    // The clone of variant 003 (n = 10, cAlpha 1) holds the values, the rest of the file as is.
    let mesh = std::fs::read_to_string(out.join("003/system/blockMeshDict")).unwrap();
    assert!(mesh.contains("(10 10 1) simpleGrading (1 1 1)"), "{mesh}");
    let fv = std::fs::read_to_string(out.join("003/system/fvSolution")).unwrap();
    let calpha: Vec<&str> = fv.lines().filter(|l| l.contains("cAlpha")).collect();
    assert_eq!(calpha.len(), 1);
    assert!(calpha[0].trim_end().ends_with(" 1;"), "{calpha:?}");
    let template_fv =
        std::fs::read_to_string(repo("tests/cases/studyTank/system/fvSolution")).unwrap();
    assert_eq!(fv.lines().count(), template_fv.lines().count());

    // Metrics: the CSV's values are the probe file's, reduced as declared.
    let rows = csv(&out.join("study.csv"));
    assert_eq!(
        rows[0],
        ["variant", "n", "cAlpha", "metric", "x", "value", "class", "reason"]
    );
    let value = |variant: &str, metric: &str| -> f64 {
        rows.iter()
            .find(|r| r[0] == variant && r[3] == metric)
            .unwrap_or_else(|| panic!("no {metric} of {variant}"))[5]
            .parse()
            .unwrap()
    };
    let (names, data) =
        table(&out.join("004/postProcessing/surfaceElevation/0/surfaceElevation.dat"));
    let (left, right) = (
        names.iter().position(|n| n == "left").unwrap(),
        names.iter().position(|n| n == "right").unwrap(),
    );
    assert_eq!(value("004", "left"), data.last().unwrap()[left]);
    let max = data
        .iter()
        .filter(|r| r[0] >= 0.05)
        .map(|r| r[right])
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(value("004", "rightMax"), max);
    assert_eq!(value("004", "steps"), 200.0);
    assert_eq!(value("004", "leftRel"), 0.0);
    let rel = value("002", "left") / value("004", "left") - 1.0;
    assert!((value("002", "leftRel") - rel).abs() < 1e-15);
    // a failed variant has no metrics: one row with its class and reason
    let failed: Vec<&Vec<String>> = rows.iter().filter(|r| r[0] == "000").collect();
    assert_eq!(failed.len(), 1, "{failed:?}");
    assert_eq!(failed[0][3], "", "no metric");
    assert_eq!(failed[0][6], "failed");
    assert!(!failed[0][7].is_empty(), "a reason");
    // 004's class follows its alpha bounds (this pure-VOF tank's MULES overshoots by 6e-5,
    // more than the 1e-6 of a "ran" variant)
    let hi = names.iter().position(|n| n == "alphaMax").unwrap();
    let over = data.iter().map(|r| r[hi]).fold(f64::NEG_INFINITY, f64::max) - 1.0;
    let expect = if over > 1e-6 { "failed" } else { "ran" };
    let v4: Vec<&Vec<String>> = rows.iter().filter(|r| r[0] == "004").collect();
    assert!(v4.iter().all(|r| r[6] == expect), "{over}: {v4:?}");
    assert!(out.join("left.png").is_file());

    // Resume: the finished variants are skipped, the failed ones tried again.
    let before = std::fs::metadata(out.join("004/study.status"))
        .unwrap()
        .modified()
        .unwrap();
    let again = study(&s, &[]);
    assert_eq!(again.status.code(), Some(1));
    assert!(
        text_of(&again).contains("4 finished, running 2"),
        "{}",
        text_of(&again)
    );
    let after = std::fs::metadata(out.join("004/study.status"))
        .unwrap()
        .modified()
        .unwrap();
    assert_eq!(before, after);
    assert_eq!(csv(&out.join("study.csv")), rows);

    // --only and --prepare-only: a clone with the values, nothing run.
    let prep = study(&s, &["--only", "1", "--prepare-only"]);
    assert!(prep.status.success(), "{}", text_of(&prep));
    assert!(text_of(&prep).contains("prepared"), "{}", text_of(&prep));
    assert!(!out.join("001/log.blockMesh").exists());
    let mesh = std::fs::read_to_string(out.join("001/system/blockMeshDict")).unwrap();
    assert!(mesh.contains("(0 0 1) simpleGrading"), "{mesh}");
}

#[test]
fn interrupted_study_restarts_missing_variants_to_the_same_csv() {
    let tmp = tempfile::tempdir().unwrap();
    let params = r#"
[[parameter]]
name = "n"
values = [16, 20]
set = ["system/blockMeshDict/blocks/2/0", "system/blockMeshDict/blocks/2/1"]

[[parameter]]
name = "cAlpha"
values = [0.5, 1]
set = ["system/fvSolution/solvers/alpha.water/cAlpha"]

[[parameter]]
name = "endTime"
values = [0.6]
set = ["system/controlDict/endTime"]
"#;
    let reference = spec(tmp.path(), "reference", params, "jobs = 2");
    let r = study(&reference, &[]);
    assert!(r.status.success(), "{}", text_of(&r));

    let s = spec(tmp.path(), "interrupted", params, "jobs = 1");
    let out = tmp.path().join("interrupted.run");
    let mut child = Command::new(solver())
        .arg("study")
        .arg(&s)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Ctrl-C once the first variant has finished and the second is running.
    let t0 = std::time::Instant::now();
    loop {
        let first = std::fs::read_to_string(out.join("000/study.status")).unwrap_or_default();
        let second = out.join("001/log.cfdemSolverVOF");
        if first.contains("done") && second.is_file() {
            break;
        }
        assert!(t0.elapsed().as_secs() < 120, "the study did not start");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    // SAFETY: SIGINT to the child we started.
    unsafe {
        libc::kill(child.id() as i32, libc::SIGINT);
    }
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    let variants = csv(&out.join("variants.csv"));
    let pending = variants[1..].iter().filter(|r| r[4] == "pending").count();
    assert!(pending >= 2, "{variants:?}");
    assert_eq!(variants[1][4], "done");

    let resumed = study(&s, &[]);
    assert!(resumed.status.success(), "{}", text_of(&resumed));
    let done = 4 - pending;
    assert!(
        text_of(&resumed).contains(&format!("{done} finished, running {pending}")),
        "{}",
        text_of(&resumed)
    );
    assert_eq!(
        std::fs::read_to_string(out.join("study.csv")).unwrap(),
        std::fs::read_to_string(tmp.path().join("reference.run/study.csv")).unwrap()
    );
}

#[test]
fn bad_specs_are_refused_before_any_variant_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let one = |name: &str, params: &str, extra: &str, expect: &[&str]| {
        let s = spec(tmp.path(), name, params, extra);
        let o = study(&s, &[]);
        let t = text_of(&o);
        assert_eq!(o.status.code(), Some(1), "{name}: {t}");
        assert!(!t.contains("panicked"), "{name}: {t}");
        assert!(t.contains("fix:"), "{name}: {t}");
        for e in expect {
            assert!(t.contains(e), "{name}: `{e}` not in: {t}");
        }
        assert!(
            !tmp.path().join(format!("{name}.run")).exists(),
            "{name}: the study folder was made"
        );
    };
    let n = |set: &str, values: &str| {
        format!(
            "[[parameter]]\nname = \"n\"\nvalues = {values}\nset = [\"{set}\"]\n\
             [[parameter]]\nname = \"cAlpha\"\nvalues = [1]\n"
        )
    };
    one(
        "unknownKey",
        &n("system/fvSolution/PIMPLE/nCorrector", "[1, 2]"),
        "",
        &["unknownKey.toml", "no entry `nCorrector`", "nCorrectors"],
    );
    one(
        "unknownFile",
        &n("system/fvSchemez/ddtSchemes/default", "[\"Euler\"]"),
        "",
        &["no file of the case holds `system/fvSchemez/ddtSchemes/default`"],
    );
    one(
        "wrongType",
        &n("system/blockMeshDict/blocks/2/0", "[10, 2.5]"),
        "",
        &[
            "`2.5` is a number, but the entry holds an integer",
            "blockMeshDict",
        ],
    );
    one(
        "wrongWord",
        &n("system/fvSchemes/ddtSchemes/default", "[3]"),
        "",
        &["`3` is an integer, but the entry holds a word"],
    );
    one(
        "emptyList",
        &n("system/blockMeshDict/blocks/2/0", "[]"),
        "",
        &["parameter[0] (n).values", "empty"],
    );
    one(
        "notCoupled",
        &n("liggghts:dp", "[0.001]"),
        "",
        &["not coupled", "constant/couplingProperties"],
    );
    one(
        "typo",
        &n("system/blockMeshDict/blocks/2/0", "[10]").replace("values", "valuse"),
        "",
        &["typo.toml", "valuse"],
    );
    // A metric reading an output the case does not write (no `probes` function object).
    let s = spec(
        tmp.path(),
        "noOutput",
        &n("system/blockMeshDict/blocks/2/0", "[10, 20]"),
        "",
    )
    .to_path_buf();
    let t = std::fs::read_to_string(&s).unwrap().replace(
        "postProcessing/surfaceElevation/*/surfaceElevation.dat\"\ncolumn = \"left\"",
        "postProcessing/probes/0/p\"\ncolumn = 2",
    );
    std::fs::write(&s, t).unwrap();
    let o = study(&s, &[]);
    assert_eq!(o.status.code(), Some(1), "{}", text_of(&o));
    assert!(
        text_of(&o).contains("does not write postProcessing/probes"),
        "{}",
        text_of(&o)
    );
    assert!(!tmp.path().join("noOutput.run").exists());
}

/// Particle, log and recommendation outputs on the small pouring case (tests/cases/pouringSmall):
/// the particles metrics equal what the last VTK particle file holds, the log metric the
/// largest Courant number of the solver log, and summary.md names the cheapest variant from
/// which on the error stays within the bound.
#[test]
fn particle_log_metrics_and_recommendations_on_a_coupled_case() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = tmp.path().join("pour.toml");
    let text = format!(
        r#"[study]
template = "{}"
case = "CFD"
run = ["cp 0/alpha.water.orig 0/alpha.water", "blockMesh", "setFields", "cfdemSolverVOF"]

[[parameter]]
name = "alphaMin"
values = [0.3, 0.35]
set = ["constant/couplingProperties/centreProps/alphaMin"]

[[metric]]
name = "n"
kind = "particles"
quantity = "count"
reduce = "last"

[[metric]]
name = "zMean"
kind = "particles"
quantity = "z"
reduce = "last"

[[metric]]
name = "vMax"
kind = "particles"
quantity = "velocity"
group = "max"
reduce = "max"

[[metric]]
name = "maxCo"
kind = "log"
pattern = '^Courant Number mean: \S+ max: (\S+)'
reduce = "max"

[[metric]]
name = "cpu"
kind = "cpuTime"

[[derived]]
name = "zErr"
metric = "zMean"
op = "relativeError"
reference = {{ alphaMin = 0.3 }}

[[recommend]]
error = "zErr"
bounds = [1e-12, 1]
cost = "cpu"
"#,
        repo("tests/cases/pouringSmall").display()
    );
    std::fs::write(&spec, text).unwrap();
    let o = study(&spec, &[]);
    assert!(o.status.success(), "{}", text_of(&o));
    let out = tmp.path().join("pour.run");
    let rows = csv(&out.join("study.csv"));
    let value = |variant: &str, metric: &str| -> f64 {
        rows.iter()
            .find(|r| r[0] == variant && r[2] == metric)
            .unwrap_or_else(|| panic!("no {metric} of {variant}"))[4]
            .parse()
            .unwrap()
    };
    // the last particle file of variant 000
    let cfd = out.join("000/CFD");
    let pvd = cfdem_vof::coupling::vtk::PvdIndex::open(cfd.join("VTK/particles.pvd")).unwrap();
    let last = pvd.entries().last().unwrap();
    let frame = cfdem_vof::coupling::vtk::read_vtp(&cfd.join("VTK").join(&last.file)).unwrap();
    let n = frame.number_of_points;
    assert!(n > 0);
    assert_eq!(value("000", "n"), n as f64);
    let z: f64 = frame.points.values.chunks(3).map(|p| p[2]).sum::<f64>() / n as f64;
    assert!((value("000", "zMean") - z).abs() <= 1e-12 * z.abs(), "{z}");
    assert!(value("000", "vMax") > 0.0);
    let log = std::fs::read_to_string(cfd.join("log.cfdemSolverVOF")).unwrap();
    let co = log
        .lines()
        .filter_map(|l| l.strip_prefix("Courant Number mean: "))
        .filter_map(|l| l.split("max: ").nth(1)?.trim().parse::<f64>().ok())
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(value("000", "maxCo"), co);
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(summary.contains("| 000 | 0.3 |"), "{summary}");
    assert!(summary.contains("|zErr| <= 1: variant"), "{summary}");
}
