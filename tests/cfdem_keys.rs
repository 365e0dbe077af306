//! couplingProperties as CFDEMcoupling-PUBLIC and -PFM write it, on the small settling case
//! (tests/cases/settlingSmall): a CFDEM-style file carrying every infrastructure key runs,
//! logs each key's treatment and gives the same particle track as our own spelling of the
//! same physics; five unknown keys give one error listing all five; CFDEM models we do not
//! have are refused naming the nearest one we have.

mod common;

use std::path::Path;

use common::*;

/// Coupled runs start LIGGGHTS and OpenMPI; they are run one at a time.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

const PROPS: &str = "CFD/constant/couplingProperties";
const HEADER: &str =
    "FoamFile { version 2.0; format ascii; class dictionary; object couplingProperties; }\n";

/// The physics of settlingSmall's own couplingProperties (centre, Di Felice A + gradPForce,
/// implicit, the d(eps_f)/dt source on) in CFDEM-PFM's spelling, with every infrastructure
/// key of CFDEM's tutorials (cfdemSolverPiso/ErgunTestMPI, cfdemSolverMultiphase/damBreak)
/// and Props of models that are not selected; the engine and twoWayMPI Props as OpenFOAM
/// pattern keys, as CFDEM-PUBLIC's settlingTestMPI writes them.
const CFDEM_STYLE: &str = r#"
syncMode false;
verbose;
useDDTvoidfraction;
modelType "A";
couplingInterval 100;
voidFractionModel centre;
locateModel engine;
meshMotionModel noMeshMotion;
regionModel allRegion;
IOModel basicIO;
probeModel off;
dataExchangeModel twoWayMPI;
averagingModel dense;
clockModel standardClock;
smoothingModel off;
forceModels ( DiFeliceDrag gradPForce particleCellVolume );
momCoupleModels ( implicitCouple );
turbulenceModelType "turbulenceProperties";
implicitCoupleProps { velFieldName "U"; granVelFieldName "Us"; voidfractionFieldName "voidfraction"; }
gradPForceProps { pFieldName "p"; voidfractionFieldName "voidfraction"; velocityFieldName "U"; interpolation false; }
DiFeliceDragProps { velFieldName "U"; voidfractionFieldName "voidfraction"; granVelFieldName "Us"; interpolation true; verbose true; treatForceExplicit false; implForceDEM true; }
particleCellVolumeProps { upperThreshold 0.999; lowerThreshold 0.; verbose true; }
KochHillDragProps { velFieldName "U"; interpolation true; implForceDEM true; }
BeetstraDragProps { interpolation ; useFilteredDragModel ; k 0.05; aLimit 0.0; }
RongDragProps { verbose true; }
centreProps { alphaMin 0.3; }
dividedProps { alphaMin 0.01; scaleUpVol 1.0; }
bigParticleProps { maxCellsPerParticle 1000; alphaMin 0.30; scaleUpVol 1.0; }
"(engineProps|turboEngineM2MProps)" { treeSearch true; }
"(twoWayMPIProps|M2MProps)" { liggghtsPath "../DEM/in.liggghts_run"; }
twoWayM2MProps { maxNumberOfParticles 10100; liggghtsPath "../DEM/in.liggghts_run"; }
oneWayVTKProps { couplingFilename "vtk_out%4.4d.vtk"; maxNumberOfParticles 30000; }
constDiffSmoothingProps { lowerLimit 0.1; upperLimit 1e10; smoothingLength 5e-3; }
"#;

/// Every top-level key of [`CFDEM_STYLE`] that is not ours (each must have a log line).
const CFDEM_KEYS: &[&str] = &[
    "syncMode",
    "verbose",
    "useDDTvoidfraction",
    "modelType",
    "locateModel",
    "meshMotionModel",
    "regionModel",
    "IOModel",
    "probeModel",
    "dataExchangeModel",
    "averagingModel",
    "clockModel",
    "momCoupleModels",
    "turbulenceModelType",
    "implicitCoupleProps/velFieldName",
    "DiFeliceDragProps/interpolation",
    "forceModels/particleCellVolume",
    "KochHillDragProps",
    "BeetstraDragProps",
    "RongDragProps",
    "dividedProps",
    "bigParticleProps",
    "(engineProps|turboEngineM2MProps)/treeSearch",
    "twoWayMPIProps/liggghtsPath",
    "twoWayM2MProps",
    "oneWayVTKProps",
    "constDiffSmoothingProps",
];

/// settlingSmall with `props` as its couplingProperties, run to 0.002 s (10 steps); returns
/// the log and the particle track.
fn run_short(props: Option<&str>) -> (String, String) {
    let _serial = serial();
    let tmp = tempfile::tempdir().unwrap();
    let cfd = prepare_settling_until(tmp.path(), "0.002");
    if let Some(p) = props {
        std::fs::write(tmp.path().join(PROPS), format!("{HEADER}{p}")).unwrap();
    }
    run_coupled_track(&cfd)
}

/// The CFDEM-style file runs, its log has one `couplingProperties:` line for each CFDEM key,
/// and the particle track is the same, to the last digit, as with settlingSmall's own file:
/// no key changed the physics.
#[test]
fn cfdem_style_properties_run_and_log_each_key() {
    let (log, track) = run_short(Some(CFDEM_STYLE));
    let lines: Vec<&str> = log
        .lines()
        .filter(|l| l.starts_with("couplingProperties: "))
        .collect();
    println!("{}", lines.join("\n"));
    for key in CFDEM_KEYS {
        let n = lines
            .iter()
            .filter(|l| l.starts_with(&format!("couplingProperties: `{key}`")))
            .count();
        assert_eq!(n, 1, "one log line for `{key}`");
    }
    let (_, native) = run_short(None);
    assert_eq!(
        track, native,
        "the same particle track as settlingSmall's own file"
    );
}

/// The new force models run in a coupled case (the slip history of virtualMassForce).
#[test]
fn beetstra_koch_hill_virtual_mass_run() {
    let (log, track) = run_short(Some(
        "couplingInterval 100;\nvoidFractionModel centre;\nmomCoupleModel implicit;\n\
         forceModels (BeetstraDrag gradPForce virtualMassForce);\n\
         virtualMassForceProps { Cadd 0.5; }\n",
    ));
    assert!(log.contains("forceModels (BeetstraDrag gradPForce virtualMassForce)"));
    assert!(track.lines().count() > 5, "{track}");
    let (_, track) = run_short(Some(
        "couplingInterval 100;\nvoidFractionModel centre;\nmomCoupleModels (implicitCouple);\n\
         forceModels (KochHillDrag Archimedes);\n",
    ));
    assert!(track.lines().count() > 5, "{track}");
}

/// settlingSmall with `text` appended to its couplingProperties must fail with one error
/// naming each of `expect`.
fn bad(text: &'static str, expect: &[&str]) {
    let _serial = serial();
    check_bad_coupled(
        |d: &Path| {
            let p = d.join(PROPS);
            let old = std::fs::read_to_string(&p).unwrap();
            std::fs::write(&p, format!("{old}\n{text}\n")).unwrap();
        },
        expect,
    );
}

/// Five unknown keys: one error listing all five, each with a fix (the nearest key and its
/// CFDEM equivalent where there is one).
#[test]
fn five_unknown_keys_in_one_error() {
    bad(
        "liggghtsPath \"../DEM/in.liggghts_run\";\nmomCoupleModle implicit;\nfooBar 1;\n\
         imExSplitFactor 1;\nvoidFractionModell centre;",
        &[
            "5 settings cannot be used",
            "`liggghtsPath`: unknown key",
            "`momCoupleModle`: unknown key",
            "`fooBar`: unknown key",
            "`imExSplitFactor`: unknown key",
            "`voidFractionModell`: unknown key",
            "nearest key is `liggghtsScript` (CFDEM: `twoWayMPIProps",
            "nearest key is `momCoupleModel` (CFDEM: `momCoupleModels (implicitCouple)`)",
        ],
    );
}

/// CFDEM models we do not have are refused naming the nearest model we have.
#[test]
fn cfdem_models_we_do_not_have_name_the_nearest() {
    let edit = |from: &'static str, to: &'static str| {
        move |d: &Path| {
            let p = d.join(PROPS);
            let old = std::fs::read_to_string(&p).unwrap();
            assert!(old.contains(from));
            std::fs::write(&p, old.replacen(from, to, 1)).unwrap();
        }
    };
    let cases: [(&str, &str, &[&str]); 4] = [
        (
            "voidFractionModel   centre;",
            "voidFractionModel   GaussVoidFraction;",
            &[
                "voidFractionModel",
                "GaussVoidFraction",
                "nearest model here is `porousSphere`",
            ],
        ),
        (
            "voidFractionModel   centre;",
            "voidFractionModel   dividedVoidFraction;",
            &["voidFractionModel", "class name", "`divided`"],
        ),
        (
            "(DiFeliceDrag gradPForce)",
            "(ShirgaonkarIB gradPForce)",
            &[
                "forceModels",
                "ShirgaonkarIB",
                "nearest model here is `DiFeliceDrag`",
            ],
        ),
        (
            "(DiFeliceDrag gradPForce)",
            "(DiFeliceDrag gradPForce MeiLift)",
            &["forceModels", "MeiLift", "no lift force", "`gradPForce`"],
        ),
    ];
    for (from, to, expect) in cases {
        let _serial = serial();
        check_bad_coupled(edit(from, to), expect);
    }
}

/// Settings that would change the physics in a way this solver cannot follow: each refused
/// with the key and the fix.
#[test]
fn cfdem_settings_we_cannot_follow_are_refused() {
    bad(
        "forceModels (DiFeliceDrag gradPForce Archimedes);",
        &["forceModels", "Archimedes", "twice", "remove Archimedes"],
    );
    bad("modelType B;", &["modelType", "`B`", "modelType A;"]);
    bad(
        "momCoupleModels (explicitCouple);",
        &["momCoupleModels", "Explicit", "Implicit", "keep one"],
    );
    bad(
        "twoWayMPIProps { liggghtsPath \"../DEM/other\"; }\ndataExchangeModel twoWayMPI;",
        &[
            "twoWayMPIProps/liggghtsPath",
            "../DEM/other",
            "liggghtsScript",
        ],
    );
    bad(
        "DiFeliceDragProps { treatForceDEM true; velFieldName \"Uf\"; }\n\
         centreProps { scaleUpVol 2; }",
        &[
            "3 settings cannot be used",
            "DiFeliceDragProps/treatForceDEM",
            "noCouple",
            "DiFeliceDragProps/velFieldName",
            "`U`",
            "centreProps/scaleUpVol",
        ],
    );
    bad(
        "useDDTvoidfraction a;",
        &["useDDTvoidfraction", "useDDTvoidfraction b;"],
    );
}
