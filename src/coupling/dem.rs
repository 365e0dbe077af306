//! The DEM side: LIGGGHTS 3.8 driven through liggghts-bridge. The script is checked before
//! it is handed over (LIGGGHTS ends the whole process on a script error), first as text,
//! then by running it in a child process whose LIGGGHTS error is reported with the line of
//! the script that failed.

use std::path::{Path, PathBuf};
use std::process::Command;

use liggghts_bridge::Liggghts;

use super::cfdem_script::LIGGGHTS_ARGS;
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
    /// The data exchange of `fix ... couple/cfd` is `mpi` (the word after couple_every N).
    pub mpi: bool,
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
    script_info(&commands, path)
}

/// The text checks of [`check_script`] on the commands of the script at `path`.
pub fn script_info(commands: &[super::dem_script::Command], path: &Path) -> Result<ScriptInfo> {
    let mut couple_every = None;
    let mut mpi = true;
    let mut has_cfd_fix = false;
    let mut has_force_fix = false;
    let mut has_insertion = false;
    let mut implicit_drag = false;
    for c in commands {
        if c.words[0] != "fix" || c.words.len() < 4 {
            continue;
        }
        match c.words[3].as_str() {
            "couple/cfd" => {
                has_cfd_fix = true;
                couple_every = c.after("couple_every").and_then(|w| w.parse().ok());
                let at = c.words.iter().position(|w| w == "couple_every");
                mpi = at
                    .and_then(|i| c.words.get(i + 2))
                    .is_none_or(|m| m == "mpi");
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
        mpi,
        has_force_fix,
        has_insertion,
        implicit_drag,
    })
}

/// The checks of [`super::cfdem_script::check`] (`processors`, seeds) on the script at
/// `path`, before LIGGGHTS sees it, for LIGGGHTS on `ranks` ranks; the seeds accepted
/// under `-seedtolerant` get their log line here.
pub fn check_conventions(path: &Path, ranks: usize) -> Result<()> {
    let commands = super::dem_script::read(path).map_err(|e| {
        Error::input(
            &display(path),
            "liggghtsScript / liggghtsInitScript",
            format!("cannot read the LIGGGHTS script: {e}"),
            "correct the script's path in constant/couplingProperties",
        )
    })?;
    for note in super::cfdem_script::check(&commands, path, ranks)? {
        println!("{note}");
    }
    Ok(())
}

/// The error of a run script that cannot be read.
fn unreadable(script: &Path, e: std::io::Error) -> Error {
    Error::input(
        &display(script),
        "liggghtsScript",
        format!("cannot read the LIGGGHTS script: {e}"),
        "set `liggghtsScript` in constant/couplingProperties to the DEM input",
    )
}

/// The run script as it runs: the script itself, or, if it ends with `run N` (CFDEM's
/// `run 1`), a copy at `out` with that command commented out (the solver's `run 0` sets up
/// the fixes, and the DEM time stays the CFD time), with a log line.
pub fn without_trailing_run(script: &Path, out: &Path) -> Result<PathBuf> {
    let text = std::fs::read_to_string(script).map_err(|e| unreadable(script, e))?;
    let commands = super::dem_script::parse(&text);
    let Some(run) = super::cfdem_script::trailing_run(&commands) else {
        return Ok(script.to_path_buf());
    };
    println!(
        "LIGGGHTS: {} line {}: `{}` at the end of the script: left out (CFDEM's twoWayMPI \
         runs it, one DEM step before the coupling starts; here the DEM time stays the CFD \
         time): {}",
        display(script),
        run.line,
        run.words.join(" "),
        display(out)
    );
    std::fs::write(out, super::cfdem_script::comment_out(&text, run.line))
        .map_err(|e| Error::Usage(format!("cannot write {}: {e}", display(out))))?;
    Ok(out.to_path_buf())
}

/// couple_every `n` of `fix couple/cfd` against `interval` (couplingInterval): in `mpi`
/// mode (CFDEM's twoWayMPI) the CFD side runs `run couplingInterval` and exchanges the data
/// itself, so couple_every sets no schedule: a different number gets a log line. Another
/// mode (`file`: CFDEM's twoWayFiles) is refused.
pub fn couple_every_line(script: &Path, n: usize, mpi: bool, interval: usize) -> Result<()> {
    if !mpi {
        return Err(Error::input(
            &display(script),
            "couple/cfd couple_every",
            "the data exchange of `fix couple/cfd` is not `mpi` (CFDEM's twoWayFiles is not supported)",
            format!("write `fix cfd all couple/cfd couple_every {interval} mpi`"),
        ));
    }
    if n != interval {
        println!(
            "LIGGGHTS: {}: couple_every {n} differs from couplingInterval {interval}: no effect \
             (mpi mode, as CFDEM's twoWayMPI: the solver runs couplingInterval DEM steps per \
             CFD step and exchanges the data itself)",
            display(script)
        );
    }
    Ok(())
}

/// Run the script in a child process (the solver binary with [`PREFLIGHT_FLAG`]) so that a
/// LIGGGHTS error cannot take the solver down; on failure report LIGGGHTS' message and the
/// line of the script it stopped at.
pub fn preflight(script: &Path, screen: &Path) -> Result<()> {
    if !super::exchange::is_master() {
        // a parallel run: the master checks the script for all ranks
        return Ok(());
    }
    liggghts_bridge::load_library().map_err(|e| {
        Error::input(
            &liggghts_bridge::library_from_env().display().to_string(),
            liggghts_bridge::LIBRARY_ENV,
            format!("LIGGGHTS, which a case with constant/couplingProperties needs, cannot be loaded: {e}"),
            liggghts_bridge::INSTALL_HINT,
        )
    })?;
    if crate::foam::parallel::par_run() {
        // LIGGGHTS of the child runs on one rank: its `processors` grid (checked against
        // the ranks by `check_conventions`) is left out of the copy it checks
        let text = std::fs::read_to_string(script).map_err(|e| unreadable(script, e))?;
        let mut copy = text.clone();
        for c in super::dem_script::parse(&text) {
            if c.words[0] == "processors" {
                copy = super::cfdem_script::comment_out(&copy, c.line);
            }
        }
        let serial = screen.with_extension("preflight.in");
        std::fs::write(&serial, copy)
            .map_err(|e| Error::Usage(format!("cannot write {}: {e}", display(&serial))))?;
        // an error names the script itself (the copy keeps its lines)
        return run_child(PREFLIGHT_FLAG, &serial, screen, None).map_err(|e| match e {
            Error::Input {
                key, problem, fix, ..
            } => Error::Input {
                file: display(script),
                key,
                problem,
                fix,
            },
            other => other,
        });
    }
    run_child(PREFLIGHT_FLAG, script, screen, None)
}

/// Run the optional init script (packing, insertion, `write_restart` before the coupled
/// run, as CFDEMcoupling's in.liggghts_init) to its end in a child process; its LIGGGHTS
/// errors are reported like [`preflight`]'s. Its `processors` and seeds are checked first
/// ([`check_conventions`]); it runs with its own folder (DEM/) as working directory.
pub fn run_init(script: &Path, screen: &Path) -> Result<()> {
    std::fs::metadata(script).map_err(|e| {
        Error::input(
            &display(script),
            "liggghtsInitScript",
            format!("cannot read the LIGGGHTS init script: {e}"),
            "correct `liggghtsInitScript` in constant/couplingProperties or remove it",
        )
    })?;
    // the init script runs in a serial child process, also in a parallel run
    check_conventions(script, 1)?;
    // CFDEM's Allrun runs the init script in DEM/ (`cd DEM; liggghts < in.liggghts_init`):
    // its relative paths (read_data, include, write_restart) resolve from its own folder
    let script = std::path::absolute(script)
        .map_err(|e| Error::Usage(format!("cannot resolve {}: {e}", display(script))))?;
    let dir = script.parent().map(Path::to_path_buf);
    // a parallel run: the master runs it, the others wait for it (a sum as the barrier)
    if super::exchange::is_master() {
        run_child(INIT_FLAG, &script, screen, dir.as_deref())?;
    }
    crate::foam::parallel::sum_list(&mut [0.0]).map_err(Error::from)
}

fn run_child(flag: &str, script: &Path, screen: &Path, dir: Option<&Path>) -> Result<()> {
    let exe = std::env::current_exe()
        .map_err(|e| Error::Usage(format!("cannot find the solver binary: {e}")))?;
    let mut cmd = Command::new(exe);
    super::exchange::detach_from_mpirun(&mut cmd);
    if let Some(d) = dir {
        cmd.current_dir(d);
    }
    let out = cmd
        .arg(flag)
        .arg(script)
        .output()
        .map_err(|e| Error::Usage(format!("cannot run the LIGGGHTS check: {e}")))?;
    std::fs::write(screen, &out.stdout).map_err(|e| {
        Error::Usage(format!(
            "cannot write LIGGGHTS' output to {}: {e}",
            screen.display()
        ))
    })?;
    if out.status.success() {
        return Ok(());
    }
    // LIGGGHTS may leave stray bytes after its last line when it exits on an error: read
    // its output leniently.
    let log = String::from_utf8_lossy(&out.stdout);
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
    // command before ERROR is the one that failed (`run 0`, which sets up the fixes after
    // the script, is the solver's own).
    let script_text = std::fs::read_to_string(script).unwrap_or_default();
    let last = log
        .lines()
        .take_while(|l| !l.starts_with("ERROR"))
        .filter(|l| !l.trim().is_empty())
        .last()
        .map(str::trim);
    let failed = match last {
        Some("run 0") => " in the set-up run (`run 0`) after the script".to_string(),
        Some(l) => script_text
            .lines()
            .enumerate()
            .filter(|(_, s)| s.trim() == l)
            .last()
            .map(|(i, s)| format!(" at line {}: `{}`", i + 1, s.trim()))
            .unwrap_or_default(),
        None => String::new(),
    };
    let hint = liggghts_hint(&err_line)
        .map(|h| format!("{h}; "))
        .unwrap_or_default();
    Err(Error::input(
        &display(script),
        "LIGGGHTS",
        format!("LIGGGHTS stopped{failed}: {err_line}"),
        format!(
            "{hint}correct the script (LIGGGHTS' output: {})",
            display(screen)
        ),
    ))
}

/// What a LIGGGHTS error that does not name its cause usually means.
fn liggghts_hint(error: &str) -> Option<&'static str> {
    if error.contains("requires extended particles") {
        Some("a particle has radius 0: give every particle a positive diameter (`set ... diameter <d>`)")
    } else {
        None
    }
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

/// Make the C library's stdout unbuffered. LIGGGHTS reports some errors (`ERROR on proc
/// 0: ...`) through a buffered screen stream and then calls MPI_Abort, which ends the
/// process without flushing it: written unbuffered to stdout, the message reaches the
/// parent.
fn unbuffered_stdout() {
    extern "C" {
        static mut stdout: *mut libc::FILE;
    }
    // SAFETY: glibc's `stdout` stream is valid for the life of the process; setvbuf before
    // any output on it (the child has written nothing yet) is allowed.
    unsafe {
        libc::setvbuf(stdout, std::ptr::null_mut(), libc::_IONBF, 0);
    }
}

/// Body of the child processes of [`preflight`] (`init == false`: the script plus
/// `run 0`) and [`run_init`] (`init == true`: the script as it is), LIGGGHTS' screen on
/// stdout; returns the exit code.
pub fn run_child_body(script: &str, init: bool) -> i32 {
    unbuffered_stdout();
    let args = [&["-log", "none", "-echo", "screen"], LIGGGHTS_ARGS].concat();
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

/// The LIGGGHTS state of a write time, `<time>/liggghts.restart` (`write_restart`).
pub const RESTART_FILE: &str = "liggghts.restart";

/// Commands of the run script that create or change particles: on a restart the particles
/// come from the restart file, so these are left out.
const PARTICLE_COMMANDS: &[&str] = &[
    "create_atoms",
    "read_data",
    "read_dump",
    "set",
    "velocity",
    "delete_atoms",
    "displace_atoms",
    "run",
    "minimize",
    "write_restart",
];

/// The `start` step given to the insertion fixes of a restart: LIGGGHTS' FixInsert::restart
/// takes the next insertion step from the restart file unless it is 0 (the insertion has
/// finished); then it keeps the `start` of the command, by default the current step, which
/// the next `run` refuses ("'start' step can not be before current step"). A start beyond
/// any run keeps a finished insertion finished; an ongoing one goes on from the file's step.
const RESTART_INSERTION_START: &str = "2147483647";

/// The run script for a restart from `restart` (CFDEMcoupling's read_restart workflow):
/// `create_box` (or the script's own `read_restart`) becomes `read_restart <restart>`, the
/// commands that create or set particles ([`PARTICLE_COMMANDS`]) are left out, and
/// everything else runs as written, so the insertion fixes, defined again with their IDs,
/// take their state (particles inserted, next insertion step, random generator) from the
/// restart file and go on (with `start` [`RESTART_INSERTION_START`]). Written to `out`;
/// returns the commands replaced or left out, with their lines.
pub fn restart_script(script: &Path, restart: &Path, out: &Path) -> Result<Vec<String>> {
    let commands = super::dem_script::read(script).map_err(|e| unreadable(script, e))?;
    let restart_s = display(restart);
    if restart_s.contains(['*', '%', ' ']) {
        return Err(Error::input(
            &restart_s,
            "read_restart",
            "LIGGGHTS reads `*`, `%` and spaces in a restart file name as patterns or separators",
            "run the case from a folder whose path has none of them",
        ));
    }
    let mut text = format!(
        "# {}, restarted from {restart_s} by cfdemSolverVOF\n",
        display(script)
    );
    let mut changed = Vec::new();
    let mut box_read = false;
    for c in &commands {
        let name = c.words[0].as_str();
        let line = c.words.join(" ");
        if name == "create_box" || name == "read_restart" {
            if !box_read {
                text += &format!("read_restart {restart_s}\n");
                box_read = true;
            }
            changed.push(format!(
                "line {}: `{line}` -> `read_restart {restart_s}`",
                c.line
            ));
        } else if PARTICLE_COMMANDS.contains(&name) {
            changed.push(format!("line {}: `{line}` left out", c.line));
        } else if name == "fix" && c.words.get(3).is_some_and(|w| w.starts_with("insert/")) {
            let mut words = c.words.clone();
            match words.iter().position(|w| w == "start") {
                Some(i) if i + 1 < words.len() => words[i + 1] = RESTART_INSERTION_START.into(),
                _ => {
                    let at = words.iter().position(|w| w == "seed").map_or(4, |i| i + 2);
                    let at = at.min(words.len());
                    words.splice(
                        at..at,
                        ["start".to_string(), RESTART_INSERTION_START.into()],
                    );
                }
            }
            let new = words.join(" ");
            changed.push(format!("line {}: `{line}` -> `{new}`", c.line));
            text += &new;
            text.push('\n');
        } else {
            text += &line;
            text.push('\n');
        }
    }
    if !box_read {
        return Err(Error::input(
            &display(script),
            "create_box",
            "the script has neither `create_box` nor `read_restart`, so the restart file cannot take its place",
            "define the simulation box with `create_box` in the run script",
        ));
    }
    std::fs::write(out, text)
        .map_err(|e| Error::Usage(format!("cannot write {}: {e}", out.display())))?;
    Ok(changed)
}

/// Overlaps deeper than this fraction of the smaller radius are refused at the start: a
/// settled packing overlaps by far less, and LIGGGHTS would push such particles apart
/// with unphysical speeds in the first steps.
pub const MAX_INITIAL_OVERLAP: f64 = 0.1;

/// Check the particles the script creates: positive finite radii, no two overlapping by
/// more than [`MAX_INITIAL_OVERLAP`] (pairs found on a grid of the largest diameter).
pub fn check_particles(p: &ParticleData, script: &Path) -> Result<()> {
    let bad =
        |key: &str, problem: String, fix: &str| Error::input(&display(script), key, problem, fix);
    if let Some(i) = p.radius.iter().position(|r| !(r.is_finite() && *r > 0.0)) {
        return Err(bad(
            "diameter / radius",
            format!("particle {} has radius {}", p.id[i], p.radius[i]),
            "give every particle a positive diameter (`set ... diameter <d>`, or the radius of the particle template)",
        ));
    }
    let cell = 2.0 * p.radius.iter().copied().fold(0.0, f64::max);
    let key = |x: &[f64; 3]| x.map(|c| (c / cell).floor() as i64);
    let mut grid: std::collections::HashMap<[i64; 3], Vec<usize>> = Default::default();
    for (i, x) in p.x.iter().enumerate() {
        grid.entry(key(x)).or_default().push(i);
    }
    for (i, x) in p.x.iter().enumerate() {
        let k = key(x);
        for d in 0..27 {
            let nk = [k[0] + d % 3 - 1, k[1] + (d / 3) % 3 - 1, k[2] + d / 9 - 1];
            for &j in grid.get(&nk).into_iter().flatten().filter(|&&j| j > i) {
                let dist = (0..3)
                    .map(|c| (x[c] - p.x[j][c]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                let overlap = p.radius[i] + p.radius[j] - dist;
                if overlap > MAX_INITIAL_OVERLAP * p.radius[i].min(p.radius[j]) {
                    return Err(bad(
                        "create_atoms / insertion",
                        format!(
                            "particles {} and {} overlap by {overlap:e} m (centres {dist:e} m apart, radii {} and {})",
                            p.id[i], p.id[j], p.radius[i], p.radius[j]
                        ),
                        "place the particles at least a diameter apart (or insert them with an insertion fix, which avoids overlaps)",
                    ));
                }
            }
        }
    }
    Ok(())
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
    /// A parallel run: LIGGGHTS on all ranks, [`Dem::particles`] gives all particles (by
    /// id), and `local` holds the index in them of each atom of this rank.
    parallel: bool,
    local: Vec<usize>,
    local_data: ParticleData,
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
        let args = [
            &["-screen", screen_s.as_str(), "-log", "none"],
            LIGGGHTS_ARGS,
        ]
        .concat();
        let parallel = crate::foam::parallel::par_run();
        let mut lmp = if parallel {
            Liggghts::open_parallel(&args)
        } else {
            Liggghts::open(&args)
        }
        .map_err(dem_error)?;
        load(&mut lmp, script).map_err(dem_error)?;
        Ok(Dem {
            lmp,
            implicit_drag,
            script: script.to_path_buf(),
            screen: screen.to_path_buf(),
            parallel,
            local: Vec::new(),
            local_data: ParticleData::default(),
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

    /// Copy the particle data into `out`: this process' atoms, or in a parallel run all
    /// atoms of all ranks ordered by id ([`super::exchange::gather`]). Collective.
    pub fn particles(&mut self, out: &mut ParticleData) -> Result<()> {
        if !self.parallel {
            return self.local_particles(out);
        }
        let mut local = std::mem::take(&mut self.local_data);
        self.local_particles(&mut local)?;
        let (all, index) = super::exchange::gather(&local)?;
        (*out, self.local, self.local_data) = (all, index, local);
        Ok(())
    }

    fn local_particles(&self, out: &mut ParticleData) -> Result<()> {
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
        // the index of each local atom in `forces` (all particles by id in parallel)
        let serial: Vec<usize>;
        let at = if self.parallel {
            &self.local
        } else {
            serial = (0..n).collect();
            &serial
        };
        let fits = at.len() == n && at.iter().all(|&i| i < forces.len() && i < fluid.len());
        if !fits || (!self.parallel && (n != forces.len() || n != fluid.len())) {
            return Err(Error::Usage(format!(
                "LIGGGHTS has {n} particles, the coupling computed {} forces",
                forces.len()
            )));
        }
        if !self.implicit_drag {
            let drag = self.lmp.dragforce_mut().map_err(dem_error)?;
            for (d, &i) in drag.iter_mut().zip(at) {
                *d = forces[i].total();
            }
            return Ok(());
        }
        let other = self.lmp.dragforce_mut().map_err(dem_error)?;
        for (d, &i) in other.iter_mut().zip(at) {
            *d = forces[i].other;
        }
        let ksl = self.lmp.ksl_mut().map_err(dem_error)?;
        for (k, &i) in ksl.iter_mut().zip(at) {
            *k = forces[i].k;
        }
        let uf = self.lmp.uf_mut().map_err(dem_error)?;
        for (u, &i) in uf.iter_mut().zip(at) {
            *u = fluid[i].u;
        }
        Ok(())
    }

    /// Write LIGGGHTS' state (positions, velocities, angular velocities, contact and wall
    /// histories, the global state of the fixes) to `path` with `write_restart`,
    /// atomically.
    pub fn write_restart(&mut self, path: &Path) -> Result<()> {
        if !super::exchange::is_master() {
            // collective; the master writes the file (its own path, processor0)
            return self
                .lmp
                .command(&format!("write_restart {}.rank", display(path)))
                .map_err(dem_error);
        }
        crate::restart::write_atomically(path, |tmp| {
            self.lmp
                .command(&format!("write_restart {}", display(tmp)))
                .map_err(dem_error)
        })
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
