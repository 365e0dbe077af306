//! The report of `foamCompare ergun` and `foamCompare fluidisation`: checks the settings, reads
//! the bed and the write times, compares the pressure drop with the laws, prints the INFO lines
//! and writes the CSV and the plot; returns the checks.

use crate::check::Check;
use crate::error::{Error, Result};
use crate::report::{out, positive, Pair};
use crate::{ergun, plot, settling};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The outputs of the packed-bed commands (`ergun`, `fluidisation`).
#[derive(Debug, Clone)]
pub struct BedOutputs {
    /// The plot of Δp against U_s (PNG).
    pub png: Option<PathBuf>,
    /// The samples (CSV).
    pub csv: Option<PathBuf>,
    /// TrueType font for the plot text.
    pub font: Option<PathBuf>,
}

/// The settings of `foamCompare ergun` (its `--help` describes each).
#[derive(Debug, Clone)]
pub struct ErgunOptions {
    /// The CFD case: constant/ (drag law, liquid, g), cell volumes and centres, write times
    /// with p_rgh, voidfraction and U.
    pub case: PathBuf,
    /// The LIGGGHTS data file of the grains (write_data, atom style granular).
    pub grains: PathBuf,
    /// Heights [m] of the two pressure taps inside the bed (the nearest cell layers).
    pub taps: Pair,
    /// Check the pressure drop against Ergun's at the write time whose Re is nearest RE
    /// (within 20 % of it), relative tolerance TOL. Repeatable.
    pub check_ergun: Vec<Pair>,
    /// The same against the fixed-bed value of the run's own drag law. Repeatable.
    pub check_law: Vec<Pair>,
    pub out: BedOutputs,
}

/// The settings of `foamCompare fluidisation` (its `--help` describes each).
#[derive(Debug, Clone)]
pub struct FluidisationOptions {
    /// The CFD case (as for `ergun`).
    pub case: PathBuf,
    /// The LIGGGHTS data file of the grains (write_data, atom style granular).
    pub grains: PathBuf,
    /// Heights [m] of two taps inside the fixed bed: its mean eps_f at the first write time
    /// with inflow.
    pub taps: Pair,
    /// Heights [m] of the taps under and over the (expanded) bed: the pressure drop across it.
    pub span: Pair,
    /// Relative tolerance of U_mf against Wen & Yu.
    pub tol_umf: f64,
    /// Only write times t >= T count (e.g. the end of a settling period without inflow).
    pub start: f64,
    pub out: BedOutputs,
}

/// What the packed-bed checks read from a case's constant/ files.
struct BedSetup {
    /// The liquid (the first phase).
    liquid: ergun::Liquid,
    /// The drag law's display name.
    label: String,
    /// The run's drag law.
    law: Box<dyn cfdem_models::forces::ForceModel>,
    /// Di Felice's (model A).
    di_felice: Box<dyn cfdem_models::forces::ForceModel>,
}

/// The [`BedSetup`] of the case `dir`.
fn bed_setup(dir: &Path) -> Result<BedSetup> {
    use cfdem_models::forces::{new_model, ForceProps};
    let cs = settling::read_case(dir)?;
    let liquid = ergun::Liquid {
        rho: cs.phases[0].rho,
        mu: cs.phases[0].mu(),
    };
    let model = |name: &str, props: &ForceProps| {
        new_model(name, props).map_err(|e| Error::Invalid(e.to_string()))
    };
    let law = model(&cs.drag, &cs.force_props)?;
    let di_felice = model("DiFeliceDrag", &ForceProps::default())?;
    Ok(BedSetup {
        liquid,
        label: settling::drag_label(&cs.drag, &cs.force_props),
        law,
        di_felice,
    })
}

fn write_csv(path: &Path, header: &str, rows: &[String]) -> Result<()> {
    let mut text = format!("{header}\n");
    for r in rows {
        text += r;
        text.push('\n');
    }
    std::fs::write(path, text).map_err(|e| Error::io(path, e))
}

/// The fixed-bed pressure drop of `a`, the report written to `w`.
pub fn run_ergun(a: &ErgunOptions, wr: &mut dyn Write) -> Result<Vec<Check>> {
    if a.out.png.is_some() {
        plot::load_font(a.out.font.as_deref())?;
    }
    let BedSetup {
        liquid,
        label,
        law,
        di_felice,
    } = bed_setup(&a.case)?;
    let grains = ergun::read_grains(&a.grains)?;
    let col = ergun::Column::open(&a.case)?;
    let taps = col.taps(a.taps.0, a.taps.1, "--taps")?;
    let laws = ergun::BedLaws {
        liquid,
        d: grains.d32,
        law: law.as_ref(),
        di_felice: di_felice.as_ref(),
    };
    let mut samples = Vec::new();
    for t in col.times()? {
        samples.push(ergun::bed_sample(
            &col.profile(&t)?,
            &col.layers,
            taps,
            &laws,
        ));
    }
    let (ha, hb) = (col.layers.h[taps.0], col.layers.h[taps.1]);
    out!(
        wr,
        "foamCompare ergun: {}, {} grains (d32 = {:.6e} m, rho_p = {:.6} kg/m3), liquid rho = {} \
         kg/m3, mu = {} Pa s; drag law {label}; taps: layers at {ha:.6} and {hb:.6} m \
         (L = {:.6} m); U_s from the top layer",
        a.case.display(),
        grains.n,
        grains.d32,
        grains.rho_p(),
        liquid.rho,
        liquid.mu,
        hb - ha
    );
    out!(wr, "t [s]  U_s [m/s]  Re  eps_f  dp [Pa]  Ergun [Pa] (dev)  {label} [Pa] (dev)  DiFeliceDrag-A [Pa] (dev)");
    let dev = |x: f64, r: f64| 100.0 * (x / r - 1.0);
    let mut rows = Vec::new();
    for s in &samples {
        out!(
        wr,
            "{:.4}  {:.6e}  {:.4}  {:.5}  {:.6e}  {:.6e} ({:+.2} %)  {:.6e} ({:+.2} %)  {:.6e} ({:+.2} %)",
            s.t,
            s.us,
            s.re,
            s.eps,
            s.dp,
            s.ergun,
            dev(s.dp, s.ergun),
            s.law,
            dev(s.dp, s.law),
            s.di_felice,
            dev(s.dp, s.di_felice)
        );
        rows.push(format!(
            "{},{},{},{},{},{},{},{}",
            s.t, s.us, s.re, s.eps, s.dp, s.ergun, s.law, s.di_felice
        ));
    }
    if let Some(p) = &a.out.csv {
        write_csv(p, "t,U_s,Re,eps_f,dp,dp_ergun,dp_law,dp_difelice", &rows)?;
    }
    let mut checks = Vec::new();
    for (specs, what) in [(&a.check_ergun, "ergun"), (&a.check_law, "law")] {
        for &ergun_args_spec in specs.iter() {
            let Pair(re, tol) = ergun_args_spec;
            let name = format!("{what}_dp_Re{re}");
            let best = samples
                .iter()
                .min_by(|x, y| (x.re / re - 1.0).abs().total_cmp(&(y.re / re - 1.0).abs()));
            checks.push(match best {
                Some(s) if (s.re / re - 1.0).abs() <= 0.2 => {
                    let r = if what == "ergun" { s.ergun } else { s.law };
                    out!(
        wr,
                        "INFO {name}: t = {} s, Re = {:.4}, U_s = {:.6e} m/s, bed mean eps_f = {:.5} \
                         (taps {ha:.4}-{hb:.4} m), dp = {:.6e} Pa, Ergun {:.6e} Pa ({:+.2} %), \
                         {label} {:.6e} Pa ({:+.2} %), DiFeliceDrag-A {:.6e} Pa ({:+.2} %)",
                        s.t,
                        s.re,
                        s.us,
                        s.eps,
                        s.dp,
                        s.ergun,
                        dev(s.dp, s.ergun),
                        s.law,
                        dev(s.dp, s.law),
                        s.di_felice,
                        dev(s.dp, s.di_felice)
                    );
                    Check {
                        name,
                        measured: s.dp,
                        reference: r,
                        tol: tol * r.abs(),
                        note: None,
                    }
                }
                _ => Check {
                    note: Some(format!("{name}: no write time with Re within 20 % of {re}")),
                    name,
                    measured: f64::INFINITY,
                    reference: 0.0,
                    tol: 0.0,
                },
            });
        }
    }
    if let Some(p) = &a.out.png {
        ergun::plot_bed(p, &samples, hb - ha, &laws, &label, grains.n)?;
        out!(wr, "plot written to {}", p.display());
    }
    Ok(checks)
}

/// The fluidisation of `a`, the report written to `w`.
pub fn run_fluidisation(a: &FluidisationOptions, wr: &mut dyn Write) -> Result<Vec<Check>> {
    positive("--tol-umf", Some(a.tol_umf))?;
    if a.out.png.is_some() {
        plot::load_font(a.out.font.as_deref())?;
    }
    let BedSetup { liquid, label, .. } = bed_setup(&a.case)?;
    let grains = ergun::read_grains(&a.grains)?;
    let col = ergun::Column::open(&a.case)?;
    let taps = col.taps(a.taps.0, a.taps.1, "--taps")?;
    let span = col.taps(a.span.0, a.span.1, "--span")?;
    let times: Vec<_> = col
        .times()?
        .into_iter()
        .filter(|t| t.value >= a.start)
        .collect();
    if times.is_empty() {
        return Err(Error::Invalid(format!(
            "{}: no write time at t >= --start {}",
            a.case.display(),
            a.start
        )));
    }
    let d = grains.d32;
    let rho_p = grains.rho_p();
    let area = col.layers.area;
    let w = (grains.mass - liquid.rho * grains.volume) * col.g / area;
    let mut samples = Vec::new();
    let mut eps_bed = f64::NAN;
    let mut rows = Vec::new();
    for t in &times {
        let prof = col.profile(t)?;
        let (us, dp) = (prof.superficial(), prof.p[span.0] - prof.p[span.1]);
        if eps_bed.is_nan() && us > 0.0 {
            eps_bed = col.layers.span_mean(&prof.eps, taps.0, taps.1);
        }
        rows.push(format!("{},{},{},{}", t.value, us, dp, dp / w));
        samples.push((us, dp));
    }
    if let Some(p) = &a.out.csv {
        write_csv(p, "t,U_s,dp,dp_over_W", &rows)?;
    }
    let umf_wy = ergun::wen_yu_umf(d, rho_p, liquid, col.g);
    let umf_ergun = ergun::ergun_umf(eps_bed, d, liquid, grains.volume / area, w);
    out!(
        wr,
        "foamCompare fluidisation: {}, {} grains (d32 = {d:.6e} m, rho_p = {rho_p:.6} kg/m3), liquid \
         rho = {} kg/m3, mu = {} Pa s, drag law {label}; {} write times from t = {}; cross-section {area:.6e} \
         m2; pressure drop between the layers at {:.6} and {:.6} m",
        a.case.display(),
        grains.n,
        liquid.rho,
        liquid.mu,
        times.len(),
        a.start,
        col.layers.h[span.0],
        col.layers.h[span.1]
    );
    out!(
        wr,
        "INFO bed buoyant weight per area W = sum Vp (rho_p - rho_f) g / A = {w:.6e} Pa; bed mean \
         eps_f at the first write time with inflow = {eps_bed:.5} (taps {:.4}-{:.4} m)",
        col.layers.h[taps.0],
        col.layers.h[taps.1]
    );
    let ar = d.powi(3) * liquid.rho * (rho_p - liquid.rho) * col.g / (liquid.mu * liquid.mu);
    out!(
        wr,
        "INFO Wen & Yu: Ar = {ar:.6e}, Re_mf = {:.5}, U_mf = {umf_wy:.6e} m/s; Ergun at the bed's \
         eps_f: U_mf = {umf_ergun:.6e} m/s ({:+.2} % from Wen & Yu)",
        liquid.rho * umf_wy * d / liquid.mu,
        100.0 * (umf_ergun / umf_wy - 1.0)
    );
    let plateau: Vec<f64> = samples
        .iter()
        .filter(|s| s.0 > 1.2 * umf_wy.max(umf_ergun))
        .map(|s| s.1)
        .collect();
    if !plateau.is_empty() {
        let n = plateau.len() as f64;
        let mean = plateau.iter().sum::<f64>() / n / w;
        let sd = (plateau.iter().map(|p| (p / w - mean).powi(2)).sum::<f64>() / n).sqrt();
        out!(
            wr,
            "INFO dp / W at U_s > 1.2 max(U_mf Wen & Yu, Ergun) ({} samples): mean {mean:.5}, \
             standard deviation {sd:.5}",
            plateau.len()
        );
    }
    if let Some(first) = samples.iter().find(|s| s.1 >= 0.8 * w) {
        out!(
        wr,
            "INFO the fixed-bed branch ends at the first sample with dp >= 0.8 W: U_s = {:.6e} m/s \
             ({:.3} U_mf Wen & Yu), dp = {:.4} W",
            first.0,
            first.0 / umf_wy,
            first.1 / w
        );
    }
    let fit = ergun::umf_from_fit(&samples, w);
    let check = match fit {
        Some((umf, [ka, kb], n, dropped)) => {
            out!(
        wr,
                "INFO measured U_mf = {umf:.6e} m/s (Re_mf = {:.5}): fit dp = {ka:.6e} U + {kb:.6e} \
                 U^2 of the fixed-bed branch ({n} samples, {dropped} spikes dropped); {:+.2} % from \
                 Wen & Yu, {:+.2} % from Ergun at eps_f = {eps_bed:.5}",
                liquid.rho * umf * d / liquid.mu,
                100.0 * (umf / umf_wy - 1.0),
                100.0 * (umf / umf_ergun - 1.0)
            );
            Check {
                name: "U_mf_wen_yu".into(),
                measured: umf,
                reference: umf_wy,
                tol: a.tol_umf * umf_wy,
                note: None,
            }
        }
        None => Check {
            name: "U_mf_wen_yu".into(),
            note: Some(
                "U_mf_wen_yu: fewer than 3 samples on the fixed-bed branch (0 < dp < 0.8 W) to fit"
                    .into(),
            ),
            measured: f64::INFINITY,
            reference: umf_wy,
            tol: a.tol_umf * umf_wy,
        },
    };
    if let Some(p) = &a.out.png {
        let bed = ergun::FluidisedBed {
            liquid,
            d,
            eps: eps_bed,
            len: grains.volume / area / (1.0 - eps_bed),
            w,
            umf_wen_yu: umf_wy,
            umf: fit.map(|f| f.0),
        };
        ergun::plot_fluidisation(p, &samples, &bed, &label, grains.n)?;
        out!(wr, "plot written to {}", p.display());
    }
    Ok(vec![check])
}
