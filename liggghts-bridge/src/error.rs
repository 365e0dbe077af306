//! Error type of the bridge.

use std::path::PathBuf;

/// Hint printed with every "library not loadable" error.
pub const INSTALL_HINT: &str = "install LIGGGHTS 3.8 with `apt-get install liggghts libliggghts3` \
     (Debian/Ubuntu), or set LIGGGHTS_LIB to the full path of libliggghts.so";

/// Everything that can go wrong on the Rust side of the bridge.
///
/// Errors *inside* LIGGGHTS (a bad input line, a missing style, ...) are not
/// reported here: LIGGGHTS prints `ERROR: ...` to its screen/log and ends the
/// whole process (see the crate docs).
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The shared library could not be loaded (missing, wrong architecture,
    /// unresolved dependencies, ...).
    #[error("cannot load the LIGGGHTS library `{library}`: {source}; {hint}", hint = INSTALL_HINT)]
    LibraryNotFound {
        /// The name or path given to the dynamic loader.
        library: String,
        /// The dynamic loader's message.
        #[source]
        source: libloading::Error,
    },

    /// The library loaded but lacks one of the C API functions of `library.h`.
    #[error(
        "`{library}` is not a usable LIGGGHTS library: symbol `{symbol}` is missing ({source}); {hint}",
        hint = INSTALL_HINT
    )]
    MissingSymbol {
        /// The name or path of the loaded library.
        library: String,
        /// The C function that was not found.
        symbol: &'static str,
        /// The dynamic loader's message.
        #[source]
        source: libloading::Error,
    },

    /// A string handed to LIGGGHTS contains an interior NUL byte.
    #[error("{what} contains a NUL byte and cannot be passed to LIGGGHTS: {text:?}")]
    NulByte {
        /// Which argument ("command-line argument 2", "command", ...).
        what: String,
        /// The offending text.
        text: String,
    },

    /// More command-line arguments than a C `int` can count.
    #[error("too many command-line arguments for LIGGGHTS ({0})")]
    TooManyArguments(usize),

    /// `lammps_open_no_mpi` returned a null instance.
    #[error("lammps_open_no_mpi returned no LIGGGHTS instance (library `{library}`)")]
    OpenFailed {
        /// The name or path of the loaded library.
        library: String,
    },

    /// An input script handed to [`crate::Liggghts::file`] cannot be read;
    /// LIGGGHTS itself would abort the process on it.
    #[error("cannot read LIGGGHTS input script `{}`: {source}", path.display())]
    InputScript {
        /// The script path.
        path: PathBuf,
        /// Why it cannot be read.
        #[source]
        source: std::io::Error,
    },

    /// A per-atom array that should exist is a null pointer although there
    /// are local atoms (e.g. `rmass` or `radius` with an atom style that has
    /// no such property).
    #[error(
        "LIGGGHTS returned no per-atom array `{what}` although there are {nlocal} local atoms \
         (does the atom style have this property?)"
    )]
    NullArray {
        /// The property name as passed to LIGGGHTS (`x`, `rmass`, ...).
        what: &'static str,
        /// The number of local atoms at the time.
        nlocal: usize,
    },

    /// A per-atom `double **` array whose rows are not one contiguous block
    /// of 3 values each, so it cannot be viewed as `&[[f64; 3]]`.
    #[error("the LIGGGHTS per-atom array `{what}` is not a contiguous block of 3-vectors")]
    NotContiguous {
        /// The property name as passed to LIGGGHTS.
        what: &'static str,
    },

    /// [`crate::Liggghts::extract_global_f64`] or
    /// [`crate::Liggghts::extract_global_i32`] was asked for a name that is
    /// not a global of that type in LIGGGHTS 3.8 (or LIGGGHTS returned NULL).
    #[error("`{name}` is not a LIGGGHTS global of type {ty} (known names: {known})")]
    UnknownGlobal {
        /// The requested name.
        name: String,
        /// The requested type (`f64` or `i32`).
        ty: &'static str,
        /// The names known for that type.
        known: String,
    },

    /// The per-atom `dragforce` property does not exist.
    #[error(
        "the per-atom property `dragforce` does not exist: add `fix cfd all couple/cfd couple_every 1 mpi` \
         and `fix cfd2 all couple/cfd/force` to the LIGGGHTS script (before the particles are used)"
    )]
    NoDragforce,

    /// The per-atom properties `Ksl` and `uf` do not exist.
    #[error(
        "the per-atom property `{what}` does not exist: the implicit drag needs \
         `fix cfd2 all couple/cfd/force/implicit` in the LIGGGHTS script"
    )]
    NoImplicitDrag {
        /// `Ksl` or `uf`.
        what: &'static str,
    },
}
