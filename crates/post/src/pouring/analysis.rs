//! The level against the inserted volume, the final level, the liquid volume and the
//! waves after pouring (see the module documentation of [`super`]).

use super::series::{Sample, Series};
use crate::error::{Error, Result};

/// The nominal insertion: `rate` grains per second from `start`, `total` in all.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nominal {
    /// Grains per second.
    pub rate: f64,
    /// Grains in all.
    pub total: f64,
    /// Time of the first insertion, s.
    pub start: f64,
}

impl Nominal {
    /// Grains inserted by time `t`.
    pub fn count(&self, t: f64) -> f64 {
        (self.rate * (t - self.start)).clamp(0.0, self.total)
    }

    /// End of the insertion, s.
    pub fn end(&self) -> f64 {
        self.start + self.total / self.rate
    }
}

/// What [`analyse`] needs besides the series.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Initial level z0, m (default: the first sample's elevation).
    pub initial_level: Option<f64>,
    /// Cross-section of the tank, m2.
    pub area: f64,
    /// Volume of one grain, m3.
    pub particle_volume: f64,
    /// End of pouring, s (default: the first sample with the largest particle count).
    pub pour_end: Option<f64>,
    /// Length of the final averaging window, s.
    pub final_window: f64,
    /// Time from insertion to the liquid, s (the theory is `N(t - delay)`).
    pub delay: f64,
    /// Nominal insertion, if known.
    pub nominal: Option<Nominal>,
    /// Half width of the band around the final mean for the settling time, m.
    pub settle_band: f64,
    /// Theory from the solidVolume column, `z0 + V_s(t - delay) / A` (grains of several
    /// sizes), instead of `z0 + N(t - delay) Vp / A`; the rise per grain (of the nominal
    /// line) is then the mean grain volume of the last sample, `V_s,end / (N_end A)`.
    pub solid_volume_theory: bool,
}

/// A (time, value) sample.
pub type Point = (f64, f64);

/// The results.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// The samples.
    pub samples: Vec<Sample>,
    /// Initial level, m.
    pub z0: f64,
    /// Whether `z0` is the first sample's elevation (no initial level given).
    pub z0_from_series: bool,
    /// Grain volume over the cross-section `Vp / A`: the rise per grain, m.
    pub rise_per_grain: f64,
    /// The theory is `z0 + V_s(t - delay) / A` of the solidVolume column
    /// ([`Settings::solid_volume_theory`]).
    pub solid_volume_theory: bool,
    /// Theoretical level `z0 + N(t - delay) Vp / A` at the sample times.
    pub theory: Vec<Point>,
    /// Nominal level of the insertion settings at the sample times.
    pub nominal: Option<Vec<Point>>,
    /// Measured elevation at the sample times (finite values only).
    pub measured: Vec<Point>,
    /// `z - theory` at the sample times (finite elevations only).
    pub deviation: Vec<Point>,
    /// The pouring window `[t_first, pour_end + delay]`, s.
    pub pour_window: (f64, f64),
    /// End of pouring, s, and whether it was found in the series (not given).
    pub pour_end: (f64, bool),
    /// Samples in the pouring window and those without an elevation.
    pub pour_samples: (usize, usize),
    /// Worst `|z - theory|` in the pouring window: (time, signed deviation).
    pub worst_during: Option<Point>,
    /// Mean `z - theory` over the pouring window, m.
    pub mean_during: Option<f64>,
    /// Rise rates over the pouring window, m/s: least-squares slopes of the measured and
    /// theoretical levels.
    pub rise_rate: Option<(f64, f64)>,
    /// Particle count at the last sample and the largest one.
    pub n_end: (f64, f64),
    /// Theoretical final level `z0 + N_end Vp / A`, m.
    pub theory_final: f64,
    /// The final window `[t_end - final_window, t_end]`, s.
    pub final_window: (f64, f64),
    /// Mean, min and max of `z` over the final window (finite values), m.
    pub final_stats: Option<(f64, f64, f64)>,
    /// Samples of the final window without an elevation.
    pub final_unmeasured: usize,
    /// Largest `|z - final mean|` after the pouring window: (time, signed).
    pub wave_after: Option<Point>,
    /// From when on `z` stays within `settle_band` of the final mean, s.
    pub settled_from: Option<f64>,
    /// Liquid volume of the first sample, m3.
    pub v0: f64,
    /// `(V - V0) / V0` at the sample times.
    pub volume_rel: Vec<Point>,
    /// Worst `|V - V0| / V0`: (time, signed).
    pub worst_volume: Point,
    /// Solid volume at the last sample against `N_end Vp` (relative difference), if written.
    pub solid_rel: Option<f64>,
}

/// The value of the staircase `steps` (sorted by time) at `t`: the last value at a time
/// `<= t`, 0 before the first.
fn step_value(steps: &[Point], t: f64) -> f64 {
    let k = steps.partition_point(|p| p.0 <= t + 1e-12 * t.abs().max(1.0));
    if k == 0 {
        0.0
    } else {
        steps[k - 1].1
    }
}

/// Least-squares slope of `pts`.
fn slope(pts: &[Point]) -> Option<f64> {
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let (mt, mz) = pts
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0 / n, a.1 + p.1 / n));
    let (sxy, sxx) = pts.iter().fold((0.0, 0.0), |a, p| {
        (a.0 + (p.0 - mt) * (p.1 - mz), a.1 + (p.0 - mt) * (p.0 - mt))
    });
    (sxx > 0.0).then(|| sxy / sxx)
}

/// The point of `pts` with the largest `|value|`.
fn worst(pts: impl Iterator<Item = Point>) -> Option<Point> {
    pts.fold(None, |w: Option<Point>, p| match w {
        Some(q) if q.1.abs() >= p.1.abs() => Some(q),
        _ => Some(p),
    })
}

/// Analyses the series with the settings.
pub fn analyse(series: &Series, st: &Settings) -> Result<Analysis> {
    let s = &series.samples;
    let bad =
        |what: &str, v: f64| Error::Invalid(format!("{what} must be a positive number, got {v}"));
    if !(st.area > 0.0 && st.area.is_finite()) {
        return Err(bad("the cross-section area", st.area));
    }
    if !(st.particle_volume > 0.0 && st.particle_volume.is_finite()) {
        return Err(bad("the particle volume", st.particle_volume));
    }
    if !(st.final_window > 0.0 && st.final_window.is_finite()) {
        return Err(bad("the final window", st.final_window));
    }
    let (first, last) = (s[0], s[s.len() - 1]);
    let z0 = match st.initial_level {
        Some(z) => z,
        None => first.level,
    };
    if !z0.is_finite() {
        return Err(Error::Invalid(format!(
            "{}: no elevation at the first sample t = {}: pass --initial-level",
            series.path.display(),
            first.t
        )));
    }
    let (k, theory): (f64, Vec<Point>) = if st.solid_volume_theory {
        if let Some(p) = s.iter().find(|p| !p.solid.is_finite()) {
            return Err(Error::Invalid(format!(
                "{}: no solidVolume at t = {} (needed by the solid-volume theory)",
                series.path.display(),
                p.t
            )));
        }
        let solids: Vec<Point> = s.iter().map(|p| (p.t, p.solid)).collect();
        let k = if last.n > 0.0 {
            last.solid / (last.n * st.area)
        } else {
            st.particle_volume / st.area
        };
        let th = s
            .iter()
            .map(|p| (p.t, z0 + step_value(&solids, p.t - st.delay) / st.area))
            .collect();
        (k, th)
    } else {
        let k = st.particle_volume / st.area;
        let counts: Vec<Point> = s.iter().map(|p| (p.t, p.n)).collect();
        let th = s
            .iter()
            .map(|p| (p.t, z0 + k * step_value(&counts, p.t - st.delay)))
            .collect();
        (k, th)
    };
    let nominal = st.nominal.map(|nm| {
        s.iter()
            .map(|p| (p.t, z0 + k * nm.count(p.t - st.delay)))
            .collect::<Vec<_>>()
    });
    let measured: Vec<Point> = s
        .iter()
        .filter(|p| p.level.is_finite())
        .map(|p| (p.t, p.level))
        .collect();
    let deviation: Vec<Point> = s
        .iter()
        .zip(&theory)
        .filter(|(p, _)| p.level.is_finite())
        .map(|(p, th)| (p.t, p.level - th.1))
        .collect();

    // End of pouring: the first sample with the largest count.
    let n_max = s.iter().map(|p| p.n).fold(f64::NEG_INFINITY, f64::max);
    let pour_end = match st.pour_end {
        Some(t) => (t, false),
        None => (
            s.iter().find(|p| p.n >= n_max).map_or(last.t, |p| p.t),
            true,
        ),
    };
    let pour_window = (first.t, pour_end.0 + st.delay);
    let in_pour = |t: f64| t <= pour_window.1 + 1e-9;
    let pour_total = s.iter().filter(|p| in_pour(p.t)).count();
    let pour_dev: Vec<Point> = deviation.iter().copied().filter(|p| in_pour(p.0)).collect();
    let worst_during = worst(pour_dev.iter().copied());
    let mean_during = (!pour_dev.is_empty())
        .then(|| pour_dev.iter().map(|p| p.1).sum::<f64>() / pour_dev.len() as f64);
    let pour_meas: Vec<Point> = measured.iter().copied().filter(|p| in_pour(p.0)).collect();
    let pour_theory: Vec<Point> = theory
        .iter()
        .zip(s)
        .filter(|(th, p)| in_pour(th.0) && p.level.is_finite())
        .map(|(th, _)| *th)
        .collect();
    let rise_rate = slope(&pour_meas).zip(slope(&pour_theory));

    let final_window = (last.t - st.final_window, last.t);
    let in_final = |t: f64| t >= final_window.0 - 1e-9;
    let fin: Vec<f64> = s
        .iter()
        .filter(|p| in_final(p.t) && p.level.is_finite())
        .map(|p| p.level)
        .collect();
    let final_unmeasured = s
        .iter()
        .filter(|p| in_final(p.t) && !p.level.is_finite())
        .count();
    let final_stats = (!fin.is_empty()).then(|| {
        (
            fin.iter().sum::<f64>() / fin.len() as f64,
            fin.iter().copied().fold(f64::INFINITY, f64::min),
            fin.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        )
    });
    let (wave_after, settled_from) = match final_stats {
        Some((mean, _, _)) => {
            let after = measured.iter().filter(|p| p.0 > pour_window.1 + 1e-9);
            let wave = worst(after.map(|p| (p.0, p.1 - mean)));
            // The sample after the last one outside the band (the last sample if it is).
            let outside = |p: &Sample| p.level.is_nan() || (p.level - mean).abs() > st.settle_band;
            let settled = match s.iter().rposition(outside) {
                Some(i) => s.get(i + 1).map(|p| p.t),
                None => Some(first.t),
            };
            (wave, settled)
        }
        None => (None, None),
    };

    let v0 = first.liquid;
    if !(v0.is_finite() && v0 > 0.0) {
        return Err(Error::Invalid(format!(
            "{}: the liquid volume of the first sample is {v0}: no liquid",
            series.path.display()
        )));
    }
    let volume_rel: Vec<Point> = s.iter().map(|p| (p.t, (p.liquid - v0) / v0)).collect();
    let worst_volume = volume_rel
        .iter()
        .copied()
        .map(|p| {
            if p.1.is_nan() {
                (p.0, f64::INFINITY)
            } else {
                p
            }
        })
        .fold(
            (first.t, 0.0f64),
            |w: Point, p| if p.1.abs() > w.1.abs() { p } else { w },
        );
    let solid_rel = (last.solid.is_finite() && !st.solid_volume_theory).then(|| {
        let v = last.n * st.particle_volume;
        if v > 0.0 {
            (last.solid - v) / v
        } else {
            last.solid
        }
    });
    Ok(Analysis {
        solid_volume_theory: st.solid_volume_theory,
        samples: s.clone(),
        z0,
        z0_from_series: st.initial_level.is_none(),
        rise_per_grain: k,
        theory,
        nominal,
        measured,
        deviation,
        pour_window,
        pour_end,
        pour_samples: (pour_total, pour_total - pour_dev.len()),
        worst_during,
        mean_during,
        rise_rate,
        n_end: (last.n, n_max),
        theory_final: if st.solid_volume_theory {
            z0 + last.solid / st.area
        } else {
            z0 + k * last.n
        },
        final_window,
        final_stats,
        final_unmeasured,
        wave_after,
        settled_from,
        v0,
        volume_rel,
        worst_volume,
        solid_rel,
    })
}
