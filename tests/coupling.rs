//! Coupled runs with LIGGGHTS on a small settling case (tests/cases/settlingSmall: a
//! 0.01 x 0.01 x 0.06 m water column, 2 mm cells, one 0.5 mm grain of 1500 kg/m3, SR = 4,
//! Di Felice drag A + pressure gradient, centre porosity): terminal velocity against the
//! drag law, liquid volume while the grain crosses the free surface, and bad input.

mod common;

use std::path::Path;

use cfdem_vof::coupling::forces::settling::{terminal_velocity, SettlingCase};
use cfdem_vof::coupling::forces::{new_model, ForceProps};
use cfdem_vof::coupling::vtk::{read_vtp, PvdIndex};
use cfdem_vof::post::case::Case;
use cfdem_vof::post::foamfile::read_field;
use common::*;

/// Coupled runs start LIGGGHTS and OpenMPI; they are run one at a time.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

/// Columns of the particle track by header name.
fn track(cfd: &Path) -> Vec<std::collections::HashMap<String, f64>> {
    let (names, rows) = table(&cfd.join("postProcessing/particles/0/particleTrack.dat"));
    rows.into_iter()
        .map(|r| names.iter().cloned().zip(r).collect())
        .collect()
}

/// Mean of vz, eps and Ufz over the last `frac` of the track.
fn terminal(rows: &[std::collections::HashMap<String, f64>], frac: f64) -> (f64, f64, f64) {
    let n0 = ((1.0 - frac) * rows.len() as f64) as usize;
    let w = &rows[n0..];
    let mean = |k: &str| w.iter().map(|r| r[k]).sum::<f64>() / w.len() as f64;
    (-mean("vz"), mean("eps"), mean("Ufz"))
}

fn di_felice_terminal(eps: f64) -> f64 {
    let drag = new_model("DiFeliceDrag", &ForceProps::default()).unwrap();
    // transportProperties of the case: water rho 1000, nu 1e-6
    let case = SettlingCase {
        rho_p: 1500.0,
        rho_f: 1000.0,
        mu_f: 1e-3,
        d: 0.0005,
        g: 9.81,
        eps,
    };
    terminal_velocity(drag.as_ref(), &case)
}

/// One-way coupling (momCoupleModel off): the fluid stays at rest, so the grain must reach
/// the terminal velocity of the Di Felice law at its local eps_f within 1 % (the run of
/// 0.05 s is 5 relaxation times v_t/g'; the DEM integrates the same law exactly).
#[test]
fn settling_one_way_matches_drag_law() {
    let (v, eps, uf, reference) = settle(&[(
        "CFD/constant/couplingProperties",
        "momCoupleModel      implicit;",
        "momCoupleModel      off;",
    )]);
    println!("one-way: v_t = {v:.6} m/s, drag law at eps {eps:.5}: {reference:.6} m/s, fluid {uf:.2e} m/s");
    assert!(((v - reference) / reference).abs() <= 0.01);
}

/// Run the settling case with `edits`: (terminal velocity, mean eps_f, mean fluid velocity at
/// the grain over the last 20 % of the track, drag-law terminal velocity at that eps_f).
fn settle(edits: &[(&str, &str, &str)]) -> (f64, f64, f64, f64) {
    let _serial = serial();
    let tmp = tempfile::tempdir().unwrap();
    let cfd = prepare_settling_small(tmp.path(), edits);
    run_ok(&cfd, solver().to_str().unwrap(), &[]);
    let (v, eps, uf) = terminal(&track(&cfd), 0.2);
    (v, eps, uf, di_felice_terminal(eps))
}

/// Two-way coupling: the grain drags fluid along, which raises its settling velocity; within
/// 5 % of the drag law at eps_f (u_f = 0).
#[test]
fn settling_two_way_within_five_percent() {
    let (v, eps, uf, reference) = settle(&[]);
    println!(
        "two-way: v_t = {v:.6} m/s, drag law at eps {eps:.5}: {reference:.6} m/s ({:+.2} %), fluid at the grain {uf:.3e} m/s",
        100.0 * (v - reference) / reference
    );
    assert!(((v - reference) / reference).abs() <= 0.05);
}

/// Particle output for ParaView: VTK/particles.pvd lists the write times 0.01 ... 0.05,
/// each VTK/particles/particles_<timeIndex>.vtp holds the one grain at its tracked position
/// with all the point data; a run restarted from 0.03 keeps the entries up to 0.03 and
/// replaces the later ones.
#[test]
fn vtk_particle_series_at_write_times() {
    let _serial = serial();
    let tmp = tempfile::tempdir().unwrap();
    let cfd = prepare_settling_small(tmp.path(), &[]);
    run_ok(&cfd, solver().to_str().unwrap(), &[]);
    let rows = track(&cfd);
    let index = PvdIndex::open(cfd.join("VTK/particles.pvd")).unwrap();
    let times: Vec<&str> = index
        .entries()
        .iter()
        .map(|e| e.timestep.as_str())
        .collect();
    assert_eq!(times, ["0.01", "0.02", "0.03", "0.04", "0.05"]);
    for (k, e) in index.entries().iter().enumerate() {
        // deltaT 0.0002: write time k*0.01 is time index 50 k
        assert_eq!(e.file, format!("particles/particles_{}.vtp", 50 * (k + 1)));
        let d = read_vtp(&cfd.join("VTK").join(&e.file)).unwrap();
        assert_eq!(d.number_of_points, 1, "{}", e.file);
        let row = rows
            .iter()
            .find(|r| (r["time"] - e.time).abs() < 1e-7)
            .unwrap_or_else(|| panic!("track row at {}", e.timestep));
        for (c, key) in ["x", "y", "z"].iter().enumerate() {
            assert!(
                (d.points.values[c] - row[*key]).abs() <= 1e-10,
                "{}: {key} {} vs track {}",
                e.timestep,
                d.points.values[c],
                row[*key]
            );
        }
        for (name, comps, keys) in [
            ("id", 1, &["id"][..]),
            ("velocity", 3, &["vx", "vy", "vz"][..]),
            ("fluidForce", 3, &["Fx", "Fy", "Fz"][..]),
            ("voidfraction", 1, &["eps"][..]),
        ] {
            let a = &d.point_data[name];
            assert_eq!(a.components, comps, "{name}");
            for (c, key) in keys.iter().enumerate() {
                let (got, want) = (a.values[c], row[*key]);
                assert!(
                    (got - want).abs() <= 1e-8 * want.abs().max(1e-12),
                    "{}: {name} {got} vs track {key} {want}",
                    e.timestep
                );
            }
        }
        assert_eq!(d.point_data["radius"].values, [0.00025]);
    }
    println!(
        "VTK: {} frames, last at z = {}",
        index.entries().len(),
        read_vtp(&cfd.join("VTK/particles/particles_250.vtp"))
            .unwrap()
            .points
            .values[2]
    );

    // Restart from 0.03 to 0.04.
    let control = cfd.join("system/controlDict");
    let text = std::fs::read_to_string(&control).unwrap();
    let text = text
        .replacen("startTime       0;", "startTime       0.03;", 1)
        .replacen("endTime         0.05;", "endTime         0.04;", 1);
    std::fs::write(&control, text).unwrap();
    let before = std::fs::read(cfd.join("VTK/particles/particles_100.vtp")).unwrap();
    run_ok(&cfd, solver().to_str().unwrap(), &[]);
    let index = PvdIndex::open(cfd.join("VTK/particles.pvd")).unwrap();
    let times: Vec<&str> = index
        .entries()
        .iter()
        .map(|e| e.timestep.as_str())
        .collect();
    assert_eq!(times, ["0.01", "0.02", "0.03", "0.04"], "restart from 0.03");
    let files: Vec<&str> = index.entries().iter().map(|e| e.file.as_str()).collect();
    assert_eq!(
        files[3], "particles/particles_200.vtp",
        "time index continued"
    );
    assert_eq!(
        std::fs::read(cfd.join("VTK/particles/particles_100.vtp")).unwrap(),
        before,
        "earlier frames untouched"
    );
    let leftovers: Vec<String> = std::fs::read_dir(cfd.join("VTK/particles"))
        .unwrap()
        .chain(std::fs::read_dir(cfd.join("VTK")).unwrap())
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.contains(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

/// The grain falls from air through the free surface of a closed box: the liquid volume
/// sum(eps_f alpha V) stays constant to 1e-8 relative and 0 <= alpha <= 1 (within 1e-6).
#[test]
fn liquid_volume_constant_while_grain_crosses_surface() {
    let _serial = serial();
    let tmp = tempfile::tempdir().unwrap();
    let cfd = prepare_settling_small(
        tmp.path(),
        &[
            ("CFD/system/setFieldsDict", "(1 1 1)", "(1 1 0.04)"),
            (
                "CFD/system/controlDict",
                "writeInterval   0.01;",
                "writeInterval   0.0025;",
            ),
            (
                "CFD/system/controlDict",
                "endTime         0.05;",
                "endTime         0.06;",
            ),
        ],
    );
    run_ok(&cfd, solver().to_str().unwrap(), &[]);
    write_cell_geometry(&cfd);
    let case = Case::open(&cfd).unwrap();
    let g = case.geometry().unwrap();
    let n = g.len();
    let rows = track(&cfd);
    let z_min = rows.iter().map(|r| r["z"]).fold(f64::INFINITY, f64::min);
    assert!(
        z_min < 0.039,
        "the grain went below the surface at 0.04 m by two diameters (lowest z {z_min})"
    );
    let mut v0 = None;
    let mut worst: f64 = 0.0;
    let mut bounds: f64 = 0.0;
    for t in case.times().unwrap() {
        let alpha = case.scalar_field(&t, "alpha.water", n).unwrap();
        // 0/ has no voidfraction (eps_f = 1 where absent); every later write time must.
        let eps = if t.value == 0.0 {
            vec![1.0; n]
        } else {
            read_field(&case.field_path(&t, "voidfraction"))
                .unwrap()
                .into_scalars(n)
                .unwrap()
        };
        let vol: f64 = (0..n).map(|i| eps[i] * alpha[i] * g.volumes[i]).sum();
        let v0 = *v0.get_or_insert(vol);
        worst = worst.max(((vol - v0) / v0).abs());
        for a in alpha {
            bounds = bounds.max(-a).max(a - 1.0);
        }
    }
    println!("liquid volume: worst relative change {worst:.3e}; alpha excursion out of [0, 1] {bounds:.3e}");
    assert!(worst <= 1e-8);
    assert!(bounds <= 1e-6);
}

fn replace(dir: &Path, file: &str, from: &str, to: &str) {
    let p = dir.join(file);
    let text = std::fs::read_to_string(&p).unwrap();
    assert!(text.contains(from));
    std::fs::write(&p, text.replacen(from, to, 1)).unwrap();
}

#[test]
fn missing_liggghts_script() {
    let _serial = serial();
    check_bad_coupled(
        |d| std::fs::remove_file(d.join("DEM/in.liggghts_run")).unwrap(),
        &["in.liggghts_run", "liggghtsScript"],
    );
}

#[test]
fn script_without_coupling_fixes() {
    let _serial = serial();
    check_bad_coupled(
        |d| {
            replace(
                d,
                "DEM/in.liggghts_run",
                "fix cfd2 all couple/cfd/force",
                "",
            )
        },
        &["in.liggghts_run", "couple/cfd/force"],
    );
}

#[test]
fn inconsistent_time_steps() {
    let _serial = serial();
    check_bad_coupled(
        |d| {
            replace(
                d,
                "DEM/in.liggghts_run",
                "timestep        2e-6",
                "timestep        1e-6",
            )
        },
        &["system/controlDict", "deltaT", "couplingInterval"],
    );
}

#[test]
fn particle_starting_outside_the_mesh() {
    let _serial = serial();
    check_bad_coupled(
        |d| {
            // the DEM box reaches above the CFD mesh (0.06 m); the grain starts there
            replace(
                d,
                "DEM/in.liggghts_run",
                "0 0.01 0 0.01 0 0.06",
                "0 0.01 0 0.01 0 0.08",
            );
            replace(
                d,
                "DEM/in.liggghts_run",
                "single 0.005 0.005 0.045",
                "single 0.005 0.005 0.07",
            )
        },
        &["outside the CFD mesh"],
    );
}

#[test]
fn unknown_model() {
    let _serial = serial();
    check_bad_coupled(
        |d| {
            replace(
                d,
                "CFD/constant/couplingProperties",
                "voidFractionModel   centre;",
                "voidFractionModel   middle;",
            )
        },
        &[
            "couplingProperties",
            "voidFractionModel",
            "middle",
            "porousSphere",
        ],
    );
}

#[test]
fn gidaspow_drag_factor_must_be_positive() {
    let _serial = serial();
    check_bad_coupled(
        |d| {
            replace(
                d,
                "CFD/constant/couplingProperties",
                "forceModels         (DiFeliceDrag gradPForce);",
                "forceModels         (GidaspowDrag gradPForce);\nGidaspowDragProps { phi -1; }",
            )
        },
        &["couplingProperties", "GidaspowDragProps/phi", "> 0"],
    );
}

/// The undisturbed-velocity correction cannot apply to a drag law written for the averaged
/// velocity of a suspension (Ergun-based).
#[test]
fn undisturbed_velocity_refuses_an_averaged_velocity_drag_law() {
    let _serial = serial();
    check_bad_coupled(
        |d| {
            replace(
                d,
                "CFD/constant/couplingProperties",
                "forceModels         (DiFeliceDrag gradPForce);",
                "forceModels         (GidaspowDrag gradPForce);\nfluidVelocityModel undisturbed;",
            )
        },
        &[
            "couplingProperties",
            "fluidVelocityModel",
            "GidaspowDrag",
            "cellAverage",
        ],
    );
}

#[test]
fn liggghts_script_error_names_the_line() {
    let _serial = serial();
    check_bad_coupled(
        |d| {
            replace(
                d,
                "DEM/in.liggghts_run",
                "fix integr all nve/sphere",
                "fix integr all nve/spheer",
            )
        },
        &["in.liggghts_run", "line", "nve/spheer"],
    );
}

/// A grain that leaves the CFD mesh (the DEM box reaches below the CFD floor) is counted,
/// reported and removed from LIGGGHTS, and the run goes on; with `lostParticles stop` the
/// run stops with an error instead.
#[test]
fn lost_particles_are_removed_or_stop_the_run() {
    let _serial = serial();
    let edits: &[(&str, &str, &str)] = &[
        (
            "DEM/in.liggghts_run",
            "0 0.01 0 0.01 0 0.06 units box",
            "0 0.01 0 0.01 -0.02 0.06 units box",
        ),
        ("DEM/in.liggghts_run", "zplane 0.0", "zplane -0.02"),
        (
            "DEM/in.liggghts_run",
            "single 0.005 0.005 0.045",
            "single 0.005 0.005 0.0015",
        ),
        (
            "CFD/system/controlDict",
            "endTime         0.05;",
            "endTime         0.1;",
        ),
    ];
    let tmp = tempfile::tempdir().unwrap();
    let cfd = prepare_settling_small(&tmp.path().join("remove"), edits);
    let out = run_in(&cfd, &solver(), &[]);
    let log = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        log.contains("Particles: 1 left the mesh and were removed"),
        "reported"
    );
    assert!(log.contains("End"), "the run went on to its end time");

    let cfd = prepare_settling_small(&tmp.path().join("stop"), edits);
    let props = cfd.join("constant/couplingProperties");
    let text = std::fs::read_to_string(&props).unwrap();
    std::fs::write(&props, text + "lostParticles stop;\n").unwrap();
    let out = run_in(&cfd, &solver(), &[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr.contains("left the mesh") && stderr.contains("lostParticles"),
        "{stderr}"
    );
}

/// The optional init script (CFDEM's in.liggghts_init) runs to its end before the coupled
/// run: here it lets the grain fall for 1000 DEM steps and writes a restart file that the
/// run script reads.
#[test]
fn init_script_runs_before_the_coupled_run() {
    let _serial = serial();
    let tmp = tempfile::tempdir().unwrap();
    let cfd = prepare_settling_small(tmp.path(), &[]);
    let dem = tmp.path().join("DEM");
    let run = std::fs::read_to_string(dem.join("in.liggghts_run")).unwrap();
    let init = run
        .replace("fix cfd all couple/cfd couple_every 100 mpi\n", "")
        .replace("fix cfd2 all couple/cfd/force\n", "")
        + "run 1000\nwrite_restart ../DEM/restart.liggghts\n";
    std::fs::write(dem.join("in.liggghts_init"), init).unwrap();
    let setup = [
        "region",
        "create_box",
        "create_atoms",
        "set ",
        "atom_style",
        "atom_modify",
        "boundary",
        "units",
        "newton",
        "communicate",
    ];
    let body: Vec<&str> = run
        .lines()
        .filter(|l| !setup.iter().any(|s| l.starts_with(s)))
        .collect();
    let restart =
        "units si\natom_style granular\natom_modify map array\nboundary f f f\nnewton off\n\
                   communicate single vel yes\nread_restart ../DEM/restart.liggghts\n";
    std::fs::write(
        dem.join("in.liggghts_run"),
        format!("{restart}{}\n", body.join("\n")),
    )
    .unwrap();
    let props = cfd.join("constant/couplingProperties");
    let text = std::fs::read_to_string(&props).unwrap();
    std::fs::write(
        &props,
        text + "liggghtsInitScript \"../DEM/in.liggghts_init\";\n",
    )
    .unwrap();
    run_ok(&cfd, solver().to_str().unwrap(), &[]);
    let rows = track(&cfd);
    // free fall for 1000 x 2e-6 s before the coupled run: z0 - g t^2/2 = 0.045 - 1.96e-5 m
    let z0 = rows[0]["z"];
    println!("first coupled step: z = {z0}");
    assert!(
        z0 < 0.045 - 1.5e-5 && z0 > 0.045 - 3e-5,
        "the init run moved the grain: z = {z0}"
    );
}
