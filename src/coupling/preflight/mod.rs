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

mod dem_scene;
mod displacement;
mod report;

use std::f64::consts::PI;

use super::forces::{FluidAtParticle, ParticleState};
use super::properties::{CouplingProperties, FILE};
use super::void_fraction::{CellLocator, Mapping, MeshTopology, Particle};
use crate::error::{Error, Result};
use crate::foam::Case;

use dem_scene::norm;
pub use dem_scene::{dem_scene, scene_of, DemScene, GrainType, MANY};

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
/// DEM steps per Hertz contact below which the rebound error exceeds 0.5 % (costSettling3Dem,
/// re-run 2026-12-18, docs/tradeoffs.md "DEM step": 85 steps -0.22 %, 42 steps -0.62 %, 17
/// steps -1.52 %, 3.4 steps -5.53 %, all of them ran; 0.5 % falls at about 49 steps on the
/// power law through 85 and 42).
pub const CONTACT_STEPS_WARN: f64 = 50.0;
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
/// The displaced fluid's kick ([`displacement`]), estimated, over the physical speed bound
/// at the start, above which a case on a 2D mesh is refused. Measured on the Couette study's
/// 2D mesh (docs/stability.md, "The displaced fluid's kick"): the centre model at SR 1
/// **failed** at 7.4, 8.9, 11 and 22 times the bound (deltaT 7.5e-3, 6.25e-3, 5e-3, 2.5e-3 s:
/// a grain locked into the return flow passed the health check's bound) and ran to 4 s at 5.6
/// times (deltaT 1e-2 s; its grains chattered at 2.5e-3 m/s, under the bound only because
/// the chatter raised the fluid's own speed, which the bound includes).
pub const DISPLACEMENT_REFUSE_2D: f64 = 6.0;
/// ... and on a 3D mesh: the same shear on 4 cells across z (cyclic, 50 grains), centre at
/// SR 1, **failed** at 9.9, 12 and 15 times the bound (deltaT 3.75e-3, 3e-3, 2.5e-3 s) and ran
/// 2 s at 7.4 times (deltaT 5e-3 s).
pub const DISPLACEMENT_REFUSE_3D: f64 = 8.5;
/// ... and a warning from this one: the chatter is then a tenth of the scene's speeds.
pub const DISPLACEMENT_WARN: f64 = 0.1;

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
    /// The speed at which the fluid a grain displaces carries it back across a face it
    /// crossed ([`displacement`]), m/s; `None` with `useDDTvoidfraction off`.
    pub kick: Option<f64>,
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
    /// The fastest fluid at the start, m/s.
    pub u_max: f64,
    /// The mesh's dimensions: 2 with an `empty` patch, else 3.
    pub dims: usize,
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
    let u_max = case.u().iter().map(|u| norm(u)).fold(0.0, f64::max);
    let u_max = mesh.comms.reduced(u_max, Op::Max)?;
    let dims = if super::cycle::is_3d(mesh) { 3 } else { 2 };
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
        u_max,
        dims,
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
        let jump = smallest
            .filter(|_| props.use_ddt_voidfraction)
            .and_then(|c| {
                displacement::largest_jump(props, topo, locator, c, 0.5 * grain.diameter)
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
            let kick = jump.map(|j| {
                (
                    j.kick_speed(scene.dims, scene.delta_t, scene.coupling_time, tau),
                    j.whole(),
                )
            });
            verdicts.push(check(
                "displacement",
                FILE,
                "useDDTvoidfraction",
                displacement_verdict(scene, kick, &props.void_fraction_name),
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
                        "{n:.1} DEM steps per Hertz contact (< {CONTACT_STEPS_WARN}): rebound heights off by more than 0.5 % (costSettling3Dem: 42 steps -0.62 %, 17 steps -1.5 %, 3.4 steps -5.5 %)"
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
                kick: kick.map(|(k, _)| k),
                verdicts,
            });
        }
    }
    report
}

/// The verdict on the displaced fluid's `kick` ([`displacement`]) against the health check's
/// physical speed bound at the start (entry speed + free fall over the mesh + the fastest
/// fluid in the cells): refused above [`DISPLACEMENT_REFUSE_2D`] or [`DISPLACEMENT_REFUSE_3D`]
/// times it where the whole grain jumps (the centre model, measured to fail; the divided
/// model's partial jumps ran at every deltaT tried and are warned about), a warning above
/// [`DISPLACEMENT_WARN`] times it (with the measured chatter above the bound itself). Only for grains the DEM integrates (`fix nve...`).
fn displacement_verdict(scene: &Scene, kick: Option<(f64, bool)>, model: &str) -> Verdict {
    let bound = scene.dem.entry_speed + (2.0 * scene.g * scene.height).sqrt() + scene.u_max;
    // grains the DEM moves otherwise (`fix move`) do not follow the fluid; in a scene where
    // nothing moves at the start (bound 0) no grain crosses a face
    let Some((kick, whole)) = kick.filter(|_| scene.dem.moving && bound > 0.0) else {
        return Verdict::Ok;
    };
    let what = format!(
        "a grain that crosses a face of the smallest cell moves {} into the next cell at once (voidFractionModel {model}); the fluid it displaces in that step (d(eps_f)/dt) carries it back at up to {kick:.3e} m/s",
        if whole { "itself" } else { "part of its solid" }
    );
    let (refuse, measured) = if scene.dims == 2 {
        (
            DISPLACEMENT_REFUSE_2D,
            "couette.toml on its 2D mesh, centre at SR 1: failed at 7.4 ... 22 times, ran at 5.6 times",
        )
    } else {
        (
            DISPLACEMENT_REFUSE_3D,
            "the Couette shear on a 3D mesh, centre at SR 1: failed at 9.9 ... 15 times, ran at 7.4 times",
        )
    };
    if whole && kick > refuse * bound {
        Verdict::Refuse(
            format!(
                "{what}, {:.1} times the physical speed bound {bound:.3e} m/s (entry + free fall + fastest fluid at the start; refused from {refuse}): a grain that crosses slowly locks into that flow and passes the bound ({measured})",
                kick / bound
            ),
            format!(
                "use a void fraction model that moves the solid gradually, `voidFractionModel porousSphere;` or `kernel;` (the Couette run at SR 1 with porousSphere a = 4: 1.5e-4 m/s), or a deltaT above {:.3e} s (the kick falls as 1 / deltaT), or `useDDTvoidfraction off;` (the grains then displace no fluid)",
                scene.delta_t * kick / (refuse * bound)
            ),
        )
    } else if kick > bound {
        Verdict::Warn(format!(
            "{what}, {:.1} times the physical speed bound {bound:.3e} m/s: grains that cross faces slowly lock into that flow and move at up to about that speed relative to their fluid (couette.toml at SR 1: the divided model ran at 4.2 ... 17 times with grains at 1.4 ... 8.7 times the bound, the centre model at SR 2.5 at 2.3 times with grains at 2.2 times); the porous sphere or kernel avoids it",
            kick / bound
        ))
    } else if kick > DISPLACEMENT_WARN * bound {
        Verdict::Warn(format!(
            "{what}, {:.0} % of the physical speed bound {bound:.3e} m/s: grains that cross faces slowly move at up to that speed relative to their fluid",
            100.0 * kick / bound
        ))
    } else {
        Verdict::Ok
    }
}
