//! The DEM side: LIGGGHTS 3.8 driven through liggghts-bridge. The script is checked before
//! it is handed over (LIGGGHTS ends the whole process on a script error), first as text,
//! then by running it in a child process whose LIGGGHTS error is reported with the line of
//! the script that failed.

use std::path::{Path, PathBuf};
use std::process::Command;

use liggghts_bridge::Liggghts;

use super::forces::{FluidAtParticle, ParticleForce};
use crate::error::{Error, Result};

/// Hidden command-line flag of the solver binary: run a LIGGGHTS script in this process and
/// exit (used by [`preflight`]).
pub const PREFLIGHT_FLAG: &str = "--liggghts-preflight";

/// Hidden flag: run a whole stand-alone LIGGGHTS script (the init script, with its own
/// `run` and `write_restart`) in this process and exit (used by [`run_init`]).
pub const INIT_FLAG: &str = "--liggghts-init";

/// What the script says about the coupling.
#[derive(Debug, Clone)]
pub struct ScriptInfo {
    /// couple_every of `fix ... couple/cfd`.
    pub couple_every: Option<usize>,
    /// Whether `couple/cfd/force` (or its implicit variant) is there.
    pub has_force_fix: bool,
    /// Whether an insertion fix (`insert/...`) may add particles during the run.
    pub has_insertion: bool,
    /// The force fix is `couple/cfd/force/implicit`: LIGGGHTS computes the drag in every DEM
    /// step from the particle's drag coefficient and the fluid velocity at the particle.
    pub implicit_drag: bool,
}

fn display(p: &Path) -> String {
    p.display().to_string()
}

/// Text checks of the script: readable, with the coupling fixes.
pub fn check_script(path: &Path) -> Result<ScriptInfo> {
    let commands = super::dem_script::read(path).map_err(|e| {
        Error::input(
            &display(path),
            "liggghtsScript",
            format!("cannot read the LIGGGHTS script: {e}"),
            "set `liggghtsScript` in constant/couplingProperties to the DEM input (e.g. \"../DEM/in.liggghts_run\")",
        )
    })?;
    let mut couple_every = None;
    let mut has_cfd_fix = false;
    let mut has_force_fix = false;
    let mut has_insertion = false;
    let mut implicit_drag = false;
    for c in &commands {
        if c.words[0] != "fix" || c.words.len() < 4 {
            continue;
        }
        match c.words[3].as_str() {
            "couple/cfd" => {
                has_cfd_fix = true;
                couple_every = c.after("couple_every").and_then(|w| w.parse().ok());
            }
            "couple/cfd/force" => has_force_fix = true,
            "couple/cfd/force/implicit" => {
                has_force_fix = true;
                implicit_drag = true;
            }
            style if style.starts_with("insert/") => has_insertion = true,
            _ => {}
        }
    }
    if !has_cfd_fix || !has_force_fix {
        return Err(Error::input(
            &display(path),
            "fix couple/cfd",
            "the script lacks the coupling fixes",
            "add `fix cfd all couple/cfd couple_every <couplingInterval> mpi` and `fix cfd2 all couple/cfd/force`",
        ));
    }
    Ok(ScriptInfo {
        couple_every,
        has_force_fix,
        has_insertion,
        implicit_drag,
    })
}

/// Run the script in a child process (the solver binary with [`PREFLIGHT_FLAG`]) so that a
/// LIGGGHTS error cannot take the solver down; on failure report LIGGGHTS' message and the
/// line of the script it stopped at.
pub fn preflight(script: &Path, screen: &Path) -> Result<()> {
    run_child(PREFLIGHT_FLAG, script, screen)
}

/// Run the optional init script (packing, insertion, `write_restart` before the coupled
/// run, as CFDEMcoupling's in.liggghts_init) to its end in a child process; its LIGGGHTS
/// errors are reported like [`preflight`]'s.
pub fn run_init(script: &Path, screen: &Path) -> Result<()> {
    std::fs::metadata(script).map_err(|e| {
        Error::input(
            &display(script),
            "liggghtsInitScript",
            format!("cannot read the LIGGGHTS init script: {e}"),
            "correct `liggghtsInitScript` in constant/couplingProperties or remove it",
        )
    })?;
    run_child(INIT_FLAG, script, screen)
}

fn run_child(flag: &str, script: &Path, screen: &Path) -> Result<()> {
    let exe = std::env::current_exe()
        .map_err(|e| Error::Usage(format!("cannot find the solver binary: {e}")))?;
    let out = Command::new(exe)
        .arg(flag)
        .arg(script)
        .arg(screen)
        .output()
        .map_err(|e| Error::Usage(format!("cannot run the LIGGGHTS check: {e}")))?;
    if out.status.success() {
        return Ok(());
    }
    // LIGGGHTS may leave stray bytes after its last line when it exits on an error: read
    // the screen file leniently.
    let log = std::fs::read(screen)
        .map(|b| String::from_utf8_lossy(&b).into_owned())
        .unwrap_or_default();
    let err_line = log
        .lines()
        .find(|l| l.starts_with("ERROR"))
        .map(str::to_string)
        .unwrap_or_else(|| {
            let stderr = String::from_utf8_lossy(&out.stderr);
            let tail: Vec<&str> = stderr.lines().rev().take(5).collect();
            format!(
                "no ERROR line in its output (exit status {}; {})",
                out.status,
                tail.into_iter().rev().collect::<Vec<_>>().join(" | ")
            )
        });
    // With -echo screen LIGGGHTS echoes each command before it runs it: the last echoed
    // command before ERROR is the one that failed.
    let script_text = std::fs::read_to_string(script).unwrap_or_default();
    let before: Vec<&str> = log
        .lines()
        .take_while(|l| !l.starts_with("ERROR"))
        .collect();
    let failed = before
        .iter()
        .rev()
        .find_map(|l| {
            script_text
                .lines()
                .enumerate()
                .find(|(_, s)| !s.trim().is_empty() && s.trim() == l.trim())
        })
        .map(|(i, s)| format!(" at line {}: `{}`", i + 1, s.trim()))
        .unwrap_or_default();
    Err(Error::input(
        &display(script),
        "LIGGGHTS",
        format!("LIGGGHTS stopped{failed}: {err_line}"),
        format!("correct the script (LIGGGHTS' output: {})", display(screen)),
    ))
}

/// Run the script and set up the coupling fixes with `run 0`, unless the script leaves no
/// particles and inserts none (LIGGGHTS stops on a run without particles).
fn load(lmp: &mut Liggghts, script: &Path) -> liggghts_bridge::Result<()> {
    lmp.file(script)?;
    let inserts = check_script(script)
        .map(|i| i.has_insertion)
        .unwrap_or(false);
    if lmp.natoms() > 0 || inserts {
        lmp.command("run 0")?;
    }
    Ok(())
}

/// Body of the child processes of [`preflight`] (`init == false`: the script plus
/// `run 0`) and [`run_init`] (`init == true`: the script as it is); returns the exit code.
pub fn run_child_body(script: &str, screen: &str, init: bool) -> i32 {
    let args = ["-screen", screen, "-log", "none", "-echo", "screen"];
    match Liggghts::open(&args).and_then(|mut l| {
        if init {
            l.file(script)
        } else {
            load(&mut l, Path::new(script))
        }
    }) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("{e}");
            1
        }
    }
}

/// A running LIGGGHTS instance with the coupling fixes.
pub struct Dem {
    lmp: Liggghts,
    /// The drag goes to LIGGGHTS as `Ksl` and `uf` (`couple/cfd/force/implicit`).
    implicit_drag: bool,
    /// The script.
    pub script: PathBuf,
    /// LIGGGHTS' screen output.
    pub screen: PathBuf,
}

/// The particles as LIGGGHTS has them now (copied).
#[derive(Debug, Default, Clone)]
pub struct ParticleData {
    /// Atom ids.
    pub id: Vec<i32>,
    /// Positions.
    pub x: Vec<[f64; 3]>,
    /// Velocities.
    pub v: Vec<[f64; 3]>,
    /// Radii.
    pub radius: Vec<f64>,
}

fn dem_error(e: liggghts_bridge::Error) -> Error {
    Error::Usage(format!("LIGGGHTS: {e}"))
}

impl Dem {
    /// Load LIGGGHTS, run the script and `run 0` (sets up the dragforce property).
    /// `implicit_drag`: the script's force fix is `couple/cfd/force/implicit`
    /// ([`ScriptInfo::implicit_drag`]).
    pub fn open(script: &Path, screen: &Path, implicit_drag: bool) -> Result<Dem> {
        let screen_s = display(screen);
        let mut lmp = Liggghts::open(&["-screen", &screen_s, "-log", "none"]).map_err(dem_error)?;
        load(&mut lmp, script).map_err(dem_error)?;
        Ok(Dem {
            lmp,
            implicit_drag,
            script: script.to_path_buf(),
            screen: screen.to_path_buf(),
        })
    }

    /// LIGGGHTS' version string and library.
    pub fn version(&self) -> String {
        let v = self.lmp.version();
        format!(
            "{} ({})",
            v.liggghts.unwrap_or_else(|| "version unknown".into()),
            v.library.display()
        )
    }

    /// Number of particles in LIGGGHTS.
    pub fn natoms(&self) -> u64 {
        self.lmp.natoms()
    }

    /// The DEM time step.
    pub fn timestep(&self) -> Result<f64> {
        self.lmp.timestep().map_err(dem_error)
    }

    /// Run n DEM steps with the current fluid forces.
    pub fn run(&mut self, n: usize) -> Result<()> {
        self.lmp
            .command(&format!("run {n} post no"))
            .map_err(dem_error)
    }

    /// Copy the particle data into `out`.
    pub fn particles(&self, out: &mut ParticleData) -> Result<()> {
        out.id.clear();
        out.id.extend_from_slice(self.lmp.id().map_err(dem_error)?);
        out.x.clear();
        out.x.extend_from_slice(self.lmp.x().map_err(dem_error)?);
        out.v.clear();
        out.v.extend_from_slice(self.lmp.v().map_err(dem_error)?);
        out.radius.clear();
        out.radius
            .extend_from_slice(self.lmp.radius().map_err(dem_error)?);
        Ok(())
    }

    /// Set the fluid force on every particle (same order as [`Dem::particles`]): the
    /// total force as `dragforce`, held over the DEM steps to the next coupling; with the
    /// implicit drag the drag coefficient as `Ksl` and the fluid velocity at the particle
    /// as `uf` (LIGGGHTS adds `Ksl (uf - v)` with the velocity of every DEM step) and the
    /// other forces as `dragforce`.
    pub fn set_forces(
        &mut self,
        forces: &[ParticleForce],
        fluid: &[FluidAtParticle],
    ) -> Result<()> {
        let n = self.lmp.nlocal();
        if n != forces.len() || n != fluid.len() {
            return Err(Error::Usage(format!(
                "LIGGGHTS has {n} particles, the coupling computed {} forces",
                forces.len()
            )));
        }
        if !self.implicit_drag {
            let drag = self.lmp.dragforce_mut().map_err(dem_error)?;
            for (d, f) in drag.iter_mut().zip(forces) {
                *d = f.total();
            }
            return Ok(());
        }
        let other = self.lmp.dragforce_mut().map_err(dem_error)?;
        for (d, f) in other.iter_mut().zip(forces) {
            *d = f.other;
        }
        let ksl = self.lmp.ksl_mut().map_err(dem_error)?;
        for (k, f) in ksl.iter_mut().zip(forces) {
            *k = f.k;
        }
        let uf = self.lmp.uf_mut().map_err(dem_error)?;
        for (u, f) in uf.iter_mut().zip(fluid) {
            *u = f.u;
        }
        Ok(())
    }

    /// Delete particles by id.
    pub fn remove(&mut self, ids: &[i32]) -> Result<()> {
        if ids.is_empty() {
            return Ok(());
        }
        let list: Vec<String> = ids.iter().map(|i| i.to_string()).collect();
        self.lmp
            .command(&format!("group cfdemLost id {}", list.join(" ")))
            .and_then(|_| self.lmp.command("delete_atoms group cfdemLost"))
            .and_then(|_| self.lmp.command("group cfdemLost delete"))
            .map_err(dem_error)
    }
}
