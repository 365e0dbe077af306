//! constant/couplingProperties: one model per family, each with its `<model>Props`
//! sub-dictionary, as CFDEMcoupling users know it. Read with OpenFOAM's parser through the
//! shim; an unknown key or model name is an error that lists the valid ones.

use std::path::PathBuf;

use super::fluid_velocity::{self, FluidVelocityModel};
use super::forces::{DiFeliceModel, ForceProps, ForceSet, GidaspowDrag, MODEL_NAMES};
use super::smoothing::{self, ConstDiffSmoothingProps, SmoothingError, SmoothingModel};
use super::void_fraction::{self, KernelShape, VoidFractionModel, VoidFractionProps};
use crate::dict::{parse_label, parse_scalar, parse_switch};
use crate::error::{Error, Result};
use crate::foam::Case;

/// The file, relative to the CFD case.
pub const FILE: &str = "constant/couplingProperties";

/// Momentum coupling of the fluid to the particles (momCoupleModel).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MomCouple {
    /// Drag as an implicit term Ksl (U - Us) of the fluid momentum equation.
    Implicit,
    /// Drag as an explicit force density (the particles' drag, with opposite sign).
    Explicit,
    /// One-way coupling: the fluid sees neither the drag nor the particles' volume.
    Off,
}

/// What to do with particles that leave the mesh (lostParticles).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LostParticles {
    /// Delete them from LIGGGHTS and report them.
    Remove,
    /// Stop the run with an error.
    Stop,
}

/// The settings of constant/couplingProperties.
pub struct CouplingProperties {
    /// DEM steps per CFD step.
    pub coupling_interval: usize,
    /// Name of the void fraction model.
    pub void_fraction_name: String,
    /// The void fraction model.
    pub void_fraction: Box<dyn VoidFractionModel>,
    /// Lower bound of eps_f (alphaMin of the model's Props).
    pub alpha_min: f64,
    /// The force models.
    pub forces: ForceSet,
    /// Names of the force models, as given.
    pub force_names: Vec<String>,
    /// Momentum coupling.
    pub mom_couple: MomCouple,
    /// The fluid velocity the drag law sees (fluidVelocityModel).
    pub fluid_velocity: Box<dyn FluidVelocityModel>,
    /// The LIGGGHTS script of the coupled run, relative to the CFD case.
    pub liggghts_script: PathBuf,
    /// Optional LIGGGHTS script run to its end before the coupled run (packing, insertion,
    /// write_restart), relative to the CFD case.
    pub liggghts_init_script: Option<PathBuf>,
    /// Lost-particle policy.
    pub lost_particles: LostParticles,
    /// Name of the smoothing model.
    pub smoothing_name: String,
    /// The smoothing of the exchange fields.
    pub smoothing: Box<dyn SmoothingModel>,
    /// useDDTvoidfraction: the pressure equation has the source d(eps_f)/dt.
    pub use_ddt_voidfraction: bool,
    /// preflightCheck: `on` (default) stops a run that the preflight check refuses; `warn`
    /// prints the refusal and runs (for the stability studies that measure the limits).
    pub refuse: bool,
}

const VOID_FRACTION_MODELS: &[&str] = void_fraction::MODEL_NAMES;
const FORCE_MODELS: &[&str] = &MODEL_NAMES;

/// Top-level keys the file may hold.
fn valid_keys() -> Vec<String> {
    let mut keys: Vec<String> = [
        "couplingInterval",
        "voidFractionModel",
        "forceModels",
        "momCoupleModel",
        "fluidVelocityModel",
        "liggghtsScript",
        "liggghtsInitScript",
        "lostParticles",
        "smoothingModel",
        "useDDTvoidfraction",
        "preflightCheck",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    keys.extend(
        VOID_FRACTION_MODELS
            .iter()
            .chain(FORCE_MODELS)
            .chain(&smoothing::MODEL_NAMES[1..])
            .map(|m| format!("{m}Props")),
    );
    keys
}

struct Reader<'a> {
    case: &'a Case,
}

impl Reader<'_> {
    fn entry(&self, key: &str) -> Result<Option<(String, i32)>> {
        Ok(self.case.dict_entry(FILE, key)?)
    }

    fn bad(&self, key: &str, line: i32, problem: String, fix: String) -> Error {
        let file = if line >= 0 {
            format!("{FILE} (line {line})")
        } else {
            FILE.to_string()
        };
        Error::input(&file, key, problem, fix)
    }

    fn required(&self, key: &str, example: &str) -> Result<(String, i32)> {
        self.entry(key)?.ok_or_else(|| {
            Error::input(
                FILE,
                key,
                "required entry is missing",
                format!("add `{key} {example};`"),
            )
        })
    }

    fn word(&self, key: &str, valid: &[&str], default: Option<&str>) -> Result<String> {
        let (text, line) = match (self.entry(key)?, default) {
            (Some(e), _) => e,
            (None, Some(d)) => return Ok(d.to_string()),
            (None, None) => self.required(key, valid[0])?,
        };
        let w = text.trim().trim_matches('"').to_string();
        if valid.contains(&w.as_str()) {
            Ok(w)
        } else {
            Err(self.bad(
                key,
                line,
                format!("unknown {key} `{w}`"),
                format!("use one of: {}", valid.join(", ")),
            ))
        }
    }

    fn scalar(&self, key: &str, default: Option<f64>, example: &str) -> Result<f64> {
        match self.entry(key)? {
            None => default
                .map(Ok)
                .unwrap_or_else(|| self.required(key, example).map(|_| 0.0)),
            Some((t, line)) => parse_scalar(&t).ok_or_else(|| {
                self.bad(
                    key,
                    line,
                    format!("expected a number, found `{}`", t.trim()),
                    format!("write `{key} {example};`"),
                )
            }),
        }
    }

    /// Keys of a sub-dictionary must be among `valid`; the entry, if there, must be a
    /// dictionary.
    fn check_keys(&self, dict: &str, valid: &[&str]) -> Result<()> {
        if let Some((text, line)) = self.entry(dict)?.filter(|(t, _)| t != "{dictionary}") {
            return Err(self.bad(
                dict,
                line,
                format!("expected a dictionary, found `{}`", text.trim()),
                format!(
                    "write `{dict} {{ ... }}` with keys among: {}",
                    valid.join(", ")
                ),
            ));
        }
        for k in self.case.dict_keys(FILE, dict)? {
            let k = k.trim_end_matches('/');
            if !valid.contains(&k) {
                return Err(Error::input(
                    FILE,
                    &format!("{dict}/{k}"),
                    format!("unknown key `{k}`"),
                    format!("valid keys of {dict}: {}", valid.join(", ")),
                ));
            }
        }
        Ok(())
    }
}

impl CouplingProperties {
    /// Read constant/couplingProperties; `Ok(None)` if the case has none (pure VOF).
    pub fn read(case: &mut Case) -> Result<Option<CouplingProperties>> {
        if !case.read_dict(FILE)? {
            // OpenFOAM treats a dictionary without a FoamFile header as absent.
            if std::path::Path::new(&case.path()).join(FILE).exists() {
                return Err(Error::input(
                    FILE,
                    "FoamFile",
                    "the file has no FoamFile header, so OpenFOAM does not read it",
                    "start it with `FoamFile { version 2.0; format ascii; class dictionary; object couplingProperties; }`",
                ));
            }
            return Ok(None);
        }
        let r = Reader { case };
        let valid = valid_keys();
        for k in case.dict_keys(FILE, "")? {
            let k = k.trim_end_matches('/');
            if k != "FoamFile" && !valid.iter().any(|v| v == k) {
                return Err(Error::input(
                    FILE,
                    k,
                    format!("unknown key `{k}`"),
                    format!("valid keys: {}", valid.join(", ")),
                ));
            }
        }

        let (ci, line) = r.required("couplingInterval", "100")?;
        let coupling_interval = parse_label(&ci).filter(|n| *n >= 1).ok_or_else(|| {
            r.bad(
                "couplingInterval",
                line,
                format!("expected a positive integer, found `{}`", ci.trim()),
                "write `couplingInterval 100;` (DEM steps per CFD step)".into(),
            )
        })? as usize;

        let vf_name = r.word("voidFractionModel", VOID_FRACTION_MODELS, None)?;
        let props_dict = format!("{vf_name}Props");
        r.check_keys(
            &props_dict,
            &[
                "alphaMin",
                "a",
                "maxCellsPerParticle",
                "subSamples",
                "shape",
            ],
        )?;
        let sub = |k: &str| format!("{props_dict}/{k}");
        let alpha_min = r.scalar(&sub("alphaMin"), Some(0.3), "0.3")?;
        if !(0.0..1.0).contains(&alpha_min) {
            return Err(Error::input(
                FILE,
                &sub("alphaMin"),
                "must be in [0, 1)",
                "use e.g. `alphaMin 0.3;`",
            ));
        }
        let a = r.scalar(&sub("a"), Some(1.0), "4")?;
        let max_cells = r.scalar(&sub("maxCellsPerParticle"), Some(1000.0), "1000")?;
        let sub_samples = r.scalar(&sub("subSamples"), Some(4.0), "4")?;
        let shape = r.word(&sub("shape"), KernelShape::NAMES, Some("quadratic"))?;
        let shape = KernelShape::from_name(&shape).expect("checked against the names");
        let vf_props = VoidFractionProps {
            a,
            max_cells_per_particle: max_cells.max(1.0) as usize,
            sub_samples: sub_samples.max(1.0) as usize,
            shape,
        };
        let void_fraction = void_fraction::new_model(&vf_name, &vf_props).map_err(|e| {
            Error::input(
                FILE,
                &props_dict,
                e.to_string(),
                "correct the setting".to_string(),
            )
        })?;

        let (fm, line) = r.required("forceModels", "(DiFeliceDrag gradPForce)")?;
        let force_names: Vec<String> = fm
            .trim()
            .trim_start_matches(|c: char| c.is_ascii_digit())
            .trim_start_matches('(')
            .trim_end_matches(')')
            .split_whitespace()
            .map(str::to_string)
            .collect();
        for f in &force_names {
            if !FORCE_MODELS.contains(&f.as_str()) {
                return Err(r.bad(
                    "forceModels",
                    line,
                    format!("unknown force model `{f}`"),
                    format!("use some of: {}", FORCE_MODELS.join(", ")),
                ));
            }
        }
        r.check_keys("DiFeliceDragProps", &["model"])?;
        let di_felice_model = match r
            .word("DiFeliceDragProps/model", &["A", "B"], Some("A"))?
            .as_str()
        {
            "B" => DiFeliceModel::B,
            _ => DiFeliceModel::A,
        };
        r.check_keys("GidaspowDragProps", &["phi"])?;
        let phi = r.scalar("GidaspowDragProps/phi", Some(1.0), "1")?;
        if !(phi > 0.0 && phi.is_finite()) {
            return Err(Error::input(
                FILE,
                "GidaspowDragProps/phi",
                format!("the drag factor must be > 0, found {phi}"),
                "use `phi 1;` (no correction)",
            ));
        }
        let names: Vec<&str> = force_names.iter().map(String::as_str).collect();
        let props = ForceProps {
            di_felice_model,
            gidaspow: GidaspowDrag { phi },
        };
        let forces = ForceSet::new(&names, &props).map_err(|e| {
            r.bad(
                "forceModels",
                line,
                e.to_string(),
                "select exactly one drag model (DiFeliceDrag, SchillerNaumannDrag or GidaspowDrag)"
                    .into(),
            )
        })?;

        let mom_couple = match r
            .word("momCoupleModel", &["implicit", "explicit", "off"], None)?
            .as_str()
        {
            "explicit" => MomCouple::Explicit,
            "off" => MomCouple::Off,
            _ => MomCouple::Implicit,
        };
        let fv_name = r.word(
            "fluidVelocityModel",
            &fluid_velocity::MODEL_NAMES,
            Some("cellAverage"),
        )?;
        let fluid_velocity =
            fluid_velocity::new_model(&fv_name).expect("a name of MODEL_NAMES, checked above");
        if fluid_velocity.corrects() && mom_couple == MomCouple::Off {
            return Err(Error::input(
                FILE,
                "fluidVelocityModel",
                format!(
                    "`{fv_name}` corrects the fluid velocity for the particle's own disturbance, \
                     but with `momCoupleModel off` (one-way) the particles do not disturb the fluid"
                ),
                "use `fluidVelocityModel cellAverage;` or a two-way momCoupleModel (implicit, explicit)",
            ));
        }
        if let Some(m) = forces
            .models()
            .iter()
            .find(|m| fluid_velocity.corrects() && m.uses_filtered_velocity())
        {
            return Err(Error::input(
                FILE,
                "fluidVelocityModel",
                format!(
                    "`{fv_name}` cannot apply to {}: that law is written for the averaged fluid \
                     velocity of a suspension, which includes the particles' disturbances",
                    m.name()
                ),
                "use `fluidVelocityModel cellAverage;` with it, or a single-particle drag law \
                 (DiFeliceDrag, SchillerNaumannDrag)",
            ));
        }
        let (script, _) = match r.entry("liggghtsScript")? {
            Some(e) => e,
            None => ("\"../DEM/in.liggghts_run\"".to_string(), -1),
        };
        let liggghts_init_script = r
            .entry("liggghtsInitScript")?
            .map(|(t, _)| PathBuf::from(t.trim().trim_matches('"')));
        let lost_particles = match r
            .word("lostParticles", &["remove", "stop"], Some("remove"))?
            .as_str()
        {
            "stop" => LostParticles::Stop,
            _ => LostParticles::Remove,
        };
        let (smoothing_name, smoothing) = read_smoothing(&r)?;
        let use_ddt_voidfraction = match r.entry("useDDTvoidfraction")? {
            None => true,
            Some((t, line)) => parse_switch(&t).ok_or_else(|| {
                r.bad(
                    "useDDTvoidfraction",
                    line,
                    format!("expected a switch, found `{}`", t.trim()),
                    "write `useDDTvoidfraction on;` (the default) or `useDDTvoidfraction off;`"
                        .into(),
                )
            })?,
        };
        let refuse = r.word("preflightCheck", &["on", "warn"], Some("on"))? == "on";
        Ok(Some(CouplingProperties {
            refuse,
            coupling_interval,
            void_fraction_name: vf_name,
            void_fraction,
            alpha_min,
            forces,
            force_names,
            mom_couple,
            fluid_velocity,
            liggghts_script: PathBuf::from(script.trim().trim_matches('"')),
            liggghts_init_script,
            lost_particles,
            smoothing_name,
            smoothing,
            use_ddt_voidfraction,
        }))
    }
}

/// smoothingModel (default off) and constDiffSmoothingProps.
fn read_smoothing(r: &Reader<'_>) -> Result<(String, Box<dyn SmoothingModel>)> {
    const PROPS: &str = "constDiffSmoothingProps";
    let name = r.word("smoothingModel", smoothing::MODEL_NAMES, Some("off"))?;
    r.check_keys(PROPS, &["lowerLimit", "upperLimit", "smoothingLength"])?;
    let mut props = ConstDiffSmoothingProps::default();
    if name == "constDiffSmoothing" {
        let key = |k: &str| format!("{PROPS}/{k}");
        props.lower_limit = r.scalar(&key("lowerLimit"), Some(props.lower_limit), "0.1")?;
        props.upper_limit = r.scalar(&key("upperLimit"), Some(props.upper_limit), "1e10")?;
        props.smoothing_length = r.scalar(&key("smoothingLength"), None, "0.006")?;
    }
    let model = smoothing::new_model(&name, &props).map_err(|e| {
        let (key, fix) = match &e {
            SmoothingError::BadSetting {
                setting: "smoothingLength",
                ..
            } => (
                format!("{PROPS}/smoothingLength"),
                "give the diffusion length in m, e.g. `smoothingLength 0.006;` (2 to 3 cells)",
            ),
            SmoothingError::BadSetting { .. } => (
                format!("{PROPS}/lowerLimit"),
                "bound the smoothed void fraction with lowerLimit < upperLimit, e.g. `lowerLimit 0.1; upperLimit 1e10;`",
            ),
            SmoothingError::UnknownModel { .. } => (
                "smoothingModel".to_string(),
                "use off or constDiffSmoothing",
            ),
        };
        Error::input(FILE, &key, e.to_string(), fix)
    })?;
    Ok((name, model))
}
