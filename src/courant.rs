//! Time-step control of interFoam: CourantNo.H, alphaCourantNo.H, setInitialDeltaT.H and
//! setDeltaT.H (VoF), with the controlDict entries adjustTimeStep, maxCo, maxAlphaCo and
//! maxDeltaT.

use crate::dict::{fmt_g, required, typed};
use crate::error::{Error, Result};
use crate::foam::parallel::Op;
use crate::foam::{Case, Mesh};

const CONTROL_DICT: &str = "system/controlDict";
const SMALL: f64 = 1e-15;
const GREAT: f64 = 1e15;

/// controlDict's time-step controls (re-read every step, as OpenFOAM does).
#[derive(Debug, Clone, Copy)]
pub struct TimeControls {
    /// adjustTimeStep (default no).
    pub adjust_time_step: bool,
    /// maxCo (default 1).
    pub max_co: f64,
    /// maxAlphaCo (required; `None` in a single-phase case, which has no interface).
    pub max_alpha_co: Option<f64>,
    /// maxDeltaT (default GREAT).
    pub max_delta_t: f64,
}

impl TimeControls {
    /// Read the controls from system/controlDict.
    pub fn read(case: &Case) -> Result<TimeControls> {
        let get = |k: &str| case.control_dict_entry(k).map_err(Error::from);
        let c = TimeControls {
            adjust_time_step: typed::<bool>(
                CONTROL_DICT,
                "adjustTimeStep",
                get("adjustTimeStep")?,
            )?
            .unwrap_or(false),
            max_co: typed::<f64>(CONTROL_DICT, "maxCo", get("maxCo")?)?.unwrap_or(1.0),
            max_alpha_co: if case.single_phase() {
                None
            } else {
                Some(required(
                    CONTROL_DICT,
                    "maxAlphaCo",
                    get("maxAlphaCo")?,
                    "1",
                )?)
            },
            max_delta_t: typed::<f64>(CONTROL_DICT, "maxDeltaT", get("maxDeltaT")?)?
                .unwrap_or(GREAT),
        };
        for (key, v) in [
            ("maxCo", c.max_co),
            ("maxAlphaCo", c.max_alpha_co.unwrap_or(1.0)),
            ("maxDeltaT", c.max_delta_t),
        ] {
            if v <= 0.0 {
                return Err(Error::input(
                    CONTROL_DICT,
                    key,
                    format!("must be positive, found {v}"),
                    format!("set `{key}` to a positive number"),
                ));
            }
        }
        Ok(c)
    }
}

/// Mean and maximum Courant number of a per-cell sum of face fluxes, over all ranks
/// (CourantNo.H: gMax(sumPhi/V), gSum(sumPhi)/gSum(V)).
fn courant_of(mesh: &Mesh, sum_phi: &[f64], dt: f64) -> Result<(f64, f64)> {
    let mut max = f64::NEG_INFINITY;
    for (s, v) in sum_phi.iter().zip(mesh.cell_volumes) {
        max = max.max(s / v);
    }
    let max = mesh.comms.reduced(max, Op::Max)?;
    let mut sums = [sum_phi.iter().sum(), mesh.cell_volumes.iter().sum()];
    mesh.comms.reduce(&mut sums, Op::Sum)?;
    let [sum, vol] = sums;
    Ok((0.5 * (sum / vol) * dt, 0.5 * max * dt))
}

/// sum of |phi| over each cell's faces (fvc::surfaceSum(mag(phi))).
pub fn sum_mag_phi(mesh: &Mesh, phi: &[f64], out: &mut [f64]) {
    out.iter_mut().for_each(|x| *x = 0.0);
    for f in 0..mesh.n_internal_faces {
        let m = phi[f].abs();
        out[mesh.owner[f] as usize] += m;
        out[mesh.neighbour[f] as usize] += m;
    }
    for p in &mesh.patches {
        for (i, f) in p.faces().enumerate() {
            out[p.face_cells[i] as usize] += phi[f].abs();
        }
    }
}

/// Courant numbers of one step.
#[derive(Debug, Clone, Copy, Default)]
pub struct CourantNumbers {
    /// Mean flow Courant number.
    pub mean: f64,
    /// Maximum flow Courant number.
    pub max: f64,
    /// Mean interface Courant number.
    pub alpha_mean: f64,
    /// Maximum interface Courant number.
    pub alpha_max: f64,
}

/// Flow and interface Courant numbers (interface cells: 0.01 <= alpha1 <= 0.99; `alpha`
/// `None` in a single-phase case: no interface, interface Courant number 0).
pub fn courant_numbers(
    mesh: &Mesh,
    phi: &[f64],
    alpha: Option<&[f64]>,
    dt: f64,
    work: &mut Vec<f64>,
) -> Result<CourantNumbers> {
    work.resize(mesh.n_cells, 0.0);
    sum_mag_phi(mesh, phi, work);
    let (mean, max) = courant_of(mesh, work, dt)?;
    let (alpha_mean, alpha_max) = match alpha {
        Some(alpha) if mesh.n_internal_faces > 0 => {
            let pos0 = super::vof::interpolation::pos0;
            for (s, a) in work.iter_mut().zip(alpha) {
                *s *= pos0(a - 0.01) * pos0(0.99 - a);
            }
            courant_of(mesh, work, dt)?
        }
        _ => (0.0, 0.0),
    };
    Ok(CourantNumbers {
        mean,
        max,
        alpha_mean,
        alpha_max,
    })
}

/// Print the Courant lines as interFoam does.
pub fn print_courant(co: &CourantNumbers, with_alpha: bool) {
    println!(
        "Courant Number mean: {} max: {}",
        fmt_g(co.mean),
        fmt_g(co.max)
    );
    if with_alpha {
        println!(
            "Interface Courant Number mean: {} max: {}",
            fmt_g(co.alpha_mean),
            fmt_g(co.alpha_max)
        );
    }
}

/// setInitialDeltaT.H: limit the first time step by maxCo.
pub fn set_initial_delta_t(case: &mut Case, tc: &TimeControls, co: f64) -> Result<()> {
    let t = case.time()?;
    if tc.adjust_time_step && t.time_index == 0 && co > SMALL {
        let dt = (tc.max_co * t.delta_t / co).min(t.delta_t.min(tc.max_delta_t));
        case.set_delta_t(dt)?;
    }
    Ok(())
}

/// setDeltaT.H (VoF): grow by at most 20 %, respect maxCo, maxAlphaCo and maxDeltaT.
pub fn set_delta_t(case: &mut Case, tc: &TimeControls, co: &CourantNumbers) -> Result<()> {
    if tc.adjust_time_step {
        let max_fact = (tc.max_co / (co.max + SMALL)).min(
            tc.max_alpha_co
                .map_or(GREAT, |m| m / (co.alpha_max + SMALL)),
        );
        let fact = max_fact.min(1.0 + 0.1 * max_fact).min(1.2);
        let dt = case.time()?.delta_t;
        case.set_delta_t((fact * dt).min(tc.max_delta_t))?;
        println!("deltaT = {}", fmt_g(case.time()?.delta_t));
    }
    Ok(())
}
