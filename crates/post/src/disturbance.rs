//! The self-induced disturbance of a held particle (tutorials/heldParticle): a particle
//! held in place in a uniform stream through a fully periodic box, two-way coupled, pushes
//! the fluid of its kernel cells back. Its undisturbed velocity is the stream's mean (the
//! box's mean fluid velocity, which the particle's drag slowly decelerates), so the measured
//! disturbance of the kernel velocity is `mean - u_cell` along the drag, and the
//! fluidVelocityModel's estimate `u_s` (track columns Usx Usy Usz) must match it.
//!
//! The mean is `sum eps_f U V / sum eps_f V` of the written fields (U, voidfraction; V from
//! `postProcess -func writeCellVolumes`); the track sample at each write time gives the force
//! (its direction: the drag, the only force without gravity), `u_cell = Uf - Us` and `Us`.

use super::case::Case;
use super::check::Check;
use super::report::out;
use super::settling::Track;
use super::{Error, Result};
use std::io::Write;
use std::path::PathBuf;

/// The disturbance at one write time, along the drag direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisturbanceRow {
    /// Time, s.
    pub t: f64,
    /// Mean fluid velocity of the box along the drag, m/s.
    pub mean: f64,
    /// Kernel (cell) velocity at the particle along the drag, m/s.
    pub u_cell: f64,
    /// Measured disturbance `mean - u_cell`, m/s.
    pub measured: f64,
    /// The model's estimate `Us` along the drag, m/s.
    pub model: f64,
    /// Drag force magnitude, N.
    pub force: f64,
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The rows of every write time after 0 that has a track sample within `tol_t` of it.
pub fn analyse(case: &Case, track: &Track, tol_t: f64) -> Result<Vec<DisturbanceRow>> {
    let geometry = case.geometry()?;
    let n = geometry.len();
    let mut rows = Vec::new();
    for t in case.times()?.iter().filter(|t| t.value > 0.0) {
        let Some(s) = track
            .samples
            .iter()
            .find(|s| (s.t - t.value).abs() <= tol_t)
        else {
            continue;
        };
        let (Some(f), Some(uf), Some(us)) = (s.force, s.uf, s.us) else {
            return Err(Error::Invalid(format!(
                "{}: the track needs the columns Fx Fy Fz Ufx Ufy Ufz Usx Usy Usz",
                track.path.display()
            )));
        };
        let u = super::foamfile::read_field(&case.field_path(t, "U"))?.vectors(n)?;
        let eps_path = case.field_path(t, "voidfraction");
        let eps = if eps_path.is_file() {
            case.scalar_field(t, "voidfraction", n)?
        } else {
            vec![1.0; n]
        };
        let fm = dot(f, f).sqrt();
        if fm == 0.0 {
            continue;
        }
        let e = f.map(|c| c / fm);
        let (mut num, mut den) = (0.0, 0.0);
        for ((uc, ec), vc) in u.iter().zip(&eps).zip(&geometry.volumes) {
            num += ec * vc * dot(*uc, e);
            den += ec * vc;
        }
        let mean = num / den;
        let u_cell = dot(uf, e) - dot(us, e);
        rows.push(DisturbanceRow {
            t: t.value,
            mean,
            u_cell,
            measured: mean - u_cell,
            model: dot(us, e),
            force: fm,
        });
    }
    Ok(rows)
}

/// The settings of `foamCompare disturbance` (its `--help` describes each).
#[derive(Debug, Clone)]
pub struct Options {
    /// The case (fields U, voidfraction, V; the track postProcessing/particles/0/particleTrack.dat).
    pub case: PathBuf,
    /// Check the write times from this one on.
    pub from: f64,
    /// Largest accepted |model / measured - 1| over the checked write times.
    pub tol: f64,
    /// Name of the check (CHECK disturbance[NAME]).
    pub name: String,
}

/// The self-disturbance check of `a`, the report written to `w`.
pub fn run(a: &Options, wr: &mut dyn Write) -> Result<Vec<Check>> {
    let case = Case::open(&a.case)?;
    let track = super::settling::read_track(
        &a.case.join("postProcessing/particles/0/particleTrack.dat"),
        None,
    )?;
    let rows = analyse(&case, &track, 1e-9)?;
    out!(wr, "foamCompare disturbance: {}", a.case.display());
    out!(wr, "# t mean u_cell measured model model/measured F");
    let mut worst: f64 = 0.0;
    let mut n = 0;
    for r in &rows {
        let ratio = r.model / r.measured;
        out!(
            wr,
            "{:.6} {:.9e} {:.9e} {:.9e} {:.9e} {:.6} {:.6e}",
            r.t,
            r.mean,
            r.u_cell,
            r.measured,
            r.model,
            ratio,
            r.force
        );
        if r.t >= a.from - 1e-12 {
            n += 1;
            worst = worst.max(if ratio.is_finite() {
                (ratio - 1.0).abs()
            } else {
                f64::INFINITY
            });
        }
    }
    let note =
        (n == 0).then(|| format!("no write time from t = {} on with a track sample", a.from));
    Ok(vec![Check {
        name: format!("disturbance[{},t>={}]", a.name, a.from),
        measured: if n == 0 { f64::INFINITY } else { worst },
        reference: 0.0,
        tol: a.tol,
        note,
    }])
}
