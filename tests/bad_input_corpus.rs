//! The bad-input corpus: broken variants of the upstream dam break (pure VOF) and of
//! tests/cases/settlingSmall (one coupled grain). Each must stop with one error naming the
//! file, the key and the fix, a non-zero exit, no panic or backtrace, and no time
//! directory written or changed.
//!
//! The table of docs/reliability.md (case, first line of the message, exit code):
//! `CORPUS_TABLE=corpus.md cargo test --release --test bad_input_corpus`.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use std::time::SystemTime;

use common::*;

/// The case a corpus entry breaks.
#[derive(Clone, Copy, PartialEq)]
enum Base {
    /// The upstream interFoam dam break (the case folder itself).
    DamBreak,
    /// tests/cases/settlingSmall: the edits are relative to its root (CFD/, DEM/); the
    /// solver runs in CFD/.
    Settling,
}

/// One change of a case.
enum Change {
    /// Replace the first `from` of a file by `to`.
    Replace(&'static str, &'static str, &'static str),
    /// Remove a file or folder.
    Remove(&'static str),
    /// Write a file.
    Write(&'static str, &'static str),
}

use Change::*;

/// How the solver is started.
enum Run {
    Plain,
    /// With an environment variable set.
    Env(&'static str, &'static str),
    /// With the case folder mounted read-only (user and mount namespaces, `unshare -rm`).
    ReadOnly,
    /// scripts/setup.sh (not the solver) with `cargo` taken from this folder of the test's
    /// temporary directory, before the system's PATH without ~/.cargo/bin: `None` for no
    /// cargo, else a fake one reporting this version.
    Setup(Option<&'static str>),
}

struct Bad {
    name: &'static str,
    base: Base,
    changes: &'static [Change],
    run: Run,
    /// The message must contain each of these (the file and the key, at least).
    expect: &'static [&'static str],
}

const TP: &str = "constant/transportProperties";
const CD: &str = "system/controlDict";
const CP: &str = "CFD/constant/couplingProperties";
const DEM: &str = "DEM/in.liggghts_run";
const ALPHA_FIRST: &str = "\n2268\n(\n1\n";

/// A valid field file with value `internal` on the dam break's patches.
macro_rules! dam_break_scalar_field {
    ($object:literal, $internal:literal) => {
        concat!(
            "FoamFile { version 2.0; format ascii; class volScalarField; object ",
            $object,
            "; }\ndimensions [0 0 0 0 0 0 0];\ninternalField ",
            $internal,
            ";\nboundaryField\n{\n    \"(leftWall|rightWall|lowerWall|atmosphere)\" { type zeroGradient; }\n    defaultFaces { type empty; }\n}\n"
        )
    };
}

fn bad(
    name: &'static str,
    base: Base,
    changes: &'static [Change],
    expect: &'static [&'static str],
) -> Bad {
    Bad {
        name,
        base,
        changes,
        run: Run::Plain,
        expect,
    }
}

fn corpus() -> Vec<Bad> {
    use Base::*;
    vec![
        // ---- dictionaries ----------------------------------------------------------
        bad("transportProperties: missing `;`", DamBreak,
            &[Replace(TP, "rho             1000;", "rho             1000")],
            &[TP, "air"]),
        bad("transportProperties: unbalanced brace", DamBreak,
            &[Replace(TP, "sigma            0.07;", "sigma            0.07;\n}")],
            &[TP, "line"]),
        bad("transportProperties: CFDEM-PFM multiphase form", DamBreak,
            &[Replace(TP, "phases (water air);", "phases ( water { transportModel Newtonian; nu 1e-06; rho 1000; } air { transportModel Newtonian; nu 1.48e-05; rho 1; } );\nsigmas ( (air water) 0.07 );")],
            &[TP, "phases", "CFDEM-PFM's multiphase form", "phases (water air);", "sigma 0.07;"]),
        bad("transportProperties: nu a word", DamBreak,
            &[Replace(TP, "nu              1e-06;", "nu              thick;")],
            &[TP, "water/nu", "thick"]),
        bad("transportProperties: nu zero", DamBreak,
            &[Replace(TP, "nu              1e-06;", "nu              0;")],
            &[TP, "water/nu", "positive"]),
        bad("transportProperties: nu negative", DamBreak,
            &[Replace(TP, "nu              1.48e-05;", "nu              -1.48e-05;")],
            &[TP, "air/nu", "positive"]),
        bad("transportProperties: rho zero", DamBreak,
            &[Replace(TP, "rho             1000;", "rho             0;")],
            &[TP, "water/rho", "positive"]),
        bad("transportProperties: rho negative", DamBreak,
            &[Replace(TP, "rho             1;", "rho             -1;")],
            &[TP, "air/rho", "positive"]),
        bad("transportProperties: nu nan", DamBreak,
            &[Replace(TP, "nu              1e-06;", "nu              nan;")],
            &[TP, "water/nu", "nan"]),
        bad("transportProperties: rho inf", DamBreak,
            &[Replace(TP, "rho             1000;", "rho             inf;")],
            &[TP, "water/rho", "inf"]),
        bad("transportProperties: dimensioned rho zero", DamBreak,
            &[Replace(TP, "rho             1000;", "rho             [1 -3 0 0 0 0 0] 0;")],
            &[TP, "water/rho"]),
        bad("transportProperties: sigma negative", DamBreak,
            &[Replace(TP, "sigma            0.07;", "sigma            -0.07;")],
            &[TP, "sigma"]),
        bad("transportProperties: one phase", DamBreak,
            &[Replace(TP, "phases (water air);", "phases (water);")],
            &[TP, "phases"]),
        bad("transportProperties: no FoamFile header", DamBreak,
            &[Replace(TP, "FoamFile", "Header")],
            &[TP, "FoamFile"]),
        bad("g: a word in the vector", DamBreak,
            &[Replace("constant/g", "(0 -9.81 0)", "(0 down 0)")],
            &["constant/g", "value"]),
        bad("fvSolution: nAlphaCorr a word", DamBreak,
            &[Replace("system/fvSolution", "nAlphaCorr      2;", "nAlphaCorr      two;")],
            &["system/fvSolution", "nAlphaCorr"]),
        bad("fvSolution: no FoamFile header", DamBreak,
            &[Replace("system/fvSolution", "FoamFile", "Header")],
            &["system/fvSolution", "FoamFile"]),
        bad("fvSchemes: unbalanced brace", DamBreak,
            &[Replace("system/fvSchemes", "default         Gauss linear;\n}", "default         Gauss linear;\n")],
            &["system/fvSchemes"]),
        // ---- controlDict -------------------------------------------------------------
        bad("controlDict: endTime before startTime", DamBreak,
            &[Replace(CD, "endTime         1;", "endTime         -0.5;")],
            &[CD, "endTime"]),
        bad("controlDict: deltaT zero", DamBreak,
            &[Replace(CD, "deltaT          0.001;", "deltaT          0;")],
            &[CD, "deltaT"]),
        bad("controlDict: deltaT negative", DamBreak,
            &[Replace(CD, "deltaT          0.001;", "deltaT          -0.001;")],
            &[CD, "deltaT"]),
        bad("controlDict: deltaT malformed", DamBreak,
            &[Replace(CD, "deltaT          0.001;", "deltaT          0.0o1;")],
            &[CD, "deltaT"]),
        bad("controlDict: writeInterval zero", DamBreak,
            &[Replace(CD, "writeInterval   0.05;", "writeInterval   0;")],
            &[CD, "writeInterval"]),
        bad("controlDict: writeInterval zero time steps", DamBreak,
            &[Replace(CD, "writeControl    adjustable;", "writeControl    timeStep;"),
              Replace(CD, "writeInterval   0.05;", "writeInterval   0;")],
            &[CD, "writeInterval"]),
        bad("controlDict: unknown writeControl", DamBreak,
            &[Replace(CD, "writeControl    adjustable;", "writeControl    sometimes;")],
            &[CD, "writeControl", "adjustableRunTime"]),
        bad("controlDict: unknown startFrom", DamBreak,
            &[Replace(CD, "startFrom       startTime;", "startFrom       later;")],
            &[CD, "startFrom"]),
        bad("controlDict: maxCo negative", DamBreak,
            &[Replace(CD, "maxCo           1;", "maxCo           -1;")],
            &[CD, "maxCo"]),
        bad("controlDict: no FoamFile header", DamBreak,
            &[Replace(CD, "FoamFile", "Header")],
            &[CD, "FoamFile"]),
        // ---- fields --------------------------------------------------------------------
        bad("alpha.water: one value too few", DamBreak,
            &[Replace("0/alpha.water", ALPHA_FIRST, "\n2267\n(\n")],
            &["0/alpha.water", "internalField", "2267"]),
        bad("alpha.water: nan", DamBreak,
            &[Replace("0/alpha.water", ALPHA_FIRST, "\n2268\n(\nnan\n")],
            &["0/alpha.water", "internalField", "nan"]),
        bad("alpha.water: 1.5", DamBreak,
            &[Replace("0/alpha.water", ALPHA_FIRST, "\n2268\n(\n1.5\n")],
            &["0/alpha.water", "internalField", "1.5"]),
        bad("alpha.water: -0.2", DamBreak,
            &[Replace("0/alpha.water", ALPHA_FIRST, "\n2268\n(\n-0.2\n")],
            &["0/alpha.water", "internalField", "-0.2"]),
        bad("alpha.water: patch value 2", DamBreak,
            &[Replace("0/alpha.water", "type            zeroGradient;", "type            fixedValue; value uniform 2;")],
            &["0/alpha.water", "boundaryField/leftWall"]),
        bad("U: nan", DamBreak,
            &[Replace("0/U", "internalField   uniform (0 0 0);", "internalField   uniform (nan 0 0);")],
            &["0/U", "internalField", "nan"]),
        bad("U: two values for 2268 cells", DamBreak,
            &[Replace("0/U", "internalField   uniform (0 0 0);", "internalField   nonuniform List<vector> 2((0 0 0) (0 0 0));")],
            &["0/U", "internalField"]),
        bad("U: wrong dimensions", DamBreak,
            &[Replace("0/U", "dimensions      [0 1 -1 0 0 0 0];", "dimensions      [0 1 0 0 0 0 0];")],
            &["0/U", "dimensions"]),
        bad("U: a patch missing", DamBreak,
            &[Replace("0/U", "leftWall", "leftWal")],
            &["0/U", "boundaryField", "leftWall"]),
        bad("U: unknown boundary condition", DamBreak,
            &[Replace("0/U", "noSlip;", "fooBar;")],
            &["0/U", "boundaryField/leftWall", "fooBar"]),
        bad("U: no FoamFile header", DamBreak,
            &[Replace("0/U", "FoamFile", "Header")],
            &["0/U"]),
        bad("p_rgh: inf", DamBreak,
            &[Replace("0/p_rgh", "internalField   uniform 0;", "internalField   uniform inf;")],
            &["0/p_rgh", "internalField", "inf"]),
        bad("p_rgh: missing", DamBreak, &[Remove("0/p_rgh")], &["0/p_rgh"]),
        bad("voidfraction: 1.5", DamBreak,
            &[Write("0/voidfraction", dam_break_scalar_field!("voidfraction", "uniform 1.5"))],
            &["0/voidfraction", "internalField", "1.5"]),
        bad("voidfraction: 0", DamBreak,
            &[Write("0/voidfraction", dam_break_scalar_field!("voidfraction", "uniform 0"))],
            &["0/voidfraction", "internalField"]),
        // ---- mesh and case folder -------------------------------------------------------
        bad("no polyMesh", DamBreak, &[Remove("constant/polyMesh")], &["polyMesh", "blockMesh"]),
        bad("polyMesh without faces", DamBreak, &[Remove("constant/polyMesh/faces")], &["faces", "polyMesh"]),
        Bad {
            name: "read-only case folder",
            base: DamBreak,
            changes: &[],
            run: Run::ReadOnly,
            expect: &["case folder", "writable"],
        },
        // ---- couplingProperties: every key with a wrong type ------------------------------
        bad("couplingInterval a word", Settling,
            &[Replace(CP, "couplingInterval    100;", "couplingInterval    many;")],
            &["couplingProperties", "couplingInterval"]),
        bad("couplingInterval 2.5", Settling,
            &[Replace(CP, "couplingInterval    100;", "couplingInterval    2.5;")],
            &["couplingProperties", "couplingInterval"]),
        bad("couplingInterval 0", Settling,
            &[Replace(CP, "couplingInterval    100;", "couplingInterval    0;")],
            &["couplingProperties", "couplingInterval"]),
        bad("voidFractionModel a number", Settling,
            &[Replace(CP, "voidFractionModel   centre;", "voidFractionModel   3;")],
            &["couplingProperties", "voidFractionModel"]),
        bad("centreProps a number", Settling,
            &[Replace(CP, "centreProps         { alphaMin 0.3; }", "centreProps         3;")],
            &["couplingProperties", "centreProps"]),
        bad("centreProps/alphaMin a word", Settling,
            &[Replace(CP, "alphaMin 0.3;", "alphaMin low;")],
            &["couplingProperties", "centreProps/alphaMin"]),
        bad("porousSphereProps/a a word", Settling,
            &[Replace(CP, "voidFractionModel   centre;", "voidFractionModel   porousSphere;\nporousSphereProps { a big; }")],
            &["couplingProperties", "porousSphereProps/a"]),
        bad("porousSphereProps/maxCellsPerParticle a word", Settling,
            &[Replace(CP, "voidFractionModel   centre;", "voidFractionModel   porousSphere;\nporousSphereProps { maxCellsPerParticle all; }")],
            &["couplingProperties", "porousSphereProps/maxCellsPerParticle"]),
        bad("forceModels a number", Settling,
            &[Replace(CP, "forceModels         (DiFeliceDrag gradPForce);", "forceModels         3;")],
            &["couplingProperties", "forceModels"]),
        bad("DiFeliceDragProps/model a number", Settling,
            &[Replace(CP, "model A;", "model 1;")],
            &["couplingProperties", "DiFeliceDragProps/model"]),
        bad("GidaspowDragProps/phi a word", Settling,
            &[Replace(CP, "forceModels         (DiFeliceDrag gradPForce);", "forceModels         (GidaspowDrag gradPForce);\nGidaspowDragProps { phi fast; }")],
            &["couplingProperties", "GidaspowDragProps/phi"]),
        bad("momCoupleModel a number", Settling,
            &[Replace(CP, "momCoupleModel      implicit;", "momCoupleModel      1;")],
            &["couplingProperties", "momCoupleModel"]),
        bad("fluidVelocityModel a list", Settling,
            &[Replace(CP, "momCoupleModel      implicit;", "momCoupleModel      implicit;\nfluidVelocityModel (cellAverage);")],
            &["couplingProperties", "fluidVelocityModel"]),
        bad("liggghtsScript a number", Settling,
            &[Replace(CP, "liggghtsScript      \"../DEM/in.liggghts_run\";", "liggghtsScript      42;")],
            &["liggghtsScript"]),
        bad("liggghtsInitScript a number", Settling,
            &[Replace(CP, "momCoupleModel      implicit;", "momCoupleModel      implicit;\nliggghtsInitScript 42;")],
            &["liggghtsInitScript"]),
        bad("lostParticles a switch", Settling,
            &[Replace(CP, "momCoupleModel      implicit;", "momCoupleModel      implicit;\nlostParticles yes;")],
            &["couplingProperties", "lostParticles"]),
        bad("smoothingModel a number", Settling,
            &[Replace(CP, "momCoupleModel      implicit;", "momCoupleModel      implicit;\nsmoothingModel 2;")],
            &["couplingProperties", "smoothingModel"]),
        bad("constDiffSmoothingProps/smoothingLength a word", Settling,
            &[Replace(CP, "momCoupleModel      implicit;", "momCoupleModel      implicit;\nsmoothingModel constDiffSmoothing;\nconstDiffSmoothingProps { smoothingLength wide; }")],
            &["couplingProperties", "constDiffSmoothingProps/smoothingLength"]),
        bad("useDDTvoidfraction a number", Settling,
            &[Replace(CP, "momCoupleModel      implicit;", "momCoupleModel      implicit;\nuseDDTvoidfraction 2;")],
            &["couplingProperties", "useDDTvoidfraction"]),
        bad("particleTrack not a dictionary", Settling,
            &[Replace(CP, "momCoupleModel      implicit;", "momCoupleModel      implicit;\nparticleTrack (1 2);")],
            &["couplingProperties", "particleTrack", "expected a dictionary"]),
        bad("particleTrack/ids a word", Settling,
            &[Replace(CP, "momCoupleModel      implicit;", "momCoupleModel      implicit;\nparticleTrack { ids (1 two); }")],
            &["couplingProperties", "particleTrack/ids", "ids (1 5 9)"]),
        bad("particleTrack: unknown key", Settling,
            &[Replace(CP, "momCoupleModel      implicit;", "momCoupleModel      implicit;\nparticleTrack { every 0; interval 5; }")],
            &["couplingProperties", "particleTrack/every", "particleTrack/interval", "valid keys of particleTrack"]),
        bad("couplingProperties: unknown key", Settling,
            &[Replace(CP, "momCoupleModel      implicit;", "momCoupleModel      implicit;\ncouplingIntervall 100;")],
            &["couplingProperties", "couplingIntervall"]),
        bad("couplingProperties: modelType B", Settling,
            &[Replace(CP, "momCoupleModel      implicit;", "momCoupleModel      implicit;\nmodelType B;")],
            &["couplingProperties", "modelType", "modelType A;"]),
        bad("couplingProperties: no FoamFile header", Settling,
            &[Replace(CP, "FoamFile", "Header")],
            &["couplingProperties", "FoamFile"]),
        // ---- the DEM script ---------------------------------------------------------------
        bad("DEM: unknown command", Settling,
            &[Replace(DEM, "fix integr all nve/sphere", "fix integr all nve/sphere\nfrobnicate 3")],
            &["in.liggghts_run", "line 23", "frobnicate"]),
        bad("DEM: unknown fix style", Settling,
            &[Replace(DEM, "nve/sphere", "nve/spheer")],
            &["in.liggghts_run", "line 22", "nve/spheer"]),
        bad("DEM: script missing", Settling, &[Remove(DEM)], &["in.liggghts_run", "liggghtsScript"]),
        bad("DEM: included file missing", Settling,
            &[Replace(DEM, "fix integr all nve/sphere", "include nosuch.in\nfix integr all nve/sphere")],
            &["in.liggghts_run", "nosuch.in"]),
        bad("DEM: particle outside the mesh", Settling,
            &[Replace(DEM, "0 0.01 0 0.01 0 0.06", "0 0.01 0 0.01 0 0.08"),
              Replace(DEM, "single 0.005 0.005 0.045", "single 0.005 0.005 0.07")],
            &["in.liggghts_run", "outside the CFD mesh"]),
        bad("DEM: overlapping particles", Settling,
            &[Replace(DEM, "set             atom 1", "create_atoms    1 single 0.005 0.005 0.0452 units box\nset             atom *")],
            &["in.liggghts_run", "overlap"]),
        bad("DEM: zero radius", Settling,
            &[Replace(DEM, "diameter 0.0005", "diameter 0")],
            &["in.liggghts_run", "radius 0", "diameter"]),
        bad("DEM: timestep mismatch", Settling,
            &[Replace(DEM, "timestep        2e-6", "timestep        1e-6")],
            &["system/controlDict", "deltaT", "couplingInterval"]),
        bad("DEM: couplingInterval x DEM timestep 1.5 CFD steps", Settling,
            &[Replace(DEM, "timestep        2e-6", "timestep        3e-6")],
            &["system/controlDict", "deltaT", "a whole number N of CFD steps", "`deltaT 0.0003;`"]),
        bad("DEM: seed LIGGGHTS cannot take", Settling,
            &[Replace(DEM, "fix integr all nve/sphere", "fix pts1 all particletemplate/sphere 0 atom_type 1 density constant 1500 radius constant 0.00025\nfix integr all nve/sphere")],
            &["in.liggghts_run", "line 22", "seed 0", "e.g. 10007"]),
        bad("DEM: processors grid of 4 ranks on 1", Settling,
            &[Replace(DEM, "units           si", "units           si\nprocessors 2 2 1")],
            &["in.liggghts_run", "line 7", "needs 4 ranks", "mpirun -np 4 cfdemSolverVOF -parallel"]),
        bad("DEM: couple/cfd not in mpi mode", Settling,
            &[Replace(DEM, "couple_every 100 mpi", "couple_every 100 file")],
            &["in.liggghts_run", "couple_every", "mpi"]),
        bad("DEM: no coupling force fix", Settling,
            &[Replace(DEM, "fix cfd2 all couple/cfd/force", "")],
            &["in.liggghts_run", "couple/cfd/force"]),
        bad("DEM: init script error", Settling,
            &[Replace(CP, "momCoupleModel      implicit;", "momCoupleModel      implicit;\nliggghtsInitScript \"../DEM/in.liggghts_init\";"),
              Write("DEM/in.liggghts_init", "atom_style granular\nunits si\nregion domain block 0 0.01 0 0.01 0 0.06 units box\ncreate_box 1 domain\ncreate_atoms 1 single 0.005 0.005 0.045 units box\nset atom 1 diameter 0 density 1500\nfix integr all nve/sphere\nrun 10\n")],
            &["in.liggghts_init", "ERROR", "requires extended particles"]),
        Bad {
            name: "setup: no cargo",
            base: DamBreak,
            changes: &[],
            run: Run::Setup(None),
            expect: &["cargo not found", "rust-version", "rustup"],
        },
        Bad {
            name: "setup: cargo older than rust-version",
            base: DamBreak,
            changes: &[],
            run: Run::Setup(Some("1.70.0")),
            expect: &["cargo 1.70.0", "rust-version", "rustup update"],
        },
        Bad {
            name: "libliggghts missing",
            base: Settling,
            changes: &[],
            run: Run::Env("LIGGGHTS_LIB", "/nonexistent/libliggghts.so.3"),
            expect: &["LIGGGHTS_LIB", "apt-get install"],
        },
    ]
}

/// A base case, meshed and initialised once per test process.
fn base(b: Base) -> &'static Path {
    static DIRS: OnceLock<(tempfile::TempDir, PathBuf, PathBuf)> = OnceLock::new();
    let (_, dam, settling) = DIRS.get_or_init(|| {
        let tmp = tempfile::tempdir().unwrap();
        let dam = tmp.path().join("damBreak");
        upstream_dam_break(&dam);
        set_application(&dam, "cfdemSolverVOF");
        let settling = tmp.path().join("settling");
        prepare_settling_small(&settling, &[]);
        (tmp, dam, settling)
    });
    match b {
        Base::DamBreak => dam,
        Base::Settling => settling,
    }
}

/// Names, modification times and contents of the time directories' files (and the
/// names of the time directories themselves).
fn snapshot(case: &Path) -> BTreeMap<String, (Option<SystemTime>, Vec<u8>)> {
    let mut out = BTreeMap::new();
    for e in std::fs::read_dir(case).unwrap().flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        if name.parse::<f64>().is_err() {
            continue;
        }
        out.insert(name.clone(), (None, Vec::new()));
        for f in std::fs::read_dir(e.path()).unwrap().flatten() {
            let meta = f.metadata().unwrap();
            let content = if meta.is_file() {
                std::fs::read(f.path()).unwrap()
            } else {
                Vec::new()
            };
            out.insert(
                format!("{name}/{}", f.file_name().to_string_lossy()),
                (meta.modified().ok(), content),
            );
        }
    }
    out
}

/// The outcome of one corpus case.
struct Outcome {
    code: Option<i32>,
    message: String,
    problems: Vec<String>,
}

fn run_case(bad: &Bad, root: &Path) -> Outcome {
    copy_dir(base(bad.base), root);
    for c in bad.changes {
        match c {
            Replace(file, from, to) => edit(root, file, from, to),
            Remove(p) => {
                let p = root.join(p);
                if p.is_dir() {
                    std::fs::remove_dir_all(p).unwrap()
                } else {
                    std::fs::remove_file(p).unwrap()
                }
            }
            Write(file, text) => std::fs::write(root.join(file), text).unwrap(),
        }
    }
    let case = match bad.base {
        Base::DamBreak => root.to_path_buf(),
        Base::Settling => root.join("CFD"),
    };
    let before = snapshot(&case);
    let mut cmd = match bad.run {
        Run::ReadOnly => {
            let mut c = Command::new("unshare");
            c.args([
                "-rm",
                "sh",
                "-c",
                "mount --bind -o ro \"$0\" \"$0\" && exec \"$1\"",
            ])
            .arg(&case)
            .arg(solver());
            c
        }
        Run::Setup(version) => {
            let bin = root.join("bin");
            std::fs::create_dir_all(&bin).unwrap();
            if let Some(v) = version {
                let fake = bin.join("cargo");
                std::fs::write(&fake, format!("#!/bin/sh\necho 'cargo {v} (fake)'\n")).unwrap();
                use std::os::unix::fs::PermissionsExt;
                std::fs::set_permissions(&fake, std::fs::Permissions::from_mode(0o755)).unwrap();
            }
            let mut c = Command::new("bash");
            c.arg(repo("scripts/setup.sh")).env(
                "PATH",
                format!("{}:/usr/sbin:/usr/bin:/sbin:/bin", bin.display()),
            );
            c
        }
        _ => Command::new(solver()),
    };
    if let Run::Env(k, v) = bad.run {
        cmd.env(k, v);
    }
    let out = cmd
        .current_dir(&case)
        .env("WM_PROJECT_DIR", "/usr/share/openfoam")
        .output()
        .unwrap();
    let marker = match bad.run {
        Run::Setup(_) => "[setup] error:",
        _ => "--> cfdemSolverVOF: error:",
    };
    // the solver reports on stderr, setup.sh logs to stdout
    let stderr = String::from_utf8_lossy(match bad.run {
        Run::Setup(_) => &out.stdout,
        _ => &out.stderr,
    })
    .to_string();
    let mut problems = Vec::new();
    if out.status.success() || out.status.code().is_none() {
        problems.push(format!("exit status {}", out.status));
    }
    for sign in [
        "panicked at",
        "stack backtrace",
        "printStack",
        "sigFpe",
        "sigSegv",
    ] {
        if stderr.contains(sign) {
            problems.push(format!("`{sign}` in the output"));
        }
    }
    if stderr.matches(marker).count() != 1 {
        problems.push("not exactly one error".into());
    }
    if !stderr.contains("fix:") {
        problems.push("no fix".into());
    }
    for e in bad.expect {
        if !stderr.contains(e) {
            problems.push(format!("does not name `{e}`"));
        }
    }
    if snapshot(&case) != before {
        problems.push("a time directory was written or changed".into());
    }
    let message = stderr
        .split(marker)
        .nth(1)
        .and_then(|m| m.lines().map(str::trim).find(|l| !l.is_empty()))
        .unwrap_or("")
        .replace(&format!("{}/", case.display()), "")
        .replace(&format!("{}/", root.display()), "")
        .replace(&case.display().to_string(), "<case>");
    if !problems.is_empty() {
        problems.push(format!("stderr:\n{stderr}"));
    }
    Outcome {
        code: out.status.code(),
        message,
        problems,
    }
}

#[test]
fn every_bad_input_is_refused_clearly() {
    let cases = corpus();
    assert!(cases.len() >= 40, "a corpus of at least 40 cases");
    let tmp = tempfile::tempdir().unwrap();
    let mut table =
        String::from("| # | case | message (first line) | exit |\n| --- | --- | --- | --- |\n");
    let mut failed = Vec::new();
    for (i, bad) in cases.iter().enumerate() {
        let o = run_case(bad, &tmp.path().join(format!("case{i}")));
        println!("{:2} {}: exit {:?}: {}", i + 1, bad.name, o.code, o.message);
        table += &format!(
            "| {} | {} | {} | {} |\n",
            i + 1,
            bad.name,
            o.message.replace('|', "\\|"),
            o.code.map_or("signal".into(), |c| c.to_string())
        );
        if !o.problems.is_empty() {
            failed.push(format!("{}: {}", bad.name, o.problems.join("; ")));
        }
    }
    if let Some(path) = std::env::var_os("CORPUS_TABLE") {
        std::fs::write(path, &table).unwrap();
    }
    assert!(
        failed.is_empty(),
        "{} of {} cases fail:\n{}",
        failed.len(),
        cases.len(),
        failed.join("\n\n")
    );
}

/// Run a copy of the dam break to 0.003 s after `prepare`; returns its alpha.water at
/// 0.003 (written as ascii).
fn alpha_after_three_steps(dir: &Path, prepare: impl FnOnce(&Path)) -> Vec<u8> {
    copy_dir(base(Base::DamBreak), dir);
    set_entry(&dir.join(CD), "endTime", "0.003");
    set_entry(&dir.join(CD), "writeInterval", "0.003");
    prepare(dir);
    set_entry(&dir.join(CD), "writeFormat", "ascii");
    run_ok(dir, solver().to_str().unwrap(), &[]);
    std::fs::read(dir.join("0.003/alpha.water")).unwrap()
}

/// Binary and compressed (gzip) fields and mesh are read as OpenFOAM reads them: the run
/// is the ascii run.
#[test]
fn binary_and_compressed_fields_work() {
    let tmp = tempfile::tempdir().unwrap();
    let ascii = alpha_after_three_steps(&tmp.path().join("ascii"), |_| {});
    let binary = alpha_after_three_steps(&tmp.path().join("binary"), |d| {
        set_entry(&d.join(CD), "writeFormat", "binary");
        run_ok(d, "foamFormatConvert", &[]);
        let head = std::fs::read(d.join("0/alpha.water")).unwrap();
        assert!(String::from_utf8_lossy(&head).contains("format      binary"));
    });
    assert!(ascii == binary, "binary fields give the ascii run");
    let gzip = alpha_after_three_steps(&tmp.path().join("gzip"), |d| {
        for f in [
            "0/U",
            "0/alpha.water",
            "0/p_rgh",
            "constant/polyMesh/points",
        ] {
            let st = Command::new("gzip").arg(d.join(f)).status().unwrap();
            assert!(st.success());
        }
    });
    assert!(ascii == gzip, "compressed fields give the ascii run");
}
