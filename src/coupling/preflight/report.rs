//! The preflight report as the log prints it, and its refusal as an error.

use super::{Report, Verdict};
use crate::error::Error;

impl Report {
    /// The table and the verdicts, as printed in the log.
    pub fn text(&self) -> String {
        let mut s = format!(
            "Preflight check (docs/stability.md): deltaT {:e} s, DEM step {}, Courant number of a free fall over the mesh {:.3}\n",
            self.delta_t,
            self.dem_dt.map_or("?".to_string(), |d| format!("{d:e} s")),
            self.courant
        );
        s += &format!(
            "  {:<4} {:>10} {:>8} {:<8} {:>11} {:>10} {:>10} {:>10} {:>9} {:>8} {:>9} {:>7} {:>10}  verdict\n",
            "type", "d m", "rho_p", "phase", "SR", "v_t m/s", "Re_p", "tau_p s", "tau/dt", "rho_p/rho", "steps/hit", "fill", "kick m/s"
        );
        for r in &self.rows {
            let worst = r
                .verdicts
                .iter()
                .map(|c| match c.verdict {
                    Verdict::Ok => 0,
                    Verdict::Warn(_) => 1,
                    Verdict::Refuse(..) => 2,
                })
                .max()
                .unwrap_or(0);
            s += &format!(
                "  {:<4} {:>10.4e} {:>8.1} {:<8} {:>5.2}-{:<5.2} {:>10.4e} {:>10.4e} {:>10.3e} {:>9.3e} {:>8.4} {:>9} {:>7.4} {:>10}  {}\n",
                r.grain.atom_type,
                r.grain.diameter,
                r.grain.density,
                r.phase,
                r.sr.0,
                r.sr.1,
                r.v_t,
                r.re,
                r.tau,
                r.stokes_number,
                r.density_ratio,
                r.contact_steps.map_or("?".to_string(), |n| format!("{n:.1}")),
                r.fill,
                r.kick.map_or("-".to_string(), |k| format!("{k:.3e}")),
                ["OK", "warning", "REFUSED"][worst]
            );
            for c in &r.verdicts {
                let name = c.name;
                match &c.verdict {
                    Verdict::Ok => {}
                    Verdict::Warn(w) => s += &format!("      warning ({name}): {w}\n"),
                    Verdict::Refuse(p, fix) => {
                        s += &format!("      REFUSED ({name}): {p}\n        fix: {fix}\n")
                    }
                }
            }
        }
        for n in &self.notes {
            s += &format!("  note: {n}\n");
        }
        s
    }

    /// Whether the check named `name` refuses some grain type.
    pub fn refused_by(&self, name: &str) -> bool {
        self.rows.iter().any(|r| {
            r.verdicts
                .iter()
                .any(|c| c.name == name && matches!(c.verdict, Verdict::Refuse(..)))
        })
    }

    /// The first refusal as an error, if any.
    pub fn refusal(&self) -> Option<Error> {
        self.rows.iter().find_map(|r| {
            r.verdicts.iter().find_map(|c| match &c.verdict {
                Verdict::Refuse(problem, fix) => Some(Error::input(
                    &c.file,
                    c.key,
                    format!(
                        "refused by the preflight check: grain type {} (d {:e} m, rho_p {}, from {}) in {}: {problem}",
                        r.grain.atom_type, r.grain.diameter, r.grain.density, r.grain.source, r.phase
                    ),
                    fix.clone(),
                )),
                _ => None,
            })
        })
    }
}
