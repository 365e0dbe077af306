//! The walking locate (src/coupling/locate.rs) against the old locate (OpenFOAM's
//! pointInCell of the hint, then findCell), and the void fraction models' results with it,
//! bit for bit: `mappingBench verify` on two block meshes (benchmarks/mapping/mesh.sh):
//!
//! - graded 12^3 cells (simpleGrading 4 0.25 2: cells 16 : 1 in aspect at the corners) with
//!   the top corner raised by 30 %, so that the faces are warped (not planar);
//! - 10^3 cells graded 1 2 0.5 with a cyclic pair at the x ends (points across the
//!   periodic plane are located at their images, as `locate_periodic` does).
//!
//! Per mesh, 4000 random points in the bounding box grown by 5 % (some outside), each with a
//! hint near it (up to 3 cells), a random hint and none; every face centre and points
//! 1e-13 m and 1e-9 cells off it on either side, from both of its cells; every cell centre.
//! Then every void fraction model on 2000 particles at SR 1 and 4 for three steps of moving
//! particles, located and mapped with either locator: particle cells, weights, solid volumes
//! and eps_f compared bit for bit (`to_bits`), and their hash against recorded values, so a
//! change of the models' arithmetic fails here too: up to the kernel (centre, divided,
//! porousSphere, bigParticle, kernel) the value of the models' code of main e52dbdb, before
//! the walk; with overlap (added on main since), the value of main d093bd8; both recorded
//! again since the clip at alphaMin passes the excess solid to the neighbouring cells
//! (crates/models/src/void_fraction/keep.rs: at SR 1 the 2000 particles fill cells beyond
//! 1 - alphaMin, so their weights, solid volumes and eps_f changed; the two locators still
//! agree bit for bit).

mod common;

use std::path::Path;
use std::process::Command;

fn verify(dir: &Path, grading: &str, cyclic: &str, warp: &str, n: &str) -> String {
    let status = Command::new("bash")
        .arg(common::repo("benchmarks/mapping/mesh.sh"))
        .args([dir.to_str().unwrap(), n, grading, cyclic, warp])
        .env("WM_PROJECT_DIR", "/usr/share/openfoam")
        .status()
        .unwrap();
    assert!(status.success(), "mesh.sh {}", dir.display());
    let out = common::run_in(
        dir,
        Path::new(env!("CARGO_BIN_EXE_mappingBench")),
        &["verify", "-case", ".", "--points", "4000"],
    );
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "mappingBench verify failed in {}:\n{text}\n{}",
        dir.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    text
}

/// The number after `label` in `text` (`label 123 ...`).
fn count(text: &str, label: &str) -> u64 {
    let at = text
        .find(label)
        .unwrap_or_else(|| panic!("`{label}` in:\n{text}"));
    text[..at]
        .split_whitespace()
        .last()
        .and_then(|w| w.trim_matches(|c: char| !c.is_ascii_digit()).parse().ok())
        .unwrap_or_else(|| panic!("a count before `{label}` in:\n{text}"))
}

fn check(text: &str, kernel: &str, overlap: &str) {
    assert!(text.contains(": 0 differences"), "{text}");
    for (model, hash) in [("kernel", kernel), ("overlap", overlap)] {
        let line = format!("mapping hash after {model}: {hash}");
        assert!(text.contains(&line), "`{line}` in:\n{text}");
    }
    // the walk decides most points itself (else this would compare findCell with itself)
    let (in_hint, walked) = (count(text, "in the hint cell"), count(text, "walked"));
    let fallback = count(text, "left to findCell");
    assert!(
        in_hint + walked > 2 * fallback,
        "in hint {in_hint}, walked {walked}, fallback {fallback}"
    );
}

#[test]
fn walk_equals_find_cell_on_graded_warped_mesh() {
    let tmp = tempfile::tempdir().unwrap();
    let text = verify(&tmp.path().join("graded"), "4 0.25 2", "", "warp", "12");
    check(&text, "af0777d325e7d9b9", "f22ed7e5ab6cdf60");
}

#[test]
fn walk_equals_find_cell_across_cyclic_patches() {
    let tmp = tempfile::tempdir().unwrap();
    let text = verify(&tmp.path().join("cyclic"), "1 2 0.5", "cyclic", "", "10");
    check(&text, "1d530b1f1adcf057", "933ccb895e438062");
}
