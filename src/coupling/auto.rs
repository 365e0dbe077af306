//! `auto` models: `voidFractionModel auto`, `momCoupleModel auto` and `fluidVelocityModel
//! auto` chosen before the first step from the scene the preflight check reads (the grains'
//! SR and Re_p in the liquid), using the measured tables; each choice is logged with its
//! reason.
//!
//! | family | scene | choice | measured |
//! | --- | --- | --- | --- |
//! | voidFractionModel | grains created one by one or inserted, SR >= 3 | `centre` | settling1/3, pouring1/2 validated with centre at SR 4 |
//! | | ... SR < 3 | `porousSphere`, a = 4 | porousSphereSweep: a = 4 within 0.9 % of SR 4 at SR 1, 1.5 and 2 (a = 1: -24 % at SR 1) |
//! | | grains that start packed (`read_data`, a lattice `create_atoms`), SR >= 3 | `divided` | staticPacking: eps_f std along a line 0.084 (centre 0.224); ergun: -0.01 / -1.18 % of Ergun |
//! | | ... SR < 3 | `kernel` (quadratic) | denseBedEntry: p_rgh step noise 9.5 Pa (divided 44 136 Pa), 4x cheaper |
//! | | the choice refused by the preflight's displacement check | `kernel` | couette.toml: centre at SR 1 failed; the kernel's estimated kick is 4e-4 of the centre model's at SR 4.6 ([`choose_and_assess`]) |
//! | momCoupleModel | any | `implicit` | stabilityDrag: implicit and explicit ran alike in every variant; implicit keeps the fluid stable for any Ksl |
//! | fluidVelocityModel | Re_p < 20 in the liquid, SR >= 2, at most 100 grains, 3D, a single-particle drag law, two-way | `undisturbed` | settling1 (Re 0.34): +27.6 % -> +2.2 %; settling2 (Re 15.5): +3.7 % -> +0.8 % |
//! | | otherwise | `cellAverage` | settling3 (Re 161) +0.89 %; with 3000 grains undisturbed costs 2.35x the coupling, 1.14x the run (pouring1) |

use super::fluid_velocity;
use super::preflight::{assess, terminal, DemScene, Report, Scene, MANY};
use super::properties::{CouplingProperties, MomCouple};
use super::void_fraction::{self, CellLocator, MeshTopology, VoidFractionProps};

/// SR from which the centre model is chosen.
pub const SR_CENTRE: f64 = 3.0;
/// The porous sphere's a below it.
pub const A_POROUS: f64 = 4.0;
/// Re_p below which the undisturbed velocity is chosen ...
pub const RE_UNDISTURBED: f64 = 20.0;
/// ... on cells of at least this SR ...
pub const SR_UNDISTURBED: f64 = 2.0;
/// ... for at most this many grains (its cost grows with them).
pub const COUNT_UNDISTURBED: usize = 100;

/// Replaces the `auto` models of `props` by the scene's choices; returns the log lines.
/// `three_d`: the mesh has no empty patch.
pub fn choose(scene: &Scene, props: &mut CouplingProperties, three_d: bool) -> Vec<String> {
    let mut log = Vec::new();
    let auto = props.auto;
    if !(auto.void_fraction || auto.mom_couple || auto.fluid_velocity) {
        return log;
    }
    let d_max = scene
        .dem
        .grains
        .iter()
        .map(|g| g.diameter)
        .fold(0.0, f64::max);
    let sr = if d_max > 0.0 {
        scene.h.0 / d_max
    } else {
        f64::INFINITY
    };
    // the liquid: the denser phase
    let liquid = scene.phases.iter().max_by(|a, b| a.rho.total_cmp(&b.rho));
    let re_max = liquid.map_or(0.0, |phase| {
        scene
            .dem
            .grains
            .iter()
            .map(|g| phase.rho * terminal(props, g, phase, scene.g).0 * g.diameter / phase.mu)
            .fold(0.0, f64::max)
    });
    if scene.dem.grains.is_empty() {
        log.push("auto: no grain types found in the DEM script: the defaults stay (centre, implicit, cellAverage)".into());
    }
    if auto.void_fraction && !scene.dem.grains.is_empty() {
        let coarse = sr >= SR_CENTRE * (1.0 - 1e-9);
        let (name, a, why) = match (scene.dem.packed, coarse) {
            (false, true) => (
                "centre",
                1.0,
                format!("SR {sr:.2} >= {SR_CENTRE}: one cell holds a grain (settling1/3, pouring1/2 at SR 4)"),
            ),
            (false, false) => (
                "porousSphere",
                A_POROUS,
                format!("SR {sr:.2} < {SR_CENTRE}: the porous sphere with a = {A_POROUS} (porousSphereSweep: within 0.9 % of SR 4 at SR 1-2)"),
            ),
            (true, true) => (
                "divided",
                1.0,
                format!("the grains start packed, SR {sr:.2} >= {SR_CENTRE}: divided resolves a packing (staticPacking: eps_f std 0.084, centre 0.224)"),
            ),
            (true, false) => (
                "kernel",
                1.0,
                format!("the grains start packed, SR {sr:.2} < {SR_CENTRE}: the kernel keeps eps_f smooth in time (denseBedEntry: p_rgh noise 9.5 Pa, divided 44 136 Pa)"),
            ),
        };
        select_void_fraction(props, name, a);
        log.push(format!("auto: voidFractionModel {name}: {why}"));
    }
    if auto.mom_couple {
        props.mom_couple = MomCouple::Implicit;
        log.push("auto: momCoupleModel implicit: stable for any exchange coefficient (stabilityDrag: no variant failed)".into());
    }
    if auto.fluid_velocity {
        let filtered = props
            .forces
            .models()
            .iter()
            .find(|m| m.uses_filtered_velocity())
            .map(|m| m.name());
        let (name, why) = if let Some(law) = filtered {
            (
                "cellAverage",
                format!("{law} is written for the suspension's averaged velocity"),
            )
        } else if !three_d {
            ("cellAverage", "the mesh is 2D".to_string())
        } else if props.mom_couple == MomCouple::Off {
            (
                "cellAverage",
                "one-way coupling: the grains do not disturb the fluid".to_string(),
            )
        } else if props.smoothing_name != "off" {
            (
                "cellAverage",
                format!(
                    "smoothingModel {} spreads the force beyond the kernel that undisturbed's \
                     response is of",
                    props.smoothing_name
                ),
            )
        } else if scene.dem.grains.is_empty() {
            ("cellAverage", "no grain types found".to_string())
        } else if re_max < RE_UNDISTURBED
            && sr >= SR_UNDISTURBED
            && scene.dem.count <= COUNT_UNDISTURBED
        {
            (
                "undisturbed",
                format!("Re_p {re_max:.3} < {RE_UNDISTURBED}, SR {sr:.2} >= {SR_UNDISTURBED}, {}: the grain's own disturbance matters (settling1: +27.6 % with cellAverage, +2.2 % undisturbed)", grains(&scene.dem)),
            )
        } else {
            (
                "cellAverage",
                format!("Re_p {re_max:.3}, SR {sr:.2}, {}: the self-disturbance is small (settling3, Re 161: +0.89 %) or the correction too costly (3000 grains: 1.14x the run)", grains(&scene.dem)),
            )
        };
        props.fluid_velocity = fluid_velocity::new_model(name).expect("a model of MODEL_NAMES");
        log.push(format!("auto: fluidVelocityModel {name}: {why}"));
    }
    log
}

/// Selects the void fraction model `name` (with the porous sphere's `a`) in `props`.
fn select_void_fraction(props: &mut CouplingProperties, name: &str, a: f64) {
    let vf_props = VoidFractionProps {
        a,
        ..VoidFractionProps::default()
    };
    props.void_fraction =
        void_fraction::new_model(name, &vf_props).expect("a model of MODEL_NAMES");
    props.void_fraction_name = name.to_string();
}

/// [`choose`], then the preflight check of the choice. A void fraction model that `auto`
/// chose and that the check refuses for the fluid a grain displaces where it crosses a face
/// (the centre model at a small deltaT, docs/stability.md "The displaced fluid's kick") is
/// replaced by the kernel, whose width follows the cell size, so that it moves the solid
/// gradually at any SR (the porous sphere of a = 4 d_p holds one cell centre from SR 4 and
/// is the centre model there); the scene is then checked again. Returns the log lines and
/// the report.
pub fn choose_and_assess(
    scene: &Scene,
    props: &mut CouplingProperties,
    topo: &MeshTopology,
    locator: &dyn CellLocator,
    three_d: bool,
) -> (Vec<String>, Report) {
    let mut log = choose(scene, props, three_d);
    let mut report = assess(scene, props, topo, locator);
    if props.auto.void_fraction && report.refused_by("displacement") {
        log.push(format!(
            "auto: voidFractionModel kernel instead of {}: the preflight check refuses {} for the fluid a grain displaces where it crosses a face (docs/stability.md, \"The displaced fluid's kick\"); the kernel moves the solid gradually at any SR",
            props.void_fraction_name, props.void_fraction_name
        ));
        select_void_fraction(props, "kernel", 1.0);
        report = assess(scene, props, topo, locator);
    }
    (log, report)
}

/// The grain count as the messages give it: `N grains`, or, when some were not counted, how
/// they were taken.
fn grains(dem: &DemScene) -> String {
    if dem.uncounted {
        format!("{} grains (some not counted: a lattice `create_atoms` or an insertion without `nparticles` is taken as {MANY})", dem.count)
    } else {
        format!("{} grains", dem.count)
    }
}
