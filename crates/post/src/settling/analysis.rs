//! The terminal velocity of the track against the run's drag law (see the module
//! documentation of [`super`]).

use super::inputs::Phase;
use super::track::{Track, TrackSample};
use crate::error::{Error, Result};
use cfdem_models::forces::settling::{settling_history, terminal_velocity, SettlingCase};
use cfdem_models::forces::{new_model, ForceModel, ForceProps};

/// The settings of one analysis.
#[derive(Debug, Clone)]
pub struct Settings {
    /// Particle diameter, m.
    pub d: f64,
    /// Particle density, kg/m3.
    pub rho_p: f64,
    /// Gravitational acceleration, m/s2 (along -z).
    pub g: f64,
    /// The fluid the particle settles in (the liquid).
    pub liquid: Phase,
    /// The gas above the free surface, with `surface`.
    pub gas: Option<Phase>,
    /// Height of the initial free surface (liquid below), m: the particle is released in
    /// the gas above it.
    pub surface: Option<f64>,
    /// Height of the floor, m.
    pub floor: f64,
    /// Samples closer than this (centre to floor) are not in the window, m.
    pub floor_clearance: f64,
    /// Relative speed band of the window start (see the module documentation).
    pub window_tol: f64,
    /// Fewest samples accepted in the window.
    pub min_window: usize,
    /// Release time (at rest), s.
    pub release_time: f64,
    /// Release height of the centre, m (default: the first sample's z).
    pub release_height: Option<f64>,
    /// The drag law of the run.
    pub drag: String,
    /// Its settings.
    pub force_props: ForceProps,
}

/// The steady window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// First and last sample index (inclusive).
    pub first: usize,
    /// Last sample index (inclusive).
    pub last: usize,
    /// Times of those samples, s.
    pub t0: f64,
    /// Time of the last sample, s.
    pub t1: f64,
}

/// The particle crossing the initial free surface.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceEntry {
    /// Time the centre crosses the surface level (interpolated), s.
    pub t: f64,
    /// Settling speed then, m/s.
    pub speed: f64,
    /// Index of the first sample below the surface.
    pub index: usize,
    /// Mean eps of the samples in the gas.
    pub eps_gas: f64,
    /// Reference entry (time, speed) for the drag law in the gas, from rest at the release.
    pub reference: Option<(f64, f64)>,
    /// The same with Schiller-Naumann.
    pub reference_sn: Option<(f64, f64)>,
    /// Free fall (no fluid): (time, speed).
    pub free_fall: (f64, f64),
    /// The reference speed history in the gas (drag law), up to its entry.
    pub history_gas: Vec<(f64, f64)>,
    /// The same with Schiller-Naumann.
    pub history_gas_sn: Vec<(f64, f64)>,
}

/// The particle reaching the floor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Landing {
    /// Time of the first sample in contact (centre within 0.55 d of the floor), s.
    pub t: f64,
    /// Index of that sample.
    pub index: usize,
    /// Settling speed of the last sample before it, m/s.
    pub impact_speed: f64,
    /// Smallest |v_z| from the contact on, m/s.
    pub min_abs_vz: f64,
    /// Number of rebounds after the first contact: v_z turning upward, faster than 1 % of
    /// the impact speed.
    pub rebounds: usize,
    /// Height of the centre above the floor at the last sample, m.
    pub z_end: f64,
    /// |v| at the last sample, m/s.
    pub speed_end: f64,
}

/// The result of [`analyse`].
#[derive(Debug, Clone)]
pub struct Analysis {
    /// (t, settling speed -v_z) of every sample.
    pub speeds: Vec<(f64, f64)>,
    /// (t, z) of every sample.
    pub heights: Vec<(f64, f64)>,
    /// (t, slip settling speed `Uf_z - v_z`) of every sample, if Uf is in the track.
    pub slips: Option<Vec<(f64, f64)>>,
    /// The steady window.
    pub window: Window,
    /// Whether the window is the plateau approached from below (accelerating).
    pub from_below: bool,
    /// The plateau speed the window start is found from (median of the later half of the
    /// candidates), m/s.
    pub plateau: f64,
    /// The measured terminal velocity: time average of the speed over the window, m/s.
    pub v_measured: f64,
    /// Speeds at the window's first and last sample, m/s.
    pub v_first_last: (f64, f64),
    /// Smallest and largest speed in the window, m/s.
    pub v_min_max: (f64, f64),
    /// Mean eps at the particle over the window (1 when the track has no eps column).
    pub eps_mean: f64,
    /// Whether the track has eps.
    pub has_eps: bool,
    /// Mean fluid velocity Uf_z at the particle over the window, if in the track.
    pub uf_z_mean: Option<f64>,
    /// Mean slip settling speed `Uf_z - v_z` over the window, if Uf is in the track.
    pub slip_mean: Option<f64>,
    /// Mean F_z over the window divided by the weight m g, if F is in the track.
    pub force_over_weight: Option<f64>,
    /// The fluid of the window.
    pub fluid: Phase,
    /// Reference terminal velocity of the drag law at `eps_mean`, fluid at rest, m/s.
    pub v_ref: f64,
    /// The same at eps = 1 (model.md's table), m/s.
    pub v_ref_eps1: f64,
    /// Schiller-Naumann terminal velocity, m/s.
    pub v_sn: f64,
    /// Particle Reynolds number `rho_f d v / mu_f` at `v_measured`.
    pub re_measured: f64,
    /// Reference speed history of the drag law (absolute times), from rest at the release or
    /// from the measured surface entry.
    pub history: Vec<(f64, f64)>,
    /// The same with Schiller-Naumann.
    pub history_sn: Vec<(f64, f64)>,
    /// The surface entry, with a free surface.
    pub entry: Option<SurfaceEntry>,
    /// The floor contact, if it happened.
    pub landing: Option<Landing>,
    /// The drag law's display name, e.g. `DiFeliceDrag-A`.
    pub drag_label: String,
}

/// The force model `name` with `props`.
fn model(name: &str, props: &ForceProps) -> Result<Box<dyn ForceModel>> {
    new_model(name, props).map_err(|e| Error::Invalid(e.to_string()))
}

/// The drag law's name with its variant, e.g. `DiFeliceDrag-A`.
pub fn drag_label(name: &str, props: &ForceProps) -> String {
    match name {
        "DiFeliceDrag" => format!("{name}-{:?}", props.di_felice_model),
        _ => name.to_string(),
    }
}

/// Time average of `f` over samples `first..=last` (trapezoid), or the value for one sample.
fn time_mean(s: &[TrackSample], first: usize, last: usize, f: impl Fn(&TrackSample) -> f64) -> f64 {
    if last <= first {
        return f(&s[first]);
    }
    let span = s[last].t - s[first].t;
    if span <= 0.0 {
        return (first..=last).map(|i| f(&s[i])).sum::<f64>() / (last - first + 1) as f64;
    }
    let mut sum = 0.0;
    for i in first..last {
        sum += 0.5 * (f(&s[i]) + f(&s[i + 1])) * (s[i + 1].t - s[i].t);
    }
    sum / span
}

/// The RK4 step and duration of a reference history over `duration` for `case`.
fn history_step(drag: &dyn ForceModel, case: &SettlingCase, v0: f64, duration: f64) -> f64 {
    let v_t = terminal_velocity(drag, case).abs();
    let m = case.rho_p * case.volume();
    let w = case.net_weight().abs().max(f64::MIN_POSITIVE);
    // Relaxation time near the terminal velocity, and at the start speed.
    let mut tau = m * v_t / w;
    let d0 = (w - case.drag_force(drag, v0)).abs();
    if v0 > 0.0 && d0 > 0.0 {
        tau = tau.min(m * v0 / d0);
    }
    let dt = if tau.is_finite() && tau > 0.0 {
        tau / 200.0
    } else {
        duration / 1e4
    };
    dt.max(duration / 4e5)
}

/// Reference history from `(t0, v0)` to `t1`, absolute times.
fn history(
    drag: &dyn ForceModel,
    case: &SettlingCase,
    t0: f64,
    v0: f64,
    t1: f64,
) -> Vec<(f64, f64)> {
    let duration = (t1 - t0).max(0.0);
    if duration <= 0.0 {
        return vec![(t0, v0)];
    }
    let dt = history_step(drag, case, v0, duration);
    settling_history(drag, case, v0, duration, dt)
        .into_iter()
        .map(|(t, v)| (t0 + t, v))
        .collect()
}

/// Linear interpolation of a time series sorted by time; `None` outside it.
pub fn interpolate(series: &[(f64, f64)], t: f64) -> Option<f64> {
    let (first, last) = (series.first()?, series.last()?);
    if t < first.0 || t > last.0 {
        return None;
    }
    let k = series.partition_point(|p| p.0 < t);
    if k == 0 {
        return Some(first.1);
    }
    let (a, b) = (series[k - 1], series[k]);
    if b.0 == a.0 {
        return Some(b.1);
    }
    Some(a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0))
}

/// A (time, speed) sample, s and m/s.
type TimeSpeed = (f64, f64);

/// Integrates the gas phase from rest at `t0`: when the fall reaches `height`, the
/// (time, speed) and the history up to then.
fn gas_entry(
    drag: &dyn ForceModel,
    case: &SettlingCase,
    t0: f64,
    height: f64,
) -> (Option<TimeSpeed>, Vec<TimeSpeed>) {
    let g_eff = case.g * (1.0 - case.rho_f / case.rho_p);
    if !(height > 0.0 && g_eff > 0.0) {
        return (None, Vec::new());
    }
    let t_free = (2.0 * height / g_eff).sqrt();
    let duration = 3.0 * t_free;
    let dt = duration / 3e4;
    let h = settling_history(drag, case, 0.0, duration, dt);
    let mut fallen = 0.0;
    let mut out = vec![(t0, 0.0)];
    for w in h.windows(2) {
        let ((ta, va), (tb, vb)) = (w[0], w[1]);
        let step = 0.5 * (va + vb) * (tb - ta);
        if fallen + step >= height {
            // Linear in time within the step (speeds nearly constant over it).
            let f = if step > 0.0 {
                (height - fallen) / step
            } else {
                0.0
            };
            let (t, v) = (ta + f * (tb - ta), va + f * (vb - va));
            out.push((t0 + t, v));
            return (Some((t0 + t, v)), out);
        }
        fallen += step;
        out.push((t0 + tb, vb));
    }
    (None, out)
}

/// Measures the settling of `track` and computes the references, see the module
/// documentation.
pub fn analyse(track: &Track, st: &Settings) -> Result<Analysis> {
    let s = &track.samples;
    let name = track.path.display();
    if s.len() < 2 {
        return Err(Error::Invalid(format!(
            "{name}: {} sample(s) of particle {}: run the case longer",
            s.len(),
            track.id
        )));
    }
    if !(st.d > 0.0 && st.rho_p > 0.0 && st.g > 0.0) {
        return Err(Error::Invalid(format!(
            "diameter {}, density {} and g {} must be > 0",
            st.d, st.rho_p, st.g
        )));
    }
    let drag = model(&st.drag, &st.force_props)?;
    let sn = model("SchillerNaumannDrag", &st.force_props)?;
    let speed = |p: &TrackSample| -p.v[2];
    let eps_of = |p: &TrackSample| p.eps.unwrap_or(1.0);
    let has_eps = s.iter().all(|p| p.eps.is_some());
    let speeds: Vec<(f64, f64)> = s.iter().map(|p| (p.t, speed(p))).collect();
    let heights: Vec<(f64, f64)> = s.iter().map(|p| (p.t, p.x[2])).collect();
    let slips: Option<Vec<(f64, f64)>> = s
        .iter()
        .map(|p| p.uf.map(|u| (p.t, u[2] - p.v[2])))
        .collect();

    // Floor contact: centre within 0.55 d of the floor.
    let contact = |p: &TrackSample| p.x[2] - st.floor <= 0.55 * st.d;
    let landing = s.iter().position(contact).map(|k| {
        let after = &s[k..];
        let impact_speed = if k > 0 {
            speed(&s[k - 1])
        } else {
            speed(&s[k])
        };
        // Rebounds: v_z turning upward faster than 1 % of the impact speed.
        let small = 0.01 * impact_speed.abs();
        let mut rebounds = 0;
        let mut down = true;
        for p in after {
            if down && p.v[2] > small {
                rebounds += 1;
                down = false;
            } else if p.v[2] < -small {
                down = true;
            }
        }
        let end = s.last().expect("2 samples or more");
        Landing {
            t: s[k].t,
            index: k,
            impact_speed,
            min_abs_vz: after
                .iter()
                .map(|p| p.v[2].abs())
                .fold(f64::INFINITY, f64::min),
            rebounds,
            z_end: end.x[2] - st.floor,
            speed_end: end.v.iter().map(|c| c * c).sum::<f64>().sqrt(),
        }
    });

    // Surface entry.
    let mut entry = None;
    let mut start = s
        .iter()
        .position(|p| p.t > st.release_time)
        .unwrap_or(s.len());
    let fluid = st.liquid.clone();
    if let Some(zs) = st.surface {
        let gas = st.gas.clone().ok_or_else(|| {
            Error::Invalid("a free surface needs the gas phase (second phase)".into())
        })?;
        let k = s.iter().position(|p| p.x[2] <= zs).ok_or_else(|| {
            Error::Invalid(format!(
                "{name}: the particle never reaches the surface z = {zs} m (lowest z = {:.6} m): \
                 run the case longer",
                s.iter().map(|p| p.x[2]).fold(f64::INFINITY, f64::min)
            ))
        })?;
        if k == 0 {
            return Err(Error::Invalid(format!(
                "{name}: the particle starts below the surface z = {zs} m (z = {:.6} m): \
                 check --surface",
                s[0].x[2]
            )));
        }
        let (a, b) = (&s[k - 1], &s[k]);
        let f = if a.x[2] != b.x[2] {
            (a.x[2] - zs) / (a.x[2] - b.x[2])
        } else {
            1.0
        };
        let t_e = a.t + f * (b.t - a.t);
        let v_e = speed(a) + f * (speed(b) - speed(a));
        let eps_gas = if has_eps {
            time_mean(s, 0, k - 1, eps_of)
        } else {
            1.0
        };
        let z_release = st.release_height.unwrap_or(s[0].x[2]);
        let gas_case = SettlingCase {
            rho_p: st.rho_p,
            rho_f: gas.rho,
            mu_f: gas.mu(),
            d: st.d,
            g: st.g,
            eps: eps_gas,
        };
        let height = z_release - zs;
        let (reference, history_gas) = gas_entry(drag.as_ref(), &gas_case, st.release_time, height);
        let (reference_sn, history_gas_sn) =
            gas_entry(sn.as_ref(), &gas_case, st.release_time, height);
        let v_ff = (2.0 * st.g * height.max(0.0)).sqrt();
        entry = Some(SurfaceEntry {
            t: t_e,
            speed: v_e,
            index: k,
            eps_gas,
            reference,
            reference_sn,
            free_fall: (st.release_time + v_ff / st.g, v_ff),
            history_gas,
            history_gas_sn,
        });
        start = start.max(k);
    }

    // Candidates: from `start`, above the floor clearance, before the first contact.
    let mut end = start;
    while end < s.len()
        && s[end].x[2] - st.floor > st.floor_clearance
        && landing.is_none_or(|l| end < l.index)
    {
        end += 1;
    }
    if end <= start {
        return Err(Error::Invalid(format!(
            "{name}: no sample between the release (or surface entry) and the floor \
             clearance {} m: nothing to measure",
            st.floor_clearance
        )));
    }
    let (c0, c1) = (start, end - 1);
    let case_at = |eps: f64| SettlingCase {
        rho_p: st.rho_p,
        rho_f: fluid.rho,
        mu_f: fluid.mu(),
        d: st.d,
        g: st.g,
        eps,
    };
    // The plateau: median speed of the later half (in time) of the candidates; robust to
    // the short dips and spikes when the particle changes cell.
    let t_mid = 0.5 * (s[c0].t + s[c1].t);
    let mut later: Vec<f64> = (c0..=c1)
        .filter(|&i| s[i].t >= t_mid)
        .map(|i| speed(&s[i]))
        .collect();
    later.sort_by(f64::total_cmp);
    let plateau = later[later.len() / 2];
    let from_below = speed(&s[c0]) <= plateau;
    let first = (c0..=c1)
        .find(|&i| (speed(&s[i]) - plateau).abs() <= st.window_tol * plateau.abs())
        .expect("the median is a candidate");
    let last = c1;
    let n = last - first + 1;
    if n < st.min_window {
        return Err(Error::Invalid(format!(
            "{name}: the steady window t = [{}, {}] s has {n} sample(s), fewer than {}: \
             run the case longer (or release the particle higher)",
            s[first].t, s[last].t, st.min_window
        )));
    }
    let window = Window {
        first,
        last,
        t0: s[first].t,
        t1: s[last].t,
    };
    let v_measured = time_mean(s, first, last, speed);
    let eps_mean = if has_eps {
        time_mean(s, first, last, eps_of)
    } else {
        1.0
    };
    let has_uf = (first..=last).all(|i| s[i].uf.is_some());
    let uf_z_mean = has_uf.then(|| time_mean(s, first, last, |p| p.uf.map_or(0.0, |u| u[2])));
    let slip_mean =
        has_uf.then(|| time_mean(s, first, last, |p| p.uf.map_or(0.0, |u| u[2]) - p.v[2]));
    let weight = st.rho_p * std::f64::consts::PI / 6.0 * st.d.powi(3) * st.g;
    let force_over_weight = (first..=last)
        .all(|i| s[i].force.is_some())
        .then(|| time_mean(s, first, last, |p| p.force.map_or(0.0, |f| f[2])) / weight);
    let v_min_max = (first..=last).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), i| {
        (lo.min(speed(&s[i])), hi.max(speed(&s[i])))
    });

    let case = case_at(eps_mean);
    let v_ref = terminal_velocity(drag.as_ref(), &case);
    let v_ref_eps1 = terminal_velocity(drag.as_ref(), &case_at(1.0));
    let v_sn = terminal_velocity(sn.as_ref(), &case);
    if !(v_ref.is_finite() && v_sn.is_finite()) {
        return Err(Error::Invalid(format!(
            "no terminal velocity for {case:?} (drag {})",
            st.drag
        )));
    }
    let t_end = s.last().expect("2 samples or more").t;
    let (t0, v0) = match &entry {
        Some(e) => (e.t, e.speed),
        None => (st.release_time, 0.0),
    };
    let history_ref = history(drag.as_ref(), &case, t0, v0, t_end);
    let history_sn = history(sn.as_ref(), &case, t0, v0, t_end);
    Ok(Analysis {
        speeds,
        heights,
        slips,
        window,
        from_below,
        plateau,
        v_measured,
        v_first_last: (speed(&s[first]), speed(&s[last])),
        v_min_max,
        eps_mean,
        has_eps,
        uf_z_mean,
        slip_mean,
        force_over_weight,
        re_measured: fluid.rho * st.d * v_measured.abs() / fluid.mu(),
        fluid,
        v_ref,
        v_ref_eps1,
        v_sn,
        history: history_ref,
        history_sn,
        entry,
        landing,
        drag_label: drag_label(&st.drag, &st.force_props),
    })
}
