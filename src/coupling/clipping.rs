//! The preflight check's look at the first porosity mapping of a run (docs/stability.md):
//! solid volume dropped at alphaMin in a closed box.
//!
//! A cell whose grains leave less than alphaMin of it to the fluid passes the solid above
//! 1 - alphaMin on to the cells around it (crates/models/src/void_fraction/keep.rs), so the
//! mesh's fluid volume sum(eps_f V) stays the particles' complement. Only when every cell
//! reachable from a full one is full is the rest dropped, as the clip of CFDEMcoupling does.
//! When grains move into or out of such a region, the fluid volume of the whole mesh changes by
//! what the clip drops or gives back. A box with an open patch lets that volume in or out; a
//! closed box (no patch imposes the pressure) is incompressible and rigid, so no flux can
//! follow it, the VOF flux cannot be made consistent with the change of eps_f
//! (src/vof/flux_correction.rs), and alpha leaves [0, 1]. Measured with the clip that dropped
//! every excess (stabilityPourAlphaMinLimit, docs/stability.md): 216 grains poured onto an
//! fcc bed (eps_f 0.20 ... 0.27 with the centre and divided models) in a closed tank failed in
//! 6 of the 7 variants whose first mapping clipped cells (alpha up to 1.0148); with the
//! excess passed on, all 10 ran.

use super::properties::{CouplingProperties, MomCouple, FILE};
use super::void_fraction::Mapping;
use crate::error::{Error, Result};
use crate::foam::parallel::Op;
use crate::foam::Case;

/// The solid volume a mapping dropped at alphaMin, and all it mapped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clipping {
    /// Solid volume without room (dropped by the clip), m3.
    pub dropped: f64,
    /// Solid volume mapped onto the mesh, m3.
    pub solid: f64,
}

impl Clipping {
    /// What `mapping` (made by [`Mapping::void_fraction`]) dropped.
    pub fn of(mapping: &Mapping) -> Self {
        Clipping {
            dropped: mapping.dropped_volume,
            solid: mapping.total_solid_volume(),
        }
    }

    /// Whether more than round-off (1e-12 of the solid) was dropped.
    pub fn drops(&self) -> bool {
        self.dropped > 1e-12 * self.solid
    }
}

/// The refusal of a first mapping that drops solid volume in a closed box (`open`: some
/// patch imposes the pressure), if any. `model` names the void fraction model (its Props hold
/// alphaMin).
pub fn refusal(clip: Clipping, alpha_min: f64, model: &str, open: bool) -> Option<Error> {
    if !clip.drops() || open {
        return None;
    }
    Some(Error::input(
        FILE,
        &format!("{model}Props/alphaMin"),
        format!(
            "refused by the preflight check: the grains' first mapping has no room for {:.3e} \
             m3 of their {:.3e} m3 at alphaMin {alpha_min} (every cell around the full ones is \
             full) in a closed box (no patch imposes the pressure): the volume the clip drops \
             changes as the grains move, a closed incompressible box cannot follow, and alpha \
             leaves [0, 1] (stabilityPourAlphaMinLimit, with the clip dropping every excess: 6 \
             of the 7 variants that clipped failed, alpha up to 1.015)",
            clip.dropped, clip.solid
        ),
        "set a lower alphaMin, or give the grains more room (a larger box, fewer grains)"
            .to_string(),
    ))
}

/// The check of a run's first mapping (called once the initial particles are mapped): a
/// refusal stops the run, or with `preflightCheck warn` is printed. One-way runs (the fluid
/// sees no eps_f) and grains that never move are not checked. The cells' volumes (the
/// caller's) are no longer needed: the mapping records what it dropped.
pub fn check_first_mapping(
    case: &mut Case,
    props: &CouplingProperties,
    mapping: &Mapping,
    _volumes: &[f64],
) -> Result<()> {
    if props.mom_couple == MomCouple::Off {
        return Ok(());
    }
    // the whole mesh's in a parallel run (every rank makes the same verdict)
    let comms = case.mesh().comms;
    let mut clip = Clipping::of(mapping);
    clip.dropped = comms.reduced(clip.dropped, Op::Sum)?;
    clip.solid = comms.reduced(clip.solid, Op::Sum)?;
    // grains that never move (no `fix nve...`: a fixed packing) keep what the clip drops
    // constant: nothing for the box to follow
    if !clip.drops() || !super::preflight::scene(case, props)?.dem.moving {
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

    /// A first mapping that drops volume in a closed box is refused; the same mapping whose
    /// excess was passed on (nothing dropped), or an open box, is not.
    #[test]
    fn dropped_volume_in_a_closed_box_is_refused_kept_or_open_is_not() {
        let mut mapping = Mapping {
            solid_volume: vec![0.5, 0.75, 0.1],
            ..Mapping::default()
        };
        // no neighbours: the clip drops the 0.05 above 1 - 0.3 of the second cell
        let mut eps = [0.0; 3];
        assert_eq!(mapping.void_fraction(&[1.0; 3], 0.3, &mut eps), 1);
        let clip = Clipping::of(&mapping);
        assert!((clip.dropped - 0.05).abs() < 1e-12, "{clip:?}");
        let e = refusal(clip, 0.3, "centre", false).expect("refused");
        let text = e.to_string();
        assert!(text.contains("refused by the preflight check: "), "{text}");
        assert!(text.contains("centreProps/alphaMin"), "{text}");
        assert!(text.contains("no room for 5.000e-2 m3"), "{text}");
        assert!(refusal(clip, 0.3, "centre", true).is_none(), "open box");
        let kept = Clipping {
            dropped: 1e-13 * clip.solid,
            ..clip
        };
        assert!(
            refusal(kept, 0.3, "centre", false).is_none(),
            "round-off is not a drop"
        );
    }
}
