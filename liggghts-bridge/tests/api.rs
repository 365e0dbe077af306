//! The rest of the API against the real library: scripts from files,
//! globals, per-atom properties, version, several instances.

mod common;

use common::*;
use liggghts_bridge::{Liggghts, F64_GLOBALS, I32_GLOBALS};

#[test]
fn file_runs_a_script_and_properties_are_read() {
    let mut sim = Sim::open();
    let script = box_script()
        + "create_atoms 1 single 0.01 0.02 0.03 units box\n\
           create_atoms 1 single -0.04 -0.05 0.4 units box\n\
           set atom 1 diameter 0.02 density 1000\n\
           set atom 2 diameter 0.04 density 3000\n"
        + &motion_script()
        + "run 0\n";
    let path = sim.write("in.test", &script);
    sim.lmp.file(&path).unwrap();

    assert_eq!(sim.lmp.nlocal(), 2);
    assert_eq!(sim.lmp.natoms(), 2);
    let ids = sim.lmp.id().unwrap().to_vec();
    let mut sorted = ids.clone();
    sorted.sort();
    assert_eq!(sorted, [1, 2]);
    assert_eq!(sim.lmp.atom_type().unwrap(), &[1, 1]);
    for (i, &id) in ids.iter().enumerate() {
        let (x, d, rho) = if id == 1 {
            ([0.01, 0.02, 0.03], 0.02, 1000.0)
        } else {
            ([-0.04, -0.05, 0.4], 0.04, 3000.0)
        };
        assert_eq!(sim.lmp.x().unwrap()[i], x);
        assert_eq!(sim.lmp.radius().unwrap()[i], d / 2.0);
        let m = rho * std::f64::consts::PI / 6.0 * d * d * d;
        assert!(rel(sim.lmp.mass().unwrap()[i], m) < 1e-12);
        assert_eq!(sim.lmp.omega().unwrap()[i], [0.0; 3]);
    }
}

#[test]
fn commands_joins_continuation_lines() {
    let mut sim = Sim::open();
    sim.lmp.commands(&box_script()).unwrap();
    sim.lmp
        .commands("# a comment line\n\ncreate_atoms 1 single &\n   0.025 0 0 &\n   units box\n")
        .unwrap();
    assert_eq!(sim.lmp.nlocal(), 1);
    assert_eq!(sim.lmp.x().unwrap()[0], [0.025, 0.0, 0.0]);
}

#[test]
fn globals() {
    let mut sim = Sim::open();
    sim.lmp
        .commands(&(box_script() + &particles_script(3, 0.0)))
        .unwrap();
    assert_eq!(sim.lmp.timestep().unwrap(), DT);
    assert_eq!(sim.lmp.extract_global_f64("dt").unwrap(), DT);
    assert_eq!(sim.lmp.box_bounds().unwrap(), (BOX_LO, BOX_HI));
    for name in F64_GLOBALS {
        let value = sim.lmp.extract_global_f64(name).unwrap();
        assert!(value.is_finite(), "{name} = {value}");
    }
    for name in I32_GLOBALS {
        sim.lmp.extract_global_i32(name).unwrap();
    }
    assert_eq!(sim.lmp.extract_global_i32("nlocal").unwrap(), 3);
    assert_eq!(sim.lmp.extract_global_i32("nghost").unwrap(), 0);
    assert_eq!(sim.lmp.extract_global_i32("procx").unwrap(), 1);
    sim.lmp.command("timestep 2e-6").unwrap();
    assert_eq!(sim.lmp.timestep().unwrap(), 2e-6);
}

#[test]
fn version_names_the_library_and_liggghts() {
    let sim = Sim::open();
    let version = sim.lmp.version();
    println!("{version}");
    assert!(version.library.is_absolute(), "{version:?}");
    let file = version.library.file_name().unwrap().to_str().unwrap();
    assert!(file.starts_with("libliggghts.so"), "{version:?}");
    let text = version
        .liggghts
        .as_deref()
        .expect("version string in the library");
    assert!(text.starts_with("LIGGGHTS-"), "{text}");
    assert!(text.contains("3.8"), "{text}");
    assert!(version.to_string().contains(file));
}

/// Two instances alive at the same time in one thread are independent, and
/// the library can be opened again after instances were closed.
#[test]
fn several_instances_in_one_thread() {
    let mut a = Sim::open();
    let mut b = Sim::open();
    a.lmp
        .commands(&(box_script() + &particles_script(1, 0.5) + &motion_script()))
        .unwrap();
    b.lmp
        .commands(&(box_script() + &particles_script(2, 0.0)))
        .unwrap();
    a.lmp.command("run 100").unwrap();
    b.lmp.command("run 100").unwrap();
    assert_eq!((a.lmp.nlocal(), b.lmp.nlocal()), (1, 2));
    assert!(rel(a.lmp.v().unwrap()[0][2], -G * 100.0 * DT) < 1e-9);
    assert_eq!(b.lmp.v().unwrap(), &[[0.0; 3]; 2]);
    drop(a);
    drop(b);

    let mut c = Sim::open();
    c.lmp
        .commands(&(box_script() + &particles_script(1, 0.5) + &motion_script()))
        .unwrap();
    c.lmp.command("run 100").unwrap();
    assert!(rel(c.lmp.v().unwrap()[0][2], -G * 100.0 * DT) < 1e-9);
}

/// Instances in parallel threads: every call into LIGGGHTS holds the
/// crate's process-wide lock (without it, concurrent `MPI_Init` or
/// `MPI_Allreduce` calls abort the process).
#[test]
fn instances_in_parallel_threads() {
    let handles: Vec<_> = (0..4)
        .map(|k| {
            std::thread::spawn(move || {
                let mut sim = Sim::open();
                sim.lmp
                    .commands(&(box_script() + &particles_script(k + 1, 0.5) + &motion_script()))
                    .unwrap();
                for _ in 0..20 {
                    sim.lmp.command("run 10").unwrap();
                }
                let v = sim.lmp.v().unwrap();
                assert_eq!(v.len(), k + 1);
                for v in v {
                    assert!(rel(v[2], -G * 200.0 * DT) < 1e-9, "{v:?}");
                }
            })
        })
        .collect();
    for h in handles {
        h.join().unwrap();
    }
}

#[test]
fn open_uses_liggghts_lib_or_the_soname() {
    // Do not modify the environment of the test process (other tests run
    // in parallel); only check the default.
    match std::env::var_os(liggghts_bridge::LIBRARY_ENV) {
        Some(lib) if !lib.is_empty() => {
            assert_eq!(
                liggghts_bridge::library_from_env(),
                std::path::PathBuf::from(lib)
            )
        }
        _ => assert_eq!(
            liggghts_bridge::library_from_env(),
            std::path::PathBuf::from(liggghts_bridge::DEFAULT_LIBRARY)
        ),
    }
    let lmp = Liggghts::open_with_library(
        liggghts_bridge::DEFAULT_LIBRARY,
        &["-screen", "none", "-log", "none"],
    )
    .unwrap();
    assert_eq!(lmp.nlocal(), 0);
}
