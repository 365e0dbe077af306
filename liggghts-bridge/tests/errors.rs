//! Errors that must come back as `Err`, not end the process.

mod common;

use common::*;
use liggghts_bridge::{Error, Liggghts};

#[test]
fn missing_library_is_library_not_found_with_install_hint() {
    let err = Liggghts::open_with_library("/nonexistent/libliggghts.so.3", &["-screen", "none"])
        .unwrap_err();
    assert!(matches!(err, Error::LibraryNotFound { .. }), "{err:?}");
    let msg = err.to_string();
    assert!(
        msg.contains("apt-get install liggghts libliggghts3"),
        "{msg}"
    );
    assert!(msg.contains("/nonexistent/libliggghts.so.3"), "{msg}");
    assert!(msg.contains("LIGGGHTS_LIB"), "{msg}");
}

#[test]
fn library_without_the_c_api_is_missing_symbol() {
    let err = Liggghts::open_with_library("libm.so.6", &[]).unwrap_err();
    match &err {
        Error::MissingSymbol { symbol, .. } => assert_eq!(*symbol, "lammps_open_no_mpi"),
        other => panic!("expected MissingSymbol, got {other:?}"),
    }
    assert!(err
        .to_string()
        .contains("apt-get install liggghts libliggghts3"));
}

#[test]
fn missing_input_script_is_an_error_not_an_exit() {
    let mut sim = Sim::open();
    let path = sim.dir.path().join("no-such-script.in");
    let err = sim.lmp.file(&path).unwrap_err();
    match &err {
        Error::InputScript { path: p, source } => {
            assert_eq!(p, &path);
            assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
        }
        other => panic!("expected InputScript, got {other:?}"),
    }
    assert!(err.to_string().contains("no-such-script.in"), "{err}");

    // A directory is not a script either.
    let dir = sim.dir.path().to_path_buf();
    assert!(matches!(sim.lmp.file(&dir), Err(Error::InputScript { .. })));

    // The instance is still usable.
    sim.lmp.commands(&box_script()).unwrap();
    assert_eq!(sim.lmp.timestep().unwrap(), DT);
}

#[test]
fn nul_bytes_are_errors() {
    let mut sim = Sim::open();
    assert!(matches!(
        sim.lmp.command("units\0si"),
        Err(Error::NulByte { .. })
    ));
    assert!(matches!(
        sim.lmp.commands("units si\nrun\0 1"),
        Err(Error::NulByte { .. })
    ));
}

#[test]
fn unknown_globals_are_errors() {
    let mut sim = Sim::open();
    sim.lmp.commands(&box_script()).unwrap();
    let err = sim.lmp.extract_global_f64("nlocal").unwrap_err();
    assert!(matches!(err, Error::UnknownGlobal { .. }), "{err}");
    assert!(err.to_string().contains("dt"), "{err}");
    assert!(matches!(
        sim.lmp.extract_global_i32("dt"),
        Err(Error::UnknownGlobal { .. })
    ));
}

/// Errors *inside* LIGGGHTS end the process with exit status 1 (documented
/// in the crate docs). Checked in a child process: this test binary runs
/// itself with `LIGGGHTS_BRIDGE_CHILD` set.
#[test]
fn liggghts_error_exits_the_process() {
    if let Some(screen) = std::env::var_os("LIGGGHTS_BRIDGE_CHILD") {
        let screen = screen.into_string().unwrap();
        let mut lmp = Liggghts::open(&["-screen", &screen, "-log", "none"]).unwrap();
        lmp.command("this_is_not_a_command 1 2 3").unwrap();
        unreachable!("LIGGGHTS returned from an invalid command");
    }
    let dir = tempfile::tempdir().unwrap();
    let screen = dir.path().join("screen.txt");
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["--exact", "liggghts_error_exits_the_process", "--nocapture"])
        .env("LIGGGHTS_BRIDGE_CHILD", &screen)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    // LIGGGHTS can leave stray non-UTF-8 bytes after its last line when it exits on an
    // error: read the screen file leniently.
    let text = String::from_utf8_lossy(&std::fs::read(&screen).unwrap()).into_owned();
    assert!(text.contains("ERROR"), "{text}");
    assert!(text.contains("this_is_not_a_command"), "{text}");
}
