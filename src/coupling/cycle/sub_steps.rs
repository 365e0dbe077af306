//! CFD sub-steps between couplings, as CFDEMcoupling runs them when couplingInterval x the
//! DEM step is N > 1 CFD steps (its "sub time steps", read in CFDEMcoupling-PUBLIC's and
//! -PFM's `cfdemCloud::evolve`, `dataExchangeModel::doCoupleNow`/`timeStepFraction`,
//! `voidFractionModel::voidFractionInterp`, `implicitCouple`/`explicitCouple`; docs/cfdem.md):
//!
//! - the coupling happens at the **first** CFD step of each interval: LIGGGHTS runs
//!   couplingInterval DEM steps (it is then ahead of the fluid by N - 1 CFD steps), the
//!   particles are mapped and their forces computed from the fluid of the previous CFD step;
//!   the particles keep these forces over the DEM steps, the particle data are held;
//! - the fluid sees, at its k-th step of the interval, the fields of the previous coupling
//!   ("prev") and of this one ("next") blended linearly in time with the fraction k/N:
//!   eps_f, Ksl, Us and the explicit force density f each as `(1 - k/N) prev + k/N next`
//!   (Ksl and Us each blended, as CFDEM does, not their product); at k = N the fluid is at the
//!   DEM's time and sees this coupling's fields alone. With N = 1 the blend is the new
//!   fields, and nothing here runs.
//!
//! Before the first coupling "prev" is the start: eps_f of the particles at the start time
//! and no momentum exchange (CFDEM's 0/voidfraction and 0/Ksl).

use crate::error::{Error, Result};
use crate::foam::{Case, CouplingFields};

/// The momentum exchange fields of one coupling.
struct Held {
    ksl: Vec<f64>,
    us: Vec<[f64; 3]>,
    f: Vec<[f64; 3]>,
    /// The exchange acts (particles in the mesh, momCoupleModel not off).
    active: bool,
}

impl Held {
    fn zero(n: usize) -> Held {
        Held {
            ksl: vec![0.0; n],
            us: vec![[0.0; 3]; n],
            f: vec![[0.0; 3]; n],
            active: false,
        }
    }
}

/// `(1 - t) a + t b`, exactly `b` at t = 1 and `a` at t = 0.
fn blend(a: f64, b: f64, t: f64) -> f64 {
    if t >= 1.0 {
        b
    } else if t <= 0.0 {
        a
    } else {
        (1.0 - t) * a + t * b
    }
}

/// The sub-step state of a run: N CFD steps per coupling and the fields of the last two
/// couplings.
pub(super) struct SubSteps {
    /// CFD steps per coupling.
    n: usize,
    /// CFD steps done in the current coupling interval (0: the next CFD step couples).
    done: usize,
    eps_prev: Vec<f64>,
    eps_next: Vec<f64>,
    prev: Held,
    next: Held,
}

impl SubSteps {
    /// N CFD steps per coupling; `eps` is eps_f at the start time.
    pub(super) fn new(n: usize, eps: &[f64]) -> SubSteps {
        let cells = if n > 1 { eps.len() } else { 0 };
        SubSteps {
            n,
            done: 0,
            eps_prev: eps[..cells].to_vec(),
            eps_next: eps[..cells].to_vec(),
            prev: Held::zero(cells),
            next: Held::zero(cells),
        }
    }

    /// CFD steps per coupling.
    pub(super) fn n(&self) -> usize {
        self.n
    }

    /// Whether the coming CFD step couples (the first of an interval).
    pub(super) fn couples_now(&self) -> bool {
        self.done == 0
    }

    /// Whether the fluid is at the DEM's time: no step of an interval is pending (the track
    /// and the restart are written only then).
    pub(super) fn at_dem_time(&self) -> bool {
        self.done == 0
    }

    /// Keep the fields of the coupling just made (`eps` eps_f as the fluid sees it, `cf` the
    /// exchange fields) as "next"; the previous "next" becomes "prev". N = 1: nothing.
    pub(super) fn store(&mut self, eps: &[f64], cf: Option<CouplingFields<'_>>, active: bool) {
        if self.n <= 1 {
            return;
        }
        std::mem::swap(&mut self.eps_prev, &mut self.eps_next);
        self.eps_next.copy_from_slice(eps);
        std::mem::swap(&mut self.prev, &mut self.next);
        if let Some(cf) = cf {
            self.next.ksl.copy_from_slice(cf.ksl);
            self.next.us.copy_from_slice(cf.us);
            self.next.f.copy_from_slice(cf.f_explicit);
        }
        self.next.active = active;
    }

    /// One CFD step of the interval: eps_f at its start (`eps_old`) and end (`eps_new`)
    /// and the exchange fields `cf` blended for it; returns whether the exchange acts.
    /// N = 1: counts the step only (and returns false: the coupling set the fields).
    pub(super) fn advance(
        &mut self,
        eps_old: &mut [f64],
        eps_new: &mut [f64],
        cf: Option<CouplingFields<'_>>,
    ) -> bool {
        self.done += 1;
        let n = self.n as f64;
        let (t0, t1) = ((self.done - 1) as f64 / n, self.done as f64 / n);
        if self.done >= self.n {
            self.done = 0;
        }
        if self.n <= 1 {
            return false;
        }
        for (i, (o, e)) in eps_old.iter_mut().zip(eps_new.iter_mut()).enumerate() {
            *o = blend(self.eps_prev[i], self.eps_next[i], t0);
            *e = blend(self.eps_prev[i], self.eps_next[i], t1);
        }
        if let Some(cf) = cf {
            let (p, q) = (&self.prev, &self.next);
            for (c, k) in cf.ksl.iter_mut().enumerate() {
                *k = blend(p.ksl[c], q.ksl[c], t1);
                for d in 0..3 {
                    cf.us[c][d] = blend(p.us[c][d], q.us[c][d], t1);
                    cf.f_explicit[c][d] = blend(p.f[c][d], q.f[c][d], t1);
                }
            }
        }
        self.prev.active || self.next.active
    }
}

/// The file of the held exchange fields in a write time's `uniform/` (N > 1 only).
pub(super) const HELD_FILE: &str = "couplingFieldsHeld";

impl SubSteps {
    /// The exchange fields of the last coupling as text (exact: shortest round-trip
    /// decimals), for a restart from this write time; `None` with N = 1 (each coupling
    /// sets them anew).
    pub(super) fn held_text(&self, time: &str) -> Option<String> {
        if self.n <= 1 {
            return None;
        }
        use std::fmt::Write;
        let q = &self.next;
        let mut t = format!(
            "// cfdemSolverVOF: Ksl Us f of the coupling at time {time} (CFD sub-steps: the \
             'previous' fields of the next interval)\nactive {}\ncells {}\n",
            u8::from(q.active),
            q.ksl.len()
        );
        for c in 0..q.ksl.len() {
            let (u, f) = (q.us[c], q.f[c]);
            let _ = writeln!(
                t,
                "{:e} {:e} {:e} {:e} {:e} {:e} {:e}",
                q.ksl[c], u[0], u[1], u[2], f[0], f[1], f[2]
            );
        }
        Some(t)
    }

    /// Restore the fields of [`SubSteps::held_text`] (`file` names it in errors).
    pub(super) fn restore_held(&mut self, text: &str, file: &str) -> Result<()> {
        let bad = |what: String| {
            Error::input(
                file,
                "cells",
                what,
                "restart from a time written completely by cfdemSolverVOF on this mesh",
            )
        };
        let mut lines = text.lines().filter(|l| !l.starts_with("//"));
        let mut header = |key: &str| -> Result<usize> {
            lines
                .next()
                .and_then(|l| l.strip_prefix(key))
                .and_then(|v| v.trim().parse().ok())
                .ok_or_else(|| bad(format!("no `{key}` line")))
        };
        let active = header("active")? == 1;
        let cells = header("cells")?;
        if cells != self.next.ksl.len() {
            return Err(bad(format!(
                "{cells} cells, the mesh has {}",
                self.next.ksl.len()
            )));
        }
        for (c, l) in lines.enumerate().take(cells) {
            let v: Vec<f64> = l
                .split_whitespace()
                .filter_map(|x| x.parse().ok())
                .collect();
            if v.len() != 7 {
                return Err(bad(format!(
                    "line {} of cell {c}: 7 numbers expected",
                    c + 4
                )));
            }
            self.next.ksl[c] = v[0];
            self.next.us[c] = [v[1], v[2], v[3]];
            self.next.f[c] = [v[4], v[5], v[6]];
        }
        self.next.active = active;
        Ok(())
    }
}

/// With N > 1 CFD steps per coupling, the write times must fall at the ends of coupling
/// intervals (the fluid at the DEM's time), so that a restart from them continues the run:
/// writeInterval and the start time must be whole numbers of couplings.
pub(super) fn check_write_schedule(case: &Case, n: usize, start: f64, delta_t: f64) -> Result<()> {
    if n <= 1 {
        return Ok(());
    }
    let g = crate::dict::fmt_g;
    let coupling = n as f64 * delta_t;
    let whole = |x: f64| {
        let r = x.round();
        (x - r).abs() <= 1e-6 * r.abs().max(1.0)
    };
    let control = case
        .control_dict_entry("writeControl")?
        .unwrap_or_else(|| "timeStep".to_string());
    let interval = case
        .control_dict_entry("writeInterval")?
        .and_then(|v| v.trim().parse::<f64>().ok())
        .unwrap_or(0.0);
    let fits = match control.trim() {
        "timeStep" => whole(interval / n as f64),
        "runTime" | "adjustable" | "adjustableRunTime" => whole(interval / coupling),
        "none" => true,
        _ => false,
    };
    if !fits {
        let fix = match control.trim() {
            "timeStep" => format!("`writeInterval {};` (a multiple of {n} time steps)", n),
            "runTime" | "adjustable" | "adjustableRunTime" => format!(
                "`writeInterval {};` (a multiple of the coupling time {} s)",
                g(coupling * (interval / coupling).round().max(1.0)),
                g(coupling)
            ),
            _ => format!(
                "`writeControl adjustableRunTime;` with writeInterval a multiple of {} s",
                g(coupling)
            ),
        };
        return Err(Error::input(
            "system/controlDict",
            "writeInterval",
            format!(
                "the CFD runs {n} steps of {} s per coupling (couplingInterval x DEM timestep = {} s), \
                 and `writeControl {} ; writeInterval {}` writes times inside a coupling interval, \
                 where LIGGGHTS is ahead of the fluid and a restart cannot continue the run",
                g(delta_t),
                g(coupling),
                control.trim(),
                g(interval)
            ),
            format!("set {fix}"),
        ));
    }
    if !whole(start / coupling) {
        return Err(Error::input(
            "system/controlDict",
            "startTime",
            format!(
                "the run starts at {} s, not at the end of a coupling interval of {} s ({n} CFD \
                 steps per coupling), so its write times fall inside coupling intervals",
                g(start),
                g(coupling)
            ),
            format!(
                "start from a multiple of {} s (a write time of the run that wrote it)",
                g(coupling)
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fields(n: usize) -> (Vec<f64>, Vec<[f64; 3]>, Vec<[f64; 3]>) {
        (vec![0.0; n], vec![[0.0; 3]; n], vec![[0.0; 3]; n])
    }

    /// N = 4: eps_f, Ksl, Us and f go from the previous coupling's to this coupling's value in
    /// four equal steps, reaching it exactly at the fourth, where the next step couples again.
    #[test]
    fn fields_blend_linearly_over_the_interval() {
        let mut s = SubSteps::new(4, &[1.0, 1.0]);
        let (mut ksl, mut us, mut f) = fields(2);
        ksl.copy_from_slice(&[8.0, 0.0]);
        us[0] = [0.0, 0.0, -4.0];
        f[1] = [4.0, 0.0, 0.0];
        let cf = CouplingFields {
            ksl: &mut ksl,
            us: &mut us,
            f_explicit: &mut f,
        };
        assert!(s.couples_now());
        s.store(&[0.6, 1.0], Some(cf), true);
        let (mut old, mut new) = (vec![0.0; 2], vec![0.0; 2]);
        let (mut ksl, mut us, mut f) = fields(2);
        for k in 1..=4 {
            let cf = CouplingFields {
                ksl: &mut ksl,
                us: &mut us,
                f_explicit: &mut f,
            };
            assert!(s.advance(&mut old, &mut new, Some(cf)));
            let t = k as f64 / 4.0;
            assert!(
                (old[0] - (1.0 - 0.4 * (t - 0.25))).abs() < 1e-15,
                "{k}: {old:?}"
            );
            assert!((new[0] - (1.0 - 0.4 * t)).abs() < 1e-15, "{k}: {new:?}");
            assert_eq!(ksl[0], 8.0 * t);
            assert_eq!(us[0][2], -4.0 * t);
            assert_eq!(f[1][0], 4.0 * t);
            assert_eq!(s.couples_now(), k == 4);
        }
        assert_eq!(new[0], 0.6);
        // the next coupling: prev is now exactly the last next
        let (mut ksl2, mut us2, mut f2) = fields(2);
        let cf = CouplingFields {
            ksl: &mut ksl2,
            us: &mut us2,
            f_explicit: &mut f2,
        };
        s.store(&[0.8, 1.0], Some(cf), true);
        let cf = CouplingFields {
            ksl: &mut ksl,
            us: &mut us,
            f_explicit: &mut f,
        };
        s.advance(&mut old, &mut new, Some(cf));
        assert_eq!(old[0], 0.6);
        assert!((new[0] - 0.65).abs() < 1e-15);
        assert_eq!(ksl[0], 6.0);
    }

    /// The held fields survive a restart exactly.
    #[test]
    fn held_fields_round_trip() {
        let mut s = SubSteps::new(2, &[1.0, 1.0]);
        let (mut ksl, mut us, mut f) = fields(2);
        ksl[1] = 0.1 + 0.2;
        us[1] = [1.0 / 3.0, -2e-300, 7.0];
        f[0] = [f64::MIN_POSITIVE, 0.0, -1.5];
        let cf = CouplingFields {
            ksl: &mut ksl,
            us: &mut us,
            f_explicit: &mut f,
        };
        s.store(&[0.9, 1.0], Some(cf), true);
        let text = s.held_text("0.01").unwrap();
        let mut r = SubSteps::new(2, &[0.9, 1.0]);
        r.restore_held(&text, "uniform/couplingFieldsHeld").unwrap();
        assert_eq!(r.next.ksl, s.next.ksl);
        assert_eq!(r.next.us, s.next.us);
        assert_eq!(r.next.f, s.next.f);
        assert!(r.next.active);
        let mut other = SubSteps::new(2, &[1.0; 3]);
        let e = other.restore_held(&text, "f").unwrap_err().to_string();
        assert!(e.contains("2 cells, the mesh has 3"), "{e}");
        assert!(SubSteps::new(1, &[1.0]).held_text("0").is_none());
    }

    /// N = 1: nothing is stored or blended; the step count still cycles.
    #[test]
    fn one_step_per_coupling_changes_nothing() {
        let mut s = SubSteps::new(1, &[0.5]);
        s.store(&[0.7], None, true);
        let (mut old, mut new) = (vec![0.3], vec![0.4]);
        let (mut ksl, mut us, mut f) = fields(1);
        ksl[0] = 2.0;
        let cf = CouplingFields {
            ksl: &mut ksl,
            us: &mut us,
            f_explicit: &mut f,
        };
        s.advance(&mut old, &mut new, Some(cf));
        assert_eq!((old[0], new[0], ksl[0]), (0.3, 0.4, 2.0));
        assert!(s.couples_now());
    }
}
