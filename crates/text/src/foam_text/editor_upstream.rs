//! The dictionaries of OpenFOAM's installed tutorials through the editor's parse and the
//! whole reader; the set-up installs openfoam-examples, so a missing folder is a failure,
//! not a pass.

use std::path::PathBuf;

/// The dictionaries (files with a FoamFile header in a system/ or constant/ folder, meshes
/// left out) of the installed tutorials, with their text.
fn upstream_dictionaries() -> Vec<(PathBuf, String)> {
    let root = std::path::Path::new("/usr/share/doc/openfoam-examples/examples");
    assert!(
        root.is_dir(),
        "{} missing: install openfoam-examples (scripts/setup.sh)",
        root.display()
    );
    let mut stack = vec![root.to_path_buf()];
    let mut out = Vec::new();
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                // meshes and fields are data, not dictionaries to edit
                if !p.ends_with("polyMesh") {
                    stack.push(p);
                }
                continue;
            }
            let in_dict_dir = ["system", "constant"]
                .iter()
                .any(|s| p.parent().is_some_and(|q| q.ends_with(s)));
            let Ok(text) = std::fs::read_to_string(&p) else {
                continue;
            };
            if in_dict_dir && text.contains("FoamFile") {
                out.push((p, text));
            }
        }
    }
    assert!(out.len() > 3000, "only {} dictionaries found", out.len());
    out
}

/// Every dictionary of OpenFOAM's installed tutorials parses for the editor (the study must
/// read upstream cases copied unchanged).
#[test]
fn parses_the_upstream_tutorial_dictionaries() {
    let all = upstream_dictionaries();
    let failed: Vec<String> = all
        .iter()
        .filter_map(|(p, text)| {
            super::editor::keys(text, &[])
                .err()
                .map(|e| format!("{}: {e}", p.display()))
        })
        .collect();
    assert!(
        failed.is_empty(),
        "{} of {} failed:\n{}",
        failed.len(),
        all.len(),
        failed.join("\n")
    );
}

/// Every dictionary of OpenFOAM's installed tutorials is also read whole by
/// [`crate::foam_text::read`]: includes, macros and `#eval` resolved. The few that cannot be
/// are those OpenFOAM cannot read alone either: a file to `#include` that the tutorial makes
/// at run time, a fragment read as part of another file (its `$macro` names an entry of
/// that file), a macro of the environment (`${_${FOAM_EXECUTABLE}}`) and the `END_TIME`
/// placeholder of a template: 17 of 3571 on OpenFOAM v1912's tutorials.
#[test]
fn expands_the_upstream_tutorial_dictionaries() {
    let all = upstream_dictionaries();
    let failed: Vec<String> = all
        .iter()
        .filter_map(|(p, _)| crate::foam_text::read(p).err().map(|e| e.to_string()))
        .collect();
    println!(
        "{} of {} not read:\n{}",
        failed.len(),
        all.len(),
        failed.join("\n")
    );
    let expected = |e: &String| {
        e.contains("is not defined") && e.contains('$')
            || e.contains(": no file ")
            || e.contains("`END_TIME` is not a number")
    };
    let other: Vec<&String> = failed.iter().filter(|e| !expected(e)).collect();
    assert!(other.is_empty(), "unexpected failures:\n{other:#?}");
    assert!(
        failed.len() <= 17,
        "{} of {} failed",
        failed.len(),
        all.len()
    );
}
