//! quiescentTank: a flat free surface in a closed 2D tank must stay at rest and keep its
//! liquid volume. max |U| <= 1e-5 m/s over 1 s with maxDeltaT 0.001 (the pressure solver's
//! tolerance 1e-7 leaves spurious velocities of a few 1e-6 m/s), and sum(alpha*V) constant
//! to 1e-10 relative (fields written with 17 digits).

mod common;

use cfdem_vof::post::case::Case;
use cfdem_vof::post::foamfile::read_field;
use common::*;

#[test]
fn quiescent_tank_stays_at_rest() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("quiescentTank");
    copy_dir(&repo("tests/cases/quiescentTank"), &dir);
    mesh_and_set_fields(&dir);
    run_ok(&dir, solver().to_str().unwrap(), &[]);
    write_cell_geometry(&dir);

    let case = Case::open(&dir).unwrap();
    let geometry = case.geometry().unwrap();
    let n = geometry.len();
    let times = case.times().unwrap();
    assert_eq!(times.last().unwrap().value, 1.0);
    let mut v0 = None;
    let mut worst_u: f64 = 0.0;
    let mut worst_dv: f64 = 0.0;
    for t in &times {
        let alpha = case.scalar_field(t, "alpha.water", n).unwrap();
        let vol: f64 = alpha
            .iter()
            .zip(&geometry.volumes)
            .map(|(a, v)| a * v)
            .sum();
        let v0 = *v0.get_or_insert(vol);
        worst_dv = worst_dv.max(((vol - v0) / v0).abs());
        if t.value > 0.0 {
            let u = read_field(&case.field_path(t, "U"))
                .unwrap()
                .vectors(n)
                .unwrap();
            let max_u = u
                .iter()
                .map(|u| (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt())
                .fold(0.0, f64::max);
            worst_u = worst_u.max(max_u);
        }
    }
    println!("max |U| = {worst_u:.3e} m/s, max relative volume change = {worst_dv:.3e}");
    assert!(worst_u <= 1e-5, "max |U| = {worst_u:e}");
    assert!(worst_dv <= 1e-10, "relative volume change {worst_dv:e}");
}
