//! The report of `foamCompare pouring`: checks the settings, reads the series and the
//! insertion, analyses them, prints the INFO lines and writes the CSV and the plot; returns the
//! checks.

use crate::check::Check;
use crate::error::{Error, Result};
use crate::report::{folder_name, non_negative, out, positive};
use crate::{plot, pouring};
use cfdem_text::dict;
use std::io::Write;
use std::path::PathBuf;

/// The settings of `foamCompare pouring` (its `--help` describes each).
#[derive(Debug, Clone)]
pub struct Options {
    /// The series of the surface elevation probe
    /// (postProcessing/surfaceElevation/<startTime>/surfaceElevation.dat).
    pub series: PathBuf,
    /// The CFD case: its LIGGGHTS script (liggghtsScript of constant/couplingProperties)
    /// gives the defaults of --particle-diameter, --rate and --n-total.
    pub case: Option<PathBuf>,
    /// The probe (a column of the series) [default: the only one].
    pub probe: Option<String>,
    /// Initial free-surface level z0 [m] [default: the elevation of the first sample].
    pub initial_level: Option<f64>,
    /// Horizontal cross-section of the tank [m2].
    pub area: f64,
    /// Grain diameter [m] [default: radius of the particletemplate/sphere of the script].
    pub particle_diameter: Option<f64>,
    /// End of pouring [s] [default: the first sample with the largest particle count].
    pub pour_end: Option<f64>,
    /// Length of the final window the final level is averaged over [s].
    pub final_window: f64,
    /// Time a grain takes from its insertion to the liquid [s]: the theory is N(t - delay)
    /// and the pouring window ends delay after the end of pouring (0: inserted under water).
    pub delay: f64,
    /// Nominal insertion rate [grains/s] of the second reference line [default:
    /// particlerate of the script's insert/rate/region].
    pub rate: Option<f64>,
    /// Grains inserted in all by the nominal line [default: nparticles of the script].
    pub n_total: Option<f64>,
    /// Check the worst |level - theory| over the pouring window against this [m].
    pub tol_during: Option<f64>,
    /// Check the final level (mean over the final window) against --final-reference within
    /// this [m].
    pub tol_final: Option<f64>,
    /// Reference of the final level [m] [default: z0 + N_end Vp / A, N_end the particle
    /// count of the last sample].
    pub final_reference: Option<f64>,
    /// Check the worst relative change |V - V0| / V0 of the liquid volume against this.
    pub tol_volume: f64,
    /// Check how far alpha1 leaves [0, 1] over the run (the alphaMin/alphaMax columns of
    /// the series; FAIL without them) against this.
    pub tol_alpha_bound: Option<f64>,
    /// Theory from the solidVolume column of the series, z0 + V_s(t - delay) / A, instead
    /// of N(t - delay) Vp / A (grains of several sizes; the nominal line then uses the mean
    /// grain volume of the last sample).
    pub solid_volume_column: bool,
    /// Half width of the band around the final mean for the time the level settles [m]
    /// [default: --tol-final / 4, else 2.5e-4].
    pub settle_band: Option<f64>,
    /// Write the plot (elevation, deviation from the theory, liquid volume) to this PNG.
    pub png: Option<PathBuf>,
    /// Write the series with the theory to this CSV file.
    pub csv: Option<PathBuf>,
    /// Legend label of the run [default: the folder name of --case, else "measured"].
    pub label: Option<String>,
    /// Title of the plot [default: from the settings].
    pub title: Option<String>,
    /// TrueType font for the plot text [default: DejaVuSans from fonts-dejavu-core].
    pub font: Option<PathBuf>,
}

/// The largest excursion of alpha1 out of [0, 1] over the samples, max(alphaMax - 1,
/// -alphaMin, 0); a sample without the columns makes it fail.
pub fn alpha_bound_check(samples: &[pouring::Sample], tol: f64) -> Check {
    let name = "alpha_outside_0_1[cells,every_step]".to_string();
    let mut worst = 0.0_f64;
    for s in samples {
        if !(s.alpha_min.is_finite() && s.alpha_max.is_finite()) {
            return Check {
                note: Some(format!(
                    "{name}: no alphaMin/alphaMax at t = {} (series written by an older solver)",
                    s.t
                )),
                name,
                measured: f64::INFINITY,
                reference: 0.0,
                tol,
            };
        }
        worst = worst.max(s.alpha_max - 1.0).max(-s.alpha_min);
    }
    Check {
        name,
        measured: worst,
        reference: 0.0,
        tol,
        note: None,
    }
}

/// Validates the pouring run of `a`, the report written to `w`.
pub fn run(a: &Options, wr: &mut dyn Write) -> Result<Vec<Check>> {
    positive("--area", Some(a.area))?;
    positive("--final-window", Some(a.final_window))?;
    positive("--particle-diameter", a.particle_diameter)?;
    positive("--rate", a.rate)?;
    positive("--n-total", a.n_total)?;
    for (what, v) in [
        ("--delay", Some(a.delay)),
        ("--tol-during", a.tol_during),
        ("--tol-final", a.tol_final),
        ("--tol-volume", Some(a.tol_volume)),
        ("--tol-alpha-bound", a.tol_alpha_bound),
        ("--settle-band", a.settle_band),
    ] {
        non_negative(what, v)?;
    }
    if a.png.is_some() {
        plot::load_font(a.font.as_deref())?;
    }
    // The insertion settings of the script, when the case is given.
    let (script, ins) = match &a.case {
        Some(c) => {
            let (p, i) = pouring::read_case_insertion(c)?;
            (Some(p), i)
        }
        None => (None, pouring::Insertion::default()),
    };
    let script_name = script
        .as_ref()
        .map_or("no LIGGGHTS script (no --case)".to_string(), |p| {
            p.display().to_string()
        });
    let d = match (a.particle_diameter, ins.diameter) {
        (Some(d), _) => d,
        (None, Some(d)) => d,
        (None, None) => {
            return Err(Error::Invalid(format!(
                "{script_name}: no `fix ... particletemplate/sphere ... radius constant R`: \
                 pass --particle-diameter"
            )))
        }
    };
    let vp = std::f64::consts::PI / 6.0 * d * d * d;
    let nominal = match (a.rate.or(ins.rate), a.n_total.or(ins.total)) {
        (Some(rate), Some(total)) => Some(pouring::Nominal {
            rate,
            total,
            start: 0.0,
        }),
        _ => {
            eprintln!(
                "warning: {script_name}: no insert/rate/region with particlerate and \
                 nparticles: no nominal line (pass --rate and --n-total)"
            );
            None
        }
    };
    let series = pouring::read_series(&a.series, a.probe.as_deref())?;
    let st = pouring::Settings {
        initial_level: a.initial_level,
        area: a.area,
        particle_volume: vp,
        pour_end: a.pour_end,
        final_window: a.final_window,
        delay: a.delay,
        nominal,
        settle_band: a
            .settle_band
            .or(a.tol_final.map(|t| 0.25 * t))
            .unwrap_or(2.5e-4),
        solid_volume_theory: a.solid_volume_column,
    };
    let an = pouring::analyse(&series, &st)?;
    let s = &series.samples;
    let (first, last) = (s[0], s[s.len() - 1]);
    out!(
        wr,
        "foamCompare pouring: {}, probe {} (probes: {}), {} samples, t = [{}, {}] s",
        a.series.display(),
        series.probe,
        series.probes.join(" "),
        s.len(),
        first.t,
        last.t
    );
    out!(
        wr,
        "grains: d = {d} m ({}), Vp = {vp:.6e} m3{}; tank cross-section A = {} m2: rise per \
         grain Vp/A = {:.6e} m",
        if a.particle_diameter.is_some() {
            "--particle-diameter".to_string()
        } else {
            script_name.clone()
        },
        ins.density
            .map_or(String::new(), |r| format!(", rho_p = {r} kg/m3")),
        a.area,
        an.rise_per_grain
    );
    let rise_end = an.rise_per_grain * an.n_end.0;
    if a.solid_volume_column {
        out!(
            wr,
            "INFO theory from the solidVolume column: z0 + V_s(t - delay)/A, V_s,end={:.6e} m3 \
             over N_end={} grains (mean grain volume {:.6e} m3, rise per grain {:.6e} m)",
            last.solid,
            an.n_end.0,
            an.rise_per_grain * a.area,
            an.rise_per_grain
        );
    }
    out!(
        wr,
        "INFO theory z0={:.6} m ({}) N_end={} N_max={} rise=N_end*Vp/A={:.6e} m final={:.6} m \
         delay={} s",
        an.z0,
        if an.z0_from_series {
            "first sample"
        } else {
            "--initial-level"
        },
        an.n_end.0,
        an.n_end.1,
        rise_end,
        an.theory_final,
        a.delay
    );
    if an.n_end.0 < an.n_end.1 {
        eprintln!(
            "warning: {} particles left the mesh after pouring (largest count {}, last {})",
            an.n_end.1 - an.n_end.0,
            an.n_end.1,
            an.n_end.0
        );
    }
    if let Some(nm) = &nominal {
        out!(
            wr,
            "INFO nominal rate={} grains/s total={} from t={} s to {:.6} s: rise rate {:.6e} m/s, \
             final {:.6} m (from {script_name}{})",
            nm.rate,
            nm.total,
            nm.start,
            nm.end(),
            nm.rate * an.rise_per_grain,
            an.z0 + nm.total * an.rise_per_grain,
            match (ins.every, ins.timestep) {
                (Some(k), Some(dt)) => format!(
                    ": {} grains every {k} DEM steps of {dt} s = {} s",
                    dict::fmt_g(nm.rate * k * dt),
                    dict::fmt_g(k * dt)
                ),
                _ => String::new(),
            }
        );
    }
    let (w0, w1) = an.pour_window;
    out!(
        wr,
        "INFO pouring window t=[{w0}, {w1:.6}] s (end of pouring {:.6} s{}{}): {} samples{}",
        an.pour_end.0,
        if an.pour_end.1 {
            ", first sample with the largest particle count"
        } else {
            ", --pour-end"
        },
        if a.delay > 0.0 {
            format!(", + delay {} s", a.delay)
        } else {
            String::new()
        },
        an.pour_samples.0,
        if an.pour_samples.1 > 0 {
            format!(", {} without an elevation", an.pour_samples.1)
        } else {
            String::new()
        }
    );
    if let (Some((t, dv)), Some(mean)) = (an.worst_during, an.mean_during) {
        out!(
            wr,
            "INFO level_during_pouring worst(z - theory)={:+.6e} m at t={t:.6} s, mean={:+.6e} m",
            dv,
            mean
        );
    }
    if let Some((m, th)) = an.rise_rate {
        out!(
            wr,
            "INFO rise_rate measured={m:.6e} m/s theory={th:.6e} m/s rel_error={:+.4e} \
             (least-squares slopes over the pouring window)",
            (m - th) / th
        );
    }
    let (f0, f1) = an.final_window;
    if let Some((mean, lo, hi)) = an.final_stats {
        out!(
            wr,
            "INFO final_level mean={mean:.6} m over t=[{f0:.6}, {f1}] s min={lo:.6} max={hi:.6} \
             (half peak-to-peak {:.3e} m) vs theory {:.6} m: {:+.4e} m",
            0.5 * (hi - lo),
            an.theory_final,
            mean - an.theory_final
        );
    }
    match (an.wave_after, an.settled_from) {
        (Some((t, w)), settled) => out!(
            wr,
            "INFO waves_after_pouring max|z - final mean|={:.6e} m at t={t:.6} s; within {} m \
             of the final mean from t={}",
            w.abs(),
            dict::fmt_g(st.settle_band),
            settled.map_or("never".to_string(), |t| format!("{t:.6} s"))
        ),
        (None, _) => out!(
            wr,
            "INFO waves_after_pouring: no sample after the pouring window"
        ),
    }
    let (tv, wv) = an.worst_volume;
    out!(
        wr,
        "INFO liquid_volume V0={:.9e} m3 (first sample) worst (V - V0)/V0={wv:+.6e} at t={tv:.6} s, \
         end {:+.6e}",
        an.v0,
        an.volume_rel.last().map_or(f64::NAN, |p| p.1)
    );
    if let Some(r) = an.solid_rel {
        out!(
            wr,
            "INFO solid_volume end={:.6e} m3 vs N_end Vp={:.6e} m3: {:+.4e} relative",
            last.solid,
            an.n_end.0 * vp,
            r
        );
    }

    if let Some(csv) = &a.csv {
        pouring::write_csv(csv, &series, &an)?;
        out!(wr, "wrote {}", csv.display());
    }
    let final_reference = a.final_reference.unwrap_or(an.theory_final);
    let label = a.label.clone().unwrap_or_else(|| {
        a.case
            .as_deref()
            .map_or("measured".to_string(), folder_name)
    });
    if let Some(png) = &a.png {
        let p = pouring::PouringPlot {
            title: a.title.clone().unwrap_or_else(|| {
                format!(
                    "Pouring: {} grains of d = {d} m into A = {} m², z0 = {} m, probe {}",
                    an.n_end.1, a.area, an.z0, series.probe
                )
            }),
            label: &label,
            tol_during: a.tol_during,
            final_check: a.tol_final.map(|t| (t, final_reference)),
            tol_volume: a.tol_volume,
            nominal_label: nominal.map(|nm| {
                format!(
                    "nominal {} grains/s, {} in all{}",
                    nm.rate,
                    nm.total,
                    if a.delay > 0.0 {
                        format!(", delay {} s", a.delay)
                    } else {
                        String::new()
                    }
                )
            }),
        };
        pouring::plot_pouring(png, &an, &p)?;
        out!(wr, "wrote {}", png.display());
    }

    let mut checks = Vec::new();
    if let Some(tol) = a.tol_during {
        let name = format!("level_during_pouring[{},t<={w1:.3}]", series.probe);
        checks.push(match an.worst_during {
            Some((_, dv)) if an.pour_samples.1 == 0 => Check {
                name,
                measured: dv.abs(),
                reference: 0.0,
                tol,
                note: None,
            },
            _ => Check {
                note: Some(format!(
                    "{name}: {} of {} samples of the pouring window have no elevation",
                    an.pour_samples.1, an.pour_samples.0
                )),
                name,
                measured: f64::INFINITY,
                reference: 0.0,
                tol,
            },
        });
    }
    if let Some(tol) = a.tol_final {
        let name = format!("final_level[{},mean t>={f0:.3}]", series.probe);
        checks.push(match an.final_stats {
            Some((mean, _, _)) if an.final_unmeasured == 0 => Check {
                name,
                measured: mean,
                reference: final_reference,
                tol,
                note: None,
            },
            _ => Check {
                note: Some(format!(
                    "{name}: {} samples of the final window have no elevation",
                    an.final_unmeasured
                )),
                name,
                measured: f64::INFINITY,
                reference: final_reference,
                tol,
            },
        });
    }
    checks.push(Check {
        name: "liquid_volume_rel_change[all]".into(),
        measured: wv.abs(),
        reference: 0.0,
        tol: a.tol_volume,
        note: None,
    });
    if let Some(tol) = a.tol_alpha_bound {
        checks.push(alpha_bound_check(&series.samples, tol));
    }
    Ok(checks)
}
