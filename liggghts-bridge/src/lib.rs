//! Safe run-time bindings to the LIGGGHTS 3.8 DEM library (`libliggghts.so.3`).
//!
//! The library is loaded with `dlopen` (via [`libloading`]) when a
//! [`Liggghts`] instance is opened, so nothing of LIGGGHTS is needed to
//! *build* a crate that depends on this one; a missing library is an
//! ordinary [`Error::LibraryNotFound`] at run time whose message says how to
//! install it (`apt-get install liggghts libliggghts3`).
//!
//! ```no_run
//! use liggghts_bridge::Liggghts;
//!
//! # fn main() -> liggghts_bridge::Result<()> {
//! let mut lmp = Liggghts::open(&["-screen", "none", "-log", "none"])?;
//! lmp.commands(
//!     "atom_style granular
//!      atom_modify map array
//!      boundary f f f
//!      newton off
//!      communicate single vel yes
//!      units si
//!      region box block -0.1 0.1 -0.1 0.1 0 0.5 units box
//!      create_box 1 box",
//! )?;
//! // ... material properties, pair style, particles, fixes ...
//! lmp.command("run 1000")?;
//! for (x, v) in lmp.x()?.iter().zip(lmp.v()?) {
//!     println!("{x:?} {v:?}");
//! }
//! # Ok(())
//! # }
//! ```
//!
//! # Downstream binaries must link libm eagerly
//!
//! Loading `libliggghts.so.3` into a process that has not loaded
//! `libm.so.6` yet crashes inside the dynamic loader (ld.so relinks
//! `libvtkkissfft` for the IFUNC symbol `sincos` and segfaults). Rust
//! programs usually do not load libm: the linker drops it with
//! `--as-needed` when nothing calls into it. The crate therefore preloads
//! `libm.so.6` (`RTLD_NOW | RTLD_GLOBAL`) before loading LIGGGHTS, and in
//! addition every binary, test or example that uses this crate should link
//! libm unconditionally. Cargo only applies link arguments to the package
//! that emits them, so put this in the **depending** package's `build.rs`:
//!
//! ```text
//! // build.rs of a crate whose binaries or tests use liggghts-bridge
//! fn main() {
//!     println!("cargo:rustc-link-arg=-Wl,--no-as-needed");
//!     println!("cargo:rustc-link-arg=-lm");
//! }
//! ```
//!
//! (`-Wl,--no-as-needed` affects the libraries that follow it on the linker
//! line, so it must come before `-lm`.)
//!
//! # Errors inside LIGGGHTS end the process
//!
//! LIGGGHTS reports a bad input line, an unknown style, a missing data file
//! etc. by printing `ERROR: ...` to its screen and log and calling `exit(1)`:
//! the whole process ends, no [`Result`] comes back. What this crate can
//! check beforehand it does ([`Liggghts::file`] checks that the script is
//! readable, strings are checked for NUL bytes), but the commands themselves
//! must be right. The arguments given to [`Liggghts::open`] are LIGGGHTS'
//! command-line arguments: `-screen none -log none` silence it (and keep it
//! from writing `log.liggghts` into the working directory); `-screen FILE`
//! writes the screen output, including any `ERROR:` line, to `FILE`.
//!
//! # Instances, threads and borrowing
//!
//! * The library is loaded once per process and name and stays loaded
//!   until the process ends (it initialises OpenMPI, which cannot be
//!   unloaded and initialised again).
//! * LIGGGHTS is initialised without an MPI launcher
//!   (`lammps_open_no_mpi`): each instance runs serially on
//!   `MPI_COMM_WORLD` of a singleton MPI process.
//! * Every call into the library holds one process-wide lock, so several
//!   instances, also in several threads, never run LIGGGHTS code at the same
//!   time. A [`Liggghts`] is neither `Send` nor `Sync`: it stays in the thread
//!   that opened it.
//! * The per-atom slices ([`Liggghts::x`], [`Liggghts::v`],
//!   [`Liggghts::dragforce_mut`], ...) point into LIGGGHTS' own arrays, which
//!   any command (a `run`, a neighbour-list rebuild, inserting atoms) may
//!   reorder or reallocate. They borrow the instance, and every method that
//!   runs commands takes `&mut self`, so a slice cannot outlive the next
//!   command. The arrays hold the *local* atoms in LIGGGHTS' current order;
//!   use [`Liggghts::id`] to identify particles.
//!
//! * Every instance after the first one in a process makes LIGGGHTS print
//!   `WARNING! Style collision detected! Duplicate entry (gran, ...)` and
//!   `WARNING! VariantSelector collision detected!` lines to the process'
//!   stdout (not to its `-screen`), hundreds of them: its contact-model
//!   registry is global and is filled again by each new instance. The
//!   duplicates are ignored and the later instances compute the same results
//!   (tested), so these warnings are harmless.
//!
//! # Fluid forces
//!
//! With `fix ID all couple/cfd couple_every 1 mpi` and
//! `fix ID2 all couple/cfd/force` in the script, LIGGGHTS keeps a per-atom
//! 3-vector `dragforce` that it adds to each particle's force in every DEM
//! step; [`Liggghts::dragforce_mut`] gives write access to it. Observed with
//! LIGGGHTS 3.8.0 (and tested in `tests/dragforce.rs`):
//!
//! * The setup of the **first** `run` after these fixes are defined resets
//!   `dragforce` of all existing particles to 0; a value written before it is
//!   lost. Do a `run 0` first, then write.
//! * After that LIGGGHTS never resets it: a value written once acts in every
//!   following step until it is overwritten. Newly created particles start
//!   with 0.
//! * Velocity Verlet keeps the force of the last step between runs. A run
//!   with `pre yes` (the default) recomputes it in its setup, so a new
//!   dragforce acts from the first half-kick; with `run N pre no` the first
//!   half-kick still uses the previous step's dragforce (half a step late).
//!
//! With `fix ID2 all couple/cfd/force/implicit` instead, LIGGGHTS also keeps
//! a per-atom drag coefficient `Ksl` and fluid velocity `uf`
//! ([`Liggghts::ksl_mut`], [`Liggghts::uf_mut`]) and adds
//! `Ksl (uf - v) + dragforce` in every DEM step, with the particle velocity
//! `v` of that step: a drag that relaxes the particle towards `uf` however
//! many DEM steps a coupling interval has (tested in `tests/dragforce.rs`).
//!
//! # Other LIGGGHTS 3.8 quirks
//!
//! * A `run` with no particles at all and no insertion fix is an error
//!   ("Atom types must start from 1 for granular simulations"), which ends
//!   the process.
//! * `lammps_extract_global` knows only the names in [`F64_GLOBALS`],
//!   [`I32_GLOBALS`] and `natoms`; there is no `ntimestep`.

#![deny(unsafe_code)]
#![warn(missing_docs)]

mod error;
#[allow(unsafe_code)]
mod ffi;

use std::ffi::CString;
use std::fmt;
use std::os::unix::ffi::OsStrExt;
use std::path::{Path, PathBuf};

pub use error::{Error, INSTALL_HINT};

use ffi::{ArrayProblem, Instance};

/// `Result` with this crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// The library file loaded by [`Liggghts::open`] unless [`LIBRARY_ENV`] is
/// set: the soname of Debian's `libliggghts3` package.
pub const DEFAULT_LIBRARY: &str = "libliggghts.so.3";

/// Environment variable naming the LIGGGHTS library (a path, or a file name
/// searched like `dlopen` does) for [`Liggghts::open`].
pub const LIBRARY_ENV: &str = "LIGGGHTS_LIB";

/// The program name passed to LIGGGHTS as `argv[0]`.
const PROGRAM_NAME: &str = "liggghts";

/// Names [`Liggghts::extract_global_f64`] accepts: the `double` globals of
/// LIGGGHTS 3.8's `lammps_extract_global` (time step size, global box and
/// this process' sub-domain bounds).
pub const F64_GLOBALS: &[&str] = &[
    "dt", "boxxlo", "boxxhi", "boxylo", "boxyhi", "boxzlo", "boxzhi", "subxlo", "subxhi", "subylo",
    "subyhi", "subzlo", "subzhi",
];

/// Names [`Liggghts::extract_global_i32`] accepts: the `int` globals of
/// LIGGGHTS 3.8's `lammps_extract_global`.
pub const I32_GLOBALS: &[&str] = &[
    "nlocal",
    "nghost",
    "procx",
    "procy",
    "procz",
    "procneighxleft",
    "procneighxright",
    "procneighyleft",
    "procneighyright",
    "procneighzleft",
    "procneighzright",
    "mylocx",
    "mylocy",
    "mylocz",
    "ago",
];

/// The library name [`Liggghts::open`] uses: `$LIGGGHTS_LIB` if set and not
/// empty, else [`DEFAULT_LIBRARY`].
pub fn library_from_env() -> PathBuf {
    match std::env::var_os(LIBRARY_ENV) {
        Some(lib) if !lib.is_empty() => PathBuf::from(lib),
        _ => PathBuf::from(DEFAULT_LIBRARY),
    }
}

/// Loads the library [`Liggghts::open`] would use (`$LIGGGHTS_LIB` or
/// [`DEFAULT_LIBRARY`]) without creating an instance, so that a missing
/// library can be reported before anything runs; returns its name.
pub fn load_library() -> Result<PathBuf> {
    let library = library_from_env();
    ffi::load(&library)?;
    Ok(library)
}

/// What identifies the loaded LIGGGHTS library.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Version {
    /// The library file the dynamic loader mapped, symlinks resolved (e.g.
    /// `/usr/lib/x86_64-linux-gnu/libliggghts.so.3.8.0`).
    pub library: PathBuf,
    /// LIGGGHTS' own version string as it prints it in its banner, e.g.
    /// `LIGGGHTS-PUBLIC 3.8.0, compiled 2022-01-26-19:42:32 by buildd, git
    /// commit unknown`; `None` if it cannot be found in the library file
    /// (the C API has no accessor, so it is read from the file).
    pub liggghts: Option<String>,
}

impl fmt::Display for Version {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.liggghts {
            Some(v) => write!(f, "{v} ({})", self.library.display()),
            None => write!(f, "LIGGGHTS, unknown version ({})", self.library.display()),
        }
    }
}

/// One LIGGGHTS simulation instance (a `LAMMPS_NS::LAMMPS` object).
///
/// Dropping it calls `lammps_close`. See the [crate docs](crate) for what
/// happens on LIGGGHTS errors and for the borrowing rules of the per-atom
/// slices.
pub struct Liggghts {
    inner: Instance,
}

impl fmt::Debug for Liggghts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Liggghts")
            .field("library", &self.inner.api().path)
            .field("nlocal", &self.nlocal())
            .finish()
    }
}

impl Liggghts {
    /// Loads the library named by `$LIGGGHTS_LIB`, or [`DEFAULT_LIBRARY`], and
    /// creates an instance with the LIGGGHTS command-line arguments `args`
    /// (without the program name), e.g. `["-screen", "none", "-log", "none"]`.
    ///
    /// Unknown arguments are a LIGGGHTS error, which ends the process.
    pub fn open(args: &[&str]) -> Result<Liggghts> {
        Liggghts::open_with_library(library_from_env(), args)
    }

    /// Like [`Liggghts::open`], on all ranks of the MPI job the process belongs to
    /// (`lammps_open` with `MPI_COMM_WORLD`), for a program that has initialised MPI
    /// itself (OpenFOAM's `-parallel`): LIGGGHTS decomposes its box over the ranks by its
    /// `processors` command, and every rank must make the same calls (collective).
    pub fn open_parallel(args: &[&str]) -> Result<Liggghts> {
        let c_args = program_args(args)?;
        let api = ffi::load(&library_from_env())?;
        let inner = Instance::open_world(api, c_args)?;
        Ok(Liggghts { inner })
    }

    /// Like [`Liggghts::open`] with an explicit library: a path, or a file
    /// name searched like `dlopen` does (`LD_LIBRARY_PATH`, the ld.so
    /// cache, ...).
    pub fn open_with_library(library: impl AsRef<Path>, args: &[&str]) -> Result<Liggghts> {
        // Convert the arguments first: no library work for bad input.
        let c_args = program_args(args)?;
        let api = ffi::load(library.as_ref())?;
        let inner = Instance::open(api, c_args)?;
        Ok(Liggghts { inner })
    }

    /// The library this instance runs on and, if found, LIGGGHTS' version
    /// string.
    pub fn version(&self) -> Version {
        let api = self.inner.api();
        Version {
            library: api.path.clone(),
            liggghts: api.version_string(),
        }
    }

    /// Runs the input script `path` (`lammps_file`).
    ///
    /// Fails with [`Error::InputScript`] if the file cannot be opened for
    /// reading (LIGGGHTS would end the process). Errors *in* the script end
    /// the process (see the crate docs).
    pub fn file(&mut self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let script_error = |source| Error::InputScript {
            path: path.to_path_buf(),
            source,
        };
        let file = std::fs::File::open(path).map_err(script_error)?;
        let meta = file.metadata().map_err(script_error)?;
        if meta.is_dir() {
            return Err(script_error(std::io::Error::new(
                std::io::ErrorKind::IsADirectory,
                "is a directory",
            )));
        }
        drop(file);
        let c_path = CString::new(path.as_os_str().as_bytes()).map_err(|_| Error::NulByte {
            what: "input script path".into(),
            text: path.display().to_string(),
        })?;
        self.inner.file(&c_path);
        Ok(())
    }

    /// Runs one input line (`lammps_command`), e.g. `"run 1000"`.
    ///
    /// A line break inside `cmd` is not a command separator; use
    /// [`Liggghts::commands`] for several lines.
    pub fn command(&mut self, cmd: &str) -> Result<()> {
        let c_cmd = c_string(cmd, || "command".to_owned())?;
        self.inner.command(&c_cmd);
        Ok(())
    }

    /// Runs each non-empty line of `script` as a command, like an input
    /// file: a line whose last non-blank character is `&` continues on the
    /// next line; blank lines are skipped (comments are handled by
    /// LIGGGHTS). Nothing runs if any line contains a NUL byte.
    pub fn commands(&mut self, script: &str) -> Result<()> {
        let lines = join_continuations(script)
            .into_iter()
            .map(|line| c_string(&line, || "command".to_owned()))
            .collect::<Result<Vec<_>>>()?;
        for line in &lines {
            self.inner.command(line);
        }
        Ok(())
    }

    /// The number of atoms (particles) owned by this instance
    /// (`atom->nlocal`); the length of every per-atom slice.
    pub fn nlocal(&self) -> usize {
        self.inner.nlocal()
    }

    /// The total number of atoms in the simulation (`atom->natoms`). Equal
    /// to [`Liggghts::nlocal`] in a serial run.
    pub fn natoms(&self) -> u64 {
        // `lammps_get_natoms` is exact up to INT_MAX and returns 0 above;
        // only then read the 64-bit `bigint` directly.
        match u64::try_from(self.inner.get_natoms()) {
            Ok(n) if n > 0 => n,
            _ => self
                .inner
                .global_i64(c"natoms")
                .and_then(|n| u64::try_from(n).ok())
                .unwrap_or(0),
        }
    }

    /// Reads a `double` global of `lammps_extract_global`: one of
    /// [`F64_GLOBALS`] (`"dt"`, `"boxxlo"`, ..., `"subzhi"`).
    pub fn extract_global_f64(&self, name: &str) -> Result<f64> {
        let unknown = || Error::UnknownGlobal {
            name: name.to_owned(),
            ty: "f64",
            known: F64_GLOBALS.join(", "),
        };
        if !F64_GLOBALS.contains(&name) {
            return Err(unknown());
        }
        let c_name = CString::new(name).map_err(|_| unknown())?;
        self.inner.global_f64(&c_name).ok_or_else(unknown)
    }

    /// Reads an `int` global of `lammps_extract_global`: one of
    /// [`I32_GLOBALS`] (`"nlocal"`, `"nghost"`, `"ago"`, ...).
    pub fn extract_global_i32(&self, name: &str) -> Result<i32> {
        let unknown = || Error::UnknownGlobal {
            name: name.to_owned(),
            ty: "i32",
            known: I32_GLOBALS.join(", "),
        };
        if !I32_GLOBALS.contains(&name) {
            return Err(unknown());
        }
        let c_name = CString::new(name).map_err(|_| unknown())?;
        self.inner.global_i32(&c_name).ok_or_else(unknown)
    }

    /// The DEM time step size (`update->dt`, set by the `timestep` command).
    pub fn timestep(&self) -> Result<f64> {
        self.extract_global_f64("dt")
    }

    /// The global simulation box as `(lo, hi)` corners.
    pub fn box_bounds(&self) -> Result<([f64; 3], [f64; 3])> {
        let g = |name| self.extract_global_f64(name);
        Ok((
            [g("boxxlo")?, g("boxylo")?, g("boxzlo")?],
            [g("boxxhi")?, g("boxyhi")?, g("boxzhi")?],
        ))
    }

    /// Positions of the local atoms (`atom->x`).
    pub fn x(&self) -> Result<&[[f64; 3]]> {
        self.rows3("x")
    }

    /// Velocities of the local atoms (`atom->v`).
    pub fn v(&self) -> Result<&[[f64; 3]]> {
        self.rows3("v")
    }

    /// Forces on the local atoms (`atom->f`) as of the last force
    /// computation.
    pub fn f(&self) -> Result<&[[f64; 3]]> {
        self.rows3("f")
    }

    /// Angular velocities of the local atoms (`atom->omega`, granular atom
    /// styles).
    pub fn omega(&self) -> Result<&[[f64; 3]]> {
        self.rows3("omega")
    }

    /// Radii of the local atoms (`atom->radius`, granular atom styles).
    pub fn radius(&self) -> Result<&[f64]> {
        self.vector_f64("radius")
    }

    /// Masses of the local atoms (`atom->rmass`, the per-atom mass of
    /// granular atom styles; not the per-type `mass`).
    pub fn mass(&self) -> Result<&[f64]> {
        self.vector_f64("rmass")
    }

    /// Atom IDs (tags) of the local atoms; stable across runs, unlike the
    /// array order. (`tagint` is a C `int` in Debian's `LAMMPS_SMALLBIG`
    /// build, see `/usr/include/liggghts/lmptype.h`.)
    pub fn id(&self) -> Result<&[i32]> {
        self.vector_i32("id")
    }

    /// Atom types of the local atoms (1-based, as in the input script).
    pub fn atom_type(&self) -> Result<&[i32]> {
        self.vector_i32("type")
    }

    /// The per-atom fluid force `dragforce` of `fix couple/cfd/force`
    /// (read-only; see [`Liggghts::dragforce_mut`]).
    pub fn dragforce(&self) -> Result<&[[f64; 3]]> {
        let nlocal = self.nlocal();
        match self.inner.fix_rows3(c"dragforce") {
            Ok(rows) => Ok(rows),
            Err(problem) => dragforce_error(problem, nlocal).map(|()| &[][..]),
        }
    }

    /// Write access to the per-atom fluid force `dragforce` of
    /// `fix couple/cfd/force` (the id of the `property/atom` fix it creates
    /// is `dragforce`), in the order of [`Liggghts::id`].
    ///
    /// LIGGGHTS adds it to each particle's force in every following DEM
    /// step and never resets it, so it acts until overwritten, except that
    /// the setup of the first `run` after the coupling fixes are defined
    /// zeroes it (see [Fluid forces](crate#fluid-forces)). Fails with
    /// [`Error::NoDragforce`] if the fixes are missing; with no local atoms
    /// the slice is empty.
    pub fn dragforce_mut(&mut self) -> Result<&mut [[f64; 3]]> {
        let nlocal = self.nlocal();
        match self.inner.fix_rows3_mut(c"dragforce") {
            Ok(rows) => Ok(rows),
            Err(problem) => dragforce_error(problem, nlocal).map(|()| &mut [][..]),
        }
    }

    /// The per-atom drag coefficient `Ksl` (kg/s) of
    /// `fix couple/cfd/force/implicit`, writable. In every DEM step LIGGGHTS
    /// adds `Ksl (uf - v)` to each particle's force, with its velocity `v` of
    /// that step, besides `dragforce` (see [`Liggghts::uf_mut`]).
    pub fn ksl_mut(&mut self) -> Result<&mut [f64]> {
        let nlocal = self.nlocal();
        match self.inner.fix_f64_mut(c"Ksl") {
            Ok(v) => Ok(v),
            Err(problem) => implicit_error(problem, "Ksl", nlocal).map(|()| &mut [][..]),
        }
    }

    /// The per-atom fluid velocity `uf` of `fix couple/cfd/force/implicit`,
    /// writable (see [`Liggghts::ksl_mut`]).
    pub fn uf_mut(&mut self) -> Result<&mut [[f64; 3]]> {
        let nlocal = self.nlocal();
        match self.inner.fix_rows3_mut(c"uf") {
            Ok(rows) => Ok(rows),
            Err(problem) => implicit_error(problem, "uf", nlocal).map(|()| &mut [][..]),
        }
    }

    fn rows3(&self, what: &'static str) -> Result<&[[f64; 3]]> {
        let c_name = CString::new(what).expect("property names have no NUL");
        let nlocal = self.nlocal();
        self.inner
            .atom_rows3(&c_name)
            .map_err(|p| array_error(p, what, nlocal))
    }

    fn vector_f64(&self, what: &'static str) -> Result<&[f64]> {
        let c_name = CString::new(what).expect("property names have no NUL");
        let nlocal = self.nlocal();
        self.inner
            .atom_f64(&c_name)
            .map_err(|p| array_error(p, what, nlocal))
    }

    fn vector_i32(&self, what: &'static str) -> Result<&[i32]> {
        let c_name = CString::new(what).expect("property names have no NUL");
        let nlocal = self.nlocal();
        self.inner
            .atom_i32(&c_name)
            .map_err(|p| array_error(p, what, nlocal))
    }
}

/// Maps a failed `dragforce` lookup: `Ok(())` means "no atoms, empty slice"
/// (LIGGGHTS may not have allocated the array yet).
fn dragforce_error(problem: ArrayProblem, nlocal: usize) -> Result<()> {
    match problem {
        ArrayProblem::Null if nlocal == 0 => Ok(()),
        ArrayProblem::Null => Err(Error::NoDragforce),
        ArrayProblem::NotContiguous => Err(Error::NotContiguous { what: "dragforce" }),
    }
}

/// Maps a failed `Ksl`/`uf` lookup as [`dragforce_error`] does.
fn implicit_error(problem: ArrayProblem, what: &'static str, nlocal: usize) -> Result<()> {
    match problem {
        ArrayProblem::Null if nlocal == 0 => Ok(()),
        ArrayProblem::Null => Err(Error::NoImplicitDrag { what }),
        ArrayProblem::NotContiguous => Err(Error::NotContiguous { what }),
    }
}

fn array_error(problem: ArrayProblem, what: &'static str, nlocal: usize) -> Error {
    match problem {
        ArrayProblem::Null => Error::NullArray { what, nlocal },
        ArrayProblem::NotContiguous => Error::NotContiguous { what },
    }
}

/// The program name and `args` as C strings.
fn program_args(args: &[&str]) -> Result<Vec<CString>> {
    let mut c_args = Vec::with_capacity(args.len() + 1);
    c_args.push(CString::new(PROGRAM_NAME).expect("no NUL in the program name"));
    for (i, arg) in args.iter().enumerate() {
        c_args.push(c_string(arg, || {
            format!("command-line argument {}", i + 1)
        })?);
    }
    Ok(c_args)
}

fn c_string(text: &str, what: impl FnOnce() -> String) -> Result<CString> {
    CString::new(text).map_err(|_| Error::NulByte {
        what: what(),
        text: text.to_owned(),
    })
}

/// Splits `script` into command lines: joins `&`-continued lines (the `&`
/// removed, a space in its place) and drops blank lines.
fn join_continuations(script: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut pending = String::new();
    for line in script.lines() {
        let trimmed = line.trim_end();
        if let Some(head) = trimmed.strip_suffix('&') {
            pending.push_str(head);
            pending.push(' ');
            continue;
        }
        pending.push_str(line);
        let full = std::mem::take(&mut pending);
        if !full.trim().is_empty() {
            out.push(full);
        }
    }
    if !pending.trim().is_empty() {
        out.push(pending);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn continuation_lines_are_joined_and_blank_lines_dropped() {
        let lines = join_continuations("a 1\n\n  \nb 2 &\n  c 3\nd&\n");
        assert_eq!(lines, vec!["a 1", "b 2    c 3", "d "]);
    }

    #[test]
    fn nul_bytes_are_rejected_before_loading() {
        let err = Liggghts::open_with_library("/nonexistent/lib.so", &["a\0b"]).unwrap_err();
        assert!(matches!(err, Error::NulByte { .. }), "{err}");
    }

    #[test]
    fn version_display() {
        let v = Version {
            library: "/lib/x.so".into(),
            liggghts: None,
        };
        assert_eq!(v.to_string(), "LIGGGHTS, unknown version (/lib/x.so)");
    }
}
