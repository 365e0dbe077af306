//! The per-atom `dragforce` of `fix couple/cfd/force`.

mod common;

use common::*;
use liggghts_bridge::Error;

fn coupled_sim(n: usize) -> Sim {
    let mut sim = Sim::open();
    sim.lmp
        .commands(&(box_script() + &particles_script(n, 0.5) + &motion_script() + COUPLING))
        .unwrap();
    sim
}

fn set_dragforce(sim: &mut Sim, value: [f64; 3]) {
    for d in sim.lmp.dragforce_mut().unwrap() {
        *d = value;
    }
}

/// A dragforce equal and opposite to the weight, written once, keeps the
/// particles at rest for 1000 steps (after the first `run`, see below).
#[test]
fn dragforce_balancing_weight_gives_zero_acceleration() {
    let mut sim = coupled_sim(3);
    let weight = particle_mass() * G;
    assert_eq!(sim.lmp.dragforce().unwrap(), &[[0.0; 3]; 3]);

    sim.lmp.command("run 0").unwrap();
    set_dragforce(&mut sim, [0.0, 0.0, weight]);
    sim.lmp.command("run 1000").unwrap();

    let tail = sim.screen_tail();
    for (i, v) in sim.lmp.v().unwrap().iter().enumerate() {
        let speed = v.iter().map(|c| c.abs()).fold(0.0, f64::max);
        assert!(speed < 1e-12, "particle {i}: v = {v:?}\n{tail}");
    }
    for x in sim.lmp.x().unwrap() {
        assert_eq!(x[2], 0.5);
    }
    // LIGGGHTS did not touch the written values.
    assert_eq!(sim.lmp.dragforce().unwrap(), &[[0.0, 0.0, weight]; 3]);
}

/// Writing the balancing dragforce before every single step (the pattern of
/// a coupled solver) also keeps the particles at rest. The first run after
/// the write must do its setup (`pre yes`, the default) so that the force
/// of its first half-kick includes the new dragforce.
#[test]
fn dragforce_written_every_step() {
    let mut sim = coupled_sim(2);
    let weight = particle_mass() * G;
    sim.lmp.command("run 0").unwrap();
    set_dragforce(&mut sim, [0.0, 0.0, weight]);
    sim.lmp.command("run 1").unwrap();
    for _ in 0..200 {
        set_dragforce(&mut sim, [0.0, 0.0, weight]);
        sim.lmp.command("run 1 pre no post no").unwrap();
    }
    for v in sim.lmp.v().unwrap() {
        assert!(v[2].abs() < 1e-12, "v = {v:?}");
    }
}

/// With `run N pre no`, the first half-kick of the run uses the force of
/// the previous step (velocity Verlet keeps `f` between runs), i.e. the
/// previous dragforce: a new dragforce acts half a step late.
#[test]
fn dragforce_change_with_pre_no_acts_half_a_step_late() {
    let mut sim = coupled_sim(1);
    let weight = particle_mass() * G;
    sim.lmp.command("run 0").unwrap(); // f = weight only
    set_dragforce(&mut sim, [0.0, 0.0, weight]);
    for _ in 0..100 {
        sim.lmp.command("run 1 pre no post no").unwrap();
    }
    let vz = sim.lmp.v().unwrap()[0][2];
    assert!(
        rel(vz, -0.5 * G * DT) < 1e-9,
        "v_z = {vz} vs {}",
        -0.5 * G * DT
    );
}

/// Surprise of LIGGGHTS 3.8: the setup of the *first* run after the fixes
/// are defined resets `dragforce` to 0 (the property's default); after that
/// LIGGGHTS never resets it. A value written before the first run is lost.
#[test]
fn dragforce_is_reset_by_the_first_run_only() {
    let mut sim = coupled_sim(1);
    let weight = particle_mass() * G;

    set_dragforce(&mut sim, [0.0, 0.0, weight]);
    sim.lmp.command("run 1").unwrap();
    assert_eq!(sim.lmp.dragforce().unwrap(), &[[0.0; 3]]);
    let vz = sim.lmp.v().unwrap()[0][2];
    assert!(
        rel(vz, -G * DT) < 1e-12,
        "first step fell freely: v_z = {vz}"
    );

    set_dragforce(&mut sim, [0.0, 0.0, weight]);
    sim.lmp.command("run 10").unwrap();
    assert_eq!(sim.lmp.dragforce().unwrap(), &[[0.0, 0.0, weight]]);
    let vz2 = sim.lmp.v().unwrap()[0][2];
    assert!(rel(vz2, vz) < 1e-12, "no acceleration after: {vz2} vs {vz}");
}

/// A horizontal dragforce accelerates the particle as F/m.
#[test]
fn dragforce_accelerates_as_f_over_m() {
    let mut sim = coupled_sim(1);
    let m = particle_mass();
    let fx = 2.0 * m; // 2 m/s^2
    sim.lmp.command("run 0").unwrap();
    set_dragforce(&mut sim, [fx, 0.0, 0.0]);
    sim.lmp.command("run 500").unwrap();
    let t = 500.0 * DT;
    let v = sim.lmp.v().unwrap()[0];
    assert!(rel(v[0], 2.0 * t) < 1e-9, "v_x = {} vs {}", v[0], 2.0 * t);
    assert!(rel(v[2], -G * t) < 1e-9, "v_z = {} vs {}", v[2], -G * t);
}

#[test]
fn no_dragforce_without_the_coupling_fixes() {
    let mut sim = Sim::open();
    sim.lmp
        .commands(&(box_script() + &particles_script(1, 0.5) + &motion_script()))
        .unwrap();
    assert!(matches!(sim.lmp.dragforce(), Err(Error::NoDragforce)));
    let err = sim.lmp.dragforce_mut().unwrap_err();
    assert!(matches!(err, Error::NoDragforce), "{err}");
    assert!(err.to_string().contains("couple/cfd/force"), "{err}");
}

/// `fix couple/cfd/force/implicit`: with `Ksl` and `uf` written once, LIGGGHTS applies
/// `Ksl (uf - v)` with the velocity of every step, so the particle relaxes to `uf` in x and
/// to the terminal velocity `-m g / Ksl` in z (relaxation time m / Ksl = 100 steps, run for
/// 50 of them), while `dragforce` still adds to it.
#[test]
fn implicit_drag_relaxes_to_the_fluid_velocity() {
    let mut sim = Sim::open();
    let implicit = COUPLING.replace("couple/cfd/force", "couple/cfd/force/implicit");
    sim.lmp
        .commands(&(box_script() + &particles_script(1, 0.5) + &motion_script() + &implicit))
        .unwrap();
    let m = particle_mass();
    let ksl = m / (100.0 * DT);
    sim.lmp.command("run 0").unwrap();
    sim.lmp.ksl_mut().unwrap()[0] = ksl;
    sim.lmp.uf_mut().unwrap()[0] = [0.1, 0.0, 0.0];
    sim.lmp.dragforce_mut().unwrap()[0] = [0.0, 0.5 * ksl, 0.0];
    sim.lmp.command("run 5000").unwrap();
    let v = sim.lmp.v().unwrap()[0];
    let tail = sim.screen_tail();
    assert!(rel(v[0], 0.1) < 1e-6, "v_x = {} vs 0.1\n{tail}", v[0]);
    assert!(
        rel(v[1], 0.5) < 1e-6,
        "v_y = {} vs 0.5 (dragforce / Ksl)",
        v[1]
    );
    let terminal = -m * G / ksl;
    assert!(rel(v[2], terminal) < 1e-6, "v_z = {} vs {terminal}", v[2]);
}

#[test]
fn no_implicit_drag_with_the_explicit_force_fix() {
    let mut sim = coupled_sim(1);
    let err = sim.lmp.ksl_mut().unwrap_err();
    assert!(
        matches!(err, Error::NoImplicitDrag { what: "Ksl" }),
        "{err}"
    );
    let err = sim.lmp.uf_mut().unwrap_err();
    assert!(matches!(err, Error::NoImplicitDrag { what: "uf" }), "{err}");
    assert!(
        err.to_string().contains("couple/cfd/force/implicit"),
        "{err}"
    );
}
