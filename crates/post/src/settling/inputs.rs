//! The inputs of a settling validation besides the track: the case's `constant/` files
//! ([`read_case`]) and the particle of the LIGGGHTS script ([`read_dem_script`]).

use crate::error::{Error, Result};
use crate::foamfile::{self, Value};
use cfdem_models::forces::{DiFeliceModel, ForceProps};
use cfdem_text::foam_text::read as read_dict;
use std::path::{Path, PathBuf};

/// One phase of `constant/transportProperties`.
#[derive(Debug, Clone, PartialEq)]
pub struct Phase {
    /// Its name in `phases (...)`.
    pub name: String,
    /// Density, kg/m3.
    pub rho: f64,
    /// Kinematic viscosity, m2/s.
    pub nu: f64,
}

impl Phase {
    /// Dynamic viscosity `rho nu`, Pa s.
    pub fn mu(&self) -> f64 {
        self.rho * self.nu
    }
}

/// What the validation needs from a case's `constant/` files.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseSettings {
    /// The drag law of `forceModels` (`DiFeliceDrag` or `SchillerNaumannDrag`).
    pub drag: String,
    /// All of `forceModels`.
    pub force_models: Vec<String>,
    /// Settings of the force models (`DiFeliceDragProps/model`).
    pub force_props: ForceProps,
    /// `momCoupleModel` (`implicit`, `explicit`, `off`), if given.
    pub mom_couple: Option<String>,
    /// `voidFractionModel`, if given.
    pub void_fraction: Option<String>,
    /// `couplingInterval`, if given.
    pub coupling_interval: Option<f64>,
    /// `liggghtsScript`, relative to the case folder as given, resolved against it.
    pub liggghts_script: Option<PathBuf>,
    /// The phases in `phases (...)` order: the first is the liquid (`alpha.<name>`).
    pub phases: Vec<Phase>,
    /// `value` of `constant/g`, if the file exists.
    pub g: Option<[f64; 3]>,
}

/// The drag laws a settling reference can be computed for.
pub const DRAG_NAMES: [&str; 3] = ["DiFeliceDrag", "SchillerNaumannDrag", "GidaspowDrag"];

/// Reads `constant/couplingProperties`, `constant/transportProperties` and `constant/g`
/// of the case `dir`.
pub fn read_case(dir: &Path) -> Result<CaseSettings> {
    let cp_path = dir.join("constant").join("couplingProperties");
    let cp = read_dict(&cp_path)?;
    let invalid = |path: &Path, msg: String| Error::Invalid(format!("{}: {msg}", path.display()));
    let force_models = cp.word_list("forceModels").ok_or_else(|| {
        invalid(
            &cp_path,
            "no list `forceModels (...)`, e.g. `forceModels (DiFeliceDrag gradPForce);`".into(),
        )
    })?;
    let drags: Vec<&String> = force_models
        .iter()
        .filter(|m| DRAG_NAMES.contains(&m.as_str()))
        .collect();
    let drag = match drags.as_slice() {
        [d] => (*d).clone(),
        _ => {
            return Err(invalid(
                &cp_path,
                format!(
                    "forceModels ({}) must hold exactly one drag law of {}",
                    force_models.join(" "),
                    DRAG_NAMES.join(", ")
                ),
            ))
        }
    };
    let mut force_props = ForceProps::default();
    if let Some(m) = cp.dict("DiFeliceDragProps").and_then(|d| d.word("model")) {
        force_props.di_felice_model = match m {
            "A" => DiFeliceModel::A,
            "B" => DiFeliceModel::B,
            other => {
                return Err(invalid(
                    &cp_path,
                    format!("DiFeliceDragProps/model `{other}`: expected A or B"),
                ))
            }
        };
    }
    if let Some(phi) = cp.dict("GidaspowDragProps").and_then(|d| d.scalar("phi")) {
        force_props.gidaspow.phi = phi;
    }
    let liggghts_script = cp.word("liggghtsScript").map(|s| dir.join(s));

    let tp_path = dir.join("constant").join("transportProperties");
    let tp = read_dict(&tp_path)?;
    let names = tp.word_list("phases").ok_or_else(|| {
        invalid(
            &tp_path,
            "no list `phases (...)`, e.g. `phases (water air);`".into(),
        )
    })?;
    let mut phases = Vec::new();
    for name in names {
        let d = tp
            .dict(&name)
            .ok_or_else(|| invalid(&tp_path, format!("no sub-dictionary for phase `{name}`")))?;
        let get = |key: &str| {
            d.scalar(key)
                .filter(|v| *v > 0.0)
                .ok_or_else(|| invalid(&tp_path, format!("`{name}/{key}`: no positive number")))
        };
        phases.push(Phase {
            rho: get("rho")?,
            nu: get("nu")?,
            name,
        });
    }
    if phases.is_empty() {
        return Err(invalid(&tp_path, "`phases` is empty".into()));
    }
    let g_path = dir.join("constant").join("g");
    let g = if g_path.is_file() {
        match foamfile::read_entry(&g_path, "value")? {
            Some(Value::Vector(g)) => Some(g),
            _ => return Err(invalid(&g_path, "no vector entry `value`".into())),
        }
    } else {
        None
    };
    Ok(CaseSettings {
        drag,
        force_models,
        force_props,
        mom_couple: cp.word("momCoupleModel").map(str::to_string),
        void_fraction: cp.word("voidFractionModel").map(str::to_string),
        coupling_interval: cp.scalar("couplingInterval"),
        liggghts_script,
        phases,
        g,
    })
}

/// What a LIGGGHTS script says about its (single) particle.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DemParticle {
    /// `diameter X` of the first `set` command giving one.
    pub diameter: Option<f64>,
    /// `density X` of the first `set` command giving one.
    pub density: Option<f64>,
    /// `X Y Z` of the first `create_atoms N single X Y Z`.
    pub position: Option<[f64; 3]>,
}

/// The words of each command of a LIGGGHTS script, as LIGGGHTS 3.8 splits them (the one
/// tokenizer, [`cfdem_text::liggghts_script`]: `&` continuations, `#` comments outside
/// quotes, quoted words without their quotes); lines without a command left out.
pub fn script_commands(text: &str) -> impl Iterator<Item = Vec<String>> {
    cfdem_text::liggghts_script::commands(text)
        .into_iter()
        .map(|(_, words)| words.into_iter().map(|w| w.text).collect())
}

/// Parses a LIGGGHTS script for the particle's diameter, density and position. Values
/// that are not plain numbers (e.g. `${d}`) are left out.
pub fn parse_dem_script(text: &str) -> DemParticle {
    let mut p = DemParticle::default();
    for words in script_commands(text) {
        let w: Vec<&str> = words.iter().map(String::as_str).collect();
        let num = |i: usize| w.get(i).and_then(|s| s.parse::<f64>().ok());
        match w.first() {
            Some(&"set") => {
                for (k, key) in w.iter().enumerate() {
                    if *key == "diameter" && p.diameter.is_none() {
                        p.diameter = num(k + 1);
                    }
                    if *key == "density" && p.density.is_none() {
                        p.density = num(k + 1);
                    }
                }
            }
            Some(&"create_atoms") if w.get(2) == Some(&"single") && p.position.is_none() => {
                if let (Some(x), Some(y), Some(z)) = (num(3), num(4), num(5)) {
                    p.position = Some([x, y, z]);
                }
            }
            _ => {}
        }
    }
    p
}

/// Reads a LIGGGHTS script, see [`parse_dem_script`].
pub fn read_dem_script(path: &Path) -> Result<DemParticle> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    Ok(parse_dem_script(&text))
}
