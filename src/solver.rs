//! The cfdemSolverVOF time loop (interFoam.C's structure): Courant numbers and time step,
//! then per PIMPLE corrector the Rust VOF, the mixture update and OpenFOAM's momentum and
//! pressure; fields written by OpenFOAM at the write times. A single-phase case
//! ([`Case::single_phase`]) has no VOF: no alpha field, no interface Courant number, no
//! VOF step (the timers' VOF phase stays 0).

use crate::coupling::cycle::Coupling;
use crate::coupling::properties::CouplingProperties;
use crate::coupling::timers::{Phase, Timers};
use crate::courant::{
    courant_numbers, print_courant, set_delta_t, set_initial_delta_t, TimeControls,
};
use crate::error::Result;
use crate::foam::{self, Case};
use crate::input;
use crate::parallel_run;
pub use crate::parallel_run::rank_label;
use crate::probes::SurfaceElevation;
use crate::progress::progress_bar;
use crate::vof::{AlphaEqn, Porosity};

/// Versions printed at start-up.
pub fn banner() -> String {
    format!(
        "cfdemSolverVOF {} (Rust three-phase VOF)\n  OpenFOAM: {} (Debian package openfoam {})\n  LIGGGHTS: built against Debian libliggghts-dev {}; loaded for coupled cases (constant/couplingProperties)",
        env!("CARGO_PKG_VERSION"),
        foam::version().unwrap_or_else(|e| format!("not loadable: {e}")),
        env!("CFDEM_OPENFOAM_DEB"),
        env!("CFDEM_LIGGGHTS_DEB"),
    )
}

/// `cfdemSolverVOF check [-case DIR]`: the preflight check of a coupled case alone (the
/// table a coupled run prints before its first step); nothing is written. `Ok(false)` when
/// the check refuses the case.
pub fn check(args: &[String]) -> Result<bool> {
    let mut case = Case::open(args)?;
    let Some(mut props) = CouplingProperties::read(&mut case)? else {
        println!("No constant/couplingProperties: a pure VOF case, no coupling to check.");
        return Ok(true);
    };
    let topo = crate::coupling::cycle::topology(case.mesh());
    let scene = crate::coupling::preflight::scene(&mut case, &props)?;
    let (log, report) = crate::coupling::auto::choose_and_assess(
        &scene,
        &mut props,
        &topo,
        &crate::coupling::cycle::FoamLocator(&case),
        crate::coupling::cycle::is_3d(case.mesh()),
    );
    for line in log {
        println!("{line}");
    }
    print!("{}", report.text());
    match report.refusal() {
        Some(e) => {
            println!("\nrefused:\n    {}", e.to_string().replace('\n', "\n    "));
            Ok(false)
        }
        None => Ok(true),
    }
}

/// alpha1 of cells and boundary faces read into `cells` and `faces` for the interface
/// Courant number; `None` without VOF (a single-phase case: nothing is read).
fn interface_alpha<'a>(
    case: &mut Case,
    with_vof: bool,
    cells: &'a mut [f64],
    faces: &mut [f64],
) -> Result<Option<&'a [f64]>> {
    if !with_vof {
        return Ok(None);
    }
    case.alpha1_all(cells, faces)?;
    Ok(Some(cells))
}

/// Run the solver on the case named by OpenFOAM-style arguments (`args[0]` = program name).
pub fn run(args: &[String]) -> Result<()> {
    parallel_run::quiet_other_ranks(args);
    println!("{}\n", banner());
    parallel_run::check_serial_only(args)?;
    input::check_dictionaries(args)?;
    if !input::info_only(args) {
        if let Some(root) = parallel_run::time_root(args) {
            crate::restart::pass_over_incomplete(&root)?;
        }
    }
    let mut case = Case::open(args)?;
    parallel_run::quiet_other_ranks_now();
    let start_time = case.time_name();
    input::check_fields(&mut case, &start_time)?;
    input::check_writable(std::path::Path::new(&case.path()))?;
    let mut vof = if case.single_phase() {
        println!("Single-phase case: no VOF (no alpha field, no interface)\n");
        None
    } else {
        Some(AlphaEqn::new(&mut case)?)
    };
    let mut tc = TimeControls::read(&case)?;
    let mut timers = Timers::default();
    // A case with constant/couplingProperties is coupled with LIGGGHTS; otherwise pure VOF
    // (LIGGGHTS is not loaded).
    let mut coupling = match CouplingProperties::read(&mut case)? {
        Some(props) => Some(Coupling::new(&mut case, props, &start_time)?),
        None => None,
    };
    // system/surfaceElevation: free-surface elevation probes and volumes, every step.
    let mut elevation = SurfaceElevation::new(&mut case)?;
    let mesh = case.mesh().clone();
    let eps: Vec<f64> = case.voidfraction_mut().to_vec();

    let mut phi = vec![0.0; mesh.n_faces];
    let mut alpha = vec![0.0; mesh.n_cells];
    let mut alpha_b = vec![0.0; mesh.n_faces];
    let mut work = Vec::new();

    // CourantNo.H + setInitialDeltaT.H
    case.phi_all_faces(&mut phi)?;
    let interface = interface_alpha(&mut case, vof.is_some(), &mut alpha, &mut alpha_b)?;
    let t0 = case.time()?;
    let co = courant_numbers(&mesh, &phi, interface, t0.delta_t, &mut work)?;
    print_courant(&co, false);
    set_initial_delta_t(&mut case, &tc, co.max)?;

    println!("\nStarting time loop\n");
    let bar = progress_bar(t0.value, t0.end_time);
    while case.run()? {
        tc = TimeControls::read(&case).unwrap_or(tc);
        case.phi_all_faces(&mut phi)?;
        let interface = interface_alpha(&mut case, vof.is_some(), &mut alpha, &mut alpha_b)?;
        let dt = case.time()?.delta_t;
        let co = courant_numbers(&mesh, &phi, interface, dt, &mut work)?;
        print_courant(&co, vof.is_some());
        set_delta_t(&mut case, &tc, &co)?;

        case.increment_time()?;
        println!("Time = {}\n", case.time_name());
        if let Some(c) = coupling.as_mut() {
            c.evolve(&mut case, &mut timers)?;
        }

        while case.pimple_loop()? {
            let porosity = match &coupling {
                Some(c) => c.porosity(),
                None => Porosity {
                    old: &eps,
                    new: &eps,
                },
            };
            if let Some(vof) = vof.as_mut() {
                timers.time(Phase::Vof, || vof.solve(&mut case, porosity))?;
            }
            timers.time(Phase::Piso, || {
                case.mixture_correct()?;
                case.momentum_pressure()
            })?;
        }

        timers.time(Phase::Output, || -> Result<()> {
            // A write time is written inside the window of crate::restart (kill -9 safety).
            let write_dir = case
                .time()?
                .write_time
                .then(|| std::path::PathBuf::from(case.path()).join(case.time_name()));
            if let Some(dir) = &write_dir {
                crate::restart::begin_write(dir)?;
            }
            case.write()?;
            if let Some(c) = coupling.as_mut() {
                c.write_track(&case, &start_time)?;
                if let Some(dir) = &write_dir {
                    c.write_vtk(&case)?;
                    c.write_restart(dir, &case.time_name())?;
                }
            }
            if let Some(dir) = &write_dir {
                crate::restart::end_write(dir)?;
            }
            if let Some(probe) = elevation.as_mut() {
                match &coupling {
                    Some(c) => probe.sample(&mut case, c.porosity().new, c.n_particles())?,
                    None => probe.sample(&mut case, &eps, 0)?,
                }
            }
            Ok(())
        })?;
        case.print_execution_time()?;
        if let Some(pb) = &bar {
            let t = case.time()?;
            let frac = ((t.value - t0.value) / (t0.end_time - t0.value)).clamp(0.0, 1.0);
            pb.set_position((frac * 1000.0) as u64);
            pb.set_message(format!("Time = {}", case.time_name()));
        }
    }
    if let Some(pb) = bar {
        pb.finish_and_clear();
    }
    println!("{}", timers.report());
    let dir = std::path::PathBuf::from(case.path())
        .join("postProcessing/timers")
        .join(&start_time);
    timers
        .write(&dir)
        .map_err(|e| crate::error::Error::Usage(format!("cannot write {}: {e}", dir.display())))?;
    println!("End\n");
    foam::flush();
    Ok(())
}
