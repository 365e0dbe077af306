//! No local atoms: every per-atom accessor gives an empty slice.

mod common;

use common::*;

fn assert_all_empty(sim: &mut Sim, when: &str) {
    let lmp = &mut sim.lmp;
    assert_eq!(lmp.nlocal(), 0, "{when}");
    assert_eq!(lmp.natoms(), 0, "{when}");
    assert!(lmp.x().unwrap().is_empty(), "{when}");
    assert!(lmp.v().unwrap().is_empty(), "{when}");
    assert!(lmp.f().unwrap().is_empty(), "{when}");
    assert!(lmp.omega().unwrap().is_empty(), "{when}");
    assert!(lmp.radius().unwrap().is_empty(), "{when}");
    assert!(lmp.mass().unwrap().is_empty(), "{when}");
    assert!(lmp.id().unwrap().is_empty(), "{when}");
    assert!(lmp.atom_type().unwrap().is_empty(), "{when}");
    assert!(lmp.dragforce().unwrap().is_empty(), "{when}");
    assert!(lmp.dragforce_mut().unwrap().is_empty(), "{when}");
}

#[test]
fn no_atoms_gives_empty_slices() {
    let mut sim = Sim::open();
    assert_all_empty(&mut sim, "before any command");

    // A box with the coupling fixes but without particles. (A `run` with no
    // particles at all is a LIGGGHTS error, "Atom types must start from 1
    // for granular simulations", which would end the process.)
    sim.lmp
        .commands(&(box_script() + &motion_script() + COUPLING))
        .unwrap();
    assert_all_empty(&mut sim, "box without particles");

    // Particles that existed and were deleted: the arrays are allocated but
    // nlocal is 0 again.
    sim.lmp.commands(&particles_script(3, 0.5)).unwrap();
    sim.lmp.command("run 10").unwrap();
    assert_eq!(sim.lmp.nlocal(), 3);
    assert_eq!(sim.lmp.dragforce().unwrap().len(), 3);
    sim.lmp.command("delete_atoms group all").unwrap();
    assert_all_empty(&mut sim, "after delete_atoms");
}
