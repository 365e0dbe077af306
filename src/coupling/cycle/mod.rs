//! The coupling cycle of one CFD step (model.md, paper Fig. 4): LIGGGHTS runs
//! couplingInterval DEM steps -> particle positions, velocities and radii -> cells ->
//! porosity eps_f -> fluid state at the particles -> forces -> momentum exchange fields of
//! the fluid and the particles' dragforce. The VOF and PISO of the step then use eps_f.

use std::collections::HashMap;
use std::path::PathBuf;

use super::dem::{
    check_conventions, check_script, couple_every_line, preflight, restart_script, run_init,
    without_trailing_run, Dem, ParticleData, RESTART_FILE,
};
use super::fluid_velocity::{Kernel, Sample};
use super::forces::{CellForceDensities, FluidAtParticle, ParticleForce, ParticleState};
use super::health::ParticleHealth;
use super::locate::{locate_particles, MeshWalk, WalkLocator};
use super::properties::{CouplingProperties, LostParticles, MomCouple, FILE};
use super::smoothing::{smoothen_exchange, smoothen_void_fraction, DiffusionMesh};
use super::timers::{Phase, Spent, Stamp, Timers};
use super::track::{ParticleTrack, TrackSelection};
use super::void_fraction::{Mapping, MeshTopology, Particle, SpreadMapper};
use super::vtk::PvdIndex;
use crate::error::{Error, Result};
use crate::foam::Case;
use crate::vof::Porosity;

mod mesh;
mod momentum_exchange;
mod output;
mod restart;
mod sub_steps;
mod time_step;

pub use mesh::{extent_along, is_3d, topology, FoamLocator};
pub use momentum_exchange::momentum_exchange;
use restart::RESTART_LOSSES;
use sub_steps::{check_write_schedule, SubSteps};
use time_step::coupling_steps;

/// The coupling state of a run.
pub struct Coupling {
    props: CouplingProperties,
    dem: Dem,
    topo: MeshTopology,
    /// The walking locate over the mesh.
    walk: MeshWalk,
    mapping: Mapping,
    /// The mapping across subdomains (a parallel run with a model that spreads particles).
    spread: Option<SpreadMapper>,
    particles: ParticleData,
    located: Vec<Particle>,
    /// Per particle: some rank holds its centre (in a serial run: it is in the mesh).
    found: Vec<bool>,
    last_cell: HashMap<i32, usize>,
    eps_mapped: Vec<f64>,
    eps_old: Vec<f64>,
    eps_new: Vec<f64>,
    mu: Vec<f64>,
    grad_p: Vec<[f64; 3]>,
    cell_forces: CellForceDensities,
    forces: Vec<ParticleForce>,
    total_force: Vec<[f64; 3]>,
    particle_fluid: Vec<FluidAtParticle>,
    /// Per particle: the self-induced disturbance added to the cell velocity
    /// (fluidVelocityModel; zero for cellAverage).
    self_velocity: Vec<[f64; 3]>,
    /// Particle velocities shifted by minus their self-induced disturbance: the velocity the
    /// fluid's implicit exchange term is taken against.
    exchange_velocity: Vec<[f64; 3]>,
    /// Particles whose disturbance correction was limited, over the run.
    limited_total: usize,
    /// Per particle id: the slip u_f - u_p of the previous coupling step (kept only when a
    /// force model uses the slip rate, virtualMassForce).
    slip_history: HashMap<i32, [f64; 3]>,
    track: ParticleTrack,
    lost_total: usize,
    /// Speed bound, non-finite values and particles dropped by LIGGGHTS.
    health: ParticleHealth,
    /// The script can insert particles during the run.
    has_insertion: bool,
    /// DEM steps are skipped: no particles and none to come (LIGGGHTS stops on a run
    /// without particles).
    dem_idle: bool,
    /// Start time of the run (a restart keeps the VTK index entries up to it).
    start_time: f64,
    /// VTK/particles.pvd, opened at the first write.
    vtk_index: Option<PvdIndex>,
    /// The mesh graph of the smoothing model (empty with `smoothingModel off`).
    diffusion: DiffusionMesh,
    smoothing_work: Vec<f64>,
    /// Wall and CPU time of the smoothing in this step's coupling.
    smoothing_time: Spent,
    /// CFD steps per coupling and the fields blended over them (CFDEM's sub time steps).
    sub: SubSteps,
}

impl Coupling {
    /// Set up the coupling of a case with constant/couplingProperties: check the DEM
    /// script and the time steps, start LIGGGHTS, map the initial particles. Nothing is
    /// written to the case's time directories. A start time with a LIGGGHTS restart file
    /// (written by [`Coupling::write_restart`]) continues from its particles (see
    /// [`restart_script`]) with the fluid forces of that time.
    pub fn new(
        case: &mut Case,
        mut props: CouplingProperties,
        start_time: &str,
    ) -> Result<Coupling> {
        let track = ParticleTrack::new(TrackSelection::read(case)?);
        let case_dir = PathBuf::from(case.path());
        let script = super::exchange::case_root(case).join(&props.liggghts_script);
        let info = check_script(&script)?;
        check_conventions(&script, crate::foam::parallel::n_ranks() as usize)?;
        let start_dir = case_dir.join(start_time);
        let restart =
            super::exchange::master_dir(case).join(format!("{start_time}/{RESTART_FILE}"));
        let run_script = if restart.is_file() {
            let out = case_dir.join("log.liggghts.restart.in");
            let changed = restart_script(&script, &restart, &out)?;
            println!(
                "LIGGGHTS: restart from {}: the run script without its particle creation ({}):",
                restart.display(),
                out.display()
            );
            for c in changed {
                println!("    {c}");
            }
            println!("{RESTART_LOSSES}");
            out
        } else {
            if case.restored() {
                println!(
                    "LIGGGHTS: no {RESTART_FILE} in {start_time}: the particles are created again by the script"
                );
            }
            without_trailing_run(&script, &case_dir.join("log.liggghts.run.in"))?
        };
        let restarted = restart.is_file();
        if let Some(n) = info.couple_every {
            couple_every_line(&script, n, info.mpi, props.coupling_interval)?;
        }
        let t = case.time()?;
        let adjust = case
            .control_dict_entry("adjustTimeStep")?
            .and_then(|v| crate::dict::parse_switch(&v));
        if adjust == Some(true) {
            return Err(Error::input(
                "system/controlDict",
                "adjustTimeStep",
                "a coupled run needs a fixed CFD time step (couplingInterval DEM steps)",
                "set `adjustTimeStep no;`",
            ));
        }
        let screen = case_dir.join("log.liggghts");
        if let Some(init) = props.liggghts_init_script.as_ref().filter(|_| !restarted) {
            let init = case_dir.join(init);
            println!("LIGGGHTS: running the init script {}", init.display());
            run_init(&init, &case_dir.join("log.liggghts_init"))?;
        }
        let topo = topology(case.mesh());
        let walk = MeshWalk::new(case)?;
        if props.void_fraction.name() == "overlap" && topo.boxes.is_none() {
            return Err(Error::input(
                "constant/couplingProperties",
                "voidFractionModel",
                "overlap needs a mesh of axis-aligned boxes (blockMesh hexahedra, graded or \
                 not), and this mesh has other cells",
                "select voidFractionModel divided or kernel",
            ));
        }
        let scene = super::preflight::scene(case, &props)?;
        let (log, report) = super::auto::choose_and_assess(
            &scene,
            &mut props,
            &topo,
            &FoamLocator(case),
            is_3d(case.mesh()),
        );
        for line in log {
            println!("{line}");
        }
        super::exchange::refuse_unsupported(&props)?;
        let spread = super::exchange::spread_mapper(&props, case.mesh(), &topo)?;
        print!("{}", report.text());
        if let Some(e) = report.refusal() {
            if props.refuse {
                return Err(e);
            }
            println!(
                "preflightCheck warn: running although refused:\n    {}",
                e.to_string().replace('\n', "\n    ")
            );
        }
        preflight(&run_script, &screen)?;
        let dem = Dem::open(&run_script, &screen, info.implicit_drag)?;
        let dem_dt = dem.timestep()?;
        let n_sub = coupling_steps(t.delta_t, props.coupling_interval, dem_dt)?;
        check_write_schedule(case, n_sub, t.value, t.delta_t)?;
        if n_sub > 1 {
            println!(
                "Coupling: {n_sub} CFD steps per coupling (couplingInterval {} x DEM timestep {} s = {n_sub} x deltaT {} s), as CFDEMcoupling runs them: LIGGGHTS and the forces at the first step of each, eps_f, Ksl, Us and f blended in time between two couplings",
                props.coupling_interval,
                crate::dict::fmt_g(dem_dt),
                crate::dict::fmt_g(t.delta_t)
            );
        }
        println!(
            "LIGGGHTS: {} (screen output in {})",
            dem.version(),
            screen.display()
        );

        let mesh = case.mesh();
        if props.fluid_velocity.corrects() {
            if let Some(p) = mesh.patches.iter().find(|p| p.kind == "empty") {
                return Err(Error::input(
                    FILE,
                    "fluidVelocityModel",
                    format!(
                        "`{}` estimates a particle's disturbance as in 3D Stokes flow, but the \
                         mesh is 2D (patch `{}` is empty), where a point force's disturbance grows \
                         without bound",
                        props.fluid_velocity.name(),
                        p.name
                    ),
                    "use `fluidVelocityModel cellAverage;` on 2D meshes, or a 3D mesh",
                ));
            }
        }
        let g = crate::probes::surface_elevation::gravity(case)?;
        let health = ParticleHealth::new(g, extent_along(mesh, g));
        let n = mesh.n_cells;
        let diffusion = if props.smoothing.is_active() {
            DiffusionMesh::from_mesh(mesh)
        } else {
            DiffusionMesh::default()
        };
        let mut c = Coupling {
            props,
            dem,
            topo,
            walk,
            mapping: Mapping::new(),
            spread,
            particles: ParticleData::default(),
            located: Vec::new(),
            found: Vec::new(),
            last_cell: HashMap::new(),
            eps_mapped: vec![1.0; n],
            eps_old: vec![1.0; n],
            eps_new: vec![1.0; n],
            mu: vec![0.0; n],
            grad_p: vec![[0.0; 3]; n],
            cell_forces: CellForceDensities::default(),
            forces: Vec::new(),
            total_force: Vec::new(),
            particle_fluid: Vec::new(),
            self_velocity: Vec::new(),
            exchange_velocity: Vec::new(),
            limited_total: 0,
            slip_history: HashMap::new(),
            track,
            lost_total: 0,
            health,
            has_insertion: info.has_insertion,
            dem_idle: false,
            start_time: t.value,
            vtk_index: None,
            diffusion,
            smoothing_work: Vec::new(),
            smoothing_time: Spent::default(),
            sub: SubSteps::new(1, &[]),
        };
        // Initial particles: sound, and all inside the mesh.
        c.dem.particles(&mut c.particles)?;
        super::dem::check_particles(&c.particles, &script)?;
        c.locate(case)?;
        if let Some(i) = super::exchange::first_unlocated(&mut c.located, &c.particles.id)? {
            return Err(Error::input(
                &script.display().to_string(),
                "create_atoms / insertion",
                format!(
                    "particle {} starts at ({}, {}, {}), outside the CFD mesh",
                    c.particles.id[i],
                    c.particles.x[i][0],
                    c.particles.x[i][1],
                    c.particles.x[i][2]
                ),
                "place the particles inside the fluid domain",
            ));
        }
        c.found = vec![true; c.located.len()];
        c.map_porosity(case)?;
        super::clipping::check_first_mapping(case, &c.props, &c.mapping, &c.topo.volumes)?;
        c.eps_old.copy_from_slice(&c.eps_new);
        c.sub = SubSteps::new(n_sub, &c.eps_new);
        if restarted {
            c.restore_particle_state(&start_dir)?;
            c.restore_held_fields(&start_dir)?;
        }
        if c.props.mom_couple != MomCouple::Off {
            case.set_voidfraction(&c.eps_new)?;
            case.mixture_correct()?;
        }
        case.enable_coupling()?;
        case.set_use_ddt_voidfraction(c.props.use_ddt_voidfraction);
        case.set_model_type_b(c.props.model_type_b);
        println!(
            "Coupling: {} particles, voidFractionModel {}, forceModels ({}), momCoupleModel {:?}, fluidVelocityModel {}, couplingInterval {}, smoothingModel {}, useDDTvoidfraction {}",
            c.particles.id.len(),
            c.props.void_fraction_name,
            c.props.force_names.join(" "),
            c.props.mom_couple,
            c.props.fluid_velocity.name(),
            c.props.coupling_interval,
            c.props.smoothing_name,
            if c.props.use_ddt_voidfraction { "on" } else { "off" }
        );
        Ok(c)
    }

    /// eps_f of the fluid at the start and at the end of the step.
    pub fn porosity(&self) -> Porosity<'_> {
        Porosity {
            old: &self.eps_old,
            new: &self.eps_new,
        }
    }

    /// Number of particles inside the CFD mesh this step (those that shape eps_f).
    pub fn n_particles(&self) -> usize {
        self.located.iter().filter(|p| p.cell.is_some()).count()
    }

    /// The cell of each particle centre; on a periodic mesh a centre beyond a cyclic patch
    /// (LIGGGHTS wraps its periodic coordinates only when it rebuilds its neighbour lists) is
    /// taken at its periodic image inside the mesh.
    fn locate(&mut self, case: &Case) -> Result<()> {
        let p = &self.particles;
        let foam = FoamLocator(case);
        let locator = WalkLocator::new(&self.walk, &foam);
        let last = &self.last_cell;
        let hint = |i: usize| last.get(&p.id[i]).copied();
        let translations = &self.topo.translations;
        locate_particles(
            &locator,
            translations,
            &p.x,
            &p.radius,
            hint,
            &mut self.located,
        );
        for (id, q) in p.id.iter().zip(&mut self.located) {
            q.key = *id as u64;
            if let Some(c) = q.cell {
                self.last_cell.insert(*id, c);
            }
        }
        Ok(())
    }

    /// Porosity of the located particles into eps_mapped (and eps_new when the fluid sees
    /// the particles). Collective.
    fn map_porosity(&mut self, case: &Case) -> Result<()> {
        let foam = FoamLocator(case);
        let locator = WalkLocator::new(&self.walk, &foam);
        if let Some(spread) = &mut self.spread {
            super::exchange::map_across(
                spread,
                &self.props,
                &self.topo,
                &locator,
                &self.located,
                &self.found,
                &mut self.mapping,
            )?;
        } else {
            self.props
                .void_fraction
                .map(&self.topo, &locator, &self.located, &mut self.mapping);
        }
        let clipped = self.mapping.void_fraction(
            &self.topo.volumes,
            self.props.alpha_min,
            &mut self.eps_mapped,
        );
        let comms = &case.mesh().comms;
        let clipped = comms.reduced(clipped as f64, crate::foam::parallel::Op::Sum)? as usize;
        let dropped = comms.reduced(self.mapping.dropped_volume, crate::foam::parallel::Op::Sum)?;
        if clipped > 0 {
            println!(
                "voidfraction: {clipped} cells clipped at alphaMin {}, their solid passed to the cells around{}",
                self.props.alpha_min,
                if dropped > 0.0 {
                    format!(", {dropped:e} m3 of it dropped (no room left)")
                } else {
                    String::new()
                }
            );
        }
        if self.props.mom_couple != MomCouple::Off {
            self.eps_new.copy_from_slice(&self.eps_mapped);
            let t = Stamp::now();
            let report = smoothen_void_fraction(
                self.props.smoothing.as_mut(),
                &self.diffusion,
                &mut self.eps_new,
                &mut self.smoothing_work,
            );
            self.smoothing_time += t.elapsed();
            if self.props.smoothing.is_active() {
                println!(
                    "smoothing eps_f: {} iterations, solid volume kept to {:.3e} relative; {} cells clipped at lowerLimit/upperLimit, changing it by {:e} m3",
                    report.iterations,
                    report.integral_error,
                    report.clipped,
                    report.clipped_solid_volume
                );
            }
        }
        Ok(())
    }

    /// The coupling part of one CFD step, after the time was incremented.
    pub fn evolve(&mut self, case: &mut Case, timers: &mut Timers) -> Result<()> {
        if self.sub.couples_now() {
            self.dem_and_couple(case, timers)?;
        }
        if self.sub.n() <= 1 {
            self.sub.advance(&mut [], &mut [], None);
            return Ok(());
        }
        timers.time(Phase::Coupling, || -> Result<()> {
            let cf = case.coupling_fields_mut();
            let active = self.sub.advance(&mut self.eps_old, &mut self.eps_new, cf);
            case.set_coupling_active(active);
            if self.props.mom_couple != MomCouple::Off {
                case.set_voidfraction(&self.eps_new)?;
            }
            Ok(())
        })
    }

    /// The DEM steps of one coupling and the coupling.
    fn dem_and_couple(&mut self, case: &mut Case, timers: &mut Timers) -> Result<()> {
        if self.dem.natoms() == 0 && !self.has_insertion {
            if !self.dem_idle {
                println!("LIGGGHTS: no particles, and the script inserts none: DEM steps skipped from now on");
                self.dem_idle = true;
            }
        } else {
            let n_dem = self.props.coupling_interval;
            let dem = &mut self.dem;
            timers.time(Phase::Liggghts, || dem.run(n_dem))?;
        }
        self.smoothing_time = Spent::default();
        timers.time(Phase::Coupling, || self.couple(case))?;
        timers.rebook(Phase::Coupling, Phase::Smoothing, self.smoothing_time);
        Ok(())
    }

    fn couple(&mut self, case: &mut Case) -> Result<()> {
        self.dem.particles(&mut self.particles)?;
        let u_max = super::exchange::max_speed(case)?;
        let dropped = self.health.check(
            &self.particles.id,
            &self.particles.x,
            &self.particles.v,
            u_max,
            self.props.lost_particles == LostParticles::Stop,
        )?;
        if !dropped.is_empty() {
            self.props.fluid_velocity.forget(&dropped);
            for id in &dropped {
                self.last_cell.remove(id);
            }
            println!(
                "Particles: LIGGGHTS dropped {} (ids {:?}; {} in total): they left its box",
                dropped.len(),
                dropped,
                self.health.dropped_total
            );
        }
        self.locate(case)?;
        let lost = super::exchange::settle_owners(&mut self.located, &self.particles.id)?;
        if !lost.is_empty() && self.props.lost_particles == LostParticles::Stop {
            return Err(Error::input(
                FILE,
                "lostParticles",
                format!("{} particles left the mesh (ids {:?})", lost.len(), lost),
                "set `lostParticles remove;` to delete them and go on",
            ));
        }
        self.found.clear();
        self.found
            .extend(self.particles.id.iter().map(|id| !lost.contains(id)));
        self.eps_old.copy_from_slice(&self.eps_new);
        self.map_porosity(case)?;

        // Fluid state (end of the previous step) at the particles, and the forces.
        let np = self.located.len();
        self.forces.clear();
        self.total_force.clear();
        self.particle_fluid.clear();
        if np > 0 {
            case.fluid_properties(&mut self.mu, &mut self.grad_p)?;
            self.cell_forces
                .fill(case, self.props.forces.cell_fields())?;
        }
        let u = if np > 0 {
            case.u().to_vec()
        } else {
            Vec::new()
        };
        let rho = if np > 0 {
            case.rho().to_vec()
        } else {
            Vec::new()
        };
        // The time between two couplings (CFD steps per coupling x deltaT).
        let dt = self.sub.n() as f64 * case.time()?.delta_t;
        self.self_velocity.clear();
        self.exchange_velocity.clear();
        // This rank's part of the fluid state at each particle (all of it in a serial run),
        // summed over the ranks, so that every rank computes every particle's forces.
        for w in &self.mapping.weights[..np] {
            let mut f = FluidAtParticle::default();
            for &(c, wc) in w {
                self.cell_forces.add_weighted(c, wc, &mut f);
                for k in 0..3 {
                    f.u[k] += wc * u[c][k];
                    f.grad_p[k] += wc * self.grad_p[c][k];
                }
                f.eps += wc * self.eps_mapped[c];
                f.rho += wc * rho[c];
                f.mu += wc * self.mu[c];
            }
            self.particle_fluid.push(f);
        }
        super::exchange::sum_fluid(&mut self.particle_fluid)?;
        // a parallel run: every particle's whole kernel, from the ranks that hold its cells
        let gathered = if crate::foam::parallel::par_run() && self.props.fluid_velocity.corrects() {
            let positions: Vec<[f64; 3]> = self.located[..np].iter().map(|p| p.position).collect();
            Some(super::exchange::gather_kernel_cells(
                &self.topo,
                &positions,
                &self.mapping.weights[..np],
            )?)
        } else {
            None
        };
        let model = &mut self.props.fluid_velocity;
        for i in 0..np {
            let w = &self.mapping.weights[i];
            let mut f = self.particle_fluid[i];
            let v = self.particles.v[i];
            let mut u_s = [0.0; 3];
            let force = if !self.found[i] {
                ParticleForce::default()
            } else {
                // The disturbance model: u_s from the particle's history, then the drag at
                // u_cell + u_s, recorded for the next steps.
                let kernel = model.corrects().then(|| match &gathered {
                    Some(cells) => Kernel::from_cells(&cells[i]),
                    None => Kernel::new(&self.topo, self.located[i].position, w),
                });
                let sample = Sample {
                    id: self.particles.id[i],
                    u_cell: f.u,
                    v,
                    rho: f.rho,
                    mu: f.mu,
                    eps: f.eps,
                    displaced_volume: if self.props.use_ddt_voidfraction {
                        4.0 / 3.0 * std::f64::consts::PI * self.particles.radius[i].powi(3)
                    } else {
                        0.0
                    },
                };
                if let Some(k) = &kernel {
                    u_s = model.disturbance(&sample, k);
                    for d in 0..3 {
                        f.u[d] += u_s[d];
                    }
                }
                if self.props.forces.uses_slip_rate() {
                    let slip: [f64; 3] = std::array::from_fn(|d| f.u[d] - v[d]);
                    if let Some(old) = self.slip_history.insert(self.particles.id[i], slip) {
                        f.ddt_slip = std::array::from_fn(|d| (slip[d] - old[d]) / dt);
                    }
                }
                let state = ParticleState {
                    v,
                    diameter: 2.0 * self.particles.radius[i],
                };
                let force = self.props.forces.evaluate(&f, &state);
                if let Some(k) = &kernel {
                    model.record(&sample, k, u_s, force.drag, dt);
                }
                force
            };
            self.total_force.push(force.total());
            self.forces.push(force);
            self.particle_fluid[i] = f;
            self.self_velocity.push(u_s);
            // The fluid's implicit term Ksl (Us - U) is then -K (U + u_s - v): minus the drag.
            self.exchange_velocity
                .push(std::array::from_fn(|d| v[d] - u_s[d]));
        }
        let limited = model.take_limited();
        if limited > 0 {
            if self.limited_total == 0 {
                println!(
                    "fluidVelocityModel {}: the disturbance correction of {limited} particles was \
                     limited to 3 x their cell slip (the estimate exceeds what a particle can drag \
                     its fluid; a kernel of about the particle's size: use a porous sphere with a \
                     larger a); counted at the write times",
                    model.name()
                );
            }
            self.limited_total += limited;
        }
        if let Some((i, f)) = self
            .total_force
            .iter()
            .map(|f| f.iter().map(|x| x * x).sum::<f64>().sqrt())
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(&b.1))
        {
            println!(
                "Fluid force: max |F| = {f:.6e} N on particle {} (d = {:e} m)",
                self.particles.id[i],
                2.0 * self.particles.radius[i]
            );
        }

        // Momentum exchange with the fluid.
        let active = np > 0 && self.props.mom_couple != MomCouple::Off;
        case.set_coupling_active(active);
        if let Some(cf) = case.coupling_fields_mut() {
            momentum_exchange(
                self.props.mom_couple,
                &self.mapping.weights,
                &self.forces,
                &self.exchange_velocity,
                &self.topo.volumes,
                cf,
            );
        }
        if let Some(cf) = case.coupling_fields_mut() {
            let t = Stamp::now();
            let report = smoothen_exchange(
                self.props.smoothing.as_mut(),
                &self.diffusion,
                cf,
                &mut self.smoothing_work,
            );
            self.smoothing_time += t.elapsed();
            if self.props.smoothing.is_active() {
                println!(
                    "smoothing Ksl, Ksl Us, f: {} iterations, integrals kept to {:.3e} relative",
                    report.iterations, report.integral_error
                );
            }
        }
        self.sub
            .store(&self.eps_new, case.coupling_fields_mut(), active);
        self.dem.set_forces(&self.forces, &self.particle_fluid)?;
        if !lost.is_empty() {
            self.lost_total += lost.len();
            println!(
                "Particles: {} left the mesh and were removed (ids {:?}; {} in total)",
                lost.len(),
                lost,
                self.lost_total
            );
            self.dem.remove(&lost)?;
            self.health.forget(&lost);
            self.props.fluid_velocity.forget(&lost);
            for id in &lost {
                self.last_cell.remove(id);
                self.slip_history.remove(id);
            }
        }
        if self.props.mom_couple != MomCouple::Off && self.sub.n() == 1 {
            case.set_voidfraction(&self.eps_new)?;
        }
        Ok(())
    }
}
