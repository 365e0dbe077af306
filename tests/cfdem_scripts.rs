//! LIGGGHTS scripts as CFDEMcoupling writes them (docs/cfdem.md, "LIGGGHTS scripts"), on the
//! small settling case (tests/cases/settlingSmall): a run script in CFDEM's style
//! (`processors * * *`, couple_every different from couplingInterval in mpi mode, `run 1` at
//! the end) gives the same particle track as the case's own script; an init script runs in DEM/ and what it
//! writes there is read by the run script; `processors` grids and seeds that LIGGGHTS would
//! stop on are refused before LIGGGHTS sees them; CFDEM-PFM's seeds (1, 100001) run.

mod common;

use std::path::Path;

use common::*;

/// Coupled runs start LIGGGHTS and OpenMPI; they are run one at a time.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

const RUN: &str = "DEM/in.liggghts_run";

/// settlingSmall to 0.002 s (10 CFD steps of 100 DEM steps) with `edit` applied to the
/// case root; returns the log and the particle track.
fn run_short(edit: impl FnOnce(&Path)) -> (String, String) {
    let _serial = serial();
    let tmp = tempfile::tempdir().unwrap();
    let cfd = prepare_settling_until(tmp.path(), "0.002");
    edit(tmp.path());
    run_coupled_track(&cfd)
}

fn rewrite(root: &Path, file: &str, f: impl FnOnce(String) -> String) {
    let p = root.join(file);
    let text = std::fs::read_to_string(&p).unwrap();
    std::fs::write(&p, f(text)).unwrap();
}

/// CFDEM's run script: `processors * * *`, `couple_every 50 mpi` (couplingInterval is 100)
/// and `run 1` at the end. The track must be the case's own to the last digit: had `run 1`
/// been executed, the grain would start one DEM step (2e-6 s of free fall) ahead, and
/// couple_every sets no schedule in mpi mode.
#[test]
fn cfdem_run_script_gives_the_same_track() {
    let (log, track) = run_short(|root| {
        rewrite(root, RUN, |t| {
            t.replace(
                "units           si\n",
                "units           si\nprocessors * * *\n",
            )
            .replace("couple_every 100 mpi", "couple_every 50 mpi")
                + "run 1\n"
        })
    });
    for line in log.lines().filter(|l| l.starts_with("LIGGGHTS: ")) {
        println!("{line}");
    }
    assert!(
        log.contains("line 26: `run 1` at the end of the script: left out"),
        "{log}"
    );
    assert!(log.contains("couple_every 50 differs from couplingInterval 100: no effect"));
    let (_, native) = run_short(|_| {});
    assert_eq!(
        track, native,
        "the same particle track as the case's own script"
    );
}

/// The init script runs in DEM/ (as under CFDEM's Allrun): its `include` and `write_restart`
/// are relative to DEM/, and the run script (which runs in CFD/) reads the restart file as
/// ../DEM/.... The grain falls 1000 DEM steps in the init run.
#[test]
fn init_script_runs_in_dem() {
    let (_log, track) = run_short(|root| {
        let dem = root.join("DEM");
        let run = std::fs::read_to_string(root.join(RUN)).unwrap();
        let (head, tail) = run.split_once("neighbor").unwrap();
        let setup = format!("{head}neighbor{tail}")
            .replace("fix cfd all couple/cfd couple_every 100 mpi\n", "")
            .replace("fix cfd2 all couple/cfd/force\n", "");
        std::fs::write(dem.join("in.setup"), setup).unwrap();
        std::fs::write(
            dem.join("in.liggghts_init"),
            "include in.setup\nrun 1000\nwrite_restart post/init.restart\n",
        )
        .unwrap();
        std::fs::create_dir_all(dem.join("post")).unwrap();
        let body: String = tail
            .lines()
            .filter(|l| !l.starts_with("create_atoms") && !l.starts_with("set "))
            .map(|l| format!("{l}\n"))
            .collect();
        let header = head
            .replace(
                "region          domain block 0 0.01 0 0.01 0 0.06 units box\n",
                "",
            )
            .replace(
                "create_box      1 domain\n",
                "read_restart ../DEM/post/init.restart\n",
            );
        std::fs::write(root.join(RUN), format!("{header}neighbor{body}")).unwrap();
        rewrite(root, "CFD/constant/couplingProperties", |t| {
            t + "liggghtsInitScript \"../DEM/in.liggghts_init\";\n"
        });
    });
    let t = cfdem_vof::post::table::Table::parse(&track, Path::new("particleTrack.dat"));
    let z0 = t
        .column("z")
        .and_then(|i| t.rows.first().map(|r| r[i]))
        .unwrap_or(f64::NAN);
    // free fall for 1000 x 2e-6 s before the coupled run: 0.045 - g t^2 / 2 = 0.045 - 1.96e-5
    assert!(
        z0 < 0.045 - 1.5e-5 && z0 > 0.045 - 3e-5,
        "the init run moved the grain: z = {z0}\n{track}"
    );
}

/// settlingSmall with `edit` applied must fail before LIGGGHTS sees the script, with one
/// error naming each of `expect`.
fn bad(edit: impl FnOnce(&Path), expect: &[&str]) {
    let _serial = serial();
    check_bad_coupled(edit, expect);
}

#[test]
fn processors_grid_for_more_ranks_is_refused() {
    bad(
        |root| {
            rewrite(root, RUN, |t| {
                t.replace(
                    "units           si\n",
                    "units           si\nprocessors 2 1 1\n",
                )
            })
        },
        &[
            "in.liggghts_run",
            "line 7: `processors 2 1 1` needs 2 ranks",
            "processors * * *",
        ],
    );
}

#[test]
fn seeds_liggghts_cannot_take_are_refused() {
    bad(
        |root| {
            rewrite(root, RUN, |t| {
                t + "fix pts1 all particletemplate/sphere 0 atom_type 1 density constant 1500 radius constant 0.00025\n"
            })
        },
        &[
            "in.liggghts_run",
            "line 25",
            "seed 0",
            "from 1 to 2147483647",
            "e.g. 10007",
        ],
    );
    // in the init script, which would otherwise run first
    bad(
        |root| {
            std::fs::write(
                root.join("DEM/in.liggghts_init"),
                "units si\nfix pdd1 all particledistribution/discrete 3000000000 1 pts1 1.0\n",
            )
            .unwrap();
            rewrite(root, "CFD/constant/couplingProperties", |t| {
                t + "liggghtsInitScript \"../DEM/in.liggghts_init\";\n"
            });
        },
        &["in.liggghts_init", "line 2", "seed 3000000000"],
    );
}

/// CFDEM-PFM's seeds (damBreak's and ErgunTestMPI's init scripts: 1 for the template and
/// the distribution, 100001 for insert/pack), which stock LIGGGHTS 3.8 stops on, run: the
/// init script inserts its 5 grains (LIGGGHTS runs with -seedtolerant and warns), and the log
/// has one line per such seed.
#[test]
fn cfdem_pfm_seeds_run() {
    let _serial = serial();
    let tmp = tempfile::tempdir().unwrap();
    let cfd = prepare_settling_until(tmp.path(), "0.002");
    {
        let root = tmp.path();
        let run = std::fs::read_to_string(root.join(RUN)).unwrap();
        let (head, _) = run.split_once("fix gravi").unwrap();
        let init = format!(
            "{head}\
             fix pts1 all particletemplate/sphere 1 atom_type 1 density constant 1500 radius constant 0.00025\n\
             fix pdd1 all particledistribution/discrete 1 1 pts1 1.0\n\
             region ins block 0.001 0.009 0.001 0.009 0.01 0.03 units box\n\
             fix ins all insert/pack seed 100001 distributiontemplate pdd1 insert_every once \
             overlapcheck yes all_in yes particles_in_region 5 region ins\n\
             fix integr all nve/sphere\n\
             run 1\n\
             write_data post/init.data\n"
        );
        std::fs::create_dir_all(root.join("DEM/post")).unwrap();
        std::fs::write(root.join("DEM/in.liggghts_init"), init).unwrap();
        rewrite(root, "CFD/constant/couplingProperties", |t| {
            t + "liggghtsInitScript \"../DEM/in.liggghts_init\";\n"
        });
    }
    let (log, _track) = run_coupled_track(&cfd);
    let data = std::fs::read_to_string(tmp.path().join("DEM/post/init.data")).unwrap();
    assert!(data.contains("\n5 atoms\n"), "{data}");
    let seeds: Vec<&str> = log
        .lines()
        .filter(|l| l.contains("-seedtolerant"))
        .collect();
    assert_eq!(seeds.len(), 3, "{log}");
    assert!(
        seeds[2].contains("seed 100001 of `fix ins insert/pack`"),
        "{}",
        seeds[2]
    );
}
