use super::*;

const HEADER: &str = r#"/*--------------------------------*- C++ -*----------------------------------*\
| =========                 |                                                 |
\*---------------------------------------------------------------------------*/
FoamFile
{
version     2.0;
format      ascii;
class       volScalarField;
location    "0.05";
object      alpha.water;
}
// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

dimensions      [0 0 0 0 0 0 0];
"#;

fn parse(body: &str) -> Result<FoamField> {
    parse_field(
        &format!("{HEADER}{body}"),
        Path::new("case/0.05/alpha.water"),
    )
}

#[test]
fn uniform_scalar() {
    let f = parse("internalField   uniform 0.25;\nboundaryField { }\n").unwrap();
    assert_eq!(f.internal, InternalField::Uniform(Value::Scalar(0.25)));
    assert_eq!(f.scalars(3).unwrap(), vec![0.25; 3]);
    assert_eq!(f.class(), "volScalarField");
    assert_eq!(f.header["location"], "0.05");
    assert_eq!(f.len(), None);
}

#[test]
fn uniform_vector() {
    let f = parse("internalField uniform (1 -2 3e-1);").unwrap();
    assert_eq!(f.vectors(2).unwrap(), vec![[1.0, -2.0, 0.3]; 2]);
    assert!(f.scalars(2).is_err());
}

#[test]
fn nonuniform_scalar_with_comments_and_boundary() {
    let body = "internalField   nonuniform List<scalar> // a comment (with brackets\n\
                4\n(\n1\n/* 5 ( */ 0.5\n1e-05\n-0\n)\n;\n\
                boundaryField\n{\n    wall { type fixedValue; value nonuniform List<scalar> 2(1 2); }\n}\n";
    let f = parse(body).unwrap();
    assert_eq!(
        f.internal,
        InternalField::Scalars(vec![1.0, 0.5, 1e-5, 0.0])
    );
    assert!(f.scalars(3).is_err());
}

#[test]
fn entries_before_internal_field_are_skipped() {
    let body = "#include \"initialConditions\"\nfoo { bar (1 2 3); }\nbaz $foo;\n\
                code #{ internalField uniform 7; #};\ninternalField uniform 2;";
    let f = parse(body).unwrap();
    assert_eq!(f.scalars(1).unwrap(), vec![2.0]);
}

#[test]
fn nonuniform_vector() {
    let body = "internalField nonuniform List<vector> 2((0.1 0.2 0.3)\n(4 5 6));";
    let f = parse(body).unwrap();
    assert_eq!(
        f.vectors(2).unwrap(),
        vec![[0.1, 0.2, 0.3], [4.0, 5.0, 6.0]]
    );
    assert_eq!(f.len(), Some(2));
}

#[test]
fn compact_form() {
    let f = parse("internalField nonuniform List<scalar> 3{0.5};").unwrap();
    assert_eq!(f.scalars(3).unwrap(), vec![0.5; 3]);
    let f = parse("internalField nonuniform List<vector> 2{(1 2 3)};").unwrap();
    assert_eq!(f.vectors(2).unwrap(), vec![[1.0, 2.0, 3.0]; 2]);
    let f = parse("internalField nonuniform List<scalar> 0();").unwrap();
    assert!(f.is_empty());
}

/// fuzz/regressions/foamfile/huge-compact-list: the size of `N{x}` was allocated as
/// read, and a corrupt size aborted the process (out of memory).
#[test]
fn compact_form_of_a_huge_size_is_checked_before_it_is_allocated() {
    let f = parse("internalField nonuniform List<scalar> 99999999999{0};").unwrap();
    assert_eq!(f.len(), Some(99_999_999_999));
    let e = f.scalars(3).unwrap_err().to_string();
    assert!(
        e.contains("99999999999 cell values, the mesh has 3 cells"),
        "{e}"
    );
    let f = parse("internalField nonuniform List<vector> 99999999999{(0 0 0)};").unwrap();
    assert!(f.vectors(3).is_err() && f.scalars(3).is_err());
}

#[test]
fn wrong_count_is_an_error_with_line() {
    let e = parse("internalField nonuniform List<scalar> 3\n(\n1\n2\n);").unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("announces 3 values but holds 2"), "{msg}");
    assert!(msg.starts_with("case/0.05/alpha.water:"), "{msg}");
}

#[test]
fn bad_values_are_errors() {
    for body in [
        "internalField nonuniform List<scalar> 2(1 x);",
        "internalField nonuniform List<tensor> 1((1 2 3 4 5 6 7 8 9));",
        "internalField nonuniform List<vector> 1((1 2));",
        "internalField nonuniform List<scalar> 2(1 2",
        "internalField nonuniform List<scalar> {1};",
        "internalField uniform 1",
        "internalField something 1;",
        "boundaryField { }",
        "/* unterminated\ninternalField uniform 1;",
    ] {
        let e = parse(body).unwrap_err();
        assert!(matches!(e, Error::Parse { .. }), "{body}: {e}");
    }
    let e = parse_field("internalField uniform 1;", Path::new("x")).unwrap_err();
    assert!(e.to_string().contains("FoamFile"), "{e}");
}

#[test]
fn binary_is_refused() {
    let text = HEADER.replace("format      ascii;", "format      binary;")
        + "internalField nonuniform List<scalar> 2(\u{1}\u{2});";
    let e = parse_field(&text, Path::new("c/1/alpha.water")).unwrap_err();
    assert!(matches!(e, Error::Binary { .. }));
    let msg = e.to_string();
    assert!(
        msg.contains("c/1/alpha.water") && msg.contains("writeFormat ascii"),
        "{msg}"
    );
}

#[test]
fn compressed_and_missing_files() {
    let dir = tempfile::tempdir().unwrap();
    let gz = dir.path().join("alpha.water.gz");
    std::fs::write(&gz, [0x1f, 0x8b, 8, 0]).unwrap();
    let e = read_field(&dir.path().join("alpha.water")).unwrap_err();
    assert!(matches!(e, Error::Compressed { .. }), "{e}");
    assert!(e.to_string().contains("writeCompression off"));
    let e = read_field(&gz).unwrap_err();
    assert!(matches!(e, Error::Compressed { .. }));
    let e = read_field(&dir.path().join("U")).unwrap_err();
    assert!(matches!(e, Error::Missing { .. }), "{e}");
}

#[test]
fn read_entry_of_g() {
    let dir = tempfile::tempdir().unwrap();
    let g = dir.path().join("g");
    let text = HEADER.replace("volScalarField", "uniformDimensionedVectorField")
        + "value           (0 -9.81 0);\n";
    std::fs::write(&g, text).unwrap();
    assert_eq!(
        read_entry(&g, "value").unwrap(),
        Some(Value::Vector([0.0, -9.81, 0.0]))
    );
    assert_eq!(read_entry(&g, "nothing").unwrap(), None);
}

/// `uniform $macro` (of an `#include`d file) and `#eval` are read as OpenFOAM reads them;
/// a nonuniform list or a broken file keeps the reader's own message.
#[test]
fn macros_and_includes_in_a_field_file() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("init"), "flowVelocity (1 0 0);\nh 0.5;\n").unwrap();
    let u = dir.path().join("U");
    let text = HEADER.replace("volScalarField", "volVectorField")
        + "#include \"init\"\ndimensions [0 1 -1 0 0 0 0];\ninternalField uniform $flowVelocity;\n\
           boundaryField { wall { type fixedValue; value $internalField; } }\n";
    std::fs::write(&u, text).unwrap();
    let f = read_field(&u).unwrap();
    assert_eq!(
        f.internal,
        InternalField::Uniform(Value::Vector([1.0, 0.0, 0.0]))
    );
    let a = dir.path().join("alpha");
    std::fs::write(
        &a,
        HEADER.to_string() + "#include \"init\"\ninternalField uniform #eval{ 2*$h };\n",
    )
    .unwrap();
    assert_eq!(
        read_field(&a).unwrap().internal,
        InternalField::Uniform(Value::Scalar(1.0))
    );
    std::fs::write(&a, HEADER.to_string() + "internalField uniform $missing;\n").unwrap();
    let e = read_field(&a).unwrap_err().to_string();
    assert!(e.contains("expected a number, found `$missing`"), "{e}");
}
