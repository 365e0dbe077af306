//! Packed-bed validation (tutorials/ergun): the pressure drop of liquid pushed up through a
//! bed of grains against Ergun's equation, and the minimum fluidisation velocity against
//! the Wen & Yu correlation.
//!
//! The case is a vertical column of equal horizontal cell layers ("vertical" is -g), the
//! grains those of a LIGGGHTS data file (`write_data`, atom style granular). At each write
//! time the volume-weighted layer means of `p_rgh`, `voidfraction` (eps_f) and the
//! superficial velocity `eps_f U . up` are taken; the superficial velocity of the run `U_s`
//! is that of the top layer (clear liquid at the outlet, where the cell velocity is the
//! flux: next to the bed the cell-centred velocity of a collocated solver is off the flux
//! by up to tens of per cent, see docs/coupling.md).
//!
//! - Fixed bed: the pressure drop between two taps inside the bed (the layers whose centres
//!   are nearest the given heights), `p_a - p_b`, against the gradient of a law at the mean
//!   eps_f of the span between them (trapezoid over the layer centres) times the distance.
//!   Laws: Ergun (1952), `-dp/dz = 150 mu (1 - eps)^2 U_s / (eps^3 d^2) + 1.75 rho (1 - eps)
//!   U_s^2 / (eps^3 d)`, and any drag model of `crates/models/src/forces` through the fixed-bed
//!   balance `-dp/dz = n K u / eps` with `n = (1 - eps) / Vp` and `u = U_s / eps` (the
//!   fluid's `-eps grad p` balances the drag `Ksl u`).
//! - Fluidisation: the pressure drop across the whole bed (taps under and over it) against
//!   the inflow while it is raised, the bed's buoyant weight per area
//!   `W = sum Vp_i (rho_p,i - rho_f) g / A`, and `U_mf` where the fixed-bed branch (the
//!   samples before `dp` first reaches `0.8 W`) reaches `W`: a robust least-squares fit
//!   `dp = a U + b U^2` (Ergun's form) solved for `dp = W` ([`umf_from_fit`]). Reference: Wen & Yu (1966),
//!   `Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7`, `Ar = d^3 rho_f (rho_p - rho_f) g / mu^2`.

mod report;
pub use report::*;

use super::case::{Case, CellGeometry, TimeDir};
use super::error::{Error, Result};
use super::foamfile;
use super::plot::{self, draw_line, key, legend_box, panel_xy, Area, Pen, COLOURS};
use cfdem_models::forces::{FluidAtParticle, ForceModel};
use plotters::prelude::*;
use std::f64::consts::PI;
use std::path::Path;

/// The grains of a LIGGGHTS data file.
#[derive(Debug, Clone, PartialEq)]
pub struct Grains {
    /// Number of grains.
    pub n: usize,
    /// Their total volume, m3.
    pub volume: f64,
    /// Their total mass, kg.
    pub mass: f64,
    /// Sauter mean diameter `sum d^3 / sum d^2`, m (the diameter of monodisperse grains).
    pub d32: f64,
}

impl Grains {
    /// Mean grain density, kg/m3.
    pub fn rho_p(&self) -> f64 {
        self.mass / self.volume
    }
}

/// Reads the `Atoms` section of a LIGGGHTS data file of atom style granular
/// (`id type diameter density x y z [ix iy iz]`).
pub fn read_grains(path: &Path) -> Result<Grains> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let invalid = |msg: String| Error::Invalid(format!("{}: {msg}", path.display()));
    let declared = text
        .lines()
        .find_map(|l| l.trim().strip_suffix("atoms")?.trim().parse::<usize>().ok())
        .ok_or_else(|| invalid("no `N atoms` header line (not a LIGGGHTS data file?)".into()))?;
    let mut lines = text.lines().skip_while(|l| !l.trim().starts_with("Atoms"));
    if lines.next().is_none() {
        return Err(invalid("no `Atoms` section".into()));
    }
    let (mut n, mut volume, mut mass, mut d3, mut d2) = (0, 0.0, 0.0, 0.0, 0.0);
    for line in lines.skip_while(|l| l.trim().is_empty()) {
        let cols: Vec<&str> = line.split_whitespace().collect();
        if cols.is_empty() {
            break;
        }
        let num = |i: usize| cols.get(i).and_then(|c| c.parse::<f64>().ok());
        let (Some(d), Some(rho)) = (num(2), num(3)) else {
            return Err(invalid(format!(
                "Atoms line `{line}`: expected `id type diameter density x y z` (atom style \
                 granular)"
            )));
        };
        if !(d > 0.0 && rho > 0.0) {
            return Err(invalid(format!(
                "Atoms line `{line}`: diameter and density must be > 0"
            )));
        }
        let vp = PI * d * d * d / 6.0;
        n += 1;
        volume += vp;
        mass += rho * vp;
        d3 += d * d * d;
        d2 += d * d;
    }
    if n == 0 || n != declared {
        return Err(invalid(format!("{declared} atoms declared, {n} read")));
    }
    Ok(Grains {
        n,
        volume,
        mass,
        d32: d3 / d2,
    })
}

/// The liquid: density (kg/m3) and dynamic viscosity (Pa s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Liquid {
    /// Density, kg/m3.
    pub rho: f64,
    /// Dynamic viscosity, Pa s.
    pub mu: f64,
}

/// Ergun's pressure gradient `-dp/dz`, Pa/m, at void fraction `eps` and superficial
/// velocity `us` through grains of diameter `d`.
pub fn ergun_gradient(eps: f64, us: f64, d: f64, l: Liquid) -> f64 {
    let s = 1.0 - eps;
    150.0 * l.mu * s * s * us / (eps.powi(3) * d * d)
        + 1.75 * l.rho * s * us * us.abs() / (eps.powi(3) * d)
}

/// The pressure gradient `-dp/dz`, Pa/m, of a fixed bed whose grains feel the drag `law`:
/// `n K u / eps` with `n = (1 - eps) / Vp` and the interstitial `u = U_s / eps`.
pub fn law_gradient(law: &dyn ForceModel, eps: f64, us: f64, d: f64, l: Liquid) -> f64 {
    let fluid = FluidAtParticle {
        u: [0.0, 0.0, us / eps],
        eps,
        rho: l.rho,
        mu: l.mu,
        ..FluidAtParticle::default()
    };
    let p = cfdem_models::forces::ParticleState {
        v: [0.0; 3],
        diameter: d,
    };
    let mut f = cfdem_models::forces::ParticleForce::default();
    law.add(&fluid, &p, &mut f);
    (1.0 - eps) / p.volume() * f.drag[2] / eps
}

/// Wen & Yu's minimum fluidisation velocity, m/s, of grains of diameter `d` and density
/// `rho_p` in `l` under gravity `g` (m/s2).
pub fn wen_yu_umf(d: f64, rho_p: f64, l: Liquid, g: f64) -> f64 {
    let ar = d.powi(3) * l.rho * (rho_p - l.rho) * g / (l.mu * l.mu);
    let re = (33.7f64.powi(2) + 0.0408 * ar).sqrt() - 33.7;
    re * l.mu / (l.rho * d)
}

/// The horizontal cell layers of a column mesh, bottom to top.
#[derive(Debug, Clone)]
pub struct Layers {
    /// Height (along -g) of each layer's cell centres, m.
    pub h: Vec<f64>,
    /// Cells of each layer.
    pub cells: Vec<Vec<usize>>,
    /// Volume of each layer, m3.
    pub volume: Vec<f64>,
    /// Cross-section of the column, m2 (layer volume / layer spacing).
    pub area: f64,
}

impl Layers {
    /// Groups the cells of `geo` by the height of their centres along `up`; fails unless
    /// the layers are equal and equally spaced (a uniform column).
    pub fn new(geo: &CellGeometry, up: [f64; 3]) -> Result<Layers> {
        let height = |c: &[f64; 3]| c[0] * up[0] + c[1] * up[1] + c[2] * up[2];
        let mut order: Vec<usize> = (0..geo.len()).collect();
        order.sort_by(|&a, &b| height(&geo.centres[a]).total_cmp(&height(&geo.centres[b])));
        let (lo, hi) = (
            height(&geo.centres[order[0]]),
            height(&geo.centres[order[order.len() - 1]]),
        );
        let tol = 1e-9 * (hi - lo).max(f64::MIN_POSITIVE);
        let mut layers = Layers {
            h: Vec::new(),
            cells: Vec::new(),
            volume: Vec::new(),
            area: 0.0,
        };
        for i in order {
            let h = height(&geo.centres[i]);
            if layers.h.last().is_none_or(|&l| h - l > tol) {
                layers.h.push(h);
                layers.cells.push(Vec::new());
                layers.volume.push(0.0);
            }
            let k = layers.h.len() - 1;
            layers.cells[k].push(i);
            layers.volume[k] += geo.volumes[i];
        }
        let n = layers.h.len();
        if n < 3 {
            return Err(Error::Invalid(format!(
                "the mesh has {n} cell layers along -g: a column of at least 3 is needed"
            )));
        }
        let dh = (layers.h[n - 1] - layers.h[0]) / (n - 1) as f64;
        let uniform = layers
            .h
            .windows(2)
            .all(|w| ((w[1] - w[0]) - dh).abs() <= 1e-6 * dh)
            && layers
                .volume
                .iter()
                .all(|v| (v - layers.volume[0]).abs() <= 1e-6 * layers.volume[0]);
        if !uniform {
            return Err(Error::Invalid(
                "the cell layers along -g are not equal and equally spaced: the column needs a \
                 uniform vertical grading"
                    .into(),
            ));
        }
        layers.area = layers.volume[0] / dh;
        Ok(layers)
    }

    /// The layer whose centre is nearest the height `z`.
    pub fn nearest(&self, z: f64) -> usize {
        (0..self.h.len())
            .min_by(|&a, &b| (self.h[a] - z).abs().total_cmp(&(self.h[b] - z).abs()))
            .expect("layers are not empty")
    }

    /// Volume-weighted mean of `f` over each layer.
    pub fn means(&self, geo: &CellGeometry, f: impl Fn(usize) -> f64) -> Vec<f64> {
        self.cells
            .iter()
            .zip(&self.volume)
            .map(|(cells, v)| cells.iter().map(|&c| geo.volumes[c] * f(c)).sum::<f64>() / v)
            .collect()
    }

    /// Trapezoid mean of the layer values `f` between the centres of layers `a < b`.
    pub fn span_mean(&self, f: &[f64], a: usize, b: usize) -> f64 {
        let s: f64 = (a..b)
            .map(|k| 0.5 * (f[k] + f[k + 1]) * (self.h[k + 1] - self.h[k]))
            .sum();
        s / (self.h[b] - self.h[a])
    }
}

/// The layer profiles of one write time.
#[derive(Debug, Clone)]
pub struct Profile {
    /// Time, s.
    pub t: f64,
    /// Layer means of p_rgh, Pa.
    pub p: Vec<f64>,
    /// Layer means of eps_f.
    pub eps: Vec<f64>,
    /// Layer means of the superficial velocity eps_f U . up, m/s.
    pub us: Vec<f64>,
}

impl Profile {
    /// The superficial velocity of the run: that of the top layer, m/s.
    pub fn superficial(&self) -> f64 {
        *self.us.last().expect("layers are not empty")
    }
}

/// The column of a case: its mesh layers, its liquid and gravity.
#[derive(Debug, Clone)]
pub struct Column {
    /// The case folder.
    pub case: Case,
    /// Cell geometry.
    pub geo: CellGeometry,
    /// The layers.
    pub layers: Layers,
    /// Unit vector against gravity.
    pub up: [f64; 3],
    /// |g|, m/s2.
    pub g: f64,
}

impl Column {
    /// Opens the case `dir` (needs `constant/g` and the cell volumes and centres).
    pub fn open(dir: &Path) -> Result<Column> {
        let case = Case::open(dir)?;
        let g = case.gravity()?.ok_or_else(|| Error::Missing {
            path: dir.join("constant").join("g"),
            msg: "no gravity file: the vertical is -g".into(),
        })?;
        let mag = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
        if mag <= 0.0 {
            return Err(Error::Invalid(format!(
                "{}: g = 0: no vertical direction",
                dir.join("constant/g").display()
            )));
        }
        let up = [-g[0] / mag, -g[1] / mag, -g[2] / mag];
        let geo = case.geometry()?;
        let layers = Layers::new(&geo, up)?;
        Ok(Column {
            case,
            geo,
            layers,
            up,
            g: mag,
        })
    }

    /// The write times after 0 that hold p_rgh, voidfraction and U.
    pub fn times(&self) -> Result<Vec<TimeDir>> {
        let times: Vec<TimeDir> = self
            .case
            .times()?
            .into_iter()
            .filter(|t| t.value > 0.0)
            .filter(|t| {
                ["p_rgh", "voidfraction", "U"]
                    .iter()
                    .all(|f| self.case.field_path(t, f).is_file())
            })
            .collect();
        if times.is_empty() {
            return Err(Error::Missing {
                path: self.case.root.clone(),
                msg: "no write time after 0 with p_rgh, voidfraction and U: run the case first"
                    .into(),
            });
        }
        Ok(times)
    }

    /// The layer profiles at time `t`.
    pub fn profile(&self, t: &TimeDir) -> Result<Profile> {
        let n = self.geo.len();
        let p = self.case.scalar_field(t, "p_rgh", n)?;
        let eps = self.case.scalar_field(t, "voidfraction", n)?;
        let u = foamfile::read_field(&self.case.field_path(t, "U"))?.vectors(n)?;
        let up = self.up;
        Ok(Profile {
            t: t.value,
            p: self.layers.means(&self.geo, |c| p[c]),
            eps: self.layers.means(&self.geo, |c| eps[c]),
            us: self.layers.means(&self.geo, |c| {
                eps[c] * (u[c][0] * up[0] + u[c][1] * up[1] + u[c][2] * up[2])
            }),
        })
    }

    /// The layers nearest the heights `za < zb`; fails unless they are distinct, in order.
    pub fn taps(&self, za: f64, zb: f64, what: &str) -> Result<(usize, usize)> {
        let (a, b) = (self.layers.nearest(za), self.layers.nearest(zb));
        if a >= b {
            return Err(Error::Invalid(format!(
                "{what} {za}:{zb}: both heights fall in layer {a} or out of order (layer centres \
                 {:.6} ... {:.6} m)",
                self.layers.h[0],
                self.layers.h[self.layers.h.len() - 1]
            )));
        }
        Ok((a, b))
    }
}

/// A fixed-bed sample: the pressure drop between the taps and the laws' values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BedSample {
    /// Time, s.
    pub t: f64,
    /// Superficial velocity, m/s.
    pub us: f64,
    /// Particle Reynolds number `rho U_s d / mu`.
    pub re: f64,
    /// Mean eps_f between the taps.
    pub eps: f64,
    /// Measured pressure drop between the taps, Pa.
    pub dp: f64,
    /// Ergun's, Pa.
    pub ergun: f64,
    /// The run's drag law's fixed-bed value, Pa.
    pub law: f64,
    /// Di Felice's fixed-bed value, Pa.
    pub di_felice: f64,
}

/// What a fixed-bed sample needs besides the profile.
pub struct BedLaws<'a> {
    /// The liquid.
    pub liquid: Liquid,
    /// Grain diameter, m.
    pub d: f64,
    /// The run's drag law.
    pub law: &'a dyn ForceModel,
    /// Di Felice's drag law.
    pub di_felice: &'a dyn ForceModel,
}

/// The fixed-bed sample of `prof` between the tap layers `a < b` of `layers`.
pub fn bed_sample(
    prof: &Profile,
    layers: &Layers,
    (a, b): (usize, usize),
    m: &BedLaws,
) -> BedSample {
    let us = prof.superficial();
    let eps = layers.span_mean(&prof.eps, a, b);
    let len = layers.h[b] - layers.h[a];
    BedSample {
        t: prof.t,
        us,
        re: m.liquid.rho * us * m.d / m.liquid.mu,
        eps,
        dp: prof.p[a] - prof.p[b],
        ergun: ergun_gradient(eps, us, m.d, m.liquid) * len,
        law: law_gradient(m.law, eps, us, m.d, m.liquid) * len,
        di_felice: law_gradient(m.di_felice, eps, us, m.d, m.liquid) * len,
    }
}

/// The fixed-bed branch of a fluidisation run: the samples `(U, dp)` (in time order) with
/// `U > 0` and `dp > 0` before the first one with `dp >= 0.8 w`.
pub fn fixed_branch(samples: &[(f64, f64)], w: f64) -> Vec<(f64, f64)> {
    samples
        .iter()
        .copied()
        .take_while(|&(_, dp)| dp < 0.8 * w)
        .filter(|&(u, dp)| u > 0.0 && dp > 0.0)
        .collect()
}

/// Least-squares `dp = a U + b U^2` through `pts`.
fn fit_ergun_form(pts: &[(f64, f64)]) -> [f64; 2] {
    let (mut s2, mut s3, mut s4, mut r1, mut r2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for &(u, dp) in pts {
        s2 += u * u;
        s3 += u * u * u;
        s4 += u * u * u * u;
        r1 += u * dp;
        r2 += u * u * dp;
    }
    let det = s2 * s4 - s3 * s3;
    [(r1 * s4 - r2 * s3) / det, (s2 * r2 - s3 * r1) / det]
}

/// The minimum fluidisation velocity where `dp = a U + b U^2`, fitted to the fixed-bed
/// branch ([`fixed_branch`]) of `samples`, reaches `w`. The fit is robust to the single-step
/// pressure spikes of a bed whose grains rearrange: after a first fit the samples off it by
/// more than 5 times the median absolute residual are dropped and the fit repeated. `None`
/// with fewer than 3 samples left or no positive root. Also returns `(a, b)`, the samples
/// used and those dropped.
pub fn umf_from_fit(samples: &[(f64, f64)], w: f64) -> Option<(f64, [f64; 2], usize, usize)> {
    let branch = fixed_branch(samples, w);
    if branch.len() < 3 {
        return None;
    }
    let [a0, b0] = fit_ergun_form(&branch);
    let res: Vec<f64> = branch
        .iter()
        .map(|&(u, dp)| (dp - a0 * u - b0 * u * u).abs())
        .collect();
    let mut sorted = res.clone();
    sorted.sort_by(f64::total_cmp);
    let mad = sorted[sorted.len() / 2];
    let kept: Vec<(f64, f64)> = branch
        .iter()
        .zip(&res)
        .filter(|(_, &r)| r <= 5.0 * mad.max(1e-12 * w))
        .map(|(p, _)| *p)
        .collect();
    if kept.len() < 3 {
        return None;
    }
    let [a, b] = fit_ergun_form(&kept);
    let u = if b.abs() * w <= 1e-12 * a * a {
        w / a
    } else {
        (-a + (a * a + 4.0 * b * w).sqrt()) / (2.0 * b)
    };
    (u.is_finite() && u > 0.0).then_some((u, [a, b], kept.len(), branch.len() - kept.len()))
}

/// The superficial velocity at which Ergun's pressure drop over a bed of solid volume
/// `v_solid` per cross-section `area` at void fraction `eps` reaches `w`, m/s.
pub fn ergun_umf(eps: f64, d: f64, l: Liquid, v_solid_per_area: f64, w: f64) -> f64 {
    let len = v_solid_per_area / (1.0 - eps);
    let s = 1.0 - eps;
    let a = 150.0 * l.mu * s * s / (eps.powi(3) * d * d) * len;
    let b = 1.75 * l.rho * s / (eps.powi(3) * d) * len;
    (-a + (a * a + 4.0 * b * w).sqrt()) / (2.0 * b)
}

/// A line of the Δp-U plot.
struct Curve {
    label: String,
    /// Points (U_s m/s, Δp Pa).
    pts: Vec<(f64, f64)>,
    pen: Pen,
    /// Markers at the points (measurements) as well as the line.
    markers: bool,
}

/// `n + 1` points of `f(U)` for U in [0, umax].
fn sampled(umax: f64, n: usize, f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    (0..=n)
        .map(|i| {
            let u = umax * i as f64 / n as f64;
            (u, f(u))
        })
        .collect()
}

/// Plots the fixed-bed samples (Δp between taps `len` apart) against U_s with Ergun's and
/// Di Felice's lines (and the run's law when it is neither) at the bed's eps_f into the PNG
/// `path`. Call [`plot::load_font`] first.
pub fn plot_bed(
    path: &Path,
    samples: &[BedSample],
    len: f64,
    m: &BedLaws,
    label: &str,
    n_grains: usize,
) -> Result<()> {
    let mut ss = samples.to_vec();
    ss.sort_by(|x, y| x.us.total_cmp(&y.us));
    let (umax, eps) = ss.last().map_or((0.0, 0.5), |s| (s.us, s.eps));
    let mut curves = vec![
        Curve {
            label: format!("measured ({label})"),
            pts: ss.iter().map(|s| (s.us, s.dp)).collect(),
            pen: Pen::solid(COLOURS[0], 3),
            markers: true,
        },
        Curve {
            label: format!("Ergun at eps_f = {eps:.4}"),
            pts: sampled(umax, 50, |u| ergun_gradient(eps, u, m.d, m.liquid) * len),
            pen: Pen::solid(BLACK, 2),
            markers: false,
        },
        Curve {
            label: "Di Felice (model A), fixed bed".into(),
            pts: sampled(umax, 50, |u| {
                law_gradient(m.di_felice, eps, u, m.d, m.liquid) * len
            }),
            pen: Pen::dashed(COLOURS[1], 2, 8, 5),
            markers: false,
        },
    ];
    if !matches!(m.law.name(), "GidaspowDrag" | "DiFeliceDrag") {
        curves.push(Curve {
            label: format!("{label}, fixed bed"),
            pts: sampled(umax, 50, |u| {
                law_gradient(m.law, eps, u, m.d, m.liquid) * len
            }),
            pen: Pen::dashed(COLOURS[3], 2, 8, 5),
            markers: false,
        });
    }
    plot_dp(
        path,
        &format!(
            "Fixed bed: Δp over {len:.4} m inside the bed, {n_grains} grains, d = {:.4e} m",
            m.d
        ),
        &curves,
        &[],
    )
}

/// What the fluidisation plot draws besides the samples.
#[derive(Debug, Clone, Copy)]
pub struct FluidisedBed {
    /// The liquid.
    pub liquid: Liquid,
    /// Grain diameter, m.
    pub d: f64,
    /// The fixed bed's mean eps_f.
    pub eps: f64,
    /// The fixed bed's height at that eps_f, m.
    pub len: f64,
    /// Buoyant weight per area, Pa.
    pub w: f64,
    /// Wen & Yu's U_mf, m/s.
    pub umf_wen_yu: f64,
    /// The measured U_mf, m/s.
    pub umf: Option<f64>,
}

/// Plots the pressure drop across the bed against U_s, with Ergun's line at the bed's eps_f
/// and the buoyant weight, into the PNG `path`. Call [`plot::load_font`] first.
pub fn plot_fluidisation(
    path: &Path,
    samples: &[(f64, f64)],
    bed: &FluidisedBed,
    label: &str,
    n_grains: usize,
) -> Result<()> {
    let umax = samples.iter().map(|s| s.0).fold(0.0, f64::max);
    let mut marks = vec![(
        bed.umf_wen_yu,
        format!("U_mf Wen & Yu = {:.5} m/s", bed.umf_wen_yu),
    )];
    if let Some(u) = bed.umf {
        marks.push((u, format!("U_mf measured = {u:.5} m/s")));
    }
    plot_dp(
        path,
        &format!(
            "Fluidisation: Δp across the bed, {n_grains} grains, d = {:.4e} m, {label}",
            bed.d
        ),
        &[
            Curve {
                label: "measured (inflow ramp)".into(),
                pts: samples.to_vec(),
                pen: Pen::solid(COLOURS[0], 2),
                markers: true,
            },
            Curve {
                label: format!("Ergun at eps_f = {:.4}", bed.eps),
                pts: sampled(umax, 50, |u| {
                    (ergun_gradient(bed.eps, u, bed.d, bed.liquid) * bed.len).min(1.5 * bed.w)
                }),
                pen: Pen::solid(BLACK, 2),
                markers: false,
            },
            Curve {
                label: format!("buoyant weight / area = {:.2} Pa", bed.w),
                pts: vec![(0.0, bed.w), (umax, bed.w)],
                pen: Pen::dashed(COLOURS[1], 2, 8, 5),
                markers: false,
            },
        ],
        &marks,
    )
}

/// Draws `curves` as Δp against U_s into the PNG `path` under `caption`; vertical lines at
/// `marks` (U_s, label).
fn plot_dp(path: &Path, caption: &str, curves: &[Curve], marks: &[(f64, String)]) -> Result<()> {
    let root = BitMapBackend::new(path, (1100, 750)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot::plot_err(path, e))?;
    draw_dp(&root, caption, curves, marks).map_err(|e| plot::plot_err(path, e))?;
    root.present().map_err(|e| plot::plot_err(path, e))
}

fn draw_dp(area: &Area, caption: &str, curves: &[Curve], marks: &[(f64, String)]) -> Result<()> {
    let pts = curves.iter().flat_map(|c| c.pts.iter());
    let xmax = pts.clone().map(|p| p.0).fold(0.0, f64::max).max(1e-12) * 1.05;
    let ymax = pts.map(|p| p.1).fold(0.0, f64::max).max(1e-12) * 1.1;
    let mut chart = panel_xy(
        area,
        caption,
        0.0..xmax,
        "superficial velocity U_s [m/s]",
        0.0..ymax,
        "Δp [Pa]",
    )?;
    for (k, (u, label)) in marks.iter().enumerate() {
        let c = COLOURS[(k + 2) % COLOURS.len()];
        draw_line(&mut chart, [(*u, 0.0), (*u, ymax)], Pen::dashed(c, 2, 6, 6))?
            .label(label.as_str())
            .legend(key(c, 2));
    }
    for c in curves {
        draw_line(&mut chart, c.pts.iter().copied(), c.pen)?
            .label(c.label.as_str())
            .legend(key(c.pen.colour, c.pen.width));
        if c.markers {
            chart
                .draw_series(
                    c.pts
                        .iter()
                        .map(|&p| Circle::new(p, 4, c.pen.colour.filled())),
                )
                .map_err(plot::erase)?;
        }
    }
    legend_box(&mut chart, SeriesLabelPosition::UpperLeft)
}

#[cfg(test)]
mod tests {
    use super::*;
    use cfdem_models::forces::{new_model, ForceProps};

    const WATER: Liquid = Liquid {
        rho: 1000.0,
        mu: 1e-3,
    };

    /// eps = 0.4, U_s = 0.02 m/s, d = 2 mm: 4218.75 + 3281.25 = 7500 Pa/m (by hand, as in
    /// the GidaspowDrag test); Gidaspow's fixed-bed gradient is the same.
    #[test]
    fn ergun_by_hand_and_gidaspow_agrees() {
        assert!((ergun_gradient(0.4, 0.02, 0.002, WATER) - 7500.0).abs() < 1e-9);
        let g = new_model("GidaspowDrag", &ForceProps::default()).unwrap();
        let v = law_gradient(g.as_ref(), 0.4, 0.02, 0.002, WATER);
        assert!((v - 7500.0).abs() < 1e-9, "{v}");
    }

    /// d = 2 mm glass (2500) in water: Ar = 8e-9 1000 1500 9.81 / 1e-6 = 117720,
    /// Re_mf = sqrt(1135.69 + 4802.976) - 33.7 = 77.0628... - 33.7 = 43.3628,
    /// U_mf = 43.3628 1e-3 / (1000 0.002) = 0.0216814 m/s.
    #[test]
    fn wen_yu_by_hand() {
        let u = wen_yu_umf(0.002, 2500.0, WATER, 9.81);
        assert!((u - 0.0216814).abs() < 1e-6, "{u}");
    }

    /// Samples on dp = 1000 U + 20000 U^2 below 0.8 W and a plateau at W = 100: the fit
    /// recovers the curve and U_mf solves 20000 U^2 + 1000 U = 100: U = 0.0390388; the
    /// branch ends at the first sample at 0.8 W.
    #[test]
    fn umf_fit_on_an_exact_curve() {
        let w = 100.0;
        let mut s: Vec<(f64, f64)> = (1..40)
            .map(|i| {
                let u = 0.002 * i as f64;
                (u, (1000.0 * u + 20000.0 * u * u).min(w))
            })
            .collect();
        s.push((0.1, w));
        // A single-step spike in the branch is dropped.
        s[5].1 *= 3.0;
        let (u, [a, b], n, dropped) = umf_from_fit(&s, w).unwrap();
        assert!(
            (a - 1000.0).abs() < 1e-6 && (b - 20000.0).abs() < 1e-4,
            "{a} {b}"
        );
        assert_eq!((n, dropped), (fixed_branch(&s, w).len() - 1, 1));
        let exact = (-1000.0 + (1e6f64 + 8e6).sqrt()) / 40000.0;
        assert!((u - exact).abs() < 1e-9, "{u} vs {exact}");
        assert!(umf_from_fit(&s[..2], w).is_none());
        let branch = fixed_branch(&s, w);
        assert!(branch.iter().all(|p| p.1 < 80.0));
        assert_eq!(branch.len(), 21, "U = 0.002 ... 0.042: dp < 80");
    }

    #[test]
    fn ergun_umf_solves_the_balance() {
        let (eps, d, vs, w) = (0.4, 0.002, 0.0216, 300.0);
        let u = ergun_umf(eps, d, WATER, vs, w);
        let dp = ergun_gradient(eps, u, d, WATER) * vs / (1.0 - eps);
        assert!((dp - w).abs() < 1e-9 * w, "{dp}");
    }

    #[test]
    fn grains_from_a_data_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bed.data");
        std::fs::write(
            &path,
            "LAMMPS data file\n\n2 atoms\n1 atom types\n\n0 1 xlo xhi\n\nAtoms\n\n\
             1 1 2e-3 2500 0 0 0 0 0 0\n2 1 1e-3 2000 0 0 0 0 0 0\n\nVelocities\n\n1 0 0 0 0 0 0\n",
        )
        .unwrap();
        let g = read_grains(&path).unwrap();
        assert_eq!(g.n, 2);
        let (v1, v2) = (PI * 8e-9 / 6.0, PI * 1e-9 / 6.0);
        assert!((g.volume - (v1 + v2)).abs() < 1e-20);
        assert!((g.mass - (2500.0 * v1 + 2000.0 * v2)).abs() < 1e-15);
        assert!((g.d32 - 9e-9 / 5e-6).abs() < 1e-15);
        std::fs::write(&path, "3 atoms\n\nAtoms\n\n1 1 2e-3 2500 0 0 0\n").unwrap();
        assert!(read_grains(&path)
            .unwrap_err()
            .to_string()
            .contains("3 atoms declared, 1 read"));
    }
}
