//! Restarts (issue 11, docs/reliability.md "Restarts"): a pure-VOF restart reproduces the
//! uninterrupted run bit for bit, a time directory left incomplete by a kill is passed over,
//! and a coupled run continues its particles from the LIGGGHTS restart file.

mod common;

use std::path::Path;

use common::*;

/// Coupled runs start LIGGGHTS and OpenMPI; they are run one at a time.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

fn run_solver(cfd: &Path) -> String {
    let out = run_in(cfd, &solver(), &[]);
    let log = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "{}\n{log}\n{}",
        cfd.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    log
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The fields a pure-VOF restart must write byte for byte as the uninterrupted run did.
const VOF_FIELDS: [&str; 6] = ["alpha.water", "U", "p_rgh", "p", "phi", "alphaPhi0.water"];

fn assert_same_fields(full: &Path, restarted: &Path, time: &str, what: &str) {
    for f in VOF_FIELDS {
        assert!(
            read(&full.join(time).join(f)) == read(&restarted.join(time).join(f)),
            "{what}: {time}/{f} differs from the uninterrupted run"
        );
    }
}

/// The upstream dam break to 0.55 s (writes every 0.05 s, writePrecision 17).
/// - A copy killed while writing 0.1 (simulated: 0.1 with the in-progress marker and
///   alpha.water cut in half) restarts from 0.05 with a message and writes 0.1 byte for byte
///   as the uninterrupted run did.
/// - A copy restarted from 0.5 writes 0.55 byte for byte. Before the fix of the shim's alpha10
///   (foam-lib/alphaEqn.C) this restart left the run at the second step after 0.5 s (one face
///   of the atmosphere patch, 2.5e-20 in alpha.water) and every field of 0.55 differed.
#[test]
fn pure_vof_restart_passes_over_an_incomplete_time_and_is_bit_for_bit() {
    let tmp = tempfile::tempdir().unwrap();
    let full = tmp.path().join("full");
    upstream_dam_break(&full);
    let control = full.join("system/controlDict");
    set_application(&full, "cfdemSolverVOF");
    set_entry(&control, "endTime", "0.55");
    set_entry(&control, "writePrecision", "17");
    set_entry(&control, "startFrom", "latestTime");
    run_solver(&full);
    assert!(full.join("0.55/uniform/cfdemSolverVOF").is_file());
    assert!(!full
        .join("0.1")
        .join(cfdem_vof::restart::WRITING_MARKER)
        .exists());

    // killed while writing 0.1; run to 0.1 (endTime does not change the time steps before it)
    let killed = tmp.path().join("killed");
    copy_dir(&full, &killed);
    for t in [
        "0.15", "0.2", "0.25", "0.3", "0.35", "0.4", "0.45", "0.5", "0.55",
    ] {
        std::fs::remove_dir_all(killed.join(t)).unwrap();
    }
    set_entry(&killed.join("system/controlDict"), "endTime", "0.1");
    let alpha = killed.join("0.1/alpha.water");
    let text = read(&alpha);
    std::fs::write(&alpha, &text[..text.len() / 2]).unwrap();
    std::fs::write(
        killed.join("0.1").join(cfdem_vof::restart::WRITING_MARKER),
        "",
    )
    .unwrap();
    let before_005 = read(&killed.join("0.05/alpha.water"));
    let log = run_solver(&killed);
    assert!(
        log.contains("time directory 0.1 is incomplete") && log.contains("moved to 0.1.incomplete"),
        "{log}"
    );
    assert!(log.contains("Restart: phi read as written"), "{log}");
    assert!(killed.join("0.1.incomplete/alpha.water").is_file());
    assert_eq!(read(&killed.join("0.05/alpha.water")), before_005);
    assert_same_fields(&full, &killed, "0.1", "restarted from 0.05");

    // restarted from 0.5
    let later = tmp.path().join("from0.5");
    copy_dir(&full, &later);
    std::fs::remove_dir_all(later.join("0.55")).unwrap();
    let log = run_solver(&later);
    assert!(log.contains("Restart: time 0.5"), "{log}");
    assert_same_fields(&full, &later, "0.55", "restarted from 0.5");
}

/// The rows of the elevation file of the run started at `start`, and the column of
/// nParticles.
fn elevation(cfd: &Path, start: &str) -> (Vec<Vec<f64>>, usize) {
    let (names, rows) = table(&cfd.join(format!(
        "postProcessing/surfaceElevation/{start}/surfaceElevation.dat"
    )));
    let n = names.iter().position(|n| n == "nParticles").unwrap();
    (rows, n)
}

/// tests/cases/pouringSmall to 0.3 s (pouring ends at 0.2 s) written every 0.1 s, restarted
/// from 0.1 (while pouring) and from 0.2: the run script's create_box becomes read_restart,
/// the particle count matches the uninterrupted run at every step. Restarted after the
/// pouring, the run is the uninterrupted one bit for bit: the level of every step is equal
/// and the fields of 0.3 are byte for byte (before eps_f's boundary conditions were evaluated
/// in the shim, the first step after the restart differed: 1.9e-9 m here). Restarted while
/// pouring, the grains inserted after the restart are placed by a re-seeded random generator
/// (4.6 um measured; bound 2e-5 m).
#[test]
fn coupled_restart_continues_the_particles() {
    let _guard = serial();
    let tmp = tempfile::tempdir().unwrap();
    copy_dir(&repo("tests/cases/pouringSmall"), tmp.path());
    let cfd = tmp.path().join("CFD");
    let control = cfd.join("system/controlDict");
    set_entry(&control, "endTime", "0.3");
    set_entry(&control, "writePrecision", "17");
    mesh_and_set_fields(&cfd);
    run_solver(&cfd);
    assert!(cfd.join("0.1/liggghts.restart").is_file());
    assert!(cfd.join("0.1/uniform/couplingParticles").is_file());
    let (reference, count) = elevation(&cfd, "0");
    for (start, level_tol) in [("0.1", 2e-5), ("0.2", 0.0)] {
        let dir = tmp.path().join(format!("restart{start}"));
        copy_dir(&cfd, &dir);
        for t in ["0.2", "0.3"].iter().filter(|t| **t > start) {
            std::fs::remove_dir_all(dir.join(t)).unwrap();
        }
        set_entry(&dir.join("system/controlDict"), "startFrom", "latestTime");
        let log = run_solver(&dir);
        assert!(log.contains("-> `read_restart "), "{log}");
        let (rows, _) = elevation(&dir, start);
        assert!(!rows.is_empty());
        let mut worst: f64 = 0.0;
        for r in &rows {
            let full = reference
                .iter()
                .find(|f| (f[0] - r[0]).abs() < 1e-9)
                .expect("the uninterrupted run has the step");
            assert_eq!(full[count], r[count], "particle count at t = {}", r[0]);
            worst = worst.max((full[1] - r[1]).abs());
        }
        println!("restart from {start}: max |d level| {worst:e} m");
        assert!(
            worst <= level_tol,
            "restart from {start}: level off by {worst:e} m"
        );
        if start == "0.2" {
            for f in [
                "alpha.water",
                "U",
                "p_rgh",
                "phi",
                "voidfraction",
                "Ksl",
                "Us",
            ] {
                assert!(
                    read(&cfd.join("0.3").join(f)) == read(&dir.join("0.3").join(f)),
                    "restart from 0.2: 0.3/{f} differs from the uninterrupted run"
                );
            }
        }
    }
}
