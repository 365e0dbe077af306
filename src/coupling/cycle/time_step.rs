//! The check that the CFD time step is couplingInterval DEM steps (CFDEMcoupling's own rule
//! and what it does otherwise).

use super::FILE;
use crate::error::Error;

/// The refusal of a CFD time step that is not couplingInterval DEM steps. CFDEMcoupling
/// accepts a CFD step that divides couplingInterval x the DEM step and runs several CFD
/// steps per coupling (the coupling fields held or interpolated between couplings); here
/// one coupling is one CFD step, so the fix names the couplingInterval that gives the same
/// exchange per CFD step, when there is one, and the deltaT that keeps the couplingInterval.
pub fn time_step_mismatch(delta_t: f64, interval: usize, dem_dt: f64) -> Option<Error> {
    let g = crate::dict::fmt_g;
    let expect = interval as f64 * dem_dt;
    if expect > 0.0 && ((delta_t - expect) / expect).abs() <= 1e-9 {
        return None;
    }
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
    let sub = if steps > 1.0 && ((steps - steps.round()) / steps).abs() <= 1e-9 {
        format!(
            "; CFDEMcoupling would run {} CFD steps per coupling, which this solver does not (one coupling per CFD step)",
            steps.round()
        )
    } else {
        "; CFDEMcoupling, too, needs it to be a whole number of CFD steps".to_string()
    };
    Some(Error::input(
        "system/controlDict",
        "deltaT",
        format!(
            "CFD deltaT {} s differs from couplingInterval {interval} x DEM timestep {} s = {} s{sub}",
            g(delta_t),
            g(dem_dt),
            g(expect)
        ),
        format!(
            "set `deltaT {};`{interval_fix}, or change the timestep of the DEM script",
            g(expect)
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_step_mismatch_names_both_steps_and_the_fixes() {
        assert!(time_step_mismatch(2e-4, 100, 2e-6).is_none());
        // CFDEM-PFM ErgunTestMPI: deltaT 5e-4, couplingInterval 100, DEM timestep 1e-5
        let e = time_step_mismatch(5e-4, 100, 1e-5).unwrap().to_string();
        for part in [
            "system/controlDict",
            "deltaT 0.0005 s differs from couplingInterval 100 x DEM timestep 1e-05 s = 0.001 s",
            "run 2 CFD steps per coupling",
            "`deltaT 0.001;`",
            "`couplingInterval 50;`",
        ] {
            assert!(e.contains(part), "{part}: {e}");
        }
        // no whole couplingInterval fits
        let e = time_step_mismatch(1.5e-5, 100, 1e-5).unwrap().to_string();
        assert!(
            !e.contains("`couplingInterval") && e.contains("`deltaT 0.001;`"),
            "{e}"
        );
        assert!(e.contains("a whole number of CFD steps"), "{e}");
    }
}
