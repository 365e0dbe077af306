use super::editor::*;

const BLOCK_MESH: &str = r#"FoamFile { version 2.0; format ascii; class dictionary; object blockMeshDict; }
// cell size from the size ratio
SR 4;
dp 0.0005;
h #eval{ $SR*$dp };   /* derived */
scale 1;
vertices ( (0 0 0) (1 0 0) (1 1 0) (0 1 0) (0 0 1) (1 0 1) (1 1 1) (0 1 1) );
blocks ( hex (0 1 2 3 4 5 6 7) (20 20 40) simpleGrading (1 1 1) );
boundary
(
walls { type wall; faces ( (0 4 7 3) ); }
);
model "centre";
flag on;
"#;

#[test]
fn finds_entries_lists_and_list_dictionaries() {
    let t = find(BLOCK_MESH, &["SR"]).unwrap();
    // an integer-looking scalar takes any number; cell counts take integers only
    assert_eq!((t.old.as_str(), t.kind.clone()), ("4", ValueKind::Number));
    assert_eq!(
        find(BLOCK_MESH, &["blocks", "2", "0"]).unwrap().kind,
        ValueKind::Integer
    );
    assert_eq!(
        find(BLOCK_MESH, &["blocks", "4", "0"]).unwrap().kind,
        ValueKind::Number
    );
    assert_eq!(find(BLOCK_MESH, &["dp"]).unwrap().kind, ValueKind::Number);
    assert_eq!(
        find(BLOCK_MESH, &["h"]).unwrap().kind,
        ValueKind::Expression
    );
    let c = find(BLOCK_MESH, &["blocks", "2"]).unwrap();
    assert_eq!(
        (c.old.as_str(), c.kind),
        ("(20 20 40)", ValueKind::Numbers(3))
    );
    assert_eq!(find(BLOCK_MESH, &["blocks", "2", "2"]).unwrap().old, "40");
    let w = find(BLOCK_MESH, &["boundary", "walls", "type"]).unwrap();
    assert_eq!((w.old.as_str(), w.kind), ("wall", ValueKind::Word));
    assert_eq!(find(BLOCK_MESH, &["model"]).unwrap().kind, ValueKind::Text);
    assert_eq!(find(BLOCK_MESH, &["flag"]).unwrap().kind, ValueKind::Switch);
}

#[test]
fn sets_values_keeping_the_rest_of_the_file() {
    let out = set(BLOCK_MESH, &["blocks", "2", "0"], &NewValue::Integer(32)).unwrap();
    assert!(out.contains("(32 20 40)"));
    assert_eq!(out.len(), BLOCK_MESH.len());
    let out = set(&out, &["dp"], &NewValue::Number(1e-4)).unwrap();
    assert!(out.contains("dp 1e-4;"));
    assert!(out.contains("/* derived */") && out.contains("// cell size"));
    let out = set(&out, &["model"], &NewValue::Text("divided".into())).unwrap();
    assert!(out.contains("model \"divided\";"));
}

#[test]
fn refuses_missing_keys_and_wrong_types() {
    let e = find(BLOCK_MESH, &["boundary", "wall", "type"])
        .unwrap_err()
        .to_string();
    assert!(e.contains("no element `wall`"), "{e}");
    let e = find(BLOCK_MESH, &["SRR"]).unwrap_err().to_string();
    assert!(e.contains("no entry `SRR`") && e.contains("SR, dp"), "{e}");
    let e = set(BLOCK_MESH, &["blocks", "2", "0"], &NewValue::Number(2.5))
        .unwrap_err()
        .to_string();
    assert!(e.contains("an integer"), "{e}");
    let e = set(BLOCK_MESH, &["dp"], &NewValue::Text("big".into()))
        .unwrap_err()
        .to_string();
    assert!(e.contains("a number"), "{e}");
    assert!(set(BLOCK_MESH, &["blocks", "9"], &NewValue::Integer(1)).is_err());
}

/// fuzz/regressions/keypath/deep-lists: 50000 nested lists overflowed the stack of the
/// recursive reader.
#[test]
fn deeply_nested_lists_are_an_error() {
    for deep in ["k ".to_string() + &"(".repeat(50_000), "a {".repeat(50_000)] {
        let e = keys(&deep, &[]).unwrap_err().to_string();
        assert!(e.contains("nested deeper than 200 levels"), "{e}");
    }
    let ok = format!("k {}1{};", "(".repeat(150), ")".repeat(150));
    assert_eq!(keys(&ok, &[]).unwrap(), ["k"]);
}

#[test]
fn function_objects_of_a_control_dict() {
    let text = "application x;\nfunctions\n{\n    probes { type probes; }\n    #includeFunc singleGraph(U)\n}\n#includeFunc streamlines\n";
    assert_eq!(
        function_names(text),
        ["probes", "singleGraph", "streamlines"]
    );
    assert!(function_names("functions { a 1").is_empty());
}
