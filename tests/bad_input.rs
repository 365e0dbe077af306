//! Bad input: each broken case gives one clear error naming the file, the key and the fix,
//! a non-zero exit, no panic, and no time directory written or overwritten.

mod common;

use std::path::Path;

use common::*;

/// Names and contents of everything in the case's time directories.
fn snapshot(case: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(case).unwrap() {
        let e = e.unwrap();
        let name = e.file_name().to_string_lossy().to_string();
        if name.parse::<f64>().is_ok() {
            for f in std::fs::read_dir(e.path()).unwrap() {
                let f = f.unwrap();
                if f.file_type().unwrap().is_file() {
                    out.push((
                        format!("{name}/{}", f.file_name().to_string_lossy()),
                        std::fs::read(f.path()).unwrap(),
                    ));
                }
            }
            out.push((name, Vec::new()));
        }
    }
    out.sort();
    out
}

/// Break a fresh copy of the dam break with `edit`, run the solver, check the error.
fn check_bad(edit: impl FnOnce(&Path), expect: &[&str]) {
    let tmp = tempfile::tempdir().unwrap();
    let case = tmp.path().join("damBreak");
    upstream_dam_break(&case);
    set_application(&case, "cfdemSolverVOF");
    edit(&case);
    let before = snapshot(&case);
    let out = run_in(&case, &solver(), &[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{stderr}");
    assert_eq!(out.status.code(), Some(1), "exit status");
    assert!(!stderr.contains("panicked"), "no panic");
    assert!(stderr.contains("fix:"), "the error gives a fix");
    for e in expect {
        assert!(stderr.contains(e), "the error names `{e}`");
    }
    assert_eq!(
        snapshot(&case),
        before,
        "no time directory written or changed"
    );
}

#[test]
fn missing_case_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let out = run_in(tmp.path(), &solver(), &["-case", "noSuchCase"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(!stderr.contains("panicked"));
    assert!(
        stderr.contains("noSuchCase") && stderr.contains("fix:"),
        "{stderr}"
    );
    assert!(!tmp.path().join("noSuchCase").exists());
}

#[test]
fn missing_field_file() {
    check_bad(
        |c| std::fs::remove_file(c.join("0/p_rgh")).unwrap(),
        &["0/p_rgh"],
    );
}

#[test]
fn malformed_dictionary_entry() {
    check_bad(
        |c| {
            edit(
                c,
                "system/fvSolution",
                "nAlphaCorr      2;",
                "nAlphaCorr      two;",
            )
        },
        &["system/fvSolution", "nAlphaCorr", "two"],
    );
}

#[test]
fn malformed_control_dict_entry() {
    check_bad(
        |c| {
            edit(
                c,
                "system/controlDict",
                "deltaT          0.001;",
                "deltaT          0.0o1;",
            )
        },
        &["controlDict", "deltaT"],
    );
}

#[test]
fn missing_alpha_control_key() {
    check_bad(
        |c| edit(c, "system/fvSolution", "nLimiterIter    5;", ""),
        &["system/fvSolution", "nLimiterIter", "add `nLimiterIter"],
    );
}

#[test]
fn missing_max_alpha_co() {
    check_bad(
        |c| edit(c, "system/controlDict", "maxAlphaCo      1;", ""),
        &["system/controlDict", "maxAlphaCo"],
    );
}

#[test]
fn unsupported_alpha_boundary_condition() {
    check_bad(
        |c| {
            edit(
                c,
                "0/alpha.water",
                "type            zeroGradient;",
                "type            constantAlphaContactAngle; theta0 70; limit gradient; value uniform 0;",
            )
        },
        &[
            "0/alpha.water",
            "boundaryField/leftWall/type",
            "constantAlphaContactAngle",
            "zeroGradient",
        ],
    );
}

#[test]
fn unsupported_alpha_scheme() {
    check_bad(
        |c| edit(c, "system/fvSchemes", "Gauss vanLeer", "Gauss upwind"),
        &["system/fvSchemes", "div(phi,alpha)", "Gauss upwind"],
    );
}

#[test]
fn dynamic_mesh_is_refused() {
    check_bad(
        |c| {
            std::fs::write(
                c.join("constant/dynamicMeshDict"),
                "FoamFile { version 2.0; format ascii; class dictionary; object dynamicMeshDict; }\n\
                 dynamicFvMesh dynamicRefineFvMesh;\n",
            )
            .unwrap()
        },
        &["dynamicMeshDict", "dynamicFvMesh", "staticFvMesh"],
    );
}
