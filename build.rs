//! Builds the OpenFOAM shim (foam-lib/) with `cc` into a shared library linked with the
//! OpenFOAM v1912 libraries (linked into the solver, see `link_solver`), and generates its
//! Rust bindings with `bindgen` (dynamic loading, through libloading) from the shim's C
//! header.
//!
//! Headers come from the Debian source package of the installed OpenFOAM, unpacked by
//! `scripts/setup.sh` into `$CFDEM_VOF_CACHE` (default `~/.cache/cfdemSolverVOF`).
//! `FOAM_SRC` may point at an OpenFOAM `src/` tree with lnInclude folders instead.

use std::env;
use std::path::{Path, PathBuf};
use std::process::Command;

const FIX: &str =
    "run ./scripts/setup.sh (it installs the Debian packages and the OpenFOAM headers)";

/// Include folders of interFoam's Make/options, relative to OpenFOAM's src/.
const INCLUDES: &[&str] = &[
    "OpenFOAM/lnInclude",
    "OSspecific/POSIX/lnInclude",
    "finiteVolume/lnInclude",
    "meshTools/lnInclude",
    "sampling/lnInclude",
    "fvOptions/lnInclude",
    "transportModels",
    "transportModels/incompressible/lnInclude",
    "transportModels/interfaceProperties/lnInclude",
    "transportModels/twoPhaseMixture/lnInclude",
    "transportModels/immiscibleIncompressibleTwoPhaseMixture/lnInclude",
    "TurbulenceModels/turbulenceModels/lnInclude",
    "TurbulenceModels/incompressible/lnInclude",
];

/// Libraries of interFoam's Make/options (without the dynamic-mesh ones: the mesh is static).
const LIBS: &[&str] = &[
    "OpenFOAM",
    "finiteVolume",
    "fvOptions",
    "meshTools",
    "sampling",
    "incompressibleTransportModels",
    "interfaceProperties",
    "twoPhaseMixture",
    "immiscibleIncompressibleTwoPhaseMixture",
    "turbulenceModels",
    "incompressibleTurbulenceModels",
    // Serial/MPI communication layer (Debian's alternatives link, as interFoam links it)
    "Pstream",
];

const FOAM_LIB_DIR: &str = "/usr/lib";

/// The shim's translation units (foam-lib/), split as interFoam v1912 is.
const SHIM_SOURCES: &[&str] = &[
    "foam_shim.C",
    "createFields.C",
    "UEqn.C",
    "pEqn.C",
    "alphaEqn.C",
    "time.C",
    "dictionary.C",
    "foam_parallel.C",
];

/// The shim's headers: the C interface and what its translation units share.
const SHIM_HEADERS: &[&str] = &["foam_shim.h", "foam_internal.H"];

/// File name of the shared library holding the shim and its OpenFOAM links.
const SHIM_LIB: &str = "libcfdem_foam_shim.so";

/// Its name for the linker (`-l`).
const SHIM_LIB_NAME: &str = "cfdem_foam_shim";

fn fail(msg: &str) -> ! {
    eprintln!("\nerror: cannot build cfdemSolverVOF: {msg}\n  fix: {FIX}\n");
    std::process::exit(1);
}

fn foam_src() -> PathBuf {
    if let Ok(src) = env::var("FOAM_SRC") {
        return PathBuf::from(src);
    }
    let cache = env::var("CFDEM_VOF_CACHE")
        .map(PathBuf::from)
        .unwrap_or_else(|_| {
            PathBuf::from(env::var("HOME").unwrap_or_else(|_| "/root".into()))
                .join(".cache/cfdemSolverVOF")
        });
    let version = Command::new("dpkg-query")
        .args(["-W", "-f=${Version}", "openfoam"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| fail("the Debian package openfoam is not installed"));
    // The binNMU suffix (+b1) is not part of the source package's version.
    let version = match version.rfind("+b") {
        Some(i) => version[..i].to_string(),
        None => version,
    };
    cache.join(format!("openfoam-{version}")).join("src")
}

fn package_version(pkg: &str) -> String {
    Command::new("dpkg-query")
        .args(["-W", "-f=${Version}", pkg])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "not installed".into())
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    for f in SHIM_SOURCES.iter().chain(SHIM_HEADERS) {
        println!("cargo:rerun-if-changed=foam-lib/{f}");
    }
    println!("cargo:rerun-if-env-changed=FOAM_SRC");
    println!("cargo:rerun-if-env-changed=CFDEM_VOF_CACHE");
    println!("cargo:rerun-if-env-changed=HOME");

    let src = foam_src();
    let mut missing: Vec<String> = INCLUDES
        .iter()
        .map(|i| src.join(i))
        .filter(|p| !p.is_dir())
        .map(|p| p.display().to_string())
        .collect();
    if !src.join("OpenFOAM/lnInclude/fvCFD.H").exists()
        && !src.join("finiteVolume/lnInclude/fvCFD.H").exists()
    {
        missing.push(format!("{}/finiteVolume/lnInclude/fvCFD.H", src.display()));
    }
    let missing_libs: Vec<String> = LIBS
        .iter()
        .map(|l| format!("{FOAM_LIB_DIR}/lib{l}.so"))
        .filter(|p| !Path::new(p).exists())
        .collect();
    if !missing.is_empty() || !missing_libs.is_empty() {
        let mut what = Vec::new();
        if !missing.is_empty() {
            what.push(format!(
                "OpenFOAM v1912 headers (lnInclude trees) missing: {}",
                missing.join(", ")
            ));
        }
        if !missing_libs.is_empty() {
            what.push(format!(
                "OpenFOAM libraries missing: {}",
                missing_libs.join(", ")
            ));
        }
        fail(&what.join("; "));
    }
    println!(
        "cargo:rerun-if-changed={}",
        src.join("OpenFOAM/lnInclude").display()
    );

    // A hash of the shim's sources, compiled into the shim and into the solver: a shim built
    // from other sources (an old copy next to the executable) is refused at load time.
    let abi = shim_abi();
    println!("cargo:rustc-env=CFDEM_SHIM_ABI={abi}");
    let mut build = cc::Build::new();
    build
        .define("CFDEM_SHIM_ABI", format!("\"{abi}\"").as_str())
        .cpp(true)
        .files(SHIM_SOURCES.iter().map(|f| format!("foam-lib/{f}")))
        .include("foam-lib")
        .flag("-std=c++11")
        .flag("-m64")
        .flag("-pthread")
        .flag("-fPIC")
        .flag("-ftemplate-depth-100")
        .flag("-Wno-unused-parameter")
        .flag("-Wno-old-style-cast")
        .flag("-Wno-deprecated-copy")
        .flag("-Wno-attributes")
        .flag("-Wno-unused-variable")
        .define("OPENFOAM", "1912")
        .define("WM_DP", None)
        .define("WM_LABEL_SIZE", "32")
        .define("linux64", None)
        .define("NoRepository", None)
        // -O3 as OpenFOAM v1912 and interFoam are built (wmake/rules/linux64Gcc/c++Opt)
        .opt_level(3)
        .cargo_metadata(false)
        .warnings(false);
    for inc in INCLUDES {
        build.include(src.join(inc));
    }
    let objects = build.compile_intermediates();

    // The shim is linked with OpenFOAM's libraries into a shared library. The solver
    // links it (link_solver) and reaches its functions through libloading (the bindings
    // below); programs that do not open a case (foamCompare, most tests) do not load it.
    let out = PathBuf::from(env::var("OUT_DIR").expect("OUT_DIR set by cargo"));
    let shim = out.join(SHIM_LIB);
    let mut link = build.get_compiler().to_command();
    link.arg("-shared")
        .arg("-o")
        .arg(&shim)
        .args(&objects)
        .arg(format!("-L{FOAM_LIB_DIR}"))
        .arg(format!("-Wl,-rpath,{FOAM_LIB_DIR}"))
        .arg("-Wl,--no-as-needed");
    for lib in LIBS {
        link.arg(format!("-l{lib}"));
    }
    link.arg("-lm");
    let status = link
        .status()
        .unwrap_or_else(|e| fail(&format!("cannot run the C++ linker for the shim: {e}")));
    if !status.success() {
        fail("linking the OpenFOAM shim failed (see the linker messages above)");
    }
    println!("cargo:rustc-env=CFDEM_FOAM_SHIM={}", shim.display());
    link_solver(&out);
    // libm before any dlopen of libliggghts.so.3 (see liggghts-bridge).
    println!("cargo:rustc-link-arg=-Wl,--no-as-needed");
    println!("cargo:rustc-link-arg=-lm");

    let bindings = bindgen::Builder::default()
        .header("foam-lib/foam_shim.h")
        .allowlist_function("foam_.*")
        .allowlist_type("Foam.*")
        .dynamic_library_name("FoamShim")
        .dynamic_link_require_all(true)
        .layout_tests(false)
        .generate()
        .unwrap_or_else(|e| {
            fail(&format!(
                "bindgen failed on foam-lib/foam_shim.h ({e}); libclang-dev is needed"
            ))
        });
    bindings
        .write_to_file(out.join("foam_bindings.rs"))
        .unwrap_or_else(|e| fail(&format!("cannot write bindings: {e}")));

    println!(
        "cargo:rustc-env=CFDEM_OPENFOAM_DEB={}",
        package_version("openfoam")
    );
    println!(
        "cargo:rustc-env=CFDEM_LIGGGHTS_DEB={}",
        package_version("libliggghts-dev")
    );
}

/// The cfdemSolverVOF executable links the shim and OpenFOAM's libraries as interFoam does:
/// loaded at start-up, in the global scope of the dynamic linker. Through dlopen their
/// symbol look-ups took 9 M instructions more (damBreak, docs/speed.md). The solver's
/// dlopen of the shim (src/foam) then finds it loaded. The other programs (foamCompare,
/// the tests) do not link it. preinit.c gives the solver WM_PROJECT_DIR before OpenFOAM's
/// static initialisers read it. (rustc puts libm, libgcc_s and libc ahead of these link
/// arguments, where interFoam has them last: the look-ups pass them first, 11 M more.)
fn link_solver(out: &Path) {
    println!("cargo:rerun-if-changed=foam-lib/preinit.c");
    let preinit = cc::Build::new()
        .file("foam-lib/preinit.c")
        .cargo_metadata(false)
        .compile_intermediates();
    let bin = "cargo:rustc-link-arg-bin=cfdemSolverVOF";
    for o in &preinit {
        println!("{bin}={}", o.display());
    }
    println!("{bin}=-Wl,--no-as-needed");
    println!("{bin}=-L{}", out.display());
    println!("{bin}=-l{}", SHIM_LIB_NAME);
    println!("{bin}=-L{FOAM_LIB_DIR}");
    for lib in LIBS {
        println!("{bin}=-l{lib}");
    }
    println!("{bin}=-lstdc++");
    // a copy of the shim next to the solver first, as src/foam looks for it
    println!("{bin}=-Wl,-rpath,$ORIGIN:{}:{FOAM_LIB_DIR}", out.display());
}

/// FNV-1a hash (hex) of the shim's sources (foam-lib/).
fn shim_abi() -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for f in SHIM_HEADERS.iter().chain(SHIM_SOURCES) {
        let f = format!("foam-lib/{f}");
        let bytes = std::fs::read(&f).unwrap_or_else(|e| fail(&format!("cannot read {f}: {e}")));
        for b in bytes {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    format!("{h:016x}")
}
