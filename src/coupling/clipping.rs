//! The preflight check's look at the first porosity mapping of a run (docs/stability.md):
//! grains packed beyond 1 - alphaMin in a closed box.
//!
//! A cell whose grains leave less than alphaMin of it to the fluid is clipped at alphaMin:
//! the solid volume above 1 - alphaMin is dropped. When grains move into or out of such a
//! cell, the fluid volume of the whole mesh, sum(eps_f V), changes by what the clip drops or
//! gives back. A box with an open patch lets that volume in or out; a closed box (no patch
//! imposes the pressure) is incompressible and rigid, so no flux can follow it, the VOF flux
//! cannot be made consistent with the change of eps_f (src/vof/flux_correction.rs), and alpha
//! leaves [0, 1]. Measured (stabilityPourAlphaMinLimit, docs/stability.md): 216 grains
//! poured onto an fcc bed (eps_f 0.20 ... 0.27 with the centre and divided models) in a
//! closed tank failed in 6 of the 7 variants whose first mapping clipped cells (alpha up to
//! 1.0148), and ran in the 3 that clipped none.

use super::properties::{CouplingProperties, MomCouple, FILE};
use super::void_fraction::Mapping;
use crate::error::{Error, Result};
use crate::foam::parallel::Op;
use crate::foam::Case;

/// The first mapping's clipped cells and their smallest unclipped eps_f.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clipping {
    /// Cells whose eps_f is below alphaMin.
    pub cells: usize,
    /// The smallest eps_f before the clip.
    pub eps_min: f64,
}

/// The clipped cells of `mapping` on cells of `volumes` at `alpha_min`.
pub fn clipping(mapping: &Mapping, volumes: &[f64], alpha_min: f64) -> Clipping {
    let mut out = Clipping {
        cells: 0,
        eps_min: 1.0,
    };
    for (&s, &v) in mapping.solid_volume.iter().zip(volumes) {
        if v > 0.0 {
            let eps = 1.0 - s / v;
            out.eps_min = out.eps_min.min(eps);
            if eps < alpha_min {
                out.cells += 1;
            }
        }
    }
    out
}

/// The refusal of a first mapping that clips cells of a closed box (`open`: some patch
/// imposes the pressure), if any. `model` names the void fraction model (its Props hold
/// alphaMin).
pub fn refusal(clip: Clipping, alpha_min: f64, model: &str, open: bool) -> Option<Error> {
    if clip.cells == 0 || open {
        return None;
    }
    Some(Error::input(
        FILE,
        &format!("{model}Props/alphaMin"),
        format!(
            "refused by the preflight check: the grains' first mapping clips {} cells at alphaMin \
             {alpha_min} (their eps_f down to {:.3}) in a closed box (no patch imposes the \
             pressure): the volume the clip drops changes as the grains move, a closed \
             incompressible box cannot follow, and alpha leaves [0, 1] \
             (stabilityPourAlphaMinLimit: 6 of the 7 variants that clipped failed, alpha up to \
             1.015)",
            clip.cells, clip.eps_min
        ),
        format!(
            "set alphaMin below {:.3} (the packing's smallest eps_f; stabilityPourAlphaMin ran \
             with alphaMin 0.1 on a bed mapped down to eps_f 0.196 (centre) and 0.2 on 0.229 \
             (divided)), or pack the grains less densely",
            clip.eps_min
        ),
    ))
}

/// The check of a run's first mapping (called once the initial particles are mapped): a
/// refusal stops the run, or with `preflightCheck warn` is printed. One-way runs (the fluid
/// sees no eps_f) and grains that never move are not checked.
pub fn check_first_mapping(
    case: &mut Case,
    props: &CouplingProperties,
    mapping: &Mapping,
    volumes: &[f64],
) -> Result<()> {
    if props.mom_couple == MomCouple::Off {
        return Ok(());
    }
    // the whole mesh's in a parallel run (every rank makes the same verdict)
    let comms = case.mesh().comms;
    let mut clip = clipping(mapping, volumes, props.alpha_min);
    clip.cells = comms.reduced(clip.cells as f64, Op::Sum)? as usize;
    clip.eps_min = comms.reduced(clip.eps_min, Op::Min)?;
    // grains that never move (no `fix nve...`: a fixed packing) keep what the clip drops
    // constant: nothing for the box to follow (staticPacking's centre variant clips)
    if clip.cells == 0 || !super::preflight::scene(case, props)?.dem.moving {
        return Ok(());
    }
    match refusal(
        clip,
        props.alpha_min,
        &props.void_fraction_name,
        open(case)?,
    ) {
        Some(e) if props.refuse => Err(e),
        Some(e) => {
            println!(
                "preflightCheck warn: running although refused:\n    {}",
                e.to_string().replace('\n', "\n    ")
            );
            Ok(())
        }
        None => Ok(()),
    }
}

/// Whether some patch of `case` imposes p_rgh (the box is open), on any rank.
pub fn open(case: &mut Case) -> Result<bool> {
    let mut open = false;
    for p in 0..case.mesh().patches.len() {
        open |= case.p_rgh_patch(p)?.fixes_value;
    }
    let comms = case.mesh().comms;
    Ok(comms.reduced(f64::from(u8::from(open)), Op::Max)? > 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipped_closed_box_is_refused_open_or_unclipped_is_not() {
        let mapping = Mapping {
            solid_volume: vec![0.5, 0.75, 0.1],
            ..Mapping::default()
        };
        let volumes = [1.0, 1.0, 1.0];
        let clip = clipping(&mapping, &volumes, 0.3);
        assert_eq!(clip.cells, 1);
        assert!((clip.eps_min - 0.25).abs() < 1e-12, "{clip:?}");
        let e = refusal(clip, 0.3, "centre", false).expect("refused");
        let text = e.to_string();
        assert!(text.contains("refused by the preflight check: "), "{text}");
        assert!(text.contains("centreProps/alphaMin"), "{text}");
        assert!(text.contains("set alphaMin below 0.250"), "{text}");
        assert!(refusal(clip, 0.3, "centre", true).is_none(), "open box");
        let none = clipping(&mapping, &volumes, 0.2);
        assert_eq!(none.cells, 0);
        assert!(
            refusal(none, 0.2, "centre", false).is_none(),
            "nothing clipped"
        );
    }
}
