//! The alpha controls of fvSolution (interFoam's alphaControls.H plus the MULES limiter
//! settings) and the schemes the VOF uses, checked before the first time step.

use super::interpolation::Scheme;
use super::mules::LimiterControls;
use crate::dict::{required, typed};
use crate::error::{Error, Result};
use crate::foam::Case;

const FV_SOLUTION: &str = "system/fvSolution";
const FV_SCHEMES: &str = "system/fvSchemes";

/// Settings of the alpha equation.
#[derive(Debug, Clone)]
pub struct AlphaControls {
    /// nAlphaCorr: MULES correctors per time step.
    pub n_alpha_corr: usize,
    /// nAlphaSubCycles: sub-steps of the alpha equation per time step.
    pub n_alpha_sub_cycles: usize,
    /// MULESCorr: semi-implicit predictor plus limited corrections.
    pub mules_corr: bool,
    /// cAlpha: interface compression coefficient.
    pub c_alpha: f64,
    /// Limiter settings.
    pub limiter: LimiterControls,
    /// Scheme of div(phirb,alpha).
    pub phirb_scheme: Scheme,
}

impl AlphaControls {
    /// Read and check the controls of `alpha1` (e.g. `alpha.water`).
    pub fn read(case: &Case, alpha1: &str) -> Result<AlphaControls> {
        let key = |k: &str| format!("solvers/\"{alpha1}.*\"/{k}");
        let get = |k: &str| case.solver_dict_entry(alpha1, k).map_err(Error::from);
        let mules_corr =
            typed::<bool>(FV_SOLUTION, &key("MULESCorr"), get("MULESCorr")?)?.unwrap_or(false);
        let given = typed::<i64>(FV_SOLUTION, &key("nAlphaCorr"), get("nAlphaCorr")?)?;
        let (n_alpha_corr, note) = n_alpha_corr_or_default(given, mules_corr, &key("nAlphaCorr"))?;
        if let Some(note) = note {
            println!("{note}");
        }
        let n_sub: i64 = required(
            FV_SOLUTION,
            &key("nAlphaSubCycles"),
            get("nAlphaSubCycles")?,
            "1",
        )?;
        let c_alpha: f64 = required(FV_SOLUTION, &key("cAlpha"), get("cAlpha")?, "1")?;
        // CMULES (MULESCorr yes) requires nLimiterIter, explicit MULES defaults it to 3
        let n_limiter_iter: i64 = if mules_corr {
            required(FV_SOLUTION, &key("nLimiterIter"), get("nLimiterIter")?, "3")?
        } else {
            typed(FV_SOLUTION, &key("nLimiterIter"), get("nLimiterIter")?)?.unwrap_or(3)
        };
        let smooth_limiter =
            typed::<f64>(FV_SOLUTION, &key("smoothLimiter"), get("smoothLimiter")?)?.unwrap_or(0.0);
        let extrema_coeff =
            typed::<f64>(FV_SOLUTION, &key("extremaCoeff"), get("extremaCoeff")?)?.unwrap_or(0.0);
        let boundary_extrema_coeff = typed::<f64>(
            FV_SOLUTION,
            &key("boundaryExtremaCoeff"),
            get("boundaryExtremaCoeff")?,
        )?
        .unwrap_or(extrema_coeff);
        if n_alpha_corr < 0 {
            return Err(Error::input(
                FV_SOLUTION,
                &key("nAlphaCorr"),
                "must not be negative",
                "use 1 to 3",
            ));
        }
        if n_sub < 1 {
            return Err(Error::input(
                FV_SOLUTION,
                &key("nAlphaSubCycles"),
                "must be at least 1",
                "use 1",
            ));
        }
        if n_limiter_iter < 0 {
            return Err(Error::input(
                FV_SOLUTION,
                &key("nLimiterIter"),
                "must not be negative",
                "use 3 to 5",
            ));
        }
        for (k, what) in [
            ("icAlpha", "isotropic interface compression"),
            ("scAlpha", "shear interface compression"),
        ] {
            if typed::<f64>(FV_SOLUTION, &key(k), get(k)?)?.unwrap_or(0.0) != 0.0 {
                return Err(Error::input(
                    FV_SOLUTION,
                    &key(k),
                    format!("{what} is not supported by cfdemSolverVOF"),
                    format!("remove `{k}` or set it to 0"),
                ));
            }
        }
        if typed::<bool>(
            FV_SOLUTION,
            &key("alphaApplyPrevCorr"),
            get("alphaApplyPrevCorr")?,
        )?
        .unwrap_or(false)
        {
            return Err(Error::input(
                FV_SOLUTION,
                &key("alphaApplyPrevCorr"),
                "applying the previous corrector's compression flux is not supported",
                "remove `alphaApplyPrevCorr` or set it to no",
            ));
        }
        let phirb_scheme = check_schemes(case, alpha1)?;
        Ok(AlphaControls {
            n_alpha_corr: n_alpha_corr as usize,
            n_alpha_sub_cycles: n_sub as usize,
            mules_corr,
            c_alpha,
            limiter: LimiterControls {
                n_limiter_iter: n_limiter_iter as usize,
                smooth_limiter,
                extrema_coeff,
                boundary_extrema_coeff,
            },
            phirb_scheme,
        })
    }
}

/// nAlphaCorr as given, or, when it is absent with explicit MULES (`MULESCorr no`, the
/// default), 1 with a log line: CFDEM-PFM's cfdemSolverMultiphase (multiphaseMixture) reads
/// no nAlphaCorr and solves the alphas once per sub-cycle with explicit MULES, which is
/// interFoam's `nAlphaCorr 1` (interFoam v1912 itself requires the entry). With
/// `MULESCorr yes` (CMULES) it stays required.
pub fn n_alpha_corr_or_default(
    given: Option<i64>,
    mules_corr: bool,
    key: &str,
) -> Result<(i64, Option<String>)> {
    match given {
        Some(n) => Ok((n, None)),
        None if !mules_corr => Ok((
            1,
            Some(format!(
                "{FV_SOLUTION}: `{key}` absent: 1 (one explicit MULES solve per alpha sub-cycle, \
                 as CFDEM-PFM's cfdemSolverMultiphase, which reads no nAlphaCorr; \
                 interFoam v1912 requires the entry)"
            )),
        )),
        None => Err(Error::input(
            FV_SOLUTION,
            key,
            "required entry is missing (with `MULESCorr yes`)",
            format!("add `nAlphaCorr 2;` to {FV_SOLUTION}, or remove `MULESCorr yes` for one explicit MULES solve per sub-cycle (nAlphaCorr 1, as CFDEM-PFM's cfdemSolverMultiphase)"),
        )),
    }
}

fn normalise(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Check that the schemes the VOF computes are the ones it implements.
fn check_schemes(case: &Case, alpha1: &str) -> Result<Scheme> {
    let div = |name: &str| case.scheme("div", name).map_err(Error::from);
    let alpha_div = div("div(phi,alpha)")?;
    if Scheme::from_gauss(&alpha_div) != Some(Scheme::VanLeer) {
        return Err(Error::input(
            FV_SCHEMES,
            "divSchemes/div(phi,alpha)",
            format!(
                "scheme `{}` is not supported by the VOF",
                normalise(&alpha_div)
            ),
            "use `div(phi,alpha) Gauss vanLeer;`",
        ));
    }
    let phirb = div("div(phirb,alpha)")?;
    let phirb_scheme = Scheme::from_gauss(&phirb).ok_or_else(|| {
        Error::input(
            FV_SCHEMES,
            "divSchemes/div(phirb,alpha)",
            format!("scheme `{}` is not supported by the VOF", normalise(&phirb)),
            "use `div(phirb,alpha) Gauss linear;` (or Gauss vanLeer)",
        )
    })?;
    let ddt = case.scheme("ddt", "ddt(alpha)")?;
    if normalise(&ddt) != "Euler" {
        return Err(Error::input(
            FV_SCHEMES,
            "ddtSchemes/ddt(alpha)",
            format!(
                "time scheme `{}` is not supported by the VOF",
                normalise(&ddt)
            ),
            "use `default Euler;` in ddtSchemes",
        ));
    }
    let alpha2 = case.alpha2_name();
    for name in [
        format!("grad({alpha1})"),
        format!("grad({alpha2})"),
        "nHat".to_string(),
    ] {
        let g = case.scheme("grad", &name)?;
        if normalise(&g) != "Gauss linear" {
            return Err(Error::input(
                FV_SCHEMES,
                &format!("gradSchemes/{name}"),
                format!(
                    "gradient scheme `{}` is not supported by the VOF",
                    normalise(&g)
                ),
                "use `default Gauss linear;` in gradSchemes",
            ));
        }
    }
    let i = case.scheme("interpolation", "interpolate(nHat)")?;
    if normalise(&i) != "linear" {
        return Err(Error::input(
            FV_SCHEMES,
            "interpolationSchemes/interpolate(nHat)",
            format!(
                "interpolation scheme `{}` is not supported by the VOF",
                normalise(&i)
            ),
            "use `default linear;` in interpolationSchemes",
        ));
    }
    Ok(phirb_scheme)
}

#[cfg(test)]
mod tests {
    use super::n_alpha_corr_or_default;

    #[test]
    fn n_alpha_corr_defaults_to_cfdem_multiphase() {
        let k = "solvers/\"alpha.water.*\"/nAlphaCorr";
        assert_eq!(
            n_alpha_corr_or_default(Some(3), true, k).unwrap(),
            (3, None)
        );
        assert_eq!(
            n_alpha_corr_or_default(Some(2), false, k).unwrap(),
            (2, None)
        );
        let (n, note) = n_alpha_corr_or_default(None, false, k).unwrap();
        assert_eq!(n, 1);
        let note = note.unwrap();
        assert!(
            note.contains(k) && note.contains("cfdemSolverMultiphase"),
            "{note}"
        );
        let e = n_alpha_corr_or_default(None, true, k)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("system/fvSolution") && e.contains(k) && e.contains("MULESCorr yes"),
            "{e}"
        );
    }
}
