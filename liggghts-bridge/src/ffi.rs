//! The FFI layer: loading `libliggghts.so`, the C API of its `library.h`, and
//! the conversions of the raw pointers it hands out into borrowed slices.
//!
//! This is the only module of the crate that contains `unsafe` code.
//!
//! Invariants the safe wrappers rely on:
//!
//! * A loaded [`Api`] is never unloaded: it is kept in a process-wide cache
//!   ([`load`]) for the lifetime of the process (and every [`Instance`] holds
//!   an `Arc` to it as well), so its function pointers stay valid. Never
//!   unloading also avoids re-initialising the OpenMPI library LIGGGHTS links.
//! * Every call into the library holds the process-wide [`CALL_LOCK`], so two
//!   instances in two threads never run LIGGGHTS code at the same time (the
//!   library has global state: MPI initialisation, static tables).
//! * An [`Instance`] owns its `LAMMPS*` handle exclusively. Calls that can run
//!   LIGGGHTS commands (and so reallocate per-atom arrays) take `&mut self`;
//!   slices into the per-atom arrays borrow the instance, so they cannot
//!   outlive the next command.

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, MutexGuard, OnceLock};

use libloading::os::unix::{Library, RTLD_GLOBAL, RTLD_NOW};

use crate::error::Error;

type OpenNoMpiFn = unsafe extern "C" fn(c_int, *mut *mut c_char, *mut *mut c_void);
/// `lammps_open(argc, argv, MPI_Comm, &handle)`: Open MPI's `MPI_Comm` is a pointer
/// (`ompi_communicator_t*`).
type OpenFn = unsafe extern "C" fn(c_int, *mut *mut c_char, *mut c_void, *mut *mut c_void);
type CloseFn = unsafe extern "C" fn(*mut c_void);
type FileFn = unsafe extern "C" fn(*mut c_void, *const c_char);
type CommandFn = unsafe extern "C" fn(*mut c_void, *const c_char) -> *mut c_char;
type ExtractFn = unsafe extern "C" fn(*mut c_void, *const c_char) -> *mut c_void;
type ExtractFixFn =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, c_int, c_int, c_int) -> *mut c_void;
type GetNatomsFn = unsafe extern "C" fn(*mut c_void) -> c_int;

/// glibc's `Dl_info` (`<dlfcn.h>`).
#[repr(C)]
struct DlInfo {
    dli_fname: *const c_char,
    dli_fbase: *mut c_void,
    dli_sname: *const c_char,
    dli_saddr: *mut c_void,
}

extern "C" {
    /// glibc's `dladdr` (in libc.so.6 since glibc 2.34, libdl before; Rust's
    /// std links both on `*-linux-gnu`).
    fn dladdr(addr: *const c_void, info: *mut DlInfo) -> c_int;
}

/// Serialises every call into LIGGGHTS (see the module docs).
static CALL_LOCK: Mutex<()> = Mutex::new(());

fn call_lock() -> MutexGuard<'static, ()> {
    // A panic while holding the lock cannot leave LIGGGHTS half-called (the
    // lock is only held around single C calls), so poisoning is ignored.
    CALL_LOCK.lock().unwrap_or_else(|e| e.into_inner())
}

/// `libm.so.6`, loaded `RTLD_GLOBAL` before LIGGGHTS, kept for the process.
static LIBM: OnceLock<Option<Library>> = OnceLock::new();

/// Loads `libm.so.6` globally once per process.
///
/// `libliggghts.so.3` pulls in VTK, whose `libvtkkissfft` needs the IFUNC
/// `sincos`; when libm arrives only as a dependency of the `dlopen`ed
/// library, ld.so crashes relocating it. Having libm loaded first avoids
/// that. A failure here is not fatal: LIGGGHTS then loads libm itself.
pub(crate) fn preload_libm() -> bool {
    LIBM.get_or_init(|| {
        // SAFETY: libm's initialisers are those of the C library itself; it
        // is normally part of every process already.
        unsafe { Library::open(Some("libm.so.6"), RTLD_NOW | RTLD_GLOBAL) }.ok()
    })
    .is_some()
}

/// The C API of one loaded LIGGGHTS library.
pub(crate) struct Api {
    /// The name or path handed to the dynamic loader (cache key).
    key: PathBuf,
    /// `key` for messages.
    pub(crate) name: String,
    /// The file the dynamic loader actually mapped (from `dladdr`).
    pub(crate) path: PathBuf,
    open_no_mpi: OpenNoMpiFn,
    open: OpenFn,
    /// `MPI_COMM_WORLD` of the Open MPI library LIGGGHTS links (the address of its
    /// `ompi_mpi_comm_world`), if that symbol is found.
    comm_world: Option<usize>,
    close: CloseFn,
    file: FileFn,
    command: CommandFn,
    extract_global: ExtractFn,
    extract_atom: ExtractFn,
    extract_fix: ExtractFixFn,
    get_natoms: GetNatomsFn,
    /// Cached result of [`Api::version_string`].
    version: OnceLock<Option<String>>,
    /// Keeps the function pointers above valid. Never dropped in practice:
    /// the cache in [`load`] holds every `Api` for the process lifetime.
    _library: Library,
}

/// Process-wide cache of the loaded libraries, by the name given to `load`.
static LOADED: Mutex<Vec<Arc<Api>>> = Mutex::new(Vec::new());

/// Loads (once per name and process) the LIGGGHTS library `library` (a
/// file name searched like `dlopen` does, or a path) with
/// `RTLD_NOW | RTLD_GLOBAL` and resolves the C API.
pub(crate) fn load(library: &Path) -> Result<Arc<Api>, Error> {
    let mut loaded = LOADED.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(api) = loaded.iter().find(|api| api.key == library) {
        return Ok(Arc::clone(api));
    }
    let name = library.to_string_lossy().into_owned();
    let name = name.as_str();
    preload_libm();
    let _guard = call_lock();
    // SAFETY: loading runs the library's static initialisers (LIGGGHTS,
    // VTK, OpenMPI); they only set up their own state. libm is preloaded
    // above (see `preload_libm`), which is what they need from the process.
    // RTLD_GLOBAL: OpenMPI dlopens its MCA components later, and those
    // expect libmpi's symbols in the global scope.
    let lib = unsafe { Library::open(Some(library.as_os_str()), RTLD_NOW | RTLD_GLOBAL) }.map_err(
        |source| Error::LibraryNotFound {
            library: name.to_owned(),
            source,
        },
    )?;

    macro_rules! symbol {
        ($ty:ty, $name:literal) => {{
            // SAFETY: the symbol is a function of the C API declared in
            // LIGGGHTS 3.8's `library.h`, and `$ty` is its exact signature
            // (`const char *` and `char *` arguments are ABI-identical). The
            // pointer is copied out; `lib` is stored next to it in `Api`.
            let sym = unsafe { lib.get::<$ty>(concat!($name, "\0").as_bytes()) };
            *sym.map_err(|source| Error::MissingSymbol {
                library: name.to_owned(),
                symbol: $name,
                source,
            })?
        }};
    }

    let open_no_mpi: OpenNoMpiFn = symbol!(OpenNoMpiFn, "lammps_open_no_mpi");
    let open: OpenFn = symbol!(OpenFn, "lammps_open");
    let close: CloseFn = symbol!(CloseFn, "lammps_close");
    // SAFETY: only the address of the data symbol is taken (dlsym on the handle searches
    // libliggghts and its dependencies, libmpi.so.40 among them); nothing is read from it.
    let comm_world = unsafe { lib.get::<*mut c_void>(b"ompi_mpi_comm_world\0") }
        .ok()
        .map(|sym| sym.into_raw() as usize)
        .filter(|a| *a != 0);
    let file: FileFn = symbol!(FileFn, "lammps_file");
    let command: CommandFn = symbol!(CommandFn, "lammps_command");
    let extract_global: ExtractFn = symbol!(ExtractFn, "lammps_extract_global");
    let extract_atom: ExtractFn = symbol!(ExtractFn, "lammps_extract_atom");
    let extract_fix: ExtractFixFn = symbol!(ExtractFixFn, "lammps_extract_fix");
    let get_natoms: GetNatomsFn = symbol!(GetNatomsFn, "lammps_get_natoms");

    let path = mapped_file(open_no_mpi as *const c_void).unwrap_or_else(|| PathBuf::from(name));
    let api = Arc::new(Api {
        key: library.to_path_buf(),
        name: name.to_owned(),
        path,
        open_no_mpi,
        open,
        comm_world,
        close,
        file,
        command,
        extract_global,
        extract_atom,
        extract_fix,
        get_natoms,
        version: OnceLock::new(),
        _library: lib,
    });
    loaded.push(Arc::clone(&api));
    Ok(api)
}

/// The file that contains the code at `addr`, as reported by `dladdr`.
fn mapped_file(addr: *const c_void) -> Option<PathBuf> {
    let mut info = DlInfo {
        dli_fname: std::ptr::null(),
        dli_fbase: std::ptr::null_mut(),
        dli_sname: std::ptr::null(),
        dli_saddr: std::ptr::null_mut(),
    };
    // SAFETY: `info` is a valid, writable `Dl_info`; `addr` is only used as a
    // lookup key by the loader.
    let found = unsafe { dladdr(addr, &mut info) };
    if found == 0 || info.dli_fname.is_null() {
        return None;
    }
    // SAFETY: on success `dli_fname` is the NUL-terminated name of a loaded
    // object, valid while the object stays loaded (forever, see `load`).
    let fname = unsafe { CStr::from_ptr(info.dli_fname) };
    let path = PathBuf::from(fname.to_string_lossy().into_owned());
    Some(std::fs::canonicalize(&path).unwrap_or(path))
}

impl Api {
    /// LIGGGHTS' own version string (e.g. `LIGGGHTS-PUBLIC 3.8.0, compiled
    /// ...`), read from the library file; the C API has no accessor for it.
    pub(crate) fn version_string(&self) -> Option<String> {
        self.version
            .get_or_init(|| find_version_string(&self.path))
            .clone()
    }
}

/// Scans the library file for the string LIGGGHTS prints as its banner:
/// `LIGGGHTS-<flavour> <version>, compiled <date> ...`.
fn find_version_string(path: &Path) -> Option<String> {
    let bytes = std::fs::read(path).ok()?;
    let needle = b"LIGGGHTS-";
    let mut start = 0;
    while let Some(pos) = find(&bytes[start..], needle) {
        let begin = start + pos;
        let end = bytes[begin..]
            .iter()
            .position(|&b| b == 0)
            .map_or(bytes.len(), |n| begin + n);
        let candidate = &bytes[begin..end];
        if candidate.len() < 200 && find(candidate, b", compiled ").is_some() {
            if let Ok(text) = std::str::from_utf8(candidate) {
                return Some(text.to_owned());
            }
        }
        start = begin + needle.len();
    }
    None
}

fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).position(|w| w == needle)
}

/// Why a per-atom array could not be turned into a slice.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ArrayProblem {
    /// LIGGGHTS returned a null pointer (no such property, or not allocated).
    Null,
    /// The rows of a `double **` array are not one contiguous block.
    NotContiguous,
}

/// One LIGGGHTS (`LAMMPS_NS::LAMMPS`) instance.
pub(crate) struct Instance {
    handle: *mut c_void,
    api: Arc<Api>,
    /// The command-line arguments, kept alive as long as the instance in
    /// case LIGGGHTS holds on to any of the `argv` pointers.
    _args: Vec<CString>,
}

impl Instance {
    /// `lammps_open_no_mpi(argc, argv, &handle)`. `args` must already
    /// contain the program name as `args[0]`.
    pub(crate) fn open(api: Arc<Api>, args: Vec<CString>) -> Result<Instance, Error> {
        Instance::open_on(api, args, None)
    }

    /// `lammps_open(argc, argv, MPI_COMM_WORLD, &handle)`: LIGGGHTS on every rank of an
    /// MPI job that the caller (OpenFOAM's Pstream) has initialised; a collective call.
    pub(crate) fn open_world(api: Arc<Api>, args: Vec<CString>) -> Result<Instance, Error> {
        let comm = api.comm_world.ok_or_else(|| Error::OpenFailed {
            library: format!("{} (no ompi_mpi_comm_world: not Open MPI)", api.name),
        })?;
        Instance::open_on(api, args, Some(comm))
    }

    /// `lammps_open` on the communicator `comm`, or `lammps_open_no_mpi` without one.
    fn open_on(api: Arc<Api>, args: Vec<CString>, comm: Option<usize>) -> Result<Instance, Error> {
        let argc = c_int::try_from(args.len()).map_err(|_| Error::TooManyArguments(args.len()))?;
        let mut argv: Vec<*mut c_char> = args.iter().map(|a| a.as_ptr() as *mut c_char).collect();
        argv.push(std::ptr::null_mut());
        let mut handle: *mut c_void = std::ptr::null_mut();
        {
            let _guard = call_lock();
            // SAFETY: `argv` holds `argc` valid NUL-terminated strings (owned
            // by `args`, which the instance keeps) followed by NULL, as C's
            // `main` would get; LAMMPS only reads them. `handle` is a valid
            // out-pointer. `comm` is Open MPI's MPI_COMM_WORLD (the address of
            // `ompi_mpi_comm_world`, what mpi.h's MPI_COMM_WORLD expands to),
            // valid once MPI is initialised, which `open_world`'s caller
            // guarantees.
            unsafe {
                match comm {
                    Some(c) => (api.open)(argc, argv.as_mut_ptr(), c as *mut c_void, &mut handle),
                    None => (api.open_no_mpi)(argc, argv.as_mut_ptr(), &mut handle),
                }
            };
        }
        if handle.is_null() {
            return Err(Error::OpenFailed {
                library: api.name.clone(),
            });
        }
        Ok(Instance {
            handle,
            api,
            _args: args,
        })
    }

    pub(crate) fn api(&self) -> &Api {
        &self.api
    }

    /// `lammps_file`. The caller has checked that `path` is readable.
    pub(crate) fn file(&mut self, path: &CStr) {
        let _guard = call_lock();
        // SAFETY: `handle` is a live instance owned by `self`; `path` is a
        // valid C string that LAMMPS only reads. `&mut self` guarantees no
        // slice into the per-atom arrays is alive while the script runs.
        unsafe { (self.api.file)(self.handle, path.as_ptr()) };
    }

    /// `lammps_command`; the returned command name is not needed.
    pub(crate) fn command(&mut self, cmd: &CStr) {
        let _guard = call_lock();
        // SAFETY: as in `file`. `Input::one` copies the line before parsing;
        // the returned pointer (the command word, owned by LAMMPS) is
        // ignored.
        unsafe { (self.api.command)(self.handle, cmd.as_ptr()) };
    }

    fn extract_global(&self, name: &CStr) -> *mut c_void {
        let _guard = call_lock();
        // SAFETY: `handle` is live; `lammps_extract_global` only compares
        // `name` with its known names and returns a pointer into the
        // instance (or NULL).
        unsafe { (self.api.extract_global)(self.handle, name.as_ptr()) }
    }

    fn extract_atom(&self, name: &CStr) -> *mut c_void {
        let _guard = call_lock();
        // SAFETY: `handle` is live; `Atom::extract` only compares `name` and
        // returns one of the atom arrays (or NULL).
        unsafe { (self.api.extract_atom)(self.handle, name.as_ptr()) }
    }

    /// `lammps_extract_fix(id, style = 1 (per-atom), type = 2 (array))`:
    /// the fix's `array_atom`, or NULL.
    fn extract_fix_peratom_array(&self, id: &CStr) -> *mut c_void {
        let _guard = call_lock();
        // SAFETY: `handle` is live; for per-atom data the function looks the
        // fix up by id and returns `fix->array_atom` (no allocation, unlike
        // global data which would have to be freed).
        unsafe { (self.api.extract_fix)(self.handle, id.as_ptr(), 1, 2, 0, 0) }
    }

    /// `lammps_extract_fix(id, style = 1 (per-atom), type = 1 (vector))`:
    /// the fix's `vector_atom`, or NULL.
    fn extract_fix_peratom_vector(&self, id: &CStr) -> *mut c_void {
        let _guard = call_lock();
        // SAFETY: as in `extract_fix_peratom_array`, for `fix->vector_atom`.
        unsafe { (self.api.extract_fix)(self.handle, id.as_ptr(), 1, 1, 0, 0) }
    }

    /// `lammps_get_natoms` (0 if the count exceeds a C `int`).
    pub(crate) fn get_natoms(&self) -> c_int {
        let _guard = call_lock();
        // SAFETY: `handle` is live; the function only reads `atom->natoms`.
        unsafe { (self.api.get_natoms)(self.handle) }
    }

    /// Reads a global `double` (`name` must be one LIGGGHTS stores as a
    /// `double`; see `crate::F64_GLOBALS`).
    pub(crate) fn global_f64(&self, name: &CStr) -> Option<f64> {
        let ptr = self.extract_global(name).cast::<f64>();
        // SAFETY: for the names in `F64_GLOBALS`, LIGGGHTS 3.8 returns the
        // address of a `double` member of the instance, aligned and live
        // while the instance is. NULL is checked.
        (!ptr.is_null()).then(|| unsafe { ptr.read() })
    }

    /// Reads a global `int` (`name` must be one LIGGGHTS stores as an `int`;
    /// see `crate::I32_GLOBALS`).
    pub(crate) fn global_i32(&self, name: &CStr) -> Option<i32> {
        let ptr = self.extract_global(name).cast::<c_int>();
        // SAFETY: as in `global_f64`, for an `int` member.
        (!ptr.is_null()).then(|| unsafe { ptr.read() })
    }

    /// Reads a global `bigint` (`int64_t` in the Debian build, which uses
    /// `LAMMPS_SMALLBIG`; only "natoms").
    pub(crate) fn global_i64(&self, name: &CStr) -> Option<i64> {
        let ptr = self.extract_global(name).cast::<i64>();
        // SAFETY: as in `global_f64`, for the `bigint` (= int64_t under
        // LAMMPS_SMALLBIG, see /usr/include/liggghts/lmptype.h) `natoms`.
        (!ptr.is_null()).then(|| unsafe { ptr.read() })
    }

    /// The number of atoms owned by this process (`atom->nlocal`).
    pub(crate) fn nlocal(&self) -> usize {
        self.global_i32(c"nlocal")
            .and_then(|n| usize::try_from(n).ok())
            .unwrap_or(0)
    }

    /// A per-atom `double *` or `int *` vector as a slice of `nlocal` items.
    ///
    /// `T` must be the element type LIGGGHTS stores under `name`
    /// (`f64` for radius/rmass, `i32` for id/type).
    fn atom_vector<T: Scalar>(&self, name: &CStr) -> Result<&[T], ArrayProblem> {
        let n = self.nlocal();
        if n == 0 {
            return Ok(&[]);
        }
        let ptr = self.extract_atom(name).cast::<T>();
        if ptr.is_null() {
            return Err(ArrayProblem::Null);
        }
        // SAFETY: LIGGGHTS allocates per-atom vectors with at least
        // `atom->nmax >= nlocal` elements of type `T` (aligned by malloc) and
        // initialises the first `nlocal`. The slice borrows `self`, and any
        // call that can reallocate or write the array takes `&mut self`.
        Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
    }

    /// A per-atom `double **` array with 3 columns as `nlocal` rows.
    fn rows3(&self, rows: *mut *mut f64) -> Result<&[[f64; 3]], ArrayProblem> {
        let n = self.nlocal();
        if n == 0 {
            return Ok(&[]);
        }
        let first = check_rows3(rows, n)?;
        // SAFETY: `check_rows3` verified that rows 0..n are `first + 3 i`,
        // i.e. one contiguous, malloc-aligned block of 3 n doubles (LAMMPS'
        // `memory->create/grow` for 2d arrays), which `[[f64; 3]]` matches
        // exactly. Borrowing `self` keeps it alive and unmodified.
        Ok(unsafe { std::slice::from_raw_parts(first.cast::<[f64; 3]>(), n) })
    }

    /// Like [`Instance::rows3`], mutably.
    fn rows3_mut(&mut self, rows: *mut *mut f64) -> Result<&mut [[f64; 3]], ArrayProblem> {
        let n = self.nlocal();
        if n == 0 {
            return Ok(&mut []);
        }
        let first = check_rows3(rows, n)?;
        // SAFETY: as in `rows3`; `&mut self` makes this the only live slice
        // into the instance's arrays, and LIGGGHTS does not run while it
        // lives.
        Ok(unsafe { std::slice::from_raw_parts_mut(first.cast::<[f64; 3]>(), n) })
    }

    /// `atom->x`, `atom->v`, ... (`double **`, 3 columns).
    pub(crate) fn atom_rows3(&self, name: &CStr) -> Result<&[[f64; 3]], ArrayProblem> {
        let rows = self.extract_atom(name).cast::<*mut f64>();
        self.rows3(rows)
    }

    /// A per-atom `double` vector (`radius`, `rmass`).
    pub(crate) fn atom_f64(&self, name: &CStr) -> Result<&[f64], ArrayProblem> {
        self.atom_vector::<f64>(name)
    }

    /// A per-atom `int` vector (`id` = tag, `type`).
    pub(crate) fn atom_i32(&self, name: &CStr) -> Result<&[i32], ArrayProblem> {
        self.atom_vector::<i32>(name)
    }

    /// The `array_atom` (3 columns) of the fix with id `id`.
    pub(crate) fn fix_rows3(&self, id: &CStr) -> Result<&[[f64; 3]], ArrayProblem> {
        let rows = self.extract_fix_peratom_array(id).cast::<*mut f64>();
        if rows.is_null() {
            return Err(ArrayProblem::Null);
        }
        self.rows3(rows)
    }

    /// The `array_atom` (3 columns) of the fix with id `id`, mutably.
    pub(crate) fn fix_rows3_mut(&mut self, id: &CStr) -> Result<&mut [[f64; 3]], ArrayProblem> {
        let rows = self.extract_fix_peratom_array(id).cast::<*mut f64>();
        if rows.is_null() {
            return Err(ArrayProblem::Null);
        }
        self.rows3_mut(rows)
    }
}

impl Instance {
    /// The `vector_atom` (one double per atom) of the fix with id `id`, mutably.
    pub(crate) fn fix_f64_mut(&mut self, id: &CStr) -> Result<&mut [f64], ArrayProblem> {
        let n = self.nlocal();
        if n == 0 {
            return Ok(&mut []);
        }
        let ptr = self.extract_fix_peratom_vector(id).cast::<f64>();
        if ptr.is_null() {
            return Err(ArrayProblem::Null);
        }
        // SAFETY: a per-atom property of LIGGGHTS (fix property/atom) holds at
        // least `atom->nmax >= nlocal` doubles; `&mut self` makes this the only
        // live slice into the instance, and LIGGGHTS does not run while it lives.
        Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

/// Checks that `rows[0..n]` is non-null and that row `i` starts at
/// `rows[0] + 3 i` (a contiguous 3-column block); returns `rows[0]`.
fn check_rows3(rows: *mut *mut f64, n: usize) -> Result<*mut f64, ArrayProblem> {
    if rows.is_null() {
        return Err(ArrayProblem::Null);
    }
    // SAFETY: a non-null `double **` from LIGGGHTS has at least `nmax >=
    // nlocal = n` row pointers; only the pointers are read here.
    let row_ptrs = unsafe { std::slice::from_raw_parts(rows, n) };
    let first = row_ptrs[0];
    if first.is_null() || first.align_offset(std::mem::align_of::<[f64; 3]>()) != 0 {
        return Err(ArrayProblem::Null);
    }
    let contiguous = row_ptrs
        .iter()
        .enumerate()
        .all(|(i, &row)| row == first.wrapping_add(3 * i));
    if contiguous {
        Ok(first)
    } else {
        Err(ArrayProblem::NotContiguous)
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        let _guard = call_lock();
        // SAFETY: `handle` came from `lammps_open_no_mpi`, is owned by this
        // instance only and is closed exactly once, here. No slice can be
        // alive (they borrow `self`).
        unsafe { (self.api.close)(self.handle) };
    }
}

/// Element types of per-atom vectors (plain old data).
trait Scalar: Copy {}
impl Scalar for f64 {}
impl Scalar for i32 {}
