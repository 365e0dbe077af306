/// Every dictionary of OpenFOAM's installed tutorials parses (the study must
/// read upstream cases copied unchanged); the set-up installs openfoam-examples, so a
/// missing folder is a failure, not a pass.
#[test]
fn parses_the_upstream_tutorial_dictionaries() {
    let root = std::path::Path::new("/usr/share/doc/openfoam-examples/examples");
    assert!(
        root.is_dir(),
        "{} missing: install openfoam-examples (scripts/setup.sh)",
        root.display()
    );
    let mut stack = vec![root.to_path_buf()];
    let (mut parsed, mut failed) = (0, Vec::new());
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
            if !in_dict_dir || !text.contains("FoamFile") {
                continue;
            }
            match super::editor::keys(&text, &[]) {
                Ok(_) => parsed += 1,
                Err(e) => failed.push(format!("{}: {e}", p.display())),
            }
        }
    }
    assert!(parsed > 100, "only {parsed} dictionaries found");
    assert!(
        failed.is_empty(),
        "{} of {} failed:\n{}",
        failed.len(),
        parsed + failed.len(),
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
    let root = std::path::Path::new("/usr/share/doc/openfoam-examples/examples");
    assert!(root.is_dir(), "{} missing", root.display());
    let mut stack = vec![root.to_path_buf()];
    let (mut read, mut failed) = (0, Vec::new());
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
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
            if !in_dict_dir || !text.contains("FoamFile") {
                continue;
            }
            match crate::foam_text::read(&p) {
                Ok(_) => read += 1,
                Err(e) => failed.push(e.to_string()),
            }
        }
    }
    println!("{read} read, {} not:\n{}", failed.len(), failed.join("\n"));
    assert!(read > 3000, "only {read} dictionaries found");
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
        read + failed.len()
    );
}
