//! A single sphere in free fall must follow the analytic solution
//! (velocity Verlet is exact for a constant force).

mod common;

use common::*;

#[test]
fn free_fall_matches_analytic_solution() {
    let mut sim = Sim::open();
    let z0 = 0.5;
    sim.lmp
        .commands(&(box_script() + &particles_script(1, z0) + &motion_script()))
        .unwrap();
    assert_eq!(sim.lmp.nlocal(), 1);
    assert_eq!(sim.lmp.v().unwrap(), &[[0.0; 3]]);

    let steps = 1000;
    sim.lmp.command(&format!("run {steps}")).unwrap();
    let t = steps as f64 * DT;

    let v = sim.lmp.v().unwrap()[0];
    let x = sim.lmp.x().unwrap()[0];
    let vz = -G * t;
    let z = z0 - 0.5 * G * t * t;
    let tail = sim.screen_tail();
    println!(
        "t = {t} s: v_z = {} (exact {vz}), z = {} (exact {z})",
        v[2], x[2]
    );
    assert!(rel(v[2], vz) < 1e-9, "v_z = {} vs {vz}\n{tail}", v[2]);
    // Relative to the distance fallen, not to z0 (stricter).
    assert!(
        (x[2] - z).abs() < 1e-9 * (z0 - z),
        "z = {} vs {z}\n{tail}",
        x[2]
    );
    assert_eq!([v[0], v[1]], [0.0, 0.0]);
    assert_eq!(x[1], 0.0);

    // The force LIGGGHTS last computed is the weight.
    let m = sim.lmp.mass().unwrap()[0];
    assert!(rel(m, particle_mass()) < 1e-12, "mass {m}");
    let f = sim.lmp.f().unwrap()[0];
    assert!(rel(f[2], -m * G) < 1e-12, "f_z = {}", f[2]);

    // Going on in small runs continues the same trajectory.
    for _ in 0..10 {
        sim.lmp.command("run 100").unwrap();
    }
    let t = 2.0 * steps as f64 * DT;
    let vz = sim.lmp.v().unwrap()[0][2];
    assert!(rel(vz, -G * t) < 1e-9, "v_z = {vz} vs {}", -G * t);
}
