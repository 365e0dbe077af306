//! The preflight check of a coupled case (`cfdemSolverVOF check [-case DIR]`, and at the
//! start of every coupled run): for each grain type of the DEM script in each fluid phase,
//! the numbers that decide whether the coupling is stable and accurate, judged against the
//! measured limits (docs/stability.md): OK, a warning with the expected error, or a refusal
//! before the first step with the fix.
//!
//! The grain types come from the script as LIGGGHTS reads it ([`super::dem_script`]):
//! `particletemplate/sphere` (density and radius `constant`), `set ... diameter D density
//! R`, and the atoms of `read_data` files (atom style granular: id type diameter density x y
//! z). Materials from `property/global youngsModulus|poissonsRatio peratomtype`, the DEM
//! step from `timestep`, entry speeds from `vel constant` of insertions and `velocity ...
//! set`.

use std::f64::consts::PI;
use std::path::Path;

use super::dem_script::{self, Command};
use super::forces::{FluidAtParticle, ParticleState};
use super::properties::{CouplingProperties, FILE};
use super::void_fraction::{CellLocator, Mapping, MeshTopology, Particle};
use crate::error::{Error, Result};
use crate::foam::Case;

/// Explicit drag in the DEM (`couple/cfd/force`): LIGGGHTS applies the CFD step's drag,
/// K (u - v_p), unchanged for couplingInterval DEM steps, so a grain's slip is updated as
/// forward Euler, s' = s (1 - deltaT / tau) with tau = m / K: it oscillates from deltaT =
/// tau and grows from deltaT = 2 tau. Refused from this ratio: measured (stabilityDragLimit,
/// docs/stability.md), a 50 um sand grain ran at 1.9 tau and failed at 2.1 tau (its speed
/// passed the physical bound within 13 steps).
pub const EXPLICIT_DRAG_REFUSE: f64 = 2.0;
/// ... and a warning from this one (the slip overshoots and rings).
pub const EXPLICIT_DRAG_WARN: f64 = 1.0;
/// DEM steps per Hertz contact below which the contact is not resolved: refused. Measured
/// (stabilityContact, docs/stability.md): a grain falling onto the floor at 0.9 m/s failed
/// at 1.3 and 0.26 steps per contact (its speed passed the physical bound: 1.9 and 41 m/s),
/// bounced above its release height at 0.51, and came to rest at 2.6 steps and above.
pub const CONTACT_STEPS_REFUSE: f64 = 2.0;
/// ... and below which it is refused in a scene of more than one grain, where grains meet
/// each other and a grain can sit in several contacts at once (a stiffer, faster system than
/// one grain on the floor). Measured (stabilityPourContact, stabilityPourContactLimit,
/// docs/stability.md): 216 grains poured at 1 m/s into water failed at 2.6 steps per contact
/// (a grain at 3.4 m/s, above its physical bound 2.9 m/s, 33 ms after the entry) and ran at
/// 3.1, 3.6, 4.2, 4.7 and 5.2 steps.
pub const CONTACT_STEPS_REFUSE_MANY: f64 = 3.0;
/// DEM steps per Hertz contact below which the rebound error exceeds 0.5 % (settling3,
/// docs/tradeoffs.md "DEM step": 42 steps -0.45 %, 17 steps -1.14 %, 3.4 steps -1.21 %,
/// all of them ran).
pub const CONTACT_STEPS_WARN: f64 = 40.0;
/// SR below which the settling velocity is off by more than 0.5 % without the porous sphere
/// (srSweep: water within 0.5 % of SR 5 from SR 3; docs/tradeoffs.md).
pub const SR_WARN: f64 = 3.0;
/// The largest solid fraction one grain gives a cell (the `fill` column) that the map
/// measured, and above which a scene is refused as outside it: the centre model at SR 0.5
/// (pi/6 x 2^3 = 4.19), the smallest SR of the map. It ran as a single grain
/// (stabilitySRLimit: centre, divided and kernel, the whole volume kept) and as 216 grains
/// poured into a closed tank (stabilityPourSRLimit: alpha in [-1.8e-9, 1]). Above 1 - alphaMin
/// the fill is a warning: the part above is passed on to the cells around, and the grain's
/// drag sees a spread eps_f (stabilitySRLimit: the single grain at SR 0.5 settles at -0.141,
/// -0.206 and -0.234 m/s with centre, divided and kernel, the porous sphere at -0.336 m/s).
///
/// No SR limit of the centre model in a closed box remains: the dense pouring that failed at
/// SR 1.67, 1.25, 0.625 and 0.5 (alpha 1 + 1.0e-6 ... -4.2e-5) failed by MULES' limiter, cut
/// at nLimiterIter before it kept the bounds (src/vof/mules.rs, `limit_lambda`); with the
/// limiter converged all seven SR from 2.5 to 0.5 ran (docs/stability.md).
pub const FILL_MEASURED: f64 = 4.19;

/// One grain type of the DEM script.
#[derive(Debug, Clone, PartialEq)]
pub struct GrainType {
    /// Where it is defined (command and file).
    pub source: String,
    /// LIGGGHTS atom type.
    pub atom_type: usize,
    /// Diameter, m.
    pub diameter: f64,
    /// Density, kg/m3.
    pub density: f64,
}

/// What the checks need from the DEM script.
#[derive(Debug, Clone, Default)]
pub struct DemScene {
    /// The grain types (distinct diameter, density and atom type).
    pub grains: Vec<GrainType>,
    /// Young's modulus per atom type (index 0 = type 1).
    pub youngs: Vec<f64>,
    /// Poisson's ratio per atom type.
    pub poisson: Vec<f64>,
    /// The DEM step.
    pub timestep: Option<f64>,
    /// The largest speed a grain is given when it is created or inserted.
    pub entry_speed: f64,
    /// The drag is implicit in every DEM step (`couple/cfd/force/implicit`).
    pub implicit_drag: bool,
    /// What could not be read (printed with the report).
    pub notes: Vec<String>,
    /// The first grain type with a diameter or density that is not a positive number.
    pub invalid: Option<String>,
    /// The number of grains the script creates and inserts (`create_atoms ... single`: 1,
    /// `nparticles N` of insertions, the atoms of data files; a `create_atoms` on a lattice
    /// region counts as [`MANY`]).
    pub count: usize,
    /// Some grains were not counted but taken as [`MANY`] (a lattice `create_atoms`, an
    /// insertion without `nparticles`).
    pub uncounted: bool,
    /// The grains start as a packing: `read_data` or `create_atoms` on a lattice region.
    pub packed: bool,
    /// The grains move: the script integrates them (`fix ... nve...`).
    pub moving: bool,
}

/// The count given to a lattice `create_atoms` (its number is LIGGGHTS' to compute).
pub const MANY: usize = 1000;

/// The grain types and materials of the script at `path`, named `shown` in the messages
/// (read_data files relative to `data_dir`).
pub fn dem_scene(path: &Path, shown: &str, data_dir: &Path) -> Result<DemScene> {
    let commands = dem_script::read(path).map_err(|e| {
        Error::input(
            &path.display().to_string(),
            "liggghtsScript",
            format!("cannot read the LIGGGHTS script: {e}"),
            "set `liggghtsScript` in constant/couplingProperties to the DEM input",
        )
    })?;
    scene_of(&commands, shown, data_dir)
}

/// The scene of [`dem_scene`] from the commands of the script named `shown`.
pub fn scene_of(commands: &[Command], shown: &str, data_dir: &Path) -> Result<DemScene> {
    let mut scene = DemScene::default();
    let name = shown.to_string();
    for c in commands {
        let w = |i: usize| c.words.get(i).map(String::as_str).unwrap_or("");
        match w(0) {
            "timestep" => scene.timestep = w(1).parse().ok(),
            "velocity" if w(2) == "set" => {
                let v: Vec<f64> = (3..6).filter_map(|i| w(i).parse().ok()).collect();
                scene.entry_speed = scene.entry_speed.max(norm(&v));
            }
            "set" => {
                if let (Some(d), Some(rho)) =
                    (c.number_after("diameter"), c.number_after("density"))
                {
                    let atom_type = if w(1) == "type" {
                        w(2).parse().unwrap_or(1)
                    } else {
                        1
                    };
                    push_grain(&mut scene, &name, c, atom_type, d, rho);
                }
            }
            "read_data" => {
                scene.packed = true;
                read_data(&mut scene, &data_dir.join(w(1)), w(1));
            }
            "create_atoms" => {
                if w(2) == "single" {
                    scene.count = scene.count.saturating_add(1);
                } else {
                    scene.packed = true;
                    scene.uncounted = true;
                    scene.count = scene.count.saturating_add(MANY);
                }
            }
            "fix" => match w(3) {
                "particletemplate/sphere" => {
                    let atom_type = c.number_after("atom_type").unwrap_or(1.0) as usize;
                    let rho = constant_after(c, "density");
                    let r = constant_after(c, "radius");
                    match (rho, r) {
                        (Some(rho), Some(r)) => push_grain(&mut scene, &name, c, atom_type, 2.0 * r, rho),
                        _ => scene.notes.push(format!(
                            "{name}:{}: particletemplate `{}` has no `constant` density and radius: not checked",
                            c.line,
                            w(1)
                        )),
                    }
                }
                "property/global" => {
                    let values = || -> Vec<f64> {
                        c.words[6..].iter().filter_map(|x| x.parse().ok()).collect()
                    };
                    match (w(4), w(5)) {
                        ("youngsModulus", "peratomtype") => scene.youngs = values(),
                        ("poissonsRatio", "peratomtype") => scene.poisson = values(),
                        _ => {}
                    }
                }
                "couple/cfd/force/implicit" => scene.implicit_drag = true,
                style if style.starts_with("nve") => scene.moving = true,
                style if style.starts_with("insert/") => {
                    let n = c.number_after("nparticles").map(|n| n as usize);
                    scene.uncounted |= n.is_none();
                    scene.count = scene.count.saturating_add(n.unwrap_or(MANY));
                    if c.after("vel") != Some("constant") {
                        continue;
                    }
                    let i = c.words.iter().position(|x| x == "vel").unwrap_or(0);
                    let v: Vec<f64> = (i + 2..i + 5).filter_map(|k| w(k).parse().ok()).collect();
                    scene.entry_speed = scene.entry_speed.max(norm(&v));
                }
                _ => {}
            },
            _ => {}
        }
    }
    if let Some(problem) = &scene.invalid {
        return Err(Error::input(
            &name,
            "diameter",
            problem.clone(),
            "give every grain a positive diameter (set ... diameter D, particletemplate radius constant R) and density",
        ));
    }
    Ok(scene)
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The number after `key constant`.
fn constant_after(c: &Command, key: &str) -> Option<f64> {
    let i = c.words.iter().position(|w| w == key)?;
    (c.words.get(i + 1)? == "constant").then_some(())?;
    c.words.get(i + 2)?.parse().ok()
}

fn push_grain(scene: &mut DemScene, file: &str, c: &Command, atom_type: usize, d: f64, rho: f64) {
    let source = format!(
        "{file}:{} `{}`",
        c.line,
        c.words[..c.words.len().min(3)].join(" ")
    );
    if !(d > 0.0 && d.is_finite() && rho > 0.0 && rho.is_finite()) {
        scene.invalid.get_or_insert(format!(
            "{source}: a grain of diameter {d} (radius {}) and density {rho}: both must be positive numbers",
            0.5 * d
        ));
        return;
    }
    let g = GrainType {
        source,
        atom_type,
        diameter: d,
        density: rho,
    };
    let known = scene
        .grains
        .iter()
        .any(|x| x.atom_type == g.atom_type && x.diameter == g.diameter && x.density == g.density);
    if !known {
        scene.grains.push(g);
    }
}

/// The grains of a LIGGGHTS data file (atom style granular).
fn read_data(scene: &mut DemScene, path: &Path, shown: &str) {
    let Ok(text) = std::fs::read_to_string(path) else {
        scene.notes.push(format!(
            "read_data {shown}: not there yet (written by the init script?): its grains are not checked"
        ));
        return;
    };
    let mut in_atoms = false;
    for line in text.lines() {
        let t = line.split('#').next().unwrap_or("").trim();
        if t.is_empty() {
            continue;
        }
        if t.starts_with(|c: char| c.is_ascii_alphabetic()) {
            in_atoms = t.starts_with("Atoms");
            continue;
        }
        if !in_atoms {
            continue;
        }
        let v: Vec<f64> = t
            .split_whitespace()
            .filter_map(|x| x.parse().ok())
            .collect();
        if v.len() >= 7 {
            let command = Command {
                words: vec!["read_data".into(), shown.into()],
                line: 0,
            };
            push_grain(scene, shown, &command, v[1] as usize, v[2], v[3]);
        }
    }
}

/// A fluid phase of transportProperties.
#[derive(Debug, Clone, PartialEq)]
pub struct Phase {
    /// Its name.
    pub name: String,
    /// Density, kg/m3.
    pub rho: f64,
    /// Dynamic viscosity, Pa s.
    pub mu: f64,
}

/// A check's result.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// Inside the measured map.
    Ok,
    /// Runs, with this expected error.
    Warn(String),
    /// Outside the map: the problem and the fix.
    Refuse(String, String),
}

/// A check: its name, the file and key a refusal names, and the verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// The check's name (drag, mapping, contact).
    pub name: &'static str,
    /// The file the fix goes into.
    pub file: String,
    /// The key or command there.
    pub key: &'static str,
    /// The verdict.
    pub verdict: Verdict,
}

/// The numbers of one grain type in one phase.
#[derive(Debug, Clone)]
pub struct Row {
    /// The grain type.
    pub grain: GrainType,
    /// The phase.
    pub phase: String,
    /// Cell size over diameter, smallest and largest cell.
    pub sr: (f64, f64),
    /// Terminal velocity (isolated grain, the run's drag law), m/s.
    pub v_t: f64,
    /// Reynolds number at the terminal velocity.
    pub re: f64,
    /// Stokes response time rho_p d^2 / (18 mu), s.
    pub tau_stokes: f64,
    /// The drag law's response time m / K at the terminal velocity, s.
    pub tau: f64,
    /// tau / the coupling time (deltaT without sub-steps).
    pub stokes_number: f64,
    /// rho_p / rho_f.
    pub density_ratio: f64,
    /// DEM steps per Hertz contact at the impact speed.
    pub contact_steps: Option<f64>,
    /// The largest solid fraction one grain gives a cell (smallest cell).
    pub fill: f64,
    /// The checks.
    pub verdicts: Vec<Check>,
}

/// The report of a case.
#[derive(Debug, Clone, Default)]
pub struct Report {
    /// One row per grain type and phase.
    pub rows: Vec<Row>,
    /// The CFD step and the DEM step.
    pub delta_t: f64,
    /// The DEM step.
    pub dem_dt: Option<f64>,
    /// The estimate of the CFD Courant number: free fall over the mesh height.
    pub courant: f64,
    /// What could not be checked.
    pub notes: Vec<String>,
}

/// Everything the assessment needs, read from the case.
pub struct Scene {
    /// The DEM side.
    pub dem: DemScene,
    /// The fluid phases.
    pub phases: Vec<Phase>,
    /// The CFD step.
    pub delta_t: f64,
    /// How long the DEM holds the fluid force on a grain: one coupling, couplingInterval x
    /// the DEM step, which is `steps` CFD steps (CFDEMcoupling's sub-steps).
    pub coupling_time: f64,
    /// CFD steps per coupling (1 without sub-steps).
    pub steps: usize,
    /// The DEM script, as named in the messages.
    pub script: String,
    /// |g|.
    pub g: f64,
    /// The mesh's height along g.
    pub height: f64,
    /// Smallest and largest cell size V^(1/3).
    pub h: (f64, f64),
}

/// Reads the scene of `case`.
pub fn scene(case: &mut Case, props: &CouplingProperties) -> Result<Scene> {
    let dir = super::exchange::case_root(case);
    let script = dir.join(&props.liggghts_script);
    // LIGGGHTS runs in the case directory: read_data paths are relative to it
    let dem = dem_scene(&script, &props.liggghts_script.display().to_string(), &dir)?;
    let mut phases = Vec::new();
    const TP: &str = "constant/transportProperties";
    case.read_dict(TP)?;
    let number = |key: &str| -> Result<f64> {
        let entry = case.dict_entry(TP, key)?;
        entry
            .and_then(|(t, _)| {
                t.split_whitespace()
                    .last()
                    .and_then(|x| x.trim_end_matches(';').parse().ok())
            })
            .ok_or_else(|| {
                Error::input(
                    TP,
                    key,
                    "missing or not a number",
                    "give the phase its `rho` and `nu`",
                )
            })
    };
    if case.single_phase() {
        // CFDEM's cfdemSolverPiso convention: nu in transportProperties, the uniform
        // density in the field rho
        let rho = case.rho().first().copied().unwrap_or(0.0);
        phases.push(Phase {
            name: "fluid".into(),
            rho,
            mu: rho * number("nu")?,
        });
    } else {
        for name in [case.alpha1_name(), case.alpha2_name()] {
            let phase = name.trim_start_matches("alpha.").to_string();
            let (rho, nu) = (
                number(&format!("{phase}/rho"))?,
                number(&format!("{phase}/nu"))?,
            );
            phases.push(Phase {
                name: phase,
                rho,
                mu: rho * nu,
            });
        }
    }
    let gv = crate::probes::surface_elevation::gravity(case)?;
    let g = norm(&gv);
    let mesh = case.mesh();
    let height = super::cycle::extent_along(mesh, gv);
    let h = mesh
        .cell_volumes
        .iter()
        .map(|v| v.cbrt())
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
    // the whole mesh's in a parallel run (every rank makes the same verdicts)
    use crate::foam::parallel::Op;
    let h = (
        mesh.comms.reduced(h.0, Op::Min)?,
        mesh.comms.reduced(h.1, Op::Max)?,
    );
    let delta_t = case.time()?.delta_t;
    // a whole number of CFD steps per coupling (the cycle refuses any other)
    let steps = dem
        .timestep
        .map(|d| (d * props.coupling_interval as f64 / delta_t).round())
        .filter(|n| *n >= 2.0)
        .map_or(1, |n| n as usize);
    Ok(Scene {
        dem,
        phases,
        delta_t,
        coupling_time: steps as f64 * delta_t,
        steps,
        script: props.liggghts_script.display().to_string(),
        g,
        height,
        h,
    })
}

/// The terminal velocity of `grain` in `phase` under `g` with the run's drag law (isolated,
/// eps_f = 1), by bisection of K(v) v = |rho_p - rho_f| Vp g; and K there.
pub(crate) fn terminal(
    props: &CouplingProperties,
    grain: &GrainType,
    phase: &Phase,
    g: f64,
) -> (f64, f64) {
    let state = |v: f64| ParticleState {
        v: [0.0, 0.0, -v],
        diameter: grain.diameter,
    };
    let fluid = FluidAtParticle {
        u: [0.0; 3],
        eps: 1.0,
        rho: phase.rho,
        mu: phase.mu,
        // terminal velocity: no acceleration, no added-mass force
        ..FluidAtParticle::default()
    };
    let k_at = |v: f64| props.forces.evaluate(&fluid, &state(v)).k;
    let vp = PI / 6.0 * grain.diameter.powi(3);
    let weight = (grain.density - phase.rho).abs() * vp * g;
    let (mut lo, mut hi) = (0.0, 1.0);
    while k_at(hi) * hi < weight && hi < 1e6 {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if k_at(mid) * mid < weight {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let v = 0.5 * (lo + hi);
    (v, k_at(v.max(1e-12)))
}

/// Judges the scene.
pub fn assess(
    scene: &Scene,
    props: &mut CouplingProperties,
    topo: &MeshTopology,
    locator: &dyn CellLocator,
) -> Report {
    let mut report = Report {
        delta_t: scene.delta_t,
        dem_dt: scene.dem.timestep,
        courant: (2.0 * scene.g * scene.height).sqrt() * scene.delta_t / scene.h.0,
        notes: scene.dem.notes.clone(),
        ..Report::default()
    };
    if scene.dem.grains.is_empty() {
        report
            .notes
            .push("no grain types found in the DEM script: nothing to check".into());
    }
    let smallest = (0..topo.n_cells()).min_by(|&a, &b| topo.volumes[a].total_cmp(&topo.volumes[b]));
    for grain in &scene.dem.grains {
        // The largest solid fraction one grain gives a cell, at the smallest cell's centre.
        let fill = smallest.map_or(0.0, |c| {
            let p = Particle {
                position: topo.centres[c],
                radius: 0.5 * grain.diameter,
                cell: Some(c),
                key: 0,
            };
            let mut m = Mapping::new();
            props.void_fraction.map(topo, locator, &[p], &mut m);
            m.solid_volume
                .iter()
                .zip(&topo.volumes)
                .map(|(s, v)| s / v)
                .fold(0.0, f64::max)
        });
        for phase in &scene.phases {
            let (v_t, k) = terminal(props, grain, phase, scene.g);
            let m = grain.density * PI / 6.0 * grain.diameter.powi(3);
            let tau = if k > 0.0 { m / k } else { f64::INFINITY };
            let tau_stokes = grain.density * grain.diameter.powi(2) / (18.0 * phase.mu);
            let sr = (scene.h.0 / grain.diameter, scene.h.1 / grain.diameter);
            let t = grain.atom_type.saturating_sub(1);
            let contact_steps = match (
                scene.dem.youngs.get(t),
                scene.dem.poisson.get(t),
                scene.dem.timestep,
            ) {
                (Some(&e), Some(&nu), Some(dt))
                    if e > 0.0 && (0.0..1.0).contains(&nu) && dt > 0.0 =>
                {
                    let fall = (2.0 * scene.g * scene.height).sqrt();
                    let v = fall.min(v_t).max(scene.dem.entry_speed).max(1e-6);
                    let (m_eff, r_eff, e_eff) =
                        (0.5 * m, 0.25 * grain.diameter, e / (2.0 * (1.0 - nu * nu)));
                    let t_c = 2.87 * (m_eff * m_eff / (r_eff * e_eff * e_eff * v)).powf(0.2);
                    Some(t_c / dt)
                }
                _ => None,
            };
            let (contact_refuse, contact_measured) = if scene.dem.count > 1 {
                (
                    CONTACT_STEPS_REFUSE_MANY,
                    "more than one grain: stabilityPourContactLimit: 216 grains poured into water failed at 2.6 steps, ran at 3.1 and above",
                )
            } else {
                (
                    CONTACT_STEPS_REFUSE,
                    "stabilityContact: 1.3 steps failed, 0.51 bounced above the release height, 2.6 came to rest",
                )
            };
            let mut verdicts = Vec::new();
            let ratio = scene.coupling_time / tau;
            // the step the explicit drag is held over, as the messages name it
            let held = if scene.steps > 1 {
                format!("the coupling time ({} CFD steps of deltaT)", scene.steps)
            } else {
                "deltaT".to_string()
            };
            let check = |name, file: &str, key, verdict| Check {
                name,
                file: file.to_string(),
                key,
                verdict,
            };
            verdicts.push(check(
                "drag",
                &scene.script,
                "fix couple/cfd/force",
                if scene.dem.implicit_drag {
                    Verdict::Ok
                } else if ratio >= EXPLICIT_DRAG_REFUSE {
                    Verdict::Refuse(
                        format!(
                            "{held} = {:.3} tau_p: the explicit DEM drag of `couple/cfd/force` grows the grain's slip by |1 - {held}/tau_p| = {:.2} per coupling (unstable from {held} = 2 tau_p)",
                            ratio,
                            (1.0 - ratio).abs()
                        ),
                        format!(
                            "use `fix ... couple/cfd/force/implicit` in the DEM script (implicit drag in every DEM step), or {} below {:.3e} s",
                            if scene.steps > 1 { "couplingInterval x the DEM timestep" } else { "deltaT" },
                            EXPLICIT_DRAG_WARN * tau
                        ),
                    )
                } else if ratio >= EXPLICIT_DRAG_WARN {
                    Verdict::Warn(format!(
                        "{held} = {ratio:.3} tau_p: the explicit DEM drag overshoots (slip factor {:.2} per step): the settling velocity was +0.19 % off at deltaT = tau_p, +0.28 % at 1.5 tau_p, +31 % at 1.9 tau_p (stabilityDrag); `couple/cfd/force/implicit` avoids it",
                        1.0 - ratio
                    ))
                } else {
                    Verdict::Ok
                },
            ));
            let room = 1.0 - props.alpha_min;
            let porous_sphere = matches!(
                props.void_fraction_name.as_str(),
                "porousSphere" | "bigParticle"
            );
            verdicts.push(check(
                "mapping",
                FILE,
                "voidFractionModel",
                if fill > FILL_MEASURED {
                    Verdict::Refuse(
                        format!(
                            "one grain fills {fill:.3} of the smallest cell with voidFractionModel {} (SR {:.2}), above the {FILL_MEASURED} measured: outside the stability map (its smallest SR, 0.5 with centre, ran: stabilitySRLimit, stabilityPourSRLimit)",
                            props.void_fraction_name, sr.0
                        ),
                        format!(
                            "use `voidFractionModel porousSphere;` with `porousSphereProps {{ a 4; }}` (it ran at SR 0.5 with a fill of 0.05: stabilitySR), or cells at least {:.2} times larger",
                            (fill / FILL_MEASURED).cbrt()
                        ),
                    )
                } else if fill > room {
                    Verdict::Warn(format!(
                        "one grain fills {fill:.3} of the smallest cell with voidFractionModel {}, above 1 - alphaMin = {room:.3}: the part above is passed on to the cells around and the drag sees a spread eps_f (stabilitySRLimit, SR 0.5: the grain settles at -0.141 m/s with centre, -0.336 with the porous sphere a = 4)",
                        props.void_fraction_name
                    ))
                } else if sr.0 < SR_WARN * (1.0 - 1e-9) && !porous_sphere {
                    Verdict::Warn(format!(
                        "SR {:.2} < {SR_WARN}: the settling velocity is off by more than 0.5 % (srSweep: +2.6 % at SR 4 in oil; porousSphereSweep: -24 % at SR 1 with a = 1, and the porous sphere a = 4 brings SR 1 to 0.7 %)",
                        sr.0
                    ))
                } else {
                    Verdict::Ok
                },
            ));
            verdicts.push(check(
                "contact",
                &scene.script,
                "timestep",
                match contact_steps {
                    Some(n) if n < contact_refuse => Verdict::Refuse(
                        format!(
                            "{n:.2} DEM steps per Hertz contact (< {contact_refuse}): the contact is not resolved ({contact_measured})"
                        ),
                        format!(
                            "set `timestep` below {:.3e} s (couplingInterval up by the same factor), for 0.5 % rebounds below {:.3e} s",
                            scene.dem.timestep.unwrap_or(0.0) * n / contact_refuse,
                            scene.dem.timestep.unwrap_or(0.0) * n / CONTACT_STEPS_WARN
                        ),
                    ),
                    Some(n) if n < CONTACT_STEPS_WARN => Verdict::Warn(format!(
                        "{n:.1} DEM steps per Hertz contact (< {CONTACT_STEPS_WARN}): rebound heights off by 0.5-2 % (settling3: 17 steps -1.1 %, 3.4 steps -1.2 %)"
                    )),
                    _ => Verdict::Ok,
                },
            ));
            report.rows.push(Row {
                grain: grain.clone(),
                phase: phase.name.clone(),
                sr,
                v_t,
                re: phase.rho * v_t * grain.diameter / phase.mu,
                tau_stokes,
                tau,
                stokes_number: tau / scene.coupling_time,
                density_ratio: grain.density / phase.rho,
                contact_steps,
                fill,
                verdicts,
            });
        }
    }
    report
}

impl Report {
    /// The table and the verdicts, as printed in the log.
    pub fn text(&self) -> String {
        let mut s = format!(
            "Preflight check (docs/stability.md): deltaT {:e} s, DEM step {}, Courant number of a free fall over the mesh {:.3}\n",
            self.delta_t,
            self.dem_dt.map_or("?".to_string(), |d| format!("{d:e} s")),
            self.courant
        );
        s += &format!(
            "  {:<4} {:>10} {:>8} {:<8} {:>11} {:>10} {:>10} {:>10} {:>9} {:>8} {:>9} {:>7}  verdict\n",
            "type", "d m", "rho_p", "phase", "SR", "v_t m/s", "Re_p", "tau_p s", "tau/dt", "rho_p/rho", "steps/hit", "fill"
        );
        for r in &self.rows {
            let worst = r
                .verdicts
                .iter()
                .map(|c| match c.verdict {
                    Verdict::Ok => 0,
                    Verdict::Warn(_) => 1,
                    Verdict::Refuse(..) => 2,
                })
                .max()
                .unwrap_or(0);
            s += &format!(
                "  {:<4} {:>10.4e} {:>8.1} {:<8} {:>5.2}-{:<5.2} {:>10.4e} {:>10.4e} {:>10.3e} {:>9.3e} {:>8.4} {:>9} {:>7.4}  {}\n",
                r.grain.atom_type,
                r.grain.diameter,
                r.grain.density,
                r.phase,
                r.sr.0,
                r.sr.1,
                r.v_t,
                r.re,
                r.tau,
                r.stokes_number,
                r.density_ratio,
                r.contact_steps.map_or("?".to_string(), |n| format!("{n:.1}")),
                r.fill,
                ["OK", "warning", "REFUSED"][worst]
            );
            for c in &r.verdicts {
                let name = c.name;
                match &c.verdict {
                    Verdict::Ok => {}
                    Verdict::Warn(w) => s += &format!("      warning ({name}): {w}\n"),
                    Verdict::Refuse(p, fix) => {
                        s += &format!("      REFUSED ({name}): {p}\n        fix: {fix}\n")
                    }
                }
            }
        }
        for n in &self.notes {
            s += &format!("  note: {n}\n");
        }
        s
    }

    /// The first refusal as an error, if any.
    pub fn refusal(&self) -> Option<Error> {
        self.rows.iter().find_map(|r| {
            r.verdicts.iter().find_map(|c| match &c.verdict {
                Verdict::Refuse(problem, fix) => Some(Error::input(
                    &c.file,
                    c.key,
                    format!(
                        "refused by the preflight check: grain type {} (d {:e} m, rho_p {}, from {}) in {}: {problem}",
                        r.grain.atom_type, r.grain.diameter, r.grain.density, r.grain.source, r.phase
                    ),
                    fix.clone(),
                )),
                _ => None,
            })
        })
    }
}

#[cfg(test)]
mod tests {
    /// The particle count saturates: two insertions of 1e300 particles (a fuzzed script: the
    /// sum overflowed and panicked with overflow checks on) count as usize::MAX.
    #[test]
    fn huge_insertions_saturate_the_count() {
        let text = "fix ins1 all insert/rate/region seed 1 nparticles 1e300 region r\n\
                    fix ins2 all insert/rate/region seed 1 nparticles 1e300 region r\n";
        let commands = super::super::dem_script::parse(text);
        let scene = super::scene_of(&commands, "in", std::path::Path::new("/nonexistent")).unwrap();
        assert_eq!(scene.count, usize::MAX);
    }
}
