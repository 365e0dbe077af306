//! What the preflight check reads from the DEM script: the grain types, materials, DEM step,
//! entry speeds and grain count (module docs of [`super`]).

use std::path::Path;

use super::super::dem_script::{self, Command};
use crate::error::{Error, Result};

/// One grain type of the DEM script.
#[derive(Debug, Clone, PartialEq)]
pub struct GrainType {
    /// Where it is defined (command and file).
    pub source: String,
    /// LIGGGHTS atom type.
    pub atom_type: usize,
    /// Diameter, m.
    pub diameter: f64,
    /// Density, kg/m3.
    pub density: f64,
}

/// What the checks need from the DEM script.
#[derive(Debug, Clone, Default)]
pub struct DemScene {
    /// The grain types (distinct diameter, density and atom type).
    pub grains: Vec<GrainType>,
    /// Young's modulus per atom type (index 0 = type 1).
    pub youngs: Vec<f64>,
    /// Poisson's ratio per atom type.
    pub poisson: Vec<f64>,
    /// The DEM step.
    pub timestep: Option<f64>,
    /// The largest speed a grain is given when it is created or inserted.
    pub entry_speed: f64,
    /// The drag is implicit in every DEM step (`couple/cfd/force/implicit`).
    pub implicit_drag: bool,
    /// What could not be read (printed with the report).
    pub notes: Vec<String>,
    /// The first grain type with a diameter or density that is not a positive number.
    pub invalid: Option<String>,
    /// The number of grains the script creates and inserts (`create_atoms ... single`: 1,
    /// `nparticles N` of insertions, the atoms of data files; a `create_atoms` on a lattice
    /// region counts as [`MANY`]).
    pub count: usize,
    /// Some grains were not counted but taken as [`MANY`] (a lattice `create_atoms`, an
    /// insertion without `nparticles`).
    pub uncounted: bool,
    /// The grains start as a packing: `read_data` or `create_atoms` on a lattice region.
    pub packed: bool,
    /// The grains move: the script integrates them (`fix ... nve...`).
    pub moving: bool,
}

/// The count given to a lattice `create_atoms` (its number is LIGGGHTS' to compute).
pub const MANY: usize = 1000;

/// The grain types and materials of the script at `path`, named `shown` in the messages
/// (read_data files relative to `data_dir`).
pub fn dem_scene(path: &Path, shown: &str, data_dir: &Path) -> Result<DemScene> {
    let commands = dem_script::read(path).map_err(|e| {
        Error::input(
            &path.display().to_string(),
            "liggghtsScript",
            format!("cannot read the LIGGGHTS script: {e}"),
            "set `liggghtsScript` in constant/couplingProperties to the DEM input",
        )
    })?;
    scene_of(&commands, shown, data_dir)
}

/// The scene of [`dem_scene`] from the commands of the script named `shown`.
pub fn scene_of(commands: &[Command], shown: &str, data_dir: &Path) -> Result<DemScene> {
    let mut scene = DemScene::default();
    let name = shown.to_string();
    for c in commands {
        let w = |i: usize| c.words.get(i).map(String::as_str).unwrap_or("");
        match w(0) {
            "timestep" => scene.timestep = w(1).parse().ok(),
            "velocity" if w(2) == "set" => {
                let v: Vec<f64> = (3..6).filter_map(|i| w(i).parse().ok()).collect();
                scene.entry_speed = scene.entry_speed.max(norm(&v));
            }
            "set" => {
                if let (Some(d), Some(rho)) =
                    (c.number_after("diameter"), c.number_after("density"))
                {
                    let atom_type = if w(1) == "type" {
                        w(2).parse().unwrap_or(1)
                    } else {
                        1
                    };
                    push_grain(&mut scene, &name, c, atom_type, d, rho);
                }
            }
            "read_data" => {
                scene.packed = true;
                read_data(&mut scene, &data_dir.join(w(1)), w(1));
            }
            "create_atoms" => {
                if w(2) == "single" {
                    scene.count = scene.count.saturating_add(1);
                } else {
                    scene.packed = true;
                    scene.uncounted = true;
                    scene.count = scene.count.saturating_add(MANY);
                }
            }
            "fix" => match w(3) {
                "particletemplate/sphere" => {
                    let atom_type = c.number_after("atom_type").unwrap_or(1.0) as usize;
                    let rho = constant_after(c, "density");
                    let r = constant_after(c, "radius");
                    match (rho, r) {
                        (Some(rho), Some(r)) => push_grain(&mut scene, &name, c, atom_type, 2.0 * r, rho),
                        _ => scene.notes.push(format!(
                            "{name}:{}: particletemplate `{}` has no `constant` density and radius: not checked",
                            c.line,
                            w(1)
                        )),
                    }
                }
                "property/global" => {
                    let values = || -> Vec<f64> {
                        c.words[6..].iter().filter_map(|x| x.parse().ok()).collect()
                    };
                    match (w(4), w(5)) {
                        ("youngsModulus", "peratomtype") => scene.youngs = values(),
                        ("poissonsRatio", "peratomtype") => scene.poisson = values(),
                        _ => {}
                    }
                }
                "couple/cfd/force/implicit" => scene.implicit_drag = true,
                style if style.starts_with("nve") => scene.moving = true,
                style if style.starts_with("insert/") => {
                    let n = c.number_after("nparticles").map(|n| n as usize);
                    scene.uncounted |= n.is_none();
                    scene.count = scene.count.saturating_add(n.unwrap_or(MANY));
                    if c.after("vel") != Some("constant") {
                        continue;
                    }
                    let i = c.words.iter().position(|x| x == "vel").unwrap_or(0);
                    let v: Vec<f64> = (i + 2..i + 5).filter_map(|k| w(k).parse().ok()).collect();
                    scene.entry_speed = scene.entry_speed.max(norm(&v));
                }
                _ => {}
            },
            _ => {}
        }
    }
    if let Some(problem) = &scene.invalid {
        return Err(Error::input(
            &name,
            "diameter",
            problem.clone(),
            "give every grain a positive diameter (set ... diameter D, particletemplate radius constant R) and density",
        ));
    }
    Ok(scene)
}

pub(super) fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The number after `key constant`.
fn constant_after(c: &Command, key: &str) -> Option<f64> {
    let i = c.words.iter().position(|w| w == key)?;
    (c.words.get(i + 1)? == "constant").then_some(())?;
    c.words.get(i + 2)?.parse().ok()
}

fn push_grain(scene: &mut DemScene, file: &str, c: &Command, atom_type: usize, d: f64, rho: f64) {
    let source = format!(
        "{file}:{} `{}`",
        c.line,
        c.words[..c.words.len().min(3)].join(" ")
    );
    if !(d > 0.0 && d.is_finite() && rho > 0.0 && rho.is_finite()) {
        scene.invalid.get_or_insert(format!(
            "{source}: a grain of diameter {d} (radius {}) and density {rho}: both must be positive numbers",
            0.5 * d
        ));
        return;
    }
    let g = GrainType {
        source,
        atom_type,
        diameter: d,
        density: rho,
    };
    let known = scene
        .grains
        .iter()
        .any(|x| x.atom_type == g.atom_type && x.diameter == g.diameter && x.density == g.density);
    if !known {
        scene.grains.push(g);
    }
}

/// The grains of a LIGGGHTS data file (atom style granular).
fn read_data(scene: &mut DemScene, path: &Path, shown: &str) {
    let Ok(text) = std::fs::read_to_string(path) else {
        scene.notes.push(format!(
            "read_data {shown}: not there yet (written by the init script?): its grains are not checked"
        ));
        return;
    };
    let mut in_atoms = false;
    for line in text.lines() {
        let t = line.split('#').next().unwrap_or("").trim();
        if t.is_empty() {
            continue;
        }
        if t.starts_with(|c: char| c.is_ascii_alphabetic()) {
            in_atoms = t.starts_with("Atoms");
            continue;
        }
        if !in_atoms {
            continue;
        }
        let v: Vec<f64> = t
            .split_whitespace()
            .filter_map(|x| x.parse().ok())
            .collect();
        if v.len() >= 7 {
            let command = Command {
                words: vec!["read_data".into(), shown.into()],
                line: 0,
            };
            push_grain(scene, shown, &command, v[1] as usize, v[2], v[3]);
        }
    }
}

#[cfg(test)]
mod tests {
    /// The particle count saturates: two insertions of 1e300 particles (a fuzzed script: the
    /// sum overflowed and panicked with overflow checks on) count as usize::MAX.
    #[test]
    fn huge_insertions_saturate_the_count() {
        let text = "fix ins1 all insert/rate/region seed 1 nparticles 1e300 region r\n\
                    fix ins2 all insert/rate/region seed 1 nparticles 1e300 region r\n";
        let commands = super::super::super::dem_script::parse(text);
        let scene = super::scene_of(&commands, "in", std::path::Path::new("/nonexistent")).unwrap();
        assert_eq!(scene.count, usize::MAX);
    }
}
