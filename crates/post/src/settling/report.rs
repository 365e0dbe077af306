//! The report of `foamCompare settling`: checks the settings, reads the case and the track,
//! analyses it, prints the INFO lines and writes the CSV and the plot; returns the checks.

use crate::check::Check;
use crate::error::{Error, Result};
use crate::report::{folder_name, out, positive, rel_check};
use crate::{plot, settling};
use cfdem_text::dict;
use std::io::Write;
use std::path::PathBuf;

/// The settings of `foamCompare settling` (its `--help` describes each).
#[derive(Debug, Clone)]
pub struct Options {
    /// The particle track written by cfdemSolverVOF
    /// (postProcessing/particles/<startTime>/particleTrack.dat).
    pub track: PathBuf,
    /// The CFD case: constant/couplingProperties (drag law, LIGGGHTS script),
    /// constant/transportProperties (rho, nu of the phases) and constant/g.
    pub case: PathBuf,
    /// Relative tolerance of the terminal velocity check (e.g. 0.01 one-way, 0.05 two-way).
    pub tol: f64,
    /// Particle diameter [m] [default: `set ... diameter D` of the LIGGGHTS script].
    pub diameter: Option<f64>,
    /// Particle density [kg/m3] [default: `set ... density RHO` of the LIGGGHTS script].
    pub density: Option<f64>,
    /// The LIGGGHTS script [default: liggghtsScript of couplingProperties].
    pub dem_script: Option<PathBuf>,
    /// The particle of the track [default: the only one].
    pub id: Option<i64>,
    /// Height of the initial free surface [m]: the particle is released in the gas (second
    /// phase) above the liquid (first phase); the terminal velocity is measured in the
    /// liquid and its reference history starts at the measured entry.
    pub surface: Option<f64>,
    /// Height of the floor [m].
    pub floor: f64,
    /// The window ends before the centre comes this close to the floor [m] [default: 1.5 d].
    pub floor_clearance: Option<f64>,
    /// The window starts at the first sample within this fraction of the plateau speed (the
    /// median speed of the later half of the candidate samples).
    pub window_tol: f64,
    /// Fewest samples in the window.
    pub min_window: usize,
    /// Release time [s] (the particle is at rest then).
    pub release_time: f64,
    /// Release height of the centre [m] [default: create_atoms of the LIGGGHTS script, else
    /// the first sample].
    pub release_height: Option<f64>,
    /// Also check that the particle ends at rest on the floor: |v| at the last sample and
    /// the centre at d/2 above the floor.
    pub check_rest: bool,
    /// Largest |v| [m/s] at the last sample for the rest check.
    pub rest_speed: f64,
    /// Relative tolerance of the rest height d/2.
    pub rest_height_tol: f64,
    /// Gravity [m/s^2] [default: |g| of constant/g, else 9.81]; it must point along -z.
    pub g: Option<f64>,
    /// Write the plot (speed, zoom on the window, height) to this PNG file.
    pub png: Option<PathBuf>,
    /// Write the measured and reference speeds to this CSV file.
    pub csv: Option<PathBuf>,
    /// Legend label of the run [default: the case folder name].
    pub label: Option<String>,
    /// TrueType font for the plot text [default: DejaVuSans from fonts-dejavu-core].
    pub font: Option<PathBuf>,
}

/// Validates the settling run of `a`, the report written to `w`.
pub fn run(a: &Options, wr: &mut dyn Write) -> Result<Vec<Check>> {
    for (what, v) in [
        ("--tol", a.tol),
        ("--window-tol", a.window_tol),
        ("--rest-speed", a.rest_speed),
        ("--rest-height-tol", a.rest_height_tol),
    ] {
        if !(v >= 0.0 && v.is_finite()) {
            return Err(Error::Invalid(format!(
                "{what} must be a finite number >= 0, got {v}"
            )));
        }
    }
    if a.png.is_some() {
        plot::load_font(a.font.as_deref())?;
    }
    let cs = settling::read_case(&a.case)?;
    let script = a.dem_script.clone().or_else(|| cs.liggghts_script.clone());
    let dem = match &script {
        Some(p) if p.is_file() => settling::read_dem_script(p)?,
        Some(p) if a.diameter.is_none() || a.density.is_none() => {
            return Err(Error::Missing {
                path: p.clone(),
                msg: "no LIGGGHTS script to read the particle's diameter and density from: \
                      pass --diameter and --density (or --dem-script)"
                    .into(),
            })
        }
        _ => settling::DemParticle::default(),
    };
    let script_name = script
        .as_ref()
        .map(|p| p.display().to_string())
        .unwrap_or_else(|| "the LIGGGHTS script".into());
    let from_script = |v: Option<f64>, opt: Option<f64>, what: &str| -> Result<(f64, String)> {
        match (opt, v) {
            (Some(x), _) => Ok((x, "--".to_string() + what)),
            (None, Some(x)) => Ok((x, script_name.clone())),
            (None, None) => Err(Error::Invalid(format!(
                "{script_name}: no `set ... {what} X` with a number: pass --{what}"
            ))),
        }
    };
    let (d, d_from) = from_script(dem.diameter, a.diameter, "diameter")?;
    let (rho_p, rho_from) = from_script(dem.density, a.density, "density")?;
    positive("--diameter", Some(d))?;
    positive("--density", Some(rho_p))?;
    let g = match positive("--g", a.g)? {
        Some(g) => g,
        None => match cs.g {
            Some(v) => {
                let mag = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                if !(v[2] < 0.0 && v[0].abs() + v[1].abs() <= 1e-9 * mag) {
                    return Err(Error::Invalid(format!(
                        "{}: gravity ({} {} {}) must point along -z",
                        a.case.join("constant/g").display(),
                        v[0],
                        v[1],
                        v[2]
                    )));
                }
                mag
            }
            None => 9.81,
        },
    };
    let liquid = cs.phases[0].clone();
    let gas = cs.phases.get(1).cloned();
    if a.surface.is_some() && gas.is_none() {
        return Err(Error::Invalid(format!(
            "--surface needs two phases in {}",
            a.case.join("constant/transportProperties").display()
        )));
    }
    let st = settling::Settings {
        d,
        rho_p,
        g,
        liquid: liquid.clone(),
        gas: gas.clone(),
        surface: a.surface,
        floor: a.floor,
        floor_clearance: a.floor_clearance.unwrap_or(1.5 * d),
        window_tol: a.window_tol,
        min_window: a.min_window.max(2),
        release_time: a.release_time,
        release_height: a.release_height.or(dem.position.map(|p| p[2])),
        drag: cs.drag.clone(),
        force_props: cs.force_props,
    };
    let track = settling::read_track(&a.track, a.id)?;
    let an = settling::analyse(&track, &st)?;

    let s = &track.samples;
    let coupling = match cs.mom_couple.as_deref() {
        Some("off") => "off (one-way)".to_string(),
        Some(m) => format!("{m} (two-way)"),
        None => "not given".to_string(),
    };
    out!(
        wr,
        "foamCompare settling: {}, particle {} of {}, {} samples, t = [{}, {}] s",
        a.track.display(),
        track.id,
        track.ids.len(),
        s.len(),
        s[0].t,
        s[s.len() - 1].t
    );
    out!(
        wr,
        "case {}: forceModels ({}), drag {}, momCoupleModel {}, voidFractionModel {}",
        a.case.display(),
        cs.force_models.join(" "),
        an.drag_label,
        coupling,
        cs.void_fraction.as_deref().unwrap_or("not given")
    );
    if !cs.force_models.iter().any(|m| m == "gradPForce") {
        eprintln!(
            "warning: no gradPForce in forceModels: the run has no buoyancy, the reference \
             (net weight (rho_p - rho_f) Vp g) has"
        );
    }
    out!(
        wr,
        "particle: d = {d} m ({d_from}), rho_p = {rho_p} kg/m3 ({rho_from}); g = {g} m/s2; \
         fluid {}: rho = {} kg/m3, mu = {:.6e} Pa s{}",
        an.fluid.name,
        an.fluid.rho,
        an.fluid.mu(),
        match (&gas, a.surface) {
            (Some(gp), Some(zs)) => format!(
                " below the surface z = {zs} m, {} above: rho = {} kg/m3, mu = {:.6e} Pa s",
                gp.name,
                gp.rho,
                gp.mu()
            ),
            _ => String::new(),
        }
    );
    let w = an.window;
    out!(
        wr,
        "INFO window t=[{:.6}, {:.6}] s samples={} z=[{:.6}, {:.6}] m: {} to the plateau {:.6e} m/s \
         (median speed of the later half of the samples {} with z - floor > {} m before any \
         floor contact), from the first sample within {} % of it to the last one",
        w.t0,
        w.t1,
        w.last - w.first + 1,
        s[w.last].x[2],
        s[w.first].x[2],
        if an.from_below { "accelerating" } else { "decelerating" },
        an.plateau,
        if a.surface.is_some() { "below the surface" } else { "after the release" },
        st.floor_clearance,
        100.0 * st.window_tol
    );
    if let Some(e) = &an.entry {
        let fmt = |r: Option<(f64, f64)>| {
            r.map_or("not reached".into(), |(t, v)| {
                format!("t={t:.6} s v={v:.6} m/s")
            })
        };
        out!(
        wr,
            "INFO surface_entry t={:.6} s v={:.6} m/s (centre at z = {} m; {} in {} at eps={:.4}: {}; \
             SchillerNaumannDrag: {}; free fall: t={:.6} s v={:.6} m/s)",
            e.t,
            e.speed,
            a.surface.unwrap_or_default(),
            an.drag_label,
            gas.as_ref().map_or("gas", |g| g.name.as_str()),
            e.eps_gas,
            fmt(e.reference),
            fmt(e.reference_sn),
            e.free_fall.0,
            e.free_fall.1
        );
        if let Some((_, v)) = e.reference {
            out!(
                wr,
                "INFO surface_entry_speed_rel_error={:+.4e} (measured vs {} in the gas)",
                (e.speed - v) / v,
                an.drag_label
            );
        }
    }
    let rel = (an.v_measured - an.v_ref) / an.v_ref;
    out!(
        wr,
        "INFO terminal_velocity measured={:.6e} m/s reference={:.6e} m/s rel_error={:+.4e} \
         (Re = {:.4}; {} at eps={:.6}, u_f = 0)",
        an.v_measured,
        an.v_ref,
        rel,
        an.re_measured,
        an.drag_label,
        an.eps_mean
    );
    out!(
        wr,
        "INFO schiller_naumann v_t={:.6e} m/s measured_deviation={:+.4e}",
        an.v_sn,
        (an.v_measured - an.v_sn) / an.v_sn
    );
    out!(
        wr,
        "INFO {}_at_eps=1 v_t={:.6e} m/s (model.md table)",
        an.drag_label,
        an.v_ref_eps1
    );
    out!(
        wr,
        "INFO mean_eps={:.6}{}",
        an.eps_mean,
        if an.has_eps {
            ""
        } else {
            " (no eps column: 1 assumed)"
        }
    );
    match (an.uf_z_mean, an.slip_mean) {
        (Some(uf), Some(slip)) => {
            out!(
        wr,
                "INFO fluid_velocity_at_particle mean_Ufz={:+.6e} m/s ({:+.3} % of the reference v_t)",
                uf,
                100.0 * uf / an.v_ref
            );
            out!(
        wr,
                "INFO slip_velocity mean(Ufz - vz)={:.6e} m/s rel_error={:+.4e} vs the reference v_t",
                slip,
                (slip - an.v_ref) / an.v_ref
            );
        }
        _ => out!(
            wr,
            "INFO fluid_velocity_at_particle: no Ufx Ufy Ufz columns in the track"
        ),
    }
    if let Some(r) = an.force_over_weight {
        out!(
            wr,
            "INFO force_balance mean_Fz/(m g)={r:.6} (1 at the terminal velocity)"
        );
    }
    out!(
        wr,
        "INFO window_speeds first={:.6e} last={:.6e} min={:.6e} max={:.6e} m/s (drift {:+.3} % of the mean)",
        an.v_first_last.0,
        an.v_first_last.1,
        an.v_min_max.0,
        an.v_min_max.1,
        100.0 * (an.v_first_last.1 - an.v_first_last.0) / an.v_measured
    );
    if let Some(l) = &an.landing {
        // At rest from the sample after the last one moving faster than --rest-speed.
        let mag = |v: &[f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        let rest_from = match s.iter().rposition(|p| mag(&p.v) >= a.rest_speed) {
            Some(k) if k + 1 < s.len() => format!("{:.6} s", s[k + 1].t),
            Some(_) => "never".to_string(),
            None => format!("{:.6} s", s[0].t),
        };
        out!(
            wr,
            "INFO landing t={:.6} s impact_speed={:.6e} m/s rebounds={} min_|vz|_after={:.3e} m/s \
             at_rest(|v|<{})_from={} end: z-floor={:.6e} m |v|={:.3e} m/s",
            l.t,
            l.impact_speed,
            l.rebounds,
            l.min_abs_vz,
            a.rest_speed,
            rest_from,
            l.z_end,
            l.speed_end
        );
    } else {
        let last = &s[s.len() - 1];
        out!(
            wr,
            "INFO no floor contact: the centre ends {:.6} m above the floor",
            last.x[2] - st.floor
        );
    }

    if let Some(csv) = &a.csv {
        settling::write_csv(csv, &track, &an)?;
        out!(wr, "wrote {}", csv.display());
    }
    let label = a.label.clone().unwrap_or_else(|| folder_name(&a.case));
    if let Some(png) = &a.png {
        let p = settling::SettlingPlot {
            title: format!(
                "Settling: d = {d} m, ρ_p = {rho_p} kg/m³ in {} (ρ = {} kg/m³, μ = {} Pa s)",
                an.fluid.name,
                an.fluid.rho,
                dict::fmt_g(an.fluid.mu())
            ),
            label: &label,
            tol: a.tol,
            surface: a.surface,
            floor: st.floor,
            floor_clearance: st.floor_clearance,
        };
        settling::plot_settling(png, &an, &p)?;
        out!(wr, "wrote {}", png.display());
    }

    let mut checks = vec![rel_check(
        format!(
            "terminal_velocity{}[{},eps={:.5}]",
            if a.surface.is_some() { "_liquid" } else { "" },
            an.drag_label,
            an.eps_mean
        ),
        an.v_measured,
        an.v_ref,
        a.tol,
    )];
    if a.check_rest {
        let half = 0.5 * d;
        match &an.landing {
            Some(l) => {
                checks.push(rel_check(
                    "rest_height_above_floor".into(),
                    l.z_end,
                    half,
                    a.rest_height_tol,
                ));
                checks.push(Check {
                    name: "rest_speed".into(),
                    measured: l.speed_end,
                    reference: 0.0,
                    tol: a.rest_speed,
                    note: None,
                });
            }
            None => {
                for name in ["rest_height_above_floor", "rest_speed"] {
                    checks.push(Check {
                        name: name.into(),
                        measured: f64::INFINITY,
                        reference: if name == "rest_speed" { 0.0 } else { half },
                        tol: if name == "rest_speed" {
                            a.rest_speed
                        } else {
                            a.rest_height_tol * half
                        },
                        note: Some(format!(
                            "{name}: the particle never reached the floor: run the case longer"
                        )),
                    });
                }
            }
        }
    }
    Ok(checks)
}
