//! The check that the CFD time step divides couplingInterval DEM steps (CFDEMcoupling's own
//! rule), and the number of CFD steps per coupling it gives.

use super::FILE;
use crate::error::{Error, Result};

/// CFD steps per coupling: couplingInterval x the DEM step over deltaT, which must be a
/// whole number N >= 1 (to 1e-9 relative). N > 1 are CFDEMcoupling's sub time steps
/// ([`super::sub_steps`]). Otherwise the refusal names both time steps and the fixes: the
/// deltaT that keeps the couplingInterval and, when deltaT is a whole number of DEM steps,
/// the couplingInterval of one coupling every CFD step.
pub fn coupling_steps(delta_t: f64, interval: usize, dem_dt: f64) -> Result<usize> {
    let expect = interval as f64 * dem_dt;
    let steps = if delta_t > 0.0 { expect / delta_t } else { 0.0 };
    let whole = steps.round();
    if whole >= 1.0 && ((steps - whole) / whole).abs() <= 1e-9 {
        return Ok(whole as usize);
    }
    Err(time_step_mismatch(delta_t, interval, dem_dt))
}

fn time_step_mismatch(delta_t: f64, interval: usize, dem_dt: f64) -> Error {
    let g = crate::dict::fmt_g;
    let expect = interval as f64 * dem_dt;
    let ratio = if dem_dt > 0.0 { delta_t / dem_dt } else { 0.0 };
    let whole = ratio.round();
    let interval_fix = if whole >= 1.0 && ((ratio - whole) / whole).abs() <= 1e-9 {
        format!(
            ", or `couplingInterval {whole};` in {FILE} (one coupling every CFD step of {} s)",
            g(delta_t)
        )
    } else {
        String::new()
    };
    let steps = if delta_t > 0.0 { expect / delta_t } else { 0.0 };
    let sub = if steps < 1.0 {
        "; it must be a whole number N >= 1 of CFD steps (N CFD steps per coupling): a CFD \
         step longer than a coupling leaves the DEM behind (CFDEMcoupling-PUBLIC stops on it)"
    } else {
        "; it must be a whole number N of CFD steps (N CFD steps per coupling): otherwise the \
         couplings drift against the CFD steps (CFDEMcoupling runs it so, with LIGGGHTS ahead \
         of the fluid by a varying time)"
    };
    Error::input(
        "system/controlDict",
        "deltaT",
        format!(
            "CFD deltaT {} s differs from couplingInterval {interval} x DEM timestep {} s = {} s{sub}",
            g(delta_t),
            g(dem_dt),
            g(expect)
        ),
        format!(
            "set `deltaT {};` (or {} over a whole number N: N CFD steps per coupling){interval_fix}, or change the timestep of the DEM script",
            g(expect),
            g(expect)
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coupling_steps_are_whole_or_refused_with_both_steps_and_the_fixes() {
        assert_eq!(coupling_steps(2e-4, 100, 2e-6).unwrap(), 1);
        // CFDEM-PFM ErgunTestMPI: deltaT 5e-4, couplingInterval 100, DEM timestep 1e-5: 2 CFD
        // steps per coupling, as CFDEMcoupling runs it
        assert_eq!(coupling_steps(5e-4, 100, 1e-5).unwrap(), 2);
        assert_eq!(coupling_steps(2.5e-4, 100, 1e-5).unwrap(), 4);
        // 2.5 CFD steps per coupling
        let e = coupling_steps(4e-4, 100, 1e-5).unwrap_err().to_string();
        for part in [
            "system/controlDict",
            "deltaT 0.0004 s differs from couplingInterval 100 x DEM timestep 1e-05 s = 0.001 s",
            "a whole number N of CFD steps",
            "`deltaT 0.001;`",
            "`couplingInterval 40;`",
        ] {
            assert!(e.contains(part), "{part}: {e}");
        }
        // a CFD step longer than a coupling, no whole couplingInterval fits
        let e = coupling_steps(1.5e-3, 100, 1e-5).unwrap_err().to_string();
        assert!(e.contains("`couplingInterval 150;`"), "{e}");
        let e = coupling_steps(1.5e-5, 1, 1e-5).unwrap_err().to_string();
        assert!(
            !e.contains("`couplingInterval") && e.contains("`deltaT 1e-05;`"),
            "{e}"
        );
        assert!(e.contains("leaves the DEM behind"), "{e}");
    }
}
