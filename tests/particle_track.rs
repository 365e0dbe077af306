//! particleTrack.dat of a run with more than 1000 particles (tests/cases/denseBedSmall: 1134
//! grains, ids 1 to 1134), 5 CFD steps: without a `particleTrack` dictionary the log says
//! once that the track is not written and no track file exists; with
//! `particleTrack { ids (3 700); every 500; }` the track holds exactly ids 1, 3, 501, 700
//! and 1001 at each of the 5 steps (ids 3 and 700 by `ids`, 1, 501, 1001 by `every`).

mod common;

use std::path::Path;

use common::*;

/// Run denseBedSmall for 5 steps with `extra` added to couplingProperties; the log.
fn run(dir: &Path, extra: &str) -> String {
    copy_dir(&repo("tests/cases/denseBedSmall"), dir);
    let cfd = dir.join("CFD");
    set_entry(&cfd.join("system/controlDict"), "endTime", "5e-4");
    if !extra.is_empty() {
        edit(
            &cfd,
            "constant/couplingProperties",
            "voidFractionModel",
            &format!("{extra}\nvoidFractionModel"),
        );
    }
    mesh_and_set_fields(&cfd);
    run_ok(&cfd, solver().to_str().unwrap(), &[]);
    std::fs::read_to_string(cfd.join("log.cfdemSolverVOF")).unwrap()
}

#[test]
fn large_runs_say_so_or_track_a_subset() {
    let tmp = tempfile::tempdir().unwrap();
    let log = run(&tmp.path().join("all"), "");
    let said: Vec<&str> = log
        .lines()
        .filter(|l| l.contains("particleTrack.dat is not written"))
        .collect();
    assert_eq!(said.len(), 1, "one log line:\n{}", said.join("\n"));
    assert!(said[0].contains("1134 particles") && said[0].contains("particleTrack { ids"));
    let track = tmp
        .path()
        .join("all/CFD/postProcessing/particles/0/particleTrack.dat");
    assert!(!track.exists(), "{} written", track.display());

    let log = run(
        &tmp.path().join("subset"),
        "particleTrack { ids (3 700); every 500; }",
    );
    assert!(log.contains("particleTrack: tracking ids [3, 700] and every 500th particle"));
    assert!(!log.contains("is not written"));
    let (names, rows) = table(
        &tmp.path()
            .join("subset/CFD/postProcessing/particles/0/particleTrack.dat"),
    );
    let id = names.iter().position(|n| n == "id").unwrap();
    let ids: Vec<i64> = rows.iter().map(|r| r[id] as i64).collect();
    let step = [1, 3, 501, 700, 1001];
    assert_eq!(ids, step.repeat(5), "5 steps of the chosen ids");
}
