//! interFoam/RAS/damBreak (k-epsilon), copied unchanged from openfoam-examples (but
//! `writePrecision 17`), to 0.2 s: the momentum/pressure step with a turbulence model goes
//! through the shim exactly as in interFoam, so alpha.water must match interFoam's to
//! round-off: mean |d alpha| <= 1e-12 at every write time (measured 1.2e-16; the laminar
//! damBreak's nLimiterIter 3 instead of 5 moves it by 7e-5, tests/dam_break.rs).

mod common;

use std::path::Path;

use cfdem_vof::post::check::TolSpec;
use common::*;

const UPSTREAM: &str =
    "/usr/share/doc/openfoam-examples/examples/multiphase/interFoam/RAS/damBreak/damBreak";

#[test]
fn ras_dam_break_matches_interfoam() {
    let tmp = tempfile::tempdir().unwrap();
    let ours = tmp.path().join("ours");
    let reference = tmp.path().join("interFoam");
    copy_dir(Path::new(UPSTREAM), &ours);
    mesh_and_set_fields(&ours);
    set_entry(&ours.join("system/controlDict"), "endTime", "0.2");
    let cmp = run_against_interfoam(&ours, &reference);
    let mean = cmp.check_mean(TolSpec {
        tol: 1e-12,
        t_max: None,
    });
    println!("{}\n{mean}", cmp.table());
    assert!(cmp.rows.len() >= 4 && mean.passed());
}
